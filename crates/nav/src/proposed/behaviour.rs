//! The paper's four behaviours and the fuzzy behaviour controller (paper §3, Fig. 4) that picks
//! among them: sonar group counts and the heading error select one behaviour value B_v on a
//! single normalised universe.

use std::sync::Arc;

use crate::controllers::{BindError, BoundController};
use crate::perception::Perception;
use fuzzynav_fuzzy::Engine;
use fuzzynav_sim::Mode;

/// The four reactive behaviours of the paper. The simulation sees them only as the opaque
/// [`Mode`] labels of [`Behaviour::MODES`] (what the proposed navigator declares), so metrics,
/// traces and trails carry them without the simulation knowing the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Behaviour {
    /// TR: head for the current target.
    TargetReaching,
    /// WF: keep a wall on one side.
    WallFollowing,
    /// OA: turn away from what is in front.
    ObstacleAvoiding,
    /// ESP: the robot is in a concave trap; the virtual obstacle algorithm is in charge.
    EmergencyPreventing,
}

impl Behaviour {
    /// All behaviours in severity order (the order of the B_v universe).
    pub const ALL: [Behaviour; 4] = [
        Behaviour::TargetReaching,
        Behaviour::WallFollowing,
        Behaviour::ObstacleAvoiding,
        Behaviour::EmergencyPreventing,
    ];

    /// The behaviours as the simulation's mode labels, index `i` for `ALL[i]`, tagged with the
    /// paper's abbreviations (TR, WF, OA, ESP) that tables, traces and legends print. The index
    /// also picks each one's colour in `render::palette::MODE_COLORS` (TR blue, WF green, OA
    /// orange, ESP red).
    pub const MODES: [Mode; 4] = [
        Mode::new(0, "TR"),
        Mode::new(1, "WF"),
        Mode::new(2, "OA"),
        Mode::new(3, "ESP"),
    ];

    /// Index into [`Behaviour::ALL`], for per-behaviour arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The label the simulation records for this behaviour.
    pub fn mode(self) -> Mode {
        Self::MODES[self.index()]
    }
}

/// Input names the behaviour controller must declare, in the order we feed them.
pub const INPUTS: [&str; 4] = ["n_left", "n_front", "n_right", "phi_target_deg"];

/// The behaviour controller's input vector in [`INPUTS`] order: the three sonar-group counts
/// and the heading error in degrees (what the controller and the live explanation share).
pub fn inputs(perception: &Perception) -> [f64; 4] {
    [
        perception.n_left as f64,
        perception.n_front as f64,
        perception.n_right as f64,
        perception.phi_target.to_degrees(),
    ]
}
/// Output name of B_v.
pub(crate) const OUTPUT: &str = "behaviour";

/// Centres of TR, WF, OA, ESP on the B_v universe (paper-spec §3, severity order).
pub(crate) const CENTRES: [f64; 4] = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];

/// The behaviour controller bound to its engine.
#[derive(Debug, Clone)]
pub struct BehaviourController {
    bound: BoundController,
}

impl BehaviourController {
    /// Binds a behaviour engine (the embedded default or a tuned one).
    pub fn new(engine: Arc<Engine>) -> Result<Self, BindError> {
        Ok(Self {
            bound: BoundController::bind(engine, &INPUTS, &[OUTPUT])?,
        })
    }

    /// The bound definition.
    pub fn engine(&self) -> &Arc<Engine> {
        self.bound.engine()
    }

    /// B_v for this perception. When no rule fires (only possible with a tuned rule base that
    /// leaves a gap) the engine's default is NaN; we then fall back to target reaching (0),
    /// the behaviour that needs no obstacle information.
    pub fn evaluate(&mut self, perception: &Perception) -> f64 {
        let inputs = inputs(perception);
        let mut output = [0.0];
        self.bound.evaluate(&inputs, &mut output);
        if output[0].is_finite() {
            output[0].clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The behaviour whose centre is nearest to B_v: the label used in the trace and the legend.
pub fn dominant_behaviour(behaviour_value: f64) -> Behaviour {
    let mut best = Behaviour::TargetReaching;
    let mut best_distance = f64::INFINITY;
    for (behaviour, centre) in Behaviour::ALL.into_iter().zip(CENTRES) {
        let distance = (behaviour_value - centre).abs();
        if distance < best_distance {
            best = behaviour;
            best_distance = distance;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The labels the trace, the metrics and the trail colours carry are the behaviours in
    /// B_v order (the index picks the trail colour), with the paper's abbreviations.
    #[test]
    fn every_behaviour_is_labelled_by_its_position_and_abbreviation() {
        for (i, behaviour) in Behaviour::ALL.into_iter().enumerate() {
            assert_eq!(behaviour.mode().index(), i);
            assert_eq!(behaviour.mode(), Behaviour::MODES[i]);
        }
        let tags = Behaviour::ALL.map(|b| b.mode().abbreviation());
        assert_eq!(tags, ["TR", "WF", "OA", "ESP"]);
    }
}
