//! RON scenario files: what a run starts from (arena, obstacles, start, target, robot, sonar,
//! method, timing), read with errors that point at the file, line, column and field, checked
//! before the simulation sees them, and written back atomically by the editor.
//!
//! The format is documented in `docs/scenario-format.md`. Inside the code everything is SI;
//! the file uses degrees only where the field name says so (`heading_deg`, `angle_deg`,
//! `mounting_angles_deg`, `half_aperture_deg`).

mod bundled;
mod error;
mod locate;
pub mod map;
pub mod outline;
mod spec;
mod validate;

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use fuzzynav_nav::Method;
use fuzzynav_sim::{Obstacle, SimulationConfig};

pub use bundled::{BUNDLED, BundledScenario, ScenarioSource};
pub use error::{Diagnostic, IoFailure, ScenarioError};
pub use locate::{FieldPath, LineCol, PathSeg};
pub use spec::{
    ArenaSpec, ControllersSpec, Coord, ObstacleSpec, PointSpec, RobotSpec, SonarSpec, StartSpec,
};
pub use validate::{Issue, MAX_DT_S, MAX_POLYGON_VERTICES, MAX_TIME_S, signed_distance};

/// Default `max_time_s` (s): long enough for the paper's trap scenarios.
pub(crate) const DEFAULT_MAX_TIME_S: f64 = 300.0;
/// Default `dt_s` (s): the paper's 10 ms control period.
pub const DEFAULT_DT_S: f64 = 0.01;
/// Default `arrival_radius` (m).
pub const DEFAULT_ARRIVAL_RADIUS: f64 = 0.15;

fn default_max_time_s() -> f64 {
    DEFAULT_MAX_TIME_S
}
fn default_dt_s() -> f64 {
    DEFAULT_DT_S
}
fn default_arrival_radius() -> f64 {
    DEFAULT_ARRIVAL_RADIUS
}

/// One scenario file. Field order here is the order written back by [`Scenario::to_ron_string`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short title shown in the window and reports; must not be empty.
    pub name: String,
    /// Free text (what the scenario shows); default empty, and then not written back.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The arena rectangle and its wall thickness.
    pub arena: ArenaSpec,
    /// Start pose of the robot.
    pub start: StartSpec,
    /// The final target T.
    pub target: PointSpec,
    /// The real obstacles (may be empty).
    pub obstacles: Vec<ObstacleSpec>,
    /// Robot constants; default [`RobotSpec::default`].
    #[serde(default)]
    pub robot: RobotSpec,
    /// Sonar ring; default [`SonarSpec::default`].
    #[serde(default)]
    pub sonar: SonarSpec,
    /// Navigation method; default `proposed`.
    #[serde(default)]
    pub method: Method,
    /// Controller files in place of the built-in ones, relative to the scenario file;
    /// default none, and then not written back.
    #[serde(default, skip_serializing_if = "ControllersSpec::is_empty")]
    pub controllers: ControllersSpec,
    /// Seed of the simulation's RNG; default 0.
    #[serde(default)]
    pub seed: u64,
    /// Simulated time limit (s), at most [`MAX_TIME_S`]; default [`DEFAULT_MAX_TIME_S`].
    #[serde(default = "default_max_time_s")]
    pub max_time_s: f64,
    /// Fixed step τ (s), in (0, 0.1]; default [`DEFAULT_DT_S`].
    #[serde(default = "default_dt_s")]
    pub dt_s: f64,
    /// Arrival when P is closer than this to T (m); default [`DEFAULT_ARRIVAL_RADIUS`].
    #[serde(default = "default_arrival_radius")]
    pub arrival_radius: f64,
    /// Ends the run as a loop after this long without progress (s); absent = no loop
    /// detection. Written as a plain number (`loop_timeout_s: 60.0`), never `Some(..)`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "spec::plain_option"
    )]
    pub loop_timeout_s: Option<f64>,
}

impl Scenario {
    /// Reads, parses and validates a scenario file; errors name the file as given.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let origin = path.display().to_string();
        let text = fs::read_to_string(path).map_err(|cause| {
            ScenarioError::Io(IoFailure {
                origin: origin.clone(),
                action: "cannot read",
                cause,
            })
        })?;
        Scenario::from_ron_str(&text, &origin)
    }

    /// Parses and validates RON text; `origin` (usually the file name) prefixes every message.
    /// Validation errors carry the line and column of the offending value.
    pub fn from_ron_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let text = strip_bom(text);
        let scenario = Scenario::parse_unchecked(text, origin)?;
        if let Some(issue) = scenario.issues().into_iter().next() {
            let position = locate::Outline::new(text).position_of(&issue.path);
            return Err(ScenarioError::Invalid(Diagnostic {
                origin: origin.to_owned(),
                position,
                field: issue.path.to_string(),
                message: issue.message,
            }));
        }
        Ok(scenario)
    }

    /// Parses RON text without validating it, for tools that want to show every
    /// [`Scenario::issues`] at once (the editor); anything else should use
    /// [`Scenario::from_ron_str`].
    pub fn parse_unchecked(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let text = strip_bom(text);
        ron::Options::default()
            .from_str::<Scenario>(text)
            .map_err(|e| error::from_ron(&e, text, origin))
    }

    /// Checks every rule of the format; returns the first broken one. Without source text
    /// the error has no origin or position, only the field path and message.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        match self.issues().into_iter().next() {
            None => Ok(()),
            Some(issue) => Err(ScenarioError::Invalid(Diagnostic {
                origin: String::new(),
                position: None,
                field: issue.path.to_string(),
                message: issue.message,
            })),
        }
    }

    /// Every broken rule, so an editor can mark all of them at once; empty when valid.
    pub fn issues(&self) -> Vec<Issue> {
        validate::issues(self)
    }

    /// Pretty RON in the documented field order, one obstacle per line, with a header
    /// comment. Optional fields at their "absent" value (empty description, no loop timeout,
    /// unnamed obstacles) are left out; everything else is written explicitly.
    pub fn to_ron_string(&self) -> String {
        match self.try_to_ron_string() {
            Ok(s) => s,
            // Serialising these plain data types cannot fail; keep the API infallible anyway.
            Err(e) => format!("// fuzzynav: could not serialise the scenario: {e}\n"),
        }
    }

    fn try_to_ron_string(&self) -> Result<String, ron::Error> {
        let config = ron::ser::PrettyConfig::new()
            .struct_names(false)
            .depth_limit(2)
            .escape_strings(false)
            .indentor("    ")
            .new_line("\n");
        let body = ron::ser::to_string_pretty(self, config)?;
        Ok(format!(
            "// fuzzynav scenario; format: docs/scenario-format.md\nScenario{body}\n"
        ))
    }

    /// Validates, then writes the file atomically: a temporary file in the same directory is
    /// written and fsynced, then renamed over `path`, so a crash leaves either the old or the
    /// new file, never a torn one. An invalid scenario is refused (the file is not touched)
    /// so that whatever the tool saves loads again.
    pub fn save(&self, path: &Path) -> Result<(), ScenarioError> {
        let origin = path.display().to_string();
        self.validate().map_err(|e| match e {
            ScenarioError::Invalid(mut d) => {
                d.origin = origin.clone();
                ScenarioError::Invalid(d)
            }
            other => other,
        })?;
        let text = self.try_to_ron_string().map_err(|e| {
            ScenarioError::Io(IoFailure {
                origin: origin.clone(),
                action: "cannot serialise",
                cause: std::io::Error::other(e.to_string()),
            })
        })?;
        fuzzynav_files::write_atomically(path, text.as_bytes()).map_err(
            |fuzzynav_files::WriteError { action, source }| {
                ScenarioError::Io(IoFailure {
                    origin,
                    action,
                    cause: source,
                })
            },
        )
    }

    /// The run's configuration in SI units (degrees → radians), with the trace recorded.
    pub fn simulation_config(&self) -> SimulationConfig {
        SimulationConfig {
            arena: self.arena.to_arena(),
            obstacles: self.obstacles_for_sim(),
            robot: self.robot.to_params(),
            sonar: self.sonar.to_params(),
            start: self.start.to_pose(),
            target: self.target.to_dvec2(),
            dt: self.dt_s,
            max_time: self.max_time_s,
            arrival_radius: self.arrival_radius,
            seed: self.seed,
            loop_timeout: self.loop_timeout_s,
            record_trace: true,
        }
    }

    /// Obstacle `i` as the sim sees it; `None` past the end.
    pub fn obstacle(&self, i: usize) -> Option<Obstacle> {
        self.obstacles.get(i).map(ObstacleSpec::to_obstacle)
    }

    /// All obstacles as the sim sees them, in file order (indices match `obstacles[i]`).
    pub fn obstacles_for_sim(&self) -> Vec<Obstacle> {
        self.obstacles
            .iter()
            .map(ObstacleSpec::to_obstacle)
            .collect()
    }
}

/// Editors on some systems start UTF-8 files with a byte-order mark, which ron rejects; it is
/// not a column for the user either, so positions stay right.
fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const EXAMPLE: &str = r#"Scenario(
    name: "simple field",
    description: "The paper's Fig. 7a: five obstacles, no trap.",
    arena: (min: (0.0, 0.0), max: (12.0, 8.0), wall_thickness: 0.1),
    start: (x: 1.0, y: 4.0, heading_deg: 0.0),
    target: (x: 10.5, y: 4.0),
    obstacles: [
        Rectangle(min: (3.0, 3.3), max: (3.8, 4.5)),
        Rectangle(name: "OBS1", min: (3.5, 5.0), max: (8.0, 5.3), angle_deg: 10.0),
        Circle(center: (6.0, 2.0), radius: 0.3),
        Polygon(vertices: [(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]),
        Wall(from: (0.2, 0.5), to: (3.0, 0.5), thickness: 0.1),
    ],
    robot: (wheel_radius: 0.05, half_track: 0.15, body_radius: 0.2, max_wheel_speed_rad_s: 10.0),
    sonar: (mounting_angles_deg: [90, 60, 30, 0, -30, -60, -90], half_aperture_deg: 15.0, max_range: 3.0, detection_threshold: 1.2, noise_std: 0.0),
    method: proposed,
    seed: 7,
    max_time_s: 120.0,
)
"#;

    #[test]
    fn example_parses_with_defaults() {
        let s = Scenario::from_ron_str(EXAMPLE, "example.ron").unwrap();
        assert_eq!(s.obstacles.len(), 5);
        assert_eq!(s.obstacles[1].name(), "OBS1");
        assert_eq!(s.seed, 7);
        assert_eq!(s.dt_s, DEFAULT_DT_S);
        assert_eq!(s.arrival_radius, DEFAULT_ARRIVAL_RADIUS);
        assert_eq!(s.loop_timeout_s, None);
        assert_eq!(s.method, Method::Proposed);
        let cfg = s.simulation_config();
        assert_eq!(cfg.obstacles.len(), 5);
        assert!((cfg.sonar.mounting_angles[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(cfg.max_time, 120.0);
    }

    #[test]
    fn minimal_file_gets_every_default() {
        let text = "Scenario(name: \"m\", arena: (min: (0, 0), max: (5, 5)), start: (x: 1, y: 1), target: (x: 4, y: 4), obstacles: [])";
        let s = Scenario::from_ron_str(text, "m.ron").unwrap();
        assert_eq!(s.arena.wall_thickness, 0.1);
        assert_eq!(s.start.heading_deg, 0.0);
        assert_eq!(s.robot, RobotSpec::default());
        assert_eq!(s.sonar, SonarSpec::default());
        assert_eq!(s.seed, 0);
        assert_eq!(s.max_time_s, DEFAULT_MAX_TIME_S);
    }

    #[test]
    fn round_trip_is_equal() {
        let mut s = Scenario::from_ron_str(EXAMPLE, "example.ron").unwrap();
        s.loop_timeout_s = Some(45.5);
        s.method = Method::Baseline;
        s.seed = u64::MAX;
        let text = s.to_ron_string();
        let back = Scenario::from_ron_str(&text, "written.ron").unwrap();
        assert_eq!(back, s, "{text}");
        assert!(text.contains("loop_timeout_s: 45.5"), "{text}");
        assert!(!text.contains("Some("), "{text}");
    }

    #[test]
    fn loop_timeout_accepts_plain_some_and_none() {
        for (value, want) in [
            ("30", Some(30.0)),
            ("30.5", Some(30.5)),
            ("Some(2.0)", Some(2.0)),
            ("None", None),
        ] {
            let text = EXAMPLE.replace("seed: 7,", &format!("seed: 7, loop_timeout_s: {value},"));
            let s = Scenario::from_ron_str(&text, "x.ron").unwrap();
            assert_eq!(s.loop_timeout_s, want, "{value}");
        }
    }

    #[test]
    fn accepts_a_byte_order_mark_and_implicit_some() {
        let text = format!("\u{feff}{EXAMPLE}");
        assert!(Scenario::from_ron_str(&text, "bom.ron").is_ok());
        let text = format!(
            "#![enable(implicit_some)]\n{}",
            EXAMPLE.replace("seed: 7,", "seed: 7, loop_timeout_s: 5.0,")
        );
        let s = Scenario::from_ron_str(&text, "some.ron").unwrap();
        assert_eq!(s.loop_timeout_s, Some(5.0));
    }

    #[test]
    fn empty_and_trailing_text_are_located_errors() {
        let err = Scenario::from_ron_str("", "empty.ron").unwrap_err();
        assert!(err.to_string().starts_with("empty.ron:1:1: "), "{err}");
        let err = Scenario::from_ron_str(&format!("{EXAMPLE} x"), "t.ron").unwrap_err();
        assert!(err.message().contains("after the end"), "{err}");
    }

    #[test]
    fn save_is_atomic_and_refuses_invalid() {
        let dir =
            std::env::temp_dir().join(format!("fuzzynav-scenario-save-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.ron");
        let s = Scenario::from_ron_str(EXAMPLE, "example.ron").unwrap();
        s.save(&path).unwrap();
        assert_eq!(Scenario::load(&path).unwrap(), s);
        let mut bad = s.clone();
        bad.dt_s = 0.0;
        let err = bad.save(&path).unwrap_err();
        assert!(err.to_string().contains("dt_s"), "{err}");
        // The good file is still there and no temp file is left behind.
        assert_eq!(Scenario::load(&path).unwrap(), s);
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
