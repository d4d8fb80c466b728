//! The navigation suite: families × layouts × seeds × methods. Each family's layouts are drawn
//! once (layout seeds `base..base + layouts`), then every layout runs with every method and run
//! seed through [`run_batch`] (the same pool, jitter and reference as `fuzzynav batch`), so the
//! methods drive exactly the same jittered layouts (a paired comparison) and the rows come out
//! in a fixed order (family, layout seed, method, run seed) whatever the thread count. The
//! summary says per family where a method fails: collisions, loops, time limits.

use std::collections::HashMap;
use std::io::Write;
use std::time::Instant;

use rayon::prelude::*;

use super::output::{CSV_COLUMNS, csv_record};
use super::runner::{BatchConfig, BatchReport, BatchScenario, run_batch, run_layout};
use super::summary::RunStats;
use super::table::{COLLIDED, RUNS, SUCCESS, StatColumn, optional_cell, stats_table};
use crate::experiment::RunSummary;
use crate::generate::families::{Family, generate_family};
use crate::generate::{GenerateError, GeneratorParams};
use crate::shortest_path::optimal_length;
use fuzzynav_nav::{Controllers, Method};
use fuzzynav_scenario::Scenario;

/// What a suite runs; see `docs/batch.md`.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteConfig {
    /// Families, in the order the tables list them.
    pub families: Vec<Family>,
    /// Layouts per family.
    pub layouts: u64,
    /// The first layout seed; family layouts use `layout_seed..layout_seed + layouts`.
    pub layout_seed: u64,
    /// Robot, sonar, margins and timing of the generated layouts (arena and obstacle counts
    /// matter for `clutter` only).
    pub generator: GeneratorParams,
    /// Methods, run seeds, jitter, threads, progress and reference of the runs.
    pub batch: BatchConfig,
}

/// Why a suite could not run.
#[derive(Debug, thiserror::Error)]
pub enum SuiteError {
    /// The configuration cannot produce a suite (no family, no layout, bad generator
    /// parameters, seeds overflowing).
    #[error("invalid suite: {0}")]
    Invalid(String),
    /// The batch refused its configuration (bad jitter, no methods, no threads).
    #[error(transparent)]
    Batch(#[from] super::runner::BatchError),
    /// No layout of any family could be generated.
    #[error("no layout could be generated")]
    NoLayouts,
}

/// One generated layout of the suite.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteLayout {
    /// The family that drew it.
    pub family: Family,
    /// The seed it was generated from.
    pub seed: u64,
    /// Its difficulty level ([`Family::level_of`]), `None` for a family without levels.
    pub level: Option<u8>,
    /// The layout as generated (before any run's jitter).
    pub scenario: Scenario,
}

/// One run of the suite: the batch row with the family and layout it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteRun {
    /// The family of the layout.
    pub family: Family,
    /// The seed the layout was generated from.
    pub layout_seed: u64,
    /// The layout's difficulty level, `None` for a family without levels.
    pub level: Option<u8>,
    /// The batch row (its `scenario` is the layout's name, `FAMILY SEED`).
    pub summary: RunSummary,
}

/// Everything a suite produced.
#[derive(Debug, Clone)]
pub struct SuiteReport {
    /// The layouts drawn, by family then seed.
    pub layouts: Vec<SuiteLayout>,
    /// Layout seeds the generator gave up on, with the reason.
    pub generation_failures: Vec<(Family, u64, GenerateError)>,
    /// Wall-clock time of the layout generation (s).
    pub generation_s: f64,
    /// One row per run, ordered by family, layout seed, method, run seed.
    pub runs: Vec<SuiteRun>,
    /// The batch's own report (its rows moved to `runs`): skipped jitter draws, build errors,
    /// threads, wall time.
    pub batch: BatchReport,
}

impl SuiteConfig {
    /// Checks what the batch does not: families, layout count and seeds.
    pub fn validate(&self) -> Result<(), SuiteError> {
        if self.families.is_empty() {
            return Err(SuiteError::Invalid("no families to run".into()));
        }
        if self.layouts == 0 {
            return Err(SuiteError::Invalid("at least one layout per family".into()));
        }
        if self.batch.threads == Some(0) {
            return Err(SuiteError::Invalid("--threads must be at least 1".into()));
        }
        if self.layout_seed.checked_add(self.layouts).is_none() {
            return Err(SuiteError::Invalid("the layout seeds overflow".into()));
        }
        self.generator
            .validate()
            .map_err(|e| SuiteError::Invalid(e.to_string()))
    }

    /// The layout seeds of every family.
    pub(crate) fn layout_seeds(&self) -> std::ops::Range<u64> {
        self.layout_seed..self.layout_seed.saturating_add(self.layouts)
    }
}

/// Generates every family's layouts in parallel (on the current rayon pool), in a fixed order;
/// the seeds the generator gave up on are returned apart.
pub(crate) fn generate_layouts(
    config: &SuiteConfig,
) -> (Vec<SuiteLayout>, Vec<(Family, u64, GenerateError)>) {
    let jobs: Vec<(Family, u64)> = config
        .families
        .iter()
        .flat_map(|&family| config.layout_seeds().map(move |seed| (family, seed)))
        .collect();
    let drawn: Vec<Result<SuiteLayout, (Family, u64, GenerateError)>> = jobs
        .par_iter()
        .map(|&(family, seed)| {
            generate_family(family, &config.generator, seed)
                .map(|scenario| SuiteLayout {
                    family,
                    seed,
                    level: family.level_of(seed),
                    scenario,
                })
                .map_err(|e| (family, seed, e))
        })
        .collect();
    let mut layouts = Vec::with_capacity(drawn.len());
    let mut failures = Vec::new();
    for item in drawn {
        match item {
            Ok(layout) => layouts.push(layout),
            Err(failure) => failures.push(failure),
        }
    }
    (layouts, failures)
}

/// Runs the whole suite. Fails only on an unusable configuration; per-layout and per-run
/// problems are in the report.
pub fn run_suite(
    config: &SuiteConfig,
    controllers: &Controllers,
) -> Result<SuiteReport, SuiteError> {
    config.validate()?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = config.batch.threads {
        builder = builder.num_threads(threads);
    }
    let pool = builder
        .build()
        .map_err(|e| SuiteError::Invalid(format!("starting the worker threads: {e}")))?;
    let started = Instant::now();
    let (layouts, generation_failures) = pool.install(|| generate_layouts(config));
    let generation_s = started.elapsed().as_secs_f64();
    drop(pool);
    if layouts.is_empty() {
        return Err(SuiteError::NoLayouts);
    }
    let scenarios = batch_scenarios(&layouts);
    let mut batch = run_batch(&scenarios, &config.batch, controllers).map_err(SuiteError::Batch)?;
    let index: HashMap<&str, &SuiteLayout> = layouts
        .iter()
        .map(|layout| (layout.scenario.name.as_str(), layout))
        .collect();
    let runs = std::mem::take(&mut batch.rows)
        .into_iter()
        .filter_map(|summary| {
            let layout = index.get(summary.scenario.as_str())?;
            Some(SuiteRun {
                family: layout.family,
                layout_seed: layout.seed,
                level: layout.level,
                summary,
            })
        })
        .collect();
    Ok(SuiteReport {
        layouts,
        generation_failures,
        generation_s,
        runs,
        batch,
    })
}

/// The batch scenarios of the suite's layouts, in order (labelled by the layout names,
/// `FAMILY SEED`): what [`run_suite`] runs, and the work list a shard's manifest records.
pub fn batch_scenarios(layouts: &[SuiteLayout]) -> Vec<BatchScenario> {
    layouts
        .iter()
        .map(|layout| BatchScenario {
            label: layout.scenario.name.clone(),
            source: None,
            scenario: layout.scenario.clone(),
            controllers: None,
        })
        .collect()
}

/// The exact scenario of one run, ready for `fuzzynav run FILE`: the layout jittered as the
/// batch jittered it for the run's seed, with the run's method and seed written in. `None`
/// when that jitter was skipped (then the run never happened).
pub fn run_scenario_file(
    layout: &SuiteLayout,
    method: Method,
    seed: u64,
    batch: &BatchConfig,
) -> Option<Scenario> {
    let base_optimal = batch
        .reference
        .then(|| optimal_length(&layout.scenario))
        .flatten();
    let (mut scenario, _) = run_layout(&layout.scenario, base_optimal, seed, batch).ok()?;
    scenario.method = method;
    scenario.seed = seed;
    Some(scenario)
}

/// The file stem of a run's failure files: `FAMILY_LAYOUTSEED_METHOD_SEED`.
pub fn run_file_stem(run: &SuiteRun) -> String {
    format!(
        "{}_{}_{}_{}",
        run.family, run.layout_seed, run.summary.method, run.summary.seed
    )
}

/// The header of the suite CSV: `family`, `level`, then the batch columns.
pub(crate) fn suite_csv_columns() -> Vec<&'static str> {
    ["family", "level"]
        .into_iter()
        .chain(CSV_COLUMNS.iter().copied())
        .collect()
}

/// Writes the header and one row per run: the family, the level (empty for a family without
/// levels), then the batch CSV cells.
pub fn write_suite_csv(runs: &[SuiteRun], out: impl Write) -> csv::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(suite_csv_columns())?;
    for run in runs {
        let cells = csv_record(&run.summary);
        let level = run.level.map(|l| l.to_string()).unwrap_or_default();
        writer.write_record(
            [run.family.name().to_string(), level]
                .into_iter()
                .chain(cells),
        )?;
    }
    writer.flush()?;
    Ok(())
}

/// The summary of one family (or of all, `family: None`) with one method.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteSummaryRow {
    /// `None` for the overall row of the method.
    pub family: Option<Family>,
    /// The method of these runs.
    pub method: Method,
    /// Counts and statistics of the runs. The table prints the means of efficiency, Ro and
    /// Lt, and the median arrival-time ratio: a median, because one long detour should not
    /// hide how fast the method usually arrives.
    pub stats: RunStats,
}

/// One row per family × method (families and methods in the given order, empty groups left
/// out), then one overall row per method.
pub fn summarize_suite(
    runs: &[SuiteRun],
    families: &[Family],
    methods: &[Method],
) -> Vec<SuiteSummaryRow> {
    let mut rows = Vec::new();
    for &family in families {
        for &method in methods {
            let group = runs
                .iter()
                .filter(|r| r.family == family && r.summary.method == method);
            let stats = RunStats::of(group.map(|r| &r.summary));
            if stats.runs > 0 {
                rows.push(SuiteSummaryRow {
                    family: Some(family),
                    method,
                    stats,
                });
            }
        }
    }
    for &method in methods {
        let group = runs.iter().filter(|r| r.summary.method == method);
        rows.push(SuiteSummaryRow {
            family: None,
            method,
            stats: RunStats::of(group.map(|r| &r.summary)),
        });
    }
    rows
}

/// The summary as an aligned text table (`all` in the family column for the overall rows).
pub fn suite_table(rows: &[SuiteSummaryRow]) -> String {
    let named: Vec<_> = rows
        .iter()
        .map(|row| {
            let family = row.family.map_or("all", Family::name).to_string();
            ([family, row.method.name().to_string()], &row.stats)
        })
        .collect();
    // A rule between the per-family rows and the overall ones.
    let overall: Vec<usize> = (1..rows.len())
        .filter(|&i| rows[i].family.is_none() && rows[i - 1].family.is_some())
        .collect();
    stats_table(["family", "method"], &named, &SUITE_COLUMNS, &overall)
}

/// The columns of the suite summary after family and method: counts, then means (and the
/// median arrival-time ratio).
const SUITE_COLUMNS: [StatColumn; 9] = [
    RUNS,
    SUCCESS,
    COLLIDED,
    ("loops", |s| s.loops.to_string()),
    ("time limit", |s| s.time_limits.to_string()),
    ("mean Lopt/Lt", |s| optional_cell(s.efficiency.mean, 3)),
    ("mean Ro (rad/s)", |s| optional_cell(s.ro_rad_s.mean, 3)),
    ("mean Lt (m)", |s| optional_cell(s.lt_m.mean, 2)),
    ("med T/T*", |s| optional_cell(s.arrival_ratio.median, 2)),
];

/// Success of one level of a family with levels, with one method: what the per-level table
/// shows, so a suite tells how success falls as a family gets harder.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteLevelRow {
    /// The family.
    pub family: Family,
    /// Its level (1 ..= `family.levels()`).
    pub level: u8,
    /// The method of these runs.
    pub method: Method,
    /// Counts of the runs at this level (the table prints success and collisions).
    pub stats: RunStats,
}

/// One row per family with levels × level × method (in the given orders; empty groups left
/// out); families without levels give none.
pub fn summarize_levels(
    runs: &[SuiteRun],
    families: &[Family],
    methods: &[Method],
) -> Vec<SuiteLevelRow> {
    let mut rows = Vec::new();
    for &family in families.iter().filter(|f| f.levels() > 1) {
        for level in 1..=family.levels() {
            for &method in methods {
                let group = runs.iter().filter(|r| {
                    r.family == family && r.level == Some(level) && r.summary.method == method
                });
                let stats = RunStats::of(group.map(|r| &r.summary));
                if stats.runs == 0 {
                    continue;
                }
                rows.push(SuiteLevelRow {
                    family,
                    level,
                    method,
                    stats,
                });
            }
        }
    }
    rows
}

/// The per-level summary as an aligned text table; empty when no family has levels.
pub fn level_table(rows: &[SuiteLevelRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let named: Vec<_> = rows
        .iter()
        .map(|row| {
            let names = [
                row.family.name().to_string(),
                row.level.to_string(),
                row.method.name().to_string(),
            ];
            (names, &row.stats)
        })
        .collect();
    stats_table(
        ["family", "level", "method"],
        &named,
        &[RUNS, SUCCESS, COLLIDED],
        &[],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::RunOutcome;

    fn run(family: Family, method: Method, outcome: RunOutcome, reason: Option<&str>) -> SuiteRun {
        let mut summary = RunSummary {
            scenario: format!("{family} 1"),
            method,
            seed: 0,
            outcome,
            reason: reason.map(String::from),
            course_length_m: 10.0,
            path_length_m: 10.0,
            course_duration_s: 30.0,
            rate_of_oscillations_rad_s: 0.2,
            total_turning_rad: 3.0,
            turning_per_metre_rad_m: 0.3,
            steps: 3000,
            min_clearance_m: 0.3,
            escapes: 0,
            virtual_obstacles: 0,
            time_per_mode_s: Default::default(),
            wall_time_s: 0.0,
            optimal_length_m: None,
            path_efficiency: None,
            max_speed_m_s: 0.5,
            fastest_time_s: None,
            arrival_time_ratio: None,
        };
        summary.set_optimal_length(Some(8.0));
        SuiteRun {
            family,
            layout_seed: 1,
            level: family.level_of(1),
            summary,
        }
    }

    #[test]
    fn summary_counts_outcomes_per_family_and_overall() {
        let runs = vec![
            run(Family::UTrap, Method::Proposed, RunOutcome::Reached, None),
            run(
                Family::UTrap,
                Method::Proposed,
                RunOutcome::TimedOut,
                Some("loop"),
            ),
            run(
                Family::UTrap,
                Method::Baseline,
                RunOutcome::Collided,
                Some("obstacle 1"),
            ),
            run(
                Family::Comb,
                Method::Proposed,
                RunOutcome::TimedOut,
                Some("time_limit"),
            ),
        ];
        let rows = summarize_suite(
            &runs,
            &[Family::UTrap, Family::Comb],
            &[Method::Proposed, Method::Baseline],
        );
        // u-trap × 2 methods, comb × proposed (baseline has no runs there), 2 overall rows.
        assert_eq!(rows.len(), 5);
        let s = &rows[0].stats;
        assert_eq!((s.runs, s.reached, s.loops), (2, 1, 1));
        assert_eq!(s.efficiency.mean, Some(0.8));
        // 30 s against 8 m at 0.5 m/s.
        assert_eq!(s.arrival_ratio.median, Some(30.0 / 16.0));
        assert_eq!(rows[1].stats.collided, 1);
        assert_eq!(rows[2].stats.time_limits, 1);
        assert_eq!(rows[3].family, None);
        assert_eq!(rows[3].stats.runs, 3);
        assert!((rows[3].stats.success_rate() - 1.0 / 3.0).abs() < 1e-12);
        let table = suite_table(&rows);
        assert!(table.contains("u-trap") && table.contains("all"));
        let mut csv = Vec::new();
        write_suite_csv(&runs, &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert!(text.starts_with("family,level,scenario,method,seed,outcome"));
        assert_eq!(text.lines().count(), 5);
        assert!(
            text.lines()
                .nth(1)
                .unwrap()
                .starts_with("u-trap,,u-trap 1,proposed,0,reached")
        );
        assert!(
            level_table(&summarize_levels(
                &runs,
                &[Family::UTrap],
                &[Method::Proposed]
            ))
            .is_empty()
        );
    }

    #[test]
    fn levels_are_summarized_per_level() {
        let mut runs = vec![
            run(Family::Poles, Method::Proposed, RunOutcome::Reached, None),
            run(
                Family::Poles,
                Method::Proposed,
                RunOutcome::Collided,
                Some("obstacle 3"),
            ),
            run(Family::Poles, Method::Proposed, RunOutcome::Reached, None),
        ];
        runs[1].level = Some(6);
        runs[2].level = Some(6);
        let rows = summarize_levels(&runs, &[Family::UTrap, Family::Poles], &[Method::Proposed]);
        assert_eq!(rows.len(), 2);
        assert_eq!(
            (rows[0].level, rows[0].stats.runs, rows[0].stats.reached),
            (2, 1, 1)
        );
        assert_eq!(
            (rows[1].level, rows[1].stats.runs, rows[1].stats.collided),
            (6, 2, 1)
        );
        assert!((rows[1].stats.success_rate() - 0.5).abs() < 1e-12);
        let table = level_table(&rows);
        assert!(table.contains("poles") && table.contains("50.0 %"));
        let mut csv = Vec::new();
        write_suite_csv(&runs, &mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert!(text.lines().nth(2).unwrap().starts_with("poles,6,poles 1,"));
    }
}
