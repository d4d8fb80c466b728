//! The scenarios shipped in `scenarios/`, built into the binary, so `fuzzynav run deep_u_trap`
//! and `fuzzynav compare` work from any folder and an installed binary needs no checkout.
//! A path that exists on disk always wins over a built-in name.

use std::path::{Path, PathBuf};

use super::{IoFailure, Scenario, ScenarioError};

/// One built-in scenario: its name (the file stem) and the file's text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BundledScenario {
    /// The name to give on the command line (`deep_u_trap`).
    pub name: &'static str,
    /// The RON text, as in `scenarios/NAME.ron`.
    pub text: &'static str,
}

macro_rules! bundled {
    ($($name:literal),* $(,)?) => {
        [$(BundledScenario {
            name: $name,
            text: include_str!(concat!("../../../scenarios/", $name, ".ron")),
        }),*]
    };
}

/// Every file of `scenarios/`, sorted by name (a test checks the folder holds no other).
pub const BUNDLED: [BundledScenario; 11] = bundled![
    "box_canyon",
    "circle_pocket",
    "complex_field",
    "complex_field_deep_trap",
    "corridor_dead_end",
    "deep_u_trap",
    "double_u",
    "narrow_passage",
    "simple_field",
    "spiral_hook",
    "u_trap",
];

impl BundledScenario {
    /// The built-in scenario `name` stands for: the bare name, `NAME.ron`, or a path into a
    /// `scenarios/` folder (`scenarios/deep_u_trap.ron`, as older instructions give it).
    pub fn find(name: &Path) -> Option<BundledScenario> {
        let stem = match name.extension() {
            None => name.file_name()?,
            Some(ext) if ext == "ron" => name.file_stem()?,
            Some(_) => return None,
        };
        let parent = name.parent().filter(|p| !p.as_os_str().is_empty());
        if parent.is_some_and(|p| p.file_name().is_none_or(|dir| dir != "scenarios")) {
            return None;
        }
        BUNDLED.into_iter().find(|b| stem == b.name)
    }

    /// The parsed, validated scenario.
    pub fn scenario(self) -> Result<Scenario, ScenarioError> {
        Scenario::from_ron_str(self.text, &format!("{} (built in)", self.name))
    }

    /// The first line of the scenario's description, for `fuzzynav scenarios`.
    pub fn summary(self) -> String {
        self.scenario()
            .map(|s| {
                let line = s.description.lines().next().unwrap_or("").trim().to_owned();
                if line.is_empty() { s.name } else { line }
            })
            .unwrap_or_else(|e| e.to_string())
    }
}

/// Where a scenario came from: a file (whose folder relative controller paths start from), or
/// the binary itself (its relative paths, if it had any, would start from the working folder).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ScenarioSource {
    /// A file on disk, as given.
    File(PathBuf),
    /// A built-in scenario, by name.
    Bundled(&'static str),
}

impl ScenarioSource {
    /// The file, if the scenario has one (the window saves back to it).
    pub fn path(&self) -> Option<&Path> {
        match self {
            ScenarioSource::File(path) => Some(path),
            ScenarioSource::Bundled(_) => None,
        }
    }
}

impl std::fmt::Display for ScenarioSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScenarioSource::File(path) => write!(f, "{}", path.display()),
            ScenarioSource::Bundled(name) => write!(f, "{name} (built in)"),
        }
    }
}

impl Scenario {
    /// Loads `arg` as a file when one exists there, else as the built-in scenario it names;
    /// errors name the file, line and field as [`Scenario::load`]'s do.
    pub fn open(arg: &Path) -> Result<(Scenario, ScenarioSource), ScenarioError> {
        if !arg.exists()
            && let Some(bundled) = BundledScenario::find(arg)
        {
            return Ok((bundled.scenario()?, ScenarioSource::Bundled(bundled.name)));
        }
        match Scenario::load(arg) {
            Err(ScenarioError::Io(IoFailure { origin, cause, .. }))
                if cause.kind() == std::io::ErrorKind::NotFound =>
            {
                Err(ScenarioError::Io(IoFailure {
                    origin,
                    action: "no such file, nor a built-in scenario of that name \
                             (`fuzzynav scenarios` lists them)",
                    cause,
                }))
            }
            other => other.map(|s| (s, ScenarioSource::File(arg.to_path_buf()))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_of_the_folder_is_built_in_and_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
            .expect("scenarios/")
            .filter_map(|e| {
                let path = e.ok()?.path();
                (path.extension()? == "ron")
                    .then(|| path.file_stem()?.to_str().map(String::from))?
            })
            .collect();
        on_disk.sort();
        let built_in: Vec<&str> = BUNDLED.iter().map(|b| b.name).collect();
        assert_eq!(on_disk, built_in, "add new files of scenarios/ to BUNDLED");
        for b in BUNDLED {
            let text = std::fs::read_to_string(dir.join(format!("{}.ron", b.name))).expect("file");
            assert_eq!(text, b.text);
            b.scenario().expect("a built-in scenario is valid");
        }
    }

    #[test]
    fn names_find_built_in_scenarios_and_paths_elsewhere_do_not() {
        for given in [
            "deep_u_trap",
            "deep_u_trap.ron",
            "scenarios/deep_u_trap.ron",
        ] {
            assert_eq!(
                BundledScenario::find(Path::new(given)).map(|b| b.name),
                Some("deep_u_trap"),
                "{given}"
            );
        }
        for given in [
            "elsewhere/deep_u_trap.ron",
            "deep_u_trap.yaml",
            "no_such_scene",
        ] {
            assert_eq!(BundledScenario::find(Path::new(given)), None, "{given}");
        }
    }

    #[test]
    fn a_missing_file_says_where_the_names_are_listed() {
        let err = Scenario::open(Path::new("no/such/scene.ron")).expect_err("missing");
        let message = err.to_string();
        assert!(
            message.starts_with("no/such/scene.ron: no such file")
                && message.contains("fuzzynav scenarios"),
            "{message}"
        );
    }
}
