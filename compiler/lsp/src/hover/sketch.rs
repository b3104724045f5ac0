//! A small text picture of a membership function, for hovers (an editor shows markdown,
//! not SVG).

use fcl_runtime::fuzzy::{NamedTerm, TermContext};

/// Columns of the sketch.
const WIDTH: usize = 40;
/// Rows of the sketch (degree 1 at the top, 0 at the bottom).
const HEIGHT: usize = 5;

/// The term over `[min, max]`: each column is filled up to the membership degree at its
/// centre, then a baseline with the range ends.
pub fn sketch(term: &NamedTerm, min: f64, max: f64) -> String {
    let degrees: Vec<f64> = (0..WIDTH)
        .map(|i| {
            let x = min + (max - min) * (i as f64 + 0.5) / WIDTH as f64;
            term.membership(x, TermContext::EMPTY)
        })
        .collect();
    let mut out = String::new();
    for row in 0..HEIGHT {
        let level = (HEIGHT - row) as f64 - 0.5;
        out.push_str(if row == 0 { "1 |" } else { "  |" });
        for mu in &degrees {
            out.push(if mu * HEIGHT as f64 >= level {
                '#'
            } else {
                ' '
            });
        }
        out.push('\n');
    }
    out.push_str(&format!("0 +{}\n", "-".repeat(WIDTH)));
    let (lo, hi) = (format!("{min}"), format!("{max}"));
    let gap = (WIDTH + 1).saturating_sub(lo.len() + hi.len());
    out.push_str(&format!("   {lo}{}{hi}", " ".repeat(gap)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use fcl_runtime::fuzzy::Term;

    #[test]
    fn a_triangle_peaks_in_the_middle() {
        let t = NamedTerm::new(
            "ZE",
            Term::Triangle {
                a: -1.0,
                b: 0.0,
                c: 1.0,
            },
        );
        let text = sketch(&t, -1.0, 1.0);
        let rows: Vec<&str> = text.lines().collect();
        // The top row is filled only around the peak, the bottom one almost everywhere.
        let filled = |r: &str| r.matches('#').count();
        assert!(filled(rows[0]) < filled(rows[4]), "{text}");
        assert_eq!(&rows[0][3 + 19..3 + 21], "##", "{text}");
        assert!(
            rows[6].starts_with("   -1") && rows[6].ends_with('1'),
            "{text}"
        );
    }
}
