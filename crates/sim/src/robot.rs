//! The differential-drive body (paper Eq. 1–3) and its exact arc integration.

use glam::DVec2;

/// Below this |w·dt| the arc step uses the series of sin(x)/x and (1 − cos x)/x: the closed form
/// divides by a vanishing angle and loses the translation to cancellation (shared/PITFALLS.md).
const SERIES_THRESHOLD: f64 = 1e-4;

/// Wraps an angle to (−π, π], the range every heading and heading error is kept in, so that
/// comparisons and fuzzy inputs never see two names for one direction.
pub fn wrap_angle(angle: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    if !angle.is_finite() {
        return angle;
    }
    let mut r = angle.rem_euclid(TAU);
    if r >= TAU {
        // rem_euclid may round up to the divisor itself.
        r = 0.0;
    }
    if r > PI { r - TAU } else { r }
}

/// Where the robot is: the centre P of the wheel axle and the heading θ (rad, CCW from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// P in the world frame (m).
    pub position: DVec2,
    /// θ in radians, kept wrapped to (−π, π].
    pub heading: f64,
}

impl Pose {
    /// A pose with its heading wrapped to (−π, π], so callers cannot create an unwrapped one.
    pub fn new(position: DVec2, heading: f64) -> Self {
        Self {
            position,
            heading: wrap_angle(heading),
        }
    }

    /// The unit vector along the heading, in the world frame.
    pub fn direction(&self) -> DVec2 {
        DVec2::from_angle(self.heading)
    }

    /// Maps a point given in the robot frame (x forward, y left) into the world frame.
    pub fn world_from_robot(&self, point_in_robot: DVec2) -> DVec2 {
        self.position + self.direction().rotate(point_in_robot)
    }

    /// Maps a world point into the robot frame; the inverse of [`Pose::world_from_robot`].
    pub fn robot_from_world(&self, point_in_world: DVec2) -> DVec2 {
        let (sin, cos) = self.heading.sin_cos();
        let d = point_in_world - self.position;
        DVec2::new(cos * d.x + sin * d.y, -sin * d.x + cos * d.y)
    }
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

impl WheelSpeeds {
    /// Both wheels stopped; what a non-finite navigator output is replaced with.
    pub const ZERO: WheelSpeeds = WheelSpeeds {
        left: 0.0,
        right: 0.0,
    };

    /// Named constructor, so call sites read `WheelSpeeds::new(left, right)` in that order.
    pub fn new(left: f64, right: f64) -> Self {
        Self { left, right }
    }

    /// Whether both speeds are finite; the simulation refuses anything else.
    pub fn is_finite(&self) -> bool {
        self.left.is_finite() && self.right.is_finite()
    }

    /// Each wheel clamped to ±`max` independently (what the motors do).
    pub fn clamped(&self, max: f64) -> Self {
        Self {
            left: self.left.clamp(-max, max),
            right: self.right.clamp(-max, max),
        }
    }

    /// Both wheels scaled by one factor so that neither exceeds ±`max`: keeps the turn radius,
    /// which is what a controller that computed (v, w) usually wants.
    pub fn scaled_to_limit(&self, max: f64) -> Self {
        let peak = self.left.abs().max(self.right.abs());
        if peak > max && peak > 0.0 {
            let k = max / peak;
            Self {
                left: self.left * k,
                right: self.right * k,
            }
        } else {
            *self
        }
    }
}

/// Body-frame velocity: v (m/s) along the heading and w (rad/s) about the vertical.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyVelocity {
    /// v (m/s), positive forward.
    pub linear: f64,
    /// w (rad/s), positive counter-clockwise.
    pub angular: f64,
}

impl BodyVelocity {
    /// Paper Eq. (2)–(3): v = R(ω_r + ω_l)/2, w = R(ω_r − ω_l)/(2L).
    pub fn from_wheels(params: &RobotParams, speeds: WheelSpeeds) -> Self {
        let r = params.wheel_radius;
        Self {
            linear: r * (speeds.right + speeds.left) / 2.0,
            angular: r * (speeds.right - speeds.left) / (2.0 * params.half_track),
        }
    }

    /// The inverse of [`BodyVelocity::from_wheels`]: the wheel speeds that give this (v, w),
    /// unclamped (use [`WheelSpeeds::scaled_to_limit`] to respect the motors).
    pub fn wheels_from_body(&self, params: &RobotParams) -> WheelSpeeds {
        let r = params.wheel_radius;
        let l = params.half_track;
        WheelSpeeds {
            left: (self.linear - self.angular * l) / r,
            right: (self.linear + self.angular * l) / r,
        }
    }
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

impl RobotParams {
    /// v_max = R·ω_max, the fastest straight-line speed (m/s).
    pub fn max_linear_speed(&self) -> f64 {
        self.wheel_radius * self.max_wheel_speed
    }

    /// w_max = R·ω_max/L, the fastest spin in place (rad/s).
    pub fn max_angular_speed(&self) -> f64 {
        self.wheel_radius * self.max_wheel_speed / self.half_track
    }
}

impl Default for RobotParams {
    /// paper-spec §1 proposal: R = 0.05, L = 0.15, r_b = 0.20, ω_max = 10 rad/s.
    fn default() -> Self {
        Self {
            wheel_radius: 0.05,
            half_track: 0.15,
            body_radius: 0.20,
            max_wheel_speed: 10.0,
        }
    }
}

/// The robot's state in the simulation: its constants and its pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The constants (wheel radius, half track, body radius, motor limit).
    pub params: RobotParams,
    /// Where the robot is now.
    pub pose: Pose,
}

/// sin(x)/x and (1 − cos x)/x, accurate for every x including 0.
fn arc_factors(x: f64) -> (f64, f64) {
    if x.abs() < SERIES_THRESHOLD {
        let x2 = x * x;
        (1.0 - x2 / 6.0 + x2 * x2 / 120.0, x / 2.0 - x * x2 / 24.0)
    } else {
        let half = (x / 2.0).sin();
        // 1 − cos x = 2 sin²(x/2): no cancellation for small x.
        (x.sin() / x, 2.0 * half * half / x)
    }
}

/// The pose after moving at a constant body velocity for `dt` seconds along the exact arc.
/// x += v·dt·(cosθ·sin(φ)/φ − sinθ·(1−cos φ)/φ), y likewise, θ += φ with φ = w·dt; this equals
/// x += v/w·(sin(θ+φ) − sinθ) but never divides by a small φ.
pub fn integrate_pose(pose: Pose, velocity: BodyVelocity, dt: f64) -> Pose {
    let phi = velocity.angular * dt;
    let (s, c) = arc_factors(phi);
    let (sin, cos) = pose.heading.sin_cos();
    let distance = velocity.linear * dt;
    let delta_in_world = DVec2::new(cos * s - sin * c, sin * s + cos * c) * distance;
    Pose {
        position: pose.position + delta_in_world,
        heading: wrap_angle(pose.heading + phi),
    }
}

impl Robot {
    /// A robot at a pose.
    pub fn new(params: RobotParams, pose: Pose) -> Self {
        Self { params, pose }
    }

    /// The body velocity the given wheel speeds would produce after the motor limits.
    /// Non-finite speeds count as zero, so NaN never reaches the pose.
    pub(crate) fn body_velocity(&self, speeds: WheelSpeeds) -> BodyVelocity {
        let speeds = if speeds.is_finite() {
            speeds
        } else {
            WheelSpeeds::ZERO
        };
        BodyVelocity::from_wheels(&self.params, speeds.clamped(self.params.max_wheel_speed))
    }

    /// Moves the robot for `dt` seconds: each wheel clamped to ±max_wheel_speed, then the exact
    /// arc of Eq. (1) with constant v and w. Returns the (v, w) that was applied.
    pub fn integrate(&mut self, speeds: WheelSpeeds, dt: f64) -> BodyVelocity {
        let velocity = self.body_velocity(speeds);
        self.pose = integrate_pose(self.pose, velocity, dt);
        debug_assert!(self.pose.position.is_finite() && self.pose.heading.is_finite());
        velocity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_and_closed_form_agree_at_the_threshold() {
        for x in [
            SERIES_THRESHOLD * 0.999,
            SERIES_THRESHOLD * 1.001,
            -SERIES_THRESHOLD * 1.001,
        ] {
            let (s, c) = arc_factors(x);
            assert!((s - x.sin() / x).abs() < 1e-15, "sin(x)/x at {x}");
            // (1 − cos x)/x through 2 sin²(x/2)/x, which has no cancellation.
            let half = (x / 2.0).sin();
            assert!(
                (c - 2.0 * half * half / x).abs() < 1e-15,
                "(1 − cos x)/x at {x}"
            );
        }
        assert_eq!(arc_factors(0.0), (1.0, 0.0));
    }
}
