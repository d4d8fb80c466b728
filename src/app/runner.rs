//! The simulation clock of the window: the simulation steps at its own fixed dt, decoupled
//! from the frame rate. Each frame adds real time × speed to an accumulator and takes as many
//! fixed steps as fit, within a bounded amount of work, so a slow frame never snowballs.

use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use crate::experiment::RunSummary;
use crate::nav::{BindError, Controllers, Method};
use crate::scenario::Scenario;
use crate::sim::{Outcome, Simulation};

use super::live::{LinkHandle, LiveNavigator};

/// Most steps one frame may take, whatever the speed; beyond it the backlog is dropped.
pub(crate) const MAX_STEPS_PER_FRAME: u64 = 20_000;
/// Wall-clock budget for stepping in one frame, so the window stays responsive.
pub(crate) const STEP_BUDGET: Duration = Duration::from_millis(9);
/// Real time (s) longer than this between frames counts as this much (the window was
/// dragged or the machine paused): no burst of catch-up steps afterwards.
pub(crate) const MAX_FRAME_DT: f64 = 0.1;

/// How fast simulated time runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// Simulated seconds per real second.
    Factor(f64),
    /// As many steps as the per-frame budget allows.
    Fastest,
}

impl Speed {
    /// The speeds the control bar offers, slowest first.
    pub(crate) const PRESETS: [Speed; 8] = [
        Speed::Factor(0.1),
        Speed::Factor(0.25),
        Speed::Factor(0.5),
        Speed::Factor(1.0),
        Speed::Factor(2.0),
        Speed::Factor(5.0),
        Speed::Factor(10.0),
        Speed::Fastest,
    ];

    /// The label in the speed menu.
    pub fn label(self) -> String {
        match self {
            Speed::Factor(f) => format!("{f}x"),
            Speed::Fastest => "max".to_owned(),
        }
    }
}

/// One telemetry sample per step, for the plots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Simulated time at the end of the step (s).
    pub time: f64,
    /// ω_l (rad/s).
    pub omega_left: f64,
    /// ω_r (rad/s).
    pub omega_right: f64,
    /// B_v, when the method has one.
    pub behaviour_value: Option<f64>,
    /// Running Lt (m).
    pub course_length: f64,
    /// Running Dc (s).
    pub course_duration: f64,
    /// Running Ro (rad/s).
    pub rate_of_oscillations: f64,
}

/// A simulation with its live link and telemetry.
pub struct Run {
    /// The simulation; the window reads it, never edits its state.
    pub sim: Simulation,
    /// Which method drives it.
    pub method: Method,
    /// The live tuning link of its navigator.
    pub link: LinkHandle,
    /// One sample per step taken.
    pub samples: Vec<Sample>,
}

impl Run {
    /// Builds the run of `scenario` with `method` and `controllers`.
    pub fn new(
        scenario: &Scenario,
        method: Method,
        controllers: &Controllers,
    ) -> Result<Run, BindError> {
        let config = scenario.simulation_config();
        let (navigator, link) = LiveNavigator::new(method, controllers, config.seed)?;
        Ok(Run {
            sim: Simulation::new(config, Box::new(navigator)),
            method,
            link,
            samples: Vec::new(),
        })
    }

    /// One step plus its telemetry sample; false once the run is over.
    pub fn step(&mut self) -> bool {
        if self.sim.outcome().is_some() {
            return false;
        }
        self.sim.step();
        let decision = self.sim.last_decision();
        let metrics = self.sim.metrics();
        self.samples.push(Sample {
            time: self.sim.time(),
            omega_left: decision.speeds.left,
            omega_right: decision.speeds.right,
            behaviour_value: decision.mode_value,
            course_length: metrics.course_length,
            course_duration: metrics.course_duration,
            rate_of_oscillations: metrics.rate_of_oscillations(),
        });
        true
    }

    /// Whether the run has ended.
    pub fn finished(&self) -> Option<Outcome> {
        self.sim.outcome()
    }
}

/// The runs on screen (the chosen method, and in compare mode the other one as a ghost) and
/// the clock that steps them together.
pub struct Runner {
    /// The method chosen in the control bar.
    pub primary: Run,
    /// The other method, from the same start, when comparing.
    pub ghost: Option<Run>,
    /// Whether time runs.
    pub playing: bool,
    /// How fast.
    pub speed: Speed,
    accumulator: f64,
    /// Steps per real second over the last measurement window, for the status line.
    steps_per_second: f64,
    window_steps: u64,
    window_start: Option<Instant>,
    /// The shortest-path reference of the scenario, for the arrival summary.
    reference: Reference,
}

/// The shortest-path length L* of the scenario the runs drive, computed on a background thread
/// once a run has ended (a large imported map can take a while, and a drag rebuilds the runs
/// every frame, so nothing is computed before there is a finished run to summarise).
struct Reference {
    scenario: Option<Scenario>,
    length: Arc<OnceLock<Option<f64>>>,
}

impl Reference {
    fn new(scenario: &Scenario) -> Reference {
        Reference {
            scenario: Some(scenario.clone()),
            length: Arc::new(OnceLock::new()),
        }
    }

    /// Starts the computation (once).
    fn start(&mut self) {
        let Some(scenario) = self.scenario.take() else {
            return;
        };
        let length = Arc::clone(&self.length);
        let spawned = std::thread::Builder::new()
            .name("shortest-path reference".into())
            .spawn(move || {
                let _ = length.set(crate::shortest_path::optimal_length(&scenario));
            });
        if spawned.is_err() {
            // No thread to be had: the summary goes without L*.
            let _ = self.length.set(None);
        }
    }
}

/// How a run that reached the target compares with the fastest possible arrival: what the
/// status line shows when a run ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrival {
    /// Dc (s).
    pub time_s: f64,
    /// L*, the shortest path for the body disc (m).
    pub optimal_length_m: f64,
    /// L* / v_max (s).
    pub fastest_time_s: f64,
    /// Dc / (L* / v_max).
    pub(crate) time_ratio: f64,
    /// L* / Lt.
    pub path_efficiency: f64,
}

impl Arrival {
    /// The line the status bar shows, e.g. "23.4 s, 1.35x the fastest (17.3 s), L*/Lt 0.87".
    pub fn text(&self) -> String {
        format!(
            "{:.1} s, {:.2}x the fastest ({:.1} s for L* {:.2} m), L*/Lt {:.2}",
            self.time_s,
            self.time_ratio,
            self.fastest_time_s,
            self.optimal_length_m,
            self.path_efficiency
        )
    }
}

impl Run {
    /// The arrival summary of this run once it has reached the target and `optimal_length_m`
    /// is known: the ratios [`RunSummary::set_optimal_length`] computes for a batch row.
    pub fn arrival(&self, optimal_length_m: Option<f64>) -> Option<Arrival> {
        let mut summary = RunSummary::from_simulation("", self.method, 0, &self.sim, 0.0);
        summary.set_optimal_length(optimal_length_m);
        Some(Arrival {
            time_s: summary.course_duration_s,
            optimal_length_m: summary.optimal_length_m?,
            fastest_time_s: summary.fastest_time_s?,
            time_ratio: summary.arrival_time_ratio?,
            path_efficiency: summary.path_efficiency?,
        })
    }
}

impl Runner {
    /// Runs `scenario` with `method`, and with the other method as a ghost when `compare`.
    pub fn new(
        scenario: &Scenario,
        method: Method,
        compare: bool,
        controllers: &Controllers,
    ) -> Result<Runner, BindError> {
        let primary = Run::new(scenario, method, controllers)?;
        let ghost = if compare {
            Some(Run::new(scenario, other_method(method), controllers)?)
        } else {
            None
        };
        Ok(Runner {
            primary,
            ghost,
            playing: false,
            speed: Speed::Factor(1.0),
            accumulator: 0.0,
            steps_per_second: 0.0,
            window_steps: 0,
            window_start: None,
            reference: Reference::new(scenario),
        })
    }

    /// L* of the scenario, once a run has ended and the background computation is done
    /// (`None` before, or when no way was found).
    pub fn optimal_length(&self) -> Option<f64> {
        self.reference.length.get().copied().flatten()
    }

    /// Keeps the clock settings of `previous` (play state and speed) after a rebuild.
    pub(crate) fn with_clock_of(mut self, previous: &Runner) -> Runner {
        self.playing = previous.playing;
        self.speed = previous.speed;
        self
    }

    /// Every run, primary first.
    pub fn runs(&self) -> impl Iterator<Item = &Run> {
        std::iter::once(&self.primary).chain(self.ghost.as_ref())
    }

    fn finished(&self) -> bool {
        self.runs().all(|run| run.finished().is_some())
    }

    /// One fixed step of every run (the Step button); returns whether anything moved.
    pub fn step_once(&mut self) -> bool {
        let moved = self.primary.step();
        let ghost_moved = self.ghost.as_mut().is_some_and(Run::step);
        if self
            .runs()
            .any(|run| run.finished() == Some(Outcome::ReachedTarget))
        {
            self.reference.start();
        }
        moved || ghost_moved
    }

    /// Advances by `real_dt` seconds of wall time at the current speed; returns the steps
    /// taken. Stops playing when every run has ended.
    pub fn advance(&mut self, real_dt: f64) -> u64 {
        if !self.playing {
            self.accumulator = 0.0;
            return 0;
        }
        let started = Instant::now();
        let dt = self.primary.sim.config().dt;
        let wanted = match self.speed {
            Speed::Factor(factor) => {
                self.accumulator += real_dt.clamp(0.0, MAX_FRAME_DT) * factor;
                // 1e-9 absorbs rounding: 0.05 s of 0.01 s steps is 5 steps, not 4.
                ((self.accumulator / dt + 1e-9).floor() as u64).min(MAX_STEPS_PER_FRAME)
            }
            Speed::Fastest => MAX_STEPS_PER_FRAME,
        };
        let mut taken = 0;
        while taken < wanted {
            if !self.step_once() {
                break;
            }
            taken += 1;
            // Check the clock every 16 steps: Instant::now is not free.
            if taken % 16 == 0 && started.elapsed() >= STEP_BUDGET {
                break;
            }
        }
        match self.speed {
            Speed::Factor(_) => {
                self.accumulator -= taken as f64 * dt;
                // Whatever could not be done this frame is dropped rather than owed.
                if taken < wanted {
                    self.accumulator = self.accumulator.min(dt);
                }
            }
            Speed::Fastest => self.accumulator = 0.0,
        }
        if self.finished() {
            self.playing = false;
        }
        self.measure(taken);
        taken
    }

    fn measure(&mut self, steps: u64) {
        let now = Instant::now();
        let start = *self.window_start.get_or_insert(now);
        self.window_steps += steps;
        let elapsed = now.duration_since(start).as_secs_f64();
        if elapsed >= 0.5 {
            self.steps_per_second = self.window_steps as f64 / elapsed;
            self.window_steps = 0;
            self.window_start = Some(now);
        }
    }

    /// Measured steps per real second (0 while paused).
    pub fn steps_per_second(&self) -> f64 {
        if self.playing {
            self.steps_per_second
        } else {
            0.0
        }
    }
}

/// The method a compare run puts next to `method`.
pub(crate) fn other_method(method: Method) -> Method {
    match method {
        Method::Proposed | Method::Paper => Method::Baseline,
        Method::Baseline => Method::Proposed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn runner() -> Runner {
        let scenario = match Scenario::load(std::path::Path::new(
            "scenarios/complex_field_deep_trap.ron",
        )) {
            Ok(s) => s,
            Err(e) => panic!("default scenario: {e}"),
        };
        let controllers = match Controllers::defaults() {
            Ok(c) => c,
            Err(e) => panic!("controllers: {e}"),
        };
        match Runner::new(&scenario, Method::Proposed, true, &controllers) {
            Ok(r) => r,
            Err(e) => panic!("runner: {e}"),
        }
    }

    #[test]
    fn steps_follow_real_time_times_speed_whatever_the_frame_rate() {
        let mut r = runner();
        assert_eq!(r.advance(0.05), 0, "paused takes no steps");
        r.playing = true;
        // 1x: 0.5 s of frames of 50 ms and of 25 ms both give 50 steps of 10 ms.
        let coarse: u64 = (0..10).map(|_| r.advance(0.05)).sum();
        let fine: u64 = (0..20).map(|_| r.advance(0.025)).sum();
        assert_eq!((coarse, fine), (50, 50));
        r.speed = Speed::Factor(0.1);
        let slow: u64 = (0..10).map(|_| r.advance(0.05)).sum();
        assert_eq!(slow, 5);
        // Compare mode steps both runs together.
        let ghost_steps = r.ghost.as_ref().map(|g| g.sim.steps());
        assert_eq!(ghost_steps, Some(r.primary.sim.steps()));
        assert_eq!(r.primary.samples.len() as u64, r.primary.sim.steps());
    }

    #[test]
    fn a_finished_run_gets_its_arrival_against_the_fastest_possible() {
        let mut r = runner();
        assert_eq!(r.primary.arrival(Some(10.0)), None, "not finished yet");
        while r.step_once() {}
        // The background reference: wait for it (the complex field takes milliseconds).
        let deadline = Instant::now() + Duration::from_secs(30);
        while r.optimal_length().is_none() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(10));
        }
        let optimal = r.optimal_length();
        let Some(arrival) = r.primary.arrival(optimal) else {
            panic!("the default method reaches the target here, L* {optimal:?}");
        };
        let metrics = r.primary.sim.metrics();
        assert!(arrival.time_ratio > 1.0, "{arrival:?}");
        assert!((arrival.fastest_time_s - arrival.optimal_length_m / 0.5).abs() < 1e-12);
        assert!(
            (arrival.time_ratio * arrival.fastest_time_s - metrics.course_duration).abs() < 1e-9
        );
        assert!(arrival.path_efficiency > 0.0 && arrival.path_efficiency <= 1.01);
        assert!(
            arrival.text().contains("x the fastest"),
            "{}",
            arrival.text()
        );
    }

    #[test]
    fn a_long_frame_counts_as_at_most_max_frame_dt() {
        let mut r = runner();
        r.playing = true;
        let taken = r.advance(5.0);
        assert_eq!(taken, (MAX_FRAME_DT / 0.01).round() as u64);
    }
}
