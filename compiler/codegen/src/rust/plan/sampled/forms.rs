//! How an arm's code calls the closed-form helpers for one output's pieces
//! ([`super::runs::pieces`]), shared by the Rust and the C emitters and the in-process
//! model: most outputs of a pair are one run, or one crossing and the two runs it bounds,
//! and nothing else (on the paper's system 62 and 101 of the C module's 192 sampled
//! centroids), and those take one call that returns the centroid (`run_centroid`,
//! `crossed_centroid`); among other pieces, a crossing and its two runs are one call
//! (`crossed_runs`). A run at a default bound reads its cumulative entry there from its
//! static (`outer`), not from its table at a run-time index. The operations are the ones
//! the pieces call one by one, in the same order, so the bits are the same.

use super::crossing::Crossing;
use super::runs::{Piece, Run};

/// A crossing and the two runs it bounds: `left` from its default start to the crossing,
/// `right` from the crossing to its default end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossed<'a, T> {
    /// The crossing.
    pub crossing: &'a Crossing<T>,
    /// The left slot's run.
    pub left: &'a Run<T>,
    /// The right slot's run.
    pub right: &'a Run<T>,
}

/// One call of an output's sums among its pieces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step<'a, T> {
    /// A piece as it is (`lanes_min`, `closed_run` or `crossing`).
    Piece(&'a Piece<T>),
    /// A crossing and its two runs (`crossed_runs`); it still counts as a crossing in
    /// the numbering of the pair's crossings, which the other pieces' bounds name.
    Crossed(Crossed<'a, T>),
}

/// How an output's centroid in a pair is computed.
#[derive(Clone, Debug, PartialEq)]
pub enum Form<'a, T> {
    /// One run at its default bounds, alone (`run_centroid`).
    Run(&'a Run<T>),
    /// One crossing and its two runs, alone (`crossed_centroid`).
    Crossed(Crossed<'a, T>),
    /// The steps, then `lanes_runs_centroid` or `runs_centroid`.
    Steps(Vec<Step<'a, T>>),
}

/// The form of `pieces` (see the module documentation).
pub fn form<T>(pieces: &[Piece<T>]) -> Form<'_, T> {
    match pieces {
        [Piece::Run(run)] if run.from.is_none() && run.to.is_none() => Form::Run(run),
        [_, _, _] => match crossed(pieces, 0) {
            Some(c) => Form::Crossed(c),
            None => Form::Steps(steps(pieces)),
        },
        _ => Form::Steps(steps(pieces)),
    }
}

/// The steps of `pieces`: each crossing followed by its two runs, the left one from its
/// default start and the right one to its default end, as one step.
fn steps<T>(pieces: &[Piece<T>]) -> Vec<Step<'_, T>> {
    let mut steps = Vec::new();
    let (mut i, mut crossings) = (0, 0);
    while i < pieces.len() {
        if let Some(c) = crossed(&pieces[i..], crossings) {
            steps.push(Step::Crossed(c));
            i += 3;
            crossings += 1;
            continue;
        }
        if matches!(pieces[i], Piece::Crossing(_)) {
            crossings += 1;
        }
        steps.push(Step::Piece(&pieces[i]));
        i += 1;
    }
    steps
}

/// The first three of `pieces` as a [`Crossed`] when they are a crossing (the pair's
/// crossing number `j`), the run that ends there from its default start and the run that
/// starts there to its default end.
fn crossed<T>(pieces: &[Piece<T>], j: usize) -> Option<Crossed<'_, T>> {
    let [
        Piece::Crossing(crossing),
        Piece::Run(left),
        Piece::Run(right),
        ..,
    ] = pieces
    else {
        return None;
    };
    let bounded = left.from.is_none()
        && left.to == Some(j)
        && right.from == Some(j)
        && right.to.is_none()
        && left.slot == crossing.slots[0]
        && right.slot == crossing.slots[1];
    bounded.then_some(Crossed {
        crossing,
        left,
        right,
    })
}
