//! The scenario's file, as the window offers it: the files panel (name, path field, Open,
//! Save, the bundled scenarios), files dropped on the window, and the unsaved-changes
//! prompt. Each reports what was asked for; opening and saving are done by
//! [`crate::app::App`], which knows whether to ask first.

use std::path::{Path, PathBuf};

use egui::{Color32, Key, Ui};

use crate::app::change::Change;
use crate::app::document::Document;
use crate::app::view::{FilesPanel, Notice, PendingAction, PendingAnswer};

use super::file_dialog::Purpose;

/// The top of the files panel: the scenario's name with the unsaved marker, the path field
/// (Enter opens what it names), Open…, Save and Save As…. Returns what was asked for.
pub(crate) fn files_ui(ui: &mut Ui, document: &Document, files: &mut FilesPanel) -> Vec<Change> {
    let mut changes = Vec::new();
    ui.heading("Scenario");
    let marker = if document.is_dirty() {
        " (unsaved changes)"
    } else {
        ""
    };
    ui.label(format!("{}{marker}", document.scenario().name));
    ui.horizontal(|ui| {
        let label = ui.label("path");
        let field = ui
            .add(egui::TextEdit::singleline(&mut files.path_field).desired_width(170.0))
            .labelled_by(label.id);
        if field.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) {
            changes.push(Change::OpenPathField);
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Open…")
            .on_hover_text("browse for a scenario (Ctrl+O); or type a path above and press Enter")
            .clicked()
        {
            changes.push(Change::Browse(Purpose::Open));
        }
        if ui.button("Save").on_hover_text("Ctrl+S").clicked() {
            changes.push(Change::Save);
        }
        if ui.button("Save As…").clicked() {
            changes.push(Change::Browse(Purpose::SaveAs));
        }
    });
    ui.checkbox(
        &mut files.save_controllers,
        "Save controllers with the scene",
    )
    .on_hover_text(
        "on saving, each controller that is not the built-in one is written beside the \
             scene as NAME.KIND.fll and the scene names it, so whoever opens the scene runs \
             what it was tuned with",
    );
    changes
}

/// The bundled scenarios, the document's own (`current`) highlighted; returns the one
/// clicked, to open.
pub(crate) fn bundled_ui(
    ui: &mut Ui,
    current: Option<&Path>,
    bundled: &[PathBuf],
) -> Option<Change> {
    if bundled.is_empty() {
        return None;
    }
    let mut clicked = None;
    egui::CollapsingHeader::new("Bundled scenarios")
        .default_open(true)
        .show(ui, |ui| {
            for path in bundled {
                let name = path
                    .file_stem()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let selected = current == Some(path.as_path());
                if ui.selectable_label(selected, name).clicked() {
                    clicked = Some(Change::Open(path.clone()));
                }
            }
        });
    clicked
}

/// Files dragged over the window: a hint while they hover, and the first dropped `.ron`
/// (or ROS map) asked to be opened (through the unsaved-changes prompt). egui-winit
/// delivers the operating system's drops as egui input, so this is the same code under a
/// test harness.
pub(crate) fn dropped_files_ui(ui: &mut Ui) -> Option<Change> {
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
    let first = dropped.first()?;
    if first.extension().is_some_and(|e| e == "ron") || crate::scenario::map::is_map_file(first) {
        Some(Change::Open(first.clone()))
    } else {
        Some(
            Notice::error(format!(
                "{} is not a .ron scenario or a ROS map",
                first.display()
            ))
            .into(),
        )
    }
}

/// The "unsaved changes" prompt before `pending` would lose anything; returns the user's
/// answer once given.
pub(crate) fn pending_ui(ui: &mut Ui, pending: Option<&PendingAction>) -> Option<PendingAnswer> {
    let pending = pending?;
    let what = match pending {
        PendingAction::Open(path) => format!("open {}", path.display()),
        PendingAction::Quit => "quit".to_owned(),
    };
    let mut answer = None;
    egui::Modal::new(egui::Id::unique("unsaved changes")).show(ui.ctx(), |ui| {
        ui.heading("Unsaved changes");
        ui.label(format!(
            "The scenario has unsaved changes. Save them before you {what}?"
        ));
        ui.horizontal(|ui| {
            if ui.button("Save").clicked() {
                answer = Some(PendingAnswer::Save);
            }
            if ui.button("Discard changes").clicked() {
                answer = Some(PendingAnswer::Discard);
            }
            if ui.button("Cancel").clicked() {
                answer = Some(PendingAnswer::Cancel);
            }
        });
    });
    answer
}

/// The offer to restore the unsaved edits a previous session left (or the notice that its
/// copy does not load); returns `Some(true)` for Restore, `Some(false)` for Discard.
pub(crate) fn recovery_ui(
    ui: &mut Ui,
    recovered: Option<&Result<crate::app::recovery::Recovered, crate::scenario::ScenarioError>>,
) -> Option<bool> {
    let recovered = recovered?;
    let mut answer = None;
    egui::Modal::new(egui::Id::unique("recover unsaved edits")).show(ui.ctx(), |ui| {
        ui.heading("Unsaved edits from the last session");
        match recovered {
            Ok(found) => {
                let what = found
                    .source
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|| format!("\"{}\" (no file yet)", found.scenario.name));
                ui.label(format!(
                    "The window closed with unsaved edits of {what}. Restore them?"
                ));
                ui.horizontal(|ui| {
                    if ui.button("Restore").clicked() {
                        answer = Some(true);
                    }
                    if ui.button("Discard").clicked() {
                        answer = Some(false);
                    }
                });
            }
            Err(why) => {
                ui.label(format!(
                    "A recovery copy was left but does not load: {}",
                    crate::error_chain(why)
                ));
                if ui.button("Discard").clicked() {
                    answer = Some(false);
                }
            }
        }
    });
    answer
}
