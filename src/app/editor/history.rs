//! Undo and redo as whole-scenario snapshots: a scenario is a few kilobytes, so copying it per
//! edit is simpler and safer than inverting each kind of edit.

use crate::scenario::Scenario;

/// How many edits can be undone; older ones are forgotten so memory stays bounded.
pub(crate) const HISTORY_LIMIT: usize = 200;

/// The undo and redo stacks of one document.
#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Scenario>,
    redo: Vec<Scenario>,
}

impl History {
    /// Records `before`, the state an edit replaced; a new edit makes the redo stack stale.
    pub fn record(&mut self, before: Scenario) {
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Steps back: returns the state to restore, given the current one (kept for redo).
    pub fn undo(&mut self, current: &Scenario) -> Option<Scenario> {
        let previous = self.undo.pop()?;
        self.redo.push(current.clone());
        Some(previous)
    }

    /// Steps forward again after an undo.
    pub(crate) fn redo(&mut self, current: &Scenario) -> Option<Scenario> {
        let next = self.redo.pop()?;
        self.undo.push(current.clone());
        Some(next)
    }

    /// Whether there is anything to undo (greys out the button otherwise).
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is anything to redo.
    pub(crate) fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Forgets everything, e.g. when another file is opened.
    pub fn clear(&mut self) {
        self.undo.clear();
        self.redo.clear();
    }
}
