//! What a batch writes: one CSV row and one JSON Lines object per run, and the summary table
//! per scenario and method. The CSV columns are fixed and documented in `docs/batch.md`; the
//! JSON objects are the full [`RunSummary`] serialised by serde (one object per line).

use std::collections::BTreeMap;
use std::io::Write;

use super::summary::RunStats;
use super::table::{COLLIDED, RUNS, SUCCESS, StatColumn, optional_cell, stats_table};
use crate::experiment::RunSummary;
use fuzzynav_nav::Method;

/// The CSV header, in column order. Units are in the names; empty cells mean "not available"
/// (e.g. no path efficiency for a run that did not reach the target).
pub const CSV_COLUMNS: [&str; 19] = [
    "scenario",
    "method",
    "seed",
    "outcome",
    "reason",
    "lt_m",
    "dc_s",
    "ro_rad_s",
    "n_steps",
    "min_clearance_m",
    "escapes",
    "virtual_obstacles",
    "wall_time_s",
    "optimal_length_m",
    "path_efficiency",
    "path_length_m",
    "total_turning_rad",
    "fastest_time_s",
    "arrival_time_ratio",
];

fn cell(value: f64) -> String {
    if value.is_finite() {
        format!("{value}")
    } else {
        String::new()
    }
}

fn optional(value: Option<f64>) -> String {
    value.map(cell).unwrap_or_default()
}

/// Writes the header and one row per run.
pub fn write_csv(rows: &[RunSummary], out: impl Write) -> csv::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(CSV_COLUMNS)?;
    for r in rows {
        writer.write_record(csv_record(r))?;
    }
    writer.flush()?;
    Ok(())
}

/// One run's cells in [`CSV_COLUMNS`] order, shared by `batch` and `suite` (which adds its
/// `family` column in front).
pub(crate) fn csv_record(r: &RunSummary) -> [String; 19] {
    [
        r.scenario.clone(),
        r.method.name().to_string(),
        r.seed.to_string(),
        r.outcome.to_string(),
        r.reason.clone().unwrap_or_default(),
        cell(r.course_length_m),
        cell(r.course_duration_s),
        cell(r.rate_of_oscillations_rad_s),
        r.steps.to_string(),
        cell(r.min_clearance_m),
        r.escapes.to_string(),
        r.virtual_obstacles.to_string(),
        cell(r.wall_time_s),
        optional(r.optimal_length_m),
        optional(r.path_efficiency),
        cell(r.path_length_m),
        cell(r.total_turning_rad),
        optional(r.fastest_time_s),
        optional(r.arrival_time_ratio),
    ]
}

/// Writes one JSON object per line (JSON Lines), each a whole [`RunSummary`].
pub fn write_json_lines(rows: &[RunSummary], mut out: impl Write) -> std::io::Result<()> {
    for r in rows {
        serde_json::to_writer(&mut out, r)?;
        out.write_all(b"\n")?;
    }
    out.flush()
}

/// The summary of one scenario with one method.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// The scenario's label.
    pub scenario: String,
    /// The method of these runs.
    pub method: Method,
    /// Counts and statistics of the runs (the table prints the medians).
    pub stats: RunStats,
}

/// Groups the rows by scenario (in first-seen order) and method (in [`Method::EVERY`] order).
pub fn summarize(rows: &[RunSummary]) -> Vec<SummaryRow> {
    let mut order: Vec<&str> = Vec::new();
    let mut groups: BTreeMap<(usize, usize), Vec<&RunSummary>> = BTreeMap::new();
    for r in rows {
        let scenario = match order.iter().position(|s| *s == r.scenario) {
            Some(i) => i,
            None => {
                order.push(&r.scenario);
                order.len() - 1
            }
        };
        let method = Method::EVERY
            .iter()
            .position(|m| *m == r.method)
            .unwrap_or(Method::EVERY.len());
        groups.entry((scenario, method)).or_default().push(r);
    }
    groups
        .into_iter()
        .map(|((scenario, _), runs)| SummaryRow {
            scenario: order[scenario].to_string(),
            method: runs[0].method,
            stats: RunStats::of(runs),
        })
        .collect()
}

/// The summary as an aligned text table.
pub fn summary_table(summary: &[SummaryRow]) -> String {
    let rows: Vec<_> = summary
        .iter()
        .map(|row| {
            let names = [row.scenario.clone(), row.method.name().to_string()];
            (names, &row.stats)
        })
        .collect();
    stats_table(["scenario", "method"], &rows, &SUMMARY_COLUMNS, &[])
}

/// The columns of the batch summary after scenario and method: counts, then medians.
const SUMMARY_COLUMNS: [StatColumn; 10] = [
    RUNS,
    ("reached", |s| s.reached.to_string()),
    SUCCESS,
    COLLIDED,
    ("timed out", |s| s.timed_out.to_string()),
    ("med Lt (m)", |s| optional_cell(s.lt_m.median, 2)),
    ("med Dc (s)", |s| optional_cell(s.dc_s.median, 2)),
    ("med Ro (rad/s)", |s| optional_cell(s.ro_rad_s.median, 3)),
    ("med Lopt/Lt", |s| optional_cell(s.efficiency.median, 3)),
    ("med T/T*", |s| optional_cell(s.arrival_ratio.median, 2)),
];
