//! What a candidate is scored on: a list of runs (a layout, possibly jittered, and a seed) and
//! the score of a controller over them. The layouts are drawn once, before the search, with
//! the batch's own machinery (`batch::run_layout`: the same jitter, the same shortest-path
//! reference), so every candidate drives exactly the same runs.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::batch::jitter::Jitter;
use crate::batch::runner::{BatchConfig, run_layout};
use crate::experiment::build_simulation;
use crate::generate::GeneratorParams;
use crate::generate::families::{Family, generate_family};
use crate::shortest_path::optimal_length;
use fuzzynav_nav::{Controllers, Method};
use fuzzynav_scenario::Scenario;

use super::TuneError;

/// One run of the training or validation set.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// `NAME #SEED`, as the comparison tables show it.
    pub label: String,
    /// The layout the run drives (already jittered for its seed).
    pub scenario: Scenario,
    /// The run seed (sonar noise, the baseline's random escapes).
    pub seed: u64,
    /// L_optimal (m), the shortest-path reference to the arrival circle, when one was found.
    pub optimal_length_m: Option<f64>,
}

/// The runs of `scenarios` × `seeds`, each jittered for its seed as `fuzzynav batch` would
/// (layouts whose jitter never passed the checks are left out, as the batch skips them).
pub fn cases_from_scenarios(
    scenarios: &[Scenario],
    seeds: std::ops::Range<u64>,
    jitter: &Jitter,
) -> Result<Vec<Case>, TuneError> {
    jitter
        .validate()
        .map_err(|e| TuneError::Invalid(e.to_string()))?;
    let config = BatchConfig {
        jitter: *jitter,
        reference: true,
        ..BatchConfig::default()
    };
    let jobs: Vec<(usize, u64)> = (0..scenarios.len())
        .flat_map(|i| seeds.clone().map(move |seed| (i, seed)))
        .collect();
    let bases: Vec<Option<f64>> = scenarios.par_iter().map(optimal_length).collect();
    let cases = jobs
        .par_iter()
        .filter_map(|&(index, seed)| {
            let base = &scenarios[index];
            let (scenario, optimal) = run_layout(base, bases[index], seed, &config).ok()?;
            Some(Case {
                label: format!("{} #{seed}", base.name),
                scenario,
                seed,
                optimal_length_m: optimal,
            })
        })
        .collect::<Vec<_>>();
    if cases.is_empty() {
        return Err(TuneError::Invalid("no runs to score on".into()));
    }
    Ok(cases)
}

/// The generated layouts of `families` × `layout_seeds` (the suite's generator), each run with
/// `seeds` and jittered as the suite does. Seeds the generator gives up on are left out.
pub fn cases_from_families(
    families: &[Family],
    layout_seeds: std::ops::Range<u64>,
    generator: &GeneratorParams,
    seeds: std::ops::Range<u64>,
    jitter: &Jitter,
) -> Result<Vec<Case>, TuneError> {
    let jobs: Vec<(Family, u64)> = families
        .iter()
        .flat_map(|&f| layout_seeds.clone().map(move |seed| (f, seed)))
        .collect();
    let layouts: Vec<Scenario> = jobs
        .par_iter()
        .filter_map(|&(family, seed)| generate_family(family, generator, seed).ok())
        .collect();
    cases_from_scenarios(&layouts, seeds, jitter)
}

/// The weights of the score (lower is better):
/// `failure · F + efficiency · (1 − E) + oscillation · R`, with F the share of runs that did
/// not reach the target, E the mean path efficiency L_optimal/Lt over the runs that did (0 if
/// none did), and R their mean rate of oscillations Ro (rad/s).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ScoreWeights {
    /// Weight of the failure rate (default 1).
    pub failure: f64,
    /// Weight of the path-efficiency shortfall 1 − Lopt/Lt (default 0.5).
    pub efficiency: f64,
    /// Weight of Ro in rad/s (default 0.1).
    pub oscillation: f64,
}

impl Default for ScoreWeights {
    /// Failure first (1), then a short course (0.5), then a calm one (0.1 per rad/s): one
    /// failed run in 20 costs as much as 10 % of path efficiency.
    fn default() -> Self {
        ScoreWeights {
            failure: 1.0,
            efficiency: 0.5,
            oscillation: 0.1,
        }
    }
}

impl ScoreWeights {
    /// Checks that every weight is finite and non-negative, and one is positive.
    pub fn validate(&self) -> Result<(), TuneError> {
        let all = [self.failure, self.efficiency, self.oscillation];
        if all.iter().all(|w| w.is_finite() && *w >= 0.0) && all.iter().any(|w| *w > 0.0) {
            Ok(())
        } else {
            Err(TuneError::Invalid(
                "score weights must be finite, non-negative, and not all zero".into(),
            ))
        }
    }
}

/// How one run went.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CaseResult {
    /// Whether the robot reached the target.
    pub reached: bool,
    /// Lt (m), the course length.
    pub course_length_m: f64,
    /// L_optimal / Lt, for a run that reached the target and has a reference.
    pub path_efficiency: Option<f64>,
    /// Ro (rad/s).
    pub rate_of_oscillations_rad_s: f64,
}

/// A controller's score over a set of runs, and what it is made of.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SetScore {
    /// The weighted score (lower is better).
    pub score: f64,
    /// F, the share of runs that failed.
    pub(crate) failure_rate: f64,
    /// E, the mean L_optimal/Lt over the runs that arrived (0 if none did).
    pub path_efficiency: f64,
    /// R, the mean Ro (rad/s) over the runs that arrived (0 if none did).
    pub rate_of_oscillations_rad_s: f64,
    /// One result per case, in the cases' order.
    pub runs: Vec<CaseResult>,
}

impl SetScore {
    /// Combines per-run results with `weights`, in the runs' order (a fixed summation order,
    /// so the score is the same bits for any thread count).
    pub fn from_runs(runs: Vec<CaseResult>, weights: &ScoreWeights) -> SetScore {
        let total = runs.len().max(1) as f64;
        let reached: Vec<&CaseResult> = runs.iter().filter(|r| r.reached).collect();
        let failure_rate = (runs.len() - reached.len()) as f64 / total;
        let mean = |f: &dyn Fn(&CaseResult) -> f64| {
            if reached.is_empty() {
                0.0
            } else {
                reached.iter().map(|r| f(r)).sum::<f64>() / reached.len() as f64
            }
        };
        let path_efficiency = mean(&|r| r.path_efficiency.unwrap_or(0.0));
        let rate_of_oscillations_rad_s = mean(&|r| r.rate_of_oscillations_rad_s);
        let score = weights.failure * failure_rate
            + weights.efficiency * (1.0 - path_efficiency)
            + weights.oscillation * rate_of_oscillations_rad_s;
        SetScore {
            score,
            failure_rate,
            path_efficiency,
            rate_of_oscillations_rad_s,
            runs,
        }
    }

    /// Runs that reached the target.
    pub fn reached(&self) -> usize {
        self.runs.iter().filter(|r| r.reached).count()
    }
}

/// Runs every case with `controllers` (in parallel on the current rayon pool) and scores
/// them. `None` when `cancel` was raised before every run finished. `each_run` is called once
/// per finished run (progress).
pub fn score_set(
    cases: &[Case],
    method: Method,
    controllers: &Controllers,
    weights: &ScoreWeights,
    cancel: &AtomicBool,
    each_run: &(dyn Fn() + Sync),
) -> Result<Option<SetScore>, TuneError> {
    let runs: Vec<Option<CaseResult>> = cases
        .par_iter()
        .with_max_len(1)
        .map(|case| -> Result<Option<CaseResult>, TuneError> {
            if cancel.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let mut sim = build_simulation(&case.scenario, method, Some(case.seed), controllers)?;
            sim.set_record_trace(false);
            sim.run_to_end();
            let reached = matches!(sim.outcome(), Some(fuzzynav_sim::Outcome::ReachedTarget));
            let metrics = sim.metrics();
            let lt = metrics.course_length;
            each_run();
            Ok(Some(CaseResult {
                reached,
                course_length_m: lt,
                path_efficiency: match case.optimal_length_m {
                    Some(optimal) if reached && lt > 0.0 => Some(optimal / lt),
                    _ => None,
                },
                rate_of_oscillations_rad_s: metrics.rate_of_oscillations(),
            }))
        })
        .collect::<Result<_, _>>()?;
    let runs: Option<Vec<CaseResult>> = runs.into_iter().collect();
    Ok(runs.map(|runs| SetScore::from_runs(runs, weights)))
}
