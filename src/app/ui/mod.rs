//! The panels. [`App::ui`] lays out the whole window in one egui pass: the control bar, the
//! files panel and inspector, the tuning panel, the telemetry plots, the status line and the
//! scene. Each panel is a `*_ui` function taking the part of the state it edits and
//! returning what it asks of the rest as [`Change`](crate::app::change::Change)s, which the
//! frame applies as soon as the panel returns.

pub(crate) mod controls;
pub mod file_dialog;
pub mod files;
pub(crate) mod inspector;
pub mod scene;
pub(crate) mod shortcuts;
pub mod telemetry;
pub mod tune_panel;
pub mod tuning;

use egui::{Color32, Ui};

use crate::app::editor::Tool;
use crate::app::state::App;

pub use controls::outcome_text;
use shortcuts::Keys;

const ERROR: Color32 = Color32::from_rgb(255, 110, 110);

/// Where the frame's plot style is kept in egui's memory (see [`lean_plots`]).
fn lean_plots_id() -> egui::Id {
    egui::Id::unique("fuzzynav lean plots")
}

/// Whether plots are drawn lean (no grid lines, no background fill, only a thin frame), as
/// [`crate::app::View::lean_plots`] says; [`App::ui`] puts the flag into egui's memory each frame, so the
/// plot helpers need no extra argument and there is no process-wide setting. Every pixel
/// egui shades costs a software rasteriser (lavapipe) dearly: the plots' backgrounds alone
/// were a third of the window's egui pixels, and the grid roughly doubled a plot's lines.
pub fn lean_plots(ui: &Ui) -> bool {
    ui.ctx()
        .data(|d| d.get_temp::<bool>(lean_plots_id()))
        .unwrap_or(false)
}

/// `plot` in the window's plot style (see [`lean_plots`]).
pub(crate) fn styled_plot<'a>(ui: &Ui, plot: egui_plot::Plot<'a>) -> egui_plot::Plot<'a> {
    let full = !lean_plots(ui);
    plot.show_grid(full).show_background(full)
}

/// Draws the thin frame a lean plot has in place of its background, once it is shown.
pub(crate) fn frame_lean_plot<R>(ui: &Ui, response: &egui_plot::PlotResponse<R>) {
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
    /// shortcuts, then draws every panel, applying what each reports before the next draws.
    pub fn ui(&mut self, ui: &mut Ui) {
        let dt = ui.input(|i| i.stable_dt);
        let lean = self.view.lean_plots;
        ui.ctx().data_mut(|d| d.insert_temp(lean_plots_id(), lean));
        self.sync_simulation();
        self.session.runner.advance(f64::from(dt));
        if let Some(keys) = Keys::read(ui) {
            self.follow_keys(keys);
        }

        let frame = self.panel_frame(ui);
        egui::Panel::top("controls").frame(frame).show(ui, |ui| {
            let changes = controls::controls_ui(
                ui,
                &mut self.session,
                &mut self.document.editor,
                &mut self.view,
            );
            self.apply(changes);
        });
        egui::Panel::bottom("status").frame(frame).show(ui, |ui| {
            controls::status_ui(
                ui,
                &self.session.runner,
                &self.document.editor,
                &mut self.view.notice,
            );
        });
        if self.view.show_telemetry {
            // A fixed height: plots sized from the available height would shrink a resizable
            // panel a little every frame.
            let runner = &self.session.runner;
            egui::Panel::bottom("telemetry")
                .resizable(false)
                .exact_size(170.0)
                .frame(frame)
                .show(ui, |ui| {
                    telemetry::telemetry_ui(ui, &runner.primary, runner.ghost.as_ref())
                });
        }
        egui::Panel::left("files")
            .frame(frame)
            .resizable(true)
            .default_size(230.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .id_salt("left scroll")
                    .show(ui, |ui| self.left_panel_ui(ui));
            });
        let pressed_at = ui.input(|i| {
            i.pointer
                .any_pressed()
                .then(|| i.pointer.press_origin())
                .flatten()
        });
        if self.view.show_tuning {
            let panel = egui::Panel::right("tuning")
                .frame(frame)
                .resizable(true)
                .default_size(340.0)
                .show(ui, |ui| {
                    let changes = tuning::tuning_ui(ui, &mut self.view.designer, &mut self.session);
                    self.apply(changes);
                });
            if let Some(at) = pressed_at {
                self.view.designer.focused = panel.response.rect.contains(at);
            }
        } else {
            self.view.designer.focused = false;
        }
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let changes = scene::scene_ui(
                ui,
                &mut self.view,
                &mut self.document.editor,
                &self.session.runner,
            );
            self.apply(changes);
        });
        let dropped = files::dropped_files_ui(ui);
        self.apply(dropped);
        let chosen = file_dialog::file_browser_ui(
            ui.ctx(),
            &mut self.view.dialogs,
            self.document.path.as_deref(),
            self.recent.paths(),
        );
        for (purpose, path) in chosen {
            self.carry_out(purpose, &path);
        }
        let tuned = tune_panel::tune_window_ui(
            ui.ctx(),
            &mut self.view.tuner,
            &self.session,
            self.document.scenario(),
        );
        self.apply(tuned);
        if let Some(answer) = files::pending_ui(ui, self.view.dialogs.pending.as_ref()) {
            self.answer_pending(answer);
        }
        if let Some(restore) = files::recovery_ui(ui, self.view.dialogs.recovered.as_ref()) {
            self.answer_recovery(restore);
        }
        let now = ui.input(|i| i.time);
        self.keep_recovery(now);
        self.sync_simulation();
        if self.session.runner.playing {
            ui.ctx().request_repaint();
        }
    }

    /// The left panel: the files panel, the bundled scenarios and the inspector, each
    /// change applied before the next part draws (an opened file shows at once).
    fn left_panel_ui(&mut self, ui: &mut Ui) {
        let changes = files::files_ui(ui, &self.document, &mut self.view.files);
        self.apply(changes);
        let clicked =
            files::bundled_ui(ui, self.document.path.as_deref(), &self.view.files.bundled);
        self.apply(clicked);
        ui.separator();
        let changes = inspector::inspector_ui(ui, &mut self.document.editor);
        self.apply(changes);
    }

    /// The frame of the side, top and bottom panels: egui's own, without its fill when the
    /// window has already cleared to that colour.
    fn panel_frame(&self, ui: &Ui) -> egui::Frame {
        let frame = egui::Frame::side_top_panel(ui.style());
        if self.view.panels_on_cleared_frame {
            frame.fill(Color32::TRANSPARENT)
        } else {
            frame
        }
    }

    /// Does what this frame's shortcuts ask. Ctrl+Z belongs to the panel the user last
    /// pressed in: the designer's controller history, or the scene's.
    fn follow_keys(&mut self, keys: Keys) {
        if keys.space_pressed {
            self.view.space_pan_used = false;
        }
        if keys.space_released && !self.view.space_pan_used {
            let problem = self.session.toggle_play(&self.document.editor);
            self.view.notify(problem);
        }
        if self.view.designer.focused && self.view.show_tuning {
            let restored = if keys.redo {
                self.session.redo_controller()
            } else if keys.undo {
                self.session.undo_controller()
            } else {
                None
            };
            if let Some(kind) = restored {
                self.view.designer.show_restored(kind);
            }
        } else if keys.redo {
            self.document.editor.redo();
        } else if keys.undo {
            self.document.editor.undo();
        }
        if keys.save {
            self.save_or_browse();
        }
        if keys.open {
            self.browse(file_dialog::Purpose::Open);
        }
        let editor = &mut self.document.editor;
        let mut refused = None;
        if keys.delete
            && let Err(problem) = editor.delete_selected()
        {
            refused = Some(problem.to_string());
        }
        if keys.escape {
            editor.cancel();
        }
        if keys.enter
            && editor.tool == Tool::Polygon
            && !editor.polygon_draft().is_empty()
            && let Err(problem) = editor.finish_polygon()
        {
            refused = Some(problem.to_string());
        }
        if let Some(problem) = refused {
            self.view.report(problem);
        }
        if keys.step {
            self.session.step();
        }
        if keys.follow {
            self.view.toggle_follow();
        }
        if keys.memory {
            self.view.show_memory = !self.view.show_memory;
        }
    }
}
