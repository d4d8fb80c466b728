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

/// A wall across a 40 m hall, open only at its far end: the way round leads 25 m past the
/// window of memory set around the start and the target, which has to grow as the robot
/// follows the wall (before it did, the robot drove without a route and timed out).
#[test]
fn proposed_follows_a_way_that_leaves_its_first_memory_window() {
    let text = r#"Scenario(
    name: "long wall",
    description: "the way round leads 25 m outside the memory's first window",
    arena: (min: (0.0, 0.0), max: (40.0, 10.0), wall_thickness: 0.1),
    start: (x: 3.0, y: 3.0, heading_deg: 90.0),
    target: (x: 3.0, y: 7.0),
    obstacles: [Rectangle(min: (0.0, 4.9), max: (37.0, 5.1), angle_deg: 0.0)],
    max_time_s: 400.0,
)"#;
    let scenario = Scenario::from_ron_str(text, "long_wall.ron").expect("parses");
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let summary = run_scenario(&scenario, Method::Proposed, None, &controllers)
        .expect("controllers bind")
        .0;
    assert!(
        summary.reached() && summary.min_clearance_m > 0.0,
        "ended {} ({:?}) after {:.1} s, Lt {:.2} m",
        summary.outcome,
        summary.reason,
        summary.course_duration_s,
        summary.course_length_m
    );
}

/// What the window's memory toggle and `render --memory` draw comes from the navigator's own
/// memory: while the default method goes round the deep U trap, its overlay holds the cells it
/// remembers occupied (those it is sure of lie on real walls) and the route it follows, which
/// ends at the target; the paper's variant, which keeps no memory, shows neither.
#[test]
fn the_default_methods_overlay_shows_its_memory_and_route() {
    use fuzzynav::experiment::build_simulation;
    use fuzzynav::sim::StepStatus;

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/deep_u_trap.ron");
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let mut sim = build_simulation(&scenario, Method::Proposed, None, &controllers).expect("binds");
    let mut routed = None;
    while let StepStatus::Running = sim.step() {
        let overlay = sim.navigator_overlay();
        if overlay.route.len() >= 2 {
            routed = Some((sim.robot().pose.position, overlay));
            break;
        }
    }
    let (position, overlay) = routed.expect("the default method follows a route round the U");
    assert_eq!(overlay.route.last().copied(), Some(sim.target()));
    assert!(
        overlay.route[0].distance(position) < 0.5,
        "the route starts at the robot"
    );
    assert!(!overlay.cells.is_empty());
    assert!(overlay.cells.iter().all(|c| (c.size - 0.2).abs() < 1e-12));
    let world = sim.world();
    let arena = world.arena();
    let on_something = |p: fuzzynav::sim::DVec2| {
        let wall = (p.x - arena.min.x)
            .min(arena.max.x - p.x)
            .min(p.y - arena.min.y)
            .min(arena.max.y - p.y)
            - arena.wall_thickness;
        world.distance_to_obstacles(p).0.min(wall) < 0.3
    };
    let certain: Vec<_> = overlay.cells.iter().filter(|c| c.certain).collect();
    assert!(
        !certain.is_empty(),
        "some walls are seen from two directions"
    );
    assert!(
        certain.iter().all(|c| on_something(c.center)),
        "a cell the method is sure of lies on a real wall"
    );

    let mut paper = build_simulation(&scenario, Method::Paper, None, &controllers).expect("binds");
    for _ in 0..2000 {
        paper.step();
        let overlay = paper.navigator_overlay();
        assert!(overlay.cells.is_empty() && overlay.route.is_empty());
    }
}
