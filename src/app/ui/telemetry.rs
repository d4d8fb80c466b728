//! Live plots of the run: ω_l and ω_r, the behaviour value over time, the running Lt and Dc
//! (the paper's metrics), and Ro in a plot of its own.

use egui::{Color32, Ui};
use egui_plot::{GridInput, GridMark, Legend, Line, Plot, PlotPoints, PlotUi, uniform_grid_spacer};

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

/// The time a strip spans until the run outgrows it, so that a fresh run's plots start at
/// t = 0 and fill from the left instead of centring an empty axis on zero.
const STRIP_MIN_SPAN_S: f64 = 10.0;

/// One plot of the telemetry strip at the strip's size (less its title line), in the
/// window's plot style, with 1-2-5 tick steps and the mouse wheel not panning it.
fn strip_plot(ui: &Ui, id: &'static str, width: f32, height: f32) -> Plot<'static> {
    super::styled_plot(ui, Plot::new(id))
        .include_x(0.0)
        .include_x(STRIP_MIN_SPAN_S)
        .x_grid_spacer(uniform_grid_spacer(nice_steps))
        .y_grid_spacer(uniform_grid_spacer(nice_steps))
        .x_axis_formatter(|mark, _| tick_label(mark))
        .y_axis_formatter(|mark, _| tick_label(mark))
        .width(width)
        .height(height - 18.0)
        .allow_scroll(false)
}

/// Three nested tick steps, the coarsest the smallest 1, 2 or 5 × 10^k at least 64 points
/// apart (the plot's 8-point minimum grid spacing times eight), so that a labelled step
/// exists at every scale; each finer step divides the coarser one, so that no two labels
/// crowd each other. egui_plot's default steps are powers of ten, and its x labels need 60
/// points: a run of 82 s across 390 points showed no time label but "0".
fn nice_steps(input: GridInput) -> [f64; 3] {
    let coarse = nice_at_least(input.base_step_size * 8.0);
    let decade = 10f64.powf(coarse.log10().floor());
    // 1 and 2 halve, 5 divides by five: 0.5 would not divide 0.2 or 2.
    let middle = if (coarse / decade).round() == 5.0 {
        coarse / 5.0
    } else {
        coarse / 2.0
    };
    [coarse / 10.0, middle, coarse]
}

/// A tick's value with as many decimals as its step needs: egui_plot's default rounds the
/// step's logarithm, which prints a 0.5 step's "0.5" as "0".
fn tick_label(mark: GridMark) -> String {
    let decimals = (-mark.step_size.log10().floor()).clamp(0.0, 9.0) as usize;
    format!("{:.*}", decimals, mark.value)
}

/// The smallest 1, 2, 5 × 10^k not below `value` (> 0).
fn nice_at_least(value: f64) -> f64 {
    if !(value > 0.0 && value.is_finite()) {
        return 1.0;
    }
    let decade = 10f64.powf(value.log10().floor());
    let mantissa = value / decade;
    let step = [1.0, 2.0, 5.0]
        .into_iter()
        .find(|m| mantissa <= m * (1.0 + 1e-9))
        .unwrap_or(10.0);
    step * decade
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

/// Four plots side by side for the primary run (and the ghost's metrics in compare mode).
pub(crate) fn telemetry_ui(ui: &mut Ui, primary: &Run, ghost: Option<&Run>) {
    let width = (ui.available_width() / 4.0 - 8.0).max(110.0);
    let height = (ui.available_height() - 4.0).max(80.0);
    let samples = &primary.samples;
    ui.horizontal(|ui| {
        strip_column(
            ui,
            width,
            "wheel speeds ωl, ωr (rad/s)",
            strip_plot(ui, "wheel speeds", width, height)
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
            strip_plot(ui, "behaviour value", width, height)
                .include_y(0.0)
                .include_y(1.0),
            |plot_ui| {
                plot_ui.line(
                    Line::new("Bv", series(samples, |s| s.behaviour_value))
                        .color(Color32::from_rgb(235, 90, 110)),
                );
            },
        );
        // Lt and Dc grow to tens of metres and seconds while Ro stays below about 1 rad/s:
        // Ro gets a plot (an axis) of its own, or it sits flat at zero.
        strip_column(
            ui,
            width,
            "running Lt (m), Dc (s)",
            strip_plot(ui, "metrics", width, height)
                .include_y(0.0)
                .legend(Legend::default()),
            |plot_ui| {
                plot_ui.line(
                    Line::new("Lt", series(samples, |s| Some(s.course_length)))
                        .color(Color32::from_rgb(120, 220, 130)),
                );
                plot_ui.line(
                    Line::new("Dc", series(samples, |s| Some(s.course_duration)))
                        .color(Color32::from_rgb(190, 140, 255)),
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
        strip_column(
            ui,
            width,
            "running Ro (rad/s)",
            // At least 0 to 0.5 rad/s (the paper's values lie between 0.1 and 0.75), so that
            // a straight start reads as zero rather than the middle of an automatic ±5.
            strip_plot(ui, "rate of oscillations", width, height)
                .include_y(0.0)
                .include_y(0.5)
                .legend(Legend::default()),
            |plot_ui| {
                plot_ui.line(
                    Line::new("Ro", series(samples, |s| Some(s.rate_of_oscillations)))
                        .color(Color32::from_rgb(230, 220, 90)),
                );
                if let Some(ghost) = ghost {
                    plot_ui.line(
                        Line::new(
                            format!("Ro {}", ghost.method),
                            series(&ghost.samples, |s| Some(s.rate_of_oscillations)),
                        )
                        .color(Color32::from_rgb(150, 90, 20)),
                    );
                }
            },
        );
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(base_step_size: f64) -> GridInput {
        GridInput {
            bounds: (0.0, 100.0),
            base_step_size,
        }
    }

    #[test]
    fn the_coarse_step_is_the_next_nice_value_and_the_finer_ones_divide_it() {
        // 82 s across 390 points: 8 points are 1.68 s, so the labelled step is 20 s
        // (93 points apart).
        assert_eq!(nice_steps(input(82.0 / 390.0 * 8.0)), [2.0, 10.0, 20.0]);
        assert_eq!(nice_steps(input(0.1)), [0.1, 0.5, 1.0]);
        assert_eq!(nice_steps(input(0.0625)), [0.05, 0.1, 0.5]);
        assert_eq!(nice_steps(input(12.5)), [10.0, 50.0, 100.0]);
        for base in [1e-3, 0.017, 0.3, 1.0, 4.2, 77.0, 1234.0] {
            let [fine, middle, coarse] = nice_steps(input(base));
            assert!(coarse >= base * 8.0 * (1.0 - 1e-9), "{base}: {coarse}");
            for (small, big) in [(fine, middle), (middle, coarse)] {
                let ratio = big / small;
                assert!(
                    (ratio - ratio.round()).abs() < 1e-9,
                    "{base}: {small} does not divide {big}"
                );
            }
        }
    }

    #[test]
    fn tick_labels_carry_the_decimals_of_their_step() {
        let label = |value, step_size| tick_label(GridMark { value, step_size });
        assert_eq!(label(0.5, 0.5), "0.5");
        assert_eq!(label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(label(40.0, 20.0), "40");
        assert_eq!(label(-5.0, 5.0), "-5");
        assert_eq!(label(0.05, 0.05), "0.05");
        assert_eq!(label(1.0, 1.0), "1");
    }

    #[test]
    fn exact_ladder_values_are_kept() {
        assert_eq!(nice_at_least(2.0), 2.0);
        assert_eq!(nice_at_least(5.0), 5.0);
        assert_eq!(nice_at_least(100.0), 100.0);
        assert_eq!(nice_at_least(5.01), 10.0);
        assert_eq!(nice_at_least(0.0), 1.0);
        assert_eq!(nice_at_least(f64::NAN), 1.0);
    }
}
