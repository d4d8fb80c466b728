//! The differential-drive body (paper Eq. 1–3) and its exact arc integration.

use glam::DVec2;

/// Where the robot is: the centre P of the wheel axle and the heading θ (rad, CCW from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: DVec2,
    /// θ in radians, kept wrapped to (−π, π].
    pub heading: f64,
}

/// Wheel angular speeds in rad/s. A named pair so left and right can never be swapped or read
/// as (v, ω) by accident (see shared/PITFALLS.md).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSpeeds {
    /// ω_l, rad/s.
    pub left: f64,
    /// ω_r, rad/s.
    pub right: f64,
}

/// Body-frame velocity: v (m/s) along the heading and w (rad/s) about the vertical.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyVelocity {
    pub linear: f64,
    pub angular: f64,
}

/// The physical constants of the robot; SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotParams {
    /// R, wheel radius (m).
    pub wheel_radius: f64,
    /// L, distance from P to each wheel, i.e. half the track (m).
    pub half_track: f64,
    /// r_b, radius of the disc used for collision and drawing (m).
    pub body_radius: f64,
    /// |ω_l|, |ω_r| ≤ this (rad/s).
    pub max_wheel_speed: f64,
}

impl Default for RobotParams {
    /// paper-spec §1 proposal: R = 0.05, L = 0.15, r_b = 0.20, ω_max = 10 rad/s.
    fn default() -> Self {
        Self { wheel_radius: 0.05, half_track: 0.15, body_radius: 0.20, max_wheel_speed: 10.0 }
    }
}

/// The robot's state in the simulation: its constants and its pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub params: RobotParams,
    pub pose: Pose,
}
