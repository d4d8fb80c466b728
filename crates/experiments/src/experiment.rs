//! One run of a scenario with a method, summarised: what `run`, `compare`, `batch` and the
//! tests share, so every table and file reports the same numbers the same way.

use std::time::Instant;

use serde::Serialize;
use serde::ser::SerializeMap;

use fuzzynav_nav::{BindError, Controllers, Method, build_navigator};
use fuzzynav_scenario::Scenario;
use fuzzynav_sim::{Metrics, Mode, Outcome, Simulation, TimeoutReason};

/// How a run ended, as the tables, CSV and JSON name it. Typed so that callers match on it
/// instead of comparing words; [`Display`](std::fmt::Display) and serde write the words
/// (`reached`, `collided`, `timed_out`, `running`) the files have always had.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunOutcome {
    /// The robot reached the target.
    Reached,
    /// The robot touched an obstacle or an arena wall.
    Collided,
    /// The time limit ran out or loop detection ended the run.
    TimedOut,
    /// The run was summarised before it ended.
    Running,
}

impl RunOutcome {
    /// The outcome of a simulation's end, `None` while it runs.
    pub fn of(outcome: Option<Outcome>) -> RunOutcome {
        match outcome {
            Some(Outcome::ReachedTarget) => RunOutcome::Reached,
            Some(Outcome::Collided { .. }) => RunOutcome::Collided,
            Some(Outcome::TimedOut { .. }) => RunOutcome::TimedOut,
            None => RunOutcome::Running,
        }
    }

    /// The word written in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            RunOutcome::Reached => "reached",
            RunOutcome::Collided => "collided",
            RunOutcome::TimedOut => "timed_out",
            RunOutcome::Running => "running",
        }
    }
}

impl std::fmt::Display for RunOutcome {
    /// The word of [`RunOutcome::name`], padded as the format asks (the tables align it).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// Seconds spent in each mode the run's navigator declares, in its declaration order, so
/// tables list a method's own modes (none for a navigator that declares none). Serialized as a map
/// from each mode's tag to its seconds, e.g. `{"TR": 12.3, "WF": 4.0, ...}`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModeTimes(Vec<(Mode, f64)>);

impl ModeTimes {
    /// The time in each of `modes`, read from `metrics`.
    pub fn of(modes: &[Mode], metrics: &Metrics) -> ModeTimes {
        ModeTimes(
            modes
                .iter()
                .map(|&mode| (mode, metrics.time_in(mode)))
                .collect(),
        )
    }

    /// Each declared mode with its seconds, in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = (Mode, f64)> + '_ {
        self.0.iter().copied()
    }
}

impl Serialize for ModeTimes {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (mode, seconds) in &self.0 {
            map.serialize_entry(mode.abbreviation(), seconds)?;
        }
        map.end()
    }
}

/// The outcome and metrics of one finished run, in the units the tables print.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    pub scenario: String,
    pub method: Method,
    pub seed: u64,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// For `timed_out`: `time_limit` or `loop`; for `collided`: what was hit.
    pub reason: Option<String>,
    /// Lt = Σ|v_k|τ (m).
    pub course_length_m: f64,
    /// Σ‖p_k − p_{k−1}‖ (m).
    pub path_length_m: f64,
    /// Dc = Nτ (s).
    pub course_duration_s: f64,
    /// Ro = (1/N)Σ|w_k| (rad/s).
    pub rate_of_oscillations_rad_s: f64,
    /// Σ|w_k|τ (rad).
    pub total_turning_rad: f64,
    /// Σ|w_k|τ / Lt (rad/m).
    pub turning_per_metre_rad_m: f64,
    /// N.
    pub steps: u64,
    pub min_clearance_m: f64,
    /// ESP episodes (proposed) or random VT perturbations (baseline).
    pub escapes: u32,
    pub virtual_obstacles: usize,
    /// Seconds in each mode the navigator declares: TR, WF, OA, ESP for the proposed method;
    /// the baseline declares the same four for its legend and spends 0 s in each. Its JSON key
    /// is the one the four-behaviour array had.
    #[serde(rename = "time_per_behaviour_s")]
    pub time_per_mode_s: ModeTimes,
    /// Wall-clock time of the run (s); the only non-deterministic field.
    pub wall_time_s: f64,
    /// L_optimal (m): the shortest-path reference from the start to the arrival circle
    /// (`shortest_path`); filled by `batch`, `None` elsewhere or when none was found.
    pub optimal_length_m: Option<f64>,
    /// Path efficiency L_optimal / Lt, about (0, 1] (1 = the shortest possible course), for runs
    /// that reached the target; filled by `batch`, `None` otherwise.
    pub path_efficiency: Option<f64>,
    /// v_max = R·ω_max of the run's robot (m/s): what the fastest possible arrival is measured
    /// against.
    pub(crate) max_speed_m_s: f64,
    /// The fastest possible arrival, L_optimal / v_max (s): the shortest path driven at full
    /// speed all the way; filled with `optimal_length_m`.
    pub fastest_time_s: Option<f64>,
    /// Arrival time against the fastest possible, Dc / (L_optimal / v_max), at least about 1,
    /// for runs that reached the target: how much time the method spends turning, creeping and
    /// detouring, which path efficiency alone does not show.
    pub arrival_time_ratio: Option<f64>,
}

impl RunSummary {
    /// Summarises a finished (or stopped) simulation.
    pub fn from_simulation(
        scenario: &str,
        method: Method,
        seed: u64,
        sim: &Simulation,
        wall_time_s: f64,
    ) -> Self {
        let metrics: &Metrics = sim.metrics();
        let reason = match sim.outcome() {
            Some(Outcome::Collided { obstacle }) => Some(match obstacle {
                Some(index) => format!("obstacle {index}"),
                None => "arena wall".to_string(),
            }),
            Some(Outcome::TimedOut { reason }) => Some(match reason {
                TimeoutReason::TimeLimit => "time_limit".to_string(),
                TimeoutReason::Loop => "loop".to_string(),
            }),
            Some(Outcome::ReachedTarget) | None => None,
        };
        RunSummary {
            scenario: scenario.to_string(),
            method,
            seed,
            outcome: RunOutcome::of(sim.outcome()),
            reason,
            course_length_m: metrics.course_length,
            path_length_m: metrics.path_length,
            course_duration_s: metrics.course_duration,
            rate_of_oscillations_rad_s: metrics.rate_of_oscillations(),
            total_turning_rad: metrics.total_turning,
            turning_per_metre_rad_m: metrics.turning_per_metre(),
            steps: metrics.steps,
            min_clearance_m: metrics.min_clearance,
            escapes: sim.navigator().escapes(),
            // The proposed method's active polylines are its virtual obstacles.
            virtual_obstacles: sim.navigator().active_polyline_count() as usize,
            time_per_mode_s: ModeTimes::of(sim.navigator().modes(), metrics),
            wall_time_s,
            optimal_length_m: None,
            path_efficiency: None,
            max_speed_m_s: sim.robot().params.max_linear_speed(),
            fastest_time_s: None,
            arrival_time_ratio: None,
        }
    }

    /// Records the shortest-path reference `optimal_length_m`, the fastest possible arrival
    /// L_optimal / v_max and, for a run that reached the target with a positive Lt and Dc, the
    /// path efficiency L_optimal / Lt and the arrival-time ratio Dc / (L_optimal / v_max). Not
    /// capped: the reference is an upper bound within its stated arc error, so a near-perfect
    /// course may show an efficiency a fraction of a percent above 1.
    pub fn set_optimal_length(&mut self, optimal_length_m: Option<f64>) {
        self.optimal_length_m = optimal_length_m;
        self.fastest_time_s = optimal_length_m
            .filter(|_| self.max_speed_m_s > 0.0)
            .map(|optimal| optimal / self.max_speed_m_s);
        let arrived = self.reached() && self.course_length_m > 0.0;
        self.path_efficiency = match optimal_length_m {
            Some(optimal) if arrived => Some(optimal / self.course_length_m),
            _ => None,
        };
        self.arrival_time_ratio = match self.fastest_time_s {
            Some(fastest) if arrived && fastest > 0.0 => Some(self.course_duration_s / fastest),
            _ => None,
        };
    }

    /// Whether the robot reached the target.
    pub fn reached(&self) -> bool {
        self.outcome == RunOutcome::Reached
    }
}

/// Builds the simulation of `scenario` driven by `method` (the scenario's seed unless
/// `seed` overrides it), ready to step. The scenario was validated when it was loaded; this
/// fails only when a tuned controller lacks a variable the method feeds.
pub fn build_simulation(
    scenario: &Scenario,
    method: Method,
    seed: Option<u64>,
    controllers: &Controllers,
) -> Result<Simulation, BindError> {
    let mut config = scenario.simulation_config();
    if let Some(seed) = seed {
        config.seed = seed;
    }
    let navigator = build_navigator(method, controllers, config.seed)?;
    Ok(Simulation::new(config, navigator))
}

/// Runs `scenario` with `method` to the end and summarises it.
pub fn run_scenario(
    scenario: &Scenario,
    method: Method,
    seed: Option<u64>,
    controllers: &Controllers,
) -> Result<(RunSummary, Simulation), BindError> {
    run_scenario_observed(scenario, method, seed, controllers, |_| {})
}

/// How often (in steps) [`run_scenario_observed`] reports: 10 simulated seconds at τ = 0.01 s,
/// a few times per wall-clock second.
pub(crate) const PROGRESS_EVERY_STEPS: u64 = 1000;

/// [`run_scenario`], calling `progress` with the simulation every [`PROGRESS_EVERY_STEPS`]
/// steps, so that a long run can show how far it got. Steps exactly as `run_scenario` does:
/// the same trajectory.
pub fn run_scenario_observed(
    scenario: &Scenario,
    method: Method,
    seed: Option<u64>,
    controllers: &Controllers,
    mut progress: impl FnMut(&Simulation),
) -> Result<(RunSummary, Simulation), BindError> {
    let started = Instant::now();
    let mut sim = build_simulation(scenario, method, seed, controllers)?;
    while let fuzzynav_sim::StepStatus::Running = sim.step() {
        if sim.steps().is_multiple_of(PROGRESS_EVERY_STEPS) {
            progress(&sim);
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let seed = seed.unwrap_or(scenario.seed);
    Ok((
        RunSummary::from_simulation(&scenario.name, method, seed, &sim, wall),
        sim,
    ))
}
