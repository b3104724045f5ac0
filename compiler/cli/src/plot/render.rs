//! One picture of `fcl plot`, drawn on SVG or PNG: the drawing code is generic over the
//! plotters backend, so both formats show the same thing.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::common::plot::{PlotError, register_embedded_font};

use super::surface::{Curve, Surface};
use super::terms::VariablePlot;

/// Pixel size of every picture.
const SIZE: (u32, u32) = (900, 600);

/// The picture format of `fcl plot`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Scalable vector graphics (text stays text; for docs and the web).
    Svg,
    /// A 900 × 600 bitmap.
    Png,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

/// What one file shows.
pub enum Picture {
    /// A variable's terms.
    Terms(VariablePlot),
    /// An output over two inputs.
    Surface(Surface),
    /// An output over the one input.
    Curve(Curve),
}

impl Picture {
    /// The file name without extension.
    pub fn stem(&self) -> &str {
        match self {
            Picture::Terms(p) => &p.stem,
            Picture::Surface(s) => &s.stem,
            Picture::Curve(c) => &c.stem,
        }
    }

    /// Draws on any backend.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        match self {
            Picture::Terms(p) => super::terms::draw(root, p),
            Picture::Surface(s) => super::surface::draw(root, s),
            Picture::Curve(c) => super::surface::draw_curve(root, c),
        }
    }

    /// The file's bytes in `format`.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, PlotError> {
        register_embedded_font();
        match format {
            Format::Svg => {
                let mut svg = String::new();
                {
                    let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                    self.draw(&root)?;
                }
                Ok(svg.into_bytes())
            }
            Format::Png => {
                let (w, h) = SIZE;
                let mut rgb = vec![0u8; (w * h * 3) as usize];
                {
                    let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
                    self.draw(&root)?;
                }
                let image = image::RgbImage::from_raw(w, h, rgb)
                    .ok_or_else(|| PlotError("bitmap of the wrong size".into()))?;
                let mut png = std::io::Cursor::new(Vec::new());
                image
                    .write_to(&mut png, image::ImageFormat::Png)
                    .map_err(|e| PlotError(e.to_string()))?;
                Ok(png.into_inner())
            }
        }
    }
}

/// A plotters error as a [`PlotError`].
pub fn err(e: &dyn std::fmt::Display) -> PlotError {
    PlotError(e.to_string())
}
