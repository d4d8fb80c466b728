//! Controllers read from files: an FLL or MATLAB `.fis` file given on the command line, named
//! by a scenario, or imported in the window replaces one built-in controller. A file is
//! checked against what the navigators feed and read before any run starts, so a misspelt
//! variable is an error that names the file and the line, never a failed run later.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::controllers::{BindError, ControllerKind, Controllers};
use crate::{Method, baseline, build_navigator, proposed};
use fuzzynav_fuzzy::Engine;

/// A file format the fuzzy engine reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControllerFormat {
    /// fuzzylite's FLL.
    Fll,
    /// MATLAB's Fuzzy Logic Toolbox `.fis`.
    Fis,
}

impl ControllerFormat {
    /// The format a file name says (`.fll` or `.fis`, any case), if it says one.
    pub fn of_path(path: &Path) -> Option<ControllerFormat> {
        let ext = path.extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("fis") {
            Some(ControllerFormat::Fis)
        } else if ext.eq_ignore_ascii_case("fll") {
            Some(ControllerFormat::Fll)
        } else {
            None
        }
    }

    /// The file name's format, else the content's: a `.fis` file opens with a `[System]`
    /// section, an FLL file with `Engine:`.
    pub(crate) fn detect(path: &Path, text: &str) -> ControllerFormat {
        ControllerFormat::of_path(path).unwrap_or_else(|| {
            let first = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty() && !l.starts_with('#') && !l.starts_with('%'));
            if first.is_some_and(|l| l.starts_with('[')) {
                ControllerFormat::Fis
            } else {
                ControllerFormat::Fll
            }
        })
    }
}

/// Why a controller file cannot be used. Every message starts with the file, and with the
/// line where one is known, in the `file:line:` form editors jump to.
#[derive(Debug, thiserror::Error)]
pub enum ControllerFileError {
    /// The file could not be read.
    #[error("{}: cannot read the controller file", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid FLL or `.fis`.
    #[error("{}:{line}: {message}", path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// The built-in controllers did not parse (a build defect; the tests check them).
    #[error("the built-in controllers do not load")]
    BuiltIn(#[from] fuzzynav_fuzzy::FllError),
    /// The file is a valid engine, but not one the navigators can drive as this controller.
    #[error("{}{}: {problem}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Interface {
        path: PathBuf,
        /// The line of the declaration the problem is about, when there is one.
        line: Option<usize>,
        problem: String,
    },
    /// The file declares every variable, and still a navigator that runs it cannot bind it.
    #[error("{}: {cause}", path.display())]
    Binding { path: PathBuf, cause: BindError },
}

/// What one variable of a controller means to the navigators: the contract a user's
/// controller file must keep (docs/controllers.md lists the same table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableContract {
    /// The name the file must declare.
    pub name: &'static str,
    /// The unit of the values fed or read.
    pub unit: &'static str,
    /// The values the navigators feed (inputs) or expect (outputs), for documentation.
    pub range: (f64, f64),
    /// What the value is, with its sign convention.
    pub meaning: &'static str,
}

/// The variables each controller must declare, in the order the navigators feed them.
pub fn contract(
    kind: ControllerKind,
) -> (&'static [VariableContract], &'static [VariableContract]) {
    match kind {
        ControllerKind::Behaviour => (&BEHAVIOUR_INPUTS, &BEHAVIOUR_OUTPUTS),
        ControllerKind::Motion => (&MOTION_INPUTS, &MOTION_OUTPUTS),
        ControllerKind::VirtualTargets => (&VT_INPUTS, &VT_OUTPUTS),
    }
}

const fn var(
    name: &'static str,
    unit: &'static str,
    range: (f64, f64),
    meaning: &'static str,
) -> VariableContract {
    VariableContract {
        name,
        unit,
        range,
        meaning,
    }
}

const BEHAVIOUR_INPUTS: [VariableContract; 4] = [
    var(
        proposed::behaviour::INPUTS[0],
        "count",
        (0.0, 3.0),
        "how many of the left sonars (1-3) read an obstacle",
    ),
    var(
        proposed::behaviour::INPUTS[1],
        "count",
        (0.0, 3.0),
        "how many of the front sonars (3-5) read an obstacle",
    ),
    var(
        proposed::behaviour::INPUTS[2],
        "count",
        (0.0, 3.0),
        "how many of the right sonars (5-7) read an obstacle",
    ),
    var(
        proposed::behaviour::INPUTS[3],
        "deg",
        (-180.0, 180.0),
        "heading error to the current target, positive when it lies to the left",
    ),
];
const BEHAVIOUR_OUTPUTS: [VariableContract; 1] = [var(
    proposed::behaviour::OUTPUT,
    "-",
    (0.0, 1.0),
    "behaviour value: target reaching 0, wall following 1/3, obstacle avoiding 2/3, emergency 1",
)];
const MOTION_INPUTS: [VariableContract; 4] = [
    var(
        proposed::motion::INPUTS[0],
        "-",
        (0.0, 1.0),
        "the behaviour controller's output",
    ),
    var(
        proposed::motion::INPUTS[1],
        "m",
        (0.0, 20.0),
        "distance to the current target (the final one or an intermediate one)",
    ),
    var(
        proposed::motion::INPUTS[2],
        "deg",
        (-180.0, 180.0),
        "heading error to the current target, mirrored so the obstacle is on the right: \
         positive means turn left, away from it",
    ),
    var(
        proposed::motion::INPUTS[3],
        "m",
        (0.0, 3.0),
        "smallest front reading (sonars 3-5)",
    ),
];
const MOTION_OUTPUTS: [VariableContract; 2] = [
    var(
        proposed::motion::OUTPUTS[0],
        "rad/s",
        (-10.0, 10.0),
        "left wheel angular speed (mirrored with the right one for the other side)",
    ),
    var(
        proposed::motion::OUTPUTS[1],
        "rad/s",
        (-10.0, 10.0),
        "right wheel angular speed",
    ),
];
const VT_INPUTS: [VariableContract; 4] = [
    var(
        baseline::INPUTS[0],
        "m",
        (0.0, 3.0),
        "smallest left reading (sonars 1-3)",
    ),
    var(
        baseline::INPUTS[1],
        "m",
        (0.0, 3.0),
        "smallest front reading (sonars 3-5)",
    ),
    var(
        baseline::INPUTS[2],
        "m",
        (0.0, 3.0),
        "smallest right reading (sonars 5-7)",
    ),
    var(
        baseline::INPUTS[3],
        "deg",
        (-180.0, 180.0),
        "heading error to the final target, positive when it lies to the left",
    ),
];
const VT_OUTPUTS: [VariableContract; 2] = [
    var(
        baseline::OUTPUTS[0],
        "deg",
        (-90.0, 90.0),
        "bearing of the next virtual target from the heading, positive to the left",
    ),
    var(
        baseline::OUTPUTS[1],
        "m",
        (0.0, 1.5),
        "distance of the next virtual target from the robot",
    ),
];

impl ControllerKind {
    /// Whether `method` runs this controller (only those are checked when one is replaced).
    pub fn is_used_by(self, method: Method) -> bool {
        matches!(
            (self, method),
            (
                ControllerKind::Behaviour | ControllerKind::Motion,
                Method::Proposed | Method::Paper
            ) | (ControllerKind::VirtualTargets, Method::Baseline)
        )
    }
}

/// Parses FLL or `.fis` text (by the file name, else by content); syntax errors name `path`
/// and the line.
pub(crate) fn parse_engine(path: &Path, text: &str) -> Result<Engine, ControllerFileError> {
    let syntax = |line, message| ControllerFileError::Syntax {
        path: path.to_path_buf(),
        line,
        message,
    };
    match ControllerFormat::detect(path, text) {
        ControllerFormat::Fll => Engine::from_fll(text).map_err(|e| syntax(e.line, e.message)),
        ControllerFormat::Fis => Engine::from_fis(text)
            .map_err(|e| syntax(e.line, format!("{}: {}", e.field, e.message))),
    }
}

/// Reads an FLL or `.fis` file as an engine, without checking it against a controller.
pub fn read_engine(path: &Path) -> Result<Engine, ControllerFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| ControllerFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_engine(path, &text)
}

/// Reads a controller file and checks that it declares every variable `kind` is fed and
/// read, with a suggestion and the line of the nearest name when one is misspelt.
pub fn load_controller(kind: ControllerKind, path: &Path) -> Result<Engine, ControllerFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| ControllerFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let engine = parse_engine(path, &text)?;
    check_contract(kind, &engine, &text).map_err(|(line, problem)| {
        ControllerFileError::Interface {
            path: path.to_path_buf(),
            line,
            problem,
        }
    })?;
    Ok(engine)
}

/// `Err((line, problem))` when `engine` lacks a variable of `kind`'s contract or has inputs
/// the navigators would not feed. `text` is the file, searched for declaration lines.
pub(crate) fn check_contract(
    kind: ControllerKind,
    engine: &Engine,
    text: &str,
) -> Result<(), (Option<usize>, String)> {
    let (inputs, outputs) = contract(kind);
    let declared_inputs: Vec<&str> = engine.inputs().iter().map(|v| v.name()).collect();
    let declared_outputs: Vec<&str> = engine.outputs().iter().map(|v| v.name()).collect();
    let wanted = |list: &[VariableContract]| {
        list.iter()
            .map(|v| format!("{} ({})", v.name, v.unit))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (role, needed, declared) in [
        ("input", inputs, &declared_inputs),
        ("output", outputs, &declared_outputs),
    ] {
        for contract_var in needed {
            if declared.contains(&contract_var.name) {
                continue;
            }
            let unused: Vec<&str> = declared
                .iter()
                .copied()
                .filter(|d| !needed.iter().any(|n| n.name == *d))
                .collect();
            let nearest = nearest_name(contract_var.name, &unused);
            let hint = match nearest {
                Some(name) => format!(" ('{name}' is declared; is it misspelt?)"),
                None => String::new(),
            };
            return Err((
                nearest.and_then(|name| declaration_line(text, name)),
                format!(
                    "the {} controller needs an {role} variable named '{}'{hint}; its {role}s \
                     are {}",
                    kind.name(),
                    contract_var.name,
                    wanted(needed)
                ),
            ));
        }
    }
    if let Some(extra) = declared_inputs
        .iter()
        .find(|d| !inputs.iter().any(|v| v.name == **d))
    {
        return Err((
            declaration_line(text, extra),
            format!(
                "the {} controller is fed exactly {}; input '{extra}' would never get a value",
                kind.name(),
                wanted(inputs)
            ),
        ));
    }
    Ok(())
}

/// The declared name closest to `wanted` by edit distance, if it is close enough to be a typo
/// (at most a third of the name's letters differ) .
fn nearest_name<'a>(wanted: &str, declared: &[&'a str]) -> Option<&'a str> {
    declared
        .iter()
        .map(|d| (edit_distance(wanted, d), *d))
        .filter(|(distance, _)| *distance <= wanted.len().div_ceil(3).max(2))
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, d)| d)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = if ca == *cb {
                diagonal
            } else {
                1 + diagonal.min(above).min(row[j])
            };
            diagonal = above;
        }
    }
    row[b.len()]
}

/// The 1-based line that declares variable `name`: `InputVariable: name` / `OutputVariable:
/// name` in FLL, `Name='name'` in `.fis`.
fn declaration_line(text: &str, name: &str) -> Option<usize> {
    text.lines()
        .position(|line| {
            let line = line.trim();
            let fll = ["InputVariable:", "OutputVariable:"].iter().any(|key| {
                line.strip_prefix(key)
                    .is_some_and(|rest| rest.trim() == name)
            });
            let fis = line
                .strip_prefix("Name")
                .map(|rest| rest.trim_start().trim_start_matches('=').trim())
                .is_some_and(|value| value.trim_matches('\'') == name);
            fll || fis
        })
        .map(|i| i + 1)
}

/// One file per controller, each optional: where a run's controllers come from. Resolved
/// against each other with [`ControllerFiles::or`]: the command line's files first, then
/// the scenario's, then the built-in ones.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct ControllerFiles {
    pub behaviour: Option<PathBuf>,
    pub motion: Option<PathBuf>,
    pub virtual_targets: Option<PathBuf>,
}

impl ControllerFiles {
    /// The file of one controller.
    pub fn get(&self, kind: ControllerKind) -> Option<&Path> {
        match kind {
            ControllerKind::Behaviour => self.behaviour.as_deref(),
            ControllerKind::Motion => self.motion.as_deref(),
            ControllerKind::VirtualTargets => self.virtual_targets.as_deref(),
        }
    }

    /// The file entry of one controller, to set or clear.
    pub fn get_mut(&mut self, kind: ControllerKind) -> &mut Option<PathBuf> {
        match kind {
            ControllerKind::Behaviour => &mut self.behaviour,
            ControllerKind::Motion => &mut self.motion,
            ControllerKind::VirtualTargets => &mut self.virtual_targets,
        }
    }

    /// Whether no controller is replaced.
    pub fn is_empty(&self) -> bool {
        ControllerKind::ALL.iter().all(|k| self.get(*k).is_none())
    }

    /// Each controller's file from `self`, else from `fallback`.
    pub fn or(&self, fallback: &ControllerFiles) -> ControllerFiles {
        let pick = |kind| self.get(kind).or(fallback.get(kind)).map(Path::to_path_buf);
        ControllerFiles {
            behaviour: pick(ControllerKind::Behaviour),
            motion: pick(ControllerKind::Motion),
            virtual_targets: pick(ControllerKind::VirtualTargets),
        }
    }
}

impl Controllers {
    /// The controllers a run uses: each from `preferred` (the command line's files), else from
    /// `fallback` (the scenario's), else the built-in one.
    pub fn resolve(
        preferred: &ControllerFiles,
        fallback: &ControllerFiles,
    ) -> Result<Controllers, ControllerFileError> {
        Controllers::defaults()?.with_files(&preferred.or(fallback))
    }

    /// These controllers with each one that `files` names read from its file and checked
    /// against its contract and the navigators that run it.
    pub fn with_files(&self, files: &ControllerFiles) -> Result<Controllers, ControllerFileError> {
        let mut controllers = self.clone();
        for kind in ControllerKind::ALL {
            if let Some(path) = files.get(kind) {
                let engine = load_controller(kind, path)?;
                controllers.set(kind, Arc::new(engine));
                controllers
                    .check_drivable(kind)
                    .map_err(|cause| ControllerFileError::Binding {
                        path: path.to_path_buf(),
                        cause,
                    })?;
            }
        }
        Ok(controllers)
    }

    /// Builds every navigator that runs `kind`, so a definition that binds but cannot drive
    /// is refused before a run starts.
    pub fn check_drivable(&self, kind: ControllerKind) -> Result<(), BindError> {
        for method in Method::EVERY {
            if kind.is_used_by(method) {
                build_navigator(method, self, 0)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controllers::MOTION_FLL;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("temp file");
        path
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "fuzzynav-controller-files-{tag}-{}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir
    }

    #[test]
    fn the_built_in_controllers_keep_their_contracts() {
        let defaults = Controllers::defaults().expect("defaults");
        for kind in ControllerKind::ALL {
            let engine = defaults.get(kind);
            assert_eq!(check_contract(kind, engine, kind.default_fll()), Ok(()));
            let (inputs, outputs) = contract(kind);
            for v in inputs {
                let declared = &engine.inputs()[engine.input_index(v.name).expect("declared")];
                assert_eq!(declared.range(), v.range, "{} {}", kind.name(), v.name);
            }
            assert!(
                outputs
                    .iter()
                    .all(|v| engine.output_index(v.name).is_some())
            );
        }
    }

    #[test]
    fn a_misspelt_input_names_the_file_the_line_and_the_right_name() {
        let dir = temp_dir("misspelt");
        // Renamed everywhere, rules included: the engine parses, the navigator cannot bind it.
        let text = MOTION_FLL.replace("phi_it_deg", "phi_it_dg");
        let path = write(&dir, "motion.fll", &text);
        let err = load_controller(ControllerKind::Motion, &path).expect_err("misspelt");
        let line = text
            .lines()
            .position(|l| l.trim() == "InputVariable: phi_it_dg")
            .expect("declared")
            + 1;
        let message = err.to_string();
        assert!(
            message.starts_with(&format!("{}:{line}: ", path.display())),
            "{message}"
        );
        assert!(message.contains("'phi_it_deg'") && message.contains("'phi_it_dg'"));
        // The same engine as a behaviour controller: nothing is close, so no line.
        let err = load_controller(ControllerKind::Behaviour, &path).expect_err("wrong kind");
        assert!(
            err.to_string()
                .contains("needs an input variable named 'n_left'")
        );
    }

    #[test]
    fn fis_files_load_by_extension_or_content_and_syntax_errors_keep_the_line() {
        let dir = temp_dir("fis");
        let engine = Engine::from_fll(MOTION_FLL).expect("motion");
        let fis = engine.to_fis().expect("exports");
        let by_name = write(&dir, "m.fis", &fis);
        let by_content = write(&dir, "m.txt", &fis);
        for path in [&by_name, &by_content] {
            let loaded = load_controller(ControllerKind::Motion, path).expect("loads");
            assert_eq!(loaded.inputs().len(), 4);
        }
        let broken = write(
            &dir,
            "broken.fll",
            "Engine: x\nInputVariable: a\n  range: 1 x\n",
        );
        match read_engine(&broken) {
            Err(ControllerFileError::Syntax { line, .. }) => assert_eq!(line, 3),
            other => panic!("expected a syntax error, got {other:?}"),
        }
        let missing = dir.join("nothing-here.fll");
        assert!(matches!(
            read_engine(&missing),
            Err(ControllerFileError::Read { .. })
        ));
    }

    #[test]
    fn files_resolve_command_line_first_then_scenario() {
        let cli = ControllerFiles {
            motion: Some("cli.fll".into()),
            ..ControllerFiles::default()
        };
        let scenario = ControllerFiles {
            motion: Some("scene.fll".into()),
            behaviour: Some("scene_b.fll".into()),
            ..ControllerFiles::default()
        };
        let both = cli.or(&scenario);
        assert_eq!(both.motion.as_deref(), Some(Path::new("cli.fll")));
        assert_eq!(both.behaviour.as_deref(), Some(Path::new("scene_b.fll")));
        assert!(both.virtual_targets.is_none());
        assert!(ControllerFiles::default().is_empty() && !both.is_empty());
    }

    #[test]
    fn edit_distance_counts_single_letter_edits() {
        assert_eq!(edit_distance("phi_it_deg", "phi_it_dg"), 1);
        assert_eq!(edit_distance("abc", "abc"), 0);
        assert_eq!(edit_distance("", "ab"), 2);
        assert_eq!(nearest_name("d_front", &["d_frnt", "rho"]), Some("d_frnt"));
        assert_eq!(nearest_name("d_front", &["omega"]), None);
    }
}
