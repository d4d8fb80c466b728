//! The paper's method: a fuzzy behaviour controller and a fuzzy motion controller, with the
//! virtual obstacle algorithm behind the emergency situation preventing behaviour.

pub mod behaviour;
pub mod echoes;
pub(crate) mod guidance;
pub mod motion;
pub(crate) mod safety;
pub(crate) mod sightings;
pub(crate) mod unstick;
pub(crate) mod virtual_obstacle;

use std::sync::Arc;

use glam::DVec2;

pub use behaviour::{Behaviour, BehaviourController, dominant_behaviour};
pub use guidance::{Guidance, GuidanceParams, Heading};
pub use motion::{MotionController, Side};
pub use safety::SafetyParams;
pub use virtual_obstacle::{
    Episode, Mouth, VirtualObstacle, VirtualObstacleAlgorithm, VirtualObstacleParams,
};

use crate::controllers::{BindError, Controllers};
use crate::perception::{Perception, perceive_with_hysteresis, way_open_with_memory};
use crate::ring::RingFrame;
use fuzzynav_fuzzy::Engine;
use fuzzynav_sim::robot::wrap_angle;
use fuzzynav_sim::{
    Decision, Mode, NavInput, NavOverlay, Navigator, OverlayCell, OverlayPolyline, Pose,
    SonarReadings, SonarRing,
};

/// How far (m) past the sensing threshold a sensor that sensed an obstacle keeps sensing it,
/// so a reading hovering at d_th does not toggle the behaviour every step (see
/// [`perceive_with_hysteresis`]). 0.1 m: 0.05 left some toggling in the complex field's deep
/// trap; 0.2 m made the robot hug the deep U's arm longer.
pub(crate) const SENSING_HYSTERESIS: f64 = 0.1;

/// Which parts of the method run: the paper's own (behaviour and motion controllers, virtual
/// obstacle algorithm) always; the memory-guided intermediate targets and the emergency layer
/// only in the default configuration (docs/method.md says why each was added).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ProposedConfig {
    pub virtual_obstacles: VirtualObstacleParams,
    /// Intermediate targets from a route through the remembered readings; `None` in the
    /// paper's variant.
    pub(crate) guidance: Option<GuidanceParams>,
    /// The layer that keeps the body off what the sonars see; `None` in the paper's variant.
    pub safety: Option<SafetyParams>,
    /// Leave a wall once the way to the current target opens
    /// ([`crate::perception::way_open_toward_target`]); off in the paper's variant.
    pub(crate) leave_when_open: bool,
}

impl ProposedConfig {
    /// The paper's method as the specification reconstructs it (with the departures
    /// docs/method.md lists): what README's reproduction table was measured with.
    pub fn paper() -> Self {
        Self {
            virtual_obstacles: VirtualObstacleParams::default(),
            guidance: None,
            safety: None,
            leave_when_open: false,
        }
    }
}

impl Default for ProposedConfig {
    /// The paper's method with memory-guided intermediate targets and the emergency layer.
    fn default() -> Self {
        Self {
            virtual_obstacles: VirtualObstacleParams::default(),
            guidance: Some(GuidanceParams::default()),
            safety: Some(SafetyParams::default()),
            leave_when_open: true,
        }
    }
}

/// How far off the heading (rad) d_F also looks toward the current target: 23°, inside the
/// three front cones, so the second look is at ground the ring sees.
const D_FRONT_LOOK: f64 = 0.4;

/// With wall leaving on, a current target farther off the heading than this (rad), behind
/// the sonar field, is turned to on the spot: the counts are cleared so the behaviour
/// controller chooses target reaching, whose rules for a target behind spin the robot. A disc
/// turning in place sweeps nothing, and in a corridor as narrow as 1 m the obstacle-avoiding
/// rules otherwise swung the robot left and right without ever completing the turn...
const TURN_AROUND_START: f64 = 105.0 * std::f64::consts::PI / 180.0;
/// ... until the target is this close to the heading (rad).
const TURN_AROUND_END: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// The remembered way to G may be at most this factor of the straight distance...
const G_DETOUR_FACTOR: f64 = 2.0;
/// ... plus this much (m).
const G_DETOUR_SLACK: f64 = 2.0;

/// The remembered way to the target through G may cost at most this factor of memory's own
/// way to the target...
const VIA_G_FACTOR: f64 = 1.2;
/// ... plus this much (m).
const VIA_G_SLACK: f64 = 1.0;

/// A virtual obstacle may lengthen the remembered way to the target by at most this factor...
const VO_DETOUR_FACTOR: f64 = 1.2;
/// ... plus this much (m).
const VO_DETOUR_SLACK: f64 = 1.0;

/// Fuzzy behaviour control + virtual obstacle navigation (the proposed method).
#[derive(Debug, Clone)]
pub struct ProposedNavigator {
    behaviour: BehaviourController,
    motion: MotionController,
    virtual_obstacles: VirtualObstacleAlgorithm,
    guidance: Option<Guidance>,
    safety: Option<SafetyParams>,
    leave_when_open: bool,
    /// Turning on the spot toward a target behind (see [`TURN_AROUND_START`]).
    turning_around: bool,
    /// The emergency layer's turn on the spot, kept from step to step.
    spin: safety::SpinLatch,
    /// Near echoes the ring has lost sight of, for the emergency layer.
    recent_echoes: echoes::RecentEchoes,
    /// Where the cones have shown nothing is, finely, for the emergency layer.
    sightings: sightings::FreeSightings,
    /// Drives the robot off a spot it has stood on for seconds (with the emergency layer).
    unstick: unstick::Unstick,
    /// The sonar ring's geometry, from the first step's ring.
    ring: Option<RingFrame>,
    /// The target the controllers steered to at the last step (the end of a drive off the
    /// spot while one is under way).
    steering_target: Option<DVec2>,
    /// B_v of the previous step (the trigger looks one step back, paper-spec §5); also what
    /// the panels show as the last behaviour value.
    previous_behaviour_value: f64,
    /// The last perception (relative to the current target), for the panels.
    last_perception: Option<Perception>,
}

impl ProposedNavigator {
    /// Memory's occupied cells as display squares (none without guidance).
    fn remembered_cells(&self) -> Vec<OverlayCell> {
        let Some(memory) = self.guidance.as_ref().and_then(Guidance::memory) else {
            return Vec::new();
        };
        let size = memory.params().cell;
        memory
            .occupied_cells()
            .map(|(center, certain)| OverlayCell {
                center,
                size,
                certain,
            })
            .collect()
    }

    /// A navigator with the given controller definitions in the default configuration.
    pub fn new(controllers: &Controllers) -> Result<Self, BindError> {
        Self::with_config(controllers, ProposedConfig::default())
    }

    /// The paper's variant ([`ProposedConfig::paper`]).
    pub fn paper(controllers: &Controllers) -> Result<Self, BindError> {
        Self::with_config(controllers, ProposedConfig::paper())
    }

    /// A navigator with an explicit configuration.
    pub(crate) fn with_config(
        controllers: &Controllers,
        config: ProposedConfig,
    ) -> Result<Self, BindError> {
        Ok(Self {
            behaviour: BehaviourController::new(controllers.behaviour.clone())?,
            motion: MotionController::new(controllers.motion.clone())?,
            virtual_obstacles: VirtualObstacleAlgorithm::new(config.virtual_obstacles),
            guidance: config.guidance.map(Guidance::new),
            safety: config.safety,
            leave_when_open: config.leave_when_open,
            turning_around: false,
            spin: safety::SpinLatch::default(),
            recent_echoes: echoes::RecentEchoes::default(),
            sightings: sightings::FreeSightings::default(),
            unstick: unstick::Unstick::default(),
            ring: None,
            steering_target: None,
            previous_behaviour_value: 0.0,
            last_perception: None,
        })
    }

    /// Swaps the behaviour controller's definition; the run goes on with the same memory.
    pub fn set_behaviour_engine(&mut self, engine: Arc<Engine>) -> Result<(), BindError> {
        self.behaviour = BehaviourController::new(engine)?;
        Ok(())
    }

    /// Swaps the motion controller's definition, keeping the latched side.
    pub fn set_motion_engine(&mut self, engine: Arc<Engine>) -> Result<(), BindError> {
        let mut motion = MotionController::new(engine)?;
        motion.take_latch_from(&self.motion);
        self.motion = motion;
        Ok(())
    }

    /// The last perception the controllers saw.
    pub fn last_perception(&self) -> Option<&Perception> {
        self.last_perception.as_ref()
    }

    /// The behaviour value of the last step.
    pub fn last_behaviour_value(&self) -> f64 {
        self.previous_behaviour_value
    }

    /// The latched side of the motion controller.
    pub fn side(&self) -> Side {
        self.motion.side()
    }

    /// The current target given the final one.
    pub fn current_target(&self, final_target: DVec2) -> DVec2 {
        self.steering_target.unwrap_or(final_target)
    }
}

impl Navigator for ProposedNavigator {
    fn current_target(&self) -> Option<DVec2> {
        self.steering_target
    }

    fn active_polyline_count(&self) -> u32 {
        self.virtual_obstacles.active_count() as u32
    }

    fn modes(&self) -> &'static [Mode] {
        &Behaviour::MODES
    }

    fn name(&self) -> &str {
        "proposed"
    }

    fn decide(&mut self, input: &NavInput<'_>) -> Decision {
        let pose = input.pose;
        let body_radius = input.robot.body_radius;
        // 1. Sense: the real readings plus a virtual sonar pass over the active obstacles.
        let mut readings = *input.readings;
        let segments = self.virtual_obstacles.active_segments();
        if !segments.is_empty() {
            let virtual_ranges = input.sonar.read_segments(segments, pose);
            for (range, virtual_range) in readings.ranges.iter_mut().zip(virtual_ranges) {
                *range = range.min(virtual_range);
            }
        }
        // 2. Memory of hits.
        self.virtual_obstacles
            .remember(pose, &readings, input.sonar);
        // 3. The open episode.
        let active_before = self.virtual_obstacles.active_count();
        self.virtual_obstacles
            .update_episode(pose.position, input.time, body_radius);
        if self.virtual_obstacles.active_count() > active_before {
            self.admit_virtual_obstacle(pose.position, input.target);
        }
        // 4. The trigger, on the previous step's behaviour value.
        let way_ahead = reading_toward(&readings, input.sonar, pose, input.target);
        let started = self.virtual_obstacles.consider_trigger(
            self.previous_behaviour_value,
            way_ahead,
            pose.position,
            input.target,
            input.time,
            body_radius,
        );
        if started {
            self.check_goal_reachable(pose.position, input.target, input.time);
        }
        // 5. Controllers on the current target: G during an episode, otherwise the target;
        //    with guidance, a point along the route to it when memory closes the straight way.
        let goal = self.virtual_obstacles.current_target(input.target);
        let current_target = match self.guidance.as_mut() {
            Some(guidance) => match guidance.update(pose, input.time, goal, &readings, input.sonar)
            {
                Heading::Route(point) => point,
                Heading::Direct | Heading::NoRoute => goal,
            },
            None => goal,
        };
        self.steering_target = (current_target != input.target).then_some(current_target);
        let previous_senses = self
            .last_perception
            .map_or([false; fuzzynav_sim::SONAR_COUNT], |p| p.senses);
        let perception = perceive_with_hysteresis(
            &readings,
            pose,
            current_target,
            input.sonar.params().detection_threshold,
            &previous_senses,
            SENSING_HYSTERESIS,
        );
        if self.leave_when_open {
            let phi = perception.phi_target.abs();
            if phi > TURN_AROUND_START {
                self.turning_around = true;
            } else if phi < TURN_AROUND_END {
                self.turning_around = false;
            }
        }
        let memory = self.guidance.as_ref().and_then(Guidance::memory);
        let perception = if self.leave_when_open
            && (self.turning_around
                || way_open_with_memory(
                    &perception,
                    input.sonar,
                    body_radius,
                    memory.map(|memory| (memory, pose)),
                )) {
            perception.with_senses([false; fuzzynav_sim::SONAR_COUNT])
        } else {
            perception
        };
        let behaviour_value = self.behaviour.evaluate(&perception);
        let ring = &*self.ring.get_or_insert_with(|| RingFrame::new(input.sonar));
        let recent: &[DVec2] = if self.safety.is_some() {
            self.sightings.update(pose, input.time, &readings, ring);
            let sightings = &self.sightings;
            self.recent_echoes
                .update(pose, input.time, &readings, ring, |point| {
                    sightings.vouches(point)
                });
            self.recent_echoes.in_robot_frame(pose)
        } else {
            &[]
        };
        let known = safety::Known::new(
            memory,
            self.safety.is_some().then_some(&self.sightings),
            pose,
        );
        let motion_perception = if self.safety.is_some() {
            let mut clearance = perception;
            // Where target reaching is about to steer, too (method.md step 18): an obstacle
            // just ahead with the way to the target open beside it must not make the rules
            // creep.
            let toward =
                DVec2::from_angle(perception.phi_target.clamp(-D_FRONT_LOOK, D_FRONT_LOOK));
            let [ahead, toward] = safety::free_travels(
                &readings,
                ring,
                body_radius,
                safety::FRONT_MARGIN,
                &known,
                recent,
                [DVec2::X, toward],
            );
            clearance.d_front = ahead.max(toward);
            clearance
        } else {
            perception
        };
        let mut speeds = self.motion.evaluate(behaviour_value, &motion_perception);
        if let Some(safety) = &self.safety {
            let around = safety::Surroundings {
                readings: &readings,
                frame: ring,
                robot: input.robot,
                known,
                recent,
            };
            speeds = match self
                .unstick
                .steer(input.time, current_target, &around, safety.margin)
            {
                Some(escape) => {
                    self.steering_target = self.unstick.goal();
                    escape
                }
                None => safety::cruise(
                    safety,
                    speeds,
                    motion_perception.d_front,
                    &readings,
                    input.robot,
                ),
            };
            speeds = safety::limit(safety, speeds, &around, &mut self.spin);
        }
        self.previous_behaviour_value = behaviour_value;
        self.last_perception = Some(perception);
        let behaviour = if self.virtual_obstacles.episode().is_some() {
            Behaviour::EmergencyPreventing
        } else {
            dominant_behaviour(behaviour_value)
        };
        Decision {
            speeds,
            mode: Some(behaviour.mode()),
            mode_value: Some(behaviour_value),
        }
    }

    /// G (or a point of the remembered route) as the current target, the intermediate targets
    /// as markers, the virtual obstacles (pending one included) as polylines.
    fn overlay(&self) -> NavOverlay {
        NavOverlay {
            current_target: self.steering_target,
            markers: self.virtual_obstacles.intermediate_targets().to_vec(),
            polylines: self
                .virtual_obstacles
                .obstacles()
                .into_iter()
                .map(|vo| OverlayPolyline {
                    points: vo.points,
                    active: vo.active,
                })
                .collect(),
            cells: self.remembered_cells(),
            route: self
                .guidance
                .as_ref()
                .map(|g| g.route_ahead().to_vec())
                .unwrap_or_default(),
        }
    }

    fn escapes(&self) -> u32 {
        self.virtual_obstacles.episode_counts().0
    }
}

impl ProposedNavigator {
    /// With guidance, an episode is abandoned when memory does not see the trap it was
    /// started for. G is meant to lie just outside the pocket's mouth:
    /// - a remembered way to G much longer than the straight line means the mouth was
    ///   misjudged (in a dead-end corridor with two arms, G landed behind one arm and the
    ///   robot drove out round its far end to reach it);
    /// - a way to the target through G that is much dearer than memory's own way to the
    ///   target means the robot is not in a pocket at all: among poles every side reads an
    ///   obstacle, the trigger fires, and G went back behind the robot, to the start area,
    ///   while memory still had a way on between the poles. In a real trap memory's way to
    ///   the target leaves by the mouth, past G, and the two costs agree.
    fn check_goal_reachable(&mut self, position: DVec2, target: DVec2, time: f64) {
        let (Some(guidance), Some(goal)) = (
            self.guidance.as_mut(),
            self.virtual_obstacles.episode().map(|e| e.goal),
        ) else {
            return;
        };
        let straight = position.distance(goal);
        let to_goal = guidance.route_cost(position, goal);
        let reachable =
            to_goal.is_some_and(|cost| cost <= G_DETOUR_FACTOR * straight + G_DETOUR_SLACK);
        let through_goal = to_goal.zip(guidance.route_cost(goal, target));
        let needed = match (through_goal, guidance.route_cost(position, target)) {
            (Some((a, b)), Some(direct)) => a + b <= VIA_G_FACTOR * direct + VIA_G_SLACK,
            _ => true,
        };
        if !(reachable && needed) {
            self.virtual_obstacles.abandon_episode(time);
        }
    }

    /// With guidance, a virtual obstacle just activated is written into memory, unless it
    /// makes the way to the target there markedly longer: a virtual obstacle across the real
    /// mouth of a trap closes only what memory already knows is a dead end, so the cheapest
    /// route hardly changes; one that lengthens it closes a way on (a hook or a comb whose
    /// mouth was misjudged), and it is discarded.
    fn admit_virtual_obstacle(&mut self, position: DVec2, target: DVec2) {
        let Some(guidance) = self.guidance.as_mut() else {
            return;
        };
        let Some(points) = self
            .virtual_obstacles
            .last_active()
            .map(|o| o.points.clone())
        else {
            return;
        };
        let Some(before) = guidance.route_cost(position, target) else {
            return;
        };
        let mut trial = guidance.clone();
        trial.remember_virtual_obstacle(&points);
        let after = trial.route_cost(position, target);
        if after.is_some_and(|after| after <= VO_DETOUR_FACTOR * before + VO_DETOUR_SLACK) {
            *guidance = trial;
        } else {
            self.virtual_obstacles.discard_last();
        }
    }
}

/// The reading of the sonar whose axis points closest to `target`.
fn reading_toward(readings: &SonarReadings, sonar: &SonarRing, pose: Pose, target: DVec2) -> f64 {
    let bearing_in_robot = wrap_angle((target - pose.position).to_angle() - pose.heading);
    let mounting = &sonar.params().mounting_angles;
    let mut best = (f64::INFINITY, sonar.params().max_range);
    for (&angle, &range) in mounting.iter().zip(&readings.ranges) {
        let off_axis = wrap_angle(angle - bearing_in_robot).abs();
        if off_axis < best.0 {
            best = (off_axis, range);
        }
    }
    best.1
}
