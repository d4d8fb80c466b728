//! A recovery copy of a scenario with unsaved edits, so that a crash or a killed window loses
//! nothing: while the document is dirty, the scenario is written (atomically: temp file,
//! fsync, rename, as every save) to a state folder a moment after each edit and every few
//! seconds while edits keep coming; saving, or having nothing unsaved, removes it. The next
//! start finds it and offers to restore it or to discard it.
//!
//! The folder is `$FUZZYNAV_STATE_DIR` when set (tests point it at a temporary folder), else
//! the platform's state folder: `$XDG_STATE_HOME/fuzzynav` or `~/.local/state/fuzzynav` on
//! Linux, `~/Library/Application Support/fuzzynav` on macOS, `%LOCALAPPDATA%\fuzzynav` on
//! Windows. It holds `recovery.ron` (the scenario) and `recovery-source.txt` (the file it was
//! opened from, if any).

use std::path::{Path, PathBuf};

use crate::files::{WriteError, write_atomically};
use crate::scenario::{Scenario, ScenarioError};

use super::document::Document;

/// The environment variable that overrides the state folder.
pub(crate) const STATE_DIR_ENV: &str = "FUZZYNAV_STATE_DIR";
/// Seconds after the last edit before the copy is written.
pub(crate) const DEBOUNCE_S: f64 = 0.5;
/// While edits keep coming (a long drag), the copy is written at least this often (s).
pub(crate) const MAX_DELAY_S: f64 = 3.0;

const SCENARIO_FILE: &str = "recovery.ron";
const SOURCE_FILE: &str = "recovery-source.txt";

/// What a previous session left behind.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    /// The scenario with the unsaved edits.
    pub scenario: Scenario,
    /// The file it was opened from or last saved to; `None` for a new or imported scenario.
    pub source: Option<PathBuf>,
}

/// Why the recovery copy could not be written; reported once as `no recovery copy: …`, with
/// its cause (through [`crate::error_chain`]).
#[derive(Debug, thiserror::Error)]
pub(crate) enum RecoveryError {
    /// The state folder could not be created.
    #[error("{}: cannot create the folder", dir.display())]
    Folder {
        /// The state folder.
        dir: PathBuf,
        /// What the file system said.
        #[source]
        source: std::io::Error,
    },
    /// The file naming the scenario's source could not be written.
    #[error("{}", path.display())]
    Source {
        /// The file.
        path: PathBuf,
        /// What failed.
        #[source]
        source: WriteError,
    },
    /// The scenario could not be written.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// Writes and removes the recovery copy of one window's document.
#[derive(Debug, Clone)]
pub struct Recovery {
    /// The state folder; `None` when no folder could be found (nothing is written then).
    dir: Option<PathBuf>,
    /// The editor revision last seen, and when (egui time, s) it was first seen.
    seen: Option<(u64, f64)>,
    /// When the oldest edit not yet written was made.
    unwritten_since: Option<f64>,
    /// The revision whose copy is on disk.
    written: Option<u64>,
    /// The last write failure, reported once.
    pub failure: Option<String>,
}

impl Recovery {
    /// No recovery at all: what [`super::App::new`] starts with, so that only the window
    /// (`fuzzynav gui`, [`Recovery::from_env`]) and the tests that ask write a copy.
    pub fn disabled() -> Recovery {
        Recovery {
            dir: None,
            ..Recovery::in_dir(PathBuf::new())
        }
    }

    /// Recovery in `dir`.
    pub fn in_dir(dir: impl Into<PathBuf>) -> Recovery {
        Recovery {
            dir: Some(dir.into()),
            seen: None,
            unwritten_since: None,
            written: None,
            failure: None,
        }
    }

    /// Recovery in the folder named by [`STATE_DIR_ENV`], or the platform's state folder.
    pub fn from_env() -> Recovery {
        state_dir().map_or_else(Recovery::disabled, Recovery::in_dir)
    }

    /// The folder in use, if any.
    pub fn dir(&self) -> Option<&Path> {
        self.dir.as_deref()
    }

    /// Whether a recovery copy is on disk.
    pub fn exists(&self) -> bool {
        self.dir
            .as_ref()
            .is_some_and(|d| d.join(SCENARIO_FILE).is_file())
    }

    /// The copy a previous session left, if there is one that loads. One that does not load
    /// (cut short, or from an incompatible version) is `Err` with why, so it can be shown
    /// and discarded.
    pub fn pending(&self) -> Option<Result<Recovered, ScenarioError>> {
        let dir = self.dir.as_ref()?;
        let path = dir.join(SCENARIO_FILE);
        if !path.is_file() {
            return None;
        }
        let source = std::fs::read_to_string(dir.join(SOURCE_FILE))
            .ok()
            .map(|s| s.trim_end_matches('\n').to_owned())
            .filter(|s| !s.is_empty())
            .map(PathBuf::from);
        Some(Scenario::load(&path).map(|scenario| Recovered { scenario, source }))
    }

    /// Removes the copy (after a save, a discard, or with nothing unsaved).
    pub fn remove(&mut self) {
        if let Some(dir) = &self.dir {
            let _ = std::fs::remove_file(dir.join(SCENARIO_FILE));
            let _ = std::fs::remove_file(dir.join(SOURCE_FILE));
        }
        self.written = None;
        self.unwritten_since = None;
    }

    /// Called once a frame with egui's clock (s): writes the copy when the document has
    /// unsaved edits that settled for [`DEBOUNCE_S`] (or have waited [`MAX_DELAY_S`]), and
    /// removes it when nothing is unsaved.
    pub fn tick(&mut self, now_s: f64, document: &Document) {
        if self.dir.is_none() {
            return;
        }
        let revision = document.editor.revision();
        if !document.is_dirty() {
            if self.written.is_some() {
                self.remove();
            }
            self.seen = Some((revision, now_s));
            return;
        }
        match self.seen {
            Some((seen, _)) if seen == revision => {}
            _ => {
                self.seen = Some((revision, now_s));
                self.unwritten_since.get_or_insert(now_s);
            }
        }
        if self.written == Some(revision) {
            self.unwritten_since = None;
            return;
        }
        let since_edit = self.seen.map_or(0.0, |(_, at)| now_s - at);
        let waited = self.unwritten_since.map_or(0.0, |at| now_s - at);
        if since_edit >= DEBOUNCE_S || waited >= MAX_DELAY_S {
            self.write(document);
        }
    }

    /// Writes the copy now (see [`Recovery::tick`]).
    pub fn write(&mut self, document: &Document) {
        let Some(dir) = &self.dir else {
            return;
        };
        let result = std::fs::create_dir_all(dir)
            .map_err(|source| RecoveryError::Folder {
                dir: dir.clone(),
                source,
            })
            .and_then(|()| {
                let source = document
                    .path
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default();
                let path = dir.join(SOURCE_FILE);
                write_atomically(&path, source.as_bytes())
                    .map_err(|source| RecoveryError::Source { path, source })
            })
            .and_then(|()| {
                document
                    .scenario()
                    .save(&dir.join(SCENARIO_FILE))
                    .map_err(RecoveryError::from)
            });
        match result {
            Ok(()) => {
                self.written = Some(document.editor.revision());
                self.unwritten_since = None;
                self.failure = None;
            }
            Err(why) => {
                self.failure = Some(format!("no recovery copy: {}", crate::error_chain(&why)));
            }
        }
    }
}

/// The state folder: [`STATE_DIR_ENV`], or the platform's.
fn state_dir() -> Option<PathBuf> {
    let var = |name: &str| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if let Some(dir) = var(STATE_DIR_ENV) {
        return Some(dir);
    }
    let base = if cfg!(target_os = "windows") {
        var("LOCALAPPDATA")
    } else if cfg!(target_os = "macos") {
        var("HOME").map(|h| h.join("Library").join("Application Support"))
    } else {
        var("XDG_STATE_HOME").or_else(|| var("HOME").map(|h| h.join(".local").join("state")))
    };
    base.map(|b| b.join("fuzzynav"))
}
