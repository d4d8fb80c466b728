//! What the window shows around the run and the scenario: the camera, which panels are
//! open, the dialogs and prompts, the last message, the hand-off to the GPU scene layer and
//! the panels' own state between frames. None of it is saved or simulated, so a panel that
//! only changes how things look edits this and nothing else.

use std::path::{Path, PathBuf};

use super::scene_layer::{SceneImage, SceneRequest};
use super::ui::file_dialog::{FileBrowser, Purpose};
use super::ui::tune_panel::TunePanel;
use super::ui::tuning::TuningState;

/// A message in the status area: what just happened, or what went wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// The text shown.
    pub text: String,
    /// Errors are drawn in red and stay until dismissed or replaced.
    pub is_error: bool,
}

impl Notice {
    /// A report of something done, so the user sees the click took effect.
    pub fn info(text: impl Into<String>) -> Notice {
        Notice {
            text: text.into(),
            is_error: false,
        }
    }

    /// A refusal or failure, shown in red until dismissed, so it is not missed.
    pub fn error(text: impl Into<String>) -> Notice {
        Notice {
            text: text.into(),
            is_error: true,
        }
    }
}

/// Something that would lose unsaved edits and waits for the user's answer.
#[derive(Debug, Clone, PartialEq)]
pub enum PendingAction {
    /// Open this file.
    Open(PathBuf),
    /// Close the window.
    Quit,
}

/// What the user answered to the unsaved-changes prompt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PendingAnswer {
    /// Save first, then go on if the save worked.
    Save,
    /// Go on and lose the changes.
    Discard,
    /// Do nothing.
    Cancel,
}

/// The files panel's own state: what it lists and what is typed in it.
#[derive(Debug, Clone, Default)]
pub struct FilesPanel {
    /// The path field, for typing a scenario's path directly.
    pub path_field: String,
    /// The bundled scenarios (`scenarios/*.ron`), listed for one-click opening.
    pub bundled: Vec<PathBuf>,
    /// Whether saving writes the controllers that differ from the built-in ones beside the
    /// scene and names them in it (on by default: a scene carries what it was tuned with).
    pub save_controllers: bool,
}

/// The modal questions and the file browser; at most one waits for the user at a time.
#[derive(Debug, Default)]
pub struct Dialogs {
    /// The Open or Save As (or FLL) dialog, while one is open.
    pub file_browser: Option<FileBrowser>,
    /// A save's target that exists and waits for "replace it?", with what the save is for.
    pub replace_prompt: Option<(Purpose, PathBuf)>,
    /// An action waiting for "discard unsaved changes?".
    pub pending: Option<PendingAction>,
    /// Edits a previous session left unsaved, waiting for "restore or discard?" (or why
    /// the copy it left does not load).
    pub(crate) recovered:
        Option<Result<super::recovery::Recovered, crate::scenario::ScenarioError>>,
}

/// How many metres across the scene shows at most when following the robot starts.
pub const FOLLOW_SPAN_M: f64 = 12.0;

/// Everything about the window that is neither the document nor the runs.
pub struct View {
    /// The view of the central area, in egui points.
    pub camera: crate::render::Camera,
    /// While set, the camera keeps the whole arena in view (after opening a file, or the Fit
    /// button); panning or zooming clears it.
    pub fit_requested: bool,
    /// While set, the camera keeps the robot at the centre of the scene (key `F`, or the
    /// follow toggle), at the zoom the user picks: on a map of tens of metres the robot is
    /// otherwise a few pixels. Panning clears it.
    pub follow_robot: bool,
    /// Set when following starts: the next frame may zoom in (see [`View::follow`]).
    pub(crate) follow_zoom_pending: bool,
    /// Whether the fuzzy designer (right panel) is shown.
    pub show_tuning: bool,
    /// Whether the telemetry panel is shown.
    pub show_telemetry: bool,
    /// Whether the scene shows what the robot remembers and the route it follows
    /// ([`crate::render::RenderOptions::memory`]): off at first, since it covers the floor.
    pub show_memory: bool,
    /// The last message.
    pub notice: Option<Notice>,
    /// The files panel.
    pub files: FilesPanel,
    /// The open dialogs and prompts.
    pub dialogs: Dialogs,
    /// The fuzzy designer panel's state (shown controller, fields being typed, errors).
    pub designer: TuningState,
    /// The automatic tuning window (`ui/tune_panel.rs`): it works on copies and changes the
    /// session's controllers only on Apply, so it is a dialog, not session state.
    pub tuner: TunePanel,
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
    pub(crate) panels_on_cleared_frame: bool,
    /// Plots without grid and background (see [`crate::app::ui::lean_plots`]); the window
    /// sets it from its options and adapter.
    pub lean_plots: bool,
    /// Set when Space was held for panning, so its release does not toggle play.
    pub(crate) space_pan_used: bool,
    /// Set once the user confirmed quitting (or there was nothing to lose).
    pub(crate) quit_confirmed: bool,
}

impl View {
    /// The window's first look: the paper's 12 × 8 m arena at 60 points per metre until the
    /// first frame fits the real one, every panel shown, `path_field` prefilled.
    pub fn new(path_field: String) -> View {
        View {
            camera: crate::render::Camera::centered(
                crate::sim::DVec2::new(6.0, 4.0),
                60.0,
                crate::sim::DVec2::ZERO,
            ),
            fit_requested: true,
            follow_robot: false,
            follow_zoom_pending: false,
            show_tuning: true,
            show_telemetry: true,
            show_memory: false,
            notice: None,
            files: FilesPanel {
                path_field,
                bundled: bundled_scenarios(Path::new("scenarios")),
                save_controllers: true,
            },
            dialogs: Dialogs::default(),
            designer: TuningState::default(),
            tuner: TunePanel::default(),
            scene_request: None,
            scene_rect: None,
            scene_image: None,
            panels_on_cleared_frame: false,
            lean_plots: false,
            space_pan_used: false,
            quit_confirmed: false,
        }
    }

    /// Turns following the robot on or off. Turned on over a view wider than
    /// [`FOLLOW_SPAN_M`], the scene zooms in to that span on its next frame, so the robot is
    /// large enough to watch.
    pub(crate) fn toggle_follow(&mut self) {
        self.follow_robot = !self.follow_robot;
        self.follow_zoom_pending = self.follow_robot;
        if self.follow_robot {
            self.fit_requested = false;
            self.inform("following the robot (F or a pan stops)");
        } else {
            self.inform("camera free (F follows the robot)");
        }
    }

    /// Where the camera looks this frame when following: centred on `robot`, and zoomed in
    /// to [`FOLLOW_SPAN_M`] across on the first frame of following if it showed more.
    pub fn follow(&mut self, robot: crate::sim::DVec2) {
        let camera = &mut self.camera;
        if std::mem::take(&mut self.follow_zoom_pending) && camera.viewport_size.x > 1.0 {
            let shown = camera.viewport_size.x / camera.pixels_per_metre;
            if shown > FOLLOW_SPAN_M {
                camera.pixels_per_metre = camera.viewport_size.x / FOLLOW_SPAN_M;
            }
        }
        camera.center_in_world = robot;
        self.fit_requested = false;
    }

    /// Shows `notice` if there is one; an operation that may fail returns its message for
    /// this.
    pub(crate) fn notify(&mut self, notice: Option<Notice>) {
        if let Some(notice) = notice {
            self.notice = Some(notice);
        }
    }

    /// Shows an informational message.
    pub(crate) fn inform(&mut self, text: impl Into<String>) {
        self.notice = Some(Notice::info(text));
    }

    /// Shows an error message.
    pub fn report(&mut self, text: impl Into<String>) {
        self.notice = Some(Notice::error(text));
    }
}

/// The `.ron` files in `dir`, sorted by name; when the folder is missing (the binary runs
/// outside a checkout), the built-in scenarios by name, which open without a file.
pub(crate) fn bundled_scenarios(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return crate::scenario::BUNDLED
            .iter()
            .map(|b| PathBuf::from(b.name))
            .collect();
    };
    let mut list: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    list.sort();
    list
}
