//! The exact-centroid outputs the unrolled arms share: per output and per set of slots
//! that can fire in some pair, one function that every arm with that set calls with its
//! slot degrees, so that each output's closed-form slot sums are compiled once per set
//! instead of once per arm (C: a `static` function, which gcc keeps out of line; Rust:
//! `#[inline(always)]`, since rustc's arms are compact already and out of line its
//! calls cost more than they save, see `rust/emit/unrolled.rs`).
//!
//! Why: the arms of the paper's system are about 0.85 kB each and random inputs hit 36
//! of them, more than the 32 kB level-1 instruction cache holds, so every evaluation
//! decoded its arm afresh (BENCHMARKS.md, h-gx3). The slot sums are most of an arm's
//! operations but depend only on the output and its slot set, not on the pair: the
//! paper's system has 64 arms (100 pairs) and 60 sets over its 3 outputs. An arm keeps its
//! memberships, conjunctions and slot degrees (which do depend on the pair) and the calls.
//!
//! Same bits: a function computes exactly the values an arm would (the slot sums,
//! [`super::arm::exact_sums`]), over the same operands passed as arguments (the output's
//! largest degree `m{k}`, [`super::arm::Degrees::largest`], which the arm computes so that
//! outputs fed by the same rules share it, and the slot degrees `w{k}_{t}`), then the same
//! `if_fired` and `bound`; a call changes no operation. The arm prints each output's
//! slot degrees right before its call, so that few values live across the calls (every
//! floating-point register is the caller's to save on x86-64).

use std::collections::BTreeSet;

use super::UnrolledPair;
use super::arm::{self, Syntax, Value};
use crate::rust::plan::{Method, Plan};

/// One output over one set of slots: the function's identity.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SharedOutput {
    /// The output's index.
    pub output: usize,
    /// The terms whose slots can fire, ascending (never empty).
    pub slots: Vec<usize>,
}

/// A shared output's printed parts, in the syntax both languages share.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedBody {
    /// The parameters, in order: the output's largest degree `m{k}`
    /// ([`arm::Degrees::largest`]), then the slot degrees `w{k}_{t}`.
    pub params: Vec<String>,
    /// The closed-form values, in order.
    pub values: Vec<Value>,
    /// The function's result: the centroid, or the default when no rule fired, within
    /// the range when the output clamps.
    pub result: String,
}

impl SharedOutput {
    /// The function's name: `exact{k}_{t}_{t}…` (output `k`, its slots' terms).
    pub fn name(&self) -> String {
        let terms: Vec<String> = self.slots.iter().map(usize::to_string).collect();
        format!("exact{}_{}", self.output, terms.join("_"))
    }

    /// The arguments an arm passes, in the parameters' order (the arm's own names): the
    /// output's largest degree, then its slot degrees.
    pub fn arguments(&self) -> Vec<String> {
        let k = self.output;
        std::iter::once(format!("m{k}"))
            .chain(self.slots.iter().map(|t| format!("w{k}_{t}")))
            .collect()
    }

    /// The function's parts for `plan`, whose output must sum its slots in closed form
    /// ([`exact_output`]); `capped` says per term of the output whether a slot's clip
    /// keeps its cap at the term's top ([`super::caps::capped`]).
    pub fn body<T: Copy>(
        &self,
        plan: &Plan<T>,
        capped: &[bool],
        syntax: &mut impl Syntax<T>,
    ) -> SharedBody {
        let k = self.output;
        let out = &plan.outputs[k];
        let Method::ExactCentroid {
            pairwise: Some(shapes),
            ..
        } = &out.method
        else {
            unreachable!("a shared output sums its slots in closed form")
        };
        let (values, centroid) = arm::exact_sums(k, shapes, &self.slots, capped, syntax);
        let fired = syntax.call("if_fired");
        let mut result = format!("{fired}(m{k}, {centroid}, {})", syntax.lit(out.default));
        if out.clamp {
            let bound = syntax.call("bound");
            result = format!(
                "{bound}({result}, {}, {})",
                syntax.lit(out.min),
                syntax.lit(out.max)
            );
        }
        SharedBody {
            params: self.arguments(),
            values,
            result,
        }
    }
}

/// Whether output `k` of `plan` sums its slots in closed form (`COG_EXACT` with
/// exact_pairwise slots), so that its arms call a shared output.
pub fn exact_output<T>(plan: &Plan<T>, k: usize) -> bool {
    matches!(
        plan.outputs[k].method,
        Method::ExactCentroid {
            pairwise: Some(_),
            ..
        }
    )
}

/// The shared output that `pair`'s arm calls for output `k`, if the output sums in
/// closed form and some slot can fire there (else the arm prints the default).
pub fn shared_output<T>(plan: &Plan<T>, pair: &UnrolledPair, k: usize) -> Option<SharedOutput> {
    (exact_output(plan, k) && !pair.slots[k].is_empty()).then(|| SharedOutput {
        output: k,
        slots: pair.slots[k].clone(),
    })
}

/// Every shared output the arms of `pairs` call, in order of output, then slots.
pub fn shared_outputs<T>(plan: &Plan<T>, pairs: &[UnrolledPair]) -> Vec<SharedOutput> {
    let set: BTreeSet<SharedOutput> = pairs
        .iter()
        .flat_map(|p| (0..plan.outputs.len()).filter_map(move |k| shared_output(plan, p, k)))
        .collect();
    set.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::super::runs;
    use super::*;

    /// A shared output is named by its output and slots, and an arm passes the output's
    /// largest degree, then its slot degrees in the slots' order, the parameters' names.
    #[test]
    fn name_and_arguments_follow_the_slots() {
        let f = SharedOutput {
            output: 2,
            slots: vec![2, 4, 5],
        };
        assert_eq!(f.name(), "exact2_2_4_5");
        assert_eq!(f.arguments(), vec!["m2", "w2_2", "w2_4", "w2_5"]);
    }

    /// The runs split where a term between two slots is missing (its degree `+0`
    /// restarts the lens), as the function's sums need.
    #[test]
    fn runs_split_at_missing_terms() {
        let slots = [0, 1, 3, 5, 6];
        let want: Vec<&[usize]> = vec![&[0, 1], &[3], &[5, 6]];
        assert_eq!(runs(&slots), want);
        assert!(runs(&[]).is_empty());
    }
}
