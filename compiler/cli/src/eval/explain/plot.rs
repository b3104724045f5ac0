//! `--plot DIR`: one SVG per output per point, `<block>_<output>_point<N>.svg`: each
//! activated term as implied (clipped or scaled) in its own Okabe–Ito colour, the
//! aggregate shaded, the value as a vertical line.

use std::path::Path;

use plotters::prelude::*;

use fcl_runtime::fuzzy::TermContext;
use fcl_runtime::fuzzy::engine::OutputExplanation;

use super::{Point, plan, short};
use crate::common::output::file_name_part;
use crate::common::plot::{COLOURS, Chart, FONT_FAMILY, PlotError, register_embedded_font};
use crate::common::stderr::Failure;

/// Pixel size of every picture.
const SIZE: (u32, u32) = (900, 560);

/// Samples per implied term line.
const SAMPLES: usize = 401;

/// Draws every output of every point into `dir`; returns how many files were written.
pub fn write_all(dir: &Path, model: &Path, points: &[Point<'_>]) -> Result<usize, Failure> {
    let mut names = Vec::new();
    let mut pictures = Vec::new();
    for p in points {
        for (o, x) in p.explanation.outputs.iter().enumerate() {
            names.push(format!(
                "{}_{}_point{}.svg",
                file_name_part(&p.system.name),
                file_name_part(&p.system.outputs[o].name),
                p.number
            ));
            pictures.push(draw(p, o, x).map_err(|e| e.to_string())?);
        }
    }
    let planned = plan(dir, model, &names)?;
    for (svg, destination) in pictures.iter().zip(&planned) {
        destination.write(svg.as_bytes())?;
    }
    Ok(planned.len())
}

/// A plotters error as a [`PlotError`].
fn err(e: &dyn std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}

/// One output at one point as SVG text.
fn draw(p: &Point<'_>, o: usize, x: &OutputExplanation) -> Result<String, PlotError> {
    register_embedded_font();
    let var = &p.system.outputs[o];
    let (lo, hi) = (var.min, var.max);
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(PlotError(format!(
            "output `{}` has no finite range",
            var.name
        )));
    }
    let title = title(p, o, x);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let pad = 0.03 * (hi - lo);
        let mut chart = ChartBuilder::on(&root)
            .caption(&title, (FONT_FAMILY, 18))
            .margin(16)
            .x_label_area_size(46)
            .y_label_area_size(56)
            .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..1.12)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(var.name.as_str())
            .y_desc("degree of membership")
            .label_style((FONT_FAMILY, 14))
            .light_line_style(RGBColor(0xee, 0xee, 0xee))
            .draw()
            .map_err(|e| err(&e))?;
        if let Some(aggregate) = &x.aggregate {
            let points: Vec<(f64, f64)> = aggregate.points.iter().map(|b| (b.x, b.mu)).collect();
            draw_aggregate(&mut chart, points, lo, hi)?;
        }
        draw_activated(&mut chart, p, o, x)?;
        if x.value.is_finite() && x.value >= lo - pad && x.value <= hi + pad {
            let v = x.value;
            chart
                .draw_series(LineSeries::new(
                    [(v, 0.0), (v, 1.05)],
                    BLACK.stroke_width(2),
                ))
                .map_err(|e| err(&e))?
                .label(format!("{} = {}", var.name, short(v)))
                .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font((FONT_FAMILY, 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// The picture's caption: system, output and its value (marked when it is the DEFAULT),
/// the point's number and its inputs.
fn title(p: &Point<'_>, o: usize, x: &OutputExplanation) -> String {
    let inputs: Vec<String> = p
        .system
        .inputs
        .iter()
        .zip(&p.explanation.inputs)
        .map(|(v, &x)| format!("{} = {}", v.name, short(x)))
        .collect();
    format!(
        "{}: {} = {}{} at point {} ({})",
        p.system.name,
        p.system.outputs[o].name,
        short(x.value),
        if x.default.is_some() {
            " (DEFAULT)"
        } else {
            ""
        },
        p.number,
        inputs.join(", ")
    )
}

/// The aggregate's breakpoints `points` as a shaded area over the axis (from `lo` to
/// `hi` when it has none) with its outline.
fn draw_aggregate(
    chart: &mut Chart<'_, '_>,
    points: Vec<(f64, f64)>,
    lo: f64,
    hi: f64,
) -> Result<(), PlotError> {
    let fill = RGBColor(0x99, 0x99, 0x99).mix(0.35);
    let first = points.first().map_or(lo, |p| p.0);
    let last = points.last().map_or(hi, |p| p.0);
    let mut area = points.clone();
    area.extend([(last, 0.0), (first, 0.0)]);
    chart
        .draw_series(std::iter::once(Polygon::new(area, fill.filled())))
        .map_err(|e| err(&e))?
        .label("aggregate")
        .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 18, y + 6)], fill.filled()));
    chart
        .draw_series(LineSeries::new(points, BLACK.mix(0.5).stroke_width(1)))
        .map_err(|e| err(&e))?;
    Ok(())
}

/// Each activated term of output `o` as implied by its rule's degree, sampled over the
/// output's range, coloured by term (so one term activated by several rules keeps its
/// colour) and labelled with its degree and rule.
fn draw_activated(
    chart: &mut Chart<'_, '_>,
    p: &Point<'_>,
    o: usize,
    x: &OutputExplanation,
) -> Result<(), PlotError> {
    let var = &p.system.outputs[o];
    let (lo, hi) = (var.min, var.max);
    for (k, a) in x.activated.iter().enumerate() {
        let first = x
            .activated
            .iter()
            .position(|b| b.term == a.term)
            .unwrap_or(k);
        let colour = COLOURS[(1 + distinct_before(x, first)) % COLOURS.len()];
        let term = &var.terms[a.term];
        let line: Vec<(f64, f64)> = (0..SAMPLES)
            .map(|i| {
                let at = lo + (hi - lo) * i as f64 / (SAMPLES - 1) as f64;
                let m = term.membership(at, TermContext::EMPTY);
                let y = a.implication.map_or(m, |imp| imp.compute(m, a.degree));
                (at, y)
            })
            .filter(|(_, y)| y.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(line, colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(format!(
                "{} {} (rule {})",
                term.name,
                short(a.degree),
                a.rule + 1
            ))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2)));
    }
    Ok(())
}

/// How many distinct terms the activated list holds before position `k`.
fn distinct_before(x: &OutputExplanation, k: usize) -> usize {
    let mut seen: Vec<usize> = x.activated[..k].iter().map(|a| a.term).collect();
    seen.sort_unstable();
    seen.dedup();
    seen.len()
}
