//! Whole-scenario throughput on one core: steps per second and the real-time factor (simulated
//! seconds per wall-clock second) of each scenario with each method, the figures behind
//! `fuzzynav bench` and the 1,000,000 steps/s per core goal.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context;

use crate::experiment::build_simulation;
use crate::nav::{Controllers, Method};
use crate::scenario::Scenario;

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
    /// How the (deterministic) run ends: `reached`, `collided` or `timed_out`.
    pub outcome: &'static str,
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
/// thread, and prints the table to stdout as well as returning it.
pub fn scenario_throughput(paths: &[impl AsRef<Path>]) -> anyhow::Result<Vec<Throughput>> {
    let rows = scenario_throughput_with(paths, &ThroughputOptions::default())?;
    print!("{}", throughput_table(&rows));
    Ok(rows)
}

/// [`scenario_throughput`] with explicit options and without printing.
pub fn scenario_throughput_with(
    paths: &[impl AsRef<Path>],
    options: &ThroughputOptions,
) -> anyhow::Result<Vec<Throughput>> {
    let controllers = Controllers::defaults().context("the embedded controllers")?;
    let mut rows = Vec::new();
    for path in paths {
        let scenario = Scenario::load(path.as_ref())?;
        for &method in &options.methods {
            rows.push(measure(&scenario, method, &controllers, options.min_wall)?);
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
) -> anyhow::Result<Throughput> {
    let mut row = Throughput {
        scenario: scenario.name.clone(),
        method,
        outcome: "running",
        runs: 0,
        steps: 0,
        sim_time_s: 0.0,
        wall_time_s: 0.0,
    };
    let started = Instant::now();
    while row.runs == 0 || started.elapsed() < min_wall {
        let mut sim = build_simulation(scenario, method, None, controllers)?;
        sim.set_record_trace(false);
        sim.run_to_end();
        row.runs += 1;
        row.steps += sim.steps();
        row.sim_time_s += sim.time();
        row.outcome = match sim.outcome() {
            Some(crate::sim::Outcome::ReachedTarget) => "reached",
            Some(crate::sim::Outcome::Collided { .. }) => "collided",
            Some(crate::sim::Outcome::TimedOut { .. }) => "timed_out",
            None => "running",
        };
    }
    row.wall_time_s = started.elapsed().as_secs_f64();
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
