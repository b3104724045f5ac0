//! Table 3 of Chen & Zhou (2018) as printed, to print beside a reproduction.
//!
//! Typed from /work/shared/paper/tables.md. Units: m/s² (vertical), rad/s² (pitch, roll).
//! The paper has no pulse rows.

/// One printed row of Table 3: the cell it reports and the RMS values printed for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRow {
    /// The road input, spelled as the `input` column of `results.csv` (`white_noise`).
    pub input: &'static str,
    /// The vehicle speed (m/s).
    pub speed: f64,
    /// The controller, spelled as the `mode` column of `results.csv` (`fuzzy_pid`).
    pub mode: &'static str,
    /// The printed (vertical m/s², pitch rad/s², roll rad/s²) RMS.
    pub rms: [f64; 3],
}

/// A row, in the order the paper prints its columns (keeps the table below one line a row).
const fn row(input: &'static str, speed: f64, mode: &'static str, rms: [f64; 3]) -> PaperRow {
    PaperRow {
        input,
        speed,
        mode,
        rms,
    }
}

/// Table 3, in the paper's order; inputs and modes spelled as in `results.csv`.
pub const TABLE3: [PaperRow; 16] = [
    row("white_noise", 20.0, "passive", [0.3800, 0.2075, 0.4937]),
    row("white_noise", 20.0, "pid", [0.2862, 0.1720, 0.4462]),
    row("white_noise", 20.0, "fuzzy", [0.3031, 0.1700, 0.4237]),
    row("white_noise", 20.0, "fuzzy_pid", [0.2374, 0.1475, 0.3640]),
    row("white_noise", 30.0, "passive", [0.5383, 0.2232, 0.4247]),
    row("white_noise", 30.0, "pid", [0.4205, 0.1936, 0.3828]),
    row("white_noise", 30.0, "fuzzy", [0.3987, 0.1819, 0.3217]),
    row("white_noise", 30.0, "fuzzy_pid", [0.3344, 0.1673, 0.2938]),
    row("sinusoidal", 20.0, "passive", [1.1386, 0.5525, 0.1858]),
    row("sinusoidal", 20.0, "pid", [0.7232, 0.3722, 0.0938]),
    row("sinusoidal", 20.0, "fuzzy", [0.7950, 0.3734, 0.1159]),
    row("sinusoidal", 20.0, "fuzzy_pid", [0.4983, 0.2891, 0.0892]),
    row("sinusoidal", 30.0, "passive", [1.2356, 0.2857, 0.2111]),
    row("sinusoidal", 30.0, "pid", [0.7881, 0.2055, 0.1111]),
    row("sinusoidal", 30.0, "fuzzy", [0.8587, 0.2113, 0.1225]),
    row("sinusoidal", 30.0, "fuzzy_pid", [0.6001, 0.1653, 0.1189]),
];

/// The paper's (vertical, pitch, roll) RMS for a cell, if it printed one.
pub fn table3(input: &str, speed: f64, mode: &str) -> Option<[f64; 3]> {
    TABLE3
        .iter()
        .find(|r| r.input == input && (r.speed - speed).abs() < 1e-9 && r.mode == mode)
        .map(|r| r.rms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headline_reductions_match_the_text() {
        // The text says 37.5, 28.9, 26.2 % (white noise, 20 m/s) and 56.2, 47.6, 52.0 %
        // (sinusoidal, 20 m/s); it rounds some and truncates others, hence the 0.1 slack.
        // This checks the typing of the four rows involved.
        let text = [
            ("white_noise", [37.5, 28.9, 26.2]),
            ("sinusoidal", [56.2, 47.6, 52.0]),
        ];
        for (input, cuts) in text {
            let p = table3(input, 20.0, "passive").unwrap();
            let f = table3(input, 20.0, "fuzzy_pid").unwrap();
            for k in 0..3 {
                let cut = 100.0 * (1.0 - f[k] / p[k]);
                assert!(
                    (cut - cuts[k]).abs() <= 0.1,
                    "{input} {k}: {cut} vs {}",
                    cuts[k]
                );
            }
        }
        assert_eq!(table3("pulse", 20.0, "pid"), None);
    }
}
