//! The paper's claims about the baseline (fuzzy virtual targets with random escape): it reaches
//! the target where there is no deep trap, and in the two environments with one it is still
//! trapped at the time limit for most seeds; the proposed method oscillates less.

use std::path::Path;

use fuzzynav::experiment::{RunOutcome, RunSummary, run_scenario};
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;

const SEEDS: u64 = 8;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario, method: Method, seed: u64) -> RunSummary {
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    run_scenario(scenario, method, Some(seed), &controllers)
        .expect("controllers bind")
        .0
}

fn assert_baseline_trapped(name: &str) {
    let mut scenario = scenario(name);
    assert!(
        scenario.max_time_s <= 120.0,
        "{name}: the time limit must be at most 120 s"
    );
    // Run to the time limit: the loop detector would end the run earlier, which is what the
    // product wants but not what this claim is about.
    scenario.loop_timeout_s = None;
    let trapped: Vec<u64> = (0..SEEDS)
        .filter(|&seed| {
            let summary = run(&scenario, Method::Baseline, seed);
            assert_ne!(
                summary.outcome,
                RunOutcome::Collided,
                "{name} seed {seed}: baseline collided"
            );
            !summary.reached()
        })
        .collect();
    println!(
        "{name}: baseline still trapped at {} s for seeds {trapped:?}",
        scenario.max_time_s
    );
    assert!(
        trapped.len() >= 6,
        "{name}: baseline trapped for only {} of {SEEDS} seeds ({trapped:?})",
        trapped.len()
    );
}

fn assert_baseline_reaches(name: &str) {
    let summary = run(&scenario(name), Method::Baseline, 1);
    assert!(
        summary.reached(),
        "{name}: baseline ended {} ({:?})",
        summary.outcome,
        summary.reason
    );
}

#[test]
fn baseline_reaches_target_in_simple_field() {
    assert_baseline_reaches("simple_field.ron");
}

#[test]
fn baseline_reaches_target_in_complex_field() {
    assert_baseline_reaches("complex_field.ron");
}

#[test]
fn baseline_is_trapped_in_deep_u_trap() {
    assert_baseline_trapped("deep_u_trap.ron");
}

#[test]
fn baseline_is_trapped_in_complex_field_deep_trap() {
    assert_baseline_trapped("complex_field_deep_trap.ron");
}

#[test]
fn loop_detection_ends_a_trapped_baseline_early() {
    let scenario = scenario("deep_u_trap.ron");
    let timeout = scenario
        .loop_timeout_s
        .expect("the deep trap scenario enables loop detection");
    let summary = run(&scenario, Method::Baseline, 1);
    assert_eq!(summary.outcome, RunOutcome::TimedOut);
    assert_eq!(summary.reason.as_deref(), Some("loop"));
    assert!(
        summary.course_duration_s < scenario.max_time_s,
        "ended at {}",
        summary.course_duration_s
    );
    assert!(summary.course_duration_s >= timeout);
}

/// The paper's four environments; Table 3's claims are about these.
const PAPER_SCENARIOS: [&str; 4] = [
    "simple_field.ron",
    "deep_u_trap.ron",
    "complex_field.ron",
    "complex_field_deep_trap.ron",
];

/// The paper's runs that both methods complete, as (name, proposed, baseline).
fn both_complete() -> Vec<(&'static str, RunSummary, RunSummary)> {
    PAPER_SCENARIOS
        .iter()
        .filter_map(|&name| {
            let scenario = scenario(name);
            let proposed = run(&scenario, Method::Proposed, scenario.seed);
            let baseline = run(&scenario, Method::Baseline, scenario.seed);
            (proposed.reached() && baseline.reached()).then_some((name, proposed, baseline))
        })
        .collect()
}

/// Paper Table 3's claim: the proposed method has the lower rate of oscillations wherever
/// both methods complete.
#[test]
fn proposed_oscillates_less_where_both_complete() {
    let runs = both_complete();
    assert!(
        runs.len() >= 2,
        "both methods completed only {} paper scenarios",
        runs.len()
    );
    for (name, proposed, baseline) in runs {
        assert!(
            proposed.rate_of_oscillations_rad_s < baseline.rate_of_oscillations_rad_s,
            "{name}: Ro proposed {:.3} vs baseline {:.3}",
            proposed.rate_of_oscillations_rad_s,
            baseline.rate_of_oscillations_rad_s
        );
    }
}

/// Paper Table 3's other claim: the proposed course is shorter than the baseline's, or within
/// 10 %, wherever both complete (the simple and the complex field).
#[test]
fn proposed_course_is_not_longer_where_both_complete() {
    for (name, proposed, baseline) in both_complete() {
        assert!(
            proposed.course_length_m <= 1.1 * baseline.course_length_m,
            "{name}: Lt proposed {:.2} vs baseline {:.2}",
            proposed.course_length_m,
            baseline.course_length_m
        );
    }
}
