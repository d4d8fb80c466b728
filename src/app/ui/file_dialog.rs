//! The file dialogs (open and save a scenario, import and export a controller as FLL): a
//! file browser drawn by egui itself (`egui_file`), so it looks and works the same on every
//! desktop, under Xvfb and in the kittest tests, with no GTK or desktop portal to install.
//! The path field of the files panel stays for typing a scenario's path directly.

use std::path::{Path, PathBuf};

use crate::app::state::App;
use crate::nav::ControllerKind;

/// What the dialog's chosen path is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// Open a scenario (Ctrl+O).
    Open,
    /// Save the scenario under a new name.
    SaveAs,
    /// Replace a controller's definition with an FLL file.
    ImportFll(ControllerKind),
    /// Write a controller's definition as FLL.
    ExportFll(ControllerKind),
}

impl Purpose {
    /// The extension of the files it lists and writes.
    pub fn extension(self) -> &'static str {
        match self {
            Purpose::Open | Purpose::SaveAs => "ron",
            Purpose::ImportFll(_) | Purpose::ExportFll(_) => "fll",
        }
    }

    /// Whether the dialog lists `path`: its own extension, and for Open also the ROS maps
    /// (`.yaml`, `.yml`, `.pgm`, `.png`) that it imports.
    pub fn lists(self, path: &Path) -> bool {
        has_extension(path, self.extension())
            || (self == Purpose::Open && crate::scenario::map::is_map_file(path))
    }

    /// Whether it writes a file (a save dialog) rather than reads one.
    pub fn writes(self) -> bool {
        matches!(self, Purpose::SaveAs | Purpose::ExportFll(_))
    }

    fn title(self) -> String {
        match self {
            Purpose::Open => "Open scenario".to_owned(),
            Purpose::SaveAs => "Save scenario as".to_owned(),
            Purpose::ImportFll(kind) => format!("Import the {} controller (FLL)", kind.name()),
            Purpose::ExportFll(kind) => format!("Export the {} controller (FLL)", kind.name()),
        }
    }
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
        let title = purpose.title();
        let dialog = if purpose.writes() {
            egui_file::FileDialog::save_file()
                .title(&title)
                .default_filename(file_name)
                .show_rename(false)
        } else {
            egui_file::FileDialog::open_file()
                .title(&title)
                .show_rename(false)
                .show_new_folder(false)
        };
        let mut dialog = dialog
            .id(egui::Id::unique("fuzzynav file dialog"))
            .initial_path(directory)
            .default_size(egui::vec2(520.0, 420.0))
            .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
            .show_files_filter(Box::new(move |path: &Path| purpose.lists(path)));
        dialog.open();
        FileBrowser { purpose, dialog }
    }

    /// What the dialog is for.
    pub fn purpose(&self) -> Purpose {
        self.purpose
    }
}

/// The files a dialog lists (folders are always listed).
fn has_extension(path: &Path, extension: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case(extension))
}

/// The path a save dialog writes: the chosen one, with `extension` added when it has none.
pub fn with_default_extension(path: &Path, extension: &str) -> PathBuf {
    if path.extension().is_some() {
        path.to_path_buf()
    } else {
        path.with_extension(extension)
    }
}

impl App {
    /// Opens the file browser for `purpose`: scenarios in the folder of the current file
    /// (else of the bundled scenarios, else the working directory), FLL files where the last
    /// one was imported or exported (else the same).
    pub fn browse(&mut self, purpose: Purpose) {
        let current = self.document.path.as_deref();
        let near = match purpose {
            Purpose::ImportFll(_) | Purpose::ExportFll(_) => {
                self.tuning.fll_path.as_deref().or(current)
            }
            Purpose::Open | Purpose::SaveAs => current,
        };
        let directory = near
            .and_then(Path::parent)
            .or_else(|| self.bundled.first().and_then(|p| p.parent()))
            .filter(|d| !d.as_os_str().is_empty())
            .map(Path::to_path_buf)
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_default();
        let file_name = match purpose {
            Purpose::ExportFll(kind) => format!("{}.fll", kind.name()),
            _ => current.and_then(Path::file_name).map_or_else(
                || "scenario.ron".to_owned(),
                |n| n.to_string_lossy().into_owned(),
            ),
        };
        self.file_browser = Some(FileBrowser::new(purpose, &directory, &file_name));
    }

    /// Save (Ctrl+S): to the document's file, or through the Save As dialog when the
    /// scenario has no file yet.
    pub fn save_or_browse(&mut self) {
        if self.document.path.is_some() {
            self.save();
        } else {
            self.browse(Purpose::SaveAs);
        }
    }

    /// Does what a dialog was opened for with the path chosen in it.
    fn carry_out(&mut self, purpose: Purpose, path: &Path) {
        match purpose {
            Purpose::Open => self.request_open(path.to_path_buf()),
            Purpose::SaveAs => {
                self.save_as(path);
            }
            Purpose::ImportFll(kind) => super::tuning::import_fll_file(self, kind, path),
            Purpose::ExportFll(kind) => super::tuning::export_fll_file(self, kind, path),
        }
    }
}

/// Shows the file browser while one is open and carries out its choice: Open goes through
/// the unsaved-changes prompt; a save asks before it replaces an existing file other than the
/// document's own, then writes atomically.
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
    let Some(chosen) = chosen else {
        return;
    };
    if !purpose.writes() {
        app.carry_out(purpose, &chosen);
        return;
    }
    let path = with_default_extension(&chosen, purpose.extension());
    let own_file = purpose == Purpose::SaveAs && app.document.path.as_ref() == Some(&path);
    if path.exists() && !own_file {
        app.replace_prompt = Some((purpose, path));
    } else {
        app.carry_out(purpose, &path);
    }
}

/// "Replace this file?" before a save overwrites an existing file.
fn replace_prompt_ui(ctx: &egui::Context, app: &mut App) {
    let Some((purpose, path)) = app.replace_prompt.clone() else {
        return;
    };
    egui::Modal::new(egui::Id::unique("replace file")).show(ctx, |ui| {
        ui.heading("Replace file?");
        ui.label(format!("{} already exists. Replace it?", path.display()));
        ui.horizontal(|ui| {
            if ui.button("Replace").clicked() {
                app.replace_prompt = None;
                app.carry_out(purpose, &path);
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
    fn a_save_adds_the_extension_only_when_there_is_none() {
        let with = |p: &str, e| with_default_extension(Path::new(p), e);
        assert_eq!(with("/tmp/arena", "ron"), PathBuf::from("/tmp/arena.ron"));
        assert_eq!(
            with("/tmp/arena.ron", "ron"),
            PathBuf::from("/tmp/arena.ron")
        );
        assert_eq!(
            with("/tmp/arena.txt", "ron"),
            PathBuf::from("/tmp/arena.txt")
        );
        assert_eq!(with("/tmp/motion", "fll"), PathBuf::from("/tmp/motion.fll"));
    }

    #[test]
    fn each_dialog_lists_its_own_files() {
        let ron = Purpose::Open.extension();
        let fll = Purpose::ImportFll(ControllerKind::Motion).extension();
        assert!(has_extension(Path::new("a/b.ron"), ron));
        assert!(has_extension(Path::new("B.RON"), ron));
        assert!(!has_extension(Path::new("a/b.fll"), ron));
        assert!(!has_extension(Path::new("a/ron"), ron));
        assert!(has_extension(Path::new("a/motion.fll"), fll));
        assert!(Purpose::ExportFll(ControllerKind::Behaviour).writes());
        assert!(!Purpose::ImportFll(ControllerKind::Behaviour).writes());
        assert!(Purpose::Open.lists(Path::new("maps/office.yaml")));
        assert!(Purpose::Open.lists(Path::new("maps/office.pgm")));
        assert!(!Purpose::SaveAs.lists(Path::new("maps/office.yaml")));
    }
}
