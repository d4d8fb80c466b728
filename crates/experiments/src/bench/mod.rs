//! Measuring how fast fuzzynav runs: the one timing loop ([`repeat_for`]) behind the rates
//! of `fuzzynav bench` ([`measure`], [`measure_navigator`]) and the whole-scenario throughput
//! ([`throughput`]), the generated scenes they step in ([`scene`]) and the batch scaling.
//! Nothing here prints; `cli::bench` does.

pub mod scene;
pub mod throughput;

use std::convert::Infallible;
use std::time::{Duration, Instant};

use fuzzynav_sim::{Navigator, Outcome, Simulation, StepStatus, TimeoutReason};
use scene::BenchScene;

/// Calls `body` until `budget` has passed since the first call began, and at least
/// `min_calls` times, and returns the wall-clock time all the calls took: the one timing loop
/// of every measurement, so they all stop the same way. The first error ends the loop and is
/// returned.
pub(crate) fn repeat_for<E>(
    budget: Duration,
    min_calls: u64,
    mut body: impl FnMut() -> Result<(), E>,
) -> Result<Duration, E> {
    let started = Instant::now();
    let mut calls = 0;
    while calls < min_calls || started.elapsed() < budget {
        body()?;
        calls += 1;
    }
    Ok(started.elapsed())
}

/// One measured rate: `count` units of work in `elapsed`.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// What was measured.
    pub name: String,
    /// What one unit is ("ring reads", "steps"), for the printout.
    pub unit: &'static str,
    /// Units done.
    pub count: u64,
    /// Time they took (for steps: stepping only, building the next run left out).
    pub elapsed: Duration,
    /// Extra context for the printout (e.g. how the runs ended); empty when none.
    pub note: String,
}

impl Measurement {
    /// Units per second (0 when nothing was timed).
    pub fn per_second(&self) -> f64 {
        let seconds = self.elapsed.as_secs_f64();
        if seconds > 0.0 {
            self.count as f64 / seconds
        } else {
            0.0
        }
    }

    /// Nanoseconds per unit (0 when nothing was counted).
    pub fn nanos_per_unit(&self) -> f64 {
        if self.count > 0 {
            self.elapsed.as_secs_f64() * 1e9 / self.count as f64
        } else {
            0.0
        }
    }
}

/// Calls `batch` (which returns how many units it did) until `budget` has passed.
pub fn measure(
    name: &str,
    unit: &'static str,
    budget: Duration,
    mut batch: impl FnMut() -> u64,
) -> Measurement {
    let mut count = 0;
    let Ok(elapsed) = repeat_for(budget, 0, || -> Result<(), Infallible> {
        count += batch();
        Ok(())
    });
    Measurement {
        name: name.to_owned(),
        unit,
        count,
        elapsed,
        note: String::new(),
    }
}

/// Simulation steps per second of a navigator in the scene, restarting from the next
/// start/target pair whenever a run ends (trace off, loop detection after 20 s). Only the
/// stepping is timed: building the next run (the world's BVH, the navigator's memory grid)
/// is left out, so large scenes measure the step and not their set-up. `budget` bounds the
/// wall time, set-ups included.
pub fn measure_navigator(
    name: &str,
    budget: Duration,
    scene: &BenchScene,
    make: impl Fn() -> Box<dyn Navigator>,
) -> Measurement {
    let mut runs = 0;
    let mut tally = [0_u64; 4]; // reached, collided, time limit, loop
    let mut sim = Simulation::new(scene.run_config(runs), make());
    let mut stepping = Duration::ZERO;
    let mut steps = 0;
    let Ok(_) = repeat_for(budget, 0, || -> Result<(), Infallible> {
        let chunk = Instant::now();
        let mut finished = None;
        for _ in 0..100 {
            steps += 1;
            if let StepStatus::Finished(outcome) = sim.step() {
                finished = Some(outcome);
                break;
            }
        }
        stepping += chunk.elapsed();
        if let Some(outcome) = finished {
            tally[match outcome {
                Outcome::ReachedTarget => 0,
                Outcome::Collided { .. } => 1,
                Outcome::TimedOut {
                    reason: TimeoutReason::TimeLimit,
                } => 2,
                Outcome::TimedOut {
                    reason: TimeoutReason::Loop,
                } => 3,
            }] += 1;
            runs += 1;
            sim = Simulation::new(scene.run_config(runs), make());
        }
        Ok(())
    });
    Measurement {
        name: name.to_owned(),
        unit: "steps",
        count: steps,
        elapsed: stepping,
        note: format!(
            "{runs} runs ended: {} reached, {} collided, {} time limit, {} loop",
            tally[0], tally[1], tally[2], tally[3]
        ),
    }
}
