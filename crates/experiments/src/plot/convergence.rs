//! The tuner's convergence plot: training and validation scores per generation, as a PNG.

use std::path::Path;

use plotters::prelude::*;

use super::suite_chart::{ChartError, SUBJECT, draw_error};
use super::{FONT, bitmap, draw_boxed_legend, write_png};
use crate::tune::GenerationRow;

/// The plot's size in pixels.
pub(crate) const PLOT_SIZE: (u32, u32) = (1200, 700);

/// One plotted line: its legend, its colour and the value it reads from a row.
type Series = (&'static str, RGBColor, fn(&GenerationRow) -> f64);

/// The convergence plot's RGB pixels: best and mean training score and the validation scores
/// of each generation's best and of CMA-ES's mean, generation 0 being the starting controller.
pub(crate) fn convergence_pixels(
    rows: &[GenerationRow],
    title: &str,
) -> Result<Vec<u8>, ChartError> {
    if rows.is_empty() {
        return Err(ChartError::Empty);
    }
    let (pixels, ()) = bitmap(SUBJECT, PLOT_SIZE, |root| {
        let values = rows
            .iter()
            .flat_map(|r| [r.best_train, r.mean_train, r.validation, r.validation_mean])
            .filter(|v| v.is_finite());
        let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        let pad = ((high - low) * 0.08).max(1e-3);
        let last_generation = rows.last().map_or(1, |r| r.generation.max(1));
        let last = last_generation as f64;
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 28).into_font())
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..last, (low - pad)..(high + pad))
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .x_desc("generation (0 = the starting controller)")
            .y_desc("score (lower is better)")
            .axis_desc_style((FONT, 22))
            .label_style((FONT, 18))
            // One label per generation up to 20, then plotters' own spacing; whole numbers only.
            .x_labels((last_generation + 1).min(21))
            .x_label_formatter(&|x| {
                if (x - x.round()).abs() < 1e-9 {
                    format!("{x:.0}")
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|y| format!("{y:.3}"))
            .draw()
            .map_err(draw_error)?;
        let series: [Series; 4] = [
            ("best training score", RGBColor(31, 119, 180), |r| {
                r.best_train
            }),
            ("mean training score", RGBColor(150, 190, 220), |r| {
                r.mean_train
            }),
            (
                "validation score of the best",
                RGBColor(255, 160, 150),
                |r| r.validation,
            ),
            ("validation score of the mean", RGBColor(214, 39, 40), |r| {
                r.validation_mean
            }),
        ];
        for (label, colour, value) in series {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .map(|r| (r.generation as f64, value(r)))
                .collect();
            chart
                .draw_series(LineSeries::new(points.clone(), colour.stroke_width(3)))
                .map_err(draw_error)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
                });
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(draw_error)?;
        }
        draw_boxed_legend(&mut chart).map_err(draw_error)
    })?;
    Ok(pixels)
}

/// Writes the convergence plot as a PNG at `path` (atomically).
pub fn write_convergence_chart(
    rows: &[GenerationRow],
    title: &str,
    path: &Path,
) -> Result<(), ChartError> {
    let pixels = convergence_pixels(rows, title)?;
    Ok(write_png(SUBJECT, &pixels, PLOT_SIZE, path)?)
}
