//! The fixed-point analytic centroid of one output as C: its terms as `rt_trap` consts
//! and a centroid function that calls `rt_fx_term` once per term and `rt_fx_centroid`
//! once (the C prelude's copies of the Rust prelude's `fx_term` and `fx_centroid`).

use std::fmt::Write;

use crate::rust::arith::fixed::{Trap, TrapLens};
use crate::rust::emit::fixed_exact::scaling_note;
use crate::rust::plan::fixed_exact::FixedExact;

/// The centroid function `centroid{k}` (C); `term` and `finish` are the helpers' C names.
pub fn centroid(
    k: usize,
    name: &str,
    c: &FixedExact,
    default: &str,
    (term, finish): (&str, &str),
) -> String {
    let mut o = String::new();
    let note = scaling_note(name, c);
    let _ = writeln!(o, "/* {}", note[0]);
    for line in &note[1..] {
        let _ = writeln!(o, "   {line}");
    }
    let _ = writeln!(o, "*/");
    let n = c.terms.len();
    let _ = writeln!(o, "static int32_t centroid{k}(const int32_t w[{n}]) {{");
    let _ = writeln!(o, "    int64_t area2 = 0, moment6 = 0;");
    let _ = writeln!(o, "    int32_t previous = 0;");
    for t in 0..n {
        let _ = writeln!(
            o,
            "    {term}(&area2, &moment6, &previous, w[{t}], &S{k}_{t});"
        );
    }
    let _ = writeln!(
        o,
        "    return {finish}(area2, moment6, {}, {}, {}, {default});",
        c_i32(i64::from(c.origin)),
        c_i64(c.num),
        c_i64(c.den)
    );
    let _ = writeln!(o, "}}");
    let _ = writeln!(o);
    o
}

/// An `int32_t` literal (`INT32_MIN` has no literal of its own).
fn c_i32(v: i64) -> String {
    if v == i64::from(i32::MIN) {
        "INT32_MIN".to_string()
    } else {
        v.to_string()
    }
}

/// An `int64_t` literal.
fn c_i64(v: i64) -> String {
    format!("INT64_C({v})")
}

/// The terms' consts `S{k}_{t}` (C) and their size in bytes on this host.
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
            Some(TrapLens { l, x, y, r, fall }) => format!(
                "1, {{{}, {}, {}, {}, {}}}",
                c_i64(l),
                c_i64(x),
                c_i32(i64::from(y)),
                c_i64(r),
                c_i64(fall)
            ),
            None => "0, {INT64_C(0), INT64_C(0), 0, INT64_C(0), INT64_C(0)}".to_string(),
        };
        let _ = writeln!(
            o,
            "/* `{name}` is `{term}`: its trapezoid in position units, edges per degree, lens with the previous term. */"
        );
        let _ = writeln!(
            o,
            "static const rt_trap S{k}_{t} = {{{}, {}, {}, {}, {}, {}, {}, {lens}}};",
            c_i64(l),
            c_i64(b),
            c_i64(top_end),
            c_i64(r),
            c_i32(i64::from(h)),
            c_i64(rise),
            c_i64(fall)
        );
    }
    (o, c.terms.len() * std::mem::size_of::<Trap>())
}
