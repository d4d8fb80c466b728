//! The baseline: the fuzzy virtual-targets method (the paper's reference [18], reconstructed in
//! paper-spec §6). A fuzzy controller places a virtual target (VT) near the robot, a virtual
//! force field pulls the robot to it, and a random distance and angle are added to the VT when
//! the robot has not moved for a while. It escapes shallow traps and loops in deep ones.

use std::collections::VecDeque;

use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::controllers::{BindError, BoundController, Controllers};
use crate::perception::{Perception, perceive};
use crate::proposed::Behaviour;
use fuzzynav_sim::robot::wrap_angle;
use fuzzynav_sim::{BodyVelocity, Decision, Mode, NavInput, NavOverlay, Navigator};

/// Input names the VT generator must declare, in the order we feed them.
pub const INPUTS: [&str; 4] = ["d_left", "d_front", "d_right", "phi_target_deg"];

/// The virtual-target generator's input vector in [`INPUTS`] order: the group minima and the
/// heading error in degrees (what the generator and the live explanation share).
pub fn inputs(perception: &Perception) -> [f64; 4] {
    [
        perception.d_left,
        perception.d_front,
        perception.d_right,
        perception.phi_target.to_degrees(),
    ]
}
/// Output names of β (deg) and ρ (m).
pub(crate) const OUTPUTS: [&str; 2] = ["beta_deg", "rho"];

/// Constants of the baseline (paper-spec §6; m, s, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BaselineParams {
    /// A VT closer than this counts as reached.
    pub(crate) reach_tolerance: f64,
    /// A new VT is made at least this often.
    pub(crate) renew_period: f64,
    /// Trapped: moved less than `trap_displacement` over the last `trap_window`.
    pub(crate) trap_window: f64,
    pub(crate) trap_displacement: f64,
    /// Random escape: ρ += U(0, max_extra_distance), β += U(−max_extra_angle, +max_extra_angle).
    pub(crate) max_extra_distance: f64,
    pub(crate) max_extra_angle: f64,
    /// A perturbed VT is held this long unless reached.
    pub(crate) escape_hold: f64,
    /// Repulsion gain and range of the virtual force field.
    pub(crate) repulsion_gain: f64,
    pub(crate) repulsion_range: f64,
    /// Readings below this count as this in the repulsion (no division blow-up).
    pub(crate) repulsion_floor: f64,
    /// Top linear speed (m/s), heading gain (1/s) and turn-rate limit (rad/s).
    pub(crate) max_speed: f64,
    pub heading_gain: f64,
    pub(crate) max_turn_rate: f64,
}

impl Default for BaselineParams {
    fn default() -> Self {
        Self {
            reach_tolerance: 0.1,
            renew_period: 0.5,
            trap_window: 5.0,
            trap_displacement: 0.3,
            max_extra_distance: 0.5,
            max_extra_angle: 45f64.to_radians(),
            escape_hold: 3.0,
            repulsion_gain: 0.15,
            repulsion_range: 1.0,
            repulsion_floor: 0.05,
            max_speed: 0.5,
            heading_gain: 2.0,
            max_turn_rate: 3.3,
        }
    }
}

/// The fuzzy virtual-targets navigator.
#[derive(Debug, Clone)]
pub struct BaselineNavigator {
    params: BaselineParams,
    generator: BoundController,
    rng: Pcg64Mcg,
    virtual_target: Option<DVec2>,
    made_at: f64,
    hold: f64,
    /// (time, position) over the last trap window.
    history: VecDeque<(f64, DVec2)>,
    escapes: u32,
    virtual_targets_made: u64,
    last_perception: Option<Perception>,
}

impl BaselineNavigator {
    /// A baseline navigator; `seed` drives its random escape.
    pub fn new(controllers: &Controllers, seed: u64) -> Result<Self, BindError> {
        Self::with_params(controllers, seed, BaselineParams::default())
    }

    /// A baseline navigator with explicit constants.
    pub(crate) fn with_params(
        controllers: &Controllers,
        seed: u64,
        params: BaselineParams,
    ) -> Result<Self, BindError> {
        Ok(Self {
            params,
            generator: BoundController::bind(
                controllers.virtual_targets.clone(),
                &INPUTS,
                &OUTPUTS,
            )?,
            // Decorrelate from the simulation's own noise stream, which uses the same seed.
            rng: Pcg64Mcg::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15),
            virtual_target: None,
            made_at: f64::NEG_INFINITY,
            hold: params.renew_period,
            history: VecDeque::new(),
            escapes: 0,
            virtual_targets_made: 0,
            last_perception: None,
        })
    }

    /// Swaps the VT generator's definition; the run goes on.
    pub fn set_generator_engine(
        &mut self,
        engine: std::sync::Arc<fuzzynav_fuzzy::Engine>,
    ) -> Result<(), BindError> {
        self.generator = BoundController::bind(engine, &INPUTS, &OUTPUTS)?;
        Ok(())
    }

    /// The VT steered to now, for the unit tests.
    #[cfg(test)]
    fn virtual_target(&self) -> Option<DVec2> {
        self.virtual_target
    }

    /// The last perception (relative to the final target).
    pub fn last_perception(&self) -> Option<&Perception> {
        self.last_perception.as_ref()
    }

    fn trapped(&self, time: f64, position: DVec2) -> bool {
        match self.history.front() {
            Some(&(then, old)) => {
                time - then >= self.params.trap_window - 1e-9
                    && old.distance(position) < self.params.trap_displacement
            }
            None => false,
        }
    }

    fn make_virtual_target(&mut self, input: &NavInput<'_>, perception: &Perception) -> DVec2 {
        let inputs = inputs(perception);
        let mut outputs = [0.0; 2];
        self.generator.evaluate(&inputs, &mut outputs);
        let mut beta = if outputs[0].is_finite() {
            outputs[0].to_radians()
        } else {
            0.0
        };
        let mut rho = if outputs[1].is_finite() {
            outputs[1].max(0.0)
        } else {
            0.3
        };
        self.hold = self.params.renew_period;
        if self.trapped(input.time, input.pose.position) {
            rho += self.rng.random_range(0.0..self.params.max_extra_distance);
            beta += self
                .rng
                .random_range(-self.params.max_extra_angle..self.params.max_extra_angle);
            self.hold = self.params.escape_hold;
            self.escapes += 1;
        }
        self.virtual_targets_made += 1;
        if perception.d_target < rho {
            return input.target;
        }
        let bearing = input.pose.heading + beta;
        input.pose.position + rho * DVec2::from_angle(bearing)
    }
}

impl Navigator for BaselineNavigator {
    fn current_target(&self) -> Option<DVec2> {
        self.virtual_target
    }

    fn active_polyline_count(&self) -> u32 {
        0
    }

    /// The proposed method's behaviours, though the baseline reports no mode (its trail is
    /// grey): the baseline is drawn and tabled beside the method it is compared with, and its
    /// legend keys the same behaviours as that method's, as the paper's figures and every
    /// picture so far do. Its time in each is zero.
    fn modes(&self) -> &'static [Mode] {
        &Behaviour::MODES
    }

    fn name(&self) -> &str {
        "baseline"
    }

    fn decide(&mut self, input: &NavInput<'_>) -> Decision {
        let p = self.params;
        let pose = input.pose;
        let position = pose.position;
        while self
            .history
            .front()
            .is_some_and(|&(then, _)| input.time - then > p.trap_window)
        {
            self.history.pop_front();
        }
        self.history.push_back((input.time, position));

        let perception = perceive(
            input.readings,
            pose,
            input.target,
            input.sonar.params().detection_threshold,
        );
        let renew = match self.virtual_target {
            None => true,
            Some(vt) => {
                vt.distance(position) < p.reach_tolerance || input.time - self.made_at >= self.hold
            }
        };
        if renew {
            let vt = self.make_virtual_target(input, &perception);
            self.virtual_target = Some(vt);
            self.made_at = input.time;
        }
        let vt = self.virtual_target.unwrap_or(input.target);

        // Virtual force field: attraction to the VT, repulsion from each close reading.
        let to_vt = vt - position;
        let distance_to_vt = to_vt.length();
        let mut force = to_vt.normalize_or_zero() * distance_to_vt.min(1.0);
        for (i, &range) in input.readings.ranges.iter().enumerate() {
            if range < p.repulsion_range {
                let direction =
                    DVec2::from_angle(pose.heading + input.sonar.params().mounting_angles[i]);
                let push = p.repulsion_gain
                    * (1.0 / range.max(p.repulsion_floor) - 1.0 / p.repulsion_range);
                force -= push * direction;
            }
        }
        let heading_error = wrap_angle(force.to_angle() - pose.heading);
        let linear =
            p.max_speed.min(distance_to_vt).min(force.length()) * heading_error.cos().max(0.0);
        let angular = (p.heading_gain * heading_error).clamp(-p.max_turn_rate, p.max_turn_rate);
        let speeds = BodyVelocity { linear, angular }.wheels_from_body(input.robot);
        self.last_perception = Some(perception);
        Decision {
            speeds: speeds.scaled_to_limit(input.robot.max_wheel_speed),
            mode: None,
            mode_value: None,
        }
    }

    fn overlay(&self) -> NavOverlay {
        NavOverlay {
            current_target: self.virtual_target,
            ..NavOverlay::default()
        }
    }

    fn escapes(&self) -> u32 {
        self.escapes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_sim::{Pose, SimulationConfig, SonarReadings, SonarRing};

    /// Drives `decide` with the robot pinned in place (as if blocked) for `seconds`.
    fn pinned_escapes(seed: u64, seconds: f64) -> (u32, Vec<DVec2>) {
        let config = SimulationConfig::default();
        let controllers = Controllers::defaults().expect("embedded controllers parse");
        let mut navigator = BaselineNavigator::new(&controllers, seed).expect("binds");
        let sonar = SonarRing::with_body_radius(config.sonar, config.robot.body_radius);
        let pose = Pose::new(DVec2::new(4.0, 4.0), 0.0);
        let readings = SonarReadings::new([3.0; 7]);
        let mut targets = Vec::new();
        let steps = (seconds / config.dt) as u64;
        for step in 0..steps {
            let input = NavInput {
                readings: &readings,
                pose,
                target: config.target,
                time: step as f64 * config.dt,
                dt: config.dt,
                robot: &config.robot,
                sonar: &sonar,
            };
            let decision = navigator.decide(&input);
            assert!(decision.speeds.is_finite());
            if let Some(vt) = navigator.virtual_target()
                && targets.last() != Some(&vt)
            {
                targets.push(vt);
            }
        }
        (navigator.escapes(), targets)
    }

    #[test]
    fn a_robot_that_does_not_move_gets_random_escapes_after_the_trap_window() {
        let (escapes, _) = pinned_escapes(1, 4.9);
        assert_eq!(escapes, 0, "no escape before 5 s without displacement");
        let (escapes, _) = pinned_escapes(1, 12.0);
        assert!(escapes >= 2, "escapes {escapes}");
    }

    #[test]
    fn the_escape_is_seeded() {
        assert_eq!(pinned_escapes(3, 12.0), pinned_escapes(3, 12.0));
        assert_ne!(pinned_escapes(3, 12.0).1, pinned_escapes(4, 12.0).1);
    }
}
