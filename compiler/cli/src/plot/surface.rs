//! Control surfaces: one output over a pair of inputs as a heat map with contour lines and
//! a colour bar, or over the one input of a one-input system as a curve. The values are
//! the engine's, sampled on a regular grid.

mod contour;

use plotters::coord::Shift;
use plotters::prelude::*;

use fcl_runtime::fuzzy::{Engine, FuzzySystem};

use crate::common::output::file_name_part;
use crate::common::plot::{FONT_FAMILY, PlotError};

use super::render::{Picture, err};
use super::terms::PALETTE;
use super::{GRID, evaluate};

/// An output sampled on a regular grid over two inputs.
pub struct Surface {
    /// The file name without extension.
    pub stem: String,
    /// The caption.
    pub title: String,
    /// The x axis label (the first input).
    pub x_label: String,
    /// The y axis label (the second input).
    pub y_label: String,
    /// The output's name, for the colour bar.
    pub z_label: String,
    /// The x grid, increasing.
    pub xs: Vec<f64>,
    /// The y grid, increasing.
    pub ys: Vec<f64>,
    /// `z[j][i]` is the output at `(xs[i], ys[j])`; NaN where it is undefined.
    pub z: Vec<Vec<f64>>,
}

/// A curve of one output over the one input of a one-input system.
pub struct Curve {
    /// The file name without extension.
    pub stem: String,
    /// The caption.
    pub title: String,
    /// The input's label.
    pub x_label: String,
    /// The output's label.
    pub y_label: String,
    /// The points, in x order.
    pub points: Vec<(f64, f64)>,
}

/// `n` points evenly over `[lo, hi]`.
fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Every surface (or curve) of `system`: per output, one per pair of inputs, the other
/// inputs at their range midpoints.
pub fn surfaces(system: &FuzzySystem, mut engine: Engine, block: &str) -> Vec<Picture> {
    let inputs = &system.inputs;
    let mids: Vec<f64> = inputs.iter().map(|v| (v.min + v.max) / 2.0).collect();
    let mut pictures = Vec::new();
    if inputs.len() == 1 {
        let xs = grid(inputs[0].min, inputs[0].max, 4 * GRID);
        let values: Vec<Vec<f64>> = xs.iter().map(|&x| evaluate(&mut engine, &[x])).collect();
        for (k, output) in system.outputs.iter().enumerate() {
            pictures.push(Picture::Curve(Curve {
                stem: format!("{block}_{}_surface", file_name_part(&output.name)),
                title: format!("{}: {} over {}", system.name, output.name, inputs[0].name),
                x_label: inputs[0].name.clone(),
                y_label: output.name.clone(),
                points: xs.iter().zip(&values).map(|(&x, v)| (x, v[k])).collect(),
            }));
        }
        return pictures;
    }
    for a in 0..inputs.len() {
        for b in a + 1..inputs.len() {
            let xs = grid(inputs[a].min, inputs[a].max, GRID);
            let ys = grid(inputs[b].min, inputs[b].max, GRID);
            let mut point = mids.clone();
            let values: Vec<Vec<Vec<f64>>> = ys
                .iter()
                .map(|&y| {
                    xs.iter()
                        .map(|&x| {
                            point[a] = x;
                            point[b] = y;
                            evaluate(&mut engine, &point)
                        })
                        .collect()
                })
                .collect();
            let others: Vec<String> = (0..inputs.len())
                .filter(|&i| i != a && i != b)
                .map(|i| format!("{} = {}", inputs[i].name, mids[i]))
                .collect();
            for (k, output) in system.outputs.iter().enumerate() {
                let (an, bn) = (&inputs[a].name, &inputs[b].name);
                let out = file_name_part(&output.name);
                let stem = if others.is_empty() {
                    format!("{block}_{out}_surface")
                } else {
                    let (fa, fb) = (file_name_part(an), file_name_part(bn));
                    format!("{block}_{out}_{fa}_{fb}")
                };
                let mut title = format!("{}: {} over {an}, {bn}", system.name, output.name);
                if !others.is_empty() {
                    title.push_str(&format!(" ({})", others.join(", ")));
                }
                pictures.push(Picture::Surface(Surface {
                    stem,
                    title,
                    x_label: an.clone(),
                    y_label: bn.clone(),
                    z_label: output.name.clone(),
                    xs: xs.clone(),
                    ys: ys.clone(),
                    z: values
                        .iter()
                        .map(|row| row.iter().map(|v| v[k]).collect())
                        .collect(),
                }));
            }
        }
    }
    pictures
}

/// A perceptually ordered colour map (viridis, sampled at nine points) at `t` in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 45, 123),
        (59, 82, 139),
        (44, 114, 142),
        (33, 145, 140),
        (40, 174, 128),
        (94, 201, 98),
        (173, 220, 48),
        (253, 231, 37),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The finite extremes of `values` (a unit interval around a constant).
fn extremes(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    }
}

/// Contour levels drawn between the surface's extremes.
const LEVELS: usize = 9;

/// Grid cells `from..to` of row `row` that share one colour (drawn as one rectangle, so
/// that an SVG of a surface with plateaus stays small).
struct Run {
    row: usize,
    from: usize,
    to: usize,
    colour: RGBColor,
}

/// Colour steps of the heat map and of its colour bar.
const STEPS: usize = 64;

/// `t` in [0, 1] moved to the middle of its colour step, so that the heat map shows the
/// colour bar's colours exactly.
fn band(t: f64) -> f64 {
    let k = (t.clamp(0.0, 1.0) * STEPS as f64)
        .floor()
        .min(STEPS as f64 - 1.0);
    (k + 0.5) / STEPS as f64
}

/// The heat map's cells, coloured by the mean of their corners, merged along rows.
fn runs(s: &Surface, zlo: f64, zhi: f64) -> Vec<Run> {
    let mut out: Vec<Run> = Vec::new();
    for j in 0..s.ys.len() - 1 {
        for i in 0..s.xs.len() - 1 {
            let mean = (s.z[j][i] + s.z[j][i + 1] + s.z[j + 1][i] + s.z[j + 1][i + 1]) / 4.0;
            let colour = if mean.is_finite() {
                viridis(band((mean - zlo) / (zhi - zlo)))
            } else {
                WHITE
            };
            match out.last_mut() {
                Some(run) if run.row == j && run.colour == colour => run.to = i + 1,
                _ => out.push(Run {
                    row: j,
                    from: i,
                    to: i + 1,
                    colour,
                }),
            }
        }
    }
    out
}

/// Draws `s` on `root`: the heat map with contour lines left, the colour bar right.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Surface,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (width, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(width.saturating_sub(120));
    let (zlo, zhi) = extremes(s.z.iter().flatten().copied());
    let (x0, x1) = (s.xs[0], s.xs[s.xs.len() - 1]);
    let (y0, y1) = (s.ys[0], s.ys[s.ys.len() - 1]);
    let mut chart = ChartBuilder::on(&main)
        .caption(&s.title, (FONT_FAMILY, 20))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&s.x_label)
        .y_desc(&s.y_label)
        .label_style((FONT_FAMILY, 15))
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(runs(s, zlo, zhi).into_iter().map(|run| {
            Rectangle::new(
                [
                    (s.xs[run.from], s.ys[run.row]),
                    (s.xs[run.to], s.ys[run.row + 1]),
                ],
                run.colour.filled(),
            )
        }))
        .map_err(|e| err(&e))?;
    let style = ShapeStyle::from(&WHITE.mix(0.8)).stroke_width(1);
    for k in 1..=LEVELS {
        let level = zlo + (zhi - zlo) * k as f64 / (LEVELS + 1) as f64;
        let segments = contour::segments(&s.xs, &s.ys, &s.z, level);
        chart
            .draw_series(
                segments
                    .into_iter()
                    .map(|seg| PathElement::new(seg.to_vec(), style)),
            )
            .map_err(|e| err(&e))?;
    }
    colour_bar(&bar, &s.z_label, zlo, zhi)?;
    root.present().map_err(|e| err(&e))
}

/// The colour bar: the map from `lo` to `hi`, ticks right, the output's name above.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    lo: f64,
    hi: f64,
) -> Result<(), PlotError> {
    let mut bar = ChartBuilder::on(area)
        .caption(label, (FONT_FAMILY, 16))
        .margin_top(30)
        .margin_bottom(66)
        .margin_right(8)
        .y_label_area_size(0)
        .right_y_label_area_size(64)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT_FAMILY, 14))
        .draw()
        .map_err(|e| err(&e))?;
    bar.draw_series((0..STEPS).map(|k| {
        let a = lo + (hi - lo) * k as f64 / STEPS as f64;
        let b = lo + (hi - lo) * (k + 1) as f64 / STEPS as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((k as f64 + 0.5) / STEPS as f64).filled(),
        )
    }))
    .map_err(|e| err(&e))?;
    Ok(())
}

/// Draws `c` on `root`.
pub fn draw_curve<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &Curve,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let finite: Vec<(f64, f64)> = c
        .points
        .iter()
        .copied()
        .filter(|p| p.1.is_finite())
        .collect();
    let (lo, hi) = extremes(finite.iter().map(|p| p.1));
    let pad = 0.05 * (hi - lo);
    let (x0, x1) = (c.points[0].0, c.points[c.points.len() - 1].0);
    let mut chart = ChartBuilder::on(root)
        .caption(&c.title, (FONT_FAMILY, 20))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(&c.x_label)
        .y_desc(&c.y_label)
        .label_style((FONT_FAMILY, 15))
        .light_line_style(RGBColor(0xee, 0xee, 0xee))
        .draw()
        .map_err(|e| err(&e))?;
    chart
        .draw_series(LineSeries::new(finite, PALETTE[0].stroke_width(3)))
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
