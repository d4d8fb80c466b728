//! The panels. [`App::ui`] lays out the whole window in one egui pass: the control bar, the
//! files panel and inspector, the tuning panel, the telemetry plots, the status line and the
//! scene. Each panel is a `*_ui` function taking the state it edits.

pub mod file_dialog;
pub mod scene;
pub mod telemetry;
pub mod tune_panel;
pub mod tuning;

use egui::{Color32, Key, Modifiers, Ui};

use crate::app::editor::{Selection, Tool};
use crate::app::runner::Speed;
use crate::app::state::{App, PendingAction};
use crate::nav::Method;
use crate::scenario::ObstacleSpec;
use crate::sim::{Mode, Outcome, TimeoutReason};

const ERROR: Color32 = Color32::from_rgb(255, 110, 110);

/// Where the frame's plot style is kept in egui's memory (see [`lean_plots`]).
fn lean_plots_id() -> egui::Id {
    egui::Id::unique("fuzzynav lean plots")
}

/// Whether plots are drawn lean (no grid lines, no background fill, only a thin frame), as
/// [`App::lean_plots`] says; [`App::ui`] puts the flag into egui's memory each frame, so the
/// plot helpers need no extra argument and there is no process-wide setting. Every pixel
/// egui shades costs a software rasteriser (lavapipe) dearly: the plots' backgrounds alone
/// were a third of the window's egui pixels, and the grid roughly doubled a plot's lines.
pub fn lean_plots(ui: &Ui) -> bool {
    ui.ctx()
        .data(|d| d.get_temp::<bool>(lean_plots_id()))
        .unwrap_or(false)
}

/// `plot` in the window's plot style (see [`lean_plots`]).
pub fn styled_plot<'a>(ui: &Ui, plot: egui_plot::Plot<'a>) -> egui_plot::Plot<'a> {
    let full = !lean_plots(ui);
    plot.show_grid(full).show_background(full)
}

/// Draws the thin frame a lean plot has in place of its background, once it is shown.
pub fn frame_lean_plot<R>(ui: &Ui, response: &egui_plot::PlotResponse<R>) {
    if lean_plots(ui) {
        ui.painter().rect_stroke(
            *response.transform.frame(),
            2,
            ui.visuals().widgets.noninteractive.bg_stroke,
            egui::StrokeKind::Inside,
        );
    }
}

impl App {
    /// One frame of the whole window: advances the simulation by the frame's time, handles
    /// shortcuts, then draws every panel.
    pub fn ui(&mut self, ui: &mut Ui) {
        let dt = ui.input(|i| i.stable_dt);
        let lean = self.lean_plots;
        ui.ctx().data_mut(|d| d.insert_temp(lean_plots_id(), lean));
        self.sync_simulation();
        self.runner.advance(f64::from(dt));
        self.shortcuts(ui);

        let frame = self.panel_frame(ui);
        egui::Panel::top("controls")
            .frame(frame)
            .show(ui, |ui| controls_ui(ui, self));
        egui::Panel::bottom("status")
            .frame(frame)
            .show(ui, |ui| status_ui(ui, self));
        if self.show_telemetry {
            // A fixed height: plots sized from the available height would shrink a resizable
            // panel a little every frame.
            egui::Panel::bottom("telemetry")
                .resizable(false)
                .exact_size(170.0)
                .frame(frame)
                .show(ui, |ui| {
                    telemetry::telemetry_ui(ui, &self.runner.primary, self.runner.ghost.as_ref())
                });
        }
        egui::Panel::left("files")
            .frame(frame)
            .resizable(true)
            .default_size(230.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("left scroll")
                    .show(ui, |ui| {
                        files_ui(ui, self);
                        ui.separator();
                        inspector_ui(ui, self);
                    });
            });
        let pressed_at = ui.input(|i| {
            i.pointer
                .any_pressed()
                .then(|| i.pointer.press_origin())
                .flatten()
        });
        if self.show_tuning {
            let panel = egui::Panel::right("tuning")
                .frame(frame)
                .resizable(true)
                .default_size(340.0)
                .show(ui, |ui| {
                    tuning::tuning_ui(ui, self);
                });
            if let Some(at) = pressed_at {
                self.tuning.focused = panel.response.rect.contains(at);
            }
        } else {
            self.tuning.focused = false;
        }
        egui::CentralPanel::no_frame().show(ui, |ui| {
            scene::scene_ui(ui, self);
        });
        dropped_files_ui(ui, self);
        file_dialog::file_browser_ui(ui.ctx(), self);
        tune_panel::tune_window_ui(ui.ctx(), self);
        pending_ui(ui, self);
        self.sync_simulation();
        if self.runner.playing {
            ui.ctx().request_repaint();
        }
    }

    /// The frame of the side, top and bottom panels: egui's own, without its fill when the
    /// window has already cleared to that colour.
    fn panel_frame(&self, ui: &Ui) -> egui::Frame {
        let frame = egui::Frame::side_top_panel(ui.style());
        if self.panels_on_cleared_frame {
            frame.fill(Color32::TRANSPARENT)
        } else {
            frame
        }
    }

    fn shortcuts(&mut self, ui: &mut Ui) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        // Keys are global unless a text field is being typed in: a button keeps focus after
        // a click, and Space must not also activate it.
        ui.ctx().memory_mut(|m| {
            if let Some(id) = m.focused() {
                m.surrender_focus(id);
            }
        });
        let (redo, undo, save, open, delete, escape, enter, step) = ui.input_mut(|i| {
            let redo = i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
                || i.consume_key(Modifiers::COMMAND, Key::Y);
            (
                redo,
                i.consume_key(Modifiers::COMMAND, Key::Z),
                i.consume_key(Modifiers::COMMAND, Key::S),
                i.consume_key(Modifiers::COMMAND, Key::O),
                i.consume_key(Modifiers::NONE, Key::Delete)
                    || i.consume_key(Modifiers::NONE, Key::Backspace),
                i.consume_key(Modifiers::NONE, Key::Escape),
                i.consume_key(Modifiers::NONE, Key::Enter),
                i.consume_key(Modifiers::NONE, Key::Period),
            )
        });
        let (space_pressed, space_released) =
            ui.input(|i| (i.key_pressed(Key::Space), i.key_released(Key::Space)));
        if space_pressed {
            self.space_pan_used = false;
        }
        if space_released && !self.space_pan_used {
            self.toggle_play();
        }
        // Ctrl+Z belongs to the panel the user last pressed in.
        if self.tuning.focused && self.show_tuning {
            if redo {
                self.redo_controller();
            } else if undo {
                self.undo_controller();
            }
        } else if redo {
            self.editor.redo();
        } else if undo {
            self.editor.undo();
        }
        if save {
            self.save_or_browse();
        }
        if open {
            self.browse(file_dialog::Purpose::Open);
        }
        if delete && let Err(problem) = self.editor.delete_selected() {
            self.report(problem.to_string());
        }
        if escape {
            self.editor.cancel();
        }
        if enter
            && self.editor.tool == Tool::Polygon
            && !self.editor.polygon_draft().is_empty()
            && let Err(problem) = self.editor.finish_polygon()
        {
            self.report(problem.to_string());
        }
        if step {
            self.runner.playing = false;
            self.runner.step_once();
        }
    }

    /// Opens the file named in the path field (Ctrl+O, the Open button).
    pub fn open_path_field(&mut self) {
        let path = self.path_field.trim().to_owned();
        if path.is_empty() {
            self.report("type the path of a .ron scenario in the path field");
        } else {
            self.request_open(path.into());
        }
    }
}

/// The control bar: simulation controls, method and compare, editor tools, undo/redo.
pub fn controls_ui(ui: &mut Ui, app: &mut App) {
    ui.horizontal_wrapped(|ui| {
        // A little tighter than egui's default, so that the whole bar fits on one line at
        // 1280 px; narrower windows wrap it.
        ui.spacing_mut().item_spacing.x = 6.0;
        let play_label = if app.runner.playing { "Pause" } else { "Play" };
        if ui.button(play_label).on_hover_text("Space").clicked() {
            app.toggle_play();
        }
        if ui
            .button("Step")
            .on_hover_text("one fixed step (.)")
            .clicked()
        {
            app.runner.playing = false;
            app.runner.step_once();
        }
        if ui.button("Reset").clicked() {
            app.rebuild();
        }
        let speed = app.runner.speed;
        let speed_menu = egui::ComboBox::from_id_salt("speed")
            .width(52.0)
            .selected_text(speed.label())
            .show_ui(ui, |ui| {
                for preset in Speed::PRESETS {
                    if ui
                        .selectable_label(preset == speed, preset.label())
                        .clicked()
                    {
                        app.set_speed(preset);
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
                .selectable_label(app.method == method, method.name())
                .clicked()
            {
                app.set_method(method);
            }
        }
        let mut compare = app.compare;
        if ui
            .checkbox(&mut compare, "compare")
            .on_hover_text("run the other method from the same start as a ghost")
            .changed()
        {
            app.set_compare(compare);
        }
        ui.separator();
        for tool in Tool::ALL {
            if ui
                .selectable_label(app.editor.tool == tool, tool.label())
                .clicked()
            {
                app.editor.cancel();
                app.editor.tool = tool;
            }
        }
        ui.checkbox(&mut app.editor.snap.enabled, "snap");
        if app.editor.snap.enabled {
            ui.add(
                egui::DragValue::new(&mut app.editor.snap.grid)
                    .range(0.01..=2.0)
                    .speed(0.01)
                    .suffix(" m"),
            );
        }
        ui.separator();
        if ui
            .add_enabled(app.editor.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("Ctrl+Z")
            .clicked()
        {
            app.editor.undo();
        }
        if ui
            .add_enabled(app.editor.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("Ctrl+Shift+Z")
            .clicked()
        {
            app.editor.redo();
        }
        let deletable = matches!(app.editor.selection(), Some(Selection::Obstacle(_)));
        if ui
            .add_enabled(deletable, egui::Button::new("Delete"))
            .clicked()
            && let Err(problem) = app.editor.delete_selected()
        {
            app.report(problem.to_string());
        }
        ui.separator();
        ui.checkbox(&mut app.show_tuning, "tuning");
        ui.checkbox(&mut app.show_telemetry, "telemetry");
        if ui.button("Fit").clicked() {
            app.fit_requested = true;
        }
    });
}

/// Open/save with a path field, the bundled scenario list and the unsaved marker.
pub fn files_ui(ui: &mut Ui, app: &mut App) {
    ui.heading("Scenario");
    let marker = if app.is_dirty() {
        " (unsaved changes)"
    } else {
        ""
    };
    ui.label(format!("{}{marker}", app.scenario().name));
    ui.horizontal(|ui| {
        let label = ui.label("path");
        let field = ui
            .add(egui::TextEdit::singleline(&mut app.path_field).desired_width(170.0))
            .labelled_by(label.id);
        if field.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) {
            app.open_path_field();
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Open…")
            .on_hover_text("browse for a scenario (Ctrl+O); or type a path above and press Enter")
            .clicked()
        {
            app.browse(file_dialog::Purpose::Open);
        }
        if ui.button("Save").on_hover_text("Ctrl+S").clicked() {
            app.save_or_browse();
        }
        if ui.button("Save As…").clicked() {
            app.browse(file_dialog::Purpose::SaveAs);
        }
    });
    if !app.bundled.is_empty() {
        egui::CollapsingHeader::new("Bundled scenarios")
            .default_open(true)
            .show(ui, |ui| {
                let current = app.document.path.clone();
                for path in app.bundled.clone() {
                    let name = path
                        .file_stem()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default();
                    let selected = current.as_ref() == Some(&path);
                    if ui.selectable_label(selected, name).clicked() {
                        app.request_open(path);
                    }
                }
            });
    }
}

/// A numeric field that edits the scenario through the editor (validated, undoable).
fn number_ui(
    ui: &mut Ui,
    app: &mut App,
    label: &str,
    value: f64,
    speed: f64,
    set: impl FnOnce(&mut crate::scenario::Scenario, f64),
) {
    let label_response = ui.label(label);
    let mut edited = value;
    let unit = if label.contains('°') { "°" } else { " m" };
    let response = ui
        .add(
            egui::DragValue::new(&mut edited)
                .speed(speed)
                .max_decimals(3)
                .suffix(unit),
        )
        // Screen readers (and tests) find the field by its label.
        .labelled_by(label_response.id);
    // One drag, or one spell of typing, is one undo step.
    let group = response.id.value();
    if response.changed()
        && edited != value
        && let Err(problem) = app.editor.apply_in_group(group, |s| set(s, edited))
    {
        app.report(format!("refused: {problem}"));
    }
    if response.drag_stopped() || response.lost_focus() {
        app.editor.end_group();
    }
    ui.end_row();
}

/// The selected thing's fields, editable by typing (degrees in the UI, metres elsewhere).
pub fn inspector_ui(ui: &mut Ui, app: &mut App) {
    ui.heading("Selection");
    let Some(selection) = app.editor.selection() else {
        ui.weak("click an obstacle, the start or the target");
        return;
    };
    egui::Grid::new("inspector")
        .num_columns(2)
        .show(ui, |ui| match selection {
            Selection::Start => {
                let start = app.scenario().start;
                number_ui(ui, app, "x (m)", start.x, 0.01, |s, v| s.start.x = v);
                number_ui(ui, app, "y (m)", start.y, 0.01, |s, v| s.start.y = v);
                number_ui(ui, app, "heading (°)", start.heading_deg, 1.0, |s, v| {
                    s.start.heading_deg = v
                });
            }
            Selection::Target => {
                let target = app.scenario().target;
                number_ui(ui, app, "x (m)", target.x, 0.01, |s, v| s.target.x = v);
                number_ui(ui, app, "y (m)", target.y, 0.01, |s, v| s.target.y = v);
            }
            Selection::Obstacle(i) => {
                let Some(obstacle) = app.scenario().obstacles.get(i).cloned() else {
                    return;
                };
                ui.label("kind");
                ui.label(obstacle.kind());
                ui.end_row();
                obstacle_fields_ui(ui, app, i, &obstacle);
            }
        });
}

fn obstacle_fields_ui(ui: &mut Ui, app: &mut App, i: usize, obstacle: &ObstacleSpec) {
    macro_rules! field {
        ($label:expr, $value:expr, $speed:expr, $pattern:pat => $target:expr) => {
            number_ui(ui, app, $label, $value, $speed, move |s, v| {
                if let Some($pattern) = s.obstacles.get_mut(i) {
                    *$target = v;
                }
            })
        };
    }
    match obstacle {
        ObstacleSpec::Rectangle {
            min,
            max,
            angle_deg,
            ..
        } => {
            field!("min x (m)", min.0, 0.01, ObstacleSpec::Rectangle { min, .. } => &mut min.0);
            field!("min y (m)", min.1, 0.01, ObstacleSpec::Rectangle { min, .. } => &mut min.1);
            field!("max x (m)", max.0, 0.01, ObstacleSpec::Rectangle { max, .. } => &mut max.0);
            field!("max y (m)", max.1, 0.01, ObstacleSpec::Rectangle { max, .. } => &mut max.1);
            field!("angle (°)", *angle_deg, 1.0, ObstacleSpec::Rectangle { angle_deg, .. } => angle_deg);
        }
        ObstacleSpec::Circle { center, radius, .. } => {
            field!("centre x (m)", center.0, 0.01, ObstacleSpec::Circle { center, .. } => &mut center.0);
            field!("centre y (m)", center.1, 0.01, ObstacleSpec::Circle { center, .. } => &mut center.1);
            field!("radius (m)", *radius, 0.01, ObstacleSpec::Circle { radius, .. } => radius);
        }
        ObstacleSpec::Wall {
            from,
            to,
            thickness,
            ..
        } => {
            field!("from x (m)", from.0, 0.01, ObstacleSpec::Wall { from, .. } => &mut from.0);
            field!("from y (m)", from.1, 0.01, ObstacleSpec::Wall { from, .. } => &mut from.1);
            field!("to x (m)", to.0, 0.01, ObstacleSpec::Wall { to, .. } => &mut to.0);
            field!("to y (m)", to.1, 0.01, ObstacleSpec::Wall { to, .. } => &mut to.1);
            field!("thickness (m)", *thickness, 0.005, ObstacleSpec::Wall { thickness, .. } => thickness);
        }
        ObstacleSpec::Polygon { vertices, .. } => {
            ui.label("corners");
            ui.label(vertices.len().to_string());
            ui.end_row();
            ui.label("");
            ui.weak("drag the corner handles");
            ui.end_row();
        }
    }
}

/// "method · behaviour · outcome · t · steps/s" and the last message.
pub fn status_ui(ui: &mut Ui, app: &mut App) {
    ui.horizontal(|ui| {
        let sim = &app.runner.primary.sim;
        let behaviour = sim
            .last_decision()
            .mode
            .map(Mode::abbreviation)
            .unwrap_or("-");
        let outcome = match sim.outcome() {
            None if app.runner.playing => "running".to_owned(),
            None => "paused".to_owned(),
            Some(outcome) => outcome_text(outcome),
        };
        ui.label(format!(
            "{} | behaviour {} | {} | t = {:.2} s | {:.0} steps/s",
            app.runner.primary.method,
            behaviour,
            outcome,
            sim.time(),
            app.runner.steps_per_second()
        ));
        if let Some(ghost) = &app.runner.ghost {
            let ghost_outcome = ghost
                .sim
                .outcome()
                .map(outcome_text)
                .unwrap_or_else(|| "running".to_owned());
            ui.separator();
            ui.label(format!("ghost {}: {}", ghost.method, ghost_outcome));
        }
        if let Some(problem) = app.editor.error() {
            ui.separator();
            ui.colored_label(ERROR, format!("edit refused: {problem}"));
        }
    });
    if let Some(notice) = app.notice.clone() {
        ui.horizontal(|ui| {
            if notice.is_error {
                ui.colored_label(ERROR, &notice.text);
            } else {
                ui.label(&notice.text);
            }
            if ui.small_button("dismiss").clicked() {
                app.notice = None;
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

/// Files dragged over the window: a hint while they hover, and the first dropped `.ron`
/// opened (through the unsaved-changes prompt). egui-winit delivers the operating system's
/// drops as egui input, so this is the same code under a test harness.
fn dropped_files_ui(ui: &mut Ui, app: &mut App) {
    let (hovering, dropped) = ui.input(|i| {
        let dropped: Vec<_> = i
            .raw
            .dropped_files
            .iter()
            .map(|f| f.path().to_path_buf())
            .collect();
        (!i.raw.hovered_files.is_empty(), dropped)
    });
    if hovering {
        let screen = ui.ctx().content_rect();
        let painter = ui.ctx().layer_painter(egui::LayerId::new(
            egui::Order::Foreground,
            egui::Id::unique("drop hint"),
        ));
        painter.rect_filled(screen, 0.0, Color32::from_black_alpha(160));
        painter.text(
            screen.center(),
            egui::Align2::CENTER_CENTER,
            "drop a .ron scenario (or a ROS map) to open it",
            egui::FontId::proportional(24.0),
            Color32::WHITE,
        );
    }
    let Some(first) = dropped.first() else {
        return;
    };
    if first.extension().is_some_and(|e| e == "ron") || crate::scenario::map::is_map_file(first) {
        app.request_open(first.clone());
    } else {
        app.report(format!(
            "{} is not a .ron scenario or a ROS map",
            first.display()
        ));
    }
}

/// The "unsaved changes" prompt before anything would be lost.
fn pending_ui(ui: &mut Ui, app: &mut App) {
    let Some(pending) = app.pending.clone() else {
        return;
    };
    let what = match &pending {
        PendingAction::Open(path) => format!("open {}", path.display()),
        PendingAction::Quit => "quit".to_owned(),
    };
    egui::Modal::new(egui::Id::unique("unsaved changes")).show(ui.ctx(), |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "The scenario has unsaved changes. Save them before you {what}?"
        ));
        ui.horizontal(|ui| {
            if ui.button("Save").clicked() {
                app.save_then_pending();
            }
            if ui.button("Discard changes").clicked() {
                app.confirm_pending();
            }
            if ui.button("Cancel").clicked() {
                app.pending = None;
            }
        });
    });
}
