//! The window's state and the operations on it that are not drawing: opening and saving
//! files, rebuilding the simulation after an edit or a method switch, swapping tuned
//! controllers into the running navigators. The panels (`ui/`) call these.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::fuzzy::Engine;
use crate::nav::{ControllerKind, Controllers, Method};
use crate::scenario::{Scenario, ScenarioError};

use super::editor::Editor;
use super::runner::{Runner, Speed};
use super::scene_layer::{SceneImage, SceneRequest};
use super::ui::tuning::TuningState;

/// A message in the status area: what just happened, or what went wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// The text shown.
    pub text: String,
    /// Errors are drawn in red and stay until dismissed or replaced.
    pub is_error: bool,
}

/// Something that would lose unsaved edits and waits for the user's answer.
#[derive(Debug, Clone, PartialEq)]
pub enum PendingAction {
    /// Open this file.
    Open(PathBuf),
    /// Close the window.
    Quit,
}

/// The file behind the scenario being edited.
#[derive(Debug, Clone)]
pub struct Document {
    /// Where it was loaded from or last saved to; `None` for a new scenario.
    pub path: Option<PathBuf>,
    /// The scenario as on disk, to tell whether there are unsaved changes.
    saved: Scenario,
}

/// Everything the window shows and edits.
pub struct App {
    /// The scenario editor (the document's current contents).
    pub editor: Editor,
    /// The file behind it.
    pub document: Document,
    /// The controller definitions in use (tuned or default).
    pub controllers: Controllers,
    defaults: Controllers,
    /// The method chosen in the control bar.
    pub method: Method,
    /// Whether the other method runs alongside as a ghost.
    pub compare: bool,
    /// The simulations and their clock.
    pub runner: Runner,
    built_revision: u64,
    /// The view of the central area.
    pub camera: crate::render::Camera,
    /// While set, the camera keeps the whole arena in view (after opening a file, or the Fit
    /// button); panning or zooming clears it.
    pub fit_requested: bool,
    /// The last message.
    pub notice: Option<Notice>,
    /// An action waiting for "discard unsaved changes?".
    pub pending: Option<PendingAction>,
    /// The path field of the files panel.
    pub path_field: String,
    /// The Open or Save As dialog, while one is open.
    pub file_browser: Option<super::ui::file_dialog::FileBrowser>,
    /// A save's target that exists and waits for "replace it?", with what the save is for.
    pub replace_prompt: Option<(super::ui::file_dialog::Purpose, PathBuf)>,
    /// The bundled scenarios (`scenarios/*.ron`), listed in the files panel.
    pub bundled: Vec<PathBuf>,
    /// The fuzzy tuning panel's own state.
    pub tuning: TuningState,
    /// The automatic tuning window's state (`ui/tune_panel.rs`).
    pub tune: super::ui::tune_panel::TunePanel,
    /// Set once the user confirmed quitting (or there was nothing to lose).
    pub quit_confirmed: bool,
    /// Whether the side panels are shown.
    pub show_tuning: bool,
    /// Whether the telemetry panel is shown.
    pub show_telemetry: bool,
    /// Set when Space was held for panning, so its release does not toggle play.
    pub space_pan_used: bool,
    /// What the scene layer should draw next (set by the scene panel each frame).
    pub scene_request: Option<SceneRequest>,
    /// Where the scene was laid out last frame (egui points), to map world points to the
    /// screen outside the panel (tests, tooltips).
    pub scene_rect: Option<egui::Rect>,
    /// The GPU scene image to show; `None` paints the scene with egui shapes instead (no GPU
    /// layer, e.g. in plain UI tests).
    pub scene_image: Option<SceneImage>,
    /// Set by the window, whose painter clears each frame with the panel colour: the panels
    /// then skip their own background fill, which on a software rasteriser saves shading
    /// every pixel of the window once more per frame.
    pub panels_on_cleared_frame: bool,
    /// Plots without grid and background (see [`crate::app::ui::lean_plots`]); the window
    /// sets it from its options and adapter.
    pub lean_plots: bool,
}

/// Why the window could not start on a scenario.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The built-in controllers failed to parse (a build defect).
    #[error("the built-in controller definitions do not load: {0}")]
    Controllers(String),
    /// The navigator cannot use the controllers.
    #[error("{0}")]
    Bind(#[from] crate::nav::BindError),
}

impl App {
    /// The window's state on `scenario` (from `path`, if it came from a file), paused.
    pub fn new(scenario: Scenario, path: Option<PathBuf>) -> Result<App, StartError> {
        let defaults =
            Controllers::defaults().map_err(|e| StartError::Controllers(e.to_string()))?;
        let method = scenario.method;
        let runner = Runner::new(&scenario, method, false, &defaults)?;
        let path_field = path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        Ok(App {
            editor: Editor::new(scenario.clone()),
            document: Document {
                path,
                saved: scenario,
            },
            controllers: defaults.clone(),
            defaults,
            method,
            compare: false,
            runner,
            built_revision: 0,
            // The paper's 12 × 8 m arena at 60 points per metre until the first frame fits it.
            camera: crate::render::Camera::centered(
                crate::sim::DVec2::new(6.0, 4.0),
                60.0,
                crate::sim::DVec2::ZERO,
            ),
            fit_requested: true,
            notice: None,
            pending: None,
            path_field,
            file_browser: None,
            replace_prompt: None,
            bundled: bundled_scenarios(Path::new("scenarios")),
            tuning: TuningState::default(),
            tune: Default::default(),
            quit_confirmed: false,
            show_tuning: true,
            show_telemetry: true,
            space_pan_used: false,
            scene_request: None,
            scene_rect: None,
            scene_image: None,
            panels_on_cleared_frame: false,
            lean_plots: false,
        })
    }

    /// The scenario being edited (and run).
    pub fn scenario(&self) -> &Scenario {
        self.editor.scenario()
    }

    /// Whether the scenario differs from the file on disk.
    pub fn is_dirty(&self) -> bool {
        self.editor.scenario() != &self.document.saved
    }

    /// The title for the window bar: file name and an unsaved-changes marker.
    pub fn title(&self) -> String {
        let name = self
            .document
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "unsaved scenario".to_owned());
        let marker = if self.is_dirty() { "*" } else { "" };
        format!("{name}{marker} - fuzzynav")
    }

    /// Shows an informational message.
    pub fn inform(&mut self, text: impl Into<String>) {
        self.notice = Some(Notice {
            text: text.into(),
            is_error: false,
        });
    }

    /// Shows an error message.
    pub fn report(&mut self, text: impl Into<String>) {
        self.notice = Some(Notice {
            text: text.into(),
            is_error: true,
        });
    }

    /// Rebuilds the simulation if the scenario changed since it was built; called once per
    /// frame so a drag rebuilds at most once a frame.
    pub fn sync_simulation(&mut self) {
        if self.editor.revision() != self.built_revision {
            self.rebuild();
        }
    }

    /// Starts the run over from the scenario's start (Reset), keeping play state and speed.
    pub fn rebuild(&mut self) {
        match Runner::new(
            self.editor.scenario(),
            self.method,
            self.compare,
            &self.controllers,
        ) {
            Ok(runner) => self.runner = runner.with_clock_of(&self.runner),
            Err(error) => self.report(format!("cannot start the run: {error}")),
        }
        self.built_revision = self.editor.revision();
    }

    /// Switches the method; the run restarts from the start with the other navigator.
    pub fn set_method(&mut self, method: Method) {
        if method != self.method {
            self.method = method;
            self.rebuild();
        }
    }

    /// Turns compare mode on or off; the runs restart together.
    pub fn set_compare(&mut self, compare: bool) {
        if compare != self.compare {
            self.compare = compare;
            self.rebuild();
        }
    }

    /// Toggles play/pause (Space). Playing a finished run restarts it.
    pub fn toggle_play(&mut self) {
        if !self.runner.playing && self.runner.runs().all(|r| r.finished().is_some()) {
            self.rebuild();
        }
        self.runner.playing = !self.runner.playing;
    }

    /// Sets the clock's speed.
    pub fn set_speed(&mut self, speed: Speed) {
        self.runner.speed = speed;
    }

    /// Uses `engine` for `kind` from now on, in the running navigators too.
    /// The change is one step of the tuning panel's undo history.
    pub fn set_controller(&mut self, kind: ControllerKind, engine: Engine) {
        let before = self.controllers.get(kind).clone();
        self.tuning.history.record(kind, before);
        self.install_controller(kind, Arc::new(engine));
    }

    /// Puts `engine` in use for `kind` without touching the undo history.
    fn install_controller(&mut self, kind: ControllerKind, engine: Arc<Engine>) {
        self.controllers.set(kind, engine.clone());
        for run in self.runner.runs() {
            run.link.post(kind, engine.clone());
        }
    }

    /// Takes back the last controller edit and shows that controller. Returns whether
    /// anything changed.
    pub fn undo_controller(&mut self) -> bool {
        let controllers = &self.controllers;
        let step = self.tuning.history.undo(|k| controllers.get(k).clone());
        self.restore_controller(step)
    }

    /// Makes the last undone controller edit again.
    pub fn redo_controller(&mut self) -> bool {
        let controllers = &self.controllers;
        let step = self.tuning.history.redo(|k| controllers.get(k).clone());
        self.restore_controller(step)
    }

    /// Puts back an engine from the undo history and shows its controller.
    fn restore_controller(&mut self, step: Option<(ControllerKind, Arc<Engine>)>) -> bool {
        let Some((kind, engine)) = step else {
            return false;
        };
        self.install_controller(kind, engine);
        self.tuning.kind = kind;
        self.tuning.error = None;
        true
    }

    /// Puts the built-in definition of `kind` back.
    pub fn reset_controller(&mut self, kind: ControllerKind) {
        let engine = self.defaults.get(kind).as_ref().clone();
        self.set_controller(kind, engine);
        self.inform(format!("{} controller reset to its default", kind.name()));
    }

    /// The built-in definition of `kind`, to tell tuned terms from default ones.
    pub fn default_controller(&self, kind: ControllerKind) -> &Arc<Engine> {
        self.defaults.get(kind)
    }

    /// Asks to open `path`; with unsaved changes this waits for confirmation.
    pub fn request_open(&mut self, path: PathBuf) {
        if self.is_dirty() {
            self.pending = Some(PendingAction::Open(path));
        } else {
            self.open_now(&path);
        }
    }

    /// Opens `path` at once. A file that fails to load shows its error (file, line, column)
    /// and the current scenario stays. A ROS map (`.yaml`, `.pgm`, `.png`) is imported as a
    /// new, unsaved scenario with a suggested start and target, to drag and then Save As.
    pub fn open_now(&mut self, path: &Path) -> bool {
        if crate::scenario::map::is_map_file(path) {
            return self.import_map_now(path);
        }
        match Scenario::load(path) {
            Ok(scenario) => {
                self.method = scenario.method;
                self.editor.replace_scenario(scenario.clone());
                self.document = Document {
                    path: Some(path.to_path_buf()),
                    saved: scenario,
                };
                self.path_field = path.display().to_string();
                self.fit_requested = true;
                self.rebuild();
                self.inform(format!("opened {}", path.display()));
                true
            }
            Err(error) => {
                self.report(describe_load_error(&error));
                false
            }
        }
    }

    /// Imports a ROS map (a bare image at 5 cm per pixel, `map_server`'s usual resolution)
    /// into the editor as a scenario without a file.
    fn import_map_now(&mut self, path: &Path) -> bool {
        use crate::scenario::map::{MapOptions, OccupancyMap, import_map};
        let options = MapOptions {
            resolution_m: (!path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml")))
            .then_some(0.05),
            unknown_occupied: false,
        };
        let clearance = crate::scenario::RobotSpec::default().body_radius * 2.0;
        let imported = OccupancyMap::load(path, options).and_then(|map| {
            let Some((start, target)) = map.suggest_start_target(clearance) else {
                return Err(crate::scenario::map::MapError::Invalid(
                    crate::scenario::Diagnostic {
                        origin: path.display().to_string(),
                        position: None,
                        field: String::new(),
                        message: "no free cell has room for the robot".to_owned(),
                    },
                ));
            };
            import_map(path, options, start, target)
        });
        match imported {
            Ok(scenario) => {
                self.method = scenario.method;
                self.editor.replace_scenario(scenario.clone());
                // No file behind it yet, and unsaved: Save asks where.
                self.document = Document {
                    path: None,
                    saved: Scenario {
                        name: String::new(),
                        ..scenario.clone()
                    },
                };
                let mut ron_path = path.to_path_buf();
                ron_path.set_extension("ron");
                self.path_field = ron_path.display().to_string();
                self.fit_requested = true;
                self.rebuild();
                self.inform(format!(
                    "imported {} ({} obstacles); drag the start and target, then Save As",
                    path.display(),
                    scenario.obstacles.len()
                ));
                true
            }
            Err(error) => {
                self.report(format!("cannot import: {}", crate::error_chain(&error)));
                false
            }
        }
    }

    /// Saves to the document's path (Ctrl+S); without one, to the path field (Save As).
    pub fn save(&mut self) -> bool {
        let path = match &self.document.path {
            Some(path) => path.clone(),
            None => PathBuf::from(self.path_field.trim()),
        };
        self.save_as(&path)
    }

    /// Saves atomically to `path` and makes it the document's file.
    pub fn save_as(&mut self, path: &Path) -> bool {
        if path.as_os_str().is_empty() {
            self.report("type a file name in the path field first");
            return false;
        }
        match self.editor.scenario().save(path) {
            Ok(()) => {
                self.document = Document {
                    path: Some(path.to_path_buf()),
                    saved: self.editor.scenario().clone(),
                };
                self.path_field = path.display().to_string();
                self.inform(format!("saved {}", path.display()));
                true
            }
            Err(error) => {
                self.report(format!("not saved: {}", crate::error_chain(&error)));
                false
            }
        }
    }

    /// The window was asked to close: closes at once if nothing would be lost, otherwise
    /// asks first.
    pub fn request_quit(&mut self) {
        if self.is_dirty() {
            self.pending = Some(PendingAction::Quit);
        } else {
            self.quit_confirmed = true;
        }
    }

    /// Carries out the pending action, discarding unsaved changes.
    pub fn confirm_pending(&mut self) {
        match self.pending.take() {
            Some(PendingAction::Open(path)) => {
                self.open_now(&path);
            }
            Some(PendingAction::Quit) => self.quit_confirmed = true,
            None => {}
        }
    }

    /// Saves, then carries out the pending action if the save worked.
    pub fn save_then_pending(&mut self) {
        if self.save() {
            self.confirm_pending();
        } else {
            self.pending = None;
        }
    }
}

/// `file:line:column: field: message` for a scenario that did not load.
pub fn describe_load_error(error: &ScenarioError) -> String {
    format!("cannot open: {}", crate::error_chain(error))
}

/// The `.ron` files in `dir`, sorted by name; empty when the folder is missing.
pub fn bundled_scenarios(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut list: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    list.sort();
    list
}
