//! A small batch end to end: 2 scenarios × 2 methods × 3 seeds with noise and jitter, in
//! parallel; the CSV, the JSON Lines and the summary.

use std::path::PathBuf;

use fuzzynav::batch::jitter::Jitter;
use fuzzynav::batch::output::{CSV_COLUMNS, summarize, summary_table, write_csv, write_json_lines};
use fuzzynav::batch::runner::{BatchConfig, BatchReport, collect_scenarios, run_batch};
use fuzzynav::experiment::RunSummary;
use fuzzynav::nav::{Controllers, Method};

fn config(threads: usize) -> BatchConfig {
    BatchConfig {
        methods: vec![Method::Proposed, Method::Baseline],
        seeds: 0..3,
        jitter: Jitter {
            start_m: 0.1,
            target_m: 0.1,
            obstacle_m: 0.05,
            sonar_noise_std_m: Some(0.01),
            max_draws: 10,
        },
        threads: Some(threads),
        progress: false,
        reference: true,
        ..BatchConfig::default()
    }
}

fn small_batch(threads: usize) -> BatchReport {
    let paths = [
        PathBuf::from("scenarios/simple_field.ron"),
        PathBuf::from("scenarios/complex_field.ron"),
    ];
    let scenarios = collect_scenarios(&paths).unwrap();
    assert_eq!(scenarios.len(), 2);
    run_batch(
        &scenarios,
        &config(threads),
        &Controllers::defaults().unwrap(),
    )
    .unwrap()
}

/// Everything but the wall time, which is the one non-deterministic field.
fn deterministic(rows: &[RunSummary]) -> Vec<RunSummary> {
    rows.iter()
        .cloned()
        .map(|mut r| {
            r.wall_time_s = 0.0;
            r
        })
        .collect()
}

#[test]
fn small_noisy_batch_writes_one_row_per_run_and_counts_right() {
    let report = small_batch(2);
    assert_eq!(report.threads, 2);
    assert!(report.skipped.is_empty(), "{:?}", report.skipped);
    assert!(report.errors.is_empty(), "{:?}", report.errors);
    assert_eq!(report.rows.len(), 2 * 2 * 3);

    // Rows come in scenario, method, seed order.
    let keys: Vec<(String, Method, u64)> = report
        .rows
        .iter()
        .map(|r| (r.scenario.clone(), r.method, r.seed))
        .collect();
    let mut expected = Vec::new();
    for scenario in ["simple field", "complex field"] {
        for method in [Method::Proposed, Method::Baseline] {
            for seed in 0..3 {
                expected.push((scenario.to_string(), method, seed));
            }
        }
    }
    assert_eq!(keys, expected);
    for r in &report.rows {
        assert!(r.optimal_length_m.is_some_and(|l| l > 5.0), "{r:?}");
        assert!(r.steps > 0 && r.wall_time_s > 0.0);
        if r.reached() {
            let e = r.path_efficiency.unwrap();
            assert!(e > 0.0 && e < 1.01, "{e}");
        } else {
            assert_eq!(r.path_efficiency, None);
        }
    }

    // The CSV: the documented header and one line per run.
    let mut csv = Vec::new();
    write_csv(&report.rows, &mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), CSV_COLUMNS.join(","));
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len(), 12);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    for (record, row) in reader.records().zip(&report.rows) {
        let record = record.unwrap();
        assert_eq!(record.len(), CSV_COLUMNS.len());
        assert_eq!(&record[0], row.scenario);
        assert_eq!(&record[1], row.method.name());
        assert_eq!(record[2].parse::<u64>().unwrap(), row.seed);
        assert_eq!(record[3], row.outcome.to_string());
        assert_eq!(record[5].parse::<f64>().unwrap(), row.course_length_m);
        assert_eq!(record[8].parse::<u64>().unwrap(), row.steps);
    }

    // JSON Lines: one object per run with the same numbers.
    let mut json = Vec::new();
    write_json_lines(&report.rows, &mut json).unwrap();
    let objects: Vec<serde_json::Value> = String::from_utf8(json)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(objects.len(), 12);
    assert_eq!(objects[4]["method"], "baseline");
    assert_eq!(objects[4]["steps"], report.rows[4].steps);

    // The summary: 2 scenarios × 2 methods, 3 runs each, outcomes adding up.
    let summary = summarize(&report.rows);
    assert_eq!(summary.len(), 4);
    for row in &summary {
        let s = &row.stats;
        assert_eq!(s.runs, 3);
        assert_eq!(s.reached + s.collided + s.timed_out, 3);
        let reached = report
            .rows
            .iter()
            .filter(|r| r.scenario == row.scenario && r.method == row.method && r.reached())
            .count();
        assert_eq!(s.reached, reached);
        assert_eq!(s.lt_m.median.is_some(), reached > 0);
    }
    let table = summary_table(&summary);
    println!("{table}");
    assert_eq!(table.lines().count(), 2 + 4, "{table}");
    assert!(table.contains("simple field") && table.contains("baseline"));

    // The same batch on one thread gives the same rows: parallelism changes nothing but time.
    let serial = small_batch(1);
    assert_eq!(serial.threads, 1);
    assert_eq!(deterministic(&serial.rows), deterministic(&report.rows));
}

#[test]
fn both_methods_drive_the_same_jittered_layout() {
    // Same seed → same layout for both methods, so the reference length must match.
    let report = small_batch(2);
    for scenario in ["simple field", "complex field"] {
        for seed in 0..3 {
            let lengths: Vec<Option<f64>> = report
                .rows
                .iter()
                .filter(|r| r.scenario == scenario && r.seed == seed)
                .map(|r| r.optimal_length_m)
                .collect();
            assert_eq!(lengths.len(), 2);
            assert_eq!(lengths[0], lengths[1]);
        }
    }
}

#[test]
fn a_jitter_that_always_fails_is_skipped_and_counted() {
    let scenarios = collect_scenarios(&[PathBuf::from("scenarios/simple_field.ron")]).unwrap();
    let config = BatchConfig {
        seeds: 0..4,
        jitter: Jitter {
            start_m: 1000.0,
            max_draws: 3,
            ..Jitter::default()
        },
        threads: Some(2),
        progress: false,
        ..BatchConfig::default()
    };
    let report = run_batch(&scenarios, &config, &Controllers::defaults().unwrap()).unwrap();
    // A 1 km start jitter in a 12 × 8 m arena essentially never lands inside.
    assert_eq!(report.rows.len() + 2 * report.skipped.len(), 2 * 4);
    assert!(report.skipped.len() >= 3, "{:?}", report.skipped);
    assert!(report.skipped.iter().all(|s| s.draws == 3));
}

#[test]
fn folders_are_collected_sorted_and_bad_input_is_refused() {
    let all = collect_scenarios(&[PathBuf::from("scenarios")]).unwrap();
    assert!(all.len() >= 4);
    let sources: Vec<_> = all.iter().map(|s| s.source.clone().unwrap()).collect();
    let mut sorted = sources.clone();
    sorted.sort();
    assert_eq!(sources, sorted);
    assert!(collect_scenarios(&[PathBuf::from("no/such/file.ron")]).is_err());
    let bad = BatchConfig {
        jitter: Jitter {
            obstacle_m: f64::NAN,
            ..Jitter::default()
        },
        ..BatchConfig::default()
    };
    assert!(run_batch(&all, &bad, &Controllers::defaults().unwrap()).is_err());
    let huge = BatchConfig {
        seeds: 0..u64::MAX,
        ..BatchConfig::default()
    };
    assert!(run_batch(&all, &huge, &Controllers::defaults().unwrap()).is_err());
    let no_threads = BatchConfig {
        threads: Some(0),
        ..BatchConfig::default()
    };
    assert!(run_batch(&all, &no_threads, &Controllers::defaults().unwrap()).is_err());
}

#[test]
fn throughput_reports_steps_and_realtime_factor() {
    use fuzzynav::bench::throughput::{
        ThroughputOptions, scenario_throughput_with, throughput_table,
    };
    let options = ThroughputOptions {
        methods: vec![Method::Proposed, Method::Baseline],
        min_wall: std::time::Duration::ZERO,
    };
    let controllers = Controllers::defaults().unwrap();
    let rows =
        scenario_throughput_with(&["scenarios/simple_field.ron"], &options, &controllers).unwrap();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r.runs, 1);
        assert!(r.steps > 100 && r.steps_per_second() > 0.0);
        // τ = 0.01 s: simulated time is N τ.
        assert!((r.sim_time_s - r.steps as f64 * 0.01).abs() < 1e-6);
        assert!(r.realtime_factor() > 1.0, "{r:?}");
    }
    assert_eq!(throughput_table(&rows).lines().count(), 3);
    assert!(scenario_throughput_with(&["no/such.ron"], &options, &controllers).is_err());
}
