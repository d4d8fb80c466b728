//! The one plotting layer: every chart fuzzynav writes (the paper figure, the suite's success
//! chart, the tuner's convergence plot, the control surface) is drawn here with plotters, so
//! they share one font, one bitmap set-up and one PNG encoder, and the simulation and fuzzy
//! layers need no plotting dependency.
//!
//! Bitmaps are drawn by plotters' bitmap backend into an RGB buffer that `image` (already a
//! dependency) encodes, so plotters brings no second `image` version; text is rasterised by
//! ab_glyph from egui's bundled Ubuntu-Light font (`epaint_default_fonts`, already built for the
//! window), so no system font or font file is needed.

pub mod convergence;
pub mod figure;
pub mod suite_chart;
pub mod surface_chart;

use std::path::Path;

use plotters::backend::RGBPixel;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The font family every chart's text names; [`register_font`] binds it to the bundled font
/// (SVG viewers substitute their own sans-serif).
pub(crate) const FONT: &str = "sans-serif";

/// The drawing area of an RGB bitmap, what the PNG charts draw on.
pub(crate) type Bitmap<'a> = DrawingArea<BitMapBackend<'a, RGBPixel>, Shift>;

/// Why a chart could not be drawn or written. Each carries the name of what was drawn
/// ("chart", "figure", "surface") so that one error type words every chart's failure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The embedded font could not be loaded.
    #[error("the {0} font could not be loaded")]
    Font(&'static str),
    /// Plotters failed while drawing.
    #[error("drawing the {0}: {1}")]
    Draw(&'static str, String),
    /// PNG encoding failed.
    #[error("encoding the {0}: {1}")]
    Encode(&'static str, #[source] image::ImageError),
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] fuzzynav_files::WriteError),
}

impl PlotError {
    /// A plotters failure while drawing `subject`: plotters' errors are generic over the
    /// backend, so they are kept as text.
    pub fn drawing(subject: &'static str, error: impl std::fmt::Display) -> PlotError {
        PlotError::Draw(subject, error.to_string())
    }
}

/// Binds [`FONT`] to the bundled Ubuntu-Light, before anything draws text (registering again
/// is harmless, so every chart calls it).
pub(crate) fn register_font(subject: &'static str) -> Result<(), PlotError> {
    plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
        .map_err(|_| PlotError::Font(subject))
}

/// The RGB pixels (row-major, white background) of what `draw` puts on a `size` bitmap, with
/// the font registered, and what `draw` returned: the set-up every PNG chart shares.
pub(crate) fn bitmap<T, E: From<PlotError>>(
    subject: &'static str,
    size: (u32, u32),
    draw: impl FnOnce(&Bitmap<'_>) -> Result<T, E>,
) -> Result<(Vec<u8>, T), E> {
    register_font(subject)?;
    let (width, height) = size;
    let mut pixels = vec![255u8; width as usize * height as usize * 3];
    let drawn = {
        let failed = |e: &dyn std::fmt::Display| E::from(PlotError::drawing(subject, e));
        let backend = BitMapBackend::<RGBPixel>::with_buffer_and_format(&mut pixels, size)
            .map_err(|e| failed(&e))?;
        let root = backend.into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&e))?;
        let drawn = draw(&root)?;
        root.present().map_err(|e| failed(&e))?;
        drawn
    };
    Ok((pixels, drawn))
}

/// An RGB8 image (row-major, `size` pixels) encoded as PNG: what every bitmap chart produces
/// before it is written.
pub(crate) fn png_from_rgb(pixels: &[u8], size: (u32, u32)) -> Result<Vec<u8>, image::ImageError> {
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(
        pixels,
        size.0,
        size.1,
        image::ExtendedColorType::Rgb8,
    )?;
    Ok(png)
}

/// Encodes `pixels` (`size`, from [`bitmap`]) and writes the PNG at `path` atomically.
pub(crate) fn write_png(
    subject: &'static str,
    pixels: &[u8],
    size: (u32, u32),
    path: &Path,
) -> Result<(), PlotError> {
    let png = png_from_rgb(pixels, size).map_err(|e| PlotError::Encode(subject, e))?;
    fuzzynav_files::write_atomically(path, &png)?;
    Ok(())
}

/// The series legend in the upper right corner, on a translucent white box with a black
/// border: how the suite chart and the convergence plot show theirs.
pub(crate) fn draw_boxed_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, 18))
        .draw()
}
