//! One variable of the shown controller: its terms plotted with draggable handles, then a
//! row per term (name, type, parameters, remove), a button that adds a term, and the range.
//! Every edit returns a new engine, validated by the engine itself; a refused edit leaves the
//! controller as it was and says why.

use egui::{Color32, Pos2, Ui};
use egui_plot::{Line, Plot, PlotPoints, VLine};

use super::{DesignError, ParamKey, TuningState};
use crate::app::controller_history::ControllerHistory;
use crate::fuzzy::{AxisPlaces, Engine, EngineError, Shape, Term, fmt_num};
use crate::nav::ControllerKind;

/// Points per plotted membership curve.
const CURVE_SAMPLES: usize = 160;
/// How close (screen points) the pointer must be to grab a vertex.
const GRAB_POINTS: f32 = 10.0;

/// Term colours, repeating.
pub(super) const TERM_COLOURS: [Color32; 6] = [
    Color32::from_rgb(100, 170, 255),
    Color32::from_rgb(255, 170, 70),
    Color32::from_rgb(120, 220, 130),
    Color32::from_rgb(240, 100, 120),
    Color32::from_rgb(190, 140, 255),
    Color32::from_rgb(230, 220, 90),
];

/// What one variable shows besides its definition: the live values.
pub(super) struct VariableView<'a> {
    pub name: &'a str,
    pub range: (f64, f64),
    pub terms: &'a [Term],
    /// The live input value, or the crisp output.
    pub marker: Option<f64>,
    /// Membership degree per term (inputs) or aggregated activation per term (outputs).
    pub memberships: Option<Vec<f64>>,
    /// The aggregated output set, sampled.
    pub aggregated: Option<Vec<[f64; 2]>>,
}

/// Points of a term's curve over the range; exact at the parameters that lie in it.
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

/// The draggable handles of a shape: (parameter index, x, height drawn at), one per place on
/// the axis ([`Shape::axis_places`]). Parameters that are widths, slopes or coefficients have
/// no handle; they are typed.
fn handles(shape: &Shape) -> Vec<(usize, f64, f64)> {
    let p = shape.params();
    shape
        .axis_places()
        .indices(p.len())
        .into_iter()
        .map(|k| (k, p[k], handle_height(shape, &p, k)))
        .filter(|(_, x, _)| x.is_finite())
        .collect()
}

/// The height handle `k` is drawn at: a vertex's nominal level for kinds whose parameters are
/// all places, the point's own height for Discrete, the curve elsewhere.
fn handle_height(shape: &Shape, p: &[f64], k: usize) -> f64 {
    match shape {
        Shape::Triangle { .. } => [0.0, 1.0, 0.0][k],
        Shape::Trapezoid { .. } | Shape::PiShape(_) => [0.0, 1.0, 1.0, 0.0][k],
        Shape::Rectangle { .. } => 1.0,
        Shape::Ramp { .. }
        | Shape::SShape { .. }
        | Shape::ZShape { .. }
        | Shape::Concave { .. } => [0.0, 1.0][k],
        Shape::Constant { .. } => 1.0,
        Shape::Discrete { .. } => p[k + 1],
        Shape::Gaussian { .. }
        | Shape::Bell { .. }
        | Shape::Cosine { .. }
        | Shape::Spike { .. }
        | Shape::Sigmoid { .. }
        | Shape::Binary { .. }
        | Shape::GaussianProduct(_)
        | Shape::SigmoidDifference(_)
        | Shape::SigmoidProduct(_)
        | Shape::Linear { .. } => shape.membership(p[k]),
    }
}

/// `shape` with parameter `param` set to `value`, if the result is a valid shape.
fn with_param(shape: &Shape, param: usize, value: f64) -> Result<Shape, DesignError> {
    let mut params = shape.params();
    match params.get_mut(param) {
        Some(slot) => *slot = value,
        None => {
            return Err(DesignError::NoParameter {
                kind: shape.kind(),
                param,
            });
        }
    }
    Ok(Shape::from_kind(shape.kind(), &params)?)
}

/// Draws one variable; returns an edited engine when something changed.
pub(super) fn variable_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    history: &mut ControllerHistory,
    engine: &Engine,
    kind: ControllerKind,
    view: VariableView<'_>,
) -> Option<Engine> {
    let mut edit = VariableEdit {
        state,
        engine,
        view: &view,
    };
    let mut edited = edit.header_ui(ui);
    if let Some(new) = edit.plot_ui(ui, history, kind) {
        edited = Some(new);
    }
    if let Some(new) = edit.term_rows_ui(ui) {
        edited = Some(new);
    }
    ui.add_space(6.0);
    edited
}

/// What every part of a variable's editor works on: the tuning state, the engine an edit
/// starts from and what the variable shows. Each part returns the edited engine, if any.
struct VariableEdit<'e, 'v> {
    state: &'e mut TuningState,
    engine: &'e Engine,
    view: &'e VariableView<'v>,
}

impl VariableEdit<'_, '_> {
    /// The variable's name, live value and editable range.
    fn header_ui(&mut self, ui: &mut Ui) -> Option<Engine> {
        let (engine, view) = (self.engine, self.view);
        let mut edited = None;
        let (lo, hi) = view.range;
        ui.horizontal(|ui| {
            let mut header = view.name.to_owned();
            if let Some(value) = view.marker
                && value.is_finite()
            {
                header.push_str(&format!(" = {value:.3}"));
            }
            ui.label(egui::RichText::new(header).strong());
            ui.weak("range");
            for (end, value) in [(0, lo), (1, hi)] {
                let key = ParamKey::range(view.name, end);
                let label = format!(
                    "{} range {}",
                    view.name,
                    if end == 0 { "min" } else { "max" }
                );
                if let Some(text) = param_field_ui(ui, self.state, &key, value, &label) {
                    let result = parse_number(&text).and_then(|v| {
                        let range = if end == 0 { (v, hi) } else { (lo, v) };
                        Ok(engine.with_range(view.name, range)?)
                    });
                    edited = accept(self.state, result);
                }
            }
        });
        edited
    }

    /// The plot of the terms, the live value and the handles; dragging a handle edits its term.
    fn plot_ui(
        &mut self,
        ui: &mut Ui,
        history: &mut ControllerHistory,
        kind: ControllerKind,
    ) -> Option<Engine> {
        let (engine, view) = (self.engine, self.view);
        let mut edited = None;
        let (lo, hi) = view.range;
        let press_origin = ui.input(|i| i.pointer.press_origin());
        let margin = ((hi - lo) * 0.02).max(1e-9);
        let plot = super::super::styled_plot(ui, Plot::new(("term plot", view.name)))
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
        let dragging = self.state.dragging.clone();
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
                for (param, x, y) in handles(&term.shape) {
                    let at = plot_ui.screen_from_plot(egui_plot::PlotPoint::new(x, y));
                    positions.push((ParamKey::term(view.name, t, param), at));
                }
            }
            let pointer = plot_ui.pointer_coordinate().map(|p| p.x);
            (positions, pointer)
        });
        super::super::frame_lean_plot(ui, &response);
        let (positions, pointer_x) = response.inner;
        let plot_response = response.response;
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
            self.state.dragging = nearest_handle(&positions, origin);
            if self.state.dragging.is_some() {
                history.begin_group(kind);
            }
        }
        if plot_response.dragged()
            && let (Some(key), Some(x)) = (&self.state.dragging, pointer_x)
            && key.variable == view.name
            && let Some(term) = view.terms.get(key.term)
        {
            let x = x.clamp(lo, hi);
            let x = if term.shape.axis_places() == AxisPlaces::Ordered {
                let params = term.shape.params();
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
                x.clamp(below, above)
            } else {
                x
            };
            let result = with_param(&term.shape, key.param, x)
                .and_then(|shape| set_term(engine, view.name, key.term, &term.name, shape));
            edited = accept(self.state, result);
        }
        if plot_response.drag_stopped() {
            self.state.dragging = None;
            history.end_group();
        }
        self.state.vertices.extend(positions);
        edited
    }

    /// A row per term: name, type, parameters and a remove button; then "add a term".
    fn term_rows_ui(&mut self, ui: &mut Ui) -> Option<Engine> {
        let (engine, view) = (self.engine, self.view);
        let mut edited = None;
        egui::Grid::new(("term fields", view.name))
            .num_columns(4)
            .spacing([4.0, 2.0])
            .show(ui, |ui| {
                for (t, term) in view.terms.iter().enumerate() {
                    if let Some(new) = self.term_row_ui(ui, t, term) {
                        edited = Some(new);
                    }
                    ui.end_row();
                }
            });
        let add = ui
            .small_button("+ term")
            .on_hover_text(format!("add a term to {}", view.name));
        if add.clicked() {
            let result = engine
                .new_term_for(view.name)
                .ok_or_else(|| EngineError::NoSuchVariable {
                    variable: view.name.to_owned(),
                })
                .and_then(|term| engine.with_term_added(view.name, term))
                .map_err(DesignError::from);
            edited = accept(self.state, result);
        }
        edited
    }

    fn term_row_ui(&mut self, ui: &mut Ui, t: usize, term: &Term) -> Option<Engine> {
        let (engine, view) = (self.engine, self.view);
        let mut edited = None;
        let colour = TERM_COLOURS[t % TERM_COLOURS.len()];
        // The name, editable: rules follow a renamed term.
        let key = ParamKey::name(view.name, t);
        if let Some(text) = text_field_ui(
            ui,
            self.state,
            &key,
            &term.name,
            &format!("{} term {} name", view.name, t),
            52.0,
            Some(colour),
        ) {
            let result = set_term(engine, view.name, t, text.trim(), term.shape.clone());
            edited = accept(self.state, result);
        }
        // The type: the same place and support in another shape.
        let current = term.shape.kind();
        let mut chosen = current;
        let _ = egui::ComboBox::from_id_salt(("term kind", view.name, t))
            .selected_text(current)
            .width(84.0)
            .show_ui(ui, |ui| {
                for &kind in Shape::kinds() {
                    ui.selectable_value(&mut chosen, kind, kind);
                }
            })
            .response
            .accessible_name(format!("{} term {} type", view.name, t));
        if chosen != current {
            let result = term
                .shape
                .with_kind(chosen, view.range)
                .map_err(DesignError::from)
                .and_then(|shape| set_term(engine, view.name, t, &term.name, shape));
            edited = accept(self.state, result);
        }
        ui.horizontal(|ui| {
            for (param, value) in term.shape.params().into_iter().enumerate() {
                let key = ParamKey::term(view.name, t, param);
                let label = format!("{} {} p{}", view.name, term.name, param);
                if let Some(text) = param_field_ui(ui, self.state, &key, value, &label) {
                    let result = parse_number(&text)
                        .and_then(|v| with_param(&term.shape, param, v))
                        .and_then(|shape| set_term(engine, view.name, t, &term.name, shape));
                    edited = accept(self.state, result);
                }
            }
        });
        let remove = ui
            .small_button("x")
            .on_hover_text(format!("remove {} from {}", term.name, view.name));
        if remove.clicked() {
            let result = engine
                .with_term_removed(view.name, t)
                .map_err(DesignError::from);
            edited = accept(self.state, result);
        }
        edited
    }
}

/// The handle within grabbing distance of `origin`, nearest first.
fn nearest_handle(positions: &[(ParamKey, Pos2)], origin: Pos2) -> Option<ParamKey> {
    positions
        .iter()
        .map(|(k, at)| (k, at.distance(origin)))
        .filter(|(_, d)| *d <= GRAB_POINTS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k.clone())
}

/// Keeps an accepted edit, or notes why it was refused.
fn accept(state: &mut TuningState, result: Result<Engine, DesignError>) -> Option<Engine> {
    match result {
        Ok(engine) => Some(engine),
        Err(problem) => {
            state.error = Some(crate::error_chain(&problem));
            None
        }
    }
}

fn parse_number(text: &str) -> Result<f64, DesignError> {
    let t = text.trim();
    t.parse::<f64>()
        .ok()
        .filter(|v| !v.is_nan())
        .ok_or_else(|| DesignError::NotANumber { text: t.to_owned() })
}

/// One parameter's text field. Returns the typed text when the user commits it (Enter or
/// leaving the field) and it differs from the value shown.
fn param_field_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    key: &ParamKey,
    value: f64,
    label: &str,
) -> Option<String> {
    text_field_ui(ui, state, key, &fmt_num(value), label, 42.0, None)
}

/// A text field that keeps what is typed between frames and reports it when committed.
pub(super) fn text_field_ui(
    ui: &mut Ui,
    state: &mut TuningState,
    key: &ParamKey,
    shown: &str,
    label: &str,
    width: f32,
    colour: Option<Color32>,
) -> Option<String> {
    let editing_this = state.editing.as_ref().is_some_and(|(k, _)| k == key);
    let mut text = if editing_this {
        state
            .editing
            .take()
            .map(|(_, t)| t)
            .unwrap_or_else(|| shown.to_owned())
    } else {
        shown.to_owned()
    };
    let mut edit = egui::TextEdit::singleline(&mut text).desired_width(width);
    if let Some(c) = colour {
        edit = edit.text_color(c);
    }
    let size = egui::vec2(width, ui.spacing().interact_size.y);
    let response = ui.add_sized(size, edit).accessible_name(label);
    if response.lost_focus() {
        return (text.trim() != shown).then_some(text);
    }
    if response.has_focus() {
        state.editing = Some((key.clone(), text));
    }
    None
}

/// The engine with term `index` of `variable` named `name` with `shape`, validated.
fn set_term(
    engine: &Engine,
    variable: &str,
    index: usize,
    name: &str,
    shape: Shape,
) -> Result<Engine, DesignError> {
    Ok(engine.with_term(variable, index, Term::new(name, shape))?)
}
