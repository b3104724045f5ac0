//! "Did you mean" hints: the known name closest to a misspelt one.
//!
//! One rule for every front end (the checker, the data-block lowering, the FLL and FIS
//! importers), so that a typo gets the same hint wherever it is made.

/// The candidate closest to `name` by Levenshtein distance (ignoring case), if it is close
/// enough to be a plausible typo: at most a third of the longer name's length, and at
/// least one edit allowed. Ties go to the first candidate, so hints are deterministic.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(&lower, &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= (name.chars().count().max(c.chars().count()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_typos_and_ignores_strangers() {
        let keys = ["SPRUNG_MASS", "PITCH_INERTIA", "ROLL_INERTIA"];
        assert_eq!(closest("SPRUNG_MAS", keys), Some("SPRUNG_MASS"));
        assert_eq!(closest("roll_inertia", keys), Some("ROLL_INERTIA"));
        assert_eq!(closest("COLOUR", keys), None);
        assert_eq!(
            closest("Triangel", ["Triangle", "Trapezoid"]),
            Some("Triangle")
        );
        assert_eq!(closest("maxi", ["Maximum", "max"]), Some("max"));
        assert_eq!(closest("Banana", ["Triangle", "Trapezoid"]), None);
    }
}
