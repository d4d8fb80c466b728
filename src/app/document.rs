//! The scenario being edited and the file behind it: the editor (which holds the scenario and
//! its undo history), where it was loaded from or saved to, and the copy on disk that tells
//! whether anything would be lost. Opening, importing and saving are here as plain Rust on
//! files, so that the window only decides when to ask first.

use std::path::{Path, PathBuf};

use crate::nav::Method;
use crate::scenario::map::MapError;
use crate::scenario::{ControllersSpec, Scenario, ScenarioError};

use super::editor::Editor;

/// The document: the scenario in the editor and its file.
pub struct Document {
    /// The scenario editor (the document's current contents).
    pub editor: Editor,
    /// Where it was loaded from or last saved to; `None` for a new or imported scenario.
    pub path: Option<PathBuf>,
    /// The scenario as on disk, to tell whether there are unsaved changes.
    saved: Scenario,
    /// The controller files the scene names, kept beside the editor's scenario rather than
    /// in it: editing obstacles never touches them, and a new reference (Save with the
    /// controllers) does not rebuild the runs.
    pub controllers: ControllersSpec,
}

/// Why a file did not open or save; its text is what the status line shows (file, line,
/// column and field where the scenario loader knows them).
#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    /// The scenario file did not load; the editor keeps what it had.
    #[error("cannot open: {}", crate::error_chain(.0))]
    Open(ScenarioError),
    /// The ROS map did not import.
    #[error("cannot import: {}", crate::error_chain(.0))]
    Import(MapError),
    /// Save was asked for without a file name.
    #[error("type a file name in the path field first")]
    NoFileName,
    /// The scenario could not be written; the file on disk is as it was.
    #[error("not saved: {}", crate::error_chain(.0))]
    Save(ScenarioError),
    /// A controller file beside the scenario could not be written; the scenario is not saved
    /// either.
    #[error("not saved: {}: {}", path.display(), crate::error_chain(cause))]
    Controller {
        /// The controller file.
        path: std::path::PathBuf,
        /// Why it could not be written.
        cause: crate::files::WriteError,
    },
}

/// What opening a file put in the editor, for the parts of the window that follow it.
#[derive(Debug, Clone, PartialEq)]
pub struct Opened {
    /// The method the scenario names: the runs switch to it.
    pub method: Method,
    /// What the path field shows now (for an imported map, the `.ron` to save it as).
    pub path_field: String,
    /// What to tell the user.
    pub message: String,
}

impl Document {
    /// `scenario`, loaded from `path` if it came from a file, with nothing unsaved.
    pub fn new(mut scenario: Scenario, path: Option<PathBuf>) -> Document {
        let controllers = std::mem::take(&mut scenario.controllers);
        Document {
            editor: Editor::new(scenario.clone()),
            path,
            saved: scenario,
            controllers,
        }
    }

    /// The scenario being edited (and run), without its `controllers` (see
    /// [`Document::controllers`]).
    pub fn scenario(&self) -> &Scenario {
        self.editor.scenario()
    }

    /// Whether the scenario differs from the file on disk.
    pub fn is_dirty(&self) -> bool {
        self.editor.scenario() != &self.saved
    }

    /// The title for the window bar: file name and an unsaved-changes marker.
    pub fn title(&self) -> String {
        let name = self
            .path
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "unsaved scenario".to_owned());
        let marker = if self.is_dirty() { "*" } else { "" };
        format!("{name}{marker} - fuzzynav")
    }

    /// Replaces the document with the file at `path`. A file that fails to load returns its
    /// error (file, line, column) and the current scenario stays. A ROS map (`.yaml`,
    /// `.pgm`, `.png`) is imported as a new, unsaved scenario with a suggested start and
    /// target, to drag and then Save As.
    pub fn open(&mut self, path: &Path) -> Result<Opened, DocumentError> {
        if crate::scenario::map::is_map_file(path) {
            return self.import_map(path);
        }
        let (mut scenario, source) = Scenario::open(path).map_err(DocumentError::Open)?;
        let method = scenario.method;
        self.controllers = std::mem::take(&mut scenario.controllers);
        self.editor.replace_scenario(scenario.clone());
        // A built-in scenario has no file: Save asks where.
        self.path = source.path().map(Path::to_path_buf);
        self.saved = scenario;
        Ok(Opened {
            method,
            path_field: self
                .path
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            message: format!("opened {source}"),
        })
    }

    /// Imports a ROS map (a bare image at 5 cm per pixel, `map_server`'s usual resolution)
    /// into the editor as a scenario without a file.
    fn import_map(&mut self, path: &Path) -> Result<Opened, DocumentError> {
        use crate::scenario::map::{MapOptions, OccupancyMap, import_map};
        let options = MapOptions {
            resolution_m: (!path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml")))
            .then_some(0.05),
            unknown_occupied: false,
            drop_specks: false,
        };
        let clearance = crate::scenario::RobotSpec::default().body_radius * 2.0;
        let imported = OccupancyMap::load(path, options).and_then(|map| {
            let Some((start, target)) = map.suggest_start_target(clearance) else {
                return Err(MapError::Invalid(crate::scenario::Diagnostic {
                    origin: path.display().to_string(),
                    position: None,
                    field: String::new(),
                    message: "no free cell has room for the robot".to_owned(),
                }));
            };
            import_map(path, options, start, target)
        });
        let scenario = imported.map_err(DocumentError::Import)?;
        let method = scenario.method;
        self.controllers = ControllersSpec::default();
        self.editor.replace_scenario(scenario.clone());
        // No file behind it yet, and unsaved: Save asks where.
        self.path = None;
        self.saved = Scenario {
            name: String::new(),
            ..scenario.clone()
        };
        let mut ron_path = path.to_path_buf();
        ron_path.set_extension("ron");
        Ok(Opened {
            method,
            path_field: ron_path.display().to_string(),
            message: format!(
                "imported {} ({} obstacles); drag the start and target, then Save As",
                path.display(),
                scenario.obstacles.len()
            ),
        })
    }

    /// Puts a recovered scenario in the editor as unsaved edits of `source` (compared with
    /// that file as it is on disk now; without a file, or if it no longer loads, everything
    /// counts as unsaved).
    pub fn restore(&mut self, scenario: Scenario, source: Option<PathBuf>) {
        let on_disk = source.as_deref().and_then(|p| Scenario::load(p).ok());
        self.editor.replace_scenario(scenario.clone());
        self.saved = on_disk.unwrap_or_else(|| Scenario {
            name: format!("{} (not saved)", scenario.name),
            ..scenario
        });
        self.path = source;
    }

    /// Saves atomically to `path` and makes it the document's file. Returns the message
    /// that says so, or why it was not saved.
    pub fn save_as(&mut self, path: &Path) -> Result<String, DocumentError> {
        if path.as_os_str().is_empty() {
            return Err(DocumentError::NoFileName);
        }
        let file = Scenario {
            controllers: self.controllers.clone(),
            ..self.editor.scenario().clone()
        };
        file.save(path).map_err(DocumentError::Save)?;
        self.path = Some(path.to_path_buf());
        self.saved = self.editor.scenario().clone();
        Ok(format!("saved {}", path.display()))
    }
}
