//! The random scenario generator: seeded arenas with convex obstacles (rectangles, circles,
//! convex polygons) and concave ones (U and L shapes as polygons), with the target guaranteed
//! reachable from the start by the shortest-path reference, so batch runs can cover thousands of
//! layouts the controllers were never tuned on.
//!
//! Each layout is a pure function of the parameters and the seed (PCG64 seeded from it), so a
//! seed names a layout. Coordinates are rounded to the millimetre before the checks, so the
//! file written is exactly the layout that was checked. The navigation families (U traps,
//! combs, pole fields, …) are in [`families`].

pub mod families;

use std::f64::consts::{PI, TAU};

use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::shortest_path::{ReferenceOptions, scenario_shortest_path};
use fuzzynav_nav::Method;
use fuzzynav_scenario::{
    ArenaSpec, Coord, DEFAULT_ARRIVAL_RADIUS, DEFAULT_DT_S, ObstacleSpec, PointSpec, RobotSpec,
    Scenario, SonarSpec, StartSpec,
};

/// Largest body radius (m) the obstacle size ranges are made for (U shapes must let it in).
pub(crate) const MAX_BODY_RADIUS: f64 = 0.6;

/// What kind of layouts to draw; SI units. The defaults give the paper's 12 × 8 m arena with
/// six convex and two concave obstacles.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorParams {
    /// Arena size (m); its lower-left corner is the origin.
    pub arena_size: DVec2,
    /// Thickness of the arena walls (m).
    pub wall_thickness: f64,
    /// How many rectangles, circles and convex polygons to place.
    pub convex: usize,
    /// How many U and L shapes to place.
    pub concave: usize,
    /// Start and target at least this far apart (m), so the robot has to cross the field.
    pub min_start_target_distance: f64,
    /// Extra clearance (m) the reachability check demands beyond the body radius, so "reachable"
    /// leaves the robot room to manoeuvre.
    pub reachability_margin: f64,
    /// No obstacle comes closer than this (m) to the start or the target point.
    pub keep_clear: f64,
    /// Probability that a U shape opens towards the start (a trap on the way) rather than in a
    /// random direction.
    pub trap_bias: f64,
    /// Probability that an obstacle is centred near the start–target segment (middle half of
    /// it, up to 1 m to either side) rather than anywhere, so most layouts block the direct way.
    pub path_bias: f64,
    /// Whole layouts drawn before giving up on a seed.
    pub max_attempts: u32,
    /// The scenario's time limit (s).
    pub max_time_s: f64,
    /// Loop detection window written to the scenario (s); `None` leaves it off.
    pub loop_timeout_s: Option<f64>,
    /// The robot the layouts are made for (its body radius drives the reachability check).
    pub robot: RobotSpec,
    /// The sonar ring written to the scenario.
    pub sonar: SonarSpec,
}

impl Default for GeneratorParams {
    /// 12 × 8 m, walls 0.1 m, 6 convex + 2 concave, start–target ≥ 6 m, margin 0.1 m, keep-clear
    /// 0.6 m, half the U shapes facing the start, half the obstacles near the direct path, 200
    /// attempts, 300 s, loop timeout 60 s.
    fn default() -> Self {
        Self {
            arena_size: DVec2::new(12.0, 8.0),
            wall_thickness: 0.1,
            convex: 6,
            concave: 2,
            min_start_target_distance: 6.0,
            reachability_margin: 0.1,
            keep_clear: 0.6,
            trap_bias: 0.5,
            path_bias: 0.5,
            max_attempts: 200,
            max_time_s: 300.0,
            loop_timeout_s: Some(60.0),
            robot: RobotSpec::default(),
            sonar: SonarSpec::default(),
        }
    }
}

/// Why no layout could be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// The parameters themselves are unusable (non-finite, negative, arena too small).
    #[error("invalid generator parameters: {0}")]
    InvalidParams(String),
    /// Every attempt failed (too crowded, or never reachable).
    #[error(
        "seed {seed}: no valid reachable layout in {attempts} attempts \
         (try fewer obstacles or a larger arena)"
    )]
    Exhausted { seed: u64, attempts: u32 },
}

impl GeneratorParams {
    /// Checks that the numbers can produce a layout at all, so a bad command line fails once
    /// with a reason instead of exhausting every seed.
    pub fn validate(&self) -> Result<(), GenerateError> {
        let bad = |what: &str| Err(GenerateError::InvalidParams(what.to_string()));
        let finite_non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if !(self.arena_size.is_finite() && self.arena_size.min_element() > 0.0) {
            return bad("the arena size must be finite and positive");
        }
        if !(self.wall_thickness.is_finite() && self.wall_thickness > 0.0) {
            return bad("the wall thickness must be finite and positive");
        }
        let r = self.robot.body_radius;
        if !(r.is_finite() && r > 0.0 && r <= MAX_BODY_RADIUS) {
            return bad("the robot's body radius must be in (0, 0.6] m for generated layouts");
        }
        let interior = self.arena_size - DVec2::splat(2.0 * self.wall_thickness);
        if interior.min_element() < 4.0 * self.robot.body_radius + 1.0 {
            return bad("the arena is too small for the robot");
        }
        if !(finite_non_negative(self.min_start_target_distance)
            && finite_non_negative(self.reachability_margin)
            && finite_non_negative(self.keep_clear))
        {
            return bad("distances and margins must be finite and non-negative");
        }
        if self.min_start_target_distance > interior.length() * 0.9 {
            return bad("the start-target distance does not fit in the arena");
        }
        if !(0.0..=1.0).contains(&self.trap_bias) || !(0.0..=1.0).contains(&self.path_bias) {
            return bad("trap_bias and path_bias must be within [0, 1]");
        }
        if self.max_attempts == 0 {
            return bad("max_attempts must be at least 1");
        }
        if !(self.max_time_s.is_finite()
            && self.max_time_s > 0.0
            && self.max_time_s <= fuzzynav_scenario::MAX_TIME_S)
        {
            return bad("max_time_s must be positive and at most 3600 s (scenario::MAX_TIME_S)");
        }
        if self
            .loop_timeout_s
            .is_some_and(|t| !(t.is_finite() && t > 0.0))
        {
            return bad("loop_timeout_s must be finite and positive");
        }
        Ok(())
    }
}

/// Rounds to the millimetre, the resolution of generated files.
pub(crate) fn mm(value: f64) -> f64 {
    (value * 1000.0).round() / 1000.0
}

/// A point rounded to the millimetre, as the file stores it.
pub(crate) fn coord(p: DVec2) -> Coord {
    Coord(mm(p.x), mm(p.y))
}

/// An obstacle being placed: its file form and the circle that bounds it (for spacing).
pub(crate) struct Placed {
    pub(crate) spec: ObstacleSpec,
    center: DVec2,
    pub(crate) bound: f64,
}

/// Draws one layout for `seed`; deterministic. Returns a scenario that passes
/// [`Scenario::validate`] and whose target the shortest-path reference reaches with
/// `reachability_margin` to spare.
pub fn generate(params: &GeneratorParams, seed: u64) -> Result<Scenario, GenerateError> {
    params.validate()?;
    let mut rng = Pcg64Mcg::seed_from_u64(seed ^ 0x6e61_7667_656e_0001);
    let reference = ReferenceOptions {
        margin: params.reachability_margin,
        ..ReferenceOptions::default()
    };
    for _ in 0..params.max_attempts {
        let Some(scenario) = draw_layout(params, seed, &mut rng) else {
            continue;
        };
        if scenario.validate().is_ok() && scenario_shortest_path(&scenario, &reference).is_some() {
            return Ok(scenario);
        }
    }
    Err(GenerateError::Exhausted {
        seed,
        attempts: params.max_attempts,
    })
}

/// One attempt: start, target, then the concave and the convex obstacles by rejection
/// sampling. `None` when something did not fit.
fn draw_layout(params: &GeneratorParams, seed: u64, rng: &mut Pcg64Mcg) -> Option<Scenario> {
    let r = params.robot.body_radius;
    let lo = DVec2::splat(params.wall_thickness);
    let hi = params.arena_size - lo;
    let start_margin = r + 0.3;
    let random_point = |rng: &mut Pcg64Mcg, margin: f64| {
        DVec2::new(
            rng.random_range(lo.x + margin..hi.x - margin),
            rng.random_range(lo.y + margin..hi.y - margin),
        )
    };
    let start = random_point(rng, start_margin);
    let mut target = None;
    for _ in 0..100 {
        let candidate = random_point(rng, start_margin);
        if candidate.distance(start) >= params.min_start_target_distance {
            target = Some(candidate);
            break;
        }
    }
    let target = target?;
    let start = DVec2::new(mm(start.x), mm(start.y));
    let target = DVec2::new(mm(target.x), mm(target.y));

    let mut placed: Vec<Placed> = Vec::new();
    let kinds =
        std::iter::repeat_n(true, params.concave).chain(std::iter::repeat_n(false, params.convex));
    for concave in kinds {
        let mut done = false;
        for _ in 0..60 {
            let center = if rng.random_bool(params.path_bias) {
                let along = start.lerp(target, rng.random_range(0.25..0.75));
                let side = (target - start).normalize_or_zero().perp();
                along + side * rng.random_range(-1.0..1.0)
            } else {
                random_point(rng, 0.2)
            };
            let candidate = if concave {
                concave_shape(rng, center, start, params.trap_bias, r)
            } else {
                convex_shape(rng, center)
            };
            if fits(
                &candidate,
                &placed,
                start,
                target,
                lo,
                hi,
                params.keep_clear,
                r,
            ) {
                placed.push(candidate);
                done = true;
                break;
            }
        }
        if !done {
            return None;
        }
    }

    Some(Scenario {
        name: format!("generated {seed}"),
        description: format!(
            "fuzzynav generate: seed {seed}, {} convex and {} concave obstacles",
            params.convex, params.concave
        ),
        ..layout_scenario(
            params,
            seed,
            (params.arena_size, params.wall_thickness),
            start,
            target,
            placed.into_iter().map(|p| p.spec).collect(),
        )
    })
}

/// A generated layout as a scenario: an arena from the origin to `arena` (size, wall
/// thickness), the start heading towards the target (both already millimetre-rounded), the
/// robot, sonar and time limits of `params`; name and description empty. The random
/// generator and every navigation family build their files through it.
pub(crate) fn layout_scenario(
    params: &GeneratorParams,
    seed: u64,
    (arena, wall_thickness): (DVec2, f64),
    start: DVec2,
    target: DVec2,
    obstacles: Vec<ObstacleSpec>,
) -> Scenario {
    let heading = (target - start).to_angle().to_degrees();
    Scenario {
        name: String::new(),
        description: String::new(),
        arena: ArenaSpec {
            min: Coord(0.0, 0.0),
            max: coord(arena),
            wall_thickness,
        },
        start: StartSpec {
            x: start.x,
            y: start.y,
            heading_deg: mm(heading),
        },
        target: PointSpec {
            x: target.x,
            y: target.y,
        },
        obstacles,
        robot: params.robot,
        sonar: params.sonar.clone(),
        method: Method::default(),
        controllers: Default::default(),
        seed,
        max_time_s: params.max_time_s,
        dt_s: DEFAULT_DT_S,
        arrival_radius: DEFAULT_ARRIVAL_RADIUS,
        loop_timeout_s: params.loop_timeout_s,
    }
}

/// Whether a candidate stays inside the arena, clear of the start and the target, and apart
/// from the obstacles already placed (bounding circles at least one robot diameter apart, so
/// obstacles never merge into unplanned traps; planned traps are the U shapes).
#[allow(clippy::too_many_arguments)]
fn fits(
    candidate: &Placed,
    placed: &[Placed],
    start: DVec2,
    target: DVec2,
    lo: DVec2,
    hi: DVec2,
    keep_clear: f64,
    r: f64,
) -> bool {
    let (c, b) = (candidate.center, candidate.bound);
    if c.x - b < lo.x || c.y - b < lo.y || c.x + b > hi.x || c.y + b > hi.y {
        return false;
    }
    let clear = b + keep_clear + r;
    if c.distance(start) < clear || c.distance(target) < clear {
        return false;
    }
    placed
        .iter()
        .all(|p| p.center.distance(c) >= p.bound + b + 2.0 * r)
}

/// Rotates local points by `angle` and moves them to `center`, rounded to the millimetre.
impl Placed {
    /// The polygon of `local` points (about the origin) turned by `angle` and moved to
    /// `center`, with the radius `bound` that holds it for the spacing tests.
    fn polygon(local: &[DVec2], center: DVec2, angle: f64, bound: f64) -> Placed {
        let rotation = DVec2::from_angle(angle);
        Placed {
            spec: ObstacleSpec::Polygon {
                name: String::new(),
                vertices: local
                    .iter()
                    .map(|p| coord(center + rotation.rotate(*p)))
                    .collect(),
            },
            center,
            bound,
        }
    }
}

/// A rectangle, a circle or a convex polygon of random size around `center`.
pub(crate) fn convex_shape(rng: &mut Pcg64Mcg, center: DVec2) -> Placed {
    match rng.random_range(0..3u32) {
        0 => {
            let half = DVec2::new(rng.random_range(0.15..0.75), rng.random_range(0.15..0.75));
            let angle_deg = mm(rng.random_range(-90.0..90.0));
            Placed {
                spec: ObstacleSpec::Rectangle {
                    name: String::new(),
                    min: coord(center - half),
                    max: coord(center + half),
                    angle_deg,
                },
                center,
                bound: half.length(),
            }
        }
        1 => {
            let radius = mm(rng.random_range(0.2..0.7));
            Placed {
                spec: ObstacleSpec::Circle {
                    name: String::new(),
                    center: coord(center),
                    radius,
                },
                center,
                bound: radius,
            }
        }
        _ => {
            // Points on an ellipse, in angular order, form a convex polygon; gaps of at least
            // 0.3 rad keep it from degenerating.
            let (a, b) = (rng.random_range(0.3..0.8), rng.random_range(0.3..0.8));
            let count = rng.random_range(3..=7usize);
            let mut angles: Vec<f64> = Vec::with_capacity(count);
            for _ in 0..200 {
                angles = (0..count).map(|_| rng.random_range(0.0..TAU)).collect();
                angles.sort_by(f64::total_cmp);
                let spread_ok = (0..count).all(|i| {
                    let next = if i + 1 == count {
                        angles[0] + TAU
                    } else {
                        angles[i + 1]
                    };
                    let gap = next - angles[i];
                    (0.3..PI - 0.2).contains(&gap)
                });
                if spread_ok {
                    break;
                }
                // Fall back to evenly spread corners if random ones keep failing.
                angles = (0..count).map(|i| i as f64 * TAU / count as f64).collect();
            }
            let local: Vec<DVec2> = angles
                .iter()
                .map(|t| DVec2::new(a * t.cos(), b * t.sin()))
                .collect();
            let angle = rng.random_range(0.0..TAU);
            Placed::polygon(&local, center, angle, a.max(b))
        }
    }
}

/// A U shape (opening towards the start with probability `trap_bias`, wide enough for the robot
/// to drive in) or an L shape, as a polygon around `center`.
fn concave_shape(
    rng: &mut Pcg64Mcg,
    center: DVec2,
    start: DVec2,
    trap_bias: f64,
    body_radius: f64,
) -> Placed {
    let thickness = rng.random_range(0.15..0.3);
    if rng.random_bool(0.6) {
        // U: outer box [0, depth] × [−width/2, width/2], opening towards +x in its own frame.
        let inner_min = 2.0 * body_radius + 0.4;
        let narrowest = (inner_min + 2.0 * thickness).max(1.4);
        let width = rng.random_range(narrowest..narrowest.max(2.6) + 0.1);
        let depth = rng.random_range(1.0..2.2);
        let (h, t, d) = (width / 2.0, thickness, depth);
        let local = [
            (0.0, -h),
            (d, -h),
            (d, -h + t),
            (t, -h + t),
            (t, h - t),
            (d, h - t),
            (d, h),
            (0.0, h),
        ]
        .map(|(x, y)| DVec2::new(x - d / 2.0, y));
        let angle = if rng.random_bool(trap_bias) {
            (start - center).to_angle() + rng.random_range(-0.5..0.5)
        } else {
            rng.random_range(0.0..TAU)
        };
        Placed::polygon(&local, center, angle, DVec2::new(d / 2.0, h).length())
    } else {
        // L: arms of length a (along x) and b (along y), both `thickness` thick.
        let (a, b, t) = (
            rng.random_range(1.0..2.2),
            rng.random_range(1.0..2.2),
            thickness,
        );
        let local = [(0.0, 0.0), (a, 0.0), (a, t), (t, t), (t, b), (0.0, b)]
            .map(|(x, y)| DVec2::new(x - a / 2.0, y - b / 2.0));
        let angle = rng.random_range(0.0..TAU);
        Placed::polygon(&local, center, angle, DVec2::new(a / 2.0, b / 2.0).length())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_layout() {
        let params = GeneratorParams::default();
        let a = generate(&params, 42).unwrap();
        let b = generate(&params, 42).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, generate(&params, 43).unwrap());
        assert_eq!(a.obstacles.len(), 8);
    }

    #[test]
    fn round_trips_through_ron() {
        let s = generate(&GeneratorParams::default(), 7).unwrap();
        let text = s.to_ron_string();
        let back = Scenario::from_ron_str(&text, "generated.ron").unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn bad_params_are_refused() {
        let params = GeneratorParams {
            arena_size: DVec2::new(f64::NAN, 8.0),
            ..GeneratorParams::default()
        };
        assert!(matches!(
            generate(&params, 0),
            Err(GenerateError::InvalidParams(_))
        ));
        let crowded = GeneratorParams {
            arena_size: DVec2::new(4.0, 4.0),
            min_start_target_distance: 2.0,
            convex: 40,
            max_attempts: 3,
            ..GeneratorParams::default()
        };
        assert!(matches!(
            generate(&crowded, 0),
            Err(GenerateError::Exhausted { .. })
        ));
        for radius in [f64::NAN, -0.1, 0.0, 5.0] {
            let params = GeneratorParams {
                robot: RobotSpec {
                    body_radius: radius,
                    ..RobotSpec::default()
                },
                ..GeneratorParams::default()
            };
            assert!(matches!(
                generate(&params, 0),
                Err(GenerateError::InvalidParams(_))
            ));
        }
        for bias in [f64::NAN, 1.5] {
            let params = GeneratorParams {
                path_bias: bias,
                ..GeneratorParams::default()
            };
            assert!(generate(&params, 0).is_err());
        }
    }

    #[test]
    fn the_largest_robot_still_gets_layouts() {
        let params = GeneratorParams {
            robot: RobotSpec {
                body_radius: MAX_BODY_RADIUS,
                ..RobotSpec::default()
            },
            convex: 3,
            concave: 1,
            ..GeneratorParams::default()
        };
        for seed in 0..5 {
            let s = generate(&params, seed).unwrap();
            assert!(s.validate().is_ok());
        }
    }
}
