//! The window's state, in three parts that change for different reasons: the [`Document`]
//! (the scenario being edited and its file), the [`Session`] (the runs and the controllers)
//! and the [`View`] (camera, panels, dialogs). [`App`] holds them and carries out what
//! spans them: opening a file replaces the document, restarts the runs with its method and
//! refits the camera; saving updates the document and the path field; closing asks first
//! when edits would be lost. The panels (`ui/`) report such things as [`Change`]s.

use std::path::{Path, PathBuf};

use crate::nav::{ControllerFileError, ControllerFiles, ControllerKind, Controllers};
use crate::scenario::Scenario;

use super::change::Change;
use super::document::{Document, DocumentError};
use super::recent::RecentFiles;
use super::recovery::{Recovered, Recovery};
use super::session::{Session, StartError};
use super::ui::file_dialog::{FileBrowser, Purpose};
use super::view::{PendingAction, PendingAnswer, View};

/// The three parts of the window's state, and the operations that span them.
pub struct App {
    /// The scenario being edited and the file behind it.
    pub document: Document,
    /// The runs and the controllers they use.
    pub session: Session,
    /// The camera, panels and dialogs.
    pub view: View,
    /// The controller files the command line gave: they win over those a scene names, in
    /// every scene opened.
    controller_files: ControllerFiles,
    /// The recovery copy of unsaved edits ([`Recovery::disabled`] until the window or a
    /// test sets one).
    pub recovery: Recovery,
    /// The files opened or saved lately, for the Open dialog (kept in the recovery's
    /// folder; in memory only without one).
    pub recent: RecentFiles,
}

impl App {
    /// The window's state on `scenario` (from `path`, if it came from a file), paused, with
    /// the controllers the scenario names (else the built-in ones).
    pub fn new(scenario: Scenario, path: Option<PathBuf>) -> Result<App, StartError> {
        App::with_controller_files(scenario, path, ControllerFiles::default())
    }

    /// [`App::new`] with the command line's controller files in place of the scene's own
    /// and the built-in ones.
    pub(crate) fn with_controller_files(
        scenario: Scenario,
        path: Option<PathBuf>,
        controller_files: ControllerFiles,
    ) -> Result<App, StartError> {
        let path_field = path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        let document = Document::new(scenario, path);
        let named = document.controllers.files(document.path.as_deref());
        let controllers = Controllers::resolve(&controller_files, &named)?;
        let session = Session::with_controllers(document.scenario(), controllers)?;
        Ok(App {
            document,
            session,
            view: View::new(path_field),
            controller_files,
            recovery: Recovery::disabled(),
            recent: RecentFiles::default(),
        })
    }

    /// Uses `recovery` from now on, and offers to restore what a previous session left in
    /// its folder, if anything (the window's start).
    pub fn set_recovery(&mut self, recovery: Recovery) {
        self.view.dialogs.recovered = recovery.pending();
        self.recent = RecentFiles::load(recovery.dir());
        self.recovery = recovery;
    }

    /// Once a frame: keeps the recovery copy up to date (not while the offer to restore a
    /// previous one waits: that one must not be overwritten first).
    pub(crate) fn keep_recovery(&mut self, now_s: f64) {
        if self.view.dialogs.recovered.is_some() {
            return;
        }
        self.recovery.tick(now_s, &self.document);
        if let Some(why) = self.recovery.failure.take() {
            self.view.report(why);
        }
    }

    /// The answer to the offer of a previous session's edits: restore them into the editor
    /// (unsaved, on their file if they had one), or discard them. Either way the old copy
    /// is gone afterwards (a restored scenario gets its own copy at once).
    pub(crate) fn answer_recovery(&mut self, restore: bool) {
        let offered = self.view.dialogs.recovered.take();
        if restore && let Some(Ok(Recovered { scenario, source })) = offered {
            let method = scenario.method;
            self.document.restore(scenario, source.clone());
            self.view.files.path_field =
                source.map(|p| p.display().to_string()).unwrap_or_default();
            self.view.fit_requested = true;
            let problem = self.session.restart_with(method, &self.document.editor);
            self.view.notify(problem);
            self.view
                .inform("restored the unsaved edits of the last session");
            self.recovery.write(&self.document);
        } else {
            self.recovery.remove();
            if restore {
                self.view
                    .report("the recovery copy does not load; discarded");
            }
        }
    }

    /// Carries out what a panel reported, in order.
    pub fn apply(&mut self, changes: impl IntoIterator<Item = Change>) {
        for change in changes {
            match change {
                Change::Notice(notice) => self.view.notice = Some(notice),
                Change::Open(path) => self.request_open(path),
                Change::OpenPathField => self.open_path_field(),
                Change::Save => self.save_or_browse(),
                Change::Browse(purpose) => self.browse(purpose),
                Change::ShowTuner => self.view.tuner.open = true,
                Change::ControllerTuned(kind, engine) => {
                    self.session.set_controller(kind, *engine);
                }
            }
        }
    }

    /// Rebuilds the runs if the scenario was edited since they were built, and reports a
    /// controller edit the running navigators refused.
    pub fn sync_simulation(&mut self) {
        let problem = self.session.sync(&self.document.editor);
        self.view.notify(problem);
        let refused = self.session.take_refused_swap();
        self.view.notify(refused);
    }

    /// Asks to open `path`; with unsaved changes this waits for confirmation.
    pub(crate) fn request_open(&mut self, path: PathBuf) {
        if self.document.is_dirty() {
            self.view.dialogs.pending = Some(PendingAction::Open(path));
        } else {
            self.open_now(&path);
        }
    }

    /// Opens `path` at once (see [`Document::open`]): the runs restart on it with the method
    /// it names, and the camera fits its arena. Returns whether it opened.
    pub fn open_now(&mut self, path: &Path) -> bool {
        match self.document.open(path) {
            Ok(opened) => {
                self.recent.add(path);
                self.view.files.path_field = opened.path_field;
                self.view.fit_requested = true;
                let controllers = self.install_scene_controllers();
                let problem = self
                    .session
                    .restart_with(opened.method, &self.document.editor);
                match controllers {
                    Ok(kinds) if kinds.is_empty() => self.view.inform(opened.message),
                    Ok(kinds) => {
                        let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
                        self.view.inform(format!(
                            "{} with the scene's {} controller",
                            opened.message,
                            names.join(" and ")
                        ));
                    }
                    Err(e) => self.view.report(format!(
                        "{}, but the controllers it names cannot be used: {}",
                        opened.message,
                        crate::error_chain(&e)
                    )),
                }
                self.view.notify(problem);
                true
            }
            Err(problem) => {
                self.view.report(problem.to_string());
                false
            }
        }
    }

    /// Puts the controllers the opened scene names in use (the command line's files first),
    /// each change one undoable step. A scene that names none keeps the controllers in use.
    /// Returns the controllers that changed.
    fn install_scene_controllers(&mut self) -> Result<Vec<ControllerKind>, ControllerFileError> {
        let named = self
            .document
            .controllers
            .files(self.document.path.as_deref());
        if named.is_empty() {
            return Ok(Vec::new());
        }
        let files = self.controller_files.or(&named);
        let resolved = self.session.controllers.with_files(&files)?;
        let mut changed = Vec::new();
        for kind in ControllerKind::ALL {
            if files.get(kind).is_some() && resolved.get(kind) != self.session.controllers.get(kind)
            {
                self.session
                    .set_controller(kind, resolved.get(kind).as_ref().clone());
                changed.push(kind);
            }
        }
        Ok(changed)
    }

    /// Opens the file named in the path field (Enter in it).
    pub(crate) fn open_path_field(&mut self) {
        let path = self.view.files.path_field.trim().to_owned();
        if path.is_empty() {
            self.view
                .report("type the path of a .ron scenario in the path field");
        } else {
            self.request_open(path.into());
        }
    }

    /// Saves to the document's path; without one, to the path field.
    pub fn save(&mut self) -> bool {
        let path = match &self.document.path {
            Some(path) => path.clone(),
            None => PathBuf::from(self.view.files.path_field.trim()),
        };
        self.save_as(&path)
    }

    /// Saves atomically to `path` and makes it the document's file; with "save controllers
    /// with the scene" on, the controllers that are not the built-in ones are written beside
    /// it first and the scene names them.
    pub fn save_as(&mut self, path: &Path) -> bool {
        let mut written = Vec::new();
        let named_before = self.document.controllers.clone();
        if self.view.files.save_controllers && !path.as_os_str().is_empty() {
            match self.write_controllers_beside(path) {
                Ok(names) => written = names,
                Err(problem) => {
                    self.view.report(problem.to_string());
                    return false;
                }
            }
        }
        match self.document.save_as(path) {
            Ok(message) => {
                self.recovery.remove();
                self.recent.add(path);
                self.view.files.path_field = path.display().to_string();
                if written.is_empty() {
                    self.view.inform(message);
                } else {
                    self.view
                        .inform(format!("{message} with {}", written.join(", ")));
                }
                true
            }
            Err(problem) => {
                self.document.controllers = named_before;
                self.view.report(problem.to_string());
                false
            }
        }
    }

    /// Writes each controller in use that is not the built-in one beside the scene file
    /// `path` as `STEM.KIND.fll` (atomically) and points the scene at it; a built-in one
    /// loses its entry. An entry whose file, seen from `path`'s folder, already holds the
    /// controller in use is kept as it is. Returns the files written.
    fn write_controllers_beside(&mut self, path: &Path) -> Result<Vec<String>, DocumentError> {
        let dir = path.parent().unwrap_or(Path::new(""));
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_owned());
        let mut spec = self.document.controllers.clone();
        let mut written = Vec::new();
        for kind in ControllerKind::ALL {
            let engine = self.session.controllers.get(kind);
            let entry = spec.get_mut(kind);
            if engine == self.session.default_controller(kind) {
                entry.clear();
                continue;
            }
            if !entry.is_empty() {
                let file = dir.join(entry.as_str());
                let same = crate::nav::controller_files::read_engine(&file)
                    .is_ok_and(|on_disk| &on_disk == engine.as_ref());
                if same {
                    continue;
                }
            }
            let name = format!("{stem}.{}.fll", kind.name());
            let target = dir.join(&name);
            crate::files::write_atomically(&target, engine.to_fll().as_bytes()).map_err(
                |cause| DocumentError::Controller {
                    path: target.clone(),
                    cause,
                },
            )?;
            *entry = name.clone();
            written.push(name);
        }
        self.document.controllers = spec;
        Ok(written)
    }

    /// Save (Ctrl+S): to the document's file, or through the Save As dialog when the
    /// scenario has no file yet.
    pub(crate) fn save_or_browse(&mut self) {
        if self.document.path.is_some() {
            self.save();
        } else {
            self.browse(Purpose::SaveAs);
        }
    }

    /// Opens the file browser for `purpose` (see [`FileBrowser::near`]).
    pub(crate) fn browse(&mut self, purpose: Purpose) {
        self.view.dialogs.file_browser = Some(FileBrowser::near(
            purpose,
            self.document.path.as_deref(),
            self.view.designer.fll_path.as_deref(),
            &self.view.files.bundled,
        ));
    }

    /// Does what a file dialog was opened for with the path chosen in it.
    pub(crate) fn carry_out(&mut self, purpose: Purpose, path: &Path) {
        match purpose {
            Purpose::Open => self.request_open(path.to_path_buf()),
            Purpose::SaveAs => {
                self.save_as(path);
            }
            Purpose::ImportFll(kind) => {
                let notice = super::ui::tuning::import_fll_file(
                    &mut self.session,
                    &mut self.view.designer,
                    kind,
                    path,
                );
                self.view.notice = Some(notice);
            }
            Purpose::ExportFll(kind) => {
                let notice = super::ui::tuning::export_fll_file(
                    &self.session,
                    &mut self.view.designer,
                    kind,
                    path,
                );
                self.view.notice = Some(notice);
            }
        }
    }

    /// The window was asked to close: closes at once if nothing would be lost, otherwise
    /// asks first.
    pub(crate) fn request_quit(&mut self) {
        if self.document.is_dirty() {
            self.view.dialogs.pending = Some(PendingAction::Quit);
        } else {
            self.view.quit_confirmed = true;
        }
    }

    /// Carries out the pending action, discarding unsaved changes.
    pub(crate) fn confirm_pending(&mut self) {
        match self.view.dialogs.pending.take() {
            Some(PendingAction::Open(path)) => {
                self.open_now(&path);
            }
            Some(PendingAction::Quit) => {
                // Closing without saving on purpose: nothing is left to recover.
                self.recovery.remove();
                self.view.quit_confirmed = true;
            }
            None => {}
        }
    }

    /// Does what the user answered to the unsaved-changes prompt.
    pub(crate) fn answer_pending(&mut self, answer: PendingAnswer) {
        match answer {
            PendingAnswer::Save => self.save_then_pending(),
            PendingAnswer::Discard => self.confirm_pending(),
            PendingAnswer::Cancel => self.view.dialogs.pending = None,
        }
    }

    /// Saves, then carries out the pending action if the save worked.
    pub(crate) fn save_then_pending(&mut self) {
        if self.save() {
            self.confirm_pending();
        } else {
            self.view.dialogs.pending = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::editor::Selection;
    use crate::app::view::Notice;
    use crate::fuzzy::Engine;
    use crate::nav::{ControllerKind, Method};

    fn app_on(path: &str) -> App {
        let path = PathBuf::from(path);
        let scenario = Scenario::load(&path).expect("a bundled scenario loads");
        App::new(scenario, Some(path)).expect("the app starts")
    }

    #[test]
    fn opening_over_unsaved_edits_waits_for_the_answer() {
        let mut app = app_on("scenarios/u_trap.ron");
        app.document.editor.select(Some(Selection::Target));
        app.document
            .editor
            .apply(|s| s.target.y += 0.5)
            .expect("moving the target is valid");
        assert!(app.document.is_dirty());
        let other = PathBuf::from("scenarios/simple_field.ron");
        app.apply([Change::Open(other.clone())]);
        assert_eq!(
            app.view.dialogs.pending,
            Some(PendingAction::Open(other.clone()))
        );
        assert_eq!(
            app.document.path.as_deref(),
            Some(Path::new("scenarios/u_trap.ron"))
        );
        app.answer_pending(PendingAnswer::Discard);
        assert_eq!(app.document.path, Some(other.clone()));
        assert!(!app.document.is_dirty());
        assert_eq!(app.view.files.path_field, other.display().to_string());
        assert!(app.view.fit_requested);
        assert_eq!(
            app.view.notice,
            Some(Notice::info(format!("opened {}", other.display())))
        );
    }

    #[test]
    fn a_tuned_controller_reaches_the_session_and_its_undo_history() {
        let mut app = app_on("scenarios/u_trap.ron");
        let kind = ControllerKind::Behaviour;
        let before = app.session.controllers.get(kind).to_fll();
        let engine = Engine::from_fll(&before.replacen("Engine: ", "Engine: tuned_", 1))
            .expect("the renamed definition parses");
        app.apply([Change::ControllerTuned(kind, Box::new(engine))]);
        assert_ne!(app.session.controllers.get(kind).to_fll(), before);
        assert_eq!(app.session.undo_controller(), Some(kind));
        assert_eq!(app.session.controllers.get(kind).to_fll(), before);
    }

    #[test]
    fn switching_the_method_restarts_the_run_with_it() {
        let mut app = app_on("scenarios/u_trap.ron");
        for _ in 0..10 {
            app.session.runner.step_once();
        }
        let problem = app
            .session
            .set_method(Method::Baseline, &app.document.editor);
        assert_eq!(problem, None);
        assert_eq!(app.session.runner.primary.method, Method::Baseline);
        assert_eq!(app.session.runner.primary.sim.steps(), 0);
    }
}
