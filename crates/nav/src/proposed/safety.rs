//! The emergency layer under the fuzzy controllers: it never lets the body touch what the
//! sonars see. The motion controller's rules keep the robot off walls in the situations they
//! were written for; in a doorway, among poles or at a corner passing the edge of a cone they
//! can still drive it into an obstacle. This layer predicts the disc's path for a short horizon
//! under the commanded wheel speeds and, if any point the readings allow an obstacle to be at
//! comes within the body radius plus a margin, slows the forward speed, down to turning on the
//! spot (a disc turning in place sweeps nothing). Backing up, which the sonars cannot see, is
//! allowed only where memory knows the way behind is clear.

use glam::DVec2;

use super::sightings::FreeSightings;
use crate::memory::OccupancyMemory;
use crate::ring::{ARC_FRACTIONS, RingFrame};
use fuzzynav_sim::{Pose, RobotParams, SonarReadings, WheelSpeeds};

/// The constants of the emergency layer (m, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyParams {
    /// How far ahead in time the disc's path is checked.
    pub(crate) horizon: f64,
    /// Clearance kept beyond the body radius (covers sonar noise of a few centimetres).
    pub margin: f64,
    /// When the forward speed had to go, the robot turns at least this fast (rad/s) toward
    /// the more open side, so it never stands still.
    pub(crate) min_turn: f64,
    /// Cruise: with the body's clearance ahead (d_F) at `cruise_from` or less, the wheel
    /// speeds are the motion controller's; from there to `cruise_full` they are scaled up,
    /// turn radius kept, until the faster wheel runs at the motor limit. `None` leaves the
    /// controller's speeds alone.
    pub cruise: Option<(f64, f64)>,
}

impl Default for SafetyParams {
    fn default() -> Self {
        Self {
            horizon: 0.5,
            margin: 0.05,
            min_turn: 1.2,
            cruise: Some((0.8, 1.6)),
        }
    }
}

/// Angular samples of each cone's arc at its reading (fractions of the half aperture).
const ARC_SAMPLES: [f64; 5] = ARC_FRACTIONS;
/// Points in time along the horizon (fractions of it).
const TIME_SAMPLES: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];
/// Forward speed fractions tried at the commanded turn, fastest first.
const SPEED_FRACTIONS: [f64; 2] = [0.6, 0.3];

/// Which way the robot turns on the spot while no way ahead keeps clear, kept until one does.
/// The side the nearest echo lies on flips as the robot turns; chosen afresh every step, the
/// turn flipped with it, and a robot wedged between two poles rocked on the spot until the
/// loop timeout.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct SpinLatch {
    direction: Option<f64>,
}

/// What the layer judges a command against: the step's readings, the ring's geometry, the
/// body, what the robot knows besides (memory and the fine sightings, none in unit tests), and
/// the near echoes the ring lost sight of (robot frame), all at the robot's pose.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Surroundings<'a> {
    pub readings: &'a SonarReadings,
    pub frame: &'a RingFrame,
    pub robot: &'a RobotParams,
    pub known: Known<'a>,
    pub recent: &'a [DVec2],
}

/// What the robot knows of its surroundings besides this step's readings, at its pose: the
/// evidence grid and the fine sightings (either absent in unit tests).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Known<'a> {
    pub memory: Option<&'a OccupancyMemory>,
    pub sightings: Option<&'a FreeSightings>,
    pub pose: Pose,
    /// The heading as a unit vector, turned once per step: the layer asks about dozens of
    /// points, and a sine and cosine for each cost more than the rest of the question.
    rotation: DVec2,
}

impl<'a> Known<'a> {
    pub fn new(
        memory: Option<&'a OccupancyMemory>,
        sightings: Option<&'a FreeSightings>,
        pose: Pose,
    ) -> Self {
        Self {
            memory,
            sightings,
            pose,
            rotation: pose.direction(),
        }
    }

    /// A point of the robot frame in the world.
    fn world(&self, point: DVec2) -> DVec2 {
        self.pose.position + self.rotation.rotate(point)
    }
}

/// Limits `speeds` so the predicted disc keeps clear of every point the readings allow.
/// Returns the speeds unchanged when nothing is near. `spin` carries the direction of a turn
/// on the spot from one step to the next; it is updated here only, from what comes out.
pub(crate) fn limit(
    params: &SafetyParams,
    speeds: WheelSpeeds,
    around: &Surroundings<'_>,
    spin: &mut SpinLatch,
) -> WheelSpeeds {
    let limited = limit_once(params, speeds, around, spin.direction);
    let robot = around.robot;
    // The latch follows whoever turns on the spot (the motion rules' own spins included, or
    // the layer's spin would undo theirs every other step), and lets go once the robot moves.
    // The motion rules' spins are not exact: a wheel a hundredth of a rad/s faster than the
    // other is still a turn on the spot, and taken as moving on it let the latch go, so a
    // robot wedged among poles rocked between their right spin and the layer's left one.
    let v = 0.5 * robot.wheel_radius * (limited.left + limited.right);
    let w = limited.right - limited.left;
    if v > ON_THE_SPOT {
        spin.direction = None;
    } else if v >= 0.0 && w != 0.0 {
        spin.direction = Some(w.signum());
    }
    limited
}

/// Below this forward speed (m/s) a turn counts as on the spot: it sweeps less than a
/// millimetre ahead in the emergency layer's horizon.
const ON_THE_SPOT: f64 = 0.002;

fn limit_once(
    params: &SafetyParams,
    speeds: WheelSpeeds,
    around: &Surroundings<'_>,
    spin: Option<f64>,
) -> WheelSpeeds {
    let &Surroundings {
        readings,
        frame,
        robot,
        known,
        recent,
    } = around;
    let (memory, pose) = (known.memory, known.pose);
    let r = robot.wheel_radius;
    let l = robot.half_track;
    let v = 0.5 * r * (speeds.left + speeds.right);
    let w = 0.5 * r * (speeds.right - speeds.left) / l;
    let reach = robot.body_radius + params.margin + v.abs() * params.horizon;
    if v < 0.0 {
        // Backing up: only into space memory has seen free.
        let behind = pose.position - known.rotation * (robot.body_radius + 0.1 + v.abs());
        let clear = memory.is_some_and(|m| {
            m.segment_clear(pose.position, behind)
                && rear_clear(m, &known, robot.body_radius, 0.1 + v.abs())
        }) && path_clear(
            recent,
            v,
            w,
            params.horizon,
            robot.body_radius + params.margin,
        );
        // While the robot spins on the spot, backing up turning the other way undoes the spin
        // (it rocked between two poles, and backed into one the memory line test misses).
        let against_spin = spin.is_some_and(|d| w * d < 0.0);
        return if clear && !against_spin {
            speeds
        } else {
            let turn = turn_or(w, params.min_turn, readings);
            let direction = spin.unwrap_or(turn.signum());
            from_body(0.0, direction * turn.abs(), robot)
        };
    }
    if v == 0.0 {
        return speeds;
    }
    let near = readings
        .ranges
        .iter()
        .any(|&range| range + frame.body_radius < reach + NEAR_SLACK)
        || recent.iter().any(|p| p.length() < reach + NEAR_SLACK);
    let remembered = |v: f64, w: f64| {
        memory.is_some_and(|m| hits_memory(m, &known, v, w, params.horizon, robot.body_radius))
    };
    if !near && !remembered(v, w) {
        return speeds;
    }
    let (mut points, mut count) = candidate_points(readings, frame, reach, &known);
    for p in recent {
        if count < points.len() && p.length() < reach + 0.3 {
            points[count] = *p;
            count += 1;
        }
    }
    let obstacle_points = &points[..count];
    let clearance = robot.body_radius + params.margin;
    let turning = std::cell::Cell::new(Turning::new(w, params.horizon));
    let clear = |v: f64, w: f64| {
        if turning.get().w != w {
            turning.set(Turning::new(w, params.horizon));
        }
        path_clear_turning(
            obstacle_points,
            v,
            &turning.get(),
            params.horizon,
            clearance,
        ) && !remembered(v, w)
    };
    if clear(v, w) {
        return speeds;
    }
    for fraction in SPEED_FRACTIONS {
        if clear(v * fraction, w) {
            return from_body(v * fraction, w, robot);
        }
    }
    // Slowing alone does not free the way: turn away from the nearest point the readings allow
    // an obstacle at, as little as works, and creep on.
    let away = nearest_side(obstacle_points);
    let w_max = robot.max_angular_speed();
    for turn in TURN_FRACTIONS {
        for fraction in [0.6, 0.3] {
            let (v_try, w_try) = (v * fraction, away * turn * w_max);
            if clear(v_try, w_try) {
                return from_body(v_try, w_try, robot);
            }
        }
    }
    let direction = spin.unwrap_or(away);
    let w = if w.abs() >= params.min_turn && w.signum() == direction {
        w
    } else {
        direction * params.min_turn.max(w.abs())
    };
    from_body(0.0, w, robot)
}

/// Turn rates tried when turning away (fractions of the fastest spin).
const TURN_FRACTIONS: [f64; 3] = [0.25, 0.5, 1.0];

/// +1 (turn left) when the nearest candidate point is on the right, −1 otherwise.
fn nearest_side(points: &[DVec2]) -> f64 {
    let nearest = points
        .iter()
        .min_by(|a, b| a.length_squared().total_cmp(&b.length_squared()));
    match nearest {
        Some(p) if p.y > 0.0 => -1.0,
        _ => 1.0,
    }
}

/// The body velocity back to wheel speeds.
pub(crate) fn from_body(v: f64, w: f64, robot: &RobotParams) -> WheelSpeeds {
    let r = robot.wheel_radius;
    let l = robot.half_track;
    WheelSpeeds {
        left: (v - w * l) / r,
        right: (v + w * l) / r,
    }
}

/// Directions of the rear half of the body's edge, in the robot frame (90° to 270°).
const REAR_EDGE: [DVec2; 7] = [
    DVec2::new(0.0, 1.0),
    DVec2::new(-0.5, 0.866_025_403_784_438_6),
    DVec2::new(-0.866_025_403_784_438_6, 0.5),
    DVec2::new(-1.0, 0.0),
    DVec2::new(-0.866_025_403_784_438_6, -0.5),
    DVec2::new(-0.5, -0.866_025_403_784_438_6),
    DVec2::new(0.0, -1.0),
];

/// Whether the rear half of the body's edge, moved back by up to `distance`, stays out of the
/// cells memory holds occupied. The line test along the axis alone let a robot back, turning,
/// into a pole beside its rear (the line starts in cells the wall's inflation blocks, which
/// it skips so a robot against a wall can still leave).
fn rear_clear(
    memory: &OccupancyMemory,
    known: &Known<'_>,
    body_radius: f64,
    distance: f64,
) -> bool {
    let (pose, rotation) = (known.pose, known.rotation);
    let reach = body_radius + MEMORY_MARGIN;
    [0.5, 1.0].iter().all(|&fraction| {
        let centre = pose.position - rotation * (distance * fraction);
        REAR_EDGE.iter().all(|&edge| {
            let point = centre + rotation.rotate(edge) * reach;
            !memory.is_occupied(memory.cell_of(point))
        })
    })
}

/// The commanded turn, sped up to `min_turn` when it is too slow to free the robot (toward the
/// more open side when there was no turn at all).
fn turn_or(w: f64, min_turn: f64, readings: &SonarReadings) -> f64 {
    if w.abs() >= min_turn {
        return w;
    }
    let left: f64 = readings.ranges[..3].iter().sum();
    let right: f64 = readings.ranges[4..].iter().sum();
    if w != 0.0 {
        min_turn * w.signum()
    } else if left >= right {
        min_turn
    } else {
        -min_turn
    }
}

/// The wheel speeds scaled up for open space (see [`SafetyParams::cruise`]): only when both
/// wheels drive forward, by one factor for both, so the path's curvature is the controller's.
/// The motion rules' fastest output is a centroid below the motor limit (0.46 m/s of 0.5) and
/// wall following runs at 0.375 m/s: in open space the robot took 1.22 times the fastest
/// possible time on a straight line, and a quarter more than that along walls.
pub fn cruise(
    params: &SafetyParams,
    speeds: WheelSpeeds,
    d_front: f64,
    readings: &SonarReadings,
    robot: &RobotParams,
) -> WheelSpeeds {
    let Some((from, full)) = params.cruise else {
        return speeds;
    };
    let top = speeds.left.max(speeds.right);
    if !(speeds.left > 0.0 && speeds.right > 0.0 && top < robot.max_wheel_speed) || full <= from {
        return speeds;
    }
    // Among poles the side cones' echoes matter as much as the way ahead: the ramp also
    // follows the nearest reading, over half the range of d_F's.
    let nearest = readings
        .ranges
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let t = ((d_front - from) / (full - from))
        .min((nearest - 0.5 * from) / (0.5 * (full - from)))
        .clamp(0.0, 1.0);
    let factor = 1.0 + t * (robot.max_wheel_speed / top - 1.0);
    WheelSpeeds {
        left: speeds.left * factor,
        right: speeds.right * factor,
    }
}

/// The margin (m) [`free_travels`] keeps for the motion rules' d_F: less than the
/// emergency layer's own 5 cm, which guards the commanded motion anyway. With the layer's
/// margin here too, a corner 10 cm beside the body (a comb's tooth passed on the way round)
/// put an arc sample just inside the band, d_F read a few centimetres, and the
/// target-reaching rules crept past it at 0.05 m/s for seconds while the layer would have let
/// the robot drive on.
pub(crate) const FRONT_MARGIN: f64 = 0.02;

/// How far the body can drive along each of `directions` (unit vectors in the robot frame;
/// `DVec2::X` is straight ahead) before it comes within `margin` of a point the readings allow
/// an obstacle at (memory's seen-through cells excluded, as in [`limit`]), capped at the sonar
/// range: as if the robot had turned on the spot to each with the same readings. The paper's
/// d_F is the least reading of sensors 3–5, whose ±30° cones see the side walls of a
/// corridor: in a 1.5 m corridor d_F read "near" with nothing ahead, and the motion rules for
/// target reaching spun or crept (44 % of the steps of a dead-end run below 0.2 m/s). This is
/// the clearance those rules mean. All directions are measured in one pass: each arc is asked
/// of memory and the sightings once, whichever directions it lies across, and those questions
/// are most of the cost.
pub(crate) fn free_travels<const N: usize>(
    readings: &SonarReadings,
    frame: &RingFrame,
    body_radius: f64,
    margin: f64,
    known: &Known<'_>,
    recent: &[DVec2],
    directions: [DVec2; N],
) -> [f64; N] {
    let half_width = body_radius + margin;
    // Coordinates along each direction and across it.
    let local = |p: &DVec2, d: DVec2| DVec2::new(p.dot(d), d.perp_dot(*p));
    let in_the_way = |p: DVec2| p.x > 0.0 && p.y.abs() < half_width;
    let mut travel = [frame.max_range; N];
    let mut cut = |p: &DVec2| {
        for (travel, &d) in travel.iter_mut().zip(&directions) {
            let p = local(p, d);
            if in_the_way(p) {
                *travel = travel.min(p.x - (half_width * half_width - p.y * p.y).sqrt());
            }
        }
    };
    for p in recent {
        cut(p);
    }
    for (i, &range) in readings.ranges.iter().enumerate() {
        if range >= frame.max_range {
            continue;
        }
        let points = frame.arc[i].map(|arc| frame.apex[i] + range * arc);
        if !points
            .iter()
            .any(|p| directions.iter().any(|&d| in_the_way(local(p, d))))
        {
            continue;
        }
        for (p, counts) in points.iter().zip(counted(&points, known, body_radius)) {
            if counts {
                cut(p);
            }
        }
    }
    travel.map(|t| t.max(0.0))
}

/// Beyond this distance from the robot's centre (m) the fine sightings are not asked: they
/// only vouch for what cones saw within 0.6 m of their apexes, on the body's edge.
const SIGHTINGS_REACH: f64 = 0.8;

/// Whether the space at `point` (robot frame) is known empty: memory has seen through its cell,
/// or the fine sightings vouch for it. Memory never for points within a cell and a half of the
/// body's edge: the cells the body stands on are cleared every scan, and they reach beyond its
/// edge, so they cannot vouch for the space right next to it; the sightings can, since a cone
/// vouches only for cells wholly inside it.
fn seen_through(known: &Known<'_>, point: DVec2, body_radius: f64) -> bool {
    let world = || known.world(point);
    let distance_squared = point.length_squared();
    known.memory.is_some_and(|m| {
        let near = body_radius + 1.5 * m.params().cell;
        distance_squared > near * near && m.is_seen_free(world())
    }) || (distance_squared < SIGHTINGS_REACH * SIGHTINGS_REACH
        && known.sightings.is_some_and(|s| s.vouches(world())))
}

/// Which of a cone's arc samples count as places the echo may have come from: all but those
/// memory has seen through, unless memory rules out the whole arc (it then disagrees with
/// the reading, and the reading wins).
fn counted(
    points: &[DVec2; ARC_SAMPLES.len()],
    known: &Known<'_>,
    body_radius: f64,
) -> [bool; ARC_SAMPLES.len()] {
    let seen = points.map(|p| seen_through(known, p, body_radius));
    if seen.iter().all(|&s| s) {
        [true; ARC_SAMPLES.len()]
    } else {
        seen.map(|s| !s)
    }
}

/// A reading is looked at closely when it is within this of the reach (m): the points on an
/// arc's edge and in the strips between cones lie nearer the body than the reading itself.
const NEAR_SLACK: f64 = 0.1;

/// At most this many candidate points (every arc sample of every cone, the strips, and the
/// recent echoes the ring lost sight of).
const MAX_POINTS: usize = fuzzynav_sim::SONAR_COUNT * ARC_SAMPLES.len()
    + fuzzynav_sim::SONAR_COUNT
    + super::echoes::MAX_RECENT;

/// Points on each near cone's arc at its reading, in the robot frame (x ahead, y left). A
/// sonar does not tell where on its arc the echo came from, so every sample counts, except
/// those memory has seen through: in a 1 m corridor the samples of the ±30° cones nearest the
/// axis otherwise stood in the corridor's middle, and the robot crawled at a tenth of its
/// speed. When memory rules out a whole arc (it disagrees with the reading), all of it counts.
fn candidate_points(
    readings: &SonarReadings,
    frame: &RingFrame,
    reach: f64,
    known: &Known<'_>,
) -> ([DVec2; MAX_POINTS], usize) {
    let mut points = [DVec2::ZERO; MAX_POINTS];
    let mut count = 0;
    for (i, &range) in readings.ranges.iter().enumerate() {
        if range >= frame.max_range || range + frame.body_radius >= reach + 0.3 {
            continue;
        }
        let arc = frame.arc[i].map(|direction| frame.apex[i] + range * direction);
        for (point, counts) in arc.into_iter().zip(counted(&arc, known, frame.body_radius)) {
            if counts {
                points[count] = point;
                count += 1;
            }
        }
    }
    // The strips between adjacent cones: each cone's apex sits on the body's edge, so the
    // edges of neighbouring cones are parallel, about 0.1 m apart, and nothing between them
    // is ever read. Something there is taken to be as near as the nearer neighbour's echo, as
    // a wall running on from one cone into the next would be (a wall's end lying in a strip
    // touched the body in the 50-obstacle bench scene).
    for i in 0..frame.strip.len() {
        let range = readings.ranges[i].min(readings.ranges[i + 1]);
        if range >= frame.max_range || range + frame.body_radius >= reach + 0.3 {
            continue;
        }
        let point = frame.strip[i].0 + range * frame.strip[i].1;
        if !seen_through(known, point, frame.body_radius) {
            points[count] = point;
            count += 1;
        }
    }
    (points, count)
}

/// Directions of the body's leading edge checked against memory, as unit vectors in the
/// robot frame: 0, ±0.3, ±0.6, ±0.9 and ±1.3 rad from the heading (the last two cover the
/// strips between the ±30°/±60° and ±60°/±90° cones, and are checked at the body radius
/// itself, see [`hits_memory`]).
const LEADING_EDGE: [DVec2; 9] = [
    DVec2::new(0.267498828624587, -0.963558185417193),
    DVec2::new(0.621609968270664, -0.783326909627483),
    DVec2::new(0.825335614909678, -0.564642473395035),
    DVec2::new(0.955336489125606, -0.295520206661340),
    DVec2::new(1.000000000000000, 0.000000000000000),
    DVec2::new(0.955336489125606, 0.295520206661340),
    DVec2::new(0.825335614909678, 0.564642473395035),
    DVec2::new(0.621609968270664, 0.783326909627483),
    DVec2::new(0.267498828624587, 0.963558185417193),
];
/// How far beyond the body radius the leading edge is checked against memory (m).
const MEMORY_MARGIN: f64 = 0.03;

/// Whether the body's leading edge, following (v, w) from `pose`, enters a cell memory holds
/// occupied. Adjacent cones, 30° apart with their apexes on the body's edge, leave a strip
/// about 0.1 m wide between their parallel edges that neither sees: a thin wall's end lying
/// along it is invisible to the readings (the only collision of the 50-obstacle bench scene),
/// but memory may have seen it from another pose.
fn hits_memory(
    memory: &OccupancyMemory,
    known: &Known<'_>,
    v: f64,
    w: f64,
    horizon: f64,
    body_radius: f64,
) -> bool {
    // No occupied cell within the proximity radius (0.7 m): nothing to reach in the horizon.
    if memory.proximity(memory.cell_of(known.pose.position)) == 0 {
        return false;
    }
    let rotation = known.rotation;
    let reach = body_radius + MEMORY_MARGIN;
    let dt = horizon / TIME_SAMPLES.len() as f64;
    let step = DVec2::from_angle(w * dt);
    let mut turned = DVec2::X;
    (1..=TIME_SAMPLES.len()).any(|k| {
        turned = step.rotate(turned);
        let t = k as f64 * dt;
        let centre = if w.abs() < 1e-9 {
            DVec2::new(v * t, 0.0)
        } else {
            DVec2::new(v / w * turned.y, v / w * (1.0 - turned.x))
        };
        let centre = known.pose.position + rotation.rotate(centre);
        let heading = rotation.rotate(turned);
        LEADING_EDGE.iter().any(|&edge| {
            // The side of the edge hardly moves toward what is beside it: there the body
            // itself, not a margin beyond it, must stay out of occupied cells.
            let reach = if edge.x > 0.5 { reach } else { body_radius };
            let point = centre + reach * heading.rotate(edge);
            memory.is_occupied(memory.cell_of(point))
                && !known.sightings.is_some_and(|s| s.vouches(point))
        })
    })
}

/// Whether the disc following (v, w) from the origin keeps `clearance` from every point.
fn path_clear(points: &[DVec2], v: f64, w: f64, horizon: f64, clearance: f64) -> bool {
    path_clear_turning(points, v, &Turning::new(w, horizon), horizon, clearance)
}

/// The heading's sine and cosine at each of [`TIME_SAMPLES`] for one turn rate: the layer
/// tries several forward speeds at the same rate, and the sines were a tenth of its time.
#[derive(Debug, Clone, Copy)]
struct Turning {
    w: f64,
    sin_cos: [(f64, f64); TIME_SAMPLES.len()],
}

impl Turning {
    fn new(w: f64, horizon: f64) -> Self {
        Self {
            w,
            sin_cos: TIME_SAMPLES.map(|fraction| (w * (fraction * horizon)).sin_cos()),
        }
    }
}

/// [`path_clear`] with the turn's sines already taken.
fn path_clear_turning(
    points: &[DVec2],
    v: f64,
    turning: &Turning,
    horizon: f64,
    clearance: f64,
) -> bool {
    let w = turning.w;
    TIME_SAMPLES
        .iter()
        .zip(turning.sin_cos)
        .all(|(&fraction, (sin, cos))| {
            let t = fraction * horizon;
            let centre = if w.abs() < 1e-9 {
                DVec2::new(v * t, 0.0)
            } else {
                DVec2::new(v / w * sin, v / w * (1.0 - cos))
            };
            // A point already inside the clearance (a pole that slipped in through a blind
            // strip, sonar noise) must not come nearer, but the robot may leave it: asking for
            // the full clearance there left only spins on the spot, and a robot beside a 4 cm
            // speck turned in place until the loop timeout.
            points.iter().all(|p| {
                let limit = (clearance * clearance).min(p.length_squared() - 1e-9);
                p.distance_squared(centre) >= limit
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_sim::{SonarParams, SonarRing};

    /// [`limit`] with the default parameters and ring, at the origin, with no memory, no
    /// points and a fresh latch: the one setting the single-step tests share.
    fn limit_at_origin(
        speeds: WheelSpeeds,
        readings: &SonarReadings,
        robot: &RobotParams,
    ) -> WheelSpeeds {
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        let around = Surroundings {
            readings,
            frame: &RingFrame::new(&sonar),
            robot,
            known: Known::new(None, None, Pose::new(DVec2::ZERO, 0.0)),
            recent: &[],
        };
        limit(
            &SafetyParams::default(),
            speeds,
            &around,
            &mut SpinLatch::default(),
        )
    }

    #[test]
    fn a_wall_just_ahead_stops_the_forward_motion_but_not_the_turn() {
        let robot = RobotParams::default();
        let readings = SonarReadings::new([3.0, 3.0, 3.0, 0.08, 3.0, 3.0, 3.0]);
        let fast = WheelSpeeds::new(9.0, 9.0);
        let out = limit_at_origin(fast, &readings, &robot);
        let v = 0.5 * robot.wheel_radius * (out.left + out.right);
        assert!(v.abs() < 1e-9, "forward speed {v}");
        assert!((out.right - out.left).abs() > 1.0, "it turns: {out:?}");
    }

    #[test]
    fn cruise_scales_both_wheels_to_the_limit_only_in_open_space() {
        let params = SafetyParams::default();
        let robot = RobotParams::default();
        let speeds = WheelSpeeds::new(7.5, 6.0);
        let open = SonarReadings::new([3.0; 7]);
        let out = cruise(&params, speeds, 3.0, &open, &robot);
        assert!((out.left - robot.max_wheel_speed).abs() < 1e-12, "{out:?}");
        // The turn radius is kept: both wheels by one factor.
        assert!((out.right / out.left - 0.8).abs() < 1e-12);
        // Near a wall ahead, or with a pole beside the robot, nothing changes.
        assert_eq!(cruise(&params, speeds, 0.5, &open, &robot), speeds);
        let mut beside = [3.0; 7];
        beside[0] = 0.3;
        let beside = SonarReadings::new(beside);
        assert_eq!(cruise(&params, speeds, 3.0, &beside, &robot), speeds);
        // A wheel driving backwards (a turn on the spot) is left alone.
        let spin = WheelSpeeds::new(-3.0, 3.0);
        assert_eq!(cruise(&params, spin, 3.0, &open, &robot), spin);
    }

    #[test]
    fn a_point_inside_the_clearance_may_be_left_but_not_approached() {
        let clearance = 0.25;
        // A speck 0.22 m ahead and slightly right: inside the clearance already.
        let speck = [DVec2::new(0.2, -0.09)];
        assert!(
            !path_clear(&speck, 0.3, 0.0, 0.5, clearance),
            "straight on comes nearer"
        );
        assert!(
            path_clear(&speck, 0.0, 1.0, 0.5, clearance),
            "a spin keeps the distance"
        );
        assert!(
            path_clear(&speck, -0.2, 0.0, 0.5, clearance),
            "backing away is allowed"
        );
    }

    #[test]
    fn open_space_changes_nothing() {
        let robot = RobotParams::default();
        let readings = SonarReadings::new([3.0; 7]);
        let speeds = WheelSpeeds::new(9.0, 7.0);
        let out = limit_at_origin(speeds, &readings, &robot);
        assert_eq!(out, speeds);
    }

    fn blocked_ahead() -> (SonarRing, RobotParams, SonarReadings) {
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        let readings = SonarReadings::new([3.0, 3.0, 3.0, 0.08, 3.0, 3.0, 3.0]);
        (sonar, RobotParams::default(), readings)
    }

    fn turn_of(out: WheelSpeeds) -> f64 {
        (out.right - out.left).signum()
    }

    #[test]
    fn a_spin_on_the_spot_keeps_its_direction_until_the_robot_moves() {
        let (sonar, robot, readings) = blocked_ahead();
        let frame = RingFrame::new(&sonar);
        let params = SafetyParams::default();
        let mut spin = SpinLatch::default();
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let run = |speeds: WheelSpeeds, readings: &SonarReadings, spin: &mut SpinLatch| {
            let around = Surroundings {
                readings,
                frame: &frame,
                robot: &robot,
                known: Known::new(None, None, pose),
                recent: &[],
            };
            limit(&params, speeds, &around, spin)
        };
        let first = run(WheelSpeeds::new(9.0, 9.5), &readings, &mut spin);
        // The motion rules now ask to turn the other way: the spin goes on as it was.
        let second = run(WheelSpeeds::new(9.5, 9.0), &readings, &mut spin);
        assert_eq!(turn_of(first), turn_of(second), "{first:?} then {second:?}");
        // A pure turn the rules command themselves is followed, and then held.
        let own = run(WheelSpeeds::new(4.0, -4.0), &readings, &mut spin);
        assert_eq!(turn_of(own), -1.0);
        let held = run(WheelSpeeds::new(9.0, 9.5), &readings, &mut spin);
        assert_eq!(turn_of(held), -1.0, "{held:?}");
        // Once the way is open and the robot moves, the latch lets go.
        let open = SonarReadings::new([3.0; 7]);
        let moving = run(WheelSpeeds::new(9.5, 9.0), &open, &mut spin);
        assert!(moving.left + moving.right > 0.0);
        assert_eq!(spin, SpinLatch::default());
    }

    #[test]
    fn it_does_not_back_into_a_remembered_pole_beside_its_rear() {
        let (sonar, robot, _) = blocked_ahead();
        let readings = SonarReadings::new([3.0; 7]);
        let pose = Pose::new(DVec2::new(2.0, 2.0), 0.0);
        let mut memory = OccupancyMemory::new(
            crate::memory::MemoryParams::default(),
            pose.position,
            DVec2::new(8.0, 2.0),
        );
        // A pole just beside the body's right rear: the line test along the axis starts in
        // the cells its inflation blocks, skips them, and finds the way back clear.
        memory.mark_occupied(pose.position + DVec2::new(-0.05, -0.215));
        assert!(memory.segment_clear(pose.position, pose.position - DVec2::new(0.6, 0.0)));
        let backing = WheelSpeeds::new(-5.0, -4.0);
        let back = |memory: &OccupancyMemory| {
            let around = Surroundings {
                readings: &readings,
                frame: &RingFrame::new(&sonar),
                robot: &robot,
                known: Known::new(Some(memory), None, pose),
                recent: &[],
            };
            limit(
                &SafetyParams::default(),
                backing,
                &around,
                &mut SpinLatch::default(),
            )
        };
        let out = back(&memory);
        let v = 0.5 * robot.wheel_radius * (out.left + out.right);
        assert!(v.abs() < 1e-9, "it backed up: {out:?}");
        // With the pole gone, backing up is allowed.
        let open = OccupancyMemory::new(
            crate::memory::MemoryParams::default(),
            pose.position,
            DVec2::new(8.0, 2.0),
        );
        assert_eq!(back(&open), backing);
    }
}
