//! The window's keyboard shortcuts, read once a frame before the panels draw. Reading is
//! apart from acting on them: which part a key acts on depends on where the user last
//! pressed (Ctrl+Z undoes a controller edit in the designer, a scene edit elsewhere), and
//! that is for [`crate::app::App`] to decide.

use egui::{Key, Modifiers, Ui};

/// The shortcuts pressed this frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Keys {
    /// Ctrl+Shift+Z or Ctrl+Y.
    pub(crate) redo: bool,
    /// Ctrl+Z.
    pub undo: bool,
    /// Ctrl+S.
    pub save: bool,
    /// Ctrl+O.
    pub open: bool,
    /// Delete or Backspace.
    pub(crate) delete: bool,
    /// Escape.
    pub escape: bool,
    /// Enter (finishes a polygon).
    pub enter: bool,
    /// `.`: one fixed step.
    pub step: bool,
    /// `F`: follow the robot with the camera, or stop.
    pub follow: bool,
    /// `M`: show what the robot remembers, or stop.
    pub memory: bool,
    /// Space went down (panning may follow).
    pub(crate) space_pressed: bool,
    /// Space came up (play/pause, unless it was held to pan).
    pub(crate) space_released: bool,
}

impl Keys {
    /// The shortcuts of this frame, consumed from egui's input; `None` while a text field is
    /// being typed in. Keys are global otherwise: a button keeps focus after a click, and
    /// Space must not also activate it, so focus is given up here.
    pub fn read(ui: &mut Ui) -> Option<Keys> {
        if ui.ctx().egui_wants_keyboard_input() {
            return None;
        }
        ui.ctx().memory_mut(|m| {
            if let Some(id) = m.focused() {
                m.surrender_focus(id);
            }
        });
        let mut keys = ui.input_mut(|i| {
            let redo = i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z)
                || i.consume_key(Modifiers::COMMAND, Key::Y);
            Keys {
                redo,
                undo: i.consume_key(Modifiers::COMMAND, Key::Z),
                save: i.consume_key(Modifiers::COMMAND, Key::S),
                open: i.consume_key(Modifiers::COMMAND, Key::O),
                delete: i.consume_key(Modifiers::NONE, Key::Delete)
                    || i.consume_key(Modifiers::NONE, Key::Backspace),
                escape: i.consume_key(Modifiers::NONE, Key::Escape),
                enter: i.consume_key(Modifiers::NONE, Key::Enter),
                step: i.consume_key(Modifiers::NONE, Key::Period),
                follow: i.consume_key(Modifiers::NONE, Key::F),
                memory: i.consume_key(Modifiers::NONE, Key::M),
                ..Keys::default()
            }
        });
        (keys.space_pressed, keys.space_released) =
            ui.input(|i| (i.key_pressed(Key::Space), i.key_released(Key::Space)));
        Some(keys)
    }
}
