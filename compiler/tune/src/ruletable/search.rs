//! Coordinate descent over a discrete space: each cell tries its neighbouring choices.
//!
//! A candidate is one choice per cell. Each sweep visits the cells in a seeded random
//! order; a cell evaluates its two neighbours (the choices one before and one after its
//! current one, in parallel), moves to the better one if that improves on the current
//! candidate, and keeps stepping the same way while that improves. Candidates are
//! compared feasibility first ([`Score`]): a smaller total constraint violation wins, and
//! among feasible ones (violation within the tolerance) the smaller objective, so there is
//! no penalty weight to choose. The search stops when a whole sweep moves nothing (no
//! single-cell step improves: a local optimum) or when the next evaluation would exceed
//! the budget. Each candidate is evaluated once (a cache), and the budget counts
//! evaluations, the start's included.

use std::collections::HashMap;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_pcg::Pcg64Mcg;

use crate::problem::{Evaluation, EvaluationError};

/// A discrete problem: cells with a number of choices each, evaluated in batches.
pub trait DiscreteProblem: Sync {
    /// The number of choices of each cell (each at least 1).
    fn choices(&self) -> Vec<usize>;

    /// The start candidate.
    fn start(&self) -> Vec<usize>;

    /// Evaluates the candidates, in their order. Must be deterministic (common random
    /// numbers), or the comparisons see noise.
    fn evaluate_many(&self, candidates: &[Vec<usize>]) -> Vec<Result<Evaluation, EvaluationError>>;
}

/// The search's budget, seed and tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    /// The most candidates evaluated, the start included (at least 1).
    pub evaluations: usize,
    /// The seed of the cells' order in each sweep.
    pub seed: u64,
    /// A constraint value up to this counts as met.
    pub constraint_tolerance: f64,
}

/// How a candidate ranks: violation first, then objective.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Score {
    /// The summed constraint violation beyond the tolerance (0 when feasible).
    pub violation: f64,
    /// The objective.
    pub objective: f64,
}

impl Score {
    /// The score of an evaluation.
    pub fn of(e: &Evaluation, tolerance: f64) -> Score {
        let violation = e.constraints.iter().map(|c| (c - tolerance).max(0.0)).sum();
        Score {
            violation,
            objective: e.objective.value(),
        }
    }

    /// Whether `self` is strictly better than `other`: less violation, or as feasible and
    /// a lower objective (by more than rounding, 1e-12 relative).
    pub fn better_than(&self, other: &Score) -> bool {
        if self.violation != other.violation {
            return self.violation < other.violation;
        }
        self.objective < other.objective - 1e-12 * other.objective.abs().max(1.0)
    }
}

/// One evaluated cell step.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The sweep (from 1).
    pub sweep: usize,
    /// The cell tried.
    pub cell: usize,
    /// The choice tried.
    pub choice: usize,
    /// Its score, or why it could not be evaluated.
    pub score: Result<Score, String>,
    /// Whether the search moved there.
    pub accepted: bool,
    /// Evaluations so far, this one's included.
    pub evaluations: usize,
}

/// Why the search stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// A whole sweep moved no cell: no single-cell step improves.
    LocalOptimum,
    /// `EVALUATIONS` tables were evaluated.
    Budget,
}

impl Stop {
    /// For reports.
    pub fn describe(self) -> &'static str {
        match self {
            Stop::LocalOptimum => "local optimum (no single-cell step improves)",
            Stop::Budget => "evaluation budget spent",
        }
    }
}

/// What the search found.
#[derive(Clone, Debug)]
pub struct SearchOutcome {
    /// The start's evaluation.
    pub start: Evaluation,
    /// The best candidate.
    pub best: Vec<usize>,
    /// Its evaluation.
    pub evaluation: Evaluation,
    /// Candidates evaluated (at most the budget).
    pub evaluations: usize,
    /// Sweeps begun.
    pub sweeps: usize,
    /// Why it stopped.
    pub stop: Stop,
    /// Every evaluated step, in order.
    pub history: Vec<Step>,
}

/// Why the search could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SearchError {
    /// The start candidate could not be evaluated.
    #[error("the start could not be evaluated: {0}")]
    Start(String),
    /// A cell has no choice, or the start is not one of them (a caller's bug).
    #[error("cell {0} has no valid start choice")]
    Choices(usize),
}

/// What a progress callback sees after each cell.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Evaluations so far.
    pub evaluations: usize,
    /// The current sweep.
    pub sweep: usize,
    /// The best score so far.
    pub best: Score,
}

/// The running search: current candidate, its evaluation, the cache and the budget.
struct Runner<'a, P: DiscreteProblem> {
    problem: &'a P,
    settings: SearchSettings,
    choices: Vec<usize>,
    current: Vec<usize>,
    evaluation: Evaluation,
    score: Score,
    cache: HashMap<Vec<usize>, Result<(Evaluation, Score), String>>,
    evaluations: usize,
    history: Vec<Step>,
    sweep: usize,
}

/// Runs the search on `problem`; `progress` is called after each cell.
pub fn search<P: DiscreteProblem>(
    problem: &P,
    settings: &SearchSettings,
    progress: &mut dyn FnMut(&Progress),
) -> Result<SearchOutcome, SearchError> {
    let choices = problem.choices();
    let start = problem.start();
    if let Some(k) = (0..choices.len()).find(|&k| start.get(k).is_none_or(|s| *s >= choices[k])) {
        return Err(SearchError::Choices(k));
    }
    let first = problem
        .evaluate_many(std::slice::from_ref(&start))
        .pop()
        .ok_or_else(|| SearchError::Start("no result".into()))?
        .map_err(|e| SearchError::Start(e.to_string()))?;
    let score = Score::of(&first, settings.constraint_tolerance);
    let mut runner = Runner {
        problem,
        settings: *settings,
        choices,
        cache: HashMap::from([(start.clone(), Ok((first.clone(), score)))]),
        current: start,
        evaluation: first.clone(),
        score,
        evaluations: 1,
        history: Vec::new(),
        sweep: 0,
    };
    let mut rng = Pcg64Mcg::seed_from_u64(settings.seed);
    let stop = runner.run(&mut rng, progress);
    Ok(SearchOutcome {
        start: first,
        best: runner.current,
        evaluation: runner.evaluation,
        evaluations: runner.evaluations,
        sweeps: runner.sweep,
        stop,
        history: runner.history,
    })
}

impl<P: DiscreteProblem> Runner<'_, P> {
    /// Sweeps until a sweep moves nothing or the budget is spent.
    fn run(&mut self, rng: &mut Pcg64Mcg, progress: &mut dyn FnMut(&Progress)) -> Stop {
        let mut order: Vec<usize> = (0..self.choices.len()).collect();
        loop {
            self.sweep += 1;
            order.shuffle(rng);
            let mut moved = false;
            for &cell in &order {
                match self.descend(cell) {
                    Some(m) => moved |= m,
                    None => return Stop::Budget,
                }
                progress(&Progress {
                    evaluations: self.evaluations,
                    sweep: self.sweep,
                    best: self.score,
                });
            }
            if !moved {
                return Stop::LocalOptimum;
            }
        }
    }

    /// Tries `cell`'s two neighbours, moves to the better if it improves, and keeps
    /// stepping that way while it improves. `Some(moved)`, or `None` when the budget ran
    /// out.
    fn descend(&mut self, cell: usize) -> Option<bool> {
        let at = self.current[cell];
        let neighbours: Vec<usize> = [at.checked_sub(1), Some(at + 1)]
            .into_iter()
            .flatten()
            .filter(|&c| c < self.choices[cell])
            .collect();
        let Some((choice, _)) = self.best_of(cell, &neighbours)? else {
            return Some(false);
        };
        let direction = choice as isize - at as isize;
        let mut next = choice as isize + direction;
        while next >= 0 && (next as usize) < self.choices[cell] {
            if self.best_of(cell, &[next as usize])?.is_none() {
                break;
            }
            next += direction;
        }
        Some(true)
    }

    /// Evaluates `cell` at each of `tried` (from the cache where it can), records the
    /// steps, and moves to the best if it beats the current candidate: `Some(Some(..))`
    /// when it moved, `Some(None)` when not, `None` when the budget ran out (after
    /// evaluating what it had room for, and moving if that improved).
    fn best_of(&mut self, cell: usize, tried: &[usize]) -> Option<Option<(usize, Score)>> {
        let candidates: Vec<Vec<usize>> = tried
            .iter()
            .map(|&c| {
                let mut x = self.current.clone();
                x[cell] = c;
                x
            })
            .collect();
        let mut fresh: Vec<Vec<usize>> = candidates
            .iter()
            .filter(|x| !self.cache.contains_key(*x))
            .cloned()
            .collect();
        // Spend what is left of the budget, then stop.
        let room = self.settings.evaluations - self.evaluations;
        let exhausted = fresh.len() > room;
        fresh.truncate(room);
        if exhausted && fresh.is_empty() {
            return None;
        }
        let results = self.problem.evaluate_many(&fresh);
        for (x, r) in fresh.iter().zip(results) {
            self.evaluations += 1;
            let r = r
                .map(|e| {
                    let s = Score::of(&e, self.settings.constraint_tolerance);
                    (e, s)
                })
                .map_err(|e| e.to_string());
            self.history.push(Step {
                sweep: self.sweep,
                cell,
                choice: x[cell],
                score: r.as_ref().map(|(_, s)| *s).map_err(Clone::clone),
                accepted: false,
                evaluations: self.evaluations,
            });
            self.cache.insert(x.clone(), r);
        }
        let best = candidates
            .iter()
            .filter_map(|x| match self.cache.get(x) {
                Some(Ok((e, s))) => Some((x, e, *s)),
                _ => None,
            })
            .fold(None::<(&Vec<usize>, &Evaluation, Score)>, |b, c| match b {
                Some(b) if !c.2.better_than(&b.2) => Some(b),
                _ => Some(c),
            })
            .filter(|(_, _, s)| s.better_than(&self.score))
            .map(|(x, e, s)| (x.clone(), e.clone(), s));
        let Some((x, e, s)) = best else {
            return (!exhausted).then_some(None);
        };
        if let Some(step) = self
            .history
            .iter_mut()
            .rev()
            .find(|st| st.cell == cell && st.choice == x[cell] && st.sweep == self.sweep)
        {
            step.accepted = true;
        }
        let choice = x[cell];
        self.current = x;
        self.evaluation = e;
        self.score = s;
        (!exhausted).then_some(Some((choice, s)))
    }
}
