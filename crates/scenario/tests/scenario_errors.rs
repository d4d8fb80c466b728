//! Every malformed fixture under `tests/scenarios_malformed/` fails with the specific error the
//! window would show (field path, line:column, message), and no input makes the loader panic.

use std::path::{Path, PathBuf};

use fuzzynav_scenario::{LineCol, Scenario, ScenarioError};
use proptest::prelude::*;

/// Syntax: ron rejected the text; Invalid: it parsed, a rule failed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Syntax,
    Invalid,
}

struct Expect {
    file: &'static str,
    kind: Kind,
    field: &'static str,
    line: usize,
    column: usize,
    message: &'static str,
}

const fn e(
    file: &'static str,
    kind: Kind,
    field: &'static str,
    line: usize,
    column: usize,
    message: &'static str,
) -> Expect {
    Expect {
        file,
        kind,
        field,
        line,
        column,
        message,
    }
}

use Kind::{Invalid, Syntax};

/// One row per fixture; `cases_cover_every_fixture` keeps this table and the folder in step.
#[rustfmt::skip]
const CASES: &[Expect] = &[
    e("syntax_error.ron", Syntax, "start.heading_deg", 5, 28, "expected `,` or a closing bracket"),
    e("unclosed_bracket.ron", Syntax, "obstacles.sonar", 13, 5, "is a `]` or `)` missing before it?"),
    e("unknown_field.ron", Syntax, "obstacles[2].radiuss", 10, 36, "unknown field `radiuss` in Circle; expected one of `name`, `center`, `radius`"),
    e("unknown_top_level_field.ron", Syntax, "speed", 16, 5, "unknown field `speed` in Scenario"),
    e("missing_required_field.ron", Syntax, "target", 16, 1, "missing required field `target`"),
    e("missing_obstacle_field.ron", Syntax, "obstacles[2].radius", 10, 34, "missing required field `radius` in Circle"),
    e("wrong_type.ron", Syntax, "seed", 15, 10, "wrong type: expected an integer"),
    e("unknown_obstacle_kind.ron", Syntax, "obstacles[2]", 10, 9, "unknown obstacle kind `Disc`; expected one of `Rectangle`, `Circle`, `Polygon`, `Wall`"),
    e("unknown_method.ron", Syntax, "method", 15, 13, "unknown method `fancy`; expected one of `proposed`, `baseline`"),
    e("nan.ron", Invalid, "obstacles[2].radius", 10, 44, "must be a finite number, got NaN"),
    e("inf.ron", Invalid, "start.x", 5, 16, "must be a finite number, got inf"),
    e("negative_radius.ron", Invalid, "obstacles[2].radius", 10, 44, "must be positive, got -0.5"),
    e("zero_size_rectangle.ron", Invalid, "obstacles[0].max", 8, 41, "zero or negative size 0 x 1.2 m"),
    e("negative_wall_thickness.ron", Invalid, "obstacles[4].thickness", 12, 59, "must be positive, got -0.1"),
    e("inverted_arena.ron", Invalid, "arena.max", 4, 35, "must lie above and to the right of arena.min"),
    e("polygon_two_vertices.ron", Invalid, "obstacles[3].vertices", 11, 27, "needs at least 3 vertices, got 2"),
    e("self_intersecting_polygon.ron", Invalid, "obstacles[3].vertices", 11, 27, "is self-intersecting: edge 0 (vertex 0 to 1) meets edge 2 (vertex 2 to 3)"),
    e("zero_area_polygon.ron", Invalid, "obstacles[3].vertices", 11, 27, "has zero area (all vertices on one line)"),
    e("repeated_vertex.ron", Invalid, "obstacles[3].vertices[2]", 11, 52, "repeats the previous vertex (2, 1)"),
    e("start_inside_obstacle.ron", Invalid, "start", 5, 12, "the robot's disc (radius 0.2 m) at (2.9, 4) overlaps obstacles[0] (Rectangle)"),
    e("target_inside_obstacle.ron", Invalid, "target", 6, 13, "(6.1, 2) lies inside obstacles[2] (Circle)"),
    e("target_outside_arena.ron", Invalid, "target", 6, 13, "(13, 4) is outside the arena's free interior [0.1, 11.9] x [0.1, 7.9]"),
    e("wrong_sonar_count.ron", Invalid, "sonar.mounting_angles_deg", 14, 34, "must list exactly 7 angles"),
    e("dt_zero.ron", Invalid, "dt_s", 16, 11, "must be in (0, 0.1] s, got 0"),
    e("dt_too_large.ron", Invalid, "dt_s", 16, 11, "must be in (0, 0.1] s, got 0.5"),
    e("threshold_above_range.ron", Invalid, "sonar.detection_threshold", 14, 12, "must not exceed sonar.max_range (1 m), got 1.1"),
    e("empty_name.ron", Invalid, "name", 3, 11, "must not be empty"),
];

fn malformed_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/scenarios_malformed")
}

fn ron_files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_malformed_file_fails_with_its_specific_error() {
    let mut failures = Vec::new();
    for case in CASES {
        let path = malformed_dir().join(case.file);
        let err = match Scenario::load(&path) {
            Ok(_) => {
                failures.push(format!("{}: loaded without error", case.file));
                continue;
            }
            Err(err) => err,
        };
        let kind = match err {
            ScenarioError::Syntax(_) => Some(Syntax),
            ScenarioError::Invalid(_) => Some(Invalid),
            ScenarioError::Io { .. } => None,
        };
        let text = err.to_string();
        let ok = kind == Some(case.kind)
            && err.field_path() == Some(case.field)
            && err.position()
                == Some(LineCol {
                    line: case.line,
                    column: case.column,
                })
            && err.message().contains(case.message)
            && err.origin() == path.display().to_string()
            && text.starts_with(&format!(
                "{}:{}:{}: {}: ",
                path.display(),
                case.line,
                case.column,
                case.field
            ));
        if !ok {
            failures.push(format!(
                "{}: expected {:?} {}:{}:{} `{}`, got {kind:?} {text}",
                case.file, case.kind, case.field, case.line, case.column, case.message
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn cases_cover_every_fixture() {
    let files: Vec<String> = ron_files(&malformed_dir())
        .iter()
        .map(|p| {
            p.file_name()
                .expect("file name")
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert!(files.len() >= 12, "only {} fixtures", files.len());
    for f in &files {
        assert!(
            CASES.iter().any(|c| c.file == f),
            "{f} has no expectation in CASES"
        );
    }
    for c in CASES {
        assert!(
            files.iter().any(|f| f == c.file),
            "{} is missing from the folder",
            c.file
        );
    }
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let path = malformed_dir().join("does_not_exist.ron");
    let err = Scenario::load(&path).expect_err("no such file");
    assert!(matches!(err, ScenarioError::Io { .. }), "{err}");
    assert!(
        err.to_string().starts_with(&path.display().to_string()),
        "{err}"
    );
}

#[test]
fn validate_without_source_names_the_field_only() {
    let mut s = Scenario::from_ron_str(VALID, "valid.ron").expect("valid");
    if let fuzzynav_scenario::ObstacleSpec::Circle { radius, .. } = &mut s.obstacles[2] {
        *radius = -1.0;
    }
    let err = s.validate().expect_err("negative radius");
    assert_eq!(
        err.to_string(),
        "obstacles[2].radius: must be positive, got -1"
    );
    assert_eq!(err.position(), None);
    assert_eq!(s.issues().len(), 1);
}

/// The fixtures' common base: every malformed file is this with one change.
const VALID: &str = r#"// A valid scenario.
Scenario(
    name: "fixture",
    arena: (min: (0.0, 0.0), max: (12.0, 8.0), wall_thickness: 0.1),
    start: (x: 1.0, y: 4.0, heading_deg: 0.0),
    target: (x: 10.5, y: 4.0),
    obstacles: [
        Rectangle(min: (3.0, 3.3), max: (3.8, 4.5)),
        Rectangle(name: "OBS1", min: (3.5, 5.0), max: (8.0, 5.3), angle_deg: 10.0),
        Circle(center: (6.0, 2.0), radius: 0.3),
        Polygon(vertices: [(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]),
        Wall(from: (0.5, 7.0), to: (3.0, 7.0), thickness: 0.1),
    ],
    sonar: (mounting_angles_deg: [90, 60, 30, 0, -30, -60, -90]),
    seed: 7,
    dt_s: 0.01,
    loop_timeout_s: 30.0,
)
"#;

/// Whatever the loader returns for `text`, it returns (no panic), and what it accepts writes
/// back to the same scenario.
fn check_no_panic_and_round_trip(text: &str) {
    if let Ok(s) = Scenario::from_ron_str(text, "mutant.ron") {
        let written = s.to_ron_string();
        match Scenario::from_ron_str(&written, "rewritten.ron") {
            Ok(back) => assert_eq!(back, s, "\ninput:\n{text}\nwritten:\n{written}"),
            Err(e) => {
                panic!("accepted input did not re-read: {e}\ninput:\n{text}\nwritten:\n{written}")
            }
        }
    }
}

#[test]
fn every_truncation_is_an_error_not_a_panic() {
    Scenario::from_ron_str(VALID, "valid.ron").expect("the base is valid");
    for (i, _) in VALID.char_indices() {
        check_no_panic_and_round_trip(&VALID[..i]);
        check_no_panic_and_round_trip(&VALID[i..]);
    }
}

#[test]
fn every_fixture_with_each_line_removed_does_not_panic() {
    for path in ron_files(&malformed_dir()) {
        let text = std::fs::read_to_string(&path).expect("readable fixture");
        let lines: Vec<&str> = text.lines().collect();
        for skip in 0..lines.len() {
            let mutant: Vec<&str> = lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != skip)
                .map(|(_, l)| *l)
                .collect();
            check_no_panic_and_round_trip(&mutant.join("\n"));
        }
    }
}

/// Characters that matter to RON or to the rules, for targeted mutations.
const ALPHABET: &[char] = &[
    '(', ')', '[', ']', '{', '}', ',', ':', '"', '\'', '/', '*', '#', '!', '-', '+', '.', 'e', '0',
    '1', '9', ' ', '\n', 'r', 'b', 'x', '_', 'é', '\\',
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_edits_never_panic(edits in prop::collection::vec((0usize..10_000, 0usize..3, 0usize..ALPHABET.len()), 1..6)) {
        let mut chars: Vec<char> = VALID.chars().collect();
        for (pos, op, c) in edits {
            let at = pos % (chars.len() + 1);
            match op {
                0 => chars.insert(at, ALPHABET[c]),
                1 if at < chars.len() => { chars.remove(at); }
                _ if at < chars.len() => chars[at] = ALPHABET[c],
                _ => chars.push(ALPHABET[c]),
            }
        }
        let text: String = chars.into_iter().collect();
        check_no_panic_and_round_trip(&text);
    }

    #[test]
    fn numbers_anywhere_never_panic(value in prop::num::f64::ANY, field in 0usize..8) {
        let targets = ["1.0", "4.0", "10.5", "0.3", "0.1", "3.8", "0.01", "30.0"];
        let text = VALID.replacen(targets[field], &format!("{value:?}"), 1);
        check_no_panic_and_round_trip(&text);
    }
}
