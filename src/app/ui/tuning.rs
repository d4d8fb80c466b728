//! The fuzzy tuning panel: each variable's terms plotted, editable by dragging their vertices
//! or typing values; the edited engine goes into the running navigators at once. Live
//! explanation: the current inputs on the plots, each rule's firing strength, and the
//! aggregated output set with its crisp value.

use std::path::Path;

use egui::{Color32, Pos2, Ui};
use egui_plot::{Line, Plot, PlotPoints, VLine};

use super::file_dialog::Purpose;
use crate::app::state::App;
use crate::fuzzy::{Engine, Explanation, Shape, Term, fmt_num};
use crate::nav::{ControllerKind, Controllers, Method};

/// Points per plotted membership curve.
const CURVE_SAMPLES: usize = 160;
/// How close (screen points) the pointer must be to grab a vertex.
const GRAB_POINTS: f32 = 10.0;

/// Names one parameter of one term of one variable.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ParamKey {
    /// The variable's name.
    pub variable: String,
    /// The term's index in the variable.
    pub term: usize,
    /// The parameter's index in FLL order.
    pub param: usize,
}

/// The panel's own state between frames.
#[derive(Debug, Clone)]
pub struct TuningState {
    /// The controller shown.
    pub kind: ControllerKind,
    /// The text field being typed in, with its text.
    editing: Option<(ParamKey, String)>,
    /// The vertex being dragged on a plot.
    dragging: Option<ParamKey>,
    /// Why the last edit was refused.
    pub error: Option<String>,
    /// Where each draggable vertex was drawn last frame (screen points), so tests and the
    /// pointer can find it.
    pub vertices: Vec<(ParamKey, Pos2)>,
    /// The FLL file last imported or exported, where the next FLL dialog starts.
    pub fll_path: Option<std::path::PathBuf>,
}

impl Default for TuningState {
    /// Shows the behaviour controller.
    fn default() -> Self {
        TuningState {
            kind: ControllerKind::Behaviour,
            editing: None,
            dragging: None,
            error: None,
            vertices: Vec::new(),
            fll_path: None,
        }
    }
}

impl TuningState {
    /// The screen position of a vertex as drawn last frame.
    pub fn vertex_position(&self, variable: &str, term: usize, param: usize) -> Option<Pos2> {
        self.vertices
            .iter()
            .find(|(k, _)| k.variable == variable && k.term == term && k.param == param)
            .map(|(_, p)| *p)
    }
}

/// Which controllers `method` runs.
pub fn used_by(kind: ControllerKind, method: Method) -> bool {
    matches!(
        (kind, method),
        (
            ControllerKind::Behaviour | ControllerKind::Motion,
            Method::Proposed | Method::Paper
        ) | (ControllerKind::VirtualTargets, Method::Baseline)
    )
}

fn kind_label(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Behaviour => "Behaviour",
        ControllerKind::Motion => "Motion",
        ControllerKind::VirtualTargets => "Virtual targets",
    }
}

/// The whole panel. Returns whether a controller definition changed.
pub fn tuning_ui(ui: &mut Ui, app: &mut App) -> bool {
    let mut changed = false;
    ui.heading("Fuzzy controllers");
    ui.horizontal(|ui| {
        for kind in ControllerKind::ALL {
            let label = kind_label(kind);
            if ui
                .selectable_label(app.tuning.kind == kind, label)
                .clicked()
            {
                app.tuning.kind = kind;
                app.tuning.editing = None;
            }
        }
    });
    let kind = app.tuning.kind;
    let running = app.runner.runs().any(|run| used_by(kind, run.method));
    if !running {
        ui.weak("(not used by the method running now)");
    }
    ui.horizontal(|ui| {
        if ui.button("Reset to default").clicked() {
            app.reset_controller(kind);
            app.tuning.error = None;
            changed = true;
        }
        let tuned = app.controllers.get(kind).to_fll() != app.default_controller(kind).to_fll();
        if tuned {
            ui.colored_label(Color32::from_rgb(255, 200, 80), "tuned");
        }
    });
    fll_files_ui(ui, app, kind);
    if let Some(error) = &app.tuning.error {
        ui.colored_label(
            Color32::from_rgb(255, 110, 110),
            format!("refused: {error}"),
        );
    }
    ui.separator();

    let engine = app.controllers.get(kind).clone();
    let explanation = live_explanation(app, kind, &engine);
    let mut edited: Option<Engine> = None;
    app.tuning.vertices.clear();
    egui::ScrollArea::vertical()
        .id_salt("tuning scroll")
        .auto_shrink([false, false])
        .show(ui, |ui| {
            for (index, variable) in engine.inputs().iter().enumerate() {
                let live = explanation
                    .as_ref()
                    .map(|(values, e)| (values.get(index).copied().unwrap_or(f64::NAN), e));
                let marker = live.map(|(value, _)| value);
                let memberships = live.and_then(|(_, e)| e.memberships.get(index).cloned());
                if let Some(new) = variable_ui(
                    ui,
                    &mut app.tuning,
                    &engine,
                    VariableView {
                        name: variable.name(),
                        range: variable.range(),
                        terms: variable.terms(),
                        marker,
                        memberships,
                        aggregated: None,
                    },
                ) {
                    edited = Some(new);
                }
            }
            for (index, variable) in engine.outputs().iter().enumerate() {
                let out = explanation.as_ref().and_then(|(_, e)| e.outputs.get(index));
                let aggregated = out.map(|o| {
                    let (lo, hi) = variable.range();
                    let mut xs: Vec<f64> = (0..=CURVE_SAMPLES)
                        .map(|k| lo + (hi - lo) * k as f64 / CURVE_SAMPLES as f64)
                        .collect();
                    xs.extend(o.aggregated.breakpoints().iter().copied());
                    xs.sort_by(f64::total_cmp);
                    let curve: Vec<[f64; 2]> = xs
                        .iter()
                        .map(|&x| [x, o.aggregated.membership(x)])
                        .collect();
                    (curve, o.value)
                });
                let memberships = out.map(|o| o.term_activations.clone());
                if let Some(new) = variable_ui(
                    ui,
                    &mut app.tuning,
                    &engine,
                    VariableView {
                        name: variable.name(),
                        range: variable.range(),
                        terms: variable.terms(),
                        marker: aggregated.as_ref().map(|(_, value)| *value),
                        memberships,
                        aggregated: aggregated.map(|(curve, _)| curve),
                    },
                ) {
                    edited = Some(new);
                }
            }
            rules_ui(ui, &engine, explanation.as_ref().map(|(_, e)| e));
        });
    if let Some(engine) = edited {
        app.set_controller(kind, engine);
        app.tuning.error = None;
        changed = true;
    }
    changed
}

/// The inputs the running navigator fed `kind` at the last step, in the engine's order, and
/// the engine's explanation of them.
fn live_explanation(
    app: &App,
    kind: ControllerKind,
    engine: &Engine,
) -> Option<(Vec<f64>, Explanation)> {
    let inputs = app.runner.runs().find_map(|run| run.link.inputs(kind))?;
    let values = inputs.for_engine(engine);
    let explanation = engine.explain(&values);
    Some((values, explanation))
}

struct VariableView<'a> {
    name: &'a str,
    range: (f64, f64),
    terms: &'a [Term],
    /// The live input value, or the crisp output.
    marker: Option<f64>,
    /// Membership degree per term (inputs) or aggregated activation per term (outputs).
    memberships: Option<Vec<f64>>,
    /// The aggregated output set, sampled.
    aggregated: Option<Vec<[f64; 2]>>,
}

const TERM_COLOURS: [Color32; 6] = [
    Color32::from_rgb(100, 170, 255),
    Color32::from_rgb(255, 170, 70),
    Color32::from_rgb(120, 220, 130),
    Color32::from_rgb(240, 100, 120),
    Color32::from_rgb(190, 140, 255),
    Color32::from_rgb(230, 220, 90),
];

/// Points of a term's curve over the range; exact at the vertices.
fn term_curve(shape: &Shape, range: (f64, f64)) -> Vec<[f64; 2]> {
    let (lo, hi) = range;
    if let Shape::Constant { value } = *shape {
        return vec![[value, 0.0], [value, 1.0]];
    }
    let mut xs: Vec<f64> = (0..=CURVE_SAMPLES)
        .map(|k| lo + (hi - lo) * k as f64 / CURVE_SAMPLES as f64)
        .collect();
    xs.extend(
        shape
            .params()
            .into_iter()
            .filter(|p| p.is_finite() && *p >= lo && *p <= hi),
    );
    xs.sort_by(f64::total_cmp);
    xs.into_iter().map(|x| [x, shape.membership(x)]).collect()
}

/// The draggable vertices of a shape: (parameter index, x, membership there).
fn vertices(shape: &Shape) -> Vec<(usize, f64, f64)> {
    let params = shape.params();
    let heights: Vec<f64> = match shape {
        Shape::Triangle { .. } => vec![0.0, 1.0, 0.0],
        Shape::Trapezoid { .. } => vec![0.0, 1.0, 1.0, 0.0],
        Shape::Rectangle { .. } => vec![1.0, 1.0],
        Shape::Gaussian { .. } => vec![1.0],
        Shape::Constant { .. } => vec![1.0],
        Shape::Ramp { .. } => vec![0.0, 1.0],
        // The other kinds have no draggable vertices here (edit their parameters as numbers).
        _ => Vec::new(),
    };
    params
        .iter()
        .zip(heights)
        .enumerate()
        .filter(|(_, (x, _))| x.is_finite())
        .map(|(k, (x, y))| (k, *x, y))
        .collect()
}

/// `shape` with parameter `param` set to `value`, if the result is a valid shape kind.
fn with_param(shape: &Shape, param: usize, value: f64) -> Result<Shape, String> {
    let mut params = shape.params();
    match params.get_mut(param) {
        Some(slot) => *slot = value,
        None => return Err(format!("{} has no parameter {param}", shape.kind())),
    }
    Shape::from_kind(shape.kind(), &params)
}

/// Draws one variable and its term fields; returns an edited engine when something changed.
fn variable_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    engine: &Engine,
    view: VariableView<'_>,
) -> Option<Engine> {
    let mut edited = None;
    let (lo, hi) = view.range;
    let mut header = format!("{}  [{} … {}]", view.name, fmt_num(lo), fmt_num(hi));
    if let Some(value) = view.marker
        && value.is_finite()
    {
        header.push_str(&format!("  = {value:.3}"));
    }
    ui.label(egui::RichText::new(header).strong());

    let press_origin = ui.input(|i| i.pointer.press_origin());
    let margin = ((hi - lo) * 0.02).max(1e-9);
    let plot = super::styled_plot(Plot::new(("term plot", view.name)))
        .height(96.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_x(false)
        .show_y(false)
        .default_x_bounds(lo - margin, hi + margin)
        .default_y_bounds(-0.05, 1.12)
        .y_axis_min_width(18.0)
        .sense(egui::Sense::click_and_drag());
    let dragging = state.dragging.clone();
    let response = plot.show(ui, |plot_ui| {
        if let Some(curve) = &view.aggregated {
            plot_ui.line(
                Line::new("aggregated", PlotPoints::new(curve.clone()))
                    .color(Color32::from_rgb(250, 250, 250))
                    .fill(0.0)
                    .fill_alpha(0.35)
                    .width(1.0),
            );
        }
        for (t, term) in view.terms.iter().enumerate() {
            let colour = TERM_COLOURS[t % TERM_COLOURS.len()];
            let degree = view.memberships.as_ref().and_then(|m| m.get(t)).copied();
            let name = match degree {
                Some(d) => format!("{} {d:.2}", term.name),
                None => term.name.clone(),
            };
            plot_ui.line(
                Line::new(name, PlotPoints::new(term_curve(&term.shape, view.range)))
                    .color(colour)
                    .width(1.5),
            );
        }
        if let Some(x) = view.marker
            && x.is_finite()
        {
            plot_ui.vline(
                VLine::new("value", x)
                    .color(Color32::from_rgb(255, 80, 80))
                    .width(1.5),
            );
        }
        let mut positions = Vec::new();
        for (t, term) in view.terms.iter().enumerate() {
            for (param, x, y) in vertices(&term.shape) {
                let at = plot_ui.screen_from_plot(egui_plot::PlotPoint::new(x, y));
                positions.push((
                    ParamKey {
                        variable: view.name.to_owned(),
                        term: t,
                        param,
                    },
                    at,
                ));
            }
        }
        let pointer = plot_ui.pointer_coordinate().map(|p| p.x);
        (positions, pointer)
    });
    super::frame_lean_plot(ui, &response);
    let (positions, pointer_x) = response.inner;
    let plot_response = response.response;
    // Draw the vertex handles on top.
    // The panel's painter, not one clipped to the plot: every extra clip rectangle is an
    // extra draw call, which a software rasteriser pays for across the whole frame.
    let painter = ui.painter();
    for (key, at) in &positions {
        let active = dragging.as_ref() == Some(key);
        let colour = TERM_COLOURS[key.term % TERM_COLOURS.len()];
        painter.circle(
            *at,
            if active { 5.0 } else { 3.5 },
            colour,
            egui::Stroke::new(1.0, Color32::BLACK),
        );
    }
    if plot_response.drag_started()
        && let Some(origin) = press_origin
    {
        state.dragging = positions
            .iter()
            .map(|(k, at)| (k, at.distance(origin)))
            .filter(|(_, d)| *d <= GRAB_POINTS)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k.clone());
    }
    if plot_response.dragged()
        && let (Some(key), Some(x)) = (&state.dragging, pointer_x)
        && key.variable == view.name
        && let Some(term) = view.terms.get(key.term)
    {
        let x = x.clamp(lo, hi);
        let params = term.shape.params();
        // Keep the vertices in order: a vertex stops at its neighbours.
        let below = params[..key.param]
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        let above = params[key.param + 1..]
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        let x = if matches!(term.shape, Shape::Gaussian { .. }) {
            x
        } else {
            x.clamp(below, above)
        };
        match with_param(&term.shape, key.param, x)
            .and_then(|shape| set_term(engine, view.name, key.term, &term.name, shape))
        {
            Ok(new) => edited = Some(new),
            Err(problem) => state.error = Some(problem),
        }
    }
    if plot_response.drag_stopped() {
        state.dragging = None;
    }
    state.vertices.extend(positions);

    // Typed values, one row per term.
    egui::Grid::new(("term fields", view.name))
        .num_columns(2)
        .spacing([6.0, 2.0])
        .show(ui, |ui| {
            for (t, term) in view.terms.iter().enumerate() {
                ui.colored_label(
                    TERM_COLOURS[t % TERM_COLOURS.len()],
                    format!("{} ({})", term.name, term.shape.kind()),
                );
                ui.horizontal(|ui| {
                    for (param, value) in term.shape.params().into_iter().enumerate() {
                        let key = ParamKey {
                            variable: view.name.to_owned(),
                            term: t,
                            param,
                        };
                        if let Some(text) = param_field_ui(ui, state, &key, value, &term.name) {
                            let result = text
                                .trim()
                                .parse::<f64>()
                                .map_err(|_| format!("'{}' is not a number", text.trim()))
                                .and_then(|v| with_param(&term.shape, param, v))
                                .and_then(|shape| {
                                    set_term(engine, view.name, t, &term.name, shape)
                                });
                            match result {
                                Ok(new) => edited = Some(new),
                                Err(problem) => state.error = Some(problem),
                            }
                        }
                    }
                });
                ui.end_row();
            }
        });
    ui.add_space(6.0);
    edited
}

/// One parameter's text field. Returns the typed text when the user commits it (Enter or
/// leaving the field).
fn param_field_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    key: &ParamKey,
    value: f64,
    term_name: &str,
) -> Option<String> {
    let editing_this = state.editing.as_ref().is_some_and(|(k, _)| k == key);
    let mut text = if editing_this {
        state
            .editing
            .take()
            .map(|(_, t)| t)
            .unwrap_or_else(|| fmt_num(value))
    } else {
        fmt_num(value)
    };
    let before = fmt_num(value);
    let response = ui
        .add(egui::TextEdit::singleline(&mut text).desired_width(46.0))
        .accessible_name(format!("{} {} p{}", key.variable, term_name, key.param));
    if response.lost_focus() {
        return (text.trim() != before).then_some(text);
    }
    if response.has_focus() {
        state.editing = Some((key.clone(), text));
    }
    None
}

/// The engine with term `index` of `variable` given `shape`, validated by the engine.
fn set_term(
    engine: &Engine,
    variable: &str,
    index: usize,
    name: &str,
    shape: Shape,
) -> Result<Engine, String> {
    engine
        .with_term(variable, index, Term::new(name, shape))
        .map_err(|e| e.to_string())
}

/// The rule list with each rule's firing strength.
fn rules_ui(ui: &mut Ui, engine: &Engine, explanation: Option<&Explanation>) {
    egui::CollapsingHeader::new(format!("Rules ({})", engine.rules().len()))
        .default_open(true)
        .show(ui, |ui| {
            for (i, rule) in engine.rules().iter().enumerate() {
                let strength = explanation
                    .and_then(|e| e.activations.get(i))
                    .copied()
                    .unwrap_or(0.0);
                ui.horizontal(|ui| {
                    ui.add(
                        egui::ProgressBar::new(strength as f32)
                            .desired_width(48.0)
                            .text(format!("{strength:.2}")),
                    );
                    let text = egui::RichText::new(rule.to_string()).small();
                    if strength > 0.0 {
                        ui.label(text.strong());
                    } else {
                        ui.weak(text);
                    }
                });
            }
        });
}

/// Export and import of the shown controller as FLL, through the file dialogs.
fn fll_files_ui(ui: &mut Ui, app: &mut App, kind: ControllerKind) {
    ui.horizontal(|ui| {
        if ui.button("Export FLL…").clicked() {
            app.browse(Purpose::ExportFll(kind));
        }
        if ui.button("Import FLL…").clicked() {
            app.browse(Purpose::ImportFll(kind));
        }
    });
}

/// Writes the `kind` controller to `path` as FLL, atomically.
pub fn export_fll_file(app: &mut App, kind: ControllerKind, path: &Path) {
    let text = app.controllers.get(kind).to_fll();
    match write_atomically(path, text.as_bytes()) {
        Ok(()) => {
            app.inform(format!("exported {}", path.display()));
            app.tuning.fll_path = Some(path.to_path_buf());
        }
        Err(e) => app.report(format!("cannot export {}: {e}", path.display())),
    }
}

/// Replaces the `kind` controller with the FLL file at `path`, if it parses and the
/// navigators can drive it; otherwise says why and keeps the current one.
pub fn import_fll_file(app: &mut App, kind: ControllerKind, path: &Path) {
    match import_fll(path, kind, &app.controllers) {
        Ok(engine) => {
            app.set_controller(kind, engine);
            app.inform(format!("imported {}", path.display()));
            app.tuning.fll_path = Some(path.to_path_buf());
        }
        Err(e) => app.report(format!("cannot import {}: {e}", path.display())),
    }
}

/// Reads an FLL file and checks that the navigators can drive it before it is used.
fn import_fll(path: &Path, kind: ControllerKind, current: &Controllers) -> Result<Engine, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let engine = Engine::from_fll(&text).map_err(|e| e.to_string())?;
    let mut trial = current.clone();
    trial.set(kind, std::sync::Arc::new(engine.clone()));
    for method in Method::ALL {
        if used_by(kind, method) {
            crate::nav::build_navigator(method, &trial, 0).map_err(|e| e.to_string())?;
        }
    }
    Ok(engine)
}

/// Temp file in the same folder, then rename, so an export never leaves a torn file.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "export".to_owned());
    let temporary = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&temporary, bytes)?;
    std::fs::rename(&temporary, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&temporary);
    })
}
