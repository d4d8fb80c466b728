//! The file dialogs (open and save a scenario, import and export a controller as FLL): a
//! file browser drawn by egui itself (`egui_file`), so it looks and works the same on every
//! desktop, under Xvfb and in the kittest tests, with no GTK or desktop portal to install.
//! The path field of the files panel stays for typing a scenario's path directly.

use std::path::{Path, PathBuf};

use crate::app::view::Dialogs;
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

    /// Whether the dialog lists `path`: its own extension, for Open also the ROS maps
    /// (`.yaml`, `.yml`, `.pgm`, `.png`) that it imports, and for a controller import also
    /// MATLAB `.fis` files.
    pub fn lists(self, path: &Path) -> bool {
        has_extension(path, self.extension())
            || (self == Purpose::Open && crate::scenario::map::is_map_file(path))
            || (matches!(self, Purpose::ImportFll(_)) && has_extension(path, "fis"))
    }

    /// Whether it writes a file (a save dialog) rather than reads one.
    pub fn writes(self) -> bool {
        matches!(self, Purpose::SaveAs | Purpose::ExportFll(_))
    }

    fn title(self) -> String {
        match self {
            Purpose::Open => "Open scenario".to_owned(),
            Purpose::SaveAs => "Save scenario as".to_owned(),
            Purpose::ImportFll(kind) => {
                format!("Import the {} controller (FLL or .fis)", kind.name())
            }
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
pub(crate) fn with_default_extension(path: &Path, extension: &str) -> PathBuf {
    if path.extension().is_some() {
        path.to_path_buf()
    } else {
        path.with_extension(extension)
    }
}

impl FileBrowser {
    /// The browser for `purpose` where the user most likely wants it: scenarios in the
    /// folder of the `document`'s file (else of the `bundled` scenarios, else the working
    /// directory), FLL files where the last one was imported or exported (`fll`, else the
    /// same).
    pub fn near(
        purpose: Purpose,
        document: Option<&Path>,
        fll: Option<&Path>,
        bundled: &[PathBuf],
    ) -> FileBrowser {
        let near = match purpose {
            Purpose::ImportFll(_) | Purpose::ExportFll(_) => fll.or(document),
            Purpose::Open | Purpose::SaveAs => document,
        };
        let directory = near
            .and_then(Path::parent)
            .or_else(|| bundled.first().and_then(|p| p.parent()))
            .filter(|d| !d.as_os_str().is_empty())
            .map(Path::to_path_buf)
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_default();
        let file_name = match purpose {
            Purpose::ExportFll(kind) => format!("{}.fll", kind.name()),
            _ => document.and_then(Path::file_name).map_or_else(
                || "scenario.ron".to_owned(),
                |n| n.to_string_lossy().into_owned(),
            ),
        };
        FileBrowser::new(purpose, &directory, &file_name)
    }
}

/// Shows the file browser while one is open and returns the choices made this frame, each
/// with what it is for. A save asks first before it replaces an existing file other than the
/// document's own (`document`); Open goes through the caller's unsaved-changes prompt. Beside
/// an Open dialog, the `recent` files (newest first) are one click each.
pub(crate) fn file_browser_ui(
    ctx: &egui::Context,
    dialogs: &mut Dialogs,
    document: Option<&Path>,
    recent: &[PathBuf],
) -> Vec<(Purpose, PathBuf)> {
    let mut choices: Vec<_> = replace_prompt_ui(ctx, &mut dialogs.replace_prompt)
        .into_iter()
        .collect();
    let Some(browser) = dialogs.file_browser.as_mut() else {
        return choices;
    };
    browser.dialog.show(ctx);
    if browser.purpose == Purpose::Open
        && let Some(path) = recent_ui(ctx, recent)
    {
        dialogs.file_browser = None;
        choices.push((Purpose::Open, path));
        return choices;
    }
    if browser.dialog.visible() {
        return choices;
    }
    let purpose = browser.purpose;
    let chosen = browser
        .dialog
        .selected()
        .then(|| browser.dialog.path().map(Path::to_path_buf))
        .flatten();
    dialogs.file_browser = None;
    let Some(chosen) = chosen else {
        return choices;
    };
    if !purpose.writes() {
        choices.push((purpose, chosen));
        return choices;
    }
    let path = with_default_extension(&chosen, purpose.extension());
    let own_file = purpose == Purpose::SaveAs && document == Some(path.as_path());
    if path.exists() && !own_file {
        dialogs.replace_prompt = Some((purpose, path));
    } else {
        choices.push((purpose, path));
    }
    choices
}

/// The recent files as a list beside the Open dialog (nothing when there are none); returns
/// the one clicked.
fn recent_ui(ctx: &egui::Context, recent: &[PathBuf]) -> Option<PathBuf> {
    if recent.is_empty() {
        return None;
    }
    let mut clicked = None;
    egui::Window::new("Recent files")
        .id(egui::Id::unique("recent files"))
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, egui::vec2(-400.0, 0.0))
        .show(ctx, |ui| {
            for path in recent {
                let name = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| path.display().to_string());
                if ui
                    .button(name)
                    .on_hover_text(path.display().to_string())
                    .clicked()
                {
                    clicked = Some(path.clone());
                }
            }
        });
    clicked
}

/// "Replace this file?" before a save overwrites an existing file; returns the save once
/// confirmed.
fn replace_prompt_ui(
    ctx: &egui::Context,
    prompt: &mut Option<(Purpose, PathBuf)>,
) -> Option<(Purpose, PathBuf)> {
    let (purpose, path) = prompt.clone()?;
    let mut confirmed = None;
    egui::Modal::new(egui::Id::unique("replace file")).show(ctx, |ui| {
        ui.heading("Replace file?");
        ui.label(format!("{} already exists. Replace it?", path.display()));
        ui.horizontal(|ui| {
            if ui.button("Replace").clicked() {
                *prompt = None;
                confirmed = Some((purpose, path.clone()));
            }
            if ui.button("Cancel").clicked() {
                *prompt = None;
            }
        });
    });
    confirmed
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
