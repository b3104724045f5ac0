//! The fixed-point analytic centroid of one output as Rust: its terms as `rt::Trap`
//! consts and a centroid function that calls the prelude's `fx_term` once per term and
//! `fx_centroid` once (the arithmetic is the prelude's, shared with the model).

use std::fmt::Write;

use crate::rust::arith::fixed::{Trap, TrapLens};
use crate::rust::plan::fixed_exact::FixedExact;

/// The doc lines shared by the Rust and C centroid functions: the scaling and the proof's
/// bounds, as the analysis found them.
pub fn scaling_note(name: &str, c: &FixedExact) -> [String; 4] {
    [
        format!("`{name}`: the exact centre of gravity of the activated terms' piecewise-linear"),
        format!(
            "aggregate in closed form, in fixed point: degrees Q16.16, positions in units of \
             2^-{} from {} (Q16.16), at most {};",
            c.frac, c.origin, c.extent
        ),
        format!(
            "|2 area| <= {} and |6 moment| <= {} (< 2^63, checked at generation), so the \
             sums never wrap;",
            c.area_bound, c.moment_bound
        ),
        format!(
            "the result is origin + {} * (6 moment / (3 * 2 area * {})), rounded once.",
            c.num, c.den
        ),
    ]
}

/// The centroid function `centroid{k}` (Rust).
pub fn centroid(k: usize, name: &str, c: &FixedExact, default: &str) -> String {
    let mut o = String::new();
    for line in scaling_note(name, c) {
        let _ = writeln!(o, "/// {line}");
    }
    let n = c.terms.len();
    let _ = writeln!(o, "fn centroid{k}(w: &[F; {n}]) -> F {{");
    let _ = writeln!(
        o,
        "    let (mut sums, mut previous): ((i64, i64), F) = ((0, 0), 0);"
    );
    for t in 0..n {
        let _ = writeln!(
            o,
            "    rt::fx_term(&mut sums, &mut previous, w[{t}], &S{k}_{t});"
        );
    }
    let _ = writeln!(
        o,
        "    rt::fx_centroid(sums, {}, {}, {}, {default})",
        c.origin, c.num, c.den
    );
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    o
}

/// The terms' consts `S{k}_{t}` (Rust) and their size in bytes on this host.
pub fn consts(k: usize, name: &str, terms: &[String], c: &FixedExact) -> (String, usize) {
    let mut o = String::new();
    for (t, (trap, term)) in c.terms.iter().zip(terms).enumerate() {
        let Trap {
            l,
            b,
            c: top_end,
            r,
            h,
            rise,
            fall,
            lens,
        } = *trap;
        let lens = match lens {
            Some(TrapLens { l, x, y, r, fall }) => {
                format!("Some(rt::TrapLens {{ l: {l}, x: {x}, y: {y}, r: {r}, fall: {fall} }})")
            }
            None => "None".to_string(),
        };
        let _ = writeln!(
            o,
            "/// `{name}` is `{term}`: its trapezoid in position units, and its lens with the previous term."
        );
        let _ = writeln!(
            o,
            "const S{k}_{t}: rt::Trap = rt::Trap {{ l: {l}, b: {b}, c: {top_end}, r: {r}, h: {h}, \
             rise: {rise}, fall: {fall}, lens: {lens} }};"
        );
    }
    (o, c.terms.len() * std::mem::size_of::<Trap>())
}
