//! Whole-scenario throughput on one core: steps per second and the real-time factor (simulated
//! seconds per wall-clock second) of each scenario with each method, the figures behind
//! `fuzzynav bench` and the 1,000,000 steps/s per core goal.

use std::path::Path;
use std::time::Duration;

use super::repeat_for;
use crate::experiment::{RunOutcome, build_simulation};
use fuzzynav_nav::{Controllers, Method};
use fuzzynav_scenario::Scenario;

/// How long and what to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct ThroughputOptions {
    /// Methods to measure, in order.
    pub methods: Vec<Method>,
    /// Each scenario × method is run again (same seed) until this much wall time has passed,
    /// at least once.
    pub min_wall: Duration,
}

impl Default for ThroughputOptions {
    /// Both methods, at least 0.5 s per measurement.
    fn default() -> Self {
        Self {
            methods: Method::ALL.to_vec(),
            min_wall: Duration::from_millis(500),
        }
    }
}

/// One measurement: `runs` complete runs of a scenario with a method on the calling thread.
#[derive(Debug, Clone, PartialEq)]
pub struct Throughput {
    pub scenario: String,
    pub method: Method,
    /// How the (deterministic) run ends.
    pub outcome: RunOutcome,
    pub runs: u32,
    /// Steps over all runs.
    pub steps: u64,
    /// Simulated seconds over all runs.
    pub sim_time_s: f64,
    /// Wall-clock seconds over all runs (building the simulation included).
    pub wall_time_s: f64,
}

impl Throughput {
    /// Steps per wall-clock second on one core.
    pub fn steps_per_second(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.steps as f64 / self.wall_time_s
        } else {
            0.0
        }
    }

    /// Simulated seconds per wall-clock second.
    pub fn realtime_factor(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.sim_time_s / self.wall_time_s
        } else {
            0.0
        }
    }
}

/// Measures every scenario file with both methods for at least 0.5 s each, on the calling
/// thread; [`throughput_table`] formats the rows (the library prints nothing).
pub fn scenario_throughput(paths: &[impl AsRef<Path>]) -> Result<Vec<Throughput>, ThroughputError> {
    let controllers = Controllers::defaults().map_err(ThroughputError::Controllers)?;
    scenario_throughput_with(paths, &ThroughputOptions::default(), &controllers)
}

/// [`scenario_throughput`] with explicit options and controllers (a user's files, to see
/// what they cost).
pub fn scenario_throughput_with(
    paths: &[impl AsRef<Path>],
    options: &ThroughputOptions,
    controllers: &Controllers,
) -> Result<Vec<Throughput>, ThroughputError> {
    let mut rows = Vec::new();
    for path in paths {
        let (scenario, _) = Scenario::open(path.as_ref())?;
        for &method in &options.methods {
            rows.push(measure(&scenario, method, controllers, options.min_wall)?);
        }
    }
    Ok(rows)
}

/// Runs `scenario` with `method` (trace off) until `min_wall` has passed.
pub fn measure(
    scenario: &Scenario,
    method: Method,
    controllers: &Controllers,
    min_wall: Duration,
) -> Result<Throughput, ThroughputError> {
    let mut row = Throughput {
        scenario: scenario.name.clone(),
        method,
        outcome: RunOutcome::Running,
        runs: 0,
        steps: 0,
        sim_time_s: 0.0,
        wall_time_s: 0.0,
    };
    let elapsed = repeat_for(min_wall, 1, || -> Result<(), ThroughputError> {
        let mut sim = build_simulation(scenario, method, None, controllers)?;
        sim.set_record_trace(false);
        sim.run_to_end();
        row.runs += 1;
        row.steps += sim.steps();
        row.sim_time_s += sim.time();
        row.outcome = RunOutcome::of(sim.outcome());
        Ok(())
    })?;
    row.wall_time_s = elapsed.as_secs_f64();
    Ok(row)
}

/// The measurements as an aligned text table.
pub fn throughput_table(rows: &[Throughput]) -> String {
    let width = rows
        .iter()
        .map(|r| r.scenario.chars().count())
        .chain(std::iter::once("scenario".len()))
        .max()
        .unwrap_or(8);
    let mut text = format!(
        "{:<width$}  {:<9} {:<10} {:>5} {:>9} {:>13} {:>9}\n",
        "scenario", "method", "outcome", "runs", "steps/run", "steps/s/core", "sim s/s"
    );
    for r in rows {
        text.push_str(&format!(
            "{:<width$}  {:<9} {:<10} {:>5} {:>9} {:>13.0} {:>9.0}\n",
            r.scenario,
            r.method.name(),
            r.outcome,
            r.runs,
            r.steps / u64::from(r.runs.max(1)),
            r.steps_per_second(),
            r.realtime_factor()
        ));
    }
    text
}

/// CPU time (user + system) this process has used so far, all threads together; `None` where
/// `/proc/self/stat` cannot be read (not Linux). Linux counts in USER_HZ = 100 ticks, so the
/// value moves in 10 ms steps: compare spans of a second or more.
pub(crate) fn process_cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces, inside parentheses): state is the
    // first, utime and stime are the 12th and 13th.
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

/// The 1-, 5- and 15-minute load averages as `/proc/loadavg` gives them (`None` elsewhere),
/// printed beside every timing since other processes on the machine change them.
pub fn load_average() -> Option<String> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let fields: Vec<&str> = text.split_whitespace().take(3).collect();
    (fields.len() == 3).then(|| fields.join(" "))
}

/// Why a throughput measurement failed.
#[derive(Debug, thiserror::Error)]
pub enum ThroughputError {
    /// The embedded controllers did not parse (a build defect).
    #[error("the embedded controllers: {0}")]
    Controllers(fuzzynav_fuzzy::FllError),
    /// A scenario file did not load.
    #[error(transparent)]
    Scenario(#[from] fuzzynav_scenario::ScenarioError),
    /// The navigator could not use the controllers.
    #[error(transparent)]
    Bind(#[from] fuzzynav_nav::BindError),
}

/// Why a scaling measurement failed.
#[derive(Debug, thiserror::Error)]
pub enum ScalingError {
    /// The batch refused its configuration.
    #[error(transparent)]
    Batch(#[from] crate::batch::runner::BatchError),
    /// Two thread counts gave different rows: the batch is not deterministic.
    #[error("the batch on {threads} threads gave other rows than on {first} threads")]
    RowsDiffer { threads: usize, first: usize },
}

/// One batch of a scaling measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingRow {
    /// Worker threads.
    pub threads: usize,
    /// Runs done.
    pub runs: usize,
    /// Steps over all runs.
    pub steps: u64,
    /// Wall-clock time of the batch (s).
    pub wall_time_s: f64,
    /// CPU time the process used meanwhile (s), `None` where it cannot be read.
    pub cpu_time_s: Option<f64>,
}

impl ScalingRow {
    /// Runs per wall-clock second.
    pub fn runs_per_second(&self) -> f64 {
        self.runs as f64 / self.wall_time_s.max(1e-9)
    }
}

/// Runs the same batch once per thread count in `threads` (the batch's own `threads` is
/// replaced) and times each; the rows of every run must be identical but for wall times, or
/// this fails. The speed-up of `n` threads is `rows[0].wall_time_s / rows[i].wall_time_s`; the
/// CPU time tells how much of it the machine's other load took away.
pub fn batch_scaling(
    scenarios: &[crate::batch::runner::BatchScenario],
    config: &crate::batch::runner::BatchConfig,
    controllers: &Controllers,
    threads: &[usize],
) -> Result<Vec<ScalingRow>, ScalingError> {
    let mut rows = Vec::with_capacity(threads.len());
    let mut first: Option<Vec<crate::experiment::RunSummary>> = None;
    for &n in threads {
        let config = crate::batch::runner::BatchConfig {
            threads: Some(n),
            progress: false,
            ..config.clone()
        };
        let cpu_before = process_cpu_time();
        let report = crate::batch::runner::run_batch(scenarios, &config, controllers)
            .map_err(ScalingError::Batch)?;
        let cpu = process_cpu_time()
            .zip(cpu_before)
            .map(|(after, before)| (after - before).as_secs_f64());
        let mut summaries = report.rows.clone();
        for row in &mut summaries {
            row.wall_time_s = 0.0;
        }
        match &first {
            Some(expected) if *expected != summaries => {
                return Err(ScalingError::RowsDiffer {
                    threads: n,
                    first: threads[0],
                });
            }
            Some(_) => {}
            None => first = Some(summaries),
        }
        rows.push(ScalingRow {
            threads: n,
            runs: report.rows.len(),
            steps: report.total_steps(),
            wall_time_s: report.wall_time_s,
            cpu_time_s: cpu,
        });
    }
    Ok(rows)
}
