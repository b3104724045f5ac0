//! "Did you mean" hints: the known name closest to a misspelt one.

/// The candidate closest to `name` by edit distance (case-insensitive), if it is close
/// enough to be a plausible typo: at most a third of the longer name's length, and at
/// least one edit allowed.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_lowercase();
    candidates
        .into_iter()
        .map(|c| (edit_distance(&lower, &c.to_lowercase()), c))
        .filter(|(d, c)| *d <= (name.chars().count().max(c.chars().count()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Levenshtein distance over chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev + usize::from(ca != *cb);
            prev = row[j + 1];
            row[j + 1] = sub.min(prev + 1).min(row[j] + 1);
        }
    }
    row[b.len()]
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
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
