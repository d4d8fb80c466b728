//! A reference navigator for testing and benchmarking the core: steer straight at the target
//! with a proportional heading controller, slowing down when the front sonars see something.
//! It is a fixture, not the product; it avoids nothing and gets stuck behind obstacles.

use super::navigator::{Decision, NavInput, NavOverlay, Navigator};
use super::robot::{BodyVelocity, wrap_angle};

/// Go to the goal: w = gain·φ_t, v = v_max·max(0, cos φ_t)·slowdown(d_F).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoToGoal {
    /// w per radian of heading error (1/s).
    pub heading_gain: f64,
    /// Front clearance (m) below which the robot starts slowing down.
    pub(crate) slowdown_distance: f64,
    /// Front clearance (m) at which the robot stops advancing.
    pub(crate) stop_distance: f64,
}

impl Default for GoToGoal {
    /// Gain 2/s, slowing from 1.0 m down to a stop at 0.3 m.
    fn default() -> Self {
        Self {
            heading_gain: 2.0,
            slowdown_distance: 1.0,
            stop_distance: 0.3,
        }
    }
}

impl Navigator for GoToGoal {
    fn name(&self) -> &str {
        "go-to-goal"
    }

    fn decide(&mut self, input: &NavInput<'_>) -> Decision {
        // φ_t, the target's bearing relative to the heading, and d_F, the front group's minimum
        // (sensors 3–5).
        let to_target = input.target - input.pose.position;
        let phi_target = wrap_angle(to_target.y.atan2(to_target.x) - input.pose.heading);
        let d_front = input.readings.min_of(2, 4);
        let robot = input.robot;
        let span = (self.slowdown_distance - self.stop_distance).max(1e-6);
        let slowdown = ((d_front - self.stop_distance) / span).clamp(0.0, 1.0);
        let linear = robot.max_linear_speed() * phi_target.cos().max(0.0) * slowdown;
        let max_turn = robot.max_angular_speed();
        let angular = (self.heading_gain * phi_target).clamp(-max_turn, max_turn);
        let speeds = BodyVelocity { linear, angular }
            .wheels_from_body(robot)
            .scaled_to_limit(robot.max_wheel_speed);
        Decision {
            speeds,
            mode: None,
            mode_value: None,
        }
    }

    fn overlay(&self) -> NavOverlay {
        NavOverlay::default()
    }
}
