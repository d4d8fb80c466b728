//! README's "Reproducing the paper" section, checked: the paper's variant gives exactly the
//! numbers of its first table, and the default method keeps every claim of the second one
//! (it reaches the target in all four environments, with a lower Lt and Ro than the baseline
//! wherever both complete).

use std::path::Path;

use fuzzynav::experiment::{RunOutcome, RunSummary, run_scenario};
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;

/// The paper's four environments, in the order README's tables list them.
const PAPER_SCENARIOS: [&str; 4] = [
    "simple_field.ron",
    "deep_u_trap.ron",
    "complex_field.ron",
    "complex_field_deep_trap.ron",
];

fn run(file: &str, method: Method) -> RunSummary {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario =
        Scenario::load(&root.join("scenarios").join(file)).unwrap_or_else(|e| panic!("{e}"));
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    run_scenario(&scenario, method, Some(1), &controllers)
        .expect("controllers bind")
        .0
}

/// One row of a README table: method, outcome, Lt, Dc, Ro, N.
#[derive(Debug)]
struct Row {
    method: String,
    outcome: String,
    lt: String,
    dc: String,
    ro: String,
    n: String,
}

/// The rows of the first markdown table after `heading_marker` in README.md.
fn readme_table(heading_marker: &str) -> Vec<Row> {
    let readme = include_str!("../README.md");
    let start = readme
        .find(heading_marker)
        .unwrap_or_else(|| panic!("README.md has no '{heading_marker}'"));
    readme[start..]
        .lines()
        .skip_while(|line| !line.starts_with("| scenario | method |"))
        .skip(2)
        .take_while(|line| line.starts_with('|'))
        .map(|line| {
            let cells: Vec<String> = line
                .trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect();
            assert_eq!(cells.len(), 7, "README row '{line}'");
            Row {
                method: cells[1].clone(),
                outcome: cells[2].clone(),
                lt: cells[3].clone(),
                dc: cells[4].clone(),
                ro: cells[5].clone(),
                n: cells[6].clone(),
            }
        })
        .collect()
}

fn outcome_text(summary: &RunSummary) -> String {
    match (summary.outcome, summary.reason.as_deref()) {
        (RunOutcome::Reached, _) => "reached".to_string(),
        (RunOutcome::TimedOut, Some(reason)) => format!(
            "timed out ({})",
            if reason == "loop" {
                "loop"
            } else {
                "time limit"
            }
        ),
        (other, _) => other.to_string(),
    }
}

fn check_table(marker: &str, first_method: Method) {
    let rows = readme_table(marker);
    assert_eq!(rows.len(), 8, "two rows per environment in '{marker}'");
    for (k, file) in PAPER_SCENARIOS.iter().enumerate() {
        for (row, method) in rows[2 * k..2 * k + 2]
            .iter()
            .zip([first_method, Method::Baseline])
        {
            assert_eq!(row.method, method.name(), "{file}: method column");
            let s = run(file, method);
            let actual = (
                outcome_text(&s),
                format!("{:.2}", s.course_length_m),
                format!("{:.2}", s.course_duration_s),
                format!("{:.3}", s.rate_of_oscillations_rad_s),
                s.steps.to_string(),
            );
            let expected = (
                row.outcome.clone(),
                row.lt.clone(),
                row.dc.clone(),
                row.ro.clone(),
                row.n.clone(),
            );
            assert_eq!(
                actual, expected,
                "{file} with {method}: README says otherwise"
            );
        }
    }
}

#[test]
fn the_paper_variant_reproduces_readmes_table_exactly() {
    check_table("## Reproducing the paper", Method::Paper);
}

#[test]
fn the_default_method_matches_its_readme_table() {
    check_table(
        "### The default method on the same environments",
        Method::Proposed,
    );
}

#[test]
fn the_default_method_keeps_every_claim_of_the_paper() {
    for file in PAPER_SCENARIOS {
        let proposed = run(file, Method::Proposed);
        let baseline = run(file, Method::Baseline);
        assert!(
            proposed.reached(),
            "{file}: the default method did not arrive"
        );
        assert!(
            proposed.min_clearance_m > 0.0,
            "{file}: touched an obstacle"
        );
        if baseline.reached() {
            assert!(
                proposed.course_length_m < baseline.course_length_m,
                "{file}: Lt {:.2} is not below the baseline's {:.2}",
                proposed.course_length_m,
                baseline.course_length_m
            );
            assert!(
                proposed.rate_of_oscillations_rad_s < baseline.rate_of_oscillations_rad_s,
                "{file}: Ro {:.3} is not below the baseline's {:.3}",
                proposed.rate_of_oscillations_rad_s,
                baseline.rate_of_oscillations_rad_s
            );
        }
    }
}
