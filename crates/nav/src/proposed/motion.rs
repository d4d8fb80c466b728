//! The fuzzy motion controller (paper §3, Fig. 5): B_v, the distance and angle to the current
//! target and the front clearance give the two wheel speeds.
//!
//! The paper's four inputs carry no left/right obstacle information, so the rule base is written
//! for one canonical side (obstacle on the right, avoid by turning left) and mirrored: the side
//! σ is latched when the robot leaves target reaching (paper-spec §4, a proposal).

use std::sync::Arc;

use crate::controllers::{BindError, BoundController};
use crate::perception::Perception;
use fuzzynav_fuzzy::Engine;
use fuzzynav_sim::WheelSpeeds;

/// Input names the motion controller must declare, in the order we feed them.
pub const INPUTS: [&str; 4] = ["behaviour", "d_it", "phi_it_deg", "d_front"];

/// The motion controller's input vector in [`INPUTS`] order: B_v, the distance to the current
/// target, the heading error mirrored by the side latch (degrees), the front clearance. One
/// function, so the window's live explanation sees exactly what the controller saw.
pub fn inputs(behaviour_value: f64, perception: &Perception, side: Side) -> [f64; 4] {
    [
        behaviour_value,
        perception.d_target,
        side.sign() * perception.phi_target.to_degrees(),
        perception.d_front,
    ]
}
/// Output names of ω_l and ω_r.
pub(crate) const OUTPUTS: [&str; 2] = ["omega_left", "omega_right"];
/// σ is re-chosen when μ_TR(B_v) falls below this.
const TR_RELEASE: f64 = 0.5;
/// A side is nearer than the other only by more than this margin (m).
const SIDE_MARGIN: f64 = 0.05;
/// A side reading below this (m) is close: the robot turns away from it whatever the rest
/// of the ring shows.
const CLOSE_SIDE: f64 = 0.6;
/// One side is more open than the other when its readings sum to this much more (m).
const OPEN_MARGIN: f64 = 0.5;
/// While μ_OA(B_v) is at least this, the side follows the nearer obstacle...
const OA_FOLLOW: f64 = 0.5;
/// ... once it is nearer by more than this margin (m).
const OA_SWITCH_MARGIN: f64 = 0.15;
/// Below this |φ_it| the heading error does not choose a side (rad).
const PHI_DEADBAND: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Which side the rule base treats as the obstacle side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// σ = +1: the canonical side, obstacle on the right, avoid by turning left.
    ObstacleRight,
    /// σ = −1: mirrored.
    ObstacleLeft,
}

impl Side {
    fn sign(self) -> f64 {
        match self {
            Side::ObstacleRight => 1.0,
            Side::ObstacleLeft => -1.0,
        }
    }
}

/// The motion controller bound to its engine, with the σ latch.
#[derive(Debug, Clone)]
pub struct MotionController {
    bound: BoundController,
    /// The motion engine's TR term on its behaviour input, for the latch.
    target_reaching_term: fuzzynav_fuzzy::Term,
    /// The motion engine's OA term on its behaviour input: while avoiding, the side follows the
    /// nearer obstacle.
    obstacle_avoiding_term: fuzzynav_fuzzy::Term,
    side: Side,
    previous_mu_tr: f64,
    previous_mu_oa: f64,
}

impl MotionController {
    /// Binds a motion engine; it must have a `TR` term on its `behaviour` input.
    pub fn new(engine: Arc<Engine>) -> Result<Self, BindError> {
        let bound = BoundController::bind(engine.clone(), &INPUTS, &OUTPUTS)?;
        let behaviour_index =
            engine
                .input_index(INPUTS[0])
                .ok_or_else(|| BindError::MissingInput {
                    engine: engine.name().to_string(),
                    name: INPUTS[0].to_string(),
                })?;
        let term = |name: &str| {
            engine.inputs()[behaviour_index]
                .terms()
                .iter()
                .find(|term| term.name == name)
                .cloned()
                .ok_or_else(|| BindError::MissingInput {
                    engine: engine.name().to_string(),
                    name: format!("behaviour (term {name})"),
                })
        };
        Ok(Self {
            bound,
            target_reaching_term: term("TR")?,
            obstacle_avoiding_term: term("OA")?,
            side: Side::ObstacleRight,
            previous_mu_tr: 1.0,
            previous_mu_oa: 0.0,
        })
    }

    /// The bound definition.
    pub fn engine(&self) -> &Arc<Engine> {
        self.bound.engine()
    }

    /// The latched side.
    pub fn side(&self) -> Side {
        self.side
    }

    /// Wheel speeds for B_v and a perception relative to the current target.
    pub fn evaluate(&mut self, behaviour_value: f64, perception: &Perception) -> WheelSpeeds {
        let mu_tr = self.target_reaching_term.shape.membership(behaviour_value);
        let mu_oa = self
            .obstacle_avoiding_term
            .shape
            .membership(behaviour_value);
        // The side is chosen afresh when target reaching lets go (paper-spec §4) and, beyond
        // the spec, each time obstacle avoiding sets in: a new obstacle ahead is a new choice,
        // and the side latched at the previous one sent the robot the long way round the next
        // (north of the last block in the complex field).
        let oa_onset = mu_oa >= OA_FOLLOW && self.previous_mu_oa < OA_FOLLOW;
        if (mu_tr < TR_RELEASE && self.previous_mu_tr >= TR_RELEASE) || oa_onset {
            self.side = choose_side(perception, self.side, SIDE_MARGIN);
        } else if mu_oa >= OA_FOLLOW {
            // While avoiding, an obstacle clearly nearer on the other side takes over: turning
            // toward it because the side was latched at an earlier obstacle is what sent the
            // robot back the way it came in clutter (a proposal beyond paper-spec §4).
            // Unless that obstacle is still some way off on the more open side: then it is the
            // end of the obstacle being avoided, and turning away from it would go the long way.
            let (open_left, open_right) = openness(perception);
            let (d_left, d_right) = (perception.d_left, perception.d_right);
            self.side = match self.side {
                Side::ObstacleRight
                    if d_left < d_right - OA_SWITCH_MARGIN
                        && (d_left < CLOSE_SIDE || open_left <= open_right) =>
                {
                    Side::ObstacleLeft
                }
                Side::ObstacleLeft
                    if d_right < d_left - OA_SWITCH_MARGIN
                        && (d_right < CLOSE_SIDE || open_right <= open_left) =>
                {
                    Side::ObstacleRight
                }
                side => side,
            };
        }
        self.previous_mu_tr = mu_tr;
        self.previous_mu_oa = mu_oa;

        let inputs = inputs(behaviour_value, perception, self.side);
        let mut outputs = [0.0; 2];
        self.bound.evaluate(&inputs, &mut outputs);
        let [first, second] = outputs.map(|w| if w.is_finite() { w } else { 0.0 });
        match self.side {
            Side::ObstacleRight => WheelSpeeds {
                left: first,
                right: second,
            },
            Side::ObstacleLeft => WheelSpeeds {
                left: second,
                right: first,
            },
        }
    }
}

/// paper-spec §4 chooses the nearer side as the obstacle side, with the heading error as the
/// tie-break. We keep that when an obstacle is close on one side (turning away from it is what
/// keeps the robot safe), but when neither side is close the sum of each side's readings
/// decides: the robot turns toward the side that is more open. Facing a bar end-on, the nearer
/// side is often the bar's short end, and turning away from it sent the robot along the bar's
/// whole length and back in the complex field (a proposal beyond the spec).
fn choose_side(perception: &Perception, previous: Side, margin: f64) -> Side {
    let (d_left, d_right) = (perception.d_left, perception.d_right);
    let close = d_left.min(d_right) < CLOSE_SIDE;
    let (open_left, open_right) = openness(perception);
    if close && d_right < d_left - margin {
        Side::ObstacleRight
    } else if close && d_left < d_right - margin {
        Side::ObstacleLeft
    } else if open_left > open_right + OPEN_MARGIN {
        Side::ObstacleRight
    } else if open_right > open_left + OPEN_MARGIN {
        Side::ObstacleLeft
    } else if d_right < d_left - margin {
        Side::ObstacleRight
    } else if d_left < d_right - margin {
        Side::ObstacleLeft
    } else if perception.phi_target.abs() > PHI_DEADBAND {
        if perception.phi_target > 0.0 {
            Side::ObstacleRight
        } else {
            Side::ObstacleLeft
        }
    } else {
        previous
    }
}

/// The summed readings of the left group (sensors 1–3) and the right group (5–7): how much
/// free space each side has in sonar range.
fn openness(perception: &Perception) -> (f64, f64) {
    let sum =
        |range: std::ops::RangeInclusive<usize>| -> f64 { perception.ranges[range].iter().sum() };
    (sum(0..=2), sum(4..=6))
}

impl MotionController {
    /// Carries the latch (side, and the memberships its onsets are measured against) over
    /// from the controller this one replaces (live tuning), so a re-bound controller does not
    /// re-choose the side mid-manoeuvre.
    pub(crate) fn take_latch_from(&mut self, previous: &MotionController) {
        self.side = previous.side;
        self.previous_mu_tr = previous.previous_mu_tr;
        self.previous_mu_oa = previous.previous_mu_oa;
    }
}

#[cfg(test)]
mod tests {
    use glam::DVec2;

    use super::*;
    use fuzzynav_sim::{Pose, SonarReadings};

    /// The perception at the origin, heading east, with the target at `target_deg` from the
    /// heading, 5 m away.
    fn perception(ranges: [f64; 7], target_deg: f64) -> Perception {
        let target = 5.0 * DVec2::from_angle(target_deg.to_radians());
        Perception::new(
            &SonarReadings::new(ranges),
            1.1,
            Pose::new(DVec2::ZERO, 0.0),
            target,
        )
    }

    #[test]
    fn a_close_obstacle_is_turned_away_from_whatever_is_open() {
        // Sensor 3 (left front) at 0.5 m; the right side has more obstacles, but farther.
        let p = perception([3.0, 3.0, 0.5, 1.0, 1.0, 1.2, 1.2], 0.0);
        assert_eq!(
            choose_side(&p, Side::ObstacleRight, SIDE_MARGIN),
            Side::ObstacleLeft
        );
    }

    #[test]
    fn a_bar_end_on_is_passed_on_its_open_side() {
        // The complex field in front of OBS2: the bar's top end is nearest on the left (sensor
        // 3), but the left is open beyond it and the bar runs on along the right.
        let p = perception([2.87, 2.75, 1.10, 1.10, 1.32, 2.34, 2.34], 0.0);
        assert!(
            p.d_left < p.d_right - SIDE_MARGIN,
            "the spec rule would pick the left"
        );
        // Obstacle right: turn left, over the bar's short end.
        assert_eq!(
            choose_side(&p, Side::ObstacleLeft, SIDE_MARGIN),
            Side::ObstacleRight
        );
    }

    #[test]
    fn alike_sides_fall_back_to_the_nearer_side_then_the_heading_error() {
        let nearer_right = perception([2.0, 2.0, 2.0, 1.0, 1.8, 2.0, 2.0], 0.0);
        assert_eq!(
            choose_side(&nearer_right, Side::ObstacleLeft, SIDE_MARGIN),
            Side::ObstacleRight
        );
        let symmetric = [2.0, 2.0, 2.0, 1.0, 2.0, 2.0, 2.0];
        // Target to the left (φ > 0): obstacle taken as on the right, avoid by turning left.
        let left = perception(symmetric, 30.0);
        assert_eq!(
            choose_side(&left, Side::ObstacleLeft, SIDE_MARGIN),
            Side::ObstacleRight
        );
        let right = perception(symmetric, -30.0);
        assert_eq!(
            choose_side(&right, Side::ObstacleRight, SIDE_MARGIN),
            Side::ObstacleLeft
        );
        // Straight ahead: keep the previous side.
        let ahead = perception(symmetric, 0.0);
        assert_eq!(
            choose_side(&ahead, Side::ObstacleLeft, SIDE_MARGIN),
            Side::ObstacleLeft
        );
        assert_eq!(
            choose_side(&ahead, Side::ObstacleRight, SIDE_MARGIN),
            Side::ObstacleRight
        );
    }
}
