//! The paper's metrics (Lt, Dc, Ro, N) and the outcome of a run.

use super::navigator::Behaviour;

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
    Collided { obstacle: Option<usize> },
    TimedOut { reason: TimeoutReason },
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
    /// Seconds spent in each behaviour, indexed by [`Behaviour::index`].
    pub time_per_behaviour: [f64; 4],
}

impl Metrics {
    /// Ro = (1/N)Σ|w_k| (rad/s), the paper's rate of oscillations.
    pub fn rate_of_oscillations(&self) -> f64 {
        if self.course_duration > 0.0 { self.total_turning / self.course_duration } else { 0.0 }
    }

    /// Σ|w_k|τ / Lt (rad/m), the turning per metre travelled.
    pub fn turning_per_metre(&self) -> f64 {
        if self.course_length > 0.0 { self.total_turning / self.course_length } else { 0.0 }
    }

    /// Time spent in one behaviour (s).
    pub fn time_in(&self, behaviour: Behaviour) -> f64 {
        self.time_per_behaviour[behaviour.index()]
    }
}
