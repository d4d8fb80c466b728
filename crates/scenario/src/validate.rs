//! The rules a parsed scenario must meet before it reaches the simulation. Bad input is the
//! scenario's to reject, with the field path, so that the sim can assume sane numbers and the
//! user learns what to fix. The geometry here is plain f64 math (signed distances, segment
//! tests) so it needs nothing from the sim and never panics.

use glam::DVec2;

use super::Scenario;
use super::locate::FieldPath;
use super::spec::{ArenaSpec, Coord, ObstacleSpec, RobotSpec, SonarSpec};
use fuzzynav_sim::ConfigError;
use fuzzynav_sim::SONAR_COUNT;
use fuzzynav_sim::geometry::{PolygonFault, polygon_fault};

/// The longest step the fixed-step loop accepts (s); beyond it the arc integration and the
/// sonar sampling get too coarse for the paper's speeds.
pub const MAX_DT_S: f64 = 0.1;

/// The longest simulated time limit accepted (s): one simulated hour, 360 000 steps at the
/// default τ (about a second of wall time for a trapped baseline, measured, and some 60 MB of
/// trace). Every bundled and generated scenario needs far less (the largest families a few
/// hundred seconds); a limit like 1e12 would let a trapped run go on for years without output.
pub const MAX_TIME_S: f64 = 3600.0;

/// Polygons are checked for self-intersection pairwise; this bounds that work.
pub const MAX_POLYGON_VERTICES: usize = 4096;

/// One broken rule: which field, and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Issue {
    /// Where in the scenario.
    pub path: FieldPath,
    /// What is wrong, in plain words.
    pub message: String,
}

#[derive(Default)]
struct Checker {
    issues: Vec<Issue>,
}

impl Checker {
    fn push(&mut self, path: FieldPath, message: impl Into<String>) {
        self.issues.push(Issue {
            path,
            message: message.into(),
        });
    }

    /// True when `v` is finite; records an issue otherwise.
    fn finite(&mut self, path: FieldPath, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            self.push(path, format!("must be a finite number, got {v}"));
            false
        }
    }

    fn coord(&mut self, path: FieldPath, c: Coord) -> bool {
        let a = self.finite(path.index(0), c.0);
        let b = self.finite(path.index(1), c.1);
        a && b
    }

    /// True when `v` is finite and > 0.
    fn positive(&mut self, path: FieldPath, v: f64) -> bool {
        if !self.finite(path.clone(), v) {
            return false;
        }
        if v > 0.0 {
            true
        } else {
            self.push(path, format!("must be positive, got {v}"));
            false
        }
    }

    /// True when `v` is finite and ≥ 0.
    fn non_negative(&mut self, path: FieldPath, v: f64) -> bool {
        if !self.finite(path.clone(), v) {
            return false;
        }
        if v >= 0.0 {
            true
        } else {
            self.push(path, format!("must not be negative, got {v}"));
            false
        }
    }
}

/// Every broken rule of `s`, in file order as far as possible; empty when `s` is valid.
pub fn issues(s: &Scenario) -> Vec<Issue> {
    let root = FieldPath::root();
    let mut c = Checker::default();

    if s.name.trim().is_empty() {
        c.push(root.field("name"), "must not be empty");
    }

    let arena_ok = check_arena(&mut c, &s.arena);

    // Start and target.
    let start_path = root.field("start");
    let target_path = root.field("target");
    let start_ok = c.finite(start_path.field("x"), s.start.x)
        & c.finite(start_path.field("y"), s.start.y)
        & c.finite(start_path.field("heading_deg"), s.start.heading_deg);
    let target_ok =
        c.finite(target_path.field("x"), s.target.x) & c.finite(target_path.field("y"), s.target.y);

    // Obstacles.
    let obstacles_path = root.field("obstacles");
    let mut obstacles_ok = true;
    for (i, o) in s.obstacles.iter().enumerate() {
        obstacles_ok &= check_obstacle(&mut c, obstacles_path.index(i), o);
    }

    let robot_ok = check_robot(&mut c, &s.robot);
    check_sonar(&mut c, &s.sonar);
    check_timing(&mut c, s);

    // Placement: only meaningful once the numbers involved are sane.
    if arena_ok && start_ok && target_ok && robot_ok && obstacles_ok {
        check_placement(&mut c, s);
    }

    // A safety net: whatever passes here must also pass the simulation's own checks, so that
    // building a run from a valid scenario never fails.
    if c.issues.is_empty()
        && let Err(e) = s.simulation_config().validate()
    {
        c.push(
            config_error_path(&e),
            format!("rejected by the simulation: {e}"),
        );
    }

    c.issues
}

/// The arena's corners and walls; whether they leave a usable interior.
fn check_arena(c: &mut Checker, a: &ArenaSpec) -> bool {
    let arena_path = FieldPath::root().field("arena");
    let corners_ok =
        c.coord(arena_path.field("min"), a.min) & c.coord(arena_path.field("max"), a.max);
    let wall_ok = c.positive(arena_path.field("wall_thickness"), a.wall_thickness);
    let mut arena_ok = corners_ok && wall_ok;
    if corners_ok {
        let size = a.max.to_dvec2() - a.min.to_dvec2();
        if !(size.x > 0.0 && size.y > 0.0) {
            c.push(
                arena_path.field("max"),
                format!(
                    "must lie above and to the right of arena.min (size {} x {} m)",
                    short(size.x),
                    short(size.y)
                ),
            );
            arena_ok = false;
        } else if wall_ok && !(size.x > 2.0 * a.wall_thickness && size.y > 2.0 * a.wall_thickness) {
            c.push(
                arena_path.field("wall_thickness"),
                format!(
                    "walls {} m thick leave no free interior in a {} x {} m arena",
                    a.wall_thickness,
                    short(size.x),
                    short(size.y)
                ),
            );
            arena_ok = false;
        }
    }
    arena_ok
}

/// The robot's sizes and speed limit; whether all are usable.
fn check_robot(c: &mut Checker, r: &RobotSpec) -> bool {
    let robot_path = FieldPath::root().field("robot");
    c.positive(robot_path.field("wheel_radius"), r.wheel_radius)
        & c.positive(robot_path.field("half_track"), r.half_track)
        & c.positive(robot_path.field("body_radius"), r.body_radius)
        & c.positive(
            robot_path.field("max_wheel_speed_rad_s"),
            r.max_wheel_speed_rad_s,
        )
}

/// The sonar ring: seven mounting angles, aperture, range, threshold and noise.
fn check_sonar(c: &mut Checker, so: &SonarSpec) {
    let sonar_path = FieldPath::root().field("sonar");
    let angles_path = sonar_path.field("mounting_angles_deg");
    if so.mounting_angles_deg.len() != SONAR_COUNT {
        c.push(
            angles_path.clone(),
            format!(
                "must list exactly {SONAR_COUNT} angles (sensors 1..{SONAR_COUNT}, left to right), got {}",
                so.mounting_angles_deg.len()
            ),
        );
    }
    for (i, &angle) in so.mounting_angles_deg.iter().enumerate() {
        if c.finite(angles_path.index(i), angle) && !(-180.0..=180.0).contains(&angle) {
            c.push(
                angles_path.index(i),
                format!("must be within [-180, 180] degrees, got {angle}"),
            );
        }
    }
    if c.positive(sonar_path.field("half_aperture_deg"), so.half_aperture_deg)
        && so.half_aperture_deg > 90.0
    {
        c.push(
            sonar_path.field("half_aperture_deg"),
            format!("must be at most 90 degrees, got {}", so.half_aperture_deg),
        );
    }
    let range_ok = c.positive(sonar_path.field("max_range"), so.max_range);
    if c.positive(
        sonar_path.field("detection_threshold"),
        so.detection_threshold,
    ) && range_ok
        && so.detection_threshold > so.max_range
    {
        c.push(
            sonar_path.field("detection_threshold"),
            format!(
                "must not exceed sonar.max_range ({} m), got {}",
                so.max_range, so.detection_threshold
            ),
        );
    }
    c.non_negative(sonar_path.field("noise_std"), so.noise_std);
}

/// The step, the time limit, the arrival radius and the loop timeout.
fn check_timing(c: &mut Checker, s: &Scenario) {
    let root = FieldPath::root();
    let dt_ok = c.finite(root.field("dt_s"), s.dt_s);
    if dt_ok && !(s.dt_s > 0.0 && s.dt_s <= MAX_DT_S) {
        c.push(
            root.field("dt_s"),
            format!("must be in (0, {MAX_DT_S}] s, got {}", s.dt_s),
        );
    }
    let max_time_ok = c.positive(root.field("max_time_s"), s.max_time_s);
    if max_time_ok && s.max_time_s > MAX_TIME_S {
        c.push(
            root.field("max_time_s"),
            format!(
                "must be at most {MAX_TIME_S} s (one simulated hour), got {}",
                s.max_time_s
            ),
        );
    } else if max_time_ok && dt_ok && s.max_time_s < s.dt_s {
        c.push(
            root.field("max_time_s"),
            format!(
                "must be at least one step (dt_s = {} s), got {}",
                s.dt_s, s.max_time_s
            ),
        );
    }
    c.positive(root.field("arrival_radius"), s.arrival_radius);
    if let Some(t) = s.loop_timeout_s {
        c.positive(root.field("loop_timeout_s"), t);
    }
}

/// The scenario field a simulation config error is about.
fn config_error_path(e: &ConfigError) -> FieldPath {
    let root = FieldPath::root();
    match e {
        ConfigError::Arena(_) => root.field("arena"),
        ConfigError::Obstacle { index, .. } => root.field("obstacles").index(*index),
        ConfigError::Blocked { what, .. } | ConfigError::NonFinite { what } => match *what {
            "target" => root.field("target"),
            w if w.starts_with("start") => root.field("start"),
            _ => root,
        },
        _ => root,
    }
}

/// Checks one obstacle's numbers and shape; true when it is usable for geometry.
fn check_obstacle(c: &mut Checker, path: FieldPath, o: &ObstacleSpec) -> bool {
    match o {
        ObstacleSpec::Rectangle {
            min,
            max,
            angle_deg,
            ..
        } => {
            let ok = c.coord(path.field("min"), *min)
                & c.coord(path.field("max"), *max)
                & c.finite(path.field("angle_deg"), *angle_deg);
            if !ok {
                return false;
            }
            let size = max.to_dvec2() - min.to_dvec2();
            if !(size.x > 0.0 && size.y > 0.0) {
                c.push(
                    path.field("max"),
                    format!(
                        "must exceed min in both x and y (zero or negative size {} x {} m)",
                        short(size.x),
                        short(size.y)
                    ),
                );
                return false;
            }
            true
        }
        ObstacleSpec::Circle { center, radius, .. } => {
            c.coord(path.field("center"), *center) & c.positive(path.field("radius"), *radius)
        }
        ObstacleSpec::Wall {
            from,
            to,
            thickness,
            ..
        } => {
            let ok = c.coord(path.field("from"), *from)
                & c.coord(path.field("to"), *to)
                & c.positive(path.field("thickness"), *thickness);
            if ok && from == to {
                c.push(
                    path.field("to"),
                    "must differ from `from` (zero-length wall)",
                );
                return false;
            }
            ok
        }
        ObstacleSpec::Polygon { vertices, .. } => {
            check_polygon(c, path.field("vertices"), vertices)
        }
    }
}

fn check_polygon(c: &mut Checker, path: FieldPath, vertices: &[Coord]) -> bool {
    let n = vertices.len();
    if n < 3 {
        c.push(
            path,
            format!("a polygon needs at least 3 vertices, got {n}"),
        );
        return false;
    }
    if n > MAX_POLYGON_VERTICES {
        c.push(
            path,
            format!("at most {MAX_POLYGON_VERTICES} vertices are supported, got {n}"),
        );
        return false;
    }
    let mut ok = true;
    for (j, v) in vertices.iter().enumerate() {
        ok &= c.coord(path.index(j), *v);
    }
    if !ok {
        return false;
    }
    let pts: Vec<DVec2> = vertices.iter().map(|v| v.to_dvec2()).collect();
    let Some(fault) = polygon_fault(&pts) else {
        return true;
    };
    match fault {
        PolygonFault::TooFewVertices(_) => unreachable!("counted above"),
        PolygonFault::RepeatedVertex(i) if i + 1 < n => c.push(
            path.index(i + 1),
            format!(
                "repeats the previous vertex ({}, {})",
                pts[i + 1].x,
                pts[i + 1].y
            ),
        ),
        PolygonFault::RepeatedVertex(_) => c.push(
            path.index(n - 1),
            "repeats vertex 0: polygons close themselves, do not repeat the first vertex",
        ),
        PolygonFault::Collinear => c.push(path, "has zero area (all vertices on one line)"),
        PolygonFault::SelfIntersecting { first, second } => c.push(
            path,
            format!(
                "is self-intersecting: edge {first} (vertex {first} to {}) meets edge {second} (vertex {second} to {}); \
                 list the vertices in order around the outline",
                (first + 1) % n,
                (second + 1) % n
            ),
        ),
        PolygonFault::ZeroArea => c.push(path, "has zero area"),
    }
    false
}

/// Signed distance from `p` to the obstacle (negative inside), in metres: the simulation's
/// shape of it measures ([`fuzzynav_sim::ObstacleShape::signed_distance`]).
pub fn signed_distance(o: &ObstacleSpec, p: DVec2) -> f64 {
    o.to_shape().signed_distance(p)
}

/// A computed number for a message: at most 6 decimals, trailing zeros trimmed, so that
/// `3.8 - 3.0` reads `0.8` rather than `0.7999999999999998`.
fn short(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

fn describe(i: usize, o: &ObstacleSpec) -> String {
    if o.name().is_empty() {
        format!("obstacles[{i}] ({})", o.kind())
    } else {
        format!("obstacles[{i}] ({} {:?})", o.kind(), o.name())
    }
}

/// Start and target must be in the arena's free interior and clear of the obstacles.
fn check_placement(c: &mut Checker, s: &Scenario) {
    let root = FieldPath::root();
    let a = &s.arena;
    let lo = a.min.to_dvec2() + DVec2::splat(a.wall_thickness);
    let hi = a.max.to_dvec2() - DVec2::splat(a.wall_thickness);
    let interior = format!(
        "[{}, {}] x [{}, {}]",
        short(lo.x),
        short(hi.x),
        short(lo.y),
        short(hi.y)
    );
    let r = s.robot.body_radius;
    let start = s.start.position();
    let target = s.target.to_dvec2();

    // Strict, as in the sim: a disc touching a wall or an obstacle is already in contact.
    if !(start.x - r > lo.x && start.x + r < hi.x && start.y - r > lo.y && start.y + r < hi.y) {
        c.push(
            root.field("start"),
            format!(
                "the robot's disc (radius {r} m) at ({}, {}) is not inside the arena's free interior {interior}",
                start.x, start.y
            ),
        );
    }
    if !(target.x > lo.x && target.x < hi.x && target.y > lo.y && target.y < hi.y) {
        c.push(
            root.field("target"),
            format!(
                "({}, {}) is outside the arena's free interior {interior}",
                target.x, target.y
            ),
        );
    }
    for (i, o) in s.obstacles.iter().enumerate() {
        if signed_distance(o, start) <= r {
            c.push(
                root.field("start"),
                format!(
                    "the robot's disc (radius {r} m) at ({}, {}) overlaps {}",
                    start.x,
                    start.y,
                    describe(i, o)
                ),
            );
        }
        if signed_distance(o, target) <= 0.0 {
            c.push(
                root.field("target"),
                format!(
                    "({}, {}) lies inside {}",
                    target.x,
                    target.y,
                    describe(i, o)
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_distances() {
        let circle = ObstacleSpec::Circle {
            name: String::new(),
            center: Coord(0.0, 0.0),
            radius: 1.0,
        };
        assert!((signed_distance(&circle, DVec2::new(3.0, 0.0)) - 2.0).abs() < 1e-12);
        assert!(signed_distance(&circle, DVec2::ZERO) < 0.0);
        let rect = ObstacleSpec::Rectangle {
            name: String::new(),
            min: Coord(-1.0, -0.5),
            max: Coord(1.0, 0.5),
            angle_deg: 90.0,
        };
        // Rotated 90°: now 1 wide in x, 2 tall in y.
        assert!((signed_distance(&rect, DVec2::new(1.5, 0.0)) - 1.0).abs() < 1e-9);
        assert!(signed_distance(&rect, DVec2::new(0.0, 0.9)) < 0.0);
        let wall = ObstacleSpec::Wall {
            name: String::new(),
            from: Coord(0.0, 0.0),
            to: Coord(0.0, 4.0),
            thickness: 0.2,
        };
        assert!((signed_distance(&wall, DVec2::new(1.1, 2.0)) - 1.0).abs() < 1e-9);
        let tri = ObstacleSpec::Polygon {
            name: String::new(),
            vertices: vec![Coord(0.0, 0.0), Coord(4.0, 0.0), Coord(0.0, 4.0)],
        };
        assert!(signed_distance(&tri, DVec2::new(1.0, 1.0)) < 0.0);
        assert!((signed_distance(&tri, DVec2::new(1.0, -2.0)) - 2.0).abs() < 1e-12);
    }
}
