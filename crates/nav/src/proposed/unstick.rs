//! Leaving a spot the robot has stood on for seconds. Beside a 2 cm speck, or wedged among
//! poles, the behaviours can take turns: target reaching turns toward the target through the
//! speck, wall following turns away and the emergency layer stops its creep, and each turn
//! undoes the other. In open ground strewn with specks the robot stood this way, within a
//! hand's breadth, for the 60 s of the loop timeout. No tuning of the layer's choices fixed it
//! without breaking as many runs elsewhere: the quarrel is between the behaviours.
//!
//! So, once the robot has stayed within [`STUCK_RADIUS`] for [`STUCK_TIME`], it leaves on its
//! own: it picks, among headings the sonar ring covers, the one nearest the way to its current
//! target along which the body can drive at least [`ESCAPE_TRAVEL`] clear of every point the
//! readings and kept echoes allow an obstacle at (else the one with the longest way clear),
//! turns to it on the spot and drives straight until it is [`ESCAPE_DISTANCE`] away or
//! [`ESCAPE_TIME`] has passed. The emergency layer still judges every command; the fuzzy
//! controllers take over again from the new spot.

use glam::DVec2;

use super::safety::{self, Surroundings};
use fuzzynav_sim::robot::wrap_angle;
use fuzzynav_sim::{Pose, RobotParams, WheelSpeeds};

/// The robot counts as standing still while it stays within this distance (m) of a point ...
const STUCK_RADIUS: f64 = 0.15;
/// ... for this long (s). A turn on the spot toward a target behind takes about 2 s.
const STUCK_TIME: f64 = 8.0;
/// The drive ends this far (m) from where it began ...
const ESCAPE_DISTANCE: f64 = 0.5;
/// ... or after this long (s), turning included.
const ESCAPE_TIME: f64 = 6.0;
/// A heading is taken as open when the body can drive this far (m) along it.
const ESCAPE_TRAVEL: f64 = 0.8;
/// Headings tried, relative to the current one: every 15° within ±75°, where the ring's
/// cones (±90° with their apertures) see.
const HEADINGS: usize = 11;
const HEADING_STEP: f64 = 15.0 * std::f64::consts::PI / 180.0;
/// Forward speed of the drive (m/s) and its turn rate on the spot (rad/s).
const DRIVE_SPEED: f64 = 0.25;
const TURN_RATE: f64 = 1.2;
/// Heading error (rad) below which the robot drives rather than turns, and the gain of the
/// heading correction while it drives.
const ALIGNED: f64 = 0.15;
const STEER_GAIN: f64 = 2.0;

/// The drive under way: the world heading, where it began and when.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Escape {
    heading: f64,
    from: DVec2,
    since: f64,
}

/// Watches for a robot standing still and drives it off the spot (see the module doc).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Unstick {
    /// Where the robot was and when, the last time it had moved `STUCK_RADIUS`.
    anchor: Option<(DVec2, f64)>,
    escape: Option<Escape>,
}

impl Unstick {
    /// The wheel speeds of the drive while one is under way (the controllers' are set aside),
    /// `None` otherwise. `toward` is the current target; `around` is what the emergency layer
    /// judges this step's command against, and an open heading keeps its `margin` (m).
    pub fn steer(
        &mut self,
        time: f64,
        toward: DVec2,
        around: &Surroundings<'_>,
        margin: f64,
    ) -> Option<WheelSpeeds> {
        let pose = around.known.pose;
        if let Some(escape) = self.escape {
            if escape.from.distance(pose.position) < ESCAPE_DISTANCE
                && time - escape.since < ESCAPE_TIME
            {
                return Some(drive(pose, escape.heading, around.robot));
            }
            self.escape = None;
            self.anchor = Some((pose.position, time));
            return None;
        }
        let (anchor, since) = *self.anchor.get_or_insert((pose.position, time));
        if anchor.distance(pose.position) > STUCK_RADIUS {
            self.anchor = Some((pose.position, time));
            return None;
        }
        if time - since < STUCK_TIME {
            return None;
        }
        let heading = open_heading(toward, around, margin);
        self.escape = Some(Escape {
            heading,
            from: pose.position,
            since: time,
        });
        Some(drive(pose, heading, around.robot))
    }

    /// Where the drive under way ends if nothing stops it: the window shows it as the current
    /// target, since the controllers' target is not what the robot steers to meanwhile.
    pub fn goal(&self) -> Option<DVec2> {
        self.escape
            .map(|escape| escape.from + DVec2::from_angle(escape.heading) * ESCAPE_DISTANCE)
    }
}

/// The heading to leave by (world frame): the open one nearest the way to `toward`, else the
/// one with the longest way clear.
fn open_heading(toward: DVec2, around: &Surroundings<'_>, margin: f64) -> f64 {
    let pose = around.known.pose;
    let wanted = (toward - pose.position).to_angle();
    let offsets: [f64; HEADINGS] =
        std::array::from_fn(|k| (k as f64 - (HEADINGS / 2) as f64) * HEADING_STEP);
    let travels = safety::free_travels(
        around.readings,
        around.frame,
        around.robot.body_radius,
        margin,
        &around.known,
        around.recent,
        offsets.map(DVec2::from_angle),
    );
    let mut best_open: Option<(f64, f64)> = None;
    let mut longest = (f64::NEG_INFINITY, pose.heading);
    for (offset, travel) in offsets.into_iter().zip(travels) {
        let heading = wrap_angle(pose.heading + offset);
        if travel > longest.0 {
            longest = (travel, heading);
        }
        if travel >= ESCAPE_TRAVEL {
            let off = wrap_angle(heading - wanted).abs();
            if best_open.is_none_or(|(best, _)| off < best) {
                best_open = Some((off, heading));
            }
        }
    }
    best_open.map_or(longest.1, |(_, heading)| heading)
}

/// Turn on the spot toward `heading`, or drive along it once aligned.
fn drive(pose: Pose, heading: f64, robot: &RobotParams) -> WheelSpeeds {
    let error = wrap_angle(heading - pose.heading);
    let (v, w) = if error.abs() > ALIGNED {
        (0.0, TURN_RATE * error.signum())
    } else {
        (DRIVE_SPEED, STEER_GAIN * error)
    };
    safety::from_body(v, w, robot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ring::RingFrame;
    use fuzzynav_sim::SonarReadings;
    use safety::Known;

    /// The clear travel along one direction, as `open_heading` measures it.
    fn travel_toward(
        readings: &SonarReadings,
        frame: &RingFrame,
        known: &Known<'_>,
        recent: &[DVec2],
        direction: DVec2,
    ) -> f64 {
        let [travel] = safety::free_travels(readings, frame, 0.2, 0.05, known, recent, [direction]);
        travel
    }

    /// The speeds back to (v, w).
    fn body(speeds: WheelSpeeds, robot: &RobotParams) -> (f64, f64) {
        let v = 0.5 * robot.wheel_radius * (speeds.left + speeds.right);
        let w = 0.5 * robot.wheel_radius * (speeds.right - speeds.left) / robot.half_track;
        (v, w)
    }

    #[test]
    fn a_robot_standing_still_beside_a_speck_leaves_by_the_open_heading_nearest_its_target() {
        let frame = RingFrame::for_tests();
        let robot = RobotParams::default();
        let readings = SonarReadings::new([3.0; 7]);
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let known = Known::new(None, None, pose);
        // A kept echo 6 cm from the body, ahead and a little left: the way to the target,
        // straight ahead, is shut, and so is every heading up to 30° either side of it.
        let recent = [DVec2::new(0.25, 0.06)];
        // The echo stays where it was read: the test moves the robot only where that does not
        // matter (turning on the spot, and driving off once the drive is decided).
        let at = |pose: Pose| Surroundings {
            readings: &readings,
            frame: &frame,
            robot: &robot,
            known: Known::new(None, None, pose),
            recent: &recent,
        };
        let target = DVec2::new(5.0, 0.0);
        let mut unstick = Unstick::default();
        let mut time = 0.0;
        while time < STUCK_TIME - 0.01 {
            assert_eq!(
                unstick.steer(time, target, &at(pose), 0.05),
                None,
                "at {time} s"
            );
            time += 0.01;
        }
        time = STUCK_TIME;
        let first = unstick
            .steer(time, target, &at(pose), 0.05)
            .expect("a drive");
        let (v, w) = body(first, &robot);
        assert_eq!(v, 0.0, "it turns on the spot first");
        assert!(
            w < 0.0,
            "it turns right, away from the echo on its left: {w}"
        );
        let chosen = unstick.escape.expect("under way").heading;
        let direction = DVec2::from_angle(chosen);
        let open = travel_toward(&readings, &frame, &known, &recent, direction);
        assert!(open >= ESCAPE_TRAVEL, "{chosen} rad leaves only {open} m");
        // No open heading lies nearer the target's bearing (0) on either side.
        for k in 0..HEADINGS {
            let offset = (k as f64 - (HEADINGS / 2) as f64) * HEADING_STEP;
            if offset.abs() < chosen.abs() - 1e-9 {
                let travel = travel_toward(
                    &readings,
                    &frame,
                    &known,
                    &recent,
                    DVec2::from_angle(offset),
                );
                assert!(travel < ESCAPE_TRAVEL, "{offset} rad was open ({travel} m)");
            }
        }
        let goal = unstick.goal().expect("a goal while driving");
        assert!((goal - direction * ESCAPE_DISTANCE).length() < 1e-12);
        // Turned to the heading, it drives along it ...
        let turned = Pose::new(DVec2::ZERO, chosen);
        let (v, _) = body(
            unstick
                .steer(time + 1.0, target, &at(turned), 0.05)
                .unwrap(),
            &robot,
        );
        assert_eq!(v, DRIVE_SPEED);
        // ... and gives the controllers back the wheel once it is far enough away.
        let away = Pose::new(direction * ESCAPE_DISTANCE, chosen);
        assert_eq!(unstick.steer(time + 3.0, target, &at(away), 0.05), None);
        assert_eq!(unstick.steer(time + 3.01, target, &at(away), 0.05), None);
        assert_eq!(unstick.goal(), None);
    }

    #[test]
    fn a_robot_that_moves_is_left_alone() {
        let frame = RingFrame::for_tests();
        let robot = RobotParams::default();
        let readings = SonarReadings::new([3.0; 7]);
        let mut unstick = Unstick::default();
        for step in 0..2000 {
            let time = step as f64 * 0.01;
            // Creeping at 0.03 m/s: slow, but it leaves the stuck radius every 5 s.
            let pose = Pose::new(DVec2::new(0.03 * time, 0.0), 0.0);
            let around = Surroundings {
                readings: &readings,
                frame: &frame,
                robot: &robot,
                known: Known::new(None, None, pose),
                recent: &[],
            };
            assert_eq!(
                unstick.steer(time, DVec2::new(9.0, 0.0), &around, 0.05),
                None
            );
        }
    }

    #[test]
    fn free_travel_along_several_directions_at_once_is_each_one_alone() {
        let frame = RingFrame::for_tests();
        let readings = SonarReadings::new([3.0, 3.0, 0.7, 0.9, 3.0, 0.4, 3.0]);
        let known = Known::new(None, None, Pose::new(DVec2::ZERO, 0.0));
        let recent = [DVec2::new(0.5, -0.1), DVec2::new(0.0, 0.6)];
        let directions = [
            DVec2::X,
            DVec2::Y,
            DVec2::from_angle(-0.4),
            DVec2::from_angle(0.3),
        ];
        let together =
            safety::free_travels(&readings, &frame, 0.2, 0.05, &known, &recent, directions);
        for (direction, travel) in directions.into_iter().zip(together) {
            let alone = travel_toward(&readings, &frame, &known, &recent, direction);
            assert_eq!(travel, alone, "{direction}");
        }
        let ahead = together[0];
        // Turned a quarter turn left, the echo 0.6 m to the left is in the way (the body's
        // 0.25 m of half width short of it), the one ahead is not.
        let left = travel_toward(&readings, &frame, &known, &recent, DVec2::Y);
        assert!((left - 0.35).abs() < 1e-9, "{left}");
        assert!(
            (ahead - (0.5 - (0.25f64 * 0.25 - 0.01).sqrt())).abs() < 1e-9,
            "{ahead}"
        );
    }
}
