//! The fuzzy designer panel: each variable's terms plotted and editable (drag a handle, type a
//! value, change a term's type, add, remove or rename terms, edit the range), the rules as a
//! table or text with their live firing strengths, a control-surface view, and undo/redo of
//! every controller edit. The edited engine goes into the running navigators at once; the
//! navigator's inputs and outputs themselves are fixed, so an engine it cannot drive is
//! refused with a message that names what does not match.

mod rules;
mod surface_view;
mod terms;

use std::path::Path;
use std::sync::Arc;

use egui::{Color32, Ui};

use super::file_dialog::Purpose;
use crate::app::change::Change;
use crate::app::controller_history::ControllerHistory;
use crate::app::runner::Runner;
use crate::app::session::Session;
use crate::app::view::Notice;
use crate::fuzzy::{Engine, Explanation};
use crate::nav::{ControllerKind, Controllers};

pub use rules::{RuleView, TableRule};
pub use surface_view::SurfaceState;
use terms::{VariableView, variable_ui};

/// Points per plotted aggregated output set.
const CURVE_SAMPLES: usize = 160;

/// Why the designer refused an edit; the controller stays as it was and the panel shows it.
#[derive(Debug, thiserror::Error)]
pub(crate) enum DesignError {
    /// A typed value that is not a number.
    #[error("'{text}' is not a number")]
    NotANumber {
        /// The text as typed, trimmed.
        text: String,
    },
    /// A parameter index the term's kind does not have.
    #[error("{kind} has no parameter {param}")]
    NoParameter {
        /// The term's kind.
        kind: &'static str,
        /// The index asked for.
        param: usize,
    },
    /// The term's parameters break its shape's rules (order, widths).
    #[error(transparent)]
    Shape(#[from] crate::fuzzy::ShapeError),
    /// The engine refused the edited definition (names, ranges, rules).
    #[error(transparent)]
    Engine(#[from] crate::fuzzy::EngineError),
    /// The navigator cannot drive the edited controller (a variable it feeds is missing).
    #[error(transparent)]
    Navigator(#[from] crate::nav::BindError),
    /// A controller file could not be read, did not parse, or lacks a variable.
    #[error(transparent)]
    File(#[from] crate::nav::ControllerFileError),
}

/// Which field of the panel a key names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// Parameter `param` of term `term`.
    Param,
    /// The name of term `term`.
    Name,
    /// The range's minimum (`param` 0) or maximum (1).
    Range,
    /// Rule `term`'s text (`param` 0) or weight (1).
    Rule,
}

/// Names one editable field of the panel.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ParamKey {
    /// The variable's name (empty for rules).
    pub variable: String,
    /// The term's (or rule's) index.
    pub term: usize,
    /// The parameter's index in FLL order.
    pub(crate) param: usize,
    /// Which kind of field.
    pub part: Part,
}

impl ParamKey {
    fn term(variable: &str, term: usize, param: usize) -> ParamKey {
        ParamKey {
            variable: variable.to_owned(),
            term,
            param,
            part: Part::Param,
        }
    }
    fn name(variable: &str, term: usize) -> ParamKey {
        ParamKey {
            variable: variable.to_owned(),
            term,
            param: 0,
            part: Part::Name,
        }
    }
    fn range(variable: &str, end: usize) -> ParamKey {
        ParamKey {
            variable: variable.to_owned(),
            term: 0,
            param: end,
            part: Part::Range,
        }
    }
    fn rule(rule: usize, field: usize) -> ParamKey {
        ParamKey {
            variable: String::new(),
            term: rule,
            param: field,
            part: Part::Rule,
        }
    }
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
    /// Why the last rule edit was refused (shown above the rules).
    pub rule_error: Option<String>,
    /// Where each draggable vertex was drawn last frame (screen points), so tests and the
    /// pointer can find it.
    pub vertices: Vec<(ParamKey, egui::Pos2)>,
    /// The FLL file last imported or exported, where the next FLL dialog starts.
    pub(crate) fll_path: Option<std::path::PathBuf>,
    /// Whether the panel was the last place the user pressed in: Ctrl+Z then undoes a
    /// controller edit instead of a scene edit.
    pub focused: bool,
    /// Rules as a table or as text.
    pub(crate) rule_view: RuleView,
    /// The text typed into the "new rule" line.
    pub new_rule: String,
    /// The control-surface view.
    pub surface: SurfaceState,
}

impl Default for TuningState {
    /// Shows the behaviour controller.
    fn default() -> Self {
        TuningState {
            kind: ControllerKind::Behaviour,
            editing: None,
            dragging: None,
            error: None,
            rule_error: None,
            vertices: Vec::new(),
            fll_path: None,
            focused: false,
            rule_view: RuleView::default(),
            new_rule: String::new(),
            surface: SurfaceState::default(),
        }
    }
}

impl TuningState {
    /// The screen position of a vertex as drawn last frame.
    pub fn vertex_position(&self, variable: &str, term: usize, param: usize) -> Option<egui::Pos2> {
        self.vertices
            .iter()
            .find(|(k, _)| k.variable == variable && k.term == term && k.param == param)
            .map(|(_, p)| *p)
    }

    /// Shows `kind` after an undo or redo changed it, so the user sees what came back.
    pub(crate) fn show_restored(&mut self, kind: ControllerKind) {
        self.kind = kind;
        self.error = None;
    }
}

/// A controller's tab label, shared with the Tune window so both name it alike.
pub(crate) fn kind_label(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Behaviour => "Behaviour",
        ControllerKind::Motion => "Motion",
        ControllerKind::VirtualTargets => "Virtual targets",
    }
}

/// The whole panel: edits the session's controllers (each edit goes into the running
/// navigators and the undo history at once) and reports what it asks of the rest of the
/// window (a message, a file dialog, the Tune window).
pub(crate) fn tuning_ui(
    ui: &mut Ui,
    designer: &mut TuningState,
    session: &mut Session,
) -> Vec<Change> {
    let changes = header_ui(ui, designer, session);
    let kind = designer.kind;
    let engine = session.controllers.get(kind).clone();
    let explanation = live_explanation(&session.runner, kind, &engine);
    let mut edited: Option<Engine> = None;
    designer.vertices.clear();
    egui::ScrollArea::vertical()
        .id_salt("tuning scroll")
        .auto_shrink([false, false])
        .show(ui, |ui| {
            surface_section_ui(
                ui,
                designer,
                &engine,
                explanation.as_ref().map(|(v, _)| v.as_slice()),
            );
            let history = &mut session.controller_history;
            if let Some(new) =
                variables_ui(ui, designer, history, kind, &engine, explanation.as_ref())
            {
                edited = Some(new);
            }
            let explained = explanation.as_ref().map(|(_, e)| e);
            if let Some(new) = rules::rules_ui(ui, designer, &engine, explained) {
                edited = Some(new);
            }
        });
    if let Some(new) = edited {
        match drivable(kind, &session.controllers, &new) {
            Ok(()) => {
                session.set_controller(kind, new);
                designer.error = None;
            }
            Err(problem) => designer.error = Some(crate::error_chain(&problem)),
        }
    }
    changes
}

/// The controller tabs, undo/redo, reset, files and the last refusal.
fn header_ui(ui: &mut Ui, designer: &mut TuningState, session: &mut Session) -> Vec<Change> {
    let mut changes = Vec::new();
    ui.heading("Fuzzy controllers");
    ui.horizontal(|ui| {
        for kind in ControllerKind::ALL {
            let label = kind_label(kind);
            if ui.selectable_label(designer.kind == kind, label).clicked() {
                if designer.kind != kind {
                    let engine = session.controllers.get(kind).clone();
                    designer.surface.reset_for(&engine);
                }
                designer.kind = kind;
                designer.editing = None;
            }
        }
    });
    let kind = designer.kind;
    let running = session.runner.runs().any(|run| kind.is_used_by(run.method));
    if !running {
        ui.weak("(not used by the method running now)");
    }
    ui.horizontal(|ui| {
        let history = &session.controller_history;
        let undo = ui
            .add_enabled(history.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("undo the last controller edit (Ctrl+Z in this panel)")
            .accessible_name("undo controller edit");
        let redo = ui
            .add_enabled(history.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("redo (Ctrl+Shift+Z in this panel)")
            .accessible_name("redo controller edit");
        if undo.clicked()
            && let Some(restored) = session.undo_controller()
        {
            designer.show_restored(restored);
        }
        if redo.clicked()
            && let Some(restored) = session.redo_controller()
        {
            designer.show_restored(restored);
        }
        if ui.button("Reset to default").clicked() {
            changes.push(session.reset_controller(kind).into());
            designer.error = None;
        }
        if ui
            .button("Tune…")
            .on_hover_text("tune a controller automatically on this scenario")
            .clicked()
        {
            changes.push(Change::ShowTuner);
        }
        let tuned =
            session.controllers.get(kind).to_fll() != session.default_controller(kind).to_fll();
        if tuned {
            ui.colored_label(Color32::from_rgb(255, 200, 80), "tuned");
        }
    });
    changes.extend(fll_files_ui(ui, kind));
    if let Some(error) = &designer.error {
        ui.colored_label(
            Color32::from_rgb(255, 110, 110),
            format!("refused: {error}"),
        );
    }
    ui.separator();
    changes
}

/// The collapsible control-surface view.
fn surface_section_ui(
    ui: &mut Ui,
    designer: &mut TuningState,
    engine: &Arc<Engine>,
    live: Option<&[f64]>,
) {
    let response = egui::CollapsingHeader::new("Control surface")
        .id_salt("control surface")
        .open(Some(designer.surface.open))
        .show(ui, |ui| {
            surface_view::surface_ui(ui, &mut designer.surface, engine, live);
        });
    if response.header_response.clicked() {
        designer.surface.open = !designer.surface.open;
    }
}

/// Every input and output variable with its terms.
fn variables_ui(
    ui: &mut Ui,
    designer: &mut TuningState,
    history: &mut ControllerHistory,
    kind: ControllerKind,
    engine: &Engine,
    explanation: Option<&(Vec<f64>, Explanation)>,
) -> Option<Engine> {
    let mut edited = None;
    for (index, variable) in engine.inputs().iter().enumerate() {
        let live =
            explanation.map(|(values, e)| (values.get(index).copied().unwrap_or(f64::NAN), e));
        let view = VariableView {
            name: variable.name(),
            range: variable.range(),
            terms: variable.terms(),
            marker: live.map(|(value, _)| value),
            memberships: live.and_then(|(_, e)| e.memberships.get(index).cloned()),
            aggregated: None,
        };
        if let Some(new) = variable_ui(ui, designer, history, engine, kind, view) {
            edited = Some(new);
        }
    }
    for (index, variable) in engine.outputs().iter().enumerate() {
        let out = explanation.and_then(|(_, e)| e.outputs.get(index));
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
        let view = VariableView {
            name: variable.name(),
            range: variable.range(),
            terms: variable.terms(),
            marker: aggregated.as_ref().map(|(_, value)| *value),
            memberships: out.map(|o| o.term_activations.clone()),
            aggregated: aggregated.map(|(curve, _)| curve),
        };
        if let Some(new) = variable_ui(ui, designer, history, engine, kind, view) {
            edited = Some(new);
        }
    }
    edited
}

/// The inputs the running navigator fed `kind` at the last step, in the engine's order, and
/// the engine's explanation of them.
fn live_explanation(
    runner: &Runner,
    kind: ControllerKind,
    engine: &Engine,
) -> Option<(Vec<f64>, Explanation)> {
    let inputs = runner.runs().find_map(|run| run.link.inputs(kind))?;
    let values = inputs.for_engine(engine);
    let explanation = engine.explain(&values);
    Some((values, explanation))
}

/// Whether the navigators that use `kind` can drive `engine` (its variables are theirs).
fn drivable(
    kind: ControllerKind,
    current: &Controllers,
    engine: &Engine,
) -> Result<(), DesignError> {
    let mut trial = current.clone();
    trial.set(kind, Arc::new(engine.clone()));
    Ok(trial.check_drivable(kind)?)
}

/// Export and import of the shown controller as FLL, through the file dialogs.
fn fll_files_ui(ui: &mut Ui, kind: ControllerKind) -> Option<Change> {
    ui.horizontal(|ui| {
        let mut asked = None;
        if ui.button("Export FLL…").clicked() {
            asked = Some(Change::Browse(Purpose::ExportFll(kind)));
        }
        if ui
            .button("Import FLL…")
            .on_hover_text("replace this controller with an FLL or MATLAB .fis file")
            .clicked()
        {
            asked = Some(Change::Browse(Purpose::ImportFll(kind)));
        }
        asked
    })
    .inner
}

/// Writes the `kind` controller to `path` as FLL, atomically; the next FLL dialog starts
/// there. Returns what to tell the user.
pub(crate) fn export_fll_file(
    session: &Session,
    designer: &mut TuningState,
    kind: ControllerKind,
    path: &Path,
) -> Notice {
    let text = session.controllers.get(kind).to_fll();
    match crate::files::write_atomically(path, text.as_bytes()) {
        Ok(()) => {
            designer.fll_path = Some(path.to_path_buf());
            Notice::info(format!("exported {}", path.display()))
        }
        Err(e) => Notice::error(format!(
            "cannot export {}: {}",
            path.display(),
            crate::error_chain(&e)
        )),
    }
}

/// Replaces the `kind` controller with the FLL file at `path`, if it parses and the
/// navigators can drive it; otherwise keeps the current one. Returns what to tell the user.
pub(crate) fn import_fll_file(
    session: &mut Session,
    designer: &mut TuningState,
    kind: ControllerKind,
    path: &Path,
) -> Notice {
    match import_fll(path, kind, &session.controllers) {
        Ok(engine) => {
            session.set_controller(kind, engine);
            designer.fll_path = Some(path.to_path_buf());
            Notice::info(format!("imported {}", path.display()))
        }
        Err(e) => Notice::error(format!("cannot import: {}", crate::error_chain(&e))),
    }
}

/// Reads an FLL or `.fis` file and checks that the navigators can drive it before it is
/// used.
fn import_fll(
    path: &Path,
    kind: ControllerKind,
    current: &Controllers,
) -> Result<Engine, DesignError> {
    let engine = crate::nav::controller_files::load_controller(kind, path)?;
    drivable(kind, current, &engine)?;
    Ok(engine)
}
