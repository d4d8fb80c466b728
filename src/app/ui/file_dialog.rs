//! The Open and Save As dialogs: a file browser drawn by egui itself (`egui_file`), so it
//! looks and works the same on every desktop, under Xvfb and in the kittest tests, with no
//! GTK or desktop portal to install. The path field of the files panel stays for typing a
//! path directly.

use std::path::{Path, PathBuf};

use crate::app::state::App;

/// What the dialog's chosen path is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Open a scenario (Ctrl+O).
    Open,
    /// Save the scenario under a new name.
    SaveAs,
}

/// An open file dialog and what it is for.
pub struct FileBrowser {
    purpose: Purpose,
    dialog: egui_file::FileDialog,
}

impl std::fmt::Debug for FileBrowser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FileBrowser")
            .field("purpose", &self.purpose)
            .field("directory", &self.dialog.directory())
            .finish()
    }
}

impl FileBrowser {
    /// A dialog for `purpose`, starting in `directory` with `file_name` proposed when saving.
    pub fn new(purpose: Purpose, directory: &Path, file_name: &str) -> FileBrowser {
        let dialog = match purpose {
            Purpose::Open => egui_file::FileDialog::open_file()
                .title("Open scenario")
                .show_rename(false)
                .show_new_folder(false),
            Purpose::SaveAs => egui_file::FileDialog::save_file()
                .title("Save scenario as")
                .default_filename(file_name)
                .show_rename(false),
        };
        let mut dialog = dialog
            .id(egui::Id::unique("fuzzynav file dialog"))
            .initial_path(directory)
            .default_size(egui::vec2(520.0, 420.0))
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show_files_filter(Box::new(is_scenario_file));
        dialog.open();
        FileBrowser { purpose, dialog }
    }

    /// What the dialog is for.
    pub fn purpose(&self) -> Purpose {
        self.purpose
    }
}

/// The files the dialogs list (folders are always listed).
fn is_scenario_file(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ron"))
}

/// The path a Save As writes: the chosen one, with `.ron` added when it has no extension.
pub fn with_scenario_extension(path: &Path) -> PathBuf {
    if path.extension().is_some() {
        path.to_path_buf()
    } else {
        path.with_extension("ron")
    }
}

impl App {
    /// Opens the file browser for `purpose`, in the folder of the current file (else of the
    /// bundled scenarios, else the working directory).
    pub fn browse(&mut self, purpose: Purpose) {
        let current = self.document.path.clone();
        let directory = current
            .as_deref()
            .and_then(Path::parent)
            .or_else(|| self.bundled.first().and_then(|p| p.parent()))
            .filter(|d| !d.as_os_str().is_empty())
            .map(Path::to_path_buf)
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_default();
        let file_name = current.as_deref().and_then(Path::file_name).map_or_else(
            || "scenario.ron".to_owned(),
            |n| n.to_string_lossy().into_owned(),
        );
        self.file_browser = Some(FileBrowser::new(purpose, &directory, &file_name));
    }
}

/// Shows the file browser while one is open and carries out its choice: Open goes through
/// the unsaved-changes prompt; Save As asks before it replaces another existing file, then
/// saves atomically (see [`App::save_as`]).
pub fn file_browser_ui(ctx: &egui::Context, app: &mut App) {
    replace_prompt_ui(ctx, app);
    let Some(browser) = app.file_browser.as_mut() else {
        return;
    };
    browser.dialog.show(ctx);
    if browser.dialog.visible() {
        return;
    }
    let purpose = browser.purpose;
    let chosen = browser
        .dialog
        .selected()
        .then(|| browser.dialog.path().map(Path::to_path_buf))
        .flatten();
    app.file_browser = None;
    match (purpose, chosen) {
        (Purpose::Open, Some(path)) => app.request_open(path),
        (Purpose::SaveAs, Some(path)) => {
            let path = with_scenario_extension(&path);
            if path.exists() && app.document.path.as_ref() != Some(&path) {
                app.replace_prompt = Some(path);
            } else {
                app.save_as(&path);
            }
        }
        (_, None) => {}
    }
}

/// "Replace this file?" before Save As overwrites a file that is not the document's own.
fn replace_prompt_ui(ctx: &egui::Context, app: &mut App) {
    let Some(path) = app.replace_prompt.clone() else {
        return;
    };
    egui::Modal::new(egui::Id::unique("replace file")).show(ctx, |ui| {
        ui.heading("Replace file?");
        ui.label(format!(
            "{} already exists. Replace it with this scenario?",
            path.display()
        ));
        ui.horizontal(|ui| {
            if ui.button("Replace").clicked() {
                app.replace_prompt = None;
                app.save_as(&path);
            }
            if ui.button("Cancel").clicked() {
                app.replace_prompt = None;
            }
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn save_as_adds_the_extension_only_when_there_is_none() {
        assert_eq!(
            with_scenario_extension(Path::new("/tmp/arena")),
            PathBuf::from("/tmp/arena.ron")
        );
        assert_eq!(
            with_scenario_extension(Path::new("/tmp/arena.ron")),
            PathBuf::from("/tmp/arena.ron")
        );
        assert_eq!(
            with_scenario_extension(Path::new("/tmp/arena.txt")),
            PathBuf::from("/tmp/arena.txt")
        );
    }

    #[test]
    fn only_ron_files_are_listed() {
        assert!(is_scenario_file(Path::new("a/b.ron")));
        assert!(is_scenario_file(Path::new("B.RON")));
        assert!(!is_scenario_file(Path::new("a/b.fll")));
        assert!(!is_scenario_file(Path::new("a/ron")));
    }
}
