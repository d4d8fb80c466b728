//! The simulation loop: swept collisions (no tunnelling), metrics, determinism, termination
//! rules, and the reference navigator.

use std::f64::consts::PI;

use fuzzynav_sim::reference::GoToGoal;
use fuzzynav_sim::{
    Arena, DVec2, Decision, Mode, NavInput, NavOverlay, Navigator, Obstacle, ObstacleShape,
    Outcome, Pose, RobotParams, Simulation, SimulationConfig, SonarParams, StepStatus,
    TimeoutReason, WheelSpeeds,
};

/// The modes the scripted navigator declares; the simulation knows them only by index and tag.
const MODES: [Mode; 3] = [Mode::new(0, "A"), Mode::new(1, "B"), Mode::new(2, "C")];

/// Plays a fixed list of (steps, speeds, mode), then stops.
struct Scripted {
    script: Vec<(usize, WheelSpeeds, Option<Mode>)>,
    step: usize,
}

impl Scripted {
    fn new(script: Vec<(usize, WheelSpeeds, Option<Mode>)>) -> Box<Self> {
        Box::new(Self { script, step: 0 })
    }
    fn constant(speeds: WheelSpeeds) -> Box<Self> {
        Self::new(vec![(usize::MAX, speeds, None)])
    }
}

impl Navigator for Scripted {
    fn name(&self) -> &str {
        "scripted"
    }
    fn decide(&mut self, _input: &NavInput<'_>) -> Decision {
        let mut k = self.step;
        self.step += 1;
        for (count, speeds, mode) in &self.script {
            if k < *count {
                return Decision {
                    speeds: *speeds,
                    mode: *mode,
                    mode_value: None,
                };
            }
            k -= count;
        }
        Decision::default()
    }
    fn modes(&self) -> &'static [Mode] {
        &MODES
    }
    fn overlay(&self) -> NavOverlay {
        NavOverlay::default()
    }
}

fn arena_20() -> Arena {
    Arena {
        min: DVec2::ZERO,
        max: DVec2::splat(20.0),
        wall_thickness: 0.1,
    }
}

fn config(obstacles: Vec<ObstacleShape>, start: Pose, target: DVec2) -> SimulationConfig {
    SimulationConfig {
        arena: arena_20(),
        obstacles: obstacles.into_iter().map(Obstacle::new).collect(),
        start,
        target,
        ..SimulationConfig::default()
    }
}

fn thin_wall() -> ObstacleShape {
    ObstacleShape::Wall {
        from: DVec2::new(5.0, 5.0),
        to: DVec2::new(5.0, 15.0),
        thickness: 0.01,
    }
}

#[test]
fn a_thin_wall_hit_at_full_speed_is_a_collision_not_a_tunnel() {
    let mut sim = Simulation::new(
        config(
            vec![thin_wall()],
            Pose::new(DVec2::new(2.0, 10.0), 0.0),
            DVec2::new(8.0, 10.0),
        ),
        Scripted::constant(WheelSpeeds::new(10.0, 10.0)),
    );
    assert_eq!(sim.run_to_end(), Outcome::Collided { obstacle: Some(0) });
    let x = sim.robot().pose.position.x;
    assert!(
        x <= 5.0 - 0.005 - 0.2 + 1e-6 && x > 4.7,
        "stopped at contact, x = {x}"
    );
}

#[test]
fn a_thin_wall_is_not_tunnelled_at_ten_times_the_speed_or_with_a_huge_step() {
    let fast = RobotParams {
        max_wheel_speed: 100.0,
        ..RobotParams::default()
    };
    for (dt, speed) in [(0.01, 100.0), (0.1, 100.0), (1.0, 100.0), (2.0, 10.0)] {
        let mut cfg = config(
            vec![thin_wall()],
            Pose::new(DVec2::new(2.0, 10.0), 0.0),
            DVec2::new(8.0, 10.0),
        );
        cfg.robot = fast;
        cfg.dt = dt;
        let mut sim = Simulation::new(cfg, Scripted::constant(WheelSpeeds::new(speed, speed)));
        assert_eq!(
            sim.run_to_end(),
            Outcome::Collided { obstacle: Some(0) },
            "dt {dt}, speed {speed}"
        );
        assert!(
            sim.robot().pose.position.x < 5.0,
            "dt {dt}: x = {}",
            sim.robot().pose.position.x
        );
    }
}

#[test]
fn a_curved_step_through_a_thin_wall_is_caught() {
    // One 1 s step along a wide arc that starts and ends on opposite sides of the wall.
    let fast = RobotParams {
        max_wheel_speed: 100.0,
        ..RobotParams::default()
    };
    let mut cfg = config(
        vec![thin_wall()],
        Pose::new(DVec2::new(2.0, 8.0), 0.3),
        DVec2::new(8.0, 10.0),
    );
    cfg.robot = fast;
    cfg.dt = 1.5;
    // v = 3.05 m/s, w = −1/3 rad/s: 4.6 m along a gentle right turn, from x = 2 to past x = 6.
    let speeds = WheelSpeeds::new(62.0, 60.0);
    let mut free = cfg.clone();
    free.obstacles.clear();
    let mut unobstructed = Simulation::new(free, Scripted::constant(speeds));
    unobstructed.step();
    assert!(
        unobstructed.robot().pose.position.x > 6.0,
        "{:?}",
        unobstructed.robot().pose
    );
    let mut sim = Simulation::new(cfg, Scripted::constant(speeds));
    assert_eq!(
        sim.step(),
        StepStatus::Finished(Outcome::Collided { obstacle: Some(0) })
    );
    assert!(sim.robot().pose.position.x < 5.0);
}

#[test]
fn collisions_with_circles_concave_polygons_and_arena_walls_are_reported() {
    let u = ObstacleShape::Polygon {
        vertices: vec![
            DVec2::new(6.0, 8.0),
            DVec2::new(9.0, 8.0),
            DVec2::new(9.0, 12.0),
            DVec2::new(6.0, 12.0),
            DVec2::new(6.0, 11.0),
            DVec2::new(8.0, 11.0),
            DVec2::new(8.0, 9.0),
            DVec2::new(6.0, 9.0),
        ],
    };
    let circle = ObstacleShape::Circle {
        center: DVec2::new(3.0, 3.0),
        radius: 0.5,
    };
    let go = || Scripted::constant(WheelSpeeds::new(10.0, 10.0));
    // Into the pocket: the robot passes the mouth and hits the bottom at x = 8.
    let mut sim = Simulation::new(
        config(
            vec![circle.clone(), u.clone()],
            Pose::new(DVec2::new(2.0, 10.0), 0.0),
            DVec2::new(19.0, 10.0),
        ),
        go(),
    );
    assert_eq!(sim.run_to_end(), Outcome::Collided { obstacle: Some(1) });
    assert!(
        (sim.robot().pose.position.x - 7.8).abs() < 1e-3,
        "{:?}",
        sim.robot().pose
    );
    // Into the circle.
    let mut sim = Simulation::new(
        config(
            vec![circle.clone(), u.clone()],
            Pose::new(DVec2::new(1.0, 1.0), PI / 4.0),
            DVec2::new(19.0, 19.0),
        ),
        go(),
    );
    assert_eq!(sim.run_to_end(), Outcome::Collided { obstacle: Some(0) });
    // Into the arena wall.
    let mut sim = Simulation::new(
        config(
            vec![circle, u],
            Pose::new(DVec2::new(15.0, 15.0), PI / 2.0),
            DVec2::new(1.0, 1.0),
        ),
        go(),
    );
    assert_eq!(sim.run_to_end(), Outcome::Collided { obstacle: None });
    assert!((sim.robot().pose.position.y - 19.7).abs() < 1e-3);
}

#[test]
fn a_start_overlapping_an_obstacle_fails_validation_and_collides_at_once() {
    let cfg = config(
        vec![ObstacleShape::Circle {
            center: DVec2::new(2.3, 10.0),
            radius: 0.2,
        }],
        Pose::new(DVec2::new(2.0, 10.0), 0.0),
        DVec2::new(8.0, 10.0),
    );
    assert!(cfg.validate().is_err());
    let mut sim = Simulation::new(cfg, Scripted::constant(WheelSpeeds::new(-5.0, -5.0)));
    assert_eq!(
        sim.step(),
        StepStatus::Finished(Outcome::Collided { obstacle: Some(0) })
    );
}

#[test]
fn metrics_of_a_hand_made_trajectory_equal_hand_computed_values() {
    let script = vec![
        // 1 s straight at v = 0.5 towards the left wall: x from 1.0 to 0.5.
        (100, WheelSpeeds::new(10.0, 10.0), Some(MODES[0])),
        // 1 s spin at w = −R·10/L = −5/3 rad/s.
        (100, WheelSpeeds::new(5.0, -5.0), Some(MODES[2])),
        // 1 s arc at v = 0.375, w = −0.05·5/0.3 = −5/6 rad/s, away from the wall.
        (100, WheelSpeeds::new(10.0, 5.0), Some(MODES[1])),
    ];
    let mut cfg = config(
        vec![],
        Pose::new(DVec2::new(1.0, 10.0), PI),
        DVec2::new(19.0, 19.0),
    );
    cfg.max_time = 3.0;
    let mut sim = Simulation::new(cfg, Scripted::new(script));
    assert_eq!(
        sim.run_to_end(),
        Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit
        }
    );
    let m = *sim.metrics();
    assert_eq!(m.steps, 300);
    assert!((m.course_duration - 3.0).abs() < 1e-12);
    assert!(
        (m.course_length - (0.5 + 0.375)).abs() < 1e-12,
        "Lt {}",
        m.course_length
    );
    let (w_spin, w_arc) = (5.0 / 3.0, 5.0 / 6.0);
    assert!((m.total_turning - (w_spin + w_arc)).abs() < 1e-12);
    assert!((m.rate_of_oscillations() - (w_spin + w_arc) / 3.0).abs() < 1e-12);
    assert!((m.turning_per_metre() - (w_spin + w_arc) / 0.875).abs() < 1e-12);
    // Each arc step's chord is 2(v/w)·sin(w·τ/2).
    let chord = 2.0 * (0.375 / w_arc) * (w_arc * 0.01 / 2.0).sin();
    assert!(
        (m.path_length - (0.5 + 100.0 * chord)).abs() < 1e-9,
        "path {}",
        m.path_length
    );
    // Nearest approach: P at x = 0.5 with the wall face at x = 0.1 and r_b = 0.2.
    assert!(
        (m.min_clearance - 0.2).abs() < 1e-9,
        "clearance {}",
        m.min_clearance
    );
    let per_mode = m.time_per_mode.map(|t| (t * 1e9).round() / 1e9);
    assert_eq!(per_mode[..3], [1.0, 1.0, 1.0]);
    assert!(per_mode[3..].iter().all(|t| *t == 0.0), "{per_mode:?}");
    assert!((m.time_in(MODES[1]) - 1.0).abs() < 1e-9);
    assert_eq!(sim.trace()[150].mode.map(Mode::abbreviation), Some("C"));
    assert_eq!(sim.trace().len(), 300);
    assert!((sim.trace()[99].pose.position.x - 0.5).abs() < 1e-12);
}

fn cluttered_config(seed: u64) -> SimulationConfig {
    let mut cfg = config(
        vec![
            ObstacleShape::Rectangle {
                center: DVec2::new(6.0, 9.0),
                half_extents: DVec2::new(0.4, 1.0),
                angle: 0.3,
            },
            ObstacleShape::Circle {
                center: DVec2::new(10.0, 11.0),
                radius: 0.6,
            },
            ObstacleShape::Wall {
                from: DVec2::new(13.0, 7.0),
                to: DVec2::new(14.0, 9.5),
                thickness: 0.2,
            },
        ],
        Pose::new(DVec2::new(2.0, 10.0), 0.0),
        DVec2::new(18.0, 10.0),
    );
    cfg.sonar = SonarParams {
        noise_std: 0.05,
        ..SonarParams::default()
    };
    cfg.seed = seed;
    cfg.max_time = 60.0;
    cfg
}

#[test]
fn the_same_config_gives_bit_identical_traces() {
    let run = |seed| {
        let mut sim = Simulation::new(cluttered_config(seed), Box::new(GoToGoal::default()));
        let outcome = sim.run_to_end();
        (outcome, sim.trace().to_vec(), *sim.metrics())
    };
    let (a, b) = (run(11), run(11));
    assert_eq!(a.0, b.0);
    assert_eq!(a.2, b.2);
    assert_eq!(a.1.len(), b.1.len());
    assert!(a.1.len() > 100);
    for (x, y) in a.1.iter().zip(&b.1) {
        assert_eq!(x, y);
        assert_eq!(x.pose.position.x.to_bits(), y.pose.position.x.to_bits());
        assert_eq!(x.ranges.map(f64::to_bits), y.ranges.map(f64::to_bits));
    }
    let c = run(12);
    assert_ne!(a.1, c.1, "another seed draws other sonar noise");
}

#[test]
fn go_to_goal_reaches_a_target_in_an_empty_arena() {
    for heading in [0.0, PI, -PI / 2.0] {
        let mut sim = Simulation::new(
            config(
                vec![],
                Pose::new(DVec2::new(2.0, 3.0), heading),
                DVec2::new(17.0, 15.0),
            ),
            Box::new(GoToGoal::default()),
        );
        assert_eq!(
            sim.run_to_end(),
            Outcome::ReachedTarget,
            "heading {heading}"
        );
        let straight = DVec2::new(2.0, 3.0).distance(DVec2::new(17.0, 15.0));
        let m = sim.metrics();
        assert!(m.course_length < straight + 0.5, "Lt {}", m.course_length);
        assert!(m.course_duration < straight / 0.5 + 5.0);
        assert!(sim.robot().pose.position.distance(sim.target()) < 0.15);
    }
}

#[test]
fn spinning_in_place_ends_as_a_loop_when_loop_detection_is_on() {
    let mut cfg = config(
        vec![],
        Pose::new(DVec2::new(5.0, 5.0), 0.0),
        DVec2::new(15.0, 15.0),
    );
    cfg.loop_timeout = Some(5.0);
    let mut sim = Simulation::new(cfg.clone(), Scripted::constant(WheelSpeeds::new(-3.0, 3.0)));
    assert_eq!(
        sim.run_to_end(),
        Outcome::TimedOut {
            reason: TimeoutReason::Loop
        }
    );
    assert!((sim.time() - 5.0).abs() < 1e-9, "t = {}", sim.time());

    cfg.loop_timeout = None;
    cfg.max_time = 10.0;
    let mut sim = Simulation::new(cfg, Scripted::constant(WheelSpeeds::new(-3.0, 3.0)));
    assert_eq!(
        sim.run_to_end(),
        Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit
        }
    );
    assert_eq!(sim.steps(), 1000);
}

#[test]
fn steady_progress_never_triggers_loop_detection() {
    let mut cfg = config(
        vec![],
        Pose::new(DVec2::new(1.0, 10.0), 0.0),
        DVec2::new(19.0, 10.0),
    );
    cfg.loop_timeout = Some(1.0);
    let mut sim = Simulation::new(cfg, Box::new(GoToGoal::default()));
    assert_eq!(sim.run_to_end(), Outcome::ReachedTarget);
}

#[test]
fn the_default_time_limit_is_exactly_n_steps() {
    let mut cfg = config(
        vec![],
        Pose::new(DVec2::new(10.0, 10.0), 0.0),
        DVec2::new(15.0, 15.0),
    );
    cfg.max_time = 300.0;
    cfg.record_trace = false;
    let mut sim = Simulation::new(cfg, Scripted::constant(WheelSpeeds::ZERO));
    assert_eq!(
        sim.run_to_end(),
        Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit
        }
    );
    assert_eq!(sim.steps(), 30_000);
    assert!(sim.trace().is_empty());
    assert_eq!(
        sim.step(),
        StepStatus::Finished(Outcome::TimedOut {
            reason: TimeoutReason::TimeLimit
        })
    );
    assert_eq!(sim.steps(), 30_000, "a finished run does not step");
}

struct Broken;

impl Navigator for Broken {
    fn name(&self) -> &str {
        "broken"
    }
    fn decide(&mut self, _input: &NavInput<'_>) -> Decision {
        Decision {
            speeds: WheelSpeeds::new(f64::NAN, f64::INFINITY),
            mode: None,
            mode_value: Some(f64::NAN),
        }
    }
    fn overlay(&self) -> NavOverlay {
        NavOverlay::default()
    }
}

#[test]
fn non_finite_navigator_output_becomes_zero_speeds_and_is_counted() {
    let mut cfg = config(
        vec![],
        Pose::new(DVec2::new(10.0, 10.0), 0.0),
        DVec2::new(15.0, 15.0),
    );
    cfg.max_time = 0.5;
    let mut sim = Simulation::new(cfg, Box::new(Broken));
    sim.run_to_end();
    assert_eq!(sim.non_finite_decisions(), 50);
    assert_eq!(sim.robot().pose.position, DVec2::new(10.0, 10.0));
    assert!(
        sim.trace()
            .iter()
            .all(|row| row.mode_value.is_none() && row.speeds == WheelSpeeds::ZERO)
    );
}

#[test]
fn swapping_the_navigator_keeps_the_run_going() {
    let cfg = config(
        vec![],
        Pose::new(DVec2::new(2.0, 10.0), 0.0),
        DVec2::new(18.0, 10.0),
    );
    let mut sim = Simulation::new(cfg, Scripted::constant(WheelSpeeds::ZERO));
    for _ in 0..10 {
        sim.step();
    }
    let old = sim.set_navigator(Box::new(GoToGoal::default()));
    assert_eq!(old.name(), "scripted");
    assert_eq!(sim.navigator().name(), "go-to-goal");
    assert_eq!(sim.run_to_end(), Outcome::ReachedTarget);
    assert!(sim.trace()[9].pose.position == DVec2::new(2.0, 10.0));
}

#[test]
fn simulations_can_move_to_worker_threads() {
    fn assert_send<T: Send>() {}
    assert_send::<Simulation>();
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<fuzzynav_sim::World>();
}

/// Reports a mode it never declared.
struct Undeclared;

impl Navigator for Undeclared {
    fn name(&self) -> &str {
        "undeclared"
    }
    fn decide(&mut self, _input: &NavInput<'_>) -> Decision {
        Decision {
            mode: Some(MODES[0]),
            ..Decision::default()
        }
    }
    fn overlay(&self) -> NavOverlay {
        NavOverlay::default()
    }
}

/// Debug builds catch a navigator whose reported modes disagree with its declared list, which
/// would make per-mode tables and legends silently wrong.
#[cfg(debug_assertions)]
#[test]
#[should_panic(expected = "undeclared reported a mode it does not declare")]
fn a_mode_the_navigator_does_not_declare_is_caught() {
    let cfg = config(
        vec![],
        Pose::new(DVec2::new(10.0, 10.0), 0.0),
        DVec2::new(15.0, 15.0),
    );
    Simulation::new(cfg, Box::new(Undeclared)).step();
}
