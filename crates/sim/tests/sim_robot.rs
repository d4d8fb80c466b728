//! Kinematics of the differential-drive body: exact arcs, wheel/body conversions, and the
//! tiny-turn-rate pitfall of shared/PITFALLS.md.

use std::f64::consts::{PI, TAU};

use fuzzynav_sim::{BodyVelocity, DVec2, Pose, Robot, RobotParams, WheelSpeeds, wrap_angle};

fn robot_at(x: f64, y: f64, heading: f64) -> Robot {
    Robot::new(RobotParams::default(), Pose::new(DVec2::new(x, y), heading))
}

fn drive(robot: &mut Robot, velocity: BodyVelocity, dt: f64, steps: usize) -> f64 {
    let speeds = velocity.wheels_from_body(&robot.params);
    let mut course = 0.0;
    for _ in 0..steps {
        let applied = robot.integrate(speeds, dt);
        course += applied.linear.abs() * dt;
    }
    course
}

#[test]
fn straight_drive_covers_v_times_t() {
    let mut robot = robot_at(1.0, 2.0, 0.3);
    let v = 0.4;
    let course = drive(
        &mut robot,
        BodyVelocity {
            linear: v,
            angular: 0.0,
        },
        0.01,
        1000,
    );
    let expected = DVec2::new(1.0, 2.0) + DVec2::from_angle(0.3) * v * 10.0;
    assert!((course - v * 10.0).abs() < 1e-9, "Lt = {course}");
    assert!(
        robot.pose.position.distance(expected) < 1e-9,
        "{:?}",
        robot.pose
    );
    assert!((robot.pose.heading - 0.3).abs() < 1e-12);
}

#[test]
fn spin_in_place_turns_w_times_t_without_moving() {
    let mut robot = robot_at(3.0, 4.0, 0.0);
    let w = 1.5;
    let course = drive(
        &mut robot,
        BodyVelocity {
            linear: 0.0,
            angular: w,
        },
        0.01,
        100,
    );
    assert_eq!(course, 0.0);
    assert!(robot.pose.position.distance(DVec2::new(3.0, 4.0)) < 1e-12);
    assert!((robot.pose.heading - wrap_angle(w * 1.0)).abs() < 1e-9);
}

#[test]
fn constant_arc_closes_a_circle_of_radius_v_over_w() {
    let (v, w) = (0.3, 0.6);
    let mut robot = robot_at(0.0, 0.0, 0.0);
    let period = TAU / w;
    let steps = 10_000;
    let dt = period / steps as f64;
    let velocity = BodyVelocity {
        linear: v,
        angular: w,
    };
    let speeds = velocity.wheels_from_body(&robot.params);
    let centre = DVec2::new(0.0, v / w);
    for k in 0..steps {
        robot.integrate(speeds, dt);
        if k == steps / 4 {
            // Every point of the arc lies on the circle of radius v/w.
            assert!((robot.pose.position.distance(centre) - v / w).abs() < 1e-9);
        }
    }
    assert!(robot.pose.position.length() < 1e-9, "{:?}", robot.pose);
    assert!(wrap_angle(robot.pose.heading).abs() < 1e-9);
}

#[test]
fn arc_is_exact_for_one_big_step() {
    // One step of a quarter turn lands on the exact quarter circle.
    let mut robot = robot_at(0.0, 0.0, 0.0);
    let (v, w) = (0.5, 1.0);
    robot.pose = fuzzynav_sim::integrate_pose(
        robot.pose,
        BodyVelocity {
            linear: v,
            angular: w,
        },
        PI / 2.0,
    );
    assert!(
        robot.pose.position.distance(DVec2::new(0.5, 0.5)) < 1e-12,
        "{:?}",
        robot.pose
    );
    assert!((robot.pose.heading - PI / 2.0).abs() < 1e-12);
}

/// PITFALLS.md: a closed-form arc at tiny ω near θ = ±π left the robot standing still.
#[test]
fn straight_driving_at_heading_pi_with_tiny_turn_rates_moves_v_times_t() {
    for heading in [PI, -PI + 1e-15, PI - 1e-15] {
        for w in [0.0, 1e-12, 1e-9, 1e-5] {
            let mut robot = robot_at(5.0, 5.0, heading);
            // Below v_max, so the wheel clamp does not shave off the tiny turn.
            let v = 0.4;
            let t = 2.0;
            let velocity = BodyVelocity {
                linear: v,
                angular: w,
            };
            robot.pose = fuzzynav_sim::integrate_pose(robot.pose, velocity, t);
            let moved = robot.pose.position.distance(DVec2::new(5.0, 5.0));
            // The chord of an arc of angle w·t is v·t·sinc(w·t/2): equal to v·t within 1e-9 here.
            assert!(
                (moved - v * t).abs() < 1e-9,
                "heading {heading}, w {w}: moved {moved}"
            );
            assert!(robot.pose.position.x < 5.0 - 0.79, "must move towards −x");

            // The same through many small steps of the wheels.
            let mut stepped = robot_at(5.0, 5.0, heading);
            let course = drive(&mut stepped, velocity, 0.01, 200);
            let moved = stepped.pose.position.distance(DVec2::new(5.0, 5.0));
            assert!(
                (moved - v * t).abs() < 1e-9,
                "heading {heading}, w {w}: stepped {moved}"
            );
            assert!((course - v * t).abs() < 1e-9);
        }
    }
}

#[test]
fn heading_stays_wrapped_to_minus_pi_exclusive_pi_inclusive() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
    assert!((wrap_angle(-3.5 * PI) - 0.5 * PI).abs() < 1e-12);
    let mut robot = robot_at(0.0, 0.0, 3.0);
    drive(
        &mut robot,
        BodyVelocity {
            linear: 0.0,
            angular: 3.0,
        },
        0.01,
        1000,
    );
    assert!(robot.pose.heading > -PI && robot.pose.heading <= PI);
}

#[test]
fn wheel_and_body_velocities_are_inverse() {
    let params = RobotParams::default();
    let speeds = WheelSpeeds::new(3.0, 7.0);
    let body = BodyVelocity::from_wheels(&params, speeds);
    // v = R(ωr+ωl)/2 = 0.05·10/2, w = R(ωr−ωl)/(2L) = 0.05·4/0.3.
    assert!((body.linear - 0.25).abs() < 1e-15);
    assert!((body.angular - 0.05 * 4.0 / 0.3).abs() < 1e-15);
    let back = body.wheels_from_body(&params);
    assert!((back.left - 3.0).abs() < 1e-12 && (back.right - 7.0).abs() < 1e-12);
}

#[test]
fn wheels_are_clamped_each_to_the_motor_limit() {
    let mut robot = robot_at(0.0, 0.0, 0.0);
    let applied = robot.integrate(WheelSpeeds::new(25.0, -3.0), 0.01);
    let expected = BodyVelocity::from_wheels(&robot.params, WheelSpeeds::new(10.0, -3.0));
    assert_eq!(applied, expected);
}

#[test]
fn non_finite_wheel_speeds_do_not_move_the_robot() {
    let mut robot = robot_at(1.0, 1.0, 0.5);
    let applied = robot.integrate(WheelSpeeds::new(f64::NAN, 1.0), 0.01);
    assert_eq!(applied, BodyVelocity::default());
    assert_eq!(robot.pose, Pose::new(DVec2::new(1.0, 1.0), 0.5));
}

#[test]
fn frames_round_trip() {
    let pose = Pose::new(DVec2::new(2.0, -1.0), 0.7);
    let point_in_robot = DVec2::new(0.3, -0.2);
    let point_in_world = pose.world_from_robot(point_in_robot);
    assert!(
        pose.robot_from_world(point_in_world)
            .distance(point_in_robot)
            < 1e-12
    );
}
