//! Time-history plots as SVG text (the analogues of the paper's Figs 6–14).
//!
//! Rendering goes to a `String`; the caller decides where it is written (atomically), so
//! the library stays free of I/O. plotters lays out text with a font it must be given:
//! DejaVu Sans Mono is embedded (`plot/DejaVuSansMono.ttf`, Bitstream Vera licence in
//! `plot/LICENSE-DejaVu.txt`) and registered on first use, so plots do not depend on the
//! fonts installed on the machine.

use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// The embedded font, registered under this family name.
const FONT_FAMILY: &str = "sans-serif";
static FONT: &[u8] = include_bytes!("plot/DejaVuSansMono.ttf");
static REGISTER: Once = Once::new();

/// One line of a plot.
#[derive(Clone, Debug)]
pub struct Series<'a> {
    /// Legend text.
    pub label: &'a str,
    /// `(x, y)` points in x order.
    pub points: &'a [(f64, f64)],
}

/// A line plot with a title, axis labels and a legend.
#[derive(Clone, Debug)]
pub struct Figure<'a> {
    /// The caption above the plot.
    pub title: &'a str,
    /// The x axis label, with its unit.
    pub x_label: &'a str,
    /// The y axis label, with its unit.
    pub y_label: &'a str,
    /// The lines, drawn in order (later ones on top).
    pub series: Vec<Series<'a>>,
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

/// Colours for up to four modes in a fixed order, distinguishable in print.
const COLOURS: [RGBColor; 4] = [
    RGBColor(0x55, 0x55, 0x55),
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0xd6, 0x27, 0x28),
];

/// Renders `figure` as an SVG document of `width` × `height` pixels. Non-finite points are
/// skipped (they would break the axis range); an empty figure gets unit axes.
pub fn render_svg(figure: &Figure<'_>, width: u32, height: u32) -> Result<String, PlotError> {
    REGISTER.call_once(|| {
        // The bytes are a valid TrueType font checked in with the source; failure here
        // would show up as a text-layout error below, which is reported, not a panic.
        let _ = register_font(FONT_FAMILY, FontStyle::Normal, FONT);
    });
    let (x_range, y_range) = ranges(figure);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let err = |e: &dyn std::fmt::Display| PlotError(e.to_string());
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(figure.title, (FONT_FAMILY, 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(figure.x_label)
            .y_desc(figure.y_label)
            .label_style((FONT_FAMILY, 12))
            .draw()
            .map_err(|e| err(&e))?;
        for (i, s) in figure.series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let points = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(1)))
                .map_err(|e| err(&e))?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        if !figure.series.is_empty() {
            chart
                .configure_series_labels()
                .label_font((FONT_FAMILY, 12))
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(svg)
}

/// Axis ranges covering every finite point, with a little headroom on y.
fn ranges(figure: &Figure<'_>) -> ((f64, f64), (f64, f64)) {
    let finite = figure
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in finite {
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
            series: vec![
                Series {
                    label: "passive",
                    points: &a,
                },
                Series {
                    label: "fuzzy_pid",
                    points: &b,
                },
            ],
        };
        let svg = render_svg(&fig, 640, 400).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
        assert!(svg.contains("body vertical acceleration"));
        assert!(svg.contains("fuzzy_pid"));
        assert!(svg.contains("<polyline"));
    }

    #[test]
    fn empty_figure_still_renders() {
        let fig = Figure {
            title: "nothing",
            x_label: "x",
            y_label: "y",
            series: vec![],
        };
        assert!(render_svg(&fig, 200, 100).unwrap().contains("nothing"));
    }
}
