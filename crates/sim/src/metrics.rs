//! The paper's metrics (Lt, Dc, Ro, N) and the outcome of a run.

use super::mode::{MAX_MODES, Mode};

/// Why a run stopped without reaching the target in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeoutReason {
    /// The scenario's time limit ran out.
    TimeLimit,
    /// The robot kept revisiting the same region without progress (trap/loop detection).
    Loop,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// d_T fell below the arrival radius.
    ReachedTarget,
    /// The body disc touched a real obstacle; `obstacle` indexes `World::obstacles()`, or is
    /// `None` for an arena wall.
    Collided {
        obstacle: Option<usize>,
    },
    TimedOut {
        reason: TimeoutReason,
    },
}

/// The metrics of paper-spec §7, accumulated step by step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Metrics {
    /// Lt = Σ|v_k|τ (m).
    pub course_length: f64,
    /// Σ‖p_k − p_{k−1}‖ (m), the geometric length of the trail.
    pub path_length: f64,
    /// Dc = Nτ (s).
    pub course_duration: f64,
    /// N, steps taken.
    pub steps: u64,
    /// Σ|w_k|τ (rad), total turning.
    pub total_turning: f64,
    /// Smallest distance between the body disc's edge and any real obstacle (m).
    pub min_clearance: f64,
    /// Seconds spent in each of the navigator's modes, indexed by [`Mode::index`] (steps
    /// without a mode count nowhere).
    pub time_per_mode: [f64; MAX_MODES],
}

impl Metrics {
    /// Ro = (1/N)Σ|w_k| (rad/s), the paper's rate of oscillations.
    pub fn rate_of_oscillations(&self) -> f64 {
        if self.course_duration > 0.0 {
            self.total_turning / self.course_duration
        } else {
            0.0
        }
    }

    /// Σ|w_k|τ / Lt (rad/m), the turning per metre travelled.
    pub fn turning_per_metre(&self) -> f64 {
        if self.course_length > 0.0 {
            self.total_turning / self.course_length
        } else {
            0.0
        }
    }

    /// Time spent in one mode (s).
    pub fn time_in(&self, mode: Mode) -> f64 {
        self.time_per_mode[mode.index()]
    }
}

/// What one step contributes to the metrics; built by the simulation, or by hand in tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSample {
    /// v_k (m/s).
    pub linear: f64,
    /// w_k (rad/s).
    pub angular: f64,
    /// The time the step actually lasted (s): τ, or less when a collision cut it short.
    pub duration: f64,
    /// The geometric displacement of P during the step (m).
    pub displacement: f64,
    /// Clearance of the body disc after the step (m).
    pub clearance: f64,
    /// The mode the navigator reported, if any, to attribute the time to.
    pub mode: Option<Mode>,
}

impl Metrics {
    /// Metrics before the first step, with the clearance of the start pose.
    pub(crate) fn starting_at(clearance: f64) -> Self {
        Self {
            min_clearance: clearance,
            ..Self::default()
        }
    }

    /// Adds one step: N += 1, Lt += |v|·duration, path += displacement, Σ|w|·duration,
    /// Dc = N·τ (`dt`, so it does not drift with summation), clearance minimum and the time in
    /// the step's mode.
    pub(crate) fn record_step(&mut self, sample: &StepSample, dt: f64) {
        debug_assert!(sample.linear.is_finite() && sample.angular.is_finite());
        self.steps += 1;
        self.course_length += sample.linear.abs() * sample.duration;
        self.path_length += sample.displacement;
        self.total_turning += sample.angular.abs() * sample.duration;
        self.course_duration = self.steps as f64 * dt;
        self.min_clearance = self.min_clearance.min(sample.clearance);
        if let Some(mode) = sample.mode {
            self.time_per_mode[mode.index()] += sample.duration;
        }
    }
}
