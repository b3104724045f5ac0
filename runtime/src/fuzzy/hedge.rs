//! Hedges: the linguistic modifiers `very`, `somewhat`, ... with fuzzylite's formulas.

use super::op;

/// A hedge modifies a membership degree before it enters a rule.
///
/// In a proposition `x is very not high` hedges apply right to left: first `not`, then
/// `very`. `Any` ignores the term altogether and makes the proposition fully true.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Hedge {
    /// Always 1, whatever the term: `x is any`.
    Any,
    /// `2x²` up to 0.5, then `1 - 2(1-x)²` (a contrast intensifier).
    Extremely,
    /// `1 - x`.
    Not,
    /// `sqrt(x/2)` up to 0.5, then `1 - sqrt((1-x)/2)` (a contrast diluter).
    Seldom,
    /// `sqrt(x)`.
    Somewhat,
    /// `x²`.
    Very,
}

impl Hedge {
    /// Applies the hedge to a degree.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Any => 1.0,
            Hedge::Extremely => {
                if op::is_le(x, 0.5) {
                    2.0 * x * x
                } else {
                    let y = 1.0 - x;
                    1.0 - 2.0 * y * y
                }
            }
            Hedge::Not => 1.0 - x,
            Hedge::Seldom => {
                if op::is_le(x, 0.5) {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Somewhat => x.sqrt(),
            Hedge::Very => x * x,
        }
    }

    /// Applies `hedges` as written left to right, that is innermost (last) first.
    #[inline]
    pub fn apply_all(hedges: &[Hedge], x: f64) -> f64 {
        hedges.iter().rev().fold(x, |acc, h| h.apply(acc))
    }
}
