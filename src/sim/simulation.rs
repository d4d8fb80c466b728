//! The fixed-step loop: sense, decide, integrate, check, record.

use glam::DVec2;

use super::navigator::Behaviour;
use super::robot::{Pose, RobotParams, WheelSpeeds};
use super::sonar::{SONAR_COUNT, SonarParams};
use super::world::{Arena, Obstacle};

/// Everything needed to start a run; built from a scenario file. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    pub arena: Arena,
    pub obstacles: Vec<Obstacle>,
    pub robot: RobotParams,
    pub sonar: SonarParams,
    pub start: Pose,
    /// The final target T.
    pub target: DVec2,
    /// τ, the fixed step (s).
    pub dt: f64,
    /// The run ends as TimedOut(TimeLimit) at this simulated time (s).
    pub max_time: f64,
    /// Arrival when the distance from P to T is below this (m).
    pub arrival_radius: f64,
    /// Seeds the simulation's RNG (sonar noise); navigators get their own seed from it.
    pub seed: u64,
}

/// One recorded step: the state after integrating it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// Time at the end of the step (s).
    pub time: f64,
    pub pose: Pose,
    pub speeds: WheelSpeeds,
    /// v (m/s) and w (rad/s) of this step.
    pub linear: f64,
    pub angular: f64,
    /// The readings the decision was based on.
    pub ranges: [f64; SONAR_COUNT],
    pub behaviour: Option<Behaviour>,
    pub behaviour_value: Option<f64>,
    /// The target steered to at this step (the intermediate target G while ESP is active).
    pub current_target: DVec2,
    /// Virtual obstacles the navigator had built by this step.
    pub virtual_obstacles: u32,
}

/// What one call to `Simulation::step` did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepStatus {
    Running,
    /// The run is over (this step or earlier); further steps do nothing.
    Finished(super::metrics::Outcome),
}

#[allow(unused)]
fn _unused(_: RobotParams, _: SonarParams) {}
