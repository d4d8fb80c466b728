//! The reduced navigation suite in `cargo test`: every family, 20 layouts, one seed, sonar
//! noise 0.02 m and 0.2 m start/target jitter, driven by the proposed method, must stay above a
//! per-family success floor without a single collision; and every family's generator must be
//! deterministic and give valid, reachable layouts that differ from the other families'.

use fuzzynav::batch::jitter::Jitter;
use fuzzynav::batch::runner::BatchConfig;
use fuzzynav::batch::suite::{SuiteConfig, run_suite, suite_table, summarize_suite};
use fuzzynav::generate::GeneratorParams;
use fuzzynav::generate::families::{Family, generate_family};
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;
use fuzzynav::shortest_path::{ReferenceOptions, scenario_shortest_path};

/// Success floor (fraction of runs that reach the target) of the proposed method per family on
/// this test's suite: one run of 20 below what the default method achieved when the floor was
/// set (the measured value is in the comment, the same in debug and release builds; where it
/// has moved since, both are given). The nine older families' floors date from 2026-12-15
/// and stay; the pole fields (levels 1-6 of docs/batch.md), the floor plans, the warehouses
/// and the specks were set on 2026-12-23 with the cruise, the ESP check against memory and
/// the recent echoes, and the pole fields, floor plans and specks raised on 2026-12-24 with
/// the fine sightings (docs/method.md, steps 5, 15 and 16); the pole fields and specks
/// again on 2026-12-24 with the drive off a spot the robot stands on (step 17); the floor
/// plans and specks again on 2026-12-24 with d_F toward the target and the places a vanished
/// echo may be (steps 18 and 19). No run of this suite collides since step 17, in any
/// family. docs/results.md has the full suite (200 layouts x 2 seeds per family).
const FLOORS: &[(Family, f64)] = &[
    (Family::Clutter, 0.95),   // measured 1.00 (0.95 on 2026-12-23)
    (Family::UTrap, 0.95),     // measured 1.00
    (Family::NestedU, 0.95),   // measured 1.00 (0.95 on 2026-12-23)
    (Family::Spiral, 0.95),    // measured 1.00
    (Family::Comb, 0.95),      // measured 0.95 (1.00 before step 20)
    (Family::DeadEnd, 0.95),   // measured 1.00 (0.95 on 2026-12-23)
    (Family::Doorway, 0.90),   // measured 1.00 (0.95 when set)
    (Family::Corner, 0.95),    // measured 1.00
    (Family::Poles, 0.60),     // measured 0.60 (0.65 from 2026-12-24, 0.50 first)
    (Family::Mixed, 0.90),     // measured 0.95
    (Family::Floorplan, 0.95), // measured 0.95 (1.00 before step 20, 0.55 first)
    (Family::Warehouse, 0.95), // measured 1.00
    (Family::Specks, 0.95),    // measured 1.00, no collision (0.85 and one when first set)
];

/// Layouts per family and the first layout seed (the same as `fuzzynav suite`'s default).
const LAYOUTS: u64 = 20;
const LAYOUT_SEED: u64 = 1000;

fn suite_config(families: Vec<Family>, methods: Vec<Method>, layouts: u64) -> SuiteConfig {
    SuiteConfig {
        families,
        layouts,
        layout_seed: LAYOUT_SEED,
        generator: GeneratorParams::default(),
        batch: BatchConfig {
            methods,
            seeds: 0..1,
            jitter: Jitter {
                start_m: 0.2,
                target_m: 0.2,
                sonar_noise_std_m: Some(0.02),
                ..Jitter::default()
            },
            threads: None,
            progress: false,
            reference: true,
            ..BatchConfig::default()
        },
    }
}

#[test]
fn every_family_meets_its_floor_without_collisions() {
    let families: Vec<Family> = FLOORS.iter().map(|(f, _)| *f).collect();
    assert_eq!(families.len(), Family::ALL.len(), "a family has no floor");
    let config = suite_config(families.clone(), vec![Method::Proposed], LAYOUTS);
    let controllers = Controllers::defaults().unwrap();
    let report = run_suite(&config, &controllers).unwrap();
    assert!(
        report.generation_failures.is_empty(),
        "{:?}",
        report.generation_failures
    );
    assert!(report.batch.errors.is_empty(), "{:?}", report.batch.errors);
    let rows = summarize_suite(&report.runs, &families, &[Method::Proposed]);
    let table = suite_table(&rows);
    println!("{table}");
    for &(family, floor) in FLOORS {
        let row = rows
            .iter()
            .find(|r| r.family == Some(family))
            .unwrap_or_else(|| panic!("{family}: no runs\n{table}"));
        let stats = &row.stats;
        assert_eq!(
            stats.runs as u64, LAYOUTS,
            "{family}: runs skipped\n{table}"
        );
        assert_eq!(stats.collided, 0, "{family}: collisions\n{table}");
        assert!(
            stats.success_rate() >= floor,
            "{family}: success {:.2} below the floor {floor}\n{table}",
            stats.success_rate()
        );
    }
}

/// Specks layout 1073 at run seed 0 (noise and jitter as above): the robot comes to stand
/// 5–9 cm from a lone 3.6 cm speck with open ground all round, and before the drive off the
/// spot (docs/method.md, step 17) it turned back and forth there until the loop timeout.
#[test]
fn a_robot_standing_beside_a_lone_speck_drives_off_and_arrives() {
    let config = SuiteConfig {
        layout_seed: 1073,
        ..suite_config(vec![Family::Specks], vec![Method::Proposed], 1)
    };
    let report = run_suite(&config, &Controllers::defaults().unwrap()).unwrap();
    let [run] = report.runs.as_slice() else {
        panic!("one run expected, got {}", report.runs.len());
    };
    assert_eq!(
        run.summary.outcome,
        fuzzynav::experiment::RunOutcome::Reached,
        "{:?}",
        run.summary
    );
}

#[test]
fn generators_are_deterministic_valid_reachable_and_distinct() {
    let params = GeneratorParams::default();
    for seed in 0..6 {
        let layouts: Vec<Scenario> = Family::ALL
            .iter()
            .map(|&family| {
                // The densest pole level (seed 5) is checked with its own, smaller margin.
                let reference = ReferenceOptions {
                    margin: family.reachability_margin(&params, family.level_of(seed)),
                    ..ReferenceOptions::default()
                };
                let a = generate_family(family, &params, seed).unwrap();
                let b = generate_family(family, &params, seed).unwrap();
                assert_eq!(a, b, "{family} seed {seed} is not deterministic");
                assert!(
                    a.validate().is_ok(),
                    "{family} seed {seed}: {:?}",
                    a.issues()
                );
                assert!(
                    scenario_shortest_path(&a, &reference).is_some(),
                    "{family} seed {seed} is unreachable"
                );
                let text = a.to_ron_string();
                assert_eq!(Scenario::from_ron_str(&text, "family.ron").unwrap(), a);
                a
            })
            .collect();
        for (i, a) in layouts.iter().enumerate() {
            for b in &layouts[i + 1..] {
                assert_ne!(a.obstacles, b.obstacles, "{} and {} agree", a.name, b.name);
            }
        }
    }
    let a = generate_family(Family::UTrap, &params, 1).unwrap();
    assert_ne!(a, generate_family(Family::UTrap, &params, 2).unwrap());
}

#[test]
fn rows_and_layouts_do_not_depend_on_threads_or_method() {
    let families = vec![Family::UTrap, Family::Doorway];
    let methods = vec![Method::Proposed, Method::Baseline];
    let run = |threads| {
        let mut config = suite_config(families.clone(), methods.clone(), 3);
        config.batch.threads = Some(threads);
        let report = run_suite(&config, &Controllers::defaults().unwrap()).unwrap();
        report
            .runs
            .into_iter()
            .map(|mut r| {
                r.summary.wall_time_s = 0.0;
                r
            })
            .collect::<Vec<_>>()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one, two);
    assert_eq!(one.len(), 2 * 3 * 2);
    // Paired: both methods ran the same layouts, with the same reference length.
    let by_method = |method| {
        one.iter()
            .filter(|r| r.summary.method == method)
            .map(|r| (r.family, r.layout_seed, r.summary.optimal_length_m))
            .collect::<Vec<_>>()
    };
    assert_eq!(by_method(Method::Proposed), by_method(Method::Baseline));
}
