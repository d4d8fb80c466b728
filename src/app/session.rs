//! The runs and the controllers they use: the method and compare mode chosen, the
//! simulations and their clock, the controller definitions (tuned or default) with their
//! undo history. This is where a run is rebuilt after an edit or a method switch and where
//! an edited controller is swapped into the running navigators, so that no panel has to
//! know how.

use std::sync::Arc;

use crate::fuzzy::Engine;
use crate::nav::{ControllerKind, Controllers, Method};
use crate::scenario::Scenario;

use super::controller_history::ControllerHistory;
use super::editor::Editor;
use super::runner::{Runner, Speed};
use super::view::Notice;

/// Why the window could not start on a scenario.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The built-in controllers failed to parse (a build defect).
    #[error("the built-in controller definitions do not load: {0}")]
    Controllers(crate::fuzzy::FllError),
    /// The navigator cannot use the controllers.
    #[error(transparent)]
    Bind(#[from] crate::nav::BindError),
    /// A controller file (from the command line or named by the scenario) cannot be used.
    #[error(transparent)]
    ControllerFile(#[from] crate::nav::ControllerFileError),
}

/// The runs of the scenario being edited and the controllers they use.
pub struct Session {
    /// The simulations and their clock.
    pub runner: Runner,
    /// The controller definitions in use (tuned or default).
    pub controllers: Controllers,
    defaults: Controllers,
    /// Undo and redo of controller edits (the designer's Undo, Ctrl+Z in its panel).
    pub(crate) controller_history: ControllerHistory,
    /// The method chosen in the control bar.
    pub method: Method,
    /// Whether the other method runs alongside as a ghost.
    pub compare: bool,
    built_revision: u64,
}

impl Session {
    /// A paused run of `scenario` with its own method and the built-in controllers.
    pub fn new(scenario: &Scenario) -> Result<Session, StartError> {
        let defaults = Controllers::defaults().map_err(StartError::Controllers)?;
        Session::with_controllers(scenario, defaults)
    }

    /// A paused run of `scenario` with its own method and `controllers` (a user's files in
    /// place of some built-in ones).
    pub(crate) fn with_controllers(
        scenario: &Scenario,
        controllers: Controllers,
    ) -> Result<Session, StartError> {
        let defaults = Controllers::defaults().map_err(StartError::Controllers)?;
        let method = scenario.method;
        let runner = Runner::new(scenario, method, false, &controllers)?;
        Ok(Session {
            runner,
            controllers,
            defaults,
            controller_history: ControllerHistory::default(),
            method,
            compare: false,
            built_revision: 0,
        })
    }

    /// Rebuilds the runs if the editor's scenario changed since they were built; called
    /// twice a frame so a drag rebuilds at most once a frame. Returns why the run could not
    /// start, if it could not.
    pub fn sync(&mut self, editor: &Editor) -> Option<Notice> {
        (editor.revision() != self.built_revision)
            .then(|| self.restart(editor))
            .flatten()
    }

    /// Starts the runs over from the editor's scenario (Reset), keeping play state and
    /// speed. Returns why the run could not start, if it could not (the old runs stay).
    pub(crate) fn restart(&mut self, editor: &Editor) -> Option<Notice> {
        let problem = match Runner::new(
            editor.scenario(),
            self.method,
            self.compare,
            &self.controllers,
        ) {
            Ok(runner) => {
                self.runner = runner.with_clock_of(&self.runner);
                None
            }
            Err(error) => Some(Notice::error(format!(
                "cannot start the run: {}",
                crate::error_chain(&error)
            ))),
        };
        self.built_revision = editor.revision();
        problem
    }

    /// Runs `method` from now on: the run restarts from the start with that navigator.
    pub(crate) fn set_method(&mut self, method: Method, editor: &Editor) -> Option<Notice> {
        if method == self.method {
            return None;
        }
        self.method = method;
        self.restart(editor)
    }

    /// Starts the runs over with `method`, switched to or not: a newly opened scenario runs
    /// with the method it names, from its start.
    pub(crate) fn restart_with(&mut self, method: Method, editor: &Editor) -> Option<Notice> {
        self.method = method;
        self.restart(editor)
    }

    /// Turns compare mode on or off; the runs restart together.
    pub fn set_compare(&mut self, compare: bool, editor: &Editor) -> Option<Notice> {
        if compare == self.compare {
            return None;
        }
        self.compare = compare;
        self.restart(editor)
    }

    /// Toggles play/pause (Space). Playing a finished run restarts it.
    pub(crate) fn toggle_play(&mut self, editor: &Editor) -> Option<Notice> {
        let mut problem = None;
        if !self.runner.playing && self.runner.runs().all(|r| r.finished().is_some()) {
            problem = self.restart(editor);
        }
        self.runner.playing = !self.runner.playing;
        problem
    }

    /// Pauses and takes one fixed step (Step, the `.` key).
    pub fn step(&mut self) {
        self.runner.playing = false;
        self.runner.step_once();
    }

    /// Sets the clock's speed.
    pub(crate) fn set_speed(&mut self, speed: Speed) {
        self.runner.speed = speed;
    }

    /// Uses `engine` for `kind` from now on, in the running navigators too.
    /// The change is one step of the controllers' undo history.
    pub fn set_controller(&mut self, kind: ControllerKind, engine: Engine) {
        let before = self.controllers.get(kind).clone();
        self.controller_history.record(kind, before);
        self.install_controller(kind, Arc::new(engine));
    }

    /// Puts `engine` in use for `kind` without touching the undo history.
    fn install_controller(&mut self, kind: ControllerKind, engine: Arc<Engine>) {
        self.controllers.set(kind, engine.clone());
        for run in self.runner.runs() {
            run.link.post(kind, engine.clone());
        }
    }

    /// The first controller edit a running navigator refused since the last call, as the
    /// message to show. A refused swap leaves that run on its previous controller; without
    /// the message the window would go on as if the edit were in use.
    pub(crate) fn take_refused_swap(&self) -> Option<Notice> {
        let mut refused = None;
        for run in self.runner.runs() {
            // Every run's error is taken, so none is shown again later.
            if let Some(error) = run.link.take_error() {
                refused.get_or_insert(error);
            }
        }
        refused.map(|error| {
            Notice::error(format!(
                "the running simulation keeps its previous controller: {error}"
            ))
        })
    }

    /// Takes back the last controller edit. Returns the controller it changed, for the
    /// designer to show, or `None` when there was nothing to undo.
    pub(crate) fn undo_controller(&mut self) -> Option<ControllerKind> {
        let controllers = &self.controllers;
        let step = self.controller_history.undo(|k| controllers.get(k).clone());
        self.restore_controller(step)
    }

    /// Makes the last undone controller edit again; returns the controller it changed.
    pub(crate) fn redo_controller(&mut self) -> Option<ControllerKind> {
        let controllers = &self.controllers;
        let step = self.controller_history.redo(|k| controllers.get(k).clone());
        self.restore_controller(step)
    }

    /// Puts back an engine from the undo history.
    fn restore_controller(
        &mut self,
        step: Option<(ControllerKind, Arc<Engine>)>,
    ) -> Option<ControllerKind> {
        let (kind, engine) = step?;
        self.install_controller(kind, engine);
        Some(kind)
    }

    /// Puts the built-in definition of `kind` back (one undoable step); returns the message
    /// that says so.
    pub(crate) fn reset_controller(&mut self, kind: ControllerKind) -> Notice {
        let engine = self.defaults.get(kind).as_ref().clone();
        self.set_controller(kind, engine);
        Notice::info(format!("{} controller reset to its default", kind.name()))
    }

    /// The built-in definition of `kind`, to tell tuned terms from default ones.
    pub(crate) fn default_controller(&self, kind: ControllerKind) -> &Arc<Engine> {
        self.defaults.get(kind)
    }
}
