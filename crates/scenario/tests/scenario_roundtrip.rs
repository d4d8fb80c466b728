//! Load → save → load gives an equal scenario, for every file under `scenarios/` (none yet is
//! fine) and for the example in `docs/scenario-format.md`, which must also stay valid.

use std::path::{Path, PathBuf};

use fuzzynav_scenario::Scenario;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Every `.ron` file under `dir`, recursively, sorted; empty when `dir` does not exist.
fn ron_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries {
            let path = entry.expect("readable directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "ron") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn assert_round_trip(original: &Scenario, dir: &Path, name: &str) {
    let copy = dir.join(name);
    original
        .save(&copy)
        .unwrap_or_else(|e| panic!("{name}: save failed: {e}"));
    let back = Scenario::load(&copy).unwrap_or_else(|e| panic!("{name}: reload failed: {e}"));
    assert_eq!(&back, original, "{name}: changed by save/load");
    // Saving what was loaded again is byte-for-byte stable.
    let first = std::fs::read_to_string(&copy).expect("written file");
    back.save(&copy).expect("second save");
    assert_eq!(
        std::fs::read_to_string(&copy).expect("written file"),
        first,
        "{name}: unstable text"
    );
}

#[test]
fn every_scenario_file_round_trips() {
    let dir = temp_dir("roundtrip");
    for path in ron_files(&root().join("scenarios")) {
        let s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = path
            .file_name()
            .expect("file name")
            .to_string_lossy()
            .into_owned();
        assert_round_trip(&s, &dir, &name);
    }
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

/// The first ```ron block of the format document.
fn docs_example() -> String {
    let doc = std::fs::read_to_string(root().join("docs/scenario-format.md")).expect("docs");
    let start = doc.find("```ron\n").expect("a ```ron block") + "```ron\n".len();
    let len = doc[start..].find("```").expect("closed block");
    doc[start..start + len].to_owned()
}

#[test]
fn docs_example_is_valid_and_round_trips() {
    let text = docs_example();
    let s =
        Scenario::from_ron_str(&text, "docs/scenario-format.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.obstacles.len(), 5);
    assert_eq!(s.loop_timeout_s, Some(60.0));
    let dir = temp_dir("docs-example");
    assert_round_trip(&s, &dir, "docs-example.ron");
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn simulation_config_is_in_si_units() {
    let s = Scenario::from_ron_str(&docs_example(), "docs").expect("valid");
    let cfg = s.simulation_config();
    assert!((cfg.start.heading - 90f64.to_radians()).abs() < 1e-12);
    assert!((cfg.sonar.half_aperture - 15f64.to_radians()).abs() < 1e-12);
    assert!((cfg.sonar.mounting_angles[6] + 90f64.to_radians()).abs() < 1e-12);
    assert_eq!(cfg.dt, s.dt_s);
    assert_eq!(cfg.seed, s.seed);
    assert_eq!(cfg.obstacles, s.obstacles_for_sim());
    assert_eq!(s.obstacle(1).and_then(|o| o.name), Some("OBS1".to_owned()));
    assert!(s.obstacle(99).is_none());
}

mod written_text_reads_back {
    use fuzzynav_scenario::{Coord, ObstacleSpec, Scenario};
    use proptest::prelude::*;

    fn base() -> Scenario {
        Scenario::from_ron_str(&super::docs_example(), "docs").expect("valid")
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// Any strings and any finite numbers survive writing and re-reading unchanged, valid or
        /// not (so the editor can rely on the text, whatever the user typed).
        #[test]
        fn arbitrary_values_round_trip(
            name in any::<String>(),
            description in any::<String>(),
            obstacle_name in any::<String>(),
            x in prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
            r in prop::num::f64::NORMAL,
            seed in any::<u64>(),
            loop_timeout in prop::option::of(prop::num::f64::NORMAL),
        ) {
            let mut s = base();
            s.name = name;
            s.description = description;
            s.seed = seed;
            s.loop_timeout_s = loop_timeout;
            s.start.x = x;
            s.obstacles.push(ObstacleSpec::Circle { name: obstacle_name, center: Coord(x, r), radius: r });
            let text = s.to_ron_string();
            let back = Scenario::parse_unchecked(&text, "written.ron");
            prop_assert!(back.is_ok(), "{:?}\n{}", back.err().map(|e| e.to_string()), text);
            prop_assert_eq!(back.ok(), Some(s), "{}", text);
        }
    }
}
