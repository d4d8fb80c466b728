//! The fixed-step loop: sense, decide, integrate, check, record.
//!
//! One [`Simulation::step`] does exactly, in this order:
//! 1. read the sonar ring against the real world (seeded noise if configured);
//! 2. ask the navigator for wheel speeds (non-finite speeds become zero and are counted);
//! 3. integrate the exact arc, sweeping the body disc against the real world so no wall can be
//!    tunnelled through; a contact stops the robot where it touched;
//! 4. record metrics and (optionally) a trace row;
//! 5. end the run on collision, arrival, the time limit or loop detection, in that order.
//!
//! Loop detection: the run ends as `TimedOut { reason: Loop }` when for `loop_timeout` seconds
//! the robot has not come [`LOOP_MIN_PROGRESS`] closer to the target than the best distance it
//! had when it last made such progress (the reference starts at the start pose's distance).

use glam::DVec2;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use super::metrics::{Metrics, Outcome, StepSample, TimeoutReason};
use super::mode::Mode;
use super::navigator::{Decision, NavInput, NavOverlay, Navigator};
use super::robot::{BodyVelocity, Pose, Robot, RobotParams, WheelSpeeds, integrate_pose};
use super::sonar::{SONAR_COUNT, SonarParams, SonarReadings, SonarRing};
use super::world::{Arena, Neighbourhood, Obstacle, ShapeError, World};

/// Progress (m) towards the target that resets the loop-detection clock.
pub const LOOP_MIN_PROGRESS: f64 = 0.25;

/// Arcs are swept as chords of at most this turn (rad), each with the disc inflated by the
/// chord's sagitta, so the swept test stays conservative on curved steps.
const MAX_SWEEP_PIECE_ANGLE: f64 = 0.05;

/// At most this many chords per step, whatever the turn.
const MAX_SWEEP_PIECES: usize = 64;

/// Everything needed to start a run; built from a scenario file. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    /// The arena and its walls.
    pub arena: Arena,
    /// The real obstacles (what collides and what the sonar sees).
    pub obstacles: Vec<Obstacle>,
    /// The robot constants.
    pub robot: RobotParams,
    /// The sonar ring.
    pub sonar: SonarParams,
    /// Where the robot starts.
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
    /// Loop detection window (s): end as TimedOut(Loop) after this long without
    /// [`LOOP_MIN_PROGRESS`] of progress. `None` disables it.
    pub loop_timeout: Option<f64>,
    /// Whether to keep a [`TraceRow`] per step; benches turn it off.
    pub record_trace: bool,
}

impl Default for SimulationConfig {
    /// The paper's empty 12×8 m arena (walls 0.1 m), start (1, 4) heading 0, target (10.5, 4),
    /// τ = 0.01 s, 300 s, arrival 0.15 m, seed 0, no loop detection, trace on.
    fn default() -> Self {
        Self {
            arena: Arena {
                min: DVec2::ZERO,
                max: DVec2::new(12.0, 8.0),
                wall_thickness: 0.1,
            },
            obstacles: Vec::new(),
            robot: RobotParams::default(),
            sonar: SonarParams::default(),
            start: Pose::new(DVec2::new(1.0, 4.0), 0.0),
            target: DVec2::new(10.5, 4.0),
            dt: 0.01,
            max_time: 300.0,
            arrival_radius: 0.15,
            seed: 0,
            loop_timeout: None,
            record_trace: true,
        }
    }
}

/// Why a configuration cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("arena: {0}")]
    Arena(ShapeError),
    #[error("obstacle {index}: {shape}")]
    Obstacle { index: usize, shape: ShapeError },
    #[error("{what} must be finite and positive, got {value}")]
    NotPositive { what: &'static str, value: f64 },
    #[error("the {what} is not finite")]
    NonFinite { what: &'static str },
    #[error("the {what} lies inside or too close to {}", obstacle_name(*.obstacle))]
    Blocked {
        what: &'static str,
        obstacle: Option<usize>,
    },
}

fn obstacle_name(obstacle: Option<usize>) -> String {
    match obstacle {
        Some(index) => format!("obstacle {index}"),
        None => "an arena wall".to_owned(),
    }
}

impl SimulationConfig {
    /// Checks what the simulation relies on: valid shapes, positive dt/times/sizes, finite poses,
    /// and a start where the body disc is clear of every obstacle (the target only needs its
    /// point clear). The scenario module adds file positions to these errors.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.arena.validate().map_err(ConfigError::Arena)?;
        for (index, obstacle) in self.obstacles.iter().enumerate() {
            obstacle
                .shape
                .validate()
                .map_err(|shape| ConfigError::Obstacle { index, shape })?;
        }
        let positive = [
            ("dt", self.dt),
            ("max_time", self.max_time),
            ("arrival_radius", self.arrival_radius),
            ("wheel_radius", self.robot.wheel_radius),
            ("half_track", self.robot.half_track),
            ("body_radius", self.robot.body_radius),
            ("max_wheel_speed", self.robot.max_wheel_speed),
            ("sonar max_range", self.sonar.max_range),
            ("sonar half_aperture", self.sonar.half_aperture),
        ];
        for (what, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ConfigError::NotPositive { what, value });
            }
        }
        if let Some(value) = self.loop_timeout
            && !(value.is_finite() && value > 0.0)
        {
            return Err(ConfigError::NotPositive {
                what: "loop_timeout",
                value,
            });
        }
        if !(self.start.position.is_finite() && self.start.heading.is_finite()) {
            return Err(ConfigError::NonFinite { what: "start pose" });
        }
        if !self.target.is_finite() {
            return Err(ConfigError::NonFinite { what: "target" });
        }
        let world = World::new(self.arena, self.obstacles.clone());
        let (clearance, obstacle) = world.distance_to_obstacles(self.start.position);
        if clearance <= self.robot.body_radius {
            return Err(ConfigError::Blocked {
                what: "start",
                obstacle,
            });
        }
        let (clearance, obstacle) = world.distance_to_obstacles(self.target);
        if clearance <= 0.0 {
            return Err(ConfigError::Blocked {
                what: "target",
                obstacle,
            });
        }
        Ok(())
    }
}

/// One recorded step: the state after integrating it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow {
    /// Time at the end of the step (s).
    pub time: f64,
    /// The pose at the end of the step (the contact pose if it collided).
    pub pose: Pose,
    /// The wheel speeds applied (after sanitising and clamping).
    pub speeds: WheelSpeeds,
    /// v (m/s) of this step.
    pub linear: f64,
    /// w (rad/s) of this step.
    pub angular: f64,
    /// The readings the decision was based on.
    pub ranges: [f64; SONAR_COUNT],
    /// The mode the navigator reported.
    pub mode: Option<Mode>,
    /// The scalar the navigator reported with it (dropped if not finite).
    pub mode_value: Option<f64>,
    /// The point steered to at this step (the final target unless the navigator says otherwise).
    pub current_target: DVec2,
    /// Active polylines in the navigator's overlay after this step.
    pub active_polylines: u32,
}

/// What one call to `Simulation::step` did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepStatus {
    Running,
    /// The run is over (this step or earlier); further steps do nothing.
    Finished(super::metrics::Outcome),
}

/// A run in progress: the world, the robot, the navigator, the clock, the metrics and the trace.
pub struct Simulation {
    config: SimulationConfig,
    world: World,
    robot: Robot,
    sonar: SonarRing,
    /// The colliders near the robot, gathered every few tens of steps for the ring read,
    /// the swept-body test and the clearance.
    near: Neighbourhood,
    navigator: Box<dyn Navigator>,
    rng: Pcg64Mcg,
    readings: SonarReadings,
    sonar_hits: [Option<DVec2>; SONAR_COUNT],
    last_decision: Decision,
    trace: Vec<TraceRow>,
    metrics: Metrics,
    steps: u64,
    max_steps: u64,
    outcome: Option<Outcome>,
    non_finite_decisions: u64,
    clearance: f64,
    loop_reference_distance: f64,
    loop_reference_time: f64,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("navigator", &self.navigator.name())
            .field("pose", &self.robot.pose)
            .field("steps", &self.steps)
            .field("outcome", &self.outcome)
            .finish_non_exhaustive()
    }
}

impl Simulation {
    /// Builds the world and the sonar ring from the config and puts the robot at the start.
    /// Never fails: a config that [`SimulationConfig::validate`] would reject for its dt or time
    /// limit gives a run that is already over (TimedOut after 0 steps); invalid obstacles get
    /// no shape. Validate first to report problems.
    pub fn new(config: SimulationConfig, navigator: Box<dyn Navigator>) -> Simulation {
        let world = World::new(config.arena, config.obstacles.clone());
        let sonar = SonarRing::with_body_radius(config.sonar, config.robot.body_radius);
        let start = Pose::new(config.start.position, config.start.heading);
        let robot = Robot::new(config.robot, start);
        let (readings, sonar_hits) = sonar.read_with_hits(&world, start, None::<&mut Pcg64Mcg>);
        let clearance = world.distance_to_obstacles(start.position).0 - config.robot.body_radius;
        let dt_valid = config.dt.is_finite() && config.dt > 0.0;
        let max_steps = if !dt_valid || config.max_time.is_nan() || config.max_time <= 0.0 {
            0
        } else if config.max_time.is_finite() {
            // 1e-9 absorbs the rounding of max_time/dt (300/0.01 must give 30000 steps).
            (config.max_time / config.dt - 1e-9).ceil().max(1.0) as u64
        } else {
            u64::MAX
        };
        let outcome = (max_steps == 0).then_some(Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit,
        });
        let capacity = if config.record_trace {
            max_steps.min(4096) as usize
        } else {
            0
        };
        Simulation {
            rng: Pcg64Mcg::seed_from_u64(config.seed),
            world,
            robot,
            sonar,
            near: Neighbourhood::default(),
            navigator,
            readings,
            sonar_hits,
            last_decision: Decision::default(),
            trace: Vec::with_capacity(capacity),
            metrics: Metrics::starting_at(clearance),
            steps: 0,
            max_steps,
            outcome,
            non_finite_decisions: 0,
            clearance,
            loop_reference_distance: start.position.distance(config.target),
            loop_reference_time: 0.0,
            config,
        }
    }

    /// Advances one fixed step (see the module doc for the exact order).
    pub fn step(&mut self) -> StepStatus {
        if let Some(outcome) = self.outcome {
            return StepStatus::Finished(outcome);
        }
        let dt = self.config.dt;
        let pose = self.robot.pose;
        let target = self.config.target;

        let (readings, hits) =
            self.sonar
                .read_near(&self.world, pose, &mut self.near, Some(&mut self.rng));
        self.readings = readings;
        self.sonar_hits = hits;

        let input = NavInput {
            readings: &self.readings,
            pose,
            target,
            time: self.time(),
            dt,
            robot: &self.config.robot,
            sonar: &self.sonar,
        };
        let mut decision = self.navigator.decide(&input);
        if !decision.speeds.is_finite() {
            self.non_finite_decisions += 1;
            decision.speeds = WheelSpeeds::ZERO;
        }
        if decision.mode_value.is_some_and(|b| !b.is_finite()) {
            decision.mode_value = None;
        }
        debug_assert!(
            decision
                .mode
                .is_none_or(|mode| self.navigator.modes().contains(&mode)),
            "{} reported a mode it does not declare: {:?}",
            self.navigator.name(),
            decision.mode
        );
        let applied = decision.speeds.clamped(self.config.robot.max_wheel_speed);
        let velocity = self.robot.body_velocity(applied);
        self.last_decision = Decision {
            speeds: applied,
            ..decision
        };

        let (end_pose, duration, collided_with) = self.sweep(pose, velocity, dt);
        self.robot.pose = end_pose;
        self.steps += 1;
        self.clearance = self
            .world
            .distance_to_obstacles_near(end_pose.position, Some(&self.near))
            .0
            - self.config.robot.body_radius;
        self.metrics.record_step(
            &StepSample {
                linear: velocity.linear,
                angular: velocity.angular,
                duration,
                displacement: end_pose.position.distance(pose.position),
                clearance: self.clearance,
                mode: decision.mode,
            },
            dt,
        );
        let time = self.time();
        if self.config.record_trace {
            self.trace.push(TraceRow {
                time,
                pose: end_pose,
                speeds: applied,
                linear: velocity.linear,
                angular: velocity.angular,
                ranges: self.readings.ranges,
                mode: decision.mode,
                mode_value: decision.mode_value,
                current_target: self.navigator.current_target().unwrap_or(target),
                active_polylines: self.navigator.active_polyline_count(),
            });
        }

        let distance = end_pose.position.distance(target);
        let outcome = if let Some(obstacle) = collided_with {
            Some(Outcome::Collided { obstacle })
        } else if distance < self.config.arrival_radius {
            Some(Outcome::ReachedTarget)
        } else if self.steps >= self.max_steps {
            Some(Outcome::TimedOut {
                reason: TimeoutReason::TimeLimit,
            })
        } else {
            self.check_loop(distance, time)
        };
        self.outcome = outcome;
        match outcome {
            Some(outcome) => StepStatus::Finished(outcome),
            None => StepStatus::Running,
        }
    }

    /// The loop rule of the module doc; `None` while the robot is making progress.
    fn check_loop(&mut self, distance: f64, time: f64) -> Option<Outcome> {
        if distance <= self.loop_reference_distance - LOOP_MIN_PROGRESS {
            self.loop_reference_distance = distance;
            self.loop_reference_time = time;
            return None;
        }
        let window = self.config.loop_timeout?;
        (time - self.loop_reference_time >= window).then_some(Outcome::TimedOut {
            reason: TimeoutReason::Loop,
        })
    }

    /// Moves along the step's arc as a chain of chords, each swept with the disc inflated by its
    /// sagitta. Returns the end pose (the contact pose on a hit), the time moved and what was hit
    /// (`Some(None)` for an arena wall).
    fn sweep(
        &self,
        pose: Pose,
        velocity: BodyVelocity,
        dt: f64,
    ) -> (Pose, f64, Option<Option<usize>>) {
        let turn = (velocity.angular * dt).abs();
        let pieces = ((turn / MAX_SWEEP_PIECE_ANGLE).ceil() as usize).clamp(1, MAX_SWEEP_PIECES);
        let piece_turn = turn / pieces as f64;
        let radius = self.config.robot.body_radius;
        let mut from = pose;
        for k in 0..pieces {
            let t_end = dt * (k + 1) as f64 / pieces as f64;
            let to = if k + 1 == pieces {
                integrate_pose(pose, velocity, dt)
            } else {
                integrate_pose(pose, velocity, t_end)
            };
            let chord = from.position.distance(to.position);
            let sagitta = chord / 2.0 * (piece_turn / 4.0).tan();
            if let Some(hit) = self.world.cast_body_near(
                from.position,
                to.position,
                radius + sagitta,
                Some(&self.near),
            ) {
                let t_contact = dt * (k as f64 + hit.fraction) / pieces as f64;
                return (
                    integrate_pose(pose, velocity, t_contact),
                    t_contact,
                    Some(hit.obstacle),
                );
            }
            from = to;
        }
        (from, dt, None)
    }

    /// Steps until the run ends and returns how it ended. Terminates: the time limit bounds it
    /// (an infinite `max_time` with no loop detection runs until arrival or collision).
    pub fn run_to_end(&mut self) -> Outcome {
        loop {
            if let StepStatus::Finished(outcome) = self.step() {
                return outcome;
            }
        }
    }

    /// The configuration the run was built from.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// The real world (obstacles and arena walls).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The robot and its current pose.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The sonar ring, e.g. to draw its cones with [`SonarRing::cones`].
    pub fn sonar(&self) -> &SonarRing {
        &self.sonar
    }

    /// The last readings (before any step: the exact readings at the start pose).
    pub fn readings(&self) -> &SonarReadings {
        &self.readings
    }

    /// The last decision as applied (speeds after sanitising and clamping).
    pub fn last_decision(&self) -> &Decision {
        &self.last_decision
    }

    /// One row per step taken (empty when `record_trace` is off).
    pub fn trace(&self) -> &[TraceRow] {
        &self.trace
    }

    /// Turns trace recording on or off from now on (benches turn it off).
    pub fn set_record_trace(&mut self, record: bool) {
        self.config.record_trace = record;
    }

    /// The final target T.
    pub fn target(&self) -> DVec2 {
        self.config.target
    }

    /// Simulated time (s): steps · τ, computed rather than summed so it never drifts.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.config.dt
    }

    /// Steps taken so far (N).
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The metrics so far.
    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// Clearance of the body disc now (m): distance to the nearest obstacle minus r_b.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// How the run ended, or `None` while it is running.
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// How many decisions had non-finite speeds and were replaced by zero speeds.
    pub fn non_finite_decisions(&self) -> u64 {
        self.non_finite_decisions
    }

    /// The navigation method in charge.
    pub fn navigator(&self) -> &dyn Navigator {
        self.navigator.as_ref()
    }

    /// The navigator's memory for display (allocates; call once per frame, not per step).
    pub fn navigator_overlay(&self) -> NavOverlay {
        self.navigator.overlay()
    }

    /// Swaps the navigation method in place; the run goes on from the current state (nothing is
    /// reset). Returns the previous navigator.
    pub fn set_navigator(&mut self, navigator: Box<dyn Navigator>) -> Box<dyn Navigator> {
        std::mem::replace(&mut self.navigator, navigator)
    }
}
