//! The control bar along the top (the run's controls, the editor's tools, the panel
//! toggles) and the status line along the bottom.

use egui::Ui;

use crate::app::change::Change;
use crate::app::editor::{Editor, Selection, Tool};
use crate::app::runner::{Runner, Speed};
use crate::app::session::Session;
use crate::app::view::{Notice, View};
use crate::experiment::RunOutcome;
use crate::nav::Method;
use crate::sim::{Mode, Outcome, TimeoutReason};

use super::ERROR;

/// The control bar: the run's controls (which edit the session), the editor's tools (the
/// editor) and the panel toggles (the view), in one wrapped row. Returns the messages of
/// refused actions.
pub(crate) fn controls_ui(
    ui: &mut Ui,
    session: &mut Session,
    editor: &mut Editor,
    view: &mut View,
) -> Vec<Change> {
    ui.horizontal_wrapped(|ui| {
        // A little tighter than egui's default, so that the whole bar fits on one line at
        // 1280 px; narrower windows wrap it.
        ui.spacing_mut().item_spacing.x = 6.0;
        let mut changes = run_controls_ui(ui, session, editor);
        ui.separator();
        changes.extend(edit_tools_ui(ui, editor));
        ui.separator();
        panel_toggles_ui(ui, view);
        changes
    })
    .inner
}

/// Play, step, reset, speed, method and compare. A restart runs `editor`'s scenario;
/// returns why a run could not start.
fn run_controls_ui(ui: &mut Ui, session: &mut Session, editor: &Editor) -> Vec<Change> {
    let mut problems: Vec<Option<Notice>> = Vec::new();
    let play_label = if session.runner.playing {
        "Pause"
    } else {
        "Play"
    };
    if ui.button(play_label).on_hover_text("Space").clicked() {
        problems.push(session.toggle_play(editor));
    }
    if ui
        .button("Step")
        .on_hover_text("one fixed step (.)")
        .clicked()
    {
        session.step();
    }
    if ui.button("Reset").clicked() {
        problems.push(session.restart(editor));
    }
    let speed = session.runner.speed;
    let speed_menu = egui::ComboBox::from_id_salt("speed")
        .width(52.0)
        .selected_text(speed.label())
        .show_ui(ui, |ui| {
            for preset in Speed::PRESETS {
                if ui
                    .selectable_label(preset == speed, preset.label())
                    .clicked()
                {
                    session.set_speed(preset);
                }
            }
        });
    // The label is only the factor ("1x"): with the paper's variant as a third method the
    // bar no longer fitted one line at 1280 px.
    let _ = speed_menu
        .response
        .on_hover_text("simulation speed")
        .accessible_name("speed");
    ui.separator();
    for method in Method::EVERY {
        if ui
            .selectable_label(session.method == method, method.name())
            .clicked()
        {
            problems.push(session.set_method(method, editor));
        }
    }
    let mut compare = session.compare;
    if ui
        .checkbox(&mut compare, "compare")
        .on_hover_text("run the other method from the same start as a ghost")
        .changed()
    {
        problems.push(session.set_compare(compare, editor));
    }
    problems.into_iter().flatten().map(Change::Notice).collect()
}

/// The editor's tools, snapping, undo/redo and Delete. Returns why a delete was refused.
fn edit_tools_ui(ui: &mut Ui, editor: &mut Editor) -> Vec<Change> {
    let mut changes = Vec::new();
    for tool in Tool::ALL {
        if ui
            .selectable_label(editor.tool == tool, tool.label())
            .clicked()
        {
            editor.cancel();
            editor.tool = tool;
        }
    }
    ui.checkbox(&mut editor.snap.enabled, "snap");
    if editor.snap.enabled {
        ui.add(
            egui::DragValue::new(&mut editor.snap.grid)
                .range(0.01..=2.0)
                .speed(0.01)
                .suffix(" m"),
        );
    }
    ui.separator();
    if ui
        .add_enabled(editor.can_undo(), egui::Button::new("Undo"))
        .on_hover_text("Ctrl+Z")
        .clicked()
    {
        editor.undo();
    }
    if ui
        .add_enabled(editor.can_redo(), egui::Button::new("Redo"))
        .on_hover_text("Ctrl+Shift+Z")
        .clicked()
    {
        editor.redo();
    }
    let deletable = matches!(editor.selection(), Some(Selection::Obstacle(_)));
    if ui
        .add_enabled(deletable, egui::Button::new("Delete"))
        .clicked()
        && let Err(problem) = editor.delete_selected()
    {
        changes.push(Notice::error(problem.to_string()).into());
    }
    changes
}

/// Which side panels are shown, and Fit (its hover names `F`, following the robot).
fn panel_toggles_ui(ui: &mut Ui, view: &mut View) {
    ui.checkbox(&mut view.show_tuning, "tuning");
    ui.checkbox(&mut view.show_telemetry, "telemetry");
    if ui
        .button("Fit")
        .on_hover_text("the whole arena in view; F follows the robot (F again, or a pan, stops)")
        .clicked()
    {
        view.fit_requested = true;
        view.follow_robot = false;
    }
}

/// "method · behaviour · outcome · t · steps/s", a refused edit, and the last message (which
/// the user may dismiss).
pub(crate) fn status_ui(
    ui: &mut Ui,
    runner: &Runner,
    editor: &Editor,
    notice: &mut Option<Notice>,
) {
    ui.horizontal(|ui| {
        let sim = &runner.primary.sim;
        let behaviour = sim
            .last_decision()
            .mode
            .map(Mode::abbreviation)
            .unwrap_or("-");
        let outcome = match sim.outcome() {
            None if runner.playing => RunOutcome::Running.to_string(),
            None => "paused".to_owned(),
            Some(outcome) => match runner.primary.arrival(runner.optimal_length()) {
                Some(arrival) => format!("{} in {}", outcome_text(outcome), arrival.text()),
                None => outcome_text(outcome),
            },
        };
        ui.label(format!(
            "{} | behaviour {} | {} | t = {:.2} s | {:.0} steps/s",
            runner.primary.method,
            behaviour,
            outcome,
            sim.time(),
            runner.steps_per_second()
        ));
        if let Some(ghost) = &runner.ghost {
            let ghost_outcome = ghost
                .sim
                .outcome()
                .map(outcome_text)
                .unwrap_or_else(|| RunOutcome::Running.to_string());
            ui.separator();
            ui.label(format!("ghost {}: {}", ghost.method, ghost_outcome));
        }
        if let Some(problem) = editor.error() {
            ui.separator();
            ui.colored_label(ERROR, format!("edit refused: {problem}"));
        }
    });
    if let Some(shown) = notice.clone() {
        ui.horizontal(|ui| {
            if shown.is_error {
                ui.colored_label(ERROR, &shown.text);
            } else {
                ui.label(&shown.text);
            }
            if ui.small_button("dismiss").clicked() {
                *notice = None;
            }
        });
    }
}

/// The words for an outcome in the status line.
pub fn outcome_text(outcome: Outcome) -> String {
    match outcome {
        Outcome::ReachedTarget => "reached the target".to_owned(),
        Outcome::Collided { obstacle: Some(i) } => format!("collided with obstacle {i}"),
        Outcome::Collided { obstacle: None } => "collided with an arena wall".to_owned(),
        Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit,
        } => "timed out".to_owned(),
        Outcome::TimedOut {
            reason: TimeoutReason::Loop,
        } => "timed out (loop)".to_owned(),
    }
}
