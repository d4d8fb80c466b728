//! The proposed method reaches the target, without collision and within the time limit, in the
//! paper's four environments and in every named trap under `scenarios/`.

use std::path::Path;

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;

fn run(name: &str, method: Method) -> fuzzynav::experiment::RunSummary {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    run_scenario(&scenario, method, None, &controllers)
        .expect("controllers bind")
        .0
}

fn assert_reaches(name: &str) {
    let summary = run(name, Method::Proposed);
    assert!(
        summary.reached(),
        "{name}: proposed ended {} ({:?}) after {:.1} s, Lt {:.2} m",
        summary.outcome,
        summary.reason,
        summary.course_duration_s,
        summary.course_length_m
    );
    assert!(summary.min_clearance_m > 0.0, "{name}: touched an obstacle");
}

#[test]
fn proposed_reaches_target_in_simple_field() {
    assert_reaches("simple_field.ron");
}

#[test]
fn proposed_reaches_target_in_deep_u_trap() {
    assert_reaches("deep_u_trap.ron");
}

#[test]
fn proposed_reaches_target_in_complex_field() {
    assert_reaches("complex_field.ron");
}

#[test]
fn proposed_reaches_target_in_complex_field_deep_trap() {
    assert_reaches("complex_field_deep_trap.ron");
}

#[test]
fn proposed_reaches_target_in_u_trap() {
    assert_reaches("u_trap.ron");
}

#[test]
fn proposed_reaches_target_in_box_canyon() {
    assert_reaches("box_canyon.ron");
}

#[test]
fn proposed_reaches_target_in_corridor_dead_end() {
    assert_reaches("corridor_dead_end.ron");
}

#[test]
fn proposed_reaches_target_in_double_u() {
    assert_reaches("double_u.ron");
}

#[test]
fn proposed_reaches_target_in_spiral_hook() {
    assert_reaches("spiral_hook.ron");
}

#[test]
fn proposed_reaches_target_in_narrow_passage() {
    assert_reaches("narrow_passage.ron");
}

#[test]
fn proposed_reaches_target_in_circle_pocket() {
    assert_reaches("circle_pocket.ron");
}

#[test]
fn every_bundled_scenario_has_a_reach_test() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let this_file = include_str!("method_reaches_target.rs");
    for entry in std::fs::read_dir(dir).expect("scenarios/ exists") {
        let name = entry
            .expect("readable entry")
            .file_name()
            .to_string_lossy()
            .to_string();
        if name.ends_with(".ron") {
            assert!(
                this_file.contains(&format!("assert_reaches(\"{name}\")")),
                "no reach test for {name}"
            );
        }
    }
}
