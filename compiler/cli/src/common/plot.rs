//! Time-history plots as SVG text (the analogues of the paper's Figs 6–14).
//!
//! Rendering goes to a `String`; the caller decides where it is written (atomically), so
//! the library stays free of I/O. plotters lays out text with a font it must be given:
//! DejaVu Sans Mono is embedded (`plot/DejaVuSansMono.ttf`, Bitstream Vera licence in
//! `plot/LICENSE-DejaVu.txt`) and registered on first use, so plots do not depend on the
//! fonts installed on the machine.

use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// The embedded font, registered under this family name (by [`register_embedded_font`]).
pub const FONT_FAMILY: &str = "sans-serif";
static FONT: &[u8] = include_bytes!("plot/DejaVuSansMono.ttf");
static REGISTER: Once = Once::new();

/// Registers the embedded font under [`FONT_FAMILY`], once per process, so that every
/// plot (time histories, `fcl plot`) lays out text the same on every machine.
pub fn register_embedded_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font checked in with the source; failure here
        // would show up as a text-layout error when drawing, which is reported, not a panic.
        let _ = register_font(FONT_FAMILY, FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// A line through the points, with the series' marker every so often along it, so
    /// that overlapping lines can still be told apart.
    Line,
    /// The series' marker at every point, no line.
    Points,
}

/// One series of a plot.
#[derive(Clone, Debug)]
pub struct Series<'a> {
    /// Legend text.
    pub label: &'a str,
    /// `(x, y)` points in x order.
    pub points: &'a [(f64, f64)],
    /// Line or points.
    pub mark: Mark,
}

impl<'a> Series<'a> {
    /// A line through `points`.
    pub fn line(label: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            label,
            points,
            mark: Mark::Line,
        }
    }

    /// A marker at each of `points`.
    pub fn points(label: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            label,
            points,
            mark: Mark::Points,
        }
    }
}

/// A plot with a title, axis labels, a legend beside the data and, optionally, a panel
/// of differences under it.
#[derive(Clone, Debug)]
pub struct Figure<'a> {
    /// The caption above the plot.
    pub title: &'a str,
    /// The x axis label, with its unit.
    pub x_label: &'a str,
    /// The y axis label, with its unit.
    pub y_label: &'a str,
    /// The series, drawn in order (later ones on top), each in its own colour and marker.
    pub series: Vec<Series<'a>>,
    /// `Some(k)`: a second panel shows every series after `k` minus series `k` (linearly
    /// interpolated at the same x), for traces that overlap in the main panel.
    pub difference_from: Option<usize>,
}

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError(pub String);

impl std::fmt::Display for PlotError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot draw plot: {}", self.0)
    }
}

impl std::error::Error for PlotError {}

/// The Okabe–Ito colours (told apart with every common colour-vision deficiency), yellow
/// left out as too pale on white; series `i` takes colour `i`.
pub const COLOURS: [RGBColor; 7] = [
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xd5, 0x5e, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x56, 0xb4, 0xe9),
];

/// Marker shapes; series `i` takes shape `i`, so print in grey still tells them apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Shape {
    Circle,
    Triangle,
    Square,
    Cross,
}

const SHAPES: [Shape; 4] = [Shape::Circle, Shape::Triangle, Shape::Square, Shape::Cross];

/// Markers along a line (they are offset per series so that they do not coincide).
const MARKERS_PER_LINE: usize = 12;

/// Width of the legend column right of the data (px).
const LEGEND_WIDTH: u32 = 210;

/// The colour and shape of series `i`.
fn style_of(i: usize) -> (RGBColor, Shape) {
    (COLOURS[i % COLOURS.len()], SHAPES[i % SHAPES.len()])
}

/// The chart of one panel (or picture) with `f64` axes, drawn as SVG.
pub(crate) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws a marker of `shape` at each of `points` on `chart`.
fn draw_markers(
    chart: &mut Chart<'_, '_>,
    points: Vec<(f64, f64)>,
    shape: Shape,
    colour: RGBColor,
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
    let fill = colour.filled();
    let points = points.into_iter();
    match shape {
        Shape::Circle => chart
            .draw_series(points.map(|p| EmptyElement::at(p) + Circle::new((0, 0), 4, fill)))
            .map(|_| ()),
        Shape::Triangle => chart
            .draw_series(points.map(|p| EmptyElement::at(p) + TriangleMarker::new((0, 0), 5, fill)))
            .map(|_| ()),
        Shape::Square => chart
            .draw_series(
                points.map(|p| EmptyElement::at(p) + Rectangle::new([(-3, -3), (3, 3)], fill)),
            )
            .map(|_| ()),
        Shape::Cross => chart
            .draw_series(
                points.map(|p| EmptyElement::at(p) + Cross::new((0, 0), 4, colour.stroke_width(2))),
            )
            .map(|_| ()),
    }
    .map_err(|e| err(&e))
}

/// Draws a marker of `shape` at the pixel `at` of `area` (the legend's).
fn draw_legend_marker(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    at: (i32, i32),
    shape: Shape,
    colour: RGBColor,
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
    let fill = colour.filled();
    match shape {
        Shape::Circle => area.draw(&(EmptyElement::at(at) + Circle::new((0, 0), 4, fill))),
        Shape::Triangle => {
            area.draw(&(EmptyElement::at(at) + TriangleMarker::new((0, 0), 5, fill)))
        }
        Shape::Square => {
            area.draw(&(EmptyElement::at(at) + Rectangle::new([(-3, -3), (3, 3)], fill)))
        }
        Shape::Cross => {
            area.draw(&(EmptyElement::at(at) + Cross::new((0, 0), 4, colour.stroke_width(2))))
        }
    }
    .map_err(|e| err(&e))
}

/// The finite points of a series.
fn finite(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

/// `series` minus `reference`, the reference linearly interpolated at each x of `series`
/// (points outside the reference's x range are left out).
fn difference(series: &[(f64, f64)], reference: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let reference: Vec<(f64, f64)> = finite(reference).collect();
    finite(series)
        .filter_map(|(x, y)| {
            let after = reference.partition_point(|p| p.0 < x);
            let (x1, y1) = *reference.get(after)?;
            if x1 == x {
                return Some((x, y - y1));
            }
            let (x0, y0) = *reference.get(after.checked_sub(1)?)?;
            Some((x, y - (y0 + (y1 - y0) * (x - x0) / (x1 - x0))))
        })
        .collect()
}

/// Draws `series` into one chart on `area`; returns nothing but errors.
fn draw_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    series: &[(usize, Series<'_>)],
    x_label: &str,
    y_label: &str,
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
    let (x_range, y_range) = ranges(series.iter().map(|(_, s)| s));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT_FAMILY, 12))
        .draw()
        .map_err(|e| err(&e))?;
    for (n, (i, s)) in series.iter().enumerate() {
        let (colour, shape) = style_of(*i);
        let points: Vec<(f64, f64)> = finite(s.points).collect();
        let marked: Vec<(f64, f64)> = match s.mark {
            Mark::Points => points.clone(),
            Mark::Line => {
                let every = (points.len() / MARKERS_PER_LINE).max(1);
                let offset = (n * every) / series.len().max(1);
                points.iter().copied().skip(offset).step_by(every).collect()
            }
        };
        if s.mark == Mark::Line {
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(1)))
                .map_err(|e| err(&e))?;
        }
        draw_markers(&mut chart, marked, shape, colour)?;
    }
    Ok(())
}

/// Draws the legend, one entry per series, into the column `area`.
fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    series: &[Series<'_>],
) -> Result<(), PlotError> {
    let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
    for (i, s) in series.iter().enumerate() {
        let (colour, shape) = style_of(i);
        let y = 40 + 22 * i as i32;
        if s.mark == Mark::Line {
            area.draw(&PathElement::new([(8, y), (36, y)], colour.stroke_width(2)))
                .map_err(|e| err(&e))?;
        }
        draw_legend_marker(area, (22, y), shape, colour)?;
        area.draw(&Text::new(
            s.label.to_string(),
            (44, y - 7),
            (FONT_FAMILY, 12).into_font(),
        ))
        .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// Renders `figure` as an SVG document of `width` × `height` pixels: the data on the left,
/// the legend in a column on the right (never over the data), and the difference panel
/// under the data when asked for. Non-finite points are skipped (they would break the
/// axis range); an empty figure gets unit axes.
pub fn render_svg(figure: &Figure<'_>, width: u32, height: u32) -> Result<String, PlotError> {
    register_embedded_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let body = root
            .titled(figure.title, (FONT_FAMILY, 16))
            .map_err(|e| err(&e))?;
        let (data, legend) = body.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
        let numbered: Vec<(usize, Series<'_>)> =
            figure.series.iter().cloned().enumerate().collect();
        let reference = figure
            .difference_from
            .filter(|&k| k + 1 < figure.series.len());
        match reference {
            None => draw_panel(&data, &numbered, figure.x_label, figure.y_label)?,
            Some(k) => {
                let (main, lower) = data.split_vertically(data.dim_in_pixel().1 * 3 / 5);
                draw_panel(&main, &numbered, "", figure.y_label)?;
                let differences: Vec<Vec<(f64, f64)>> = figure.series[k + 1..]
                    .iter()
                    .map(|s| difference(s.points, figure.series[k].points))
                    .collect();
                let panel: Vec<(usize, Series<'_>)> = differences
                    .iter()
                    .enumerate()
                    .map(|(j, points)| {
                        (
                            k + 1 + j,
                            Series::line(figure.series[k + 1 + j].label, points),
                        )
                    })
                    .collect();
                let y_label = format!("minus {}", figure.series[k].label);
                draw_panel(&lower, &panel, figure.x_label, &y_label)?;
            }
        }
        draw_legend(&legend, &figure.series)?;
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// Axis ranges covering every finite point, with a little headroom on y.
fn ranges<'s, 'a: 's>(series: impl Iterator<Item = &'s Series<'a>>) -> ((f64, f64), (f64, f64)) {
    let finite = series.flat_map(|s| finite(s.points));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in finite {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return ((0.0, 1.0), (0.0, 1.0));
    }
    let widen = |lo: f64, hi: f64, pad: f64| {
        if hi > lo {
            let d = (hi - lo) * pad;
            (lo - d, hi + d)
        } else {
            (lo - 1.0, hi + 1.0)
        }
    };
    (widen(x0, x1, 0.0), widen(y0, y1, 0.05))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_lines_labels_and_legend() {
        let a: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 * 0.1, (i as f64).sin()))
            .collect();
        let b: Vec<(f64, f64)> = vec![(0.0, 0.0), (f64::NAN, 1.0), (4.9, 0.5)];
        let fig = Figure {
            title: "body vertical acceleration",
            x_label: "t (s)",
            y_label: "m/s^2",
            series: vec![Series::line("passive", &a), Series::line("fuzzy_pid", &b)],
            difference_from: None,
        };
        let svg = render_svg(&fig, 640, 400).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        assert!(svg.contains("body vertical acceleration"));
        assert!(svg.contains("fuzzy_pid"));
        assert!(svg.contains("<polyline"));
        // The legend is right of the data: its labels start beyond the plotting width.
        let label_x = |label: &str| -> f64 {
            let at = svg
                .find(&format!("\n{label}\n</text>"))
                .unwrap_or_else(|| panic!("{label} is not drawn: {svg}"));
            let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
            let x = tag.split("x=\"").nth(1).unwrap().split('"').next().unwrap();
            x.parse().unwrap()
        };
        assert!(label_x("passive") > f64::from(640 - LEGEND_WIDTH), "{svg}");
    }

    #[test]
    fn differences_interpolate_the_reference() {
        let reference = [(0.0, 0.0), (1.0, 10.0), (2.0, 20.0)];
        let series = [(0.5, 6.0), (1.0, 10.0), (3.0, 1.0)];
        assert_eq!(difference(&series, &reference), [(0.5, 1.0), (1.0, 0.0)]);
    }

    #[test]
    fn a_difference_panel_is_drawn_under_the_data() {
        let a: Vec<(f64, f64)> = (0..100)
            .map(|i| (f64::from(i), f64::from(i).sin()))
            .collect();
        let b: Vec<(f64, f64)> = a.iter().map(|&(x, y)| (x, y + 0.01)).collect();
        let fig = Figure {
            title: "t",
            x_label: "time (s)",
            y_label: "m/s^2",
            series: vec![Series::line("pid", &a), Series::line("fuzzy", &b)],
            difference_from: Some(0),
        };
        let svg = render_svg(&fig, 640, 500).unwrap();
        assert!(svg.contains("minus pid"), "{svg}");
        assert!(
            svg.matches("time (s)").count() == 1,
            "one x label, under the lower panel"
        );
    }

    #[test]
    fn empty_figure_still_renders() {
        let fig = Figure {
            title: "nothing",
            x_label: "x",
            y_label: "y",
            series: vec![],
            difference_from: None,
        };
        assert!(render_svg(&fig, 200, 100).unwrap().contains("nothing"));
    }
}
