//! Live plots of the run: ω_l and ω_r, the behaviour value over time, and the running Lt,
//! Dc and Ro (the paper's metrics).

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints, PlotUi};

use crate::app::runner::{Run, Sample};

/// At most this many points per plotted line; longer histories are thinned evenly. A plot is
/// a few hundred pixels wide, and every segment costs triangles a software rasteriser feels.
const PLOT_POINTS: usize = 240;

fn series(samples: &[Sample], value: impl Fn(&Sample) -> Option<f64>) -> PlotPoints<'static> {
    let stride = samples.len().div_ceil(PLOT_POINTS).max(1);
    let mut points: Vec<[f64; 2]> = samples
        .iter()
        .step_by(stride)
        .filter_map(|s| value(s).map(|v| [s.time, v]))
        .collect();
    if let Some(last) = samples.last()
        && let Some(v) = value(last)
        && points.last().is_none_or(|p| p[0] != last.time)
    {
        points.push([last.time, v]);
    }
    PlotPoints::new(points)
}

/// One plot of the telemetry strip at the strip's size (less its title line), in the
/// window's plot style and with the mouse wheel not panning it.
fn strip_plot(id: &'static str, width: f32, height: f32) -> Plot<'static> {
    super::styled_plot(Plot::new(id))
        .width(width)
        .height(height - 18.0)
        .allow_scroll(false)
}

/// One column of the strip: its title above `plot` showing `lines`.
fn strip_column<'a>(
    ui: &mut Ui,
    width: f32,
    title: &str,
    plot: Plot<'a>,
    lines: impl FnOnce(&mut PlotUi<'a>) + 'a,
) {
    ui.vertical(|ui| {
        ui.set_width(width);
        ui.label(title);
        let response = plot.show(ui, lines);
        super::frame_lean_plot(ui, &response);
    });
}

/// Three plots side by side for the primary run (and the ghost's metrics in compare mode).
pub fn telemetry_ui(ui: &mut Ui, primary: &Run, ghost: Option<&Run>) {
    let width = (ui.available_width() / 3.0 - 8.0).max(120.0);
    let height = (ui.available_height() - 4.0).max(80.0);
    let samples = &primary.samples;
    ui.horizontal(|ui| {
        strip_column(
            ui,
            width,
            "wheel speeds ωl, ωr (rad/s)",
            strip_plot("wheel speeds", width, height)
                .include_y(0.0)
                .legend(Legend::default()),
            |plot_ui| {
                plot_ui.line(
                    Line::new("ωl", series(samples, |s| Some(s.omega_left)))
                        .color(Color32::from_rgb(100, 170, 255)),
                );
                plot_ui.line(
                    Line::new("ωr", series(samples, |s| Some(s.omega_right)))
                        .color(Color32::from_rgb(255, 170, 70)),
                );
            },
        );
        strip_column(
            ui,
            width,
            "behaviour value Bv (TR 0, WF ⅓, OA ⅔, ESP 1)",
            strip_plot("behaviour value", width, height)
                .include_y(0.0)
                .include_y(1.0),
            |plot_ui| {
                plot_ui.line(
                    Line::new("Bv", series(samples, |s| s.behaviour_value))
                        .color(Color32::from_rgb(235, 90, 110)),
                );
            },
        );
        strip_column(
            ui,
            width,
            "running Lt (m), Dc (s), Ro (rad/s)",
            strip_plot("metrics", width, height).legend(Legend::default()),
            |plot_ui| {
                plot_ui.line(
                    Line::new("Lt", series(samples, |s| Some(s.course_length)))
                        .color(Color32::from_rgb(120, 220, 130)),
                );
                plot_ui.line(
                    Line::new("Dc", series(samples, |s| Some(s.course_duration)))
                        .color(Color32::from_rgb(190, 140, 255)),
                );
                plot_ui.line(
                    Line::new("Ro", series(samples, |s| Some(s.rate_of_oscillations)))
                        .color(Color32::from_rgb(230, 220, 90)),
                );
                if let Some(ghost) = ghost {
                    plot_ui.line(
                        Line::new(
                            format!("Lt {}", ghost.method),
                            series(&ghost.samples, |s| Some(s.course_length)),
                        )
                        .color(Color32::from_rgb(150, 90, 20)),
                    );
                }
            },
        );
    });
}
