//! The fuzzy motion controller (paper §3, Fig. 5): B_v, the distance and angle to the current
//! target and the front clearance give the two wheel speeds.
//!
//! The paper's four inputs carry no left/right obstacle information, so the rule base is written
//! for one canonical side (obstacle on the right, avoid by turning left) and mirrored: the side
//! σ is latched when the robot leaves target reaching (paper-spec §4, a proposal).

use std::sync::Arc;

use crate::fuzzy::Engine;
use crate::nav::controllers::{BindError, BoundController};
use crate::sim::{Perception, WheelSpeeds};

/// Input names the motion controller must declare, in the order we feed them.
pub const INPUTS: [&str; 4] = ["behaviour", "d_it", "phi_it_deg", "d_front"];
/// Output names of ω_l and ω_r.
pub const OUTPUTS: [&str; 2] = ["omega_left", "omega_right"];
/// σ is re-chosen when μ_TR(B_v) falls below this.
const TR_RELEASE: f64 = 0.5;
/// A side is nearer than the other only by more than this margin (m).
const SIDE_MARGIN: f64 = 0.05;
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
    target_reaching_term: crate::fuzzy::Term,
    /// The motion engine's OA term on its behaviour input: while avoiding, the side follows the
    /// nearer obstacle.
    obstacle_avoiding_term: crate::fuzzy::Term,
    side: Side,
    previous_mu_tr: f64,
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
        if mu_tr < TR_RELEASE && self.previous_mu_tr >= TR_RELEASE {
            self.side = choose_side(perception, self.side, SIDE_MARGIN);
        } else if self
            .obstacle_avoiding_term
            .shape
            .membership(behaviour_value)
            >= OA_FOLLOW
        {
            // While avoiding, an obstacle clearly nearer on the other side takes over: turning
            // toward it because the side was latched at an earlier obstacle is what sent the
            // robot back the way it came in clutter (a proposal beyond paper-spec §4).
            self.side = match self.side {
                Side::ObstacleRight
                    if perception.d_left < perception.d_right - OA_SWITCH_MARGIN =>
                {
                    Side::ObstacleLeft
                }
                Side::ObstacleLeft if perception.d_right < perception.d_left - OA_SWITCH_MARGIN => {
                    Side::ObstacleRight
                }
                side => side,
            };
        }
        self.previous_mu_tr = mu_tr;

        let sigma = self.side.sign();
        let inputs = [
            behaviour_value,
            perception.d_target,
            sigma * perception.phi_target.to_degrees(),
            perception.d_front,
        ];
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

/// paper-spec §4: the nearer side is the obstacle side; with both sides alike the heading error
/// decides (avoid by turning toward the target); otherwise keep the previous side.
fn choose_side(perception: &Perception, previous: Side, margin: f64) -> Side {
    if perception.d_right < perception.d_left - margin {
        Side::ObstacleRight
    } else if perception.d_left < perception.d_right - margin {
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

impl MotionController {
    /// Carries the latched side over to a re-bound controller (live tuning).
    pub fn restore_side(&mut self, side: Side) {
        self.side = side;
    }
}
