//! What the CLI writes for `--target table`: the `.fclt` bytes, the CSV, and a header
//! line that says where the table came from and how good it is. Strings and bytes only;
//! the binary writes them.

use std::fmt::Write;

use fcl_runtime::table::Table;
use sha2::{Digest, Sha256};

use super::{CompiledTable, GridKind, GridSize};

/// The `.fclt` file (layout in `fcl_runtime::table::format`).
pub fn table_bytes(compiled: &CompiledTable) -> Vec<u8> {
    compiled.table.to_bytes()
}

/// The table as CSV: a row of names (inputs, then outputs), then one row per node in the
/// table's layout order (last input fastest). Numbers use Rust's shortest round-trip
/// formatting, so the CSV reproduces the `.fclt` values exactly.
pub fn csv(table: &Table) -> String {
    let n = table.axes().len();
    let m = table.output_names().len();
    let mut out = String::new();
    let names: Vec<&str> = table
        .input_names()
        .iter()
        .chain(table.output_names())
        .map(String::as_str)
        .collect();
    out.push_str(&names.join(","));
    out.push('\n');
    let mut x = vec![0.0; n];
    for (node, values) in table.values().chunks_exact(m).enumerate() {
        let mut rest = node;
        for k in (0..n).rev() {
            let p = table.axes()[k].points();
            x[k] = p[rest % p.len()];
            rest /= p.len();
        }
        let row: Vec<String> = x.iter().chain(values).map(|v| format!("{v}")).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Lower-case hex SHA-256 of the source text: identifies what the table was built from.
pub fn source_hash(source: &str) -> String {
    Sha256::digest(source.as_bytes())
        .iter()
        .fold(String::with_capacity(64), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// One line (no newline) for the top of the CSV and the CLI's report, e.g.
/// `# fcl table: source models/x.fcl sha256 ab12… | grid uniform 33x33 (from --grid 33) |
/// check 4x dense (16641 points) + 10000 random (seed 42) | max abs error 1.2e-3 | 26232 bytes`.
pub fn header(source_name: &str, source: &str, compiled: &CompiledTable) -> String {
    let o = &compiled.options;
    let b = &compiled.bound;
    let kind = match o.kind {
        GridKind::Uniform => "uniform",
        GridKind::Breakpoints => "breakpoints",
    };
    let shape: Vec<String> = compiled
        .table
        .axes()
        .iter()
        .map(|a| a.points().len().to_string())
        .collect();
    let asked = match &o.size {
        GridSize::Points(c) => {
            let c: Vec<String> = c.iter().map(usize::to_string).collect();
            format!("grid {}", c.join(","))
        }
        GridSize::MaxError(e) => format!("max-error {e:e}, limit {}", o.max_points),
    };
    format!(
        "# fcl table: source {source_name} sha256 {} | grid {kind} {} (from {asked}) | check {}x dense ({} points) + {} random (seed {}) | max abs error {:e} | {} bytes",
        source_hash(source),
        shape.join("x"),
        b.density,
        b.dense_points,
        b.random_points,
        b.seed,
        b.max_abs,
        compiled.table.byte_len(),
    )
}
