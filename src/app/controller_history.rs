//! Undo and redo of controller edits. Engines are immutable and shared (`Arc`), so a step is
//! just the engine that was replaced; the history spans all three controllers and remembers
//! which one each step changed, so undo also shows that controller.

use std::sync::Arc;

use crate::fuzzy::Engine;
use crate::nav::ControllerKind;

/// Most steps kept; the oldest go first.
const LIMIT: usize = 200;

/// The undo and redo stacks of controller definitions.
#[derive(Debug, Clone, Default)]
pub(crate) struct ControllerHistory {
    undo: Vec<(ControllerKind, Arc<Engine>)>,
    redo: Vec<(ControllerKind, Arc<Engine>)>,
    /// A drag or a typed value in progress on this controller: its later frames join the
    /// step its first frame made.
    group: Option<ControllerKind>,
    group_recorded: bool,
}

impl ControllerHistory {
    /// Notes that `kind` is about to be replaced; `before` is its current engine. A new edit
    /// drops whatever could be redone.
    pub fn record(&mut self, kind: ControllerKind, before: Arc<Engine>) {
        if self.group == Some(kind) {
            if self.group_recorded {
                return;
            }
            self.group_recorded = true;
        }
        self.undo.push((kind, before));
        if self.undo.len() > LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Starts a group: the edits of `kind` until [`ControllerHistory::end_group`] are one step.
    pub(crate) fn begin_group(&mut self, kind: ControllerKind) {
        if self.group != Some(kind) {
            self.group = Some(kind);
            self.group_recorded = false;
        }
    }

    /// Closes the open group.
    pub(crate) fn end_group(&mut self) {
        self.group = None;
        self.group_recorded = false;
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub(crate) fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Takes the last edit back: returns the controller and the engine to restore, given
    /// `current` to get the engine now in use for that controller.
    pub fn undo(
        &mut self,
        current: impl Fn(ControllerKind) -> Arc<Engine>,
    ) -> Option<(ControllerKind, Arc<Engine>)> {
        self.end_group();
        let (kind, engine) = self.undo.pop()?;
        self.redo.push((kind, current(kind)));
        Some((kind, engine))
    }

    /// Makes the last undone edit again.
    pub(crate) fn redo(
        &mut self,
        current: impl Fn(ControllerKind) -> Arc<Engine>,
    ) -> Option<(ControllerKind, Arc<Engine>)> {
        self.end_group();
        let (kind, engine) = self.redo.pop()?;
        self.undo.push((kind, current(kind)));
        Some((kind, engine))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine(name: &str) -> Arc<Engine> {
        let fll = crate::nav::ControllerKind::Behaviour.default_fll();
        let body = fll.split_once('\n').map_or("", |(_, rest)| rest);
        Arc::new(Engine::from_fll(&format!("Engine: {name}\n{body}")).unwrap())
    }

    #[test]
    fn undo_and_redo_walk_the_edits_of_every_controller() {
        let mut h = ControllerHistory::default();
        let mut now = [engine("a"), engine("m"), engine("v")];
        let slot = |k: ControllerKind| k as usize;
        // Two edits of behaviour, one of motion.
        h.record(ControllerKind::Behaviour, now[0].clone());
        now[0] = engine("a2");
        h.record(ControllerKind::Motion, now[1].clone());
        now[1] = engine("m2");
        let (kind, back) = h.undo(|k| now[slot(k)].clone()).unwrap();
        assert_eq!(kind, ControllerKind::Motion);
        now[1] = back;
        assert_eq!(now[1].name(), "m");
        let (kind, again) = h.redo(|k| now[slot(k)].clone()).unwrap();
        assert_eq!(kind, ControllerKind::Motion);
        assert_eq!(again.name(), "m2");
        assert!(h.can_undo() && !h.can_redo());
    }

    #[test]
    fn a_group_is_one_step_and_a_new_edit_drops_the_redo_stack() {
        let mut h = ControllerHistory::default();
        h.begin_group(ControllerKind::Behaviour);
        for _ in 0..5 {
            h.record(ControllerKind::Behaviour, engine("x"));
        }
        h.end_group();
        assert!(h.undo(|_| engine("y")).is_some());
        assert!(h.undo(|_| engine("y")).is_none(), "a drag must be one step");
        assert!(h.can_redo());
        h.record(ControllerKind::Motion, engine("z"));
        assert!(!h.can_redo());
    }
}
