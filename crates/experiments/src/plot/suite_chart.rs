//! The suite's bar chart: success rate per family, one bar per method, as a PNG.

use std::path::Path;

use plotters::prelude::*;

use super::{FONT, PlotError, bitmap, draw_boxed_legend, write_png};
use crate::batch::suite::SuiteSummaryRow;
use crate::generate::families::Family;
use fuzzynav_nav::Method;

/// The chart's size in pixels.
pub(crate) const CHART_SIZE: (u32, u32) = (1400, 700);

/// Bar colours of the methods, in order (repeating for more methods).
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// What the suite chart and the convergence plot call themselves in errors.
pub(crate) const SUBJECT: &str = "chart";

/// Why the chart was not written.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// Nothing to draw.
    #[error("the chart needs at least one family and one method")]
    Empty,
    /// Drawing, encoding or writing failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// A plotters failure while drawing a chart, for `map_err`.
pub(crate) fn draw_error(error: impl std::fmt::Display) -> ChartError {
    PlotError::drawing(SUBJECT, error).into()
}

/// Success rate (%) of `method` on `family` from the summary rows, `None` without runs.
fn success(rows: &[SuiteSummaryRow], family: Family, method: Method) -> Option<f64> {
    rows.iter()
        .find(|r| r.family == Some(family) && r.method == method)
        .map(|r| 100.0 * r.stats.success_rate())
}

/// Draws the chart of `rows` (from `summarize_suite`) for `families` × `methods` and returns
/// the RGB pixels, row-major, [`CHART_SIZE`].
pub(crate) fn success_chart_pixels(
    rows: &[SuiteSummaryRow],
    families: &[Family],
    methods: &[Method],
) -> Result<Vec<u8>, ChartError> {
    if families.is_empty() || methods.is_empty() {
        return Err(ChartError::Empty);
    }
    let (pixels, ()) = bitmap(SUBJECT, CHART_SIZE, |root| {
        // x in thousandths of a family slot: integer coordinates take a label formatter with
        // key points, f64 ones do not in plotters 0.3.
        let slot = |x: f64| (x * 1000.0).round() as i32;
        let count = families.len() as i32 * 1000;
        let centres: Vec<i32> = (0..families.len()).map(|i| slot(i as f64 + 0.5)).collect();
        // Room above the 100 % bars for the legend, so it never hides a bar.
        const Y_TOP: f64 = 122.0;
        let mut chart = ChartBuilder::on(root)
            .caption("Success rate per navigation family", (FONT, 30).into_font())
            .margin(20)
            .x_label_area_size(60)
            .y_label_area_size(70)
            .build_cartesian_2d((0..count).with_key_points(centres), 0.0f64..Y_TOP)
            .map_err(draw_error)?;
        let name = |x: &i32| {
            let index = (x / 1000) as usize;
            families
                .get(index)
                .map_or(String::new(), |f| f.name().to_string())
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_label_formatter(&name)
            .y_label_formatter(&|y| {
                // The band above 100 % holds the legend, clear of the bars; it has no ticks.
                if *y <= 100.0 {
                    format!("{y:.0}")
                } else {
                    String::new()
                }
            })
            .x_desc("family")
            .y_desc("success rate (%)")
            .axis_desc_style((FONT, 22))
            .label_style((FONT, 18))
            .draw()
            .map_err(draw_error)?;
        let group = 0.8;
        let bar = group / methods.len() as f64;
        for (m, &method) in methods.iter().enumerate() {
            let colour = COLOURS[m % COLOURS.len()];
            let bars: Vec<(f64, f64)> = families
                .iter()
                .enumerate()
                .filter_map(|(i, &family)| {
                    success(rows, family, method).map(|s| (i as f64 + 0.1 + m as f64 * bar, s))
                })
                .collect();
            chart
                .draw_series(bars.iter().map(|&(x, s)| {
                    Rectangle::new([(slot(x), 0.0), (slot(x + bar * 0.92), s)], colour.filled())
                }))
                .map_err(draw_error)?
                .label(method.name())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 7), (x + 18, y + 7)], colour.filled())
                });
            chart
                .draw_series(bars.iter().map(|&(x, s)| {
                    Text::new(
                        format!("{s:.0}"),
                        (slot(x + bar * 0.2), s + 3.5),
                        (FONT, 14).into_font(),
                    )
                }))
                .map_err(draw_error)?;
        }
        draw_boxed_legend(&mut chart).map_err(draw_error)
    })?;
    Ok(pixels)
}

/// Writes the chart as a PNG at `path` (atomically).
pub fn write_success_chart(
    rows: &[SuiteSummaryRow],
    families: &[Family],
    methods: &[Method],
    path: &Path,
) -> Result<(), ChartError> {
    let pixels = success_chart_pixels(rows, families, methods)?;
    Ok(write_png(SUBJECT, &pixels, CHART_SIZE, path)?)
}
