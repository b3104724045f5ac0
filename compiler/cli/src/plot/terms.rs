//! Membership-function plots: one per variable, every term a named, coloured line over
//! the variable's range, the range's ends marked by dashed lines.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use fcl_runtime::fuzzy::{NamedTerm, TermContext};

use crate::common::plot::{FONT_FAMILY, PlotError};

use super::render::err;

/// One variable to draw.
pub struct VariablePlot {
    /// The file name without extension.
    pub stem: String,
    /// The caption (`block: variable (input)`).
    pub title: String,
    /// The variable's name, for the x axis.
    pub name: String,
    /// Its range's lower end.
    pub min: f64,
    /// Its range's upper end.
    pub max: f64,
    /// Its terms.
    pub terms: Vec<NamedTerm>,
}

/// A qualitative palette (matplotlib's tab10, MATLAB-like), distinct for up to ten terms.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
];

/// Samples per term line: enough that every breakpoint of a partition looks sharp.
const SAMPLES: usize = 301;

/// The top of the y axis: room above 1 for the term names.
const Y_TOP: f64 = 1.15;

/// The sampled points of `term` over `[min, max]` (points the term cannot give without
/// other variables' values are left out).
fn samples(term: &NamedTerm, min: f64, max: f64) -> Vec<(f64, f64)> {
    (0..SAMPLES)
        .map(|k| {
            let x = min + (max - min) * k as f64 / (SAMPLES - 1) as f64;
            (x, term.membership(x, TermContext::EMPTY))
        })
        .filter(|(_, y)| y.is_finite())
        .collect()
}

/// Where a term's name goes: above the middle of its highest plateau.
fn label_at(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let top = points.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let first = points.iter().position(|p| p.1 >= top - 1e-9)?;
    let last = points.iter().rposition(|p| p.1 >= top - 1e-9)?;
    Some(((points[first].0 + points[last].0) / 2.0, top))
}

/// Draws `plot` on `root`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &VariablePlot,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let span = (plot.max - plot.min).abs().max(f64::EPSILON);
    let pad = 0.04 * span;
    let mut chart = ChartBuilder::on(root)
        .caption(&plot.title, (FONT_FAMILY, 22))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d((plot.min - pad)..(plot.max + pad), -0.02..Y_TOP)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(format!(
            "{}  (range [{}, {}])",
            plot.name, plot.min, plot.max
        ))
        .y_desc("degree of membership")
        .label_style((FONT_FAMILY, 15))
        .light_line_style(RGBColor(0xee, 0xee, 0xee))
        .draw()
        .map_err(|e| err(&e))?;
    let edge = ShapeStyle::from(&BLACK.mix(0.6)).stroke_width(1);
    for x in [plot.min, plot.max] {
        chart
            .draw_series(DashedLineSeries::new([(x, -0.02), (x, Y_TOP)], 6, 4, edge))
            .map_err(|e| err(&e))?;
    }
    for (i, term) in plot.terms.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let points = samples(term, plot.min, plot.max);
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(3),
            ))
            .map_err(|e| err(&e))?;
        // The name above the peak, in the line's colour: no legend to cover the data.
        if let Some((x, y)) = label_at(&points) {
            let x = x.clamp(plot.min + 0.03 * span, plot.max - 0.03 * span);
            let style = (FONT_FAMILY, 16)
                .into_font()
                .color(&colour)
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            let label = Text::new(term.name.clone(), (x, y + 0.02), style);
            chart
                .draw_series(std::iter::once(label))
                .map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))
}
