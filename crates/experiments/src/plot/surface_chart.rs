//! The control surface as a PNG chart for `fuzzynav fis surface`: the heat map of a
//! [`Surface`] with its contours, axes and a colour bar. The surface itself is computed by
//! [`crate::surface`], which draws nothing, so the fuzzy layer needs no plotting dependency.

use std::path::Path;

use plotters::prelude::*;

use super::{Bitmap, FONT, PlotError, bitmap, write_png};
use fuzzynav_fuzzy::surface::Surface;

/// What the surface chart calls itself in errors.
const SUBJECT: &str = "surface";

fn draw_error(error: impl std::fmt::Display) -> PlotError {
    PlotError::drawing(SUBJECT, error)
}

/// Draws the heat map with contours, axes and a colour bar, `size` pixels, as RGB.
pub(crate) fn surface_chart_pixels(
    surface: &Surface,
    size: (u32, u32),
    title: &str,
) -> Result<Vec<u8>, PlotError> {
    let (pixels, ()) = bitmap(SUBJECT, size, |root| {
        let (main, bar) = root.split_horizontally(size.0.saturating_sub(130));
        let (x0, x1) = surface.x_range;
        let (y0, y1) = surface.y_range;
        let mut chart = ChartBuilder::on(&main)
            .caption(title, (FONT, 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(surface.names[0].as_str())
            .y_desc(surface.names[1].as_str())
            .axis_desc_style((FONT, 20))
            .label_style((FONT, 16))
            .draw()
            .map_err(draw_error)?;
        let (nx, ny) = surface.samples;
        let (dx, dy) = (
            (x1 - x0) / (nx - 1) as f64 * 0.5,
            (y1 - y0) / (ny - 1) as f64 * 0.5,
        );
        chart
            .draw_series((0..ny).flat_map(|j| {
                (0..nx).map(move |i| {
                    let (x, y) = (surface.x_of(i), surface.y_of(j));
                    let [r, g, b] = surface.colour(surface.at(i, j));
                    Rectangle::new(
                        [
                            ((x - dx).max(x0), (y - dy).max(y0)),
                            ((x + dx).min(x1), (y + dy).min(y1)),
                        ],
                        RGBColor(r, g, b).filled(),
                    )
                })
            }))
            .map_err(draw_error)?;
        for contour in surface.contours(&surface.levels(9)) {
            chart
                .draw_series(contour.segments.iter().map(|[a, b]| {
                    PathElement::new(
                        vec![(a[0], a[1]), (b[0], b[1])],
                        RGBColor(255, 255, 255).mix(0.8).stroke_width(1),
                    )
                }))
                .map_err(draw_error)?;
        }
        draw_colour_bar(surface, &bar).map_err(draw_error)
    })?;
    Ok(pixels)
}

/// The output's colour scale beside the heat map, labelled with the output's range.
fn draw_colour_bar<'a>(
    surface: &Surface,
    area: &'a Bitmap<'_>,
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let (z0, z1) = surface.z_range;
    let mut bar = ChartBuilder::on(area)
        .margin_top(56)
        .margin_bottom(64)
        .margin_right(12)
        .y_label_area_size(70)
        .caption(surface.names[2].as_str(), (FONT, 18))
        .build_cartesian_2d(0.0..1.0, z0..z1)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style((FONT, 14))
        .draw()?;
    let steps = 128;
    bar.draw_series((0..steps).map(|k| {
        let a = z0 + (z1 - z0) * k as f64 / steps as f64;
        let b = z0 + (z1 - z0) * (k + 1) as f64 / steps as f64;
        let [r, g, bl] = surface.colour(0.5 * (a + b));
        Rectangle::new([(0.0, a), (1.0, b)], RGBColor(r, g, bl).filled())
    }))?;
    Ok(())
}

/// Writes the chart of `surface` as a PNG file, atomically.
pub fn write_surface_png(
    surface: &Surface,
    path: &Path,
    size: (u32, u32),
    title: &str,
) -> Result<(), PlotError> {
    let pixels = surface_chart_pixels(surface, size, title)?;
    write_png(SUBJECT, &pixels, size, path)
}
