//! The paper's claims about the baseline (fuzzy virtual targets with random escape): it reaches
//! the target where there is no deep trap, and in the two environments with one it is still
//! trapped at the time limit for most seeds; the proposed method oscillates less.

use std::path::Path;

use fuzzynav::experiment::{RunSummary, run_scenario};
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;

const SEEDS: u64 = 8;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario, method: Method, seed: u64) -> RunSummary {
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    run_scenario(scenario, method, Some(seed), &controllers).expect("controllers bind").0
}

fn assert_baseline_trapped(name: &str) {
    let mut scenario = scenario(name);
    assert!(scenario.max_time_s <= 120.0, "{name}: the time limit must be at most 120 s");
    // Run to the time limit: the loop detector would end the run earlier, which is what the
    // product wants but not what this claim is about.
    scenario.loop_timeout_s = None;
    let trapped: Vec<u64> = (0..SEEDS)
        .filter(|&seed| {
            let summary = run(&scenario, Method::Baseline, seed);
            assert_ne!(summary.outcome, "collided", "{name} seed {seed}: baseline collided");
            !summary.reached()
        })
        .collect();
    assert!(
        trapped.len() >= 6,
        "{name}: baseline trapped for only {} of {SEEDS} seeds ({trapped:?})",
        trapped.len()
    );
}

fn assert_baseline_reaches(name: &str) {
    let summary = run(&scenario(name), Method::Baseline, 1);
    assert!(summary.reached(), "{name}: baseline ended {} ({:?})", summary.outcome, summary.reason);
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
    let timeout = scenario.loop_timeout_s.expect("the deep trap scenario enables loop detection");
    let summary = run(&scenario, Method::Baseline, 1);
    assert_eq!(summary.outcome, "timed_out");
    assert_eq!(summary.reason.as_deref(), Some("loop"));
    assert!(summary.course_duration_s < scenario.max_time_s, "ended at {}", summary.course_duration_s);
    assert!(summary.course_duration_s >= timeout);
}

/// Paper Table 3's qualitative claim: the proposed method has the lower rate of oscillations
/// and a course length lower than, or within 10 % of, the baseline's wherever both complete.
#[test]
fn proposed_oscillates_less_where_both_complete() {
    let names = [
        "simple_field.ron",
        "complex_field.ron",
        "deep_u_trap.ron",
        "complex_field_deep_trap.ron",
        "u_trap.ron",
        "narrow_passage.ron",
    ];
    let mut compared = 0;
    for name in names {
        let scenario = scenario(name);
        let proposed = run(&scenario, Method::Proposed, 1);
        let baseline = run(&scenario, Method::Baseline, 1);
        if !(proposed.reached() && baseline.reached()) {
            continue;
        }
        compared += 1;
        assert!(
            proposed.rate_of_oscillations_rad_s < baseline.rate_of_oscillations_rad_s,
            "{name}: Ro proposed {:.3} vs baseline {:.3}",
            proposed.rate_of_oscillations_rad_s,
            baseline.rate_of_oscillations_rad_s
        );
        assert!(
            proposed.course_length_m <= 1.1 * baseline.course_length_m,
            "{name}: Lt proposed {:.2} vs baseline {:.2}",
            proposed.course_length_m,
            baseline.course_length_m
        );
    }
    assert!(compared >= 2, "both methods completed only {compared} scenarios");
}
