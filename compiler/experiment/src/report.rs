//! Results of a grid as text: CSV, JSON, or an aligned table for the terminal.
//!
//! Pure string functions (the binary writes them). Numbers are printed in Rust's shortest
//! round-trip form in CSV and JSON, so files are exact and deterministic; the table rounds
//! for reading.

use std::fmt::Write as _;

use fcl_runtime::metrics::Metrics;

use super::run::{CellLabel, CellResult};

/// The metric columns after `input,speed,mode`, in order: Table 3's three first.
pub fn metric_columns() -> Vec<String> {
    let mut cols: Vec<String> = ["vertical", "pitch", "roll", "weighted_vertical", "vdv"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for name in [
        "deflection_rms",
        "deflection_peak",
        "tyre_load_rms",
        "tyre_load_ratio",
        "force_rms",
        "force_peak",
    ] {
        for wheel in 1..=4 {
            cols.push(format!("{name}_{wheel}"));
        }
    }
    cols
}

/// The metric values in [`metric_columns`] order.
pub fn metric_values(m: &Metrics) -> Vec<f64> {
    let mut v = vec![
        m.vertical_accel_rms,
        m.pitch_accel_rms,
        m.roll_accel_rms,
        m.weighted_vertical_accel_rms,
        m.vdv,
    ];
    let per_corner: [fn(&fcl_runtime::metrics::CornerMetrics) -> f64; 6] = [
        |c| c.deflection_rms,
        |c| c.deflection_peak,
        |c| c.tyre_load_rms,
        |c| c.tyre_load_ratio,
        |c| c.force_rms,
        |c| c.force_peak,
    ];
    for f in per_corner {
        v.extend(m.corners.iter().map(f));
    }
    v
}

/// `input,speed,mode,vertical,pitch,roll,...,experiment,road` with one row per successful
/// cell, in order. `input` is the kind of road (white_noise, sinusoidal, pulse, ...), as
/// Table 3 names its rows; the last two columns name the EXPERIMENT and ROAD blocks, so
/// that two roads of one kind stay apart.
/// Units: m/s² (vertical), rad/s² (pitch, roll), m/s^1.75 (vdv), m, N, speeds in m/s.
pub fn csv(results: &[CellResult]) -> String {
    let mut out = String::from("input,speed,mode,");
    out.push_str(&metric_columns().join(","));
    out.push_str(",experiment,road\n");
    for r in results {
        let Ok((m, _)) = &r.outcome else { continue };
        let _ = write!(
            out,
            "{},{},{}",
            r.label.input.name(),
            r.label.speed,
            r.label.mode
        );
        for v in metric_values(m) {
            let _ = write!(out, ",{v}");
        }
        let _ = writeln!(out, ",{},{}", r.label.experiment, r.label.road);
    }
    out
}

/// A JSON array with one object per cell: its label, and either `metrics` or `error`.
pub fn json(results: &[CellResult]) -> String {
    let cols = metric_columns();
    let rows: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let mut obj = label_json(&r.label);
            match &r.outcome {
                Ok((m, _)) => {
                    let metrics: serde_json::Map<String, serde_json::Value> = cols
                        .iter()
                        .cloned()
                        .zip(metric_values(m).into_iter().map(serde_json::Value::from))
                        .collect();
                    obj.insert("metrics".into(), metrics.into());
                }
                Err(e) => {
                    obj.insert("error".into(), e.to_string().into());
                }
            }
            serde_json::Value::Object(obj)
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&rows).unwrap_or_else(|_| "[]".into());
    s.push('\n');
    s
}

fn label_json(l: &CellLabel) -> serde_json::Map<String, serde_json::Value> {
    let mut obj = serde_json::Map::new();
    obj.insert("experiment".into(), l.experiment.clone().into());
    obj.insert("input".into(), l.input.name().into());
    obj.insert("road".into(), l.road.clone().into());
    obj.insert("speed".into(), l.speed.into());
    obj.insert("mode".into(), l.mode.clone().into());
    obj
}

/// An aligned table of the main metrics, for a terminal. The label columns are as wide as
/// their longest entry, so long block or controller names never shift the numbers.
pub fn table(results: &[CellResult]) -> String {
    let width = |header: &str, field: fn(&CellLabel) -> String| {
        results
            .iter()
            .map(|r| field(&r.label).chars().count())
            .chain(std::iter::once(header.len()))
            .max()
            .unwrap_or(header.len())
    };
    let we = width("experiment", |l| l.experiment.clone());
    let wr = width("road", |l| l.road.clone());
    let ws = width("m/s", |l| l.speed.to_string());
    let wm = width("mode", |l| l.mode.clone());
    let mut out = String::new();
    for units in [
        [
            "experiment",
            "road",
            "m/s",
            "mode",
            "vert RMS",
            "pitch RMS",
            "roll RMS",
            "defl RMS",
            "tyre RMS",
            "force RMS",
        ],
        [
            "", "", "", "", "m/s^2", "rad/s^2", "rad/s^2", "mm, max", "/static", "N, max",
        ],
    ] {
        let [e, r, v, m, rest @ ..] = units;
        let _ = write!(out, "{e:<we$} {r:<wr$} {v:>ws$} {m:<wm$}");
        for h in rest {
            let _ = write!(out, " {h:>9}");
        }
        out.push('\n');
    }
    for r in results {
        let l = &r.label;
        let _ = write!(
            out,
            "{:<we$} {:<wr$} {:>ws$} {:<wm$} ",
            l.experiment, l.road, l.speed, l.mode
        );
        match &r.outcome {
            Ok((m, _)) => {
                let max = |f: fn(&fcl_runtime::metrics::CornerMetrics) -> f64| {
                    m.corners.iter().map(f).fold(0.0, f64::max)
                };
                let _ = writeln!(
                    out,
                    "{:>9.4} {:>9.4} {:>9.4} {:>9.2} {:>9.3} {:>9.1}",
                    m.vertical_accel_rms,
                    m.pitch_accel_rms,
                    m.roll_accel_rms,
                    1e3 * max(|c| c.deflection_rms),
                    max(|c| c.tyre_load_ratio),
                    max(|c| c.force_rms)
                );
            }
            Err(e) => {
                let _ = writeln!(out, "failed: {e}");
            }
        }
    }
    out.push_str(TABLE_NOTE);
    out
}

/// What the columns of [`table`] are, printed under it.
pub const TABLE_NOTE: &str = "\
RMS over the run after the discarded transient (peaks: --format csv or json). defl, tyre
and force: the largest of the four corners' RMS; tyre: the dynamic tyre load over the
static load (above about 1/3 the wheel often unloads).
";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RoadKind;
    use fcl_runtime::sim::{History, SimError};

    fn cell(mode: &str, outcome: Result<(Metrics, Option<History>), SimError>) -> CellResult {
        CellResult {
            label: CellLabel {
                experiment: "e".into(),
                input: RoadKind::WhiteNoise,
                road: "rough".into(),
                speed: 20.0,
                mode: mode.into(),
            },
            outcome,
        }
    }

    #[test]
    fn long_names_widen_their_column_and_the_numbers_stay_aligned() {
        let results = [
            cell("passive", Ok((Metrics::default(), None))),
            cell(
                "a_very_long_controller_name",
                Ok((Metrics::default(), None)),
            ),
        ];
        let text = table(&results);
        let lines: Vec<&str> = text.lines().collect();
        let (rows, note) = lines.split_at(4);
        assert_eq!(note.join("\n") + "\n", TABLE_NOTE, "{text}");
        let end = |line: &str, word: &str| line.find(word).map(|at| at + word.len());
        let header = end(rows[0], "vert RMS").expect("the header names the column");
        assert_eq!(end(rows[2], "0.0000"), Some(header), "{text}");
        assert_eq!(end(rows[3], "0.0000"), Some(header), "{text}");
        assert!(rows.iter().all(|l| l.len() == rows[0].len()), "{text}");
        assert_eq!(
            rows[0].matches(" RMS").count(),
            6,
            "every metric says RMS: {text}"
        );
    }
}
