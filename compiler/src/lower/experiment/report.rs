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

/// An aligned table of the main metrics, for a terminal.
pub fn table(results: &[CellResult]) -> String {
    let mut out = format!(
        "{:<20} {:<14} {:>6} {:<12} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
        "experiment",
        "road",
        "m/s",
        "mode",
        "vertical",
        "pitch",
        "roll",
        "defl_max",
        "tyre_max",
        "force_max"
    );
    out.push_str(&format!(
        "{:<20} {:<14} {:>6} {:<12} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
        "", "", "", "", "m/s^2", "rad/s^2", "rad/s^2", "mm", "ratio", "N rms"
    ));
    for r in results {
        let l = &r.label;
        let _ = write!(
            out,
            "{:<20} {:<14} {:>6} {:<12} ",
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
    out
}
