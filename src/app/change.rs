//! What a panel reports back to the frame. A panel edits only the part it is given (the
//! editor, the session, the view or a piece of one); anything beyond it, such as a message
//! for the status line, a file to open through the unsaved-changes prompt, or a tuned
//! controller to install, it returns as a [`Change`], which [`crate::app::App`] carries out as
//! soon as the panel returns, in order.

use std::path::PathBuf;

use crate::fuzzy::Engine;
use crate::nav::ControllerKind;

use super::ui::file_dialog::Purpose;
use super::view::Notice;

/// Something a panel did or asked for that parts it does not hold must follow.
#[derive(Debug, Clone)]
pub enum Change {
    /// Show this message in the status area.
    Notice(Notice),
    /// Open this scenario (or ROS map), asking first when unsaved changes would be lost.
    Open(PathBuf),
    /// Open the scenario named in the path field.
    OpenPathField,
    /// Save (Ctrl+S): to the document's file, or through Save As when it has none.
    Save,
    /// Show the file browser for this purpose.
    Browse(Purpose),
    /// Show the automatic tuning window.
    ShowTuner,
    /// A tuning finished and was applied: use this engine for this controller from now on.
    ControllerTuned(ControllerKind, Box<Engine>),
}

impl From<Notice> for Change {
    fn from(notice: Notice) -> Change {
        Change::Notice(notice)
    }
}
