//! The generator's layouts are valid scenario files and reachable, over many seeds.

use fuzzynav::generate::{GeneratorParams, generate};
use fuzzynav::scenario::{ObstacleSpec, Scenario};
use fuzzynav::shortest_path::{ReferenceOptions, scenario_shortest_path};

/// Property: for 200 seeds, every layout validates, survives a RON round trip, has the asked
/// number of obstacles with at least one concave, and its target is reachable by the
/// reference (with the generator's margin), whose waypoints the simulation's own swept-disc
/// test confirms collision-free.
#[test]
fn two_hundred_seeds_are_valid_and_reachable() {
    let params = GeneratorParams::default();
    let reference = ReferenceOptions {
        margin: params.reachability_margin,
        ..ReferenceOptions::default()
    };
    for seed in 0..200 {
        let s = generate(&params, seed).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        s.validate().unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let back = Scenario::from_ron_str(&s.to_ron_string(), "generated.ron").unwrap();
        assert_eq!(back, s, "seed {seed}");
        assert_eq!(s.obstacles.len(), params.convex + params.concave);
        let polygons = s
            .obstacles
            .iter()
            .filter(|o| matches!(o, ObstacleSpec::Polygon { vertices, .. } if vertices.len() >= 6))
            .count();
        assert!(
            polygons >= params.concave,
            "seed {seed}: {polygons} concave shapes"
        );
        let path = scenario_shortest_path(&s, &reference)
            .unwrap_or_else(|| panic!("seed {seed} unreachable"));
        let config = s.simulation_config();
        let world = fuzzynav::sim::World::new(config.arena, config.obstacles.clone());
        for pair in path.waypoints.windows(2) {
            assert!(
                world
                    .cast_body(pair[0], pair[1], config.robot.body_radius)
                    .is_none(),
                "seed {seed}: reference segment {pair:?} collides"
            );
        }
    }
}

/// Other obstacle counts and arena sizes work too.
#[test]
fn other_sizes_and_counts() {
    for (convex, concave, size) in [
        (0, 0, (8.0, 6.0)),
        (10, 0, (12.0, 8.0)),
        (2, 4, (16.0, 12.0)),
    ] {
        let params = GeneratorParams {
            convex,
            concave,
            arena_size: glam::DVec2::new(size.0, size.1),
            ..GeneratorParams::default()
        };
        for seed in 0..10 {
            let s = generate(&params, seed)
                .unwrap_or_else(|e| panic!("{convex}/{concave} seed {seed}: {e}"));
            assert_eq!(s.obstacles.len(), convex + concave);
            assert!(s.validate().is_ok());
        }
    }
}
