//! Prints the unrolled path's sampled centroids ([`crate::rust::plan::sampled`]) as Rust:
//! each output's padded rows (`Z{k}_{t}`, and `ZX{k}`, the positions padded, when the
//! resolution is not a multiple of four), and per pair and output one `rt::lanes_min`
//! call per stretch of samples with the stretch's rows and degrees, then
//! `rt::lanes_centroid`. (The per-cell path, hence this, exists for the float types only.)

use std::fmt::Write;

use super::{Footprint, array_body};
use crate::rust::arith::Arith;
use crate::rust::plan::sampled::{SampledOutput, sampled_output, stretches};
use crate::rust::plan::unrolled::UnrolledPair;
use crate::rust::plan::{Method, Plan};

/// The padded tables of every output the lane-wise sums serve; adds their bytes to
/// `footprint` (as const tables).
pub fn tables<A: Arith>(plan: &Plan<A::T>, size: usize, footprint: &mut Footprint) -> String {
    let mut o = String::new();
    for (k, out) in plan.outputs.iter().enumerate() {
        let Some(s) = sampled_output(&out.method, A::zero()) else {
            continue;
        };
        footprint.const_bytes += s.elements() * size;
        footprint.lane_bytes += s.elements() * size;
        if let Some(p) = &s.padded_positions {
            let _ = writeln!(
                o,
                "/// `{}`: the sample points, zeros to a whole group of four.",
                out.name
            );
            let _ = writeln!(o, "const ZX{k}: [F; {}] = [", p.len());
            array_body::<A>(&mut o, p);
            let _ = writeln!(o, "];");
        }
        for (t, row) in s.rows.iter().enumerate() {
            let Some(row) = row else { continue };
            let samples = row.samples();
            let _ = writeln!(
                o,
                "/// `{}` term {t}: memberships at samples {}..{} (whole groups of four).",
                out.name, samples.start, samples.end
            );
            let _ = writeln!(o, "const Z{k}_{t}: [F; {}] = [", row.values.len());
            array_body::<A>(&mut o, &row.values);
            let _ = writeln!(o, "];");
        }
    }
    o
}

/// Output `k`'s centroid in `pair` from the slot locals `w{k}_{t}`, lane-wise over the
/// samples the pair's slots cover; `None` when the output's method has no lane-wise form.
pub fn slot_sums<A: Arith>(k: usize, method: &Method<A::T>, pair: &UnrolledPair) -> Option<String> {
    let out = sampled_output(method, A::zero())?;
    Some(sums(k, &out, pair))
}

/// The lane-wise statements and the centroid (see [`slot_sums`]).
fn sums<T>(k: usize, out: &SampledOutput<T>, pair: &UnrolledPair) -> String {
    let positions = if out.padded_positions.is_some() {
        format!("ZX{k}")
    } else {
        format!("X{k}")
    };
    let mut s = String::from("let mut l: [[F; 4]; 2] = [[0.0; 4]; 2];");
    for stretch in stretches(out, &pair.slots[k]) {
        let (lo, hi) = (stretch.samples.start, stretch.samples.end);
        let mut rows = Vec::new();
        let mut degrees = Vec::new();
        for &t in &stretch.slots {
            let start = out.rows[t].as_ref().map_or(0, |r| r.start);
            rows.push(format!("&Z{k}_{t}[{}..{}]", lo - start, hi - start));
            degrees.push(format!("w{k}_{t}"));
        }
        let _ = write!(
            s,
            " rt::lanes_min(&mut l, [{}], [{}], &{positions}[{lo}..{hi}]);",
            rows.join(", "),
            degrees.join(", ")
        );
    }
    s.push_str(" rt::lanes_centroid(&l)");
    s
}
