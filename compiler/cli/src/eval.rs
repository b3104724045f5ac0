//! `fcl eval`: evaluate a fuzzy system on inputs given on the command line or in a table;
//! with `--explain`, say why each output has its value (`explain`).

mod explain;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use fcl_compiler::data::{self, Table, TableFormat};
use fcl_runtime::fuzzy::Engine;

use crate::common::compat::CompatArg;
use crate::common::files::read_text;
use crate::common::stderr::{Failure, Stderr};
use crate::common::system::load_system;

/// What `fcl eval` says on stderr.
const STDERR: Stderr = Stderr::of("eval");

/// Arguments of `fcl eval`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl eval tipper.fll --input service=3 --input food=7
  fcl eval tipper.fll --data tipper.fld               # writes an .fld table to stdout
  fcl eval controller.fcl --block corner --data grid.csv --format json
  fcl eval models/paper-fuzzy-pid.fcl -i e=0.3 -i ec=-1.6 --explain
  fcl eval models/paper-fuzzy-pid.fcl --data points.csv --explain --format json --plot why

Rows of --data are evaluated in order on one engine, so fuzzylite's lock-previous sees
the previous row. Columns of --data that are not inputs (e.g. the outputs of an .fld)
are ignored. An input outside its variable's range is evaluated where it lies (as
fuzzylite does), with a warning on stderr; --clamp clamps it into the range first (the
clamped value is what the output shows). Non-finite values: `nan` is written where no rule fired and the default is
nan; JSON writes nan and infinities as the strings \"nan\", \"inf\", \"-inf\".

--explain says, per point: every rule that fired with its degree and where it was written
(the RULETABLE cell or the written rule), each output's activated terms, its aggregated
fuzzy set as breakpoints (exact for piecewise-linear terms, sampled otherwise, and said)
and its value, and, when an output took its DEFAULT, why: the cells at this point that
have no rule, or the rules that exist and their degree 0. --format json gives every rule
(fired or not) in one JSON array of points; --plot DIR draws one SVG per output per point
(<block>_<output>_point<N>.svg): the activated terms, the aggregate shaded, the value.")]
pub struct Args {
    /// The model: .fcl, .fll (fuzzylite) or .fis (MATLAB).
    file: PathBuf,
    /// One input value, NAME=VALUE; repeat for every input.
    #[arg(long = "input", short = 'i', value_name = "NAME=VALUE", value_parser = parse_assignment, conflicts_with = "data")]
    inputs: Vec<(String, f64)>,
    /// A table of inputs with a header row: .fld (space-separated) or .csv.
    #[arg(long, value_name = "INPUTS")]
    data: Option<PathBuf>,
    /// Output format; defaults to that of --data, or a `name = value` listing for --input.
    #[arg(long, value_enum)]
    format: Option<OutputFormat>,
    /// Which FUNCTION_BLOCK to evaluate when the file has several (default: the first).
    #[arg(long, value_name = "NAME")]
    block: Option<String>,
    /// Clamp inputs outside their variable's range into it (instead of warning).
    #[arg(long)]
    clamp: bool,
    /// Say why each output has its value: rules and degrees, aggregates, defaults.
    #[arg(long)]
    explain: bool,
    /// With --explain: draw each output's aggregate per point as SVG into DIR.
    #[arg(long, value_name = "DIR", requires = "explain")]
    plot: Option<PathBuf>,
    #[command(flatten)]
    compat: CompatArg,
}

/// What `fcl eval` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutputFormat {
    /// fuzzylite's FLD: header of inputs then outputs, space-separated, 9 decimals.
    Fld,
    /// Comma-separated, same columns and number format as FLD.
    Csv,
    /// An array of objects, one per row, keyed by variable name.
    Json,
    /// `name = value` lines (outputs only; rows separated by a blank line).
    List,
    /// The explanation in words (the default of --explain); without --explain, as list.
    Text,
}

/// Parses `NAME=VALUE` for `--input`.
fn parse_assignment(text: &str) -> Result<(String, f64), String> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not NAME=VALUE"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("`{text}` has no variable name before `=`"));
    }
    let value = data::parse_number(value)
        .ok_or_else(|| format!("`{}` is not a number (nor nan, inf, -inf)", value.trim()))?;
    Ok((name.to_string(), value))
}

/// Writes the evaluated rows (`inputs` columns then `outputs` columns) in `format`.
fn render(
    format: OutputFormat,
    header: Vec<String>,
    n_inputs: usize,
    rows: Vec<Vec<f64>>,
) -> String {
    match format {
        OutputFormat::Fld => data::write_table(&Table { header, rows }, TableFormat::Fld),
        OutputFormat::Csv => data::write_table(&Table { header, rows }, TableFormat::Csv),
        OutputFormat::Json => {
            let json_rows: Vec<serde_json::Value> = rows
                .iter()
                .map(|row| {
                    let object = header
                        .iter()
                        .zip(row)
                        .map(|(name, &v)| (name.clone(), json_number(v)))
                        .collect::<serde_json::Map<_, _>>();
                    serde_json::Value::Object(object)
                })
                .collect();
            let mut text =
                serde_json::to_string_pretty(&json_rows).expect("a JSON value always serialises");
            text.push('\n');
            text
        }
        OutputFormat::List | OutputFormat::Text => {
            let mut out = String::new();
            for (i, row) in rows.iter().enumerate() {
                if i > 0 {
                    out.push('\n');
                }
                for (name, &v) in header.iter().zip(row).skip(n_inputs) {
                    out.push_str(&format!("{name} = {}\n", data::format_fld_number(v)));
                }
            }
            out
        }
    }
}

/// A JSON number, or the strings "nan"/"inf"/"-inf", which JSON numbers cannot express.
fn json_number(v: f64) -> serde_json::Value {
    match serde_json::Number::from_f64(v) {
        Some(n) => serde_json::Value::Number(n),
        None => serde_json::Value::String(data::format_fld_number(v)),
    }
}

/// A fuzzy system ready to evaluate, with the names of its inputs and outputs in the
/// order the evaluator reads and writes them.
pub struct Loaded {
    /// The FUNCTION_BLOCK's name (empty when the format has none).
    pub block: String,
    /// Input names, in evaluator order.
    pub inputs: Vec<String>,
    /// The range `[min, max]` of each input, or `None` when the variable clamps itself
    /// (fuzzylite's lock-range), in evaluator order.
    pub input_ranges: Vec<Option<[f64; 2]>>,
    /// Output names, in evaluator order.
    pub outputs: Vec<String>,
    /// The engine.
    pub engine: Engine,
    /// The model's text (for the lines --explain names).
    pub source: String,
}

/// Loads `path` and builds an engine for `block` (or the first function block, saying so
/// on stderr when there are several).
fn load(path: &Path, compat: CompatArg, block: Option<&str>) -> Result<Loaded, Failure> {
    let (source, system) = load_system(path, compat, block, STDERR)?;
    let loaded = Loaded {
        block: system.name.clone(),
        inputs: system.inputs.iter().map(|v| v.name.clone()).collect(),
        input_ranges: system
            .inputs
            .iter()
            .map(|v| (!v.lock_range).then_some([v.min, v.max]))
            .collect(),
        outputs: system.outputs.iter().map(|v| v.name.clone()).collect(),
        engine: Engine::try_new(system).map_err(|e| format!("{}: {e}", path.display()))?,
        source,
    };
    Ok(loaded)
}

/// Runs `fcl eval`.
pub fn run(args: Args) -> ExitCode {
    match eval(&args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(failure) => STDERR.fail(&failure),
    }
}

/// Does the work of `fcl eval` and returns what goes to stdout.
fn eval(args: &Args) -> Result<String, Failure> {
    let (table, table_format) = match &args.data {
        Some(path) => {
            let format = path
                .extension()
                .and_then(|e| e.to_str())
                .and_then(TableFormat::from_extension)
                .ok_or_else(|| {
                    format!(
                        "{}: cannot tell the table format; use a .fld or .csv file",
                        path.display()
                    )
                })?;
            let text = read_text(path)?;
            let table =
                data::parse_table(&text, format).map_err(|e| format!("{}: {e}", path.display()))?;
            (Some(table), Some(format))
        }
        None => (None, None),
    };
    let mut model = load(&args.file, args.compat, args.block.as_deref())?;
    let mut inputs = match table {
        Some(table) => table,
        None => table_from_assignments(&model.inputs, &args.inputs)?,
    };
    let columns = model
        .inputs
        .iter()
        .map(|name| {
            inputs.column(name).ok_or_else(|| {
                format!(
                    "the inputs have no column `{name}` (block `{}` needs: {})",
                    model.block,
                    model.inputs.join(", ")
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    for warning in out_of_range(
        &mut inputs,
        &columns,
        &model.inputs,
        &model.input_ranges,
        args.clamp,
    ) {
        STDERR.say(&warning);
    }
    if args.explain {
        let format = match args.format {
            None | Some(OutputFormat::Text) => explain::Format::Text,
            Some(OutputFormat::Json) => explain::Format::Json,
            Some(other) => {
                return Err(format!(
                    "--explain writes --format text or json, not {}",
                    clap::ValueEnum::to_possible_value(&other)
                        .map_or_else(String::new, |v| v.get_name().to_string())
                )
                .into());
            }
        };
        return explain::explain(
            &mut model,
            explain::Request {
                path: &args.file,
                compat: args.compat,
                inputs: &inputs,
                columns: &columns,
                format,
                plot: args.plot.as_deref(),
            },
        );
    }
    let outputs = fcl_compiler::conformance::evaluate_rows(&mut model.engine, &inputs, &columns);
    let rows = inputs
        .rows
        .iter()
        .zip(outputs)
        .map(|(row, out)| columns.iter().map(|&c| row[c]).chain(out).collect())
        .collect();
    let header = model.inputs.iter().chain(&model.outputs).cloned().collect();
    let format = args.format.unwrap_or(match table_format {
        Some(TableFormat::Fld) => OutputFormat::Fld,
        Some(TableFormat::Csv) => OutputFormat::Csv,
        None => OutputFormat::List,
    });
    Ok(render(format, header, model.inputs.len(), rows))
}

/// Finds the inputs outside their variable's range: one warning per such variable, or,
/// with `clamp`, clamps them into the range and says how many were clamped.
fn out_of_range(
    inputs: &mut Table,
    columns: &[usize],
    names: &[String],
    ranges: &[Option<[f64; 2]>],
    clamp: bool,
) -> Vec<String> {
    let mut said = Vec::new();
    let n_rows = inputs.rows.len();
    for ((name, range), &column) in names.iter().zip(ranges).zip(columns) {
        let Some([min, max]) = *range else { continue };
        let mut outside = 0;
        let mut first = None;
        for row in &mut inputs.rows {
            let v = row[column];
            if v < min || v > max {
                outside += 1;
                if first.is_none() {
                    first = Some(v);
                }
                if clamp {
                    row[column] = v.clamp(min, max);
                }
            }
        }
        let Some(first) = first else { continue };
        let rows = if n_rows == 1 {
            String::new()
        } else {
            format!(" in {outside} of {n_rows} rows (first: {first})")
        };
        let value = if n_rows == 1 {
            format!(" = {first}")
        } else {
            String::new()
        };
        said.push(if clamp {
            format!("clamped input `{name}`{value} into its range [{min}, {max}]{rows}")
        } else {
            format!(
                "warning: input `{name}`{value} lies outside its range [{min}, {max}]{rows}; \
                 evaluated there as given (--clamp clamps it into the range)"
            )
        });
    }
    said
}

/// One row from `--input` assignments: every input exactly once, no unknown names.
fn table_from_assignments(names: &[String], given: &[(String, f64)]) -> Result<Table, String> {
    if let Some((unknown, _)) = given.iter().find(|(n, _)| !names.contains(n)) {
        return Err(format!(
            "`{unknown}` is not an input (inputs: {})",
            names.join(", ")
        ));
    }
    let mut row = Vec::with_capacity(names.len());
    let mut missing = Vec::new();
    for name in names {
        let values: Vec<f64> = given
            .iter()
            .filter(|(n, _)| n == name)
            .map(|&(_, v)| v)
            .collect();
        match values.as_slice() {
            [v] => row.push(*v),
            [] => missing.push(name.as_str()),
            _ => return Err(format!("input `{name}` is given more than once")),
        }
    }
    if !missing.is_empty() {
        return Err(format!(
            "missing --input for: {} (e.g. --input {}=0)",
            missing.join(", "),
            missing[0]
        ));
    }
    Ok(Table {
        header: names.to_vec(),
        rows: vec![row],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_assignments() {
        assert_eq!(parse_assignment("food = 7.5"), Ok(("food".into(), 7.5)));
        assert!(parse_assignment("x=nan").unwrap().1.is_nan());
        assert!(parse_assignment("food").is_err());
        assert!(parse_assignment("=1").is_err());
        assert!(parse_assignment("x=seven").is_err());
    }

    #[test]
    fn assignments_must_name_every_input_once() {
        let names = vec!["a".to_string(), "b".to_string()];
        let ok = table_from_assignments(&names, &[("b".into(), 2.0), ("a".into(), 1.0)]);
        assert_eq!(ok.unwrap().rows, [[1.0, 2.0]]);
        let missing = table_from_assignments(&names, &[("a".into(), 1.0)]).unwrap_err();
        assert!(missing.contains("missing --input for: b"), "{missing}");
        let unknown = table_from_assignments(&names, &[("c".into(), 1.0)]).unwrap_err();
        assert!(unknown.contains("`c` is not an input"), "{unknown}");
        let twice = table_from_assignments(&names, &[("a".into(), 1.0), ("a".into(), 2.0)]);
        assert!(twice.is_err());
    }

    #[test]
    fn warns_or_clamps_outside_the_range() {
        let names = ["x0".to_string(), "x1".to_string()];
        let ranges = [Some([0.0, 10.0]), None];
        let rows = vec![vec![12.0, 99.0], vec![5.0, -99.0], vec![-1.0, 0.0]];
        let mut table = Table {
            header: vec!["x0".into(), "x1".into()],
            rows: rows.clone(),
        };
        let warned = out_of_range(&mut table, &[0, 1], &names, &ranges, false);
        assert_eq!(warned.len(), 1, "{warned:?}");
        assert!(
            warned[0].contains("`x0` lies outside its range [0, 10] in 2 of 3 rows (first: 12)"),
            "{}",
            warned[0]
        );
        assert_eq!(table.rows, rows, "warning leaves the values as given");
        let clamped = out_of_range(&mut table, &[0, 1], &names, &ranges, true);
        assert!(
            clamped[0].starts_with("clamped input `x0`"),
            "{}",
            clamped[0]
        );
        assert_eq!(table.rows, [[10.0, 99.0], [5.0, -99.0], [0.0, 0.0]]);
        assert!(out_of_range(&mut table, &[0, 1], &names, &ranges, false).is_empty());
    }

    #[test]
    fn renders_every_format() {
        let header = vec!["x".to_string(), "y".to_string()];
        let rows = vec![vec![1.0, f64::NAN], vec![2.0, 0.5]];
        assert_eq!(
            render(OutputFormat::Fld, header.clone(), 1, rows.clone()),
            "x y\n1.000000000 nan\n2.000000000 0.500000000\n"
        );
        assert_eq!(
            render(OutputFormat::List, header.clone(), 1, rows.clone()),
            "y = nan\n\ny = 0.500000000\n"
        );
        let json: serde_json::Value =
            serde_json::from_str(&render(OutputFormat::Json, header, 1, rows)).unwrap();
        assert_eq!(json[0]["y"], "nan");
        assert_eq!(json[1]["y"], 0.5);
    }
}
