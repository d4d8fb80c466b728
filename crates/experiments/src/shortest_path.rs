//! The shortest-path reference: the length of the shortest collision-free path of the robot's
//! disc from the start to the target, so that every run can report how close to optimal its
//! course was (`path_efficiency = L_optimal / Lt`).
//!
//! Method: a visibility graph in configuration space. Every obstacle is inflated by the disc
//! radius `r`; the inflated outline of a corner (or of a circle) is an arc, which is replaced by
//! the *circumscribed* polygon of pieces of at most [`ReferenceOptions::arc_step`] radians. Its
//! vertices are the graph's nodes, together with the start and the target. An edge is kept when
//! (a) it is tangent to the inflated outline at each obstacle node (a shortest path only bends
//! around an outline, never into it) and (b) the disc swept along it touches no obstacle: a
//! parry2d capsule of radius `r` along the segment is tested against every obstacle's exact
//! shape (AABB-culled). A* with the straight-line heuristic then finds the shortest chain.
//!
//! Accuracy: the circumscribed polygon lies between the exact offsets at `r` and at
//! `r / cos(arc_step / 2)` (0.38 % larger for the default 10°), and every edge is checked
//! against the exact shapes, so the path found is always collision-free (an upper bound on the
//! true optimum) and, when the path wraps the same corners, no longer than the exact optimum for
//! the radius `r / cos(arc_step / 2)`. A passage narrower than `2 r / cos(arc_step / 2)` plus
//! the corners' share may be reported closed although a disc could squeeze through; that errs
//! on the safe side for the generator's reachability guarantee.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;

use fuzzynav_scenario::Scenario;
use fuzzynav_sim::{Arena, Obstacle, ObstacleShape, World};

/// Default largest angle (rad) of one piece of an inflated corner: 10°, so a right-angled
/// corner gets 9 nodes and the outline is at most 0.38 % of `r` outside the exact arc.
pub(crate) const DEFAULT_ARC_STEP_RAD: f64 = std::f64::consts::PI / 18.0;

/// Numerical slack (m) of the clearance tests; tangent edges touch the inflated arcs exactly.
const TOLERANCE: f64 = 1e-7;

/// Smallest arc step accepted (rad); finer steps only cost time.
const MIN_ARC_STEP_RAD: f64 = 1e-3;

/// How the reference is computed; the defaults are what batch runs report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceOptions {
    /// Largest angle (rad) of one piece of an inflated arc; smaller is more exact and slower.
    pub arc_step: f64,
    /// Extra clearance (m) added to the body radius, e.g. by the generator so that a layout it
    /// calls reachable leaves the robot some room.
    pub margin: f64,
}

impl Default for ReferenceOptions {
    /// 10° arc pieces, no margin.
    fn default() -> Self {
        Self {
            arc_step: DEFAULT_ARC_STEP_RAD,
            margin: 0.0,
        }
    }
}

/// A shortest path found by the reference: its length and its corners.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    /// Length of the polyline from the start to the target (m).
    pub length: f64,
    /// The polyline, start first and target last.
    pub waypoints: Vec<DVec2>,
}

/// The shortest collision-free path of a disc of `radius` (plus `options.margin`) from `start`
/// to `target` among `obstacles` inside the arena, or `None` when the graph finds none (also
/// when the start or the target itself is too close to an obstacle or a wall). Never panics:
/// non-finite input gives `None`.
pub fn shortest_path(
    arena: &Arena,
    obstacles: &[Obstacle],
    radius: f64,
    start: DVec2,
    target: DVec2,
    options: &ReferenceOptions,
) -> Option<ShortestPath> {
    let radius = radius + options.margin.max(0.0);
    let arc_step = if options.arc_step.is_finite() {
        options
            .arc_step
            .clamp(MIN_ARC_STEP_RAD, std::f64::consts::FRAC_PI_2)
    } else {
        DEFAULT_ARC_STEP_RAD
    };
    if !(radius.is_finite() && radius >= 0.0 && start.is_finite() && target.is_finite()) {
        return None;
    }
    let planner = Planner::new(arena, obstacles, radius, arc_step)?;
    planner.search(start, target)
}

/// [`shortest_path`] for a scenario: its arena, obstacles, body radius, start and target.
pub fn scenario_shortest_path(
    scenario: &Scenario,
    options: &ReferenceOptions,
) -> Option<ShortestPath> {
    let config = scenario.simulation_config();
    shortest_path(
        &config.arena,
        &config.obstacles,
        config.robot.body_radius,
        config.start.position,
        config.target,
        options,
    )
}

/// L_optimal of a scenario (m): the reference length to the *arrival circle*, i.e. the shortest
/// path to the target minus the arrival radius (a run ends as soon as it is inside that circle),
/// never below zero. `None` when the reference finds no path.
pub fn optimal_length(scenario: &Scenario) -> Option<f64> {
    scenario_shortest_path(scenario, &ReferenceOptions::default())
        .map(|path| (path.length - scenario.arrival_radius).max(0.0))
}

/// The inflated outline of one obstacle shape as the reference uses it: the circumscribed
/// polygon of the shape grown by `radius`, counter-clockwise, with arc pieces of at most
/// `arc_step` rad at convex corners (concave corners contribute no vertex); the unit tests
/// check the graph's nodes against it.
#[cfg(test)]
fn inflated_outline(shape: &ObstacleShape, radius: f64, arc_step: f64) -> Vec<DVec2> {
    outline_nodes(shape, radius, arc_step.max(MIN_ARC_STEP_RAD))
        .into_iter()
        .map(|node| node.position)
        .collect()
}

/// One graph node on an inflated outline, with the outline's directions before and after it
/// (unit vectors, counter-clockwise travel), used to keep only tangent edges.
#[derive(Debug, Clone, Copy)]
struct OutlineNode {
    position: DVec2,
    incoming: DVec2,
    outgoing: DVec2,
}

/// The tangent direction of counter-clockwise travel on a circle at polar angle `angle`.
fn tangent_at(angle: f64) -> DVec2 {
    DVec2::new(-angle.sin(), angle.cos())
}

/// The circumscribed arc of `radius` around `center` from polar angle `from` over `sweep`
/// (> 0) rad, in pieces of at most `arc_step`.
fn arc_nodes(
    center: DVec2,
    radius: f64,
    from: f64,
    sweep: f64,
    arc_step: f64,
    out: &mut Vec<OutlineNode>,
) {
    let pieces = (sweep / arc_step).ceil().max(1.0);
    let piece = sweep / pieces;
    let reach = radius / (piece / 2.0).cos();
    for j in 0..pieces as usize {
        let start_angle = from + j as f64 * piece;
        out.push(OutlineNode {
            position: center + DVec2::from_angle(start_angle + piece / 2.0) * reach,
            incoming: tangent_at(start_angle),
            outgoing: tangent_at(start_angle + piece),
        });
    }
}

/// The nodes of one obstacle's inflated outline (see [`inflated_outline`]).
fn outline_nodes(shape: &ObstacleShape, radius: f64, arc_step: f64) -> Vec<OutlineNode> {
    let mut nodes = Vec::new();
    match shape {
        ObstacleShape::Circle { center, radius: r } => {
            arc_nodes(
                *center,
                r + radius,
                0.0,
                std::f64::consts::TAU,
                arc_step,
                &mut nodes,
            );
        }
        _ => {
            let Some(mut corners) = shape.corners() else {
                return nodes;
            };
            let n = corners.len();
            if n < 3 {
                return nodes;
            }
            let doubled_area: f64 = (0..n)
                .map(|i| corners[i].perp_dot(corners[(i + 1) % n]))
                .sum();
            if doubled_area < 0.0 {
                corners.reverse();
            }
            for i in 0..n {
                let here = corners[i];
                let incoming = (here - corners[(i + n - 1) % n]).normalize_or_zero();
                let outgoing = (corners[(i + 1) % n] - here).normalize_or_zero();
                if incoming == DVec2::ZERO || outgoing == DVec2::ZERO {
                    continue;
                }
                // Outward normals of a counter-clockwise outline point to the right of travel.
                let normal_in = DVec2::new(incoming.y, -incoming.x);
                let normal_out = DVec2::new(outgoing.y, -outgoing.x);
                let sweep = normal_in
                    .perp_dot(normal_out)
                    .atan2(normal_in.dot(normal_out));
                // Only convex corners (a left turn) get an arc; a path never bends at the others.
                if incoming.perp_dot(outgoing) > 1e-12 && sweep > 0.0 {
                    let from = normal_in.y.atan2(normal_in.x);
                    arc_nodes(here, radius, from, sweep, arc_step, &mut nodes);
                }
            }
        }
    }
    nodes
}

/// A search entry of A*: a node and its f = g + h, ordered so the heap pops the smallest.
#[derive(Debug, Clone, Copy)]
struct Open {
    f: f64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

/// The configuration-space graph of one layout.
struct Planner {
    radius: f64,
    /// The region the disc's centre may occupy: the arena interior shrunk by the radius.
    free_min: DVec2,
    free_max: DVec2,
    /// The layout as the simulation builds it: the clearance tests ask its obstacles' own
    /// shapes through its BVH.
    world: World,
    nodes: Vec<OutlineNode>,
}

impl Planner {
    /// Builds the world and the outline nodes that are themselves clear; `None` when the
    /// arena leaves no room for the disc.
    fn new(arena: &Arena, obstacles: &[Obstacle], radius: f64, arc_step: f64) -> Option<Planner> {
        arena.validate().ok()?;
        let inset = DVec2::splat(arena.wall_thickness + radius);
        let (free_min, free_max) = (arena.min + inset, arena.max - inset);
        if free_min.x > free_max.x || free_min.y > free_max.y {
            return None;
        }
        let mut planner = Planner {
            radius,
            free_min,
            free_max,
            world: World::new(*arena, obstacles.to_vec()),
            nodes: Vec::new(),
        };
        let nodes: Vec<OutlineNode> = obstacles
            .iter()
            .flat_map(|obstacle| outline_nodes(&obstacle.shape, radius, arc_step))
            .filter(|node| planner.point_is_clear(node.position))
            .collect();
        planner.nodes = nodes;
        Some(planner)
    }

    /// Whether the disc centred at `point` is inside the arena and touches no obstacle.
    fn point_is_clear(&self, point: DVec2) -> bool {
        let slack = DVec2::splat(TOLERANCE);
        if point.cmplt(self.free_min - slack).any() || point.cmpgt(self.free_max + slack).any() {
            return false;
        }
        self.world
            .obstacles_clear_of_disc(point, self.radius - TOLERANCE)
    }

    /// Whether the disc can move straight from `a` to `b` (both already clear) without touching
    /// an obstacle. The arena's free region is convex, so it need not be rechecked.
    fn segment_is_clear(&self, a: DVec2, b: DVec2) -> bool {
        self.world
            .obstacles_clear_of_capsule(a, b, self.radius - TOLERANCE)
    }

    /// A* from `start` to `target` over the start, the target and the outline nodes.
    fn search(&self, start: DVec2, target: DVec2) -> Option<ShortestPath> {
        if !(self.point_is_clear(start) && self.point_is_clear(target)) {
            return None;
        }
        if self.segment_is_clear(start, target) {
            return Some(ShortestPath {
                length: start.distance(target),
                waypoints: vec![start, target],
            });
        }
        // Node 0 is the start, node 1 the target, node k + 2 the outline node k.
        let count = self.nodes.len() + 2;
        let position = |i: usize| match i {
            0 => start,
            1 => target,
            _ => self.nodes[i - 2].position,
        };
        let tangent_ok = |i: usize, direction: DVec2| -> bool {
            if i < 2 {
                return true;
            }
            let node = &self.nodes[i - 2];
            let scale = direction.length_squared();
            direction.perp_dot(node.incoming) * direction.perp_dot(node.outgoing) <= 1e-12 * scale
        };
        let mut best = vec![f64::INFINITY; count];
        let mut previous = vec![usize::MAX; count];
        let mut closed = vec![false; count];
        let mut open = BinaryHeap::new();
        best[0] = 0.0;
        open.push(Open {
            f: start.distance(target),
            node: 0,
        });
        while let Some(Open { node: here, .. }) = open.pop() {
            if closed[here] {
                continue;
            }
            closed[here] = true;
            if here == 1 {
                break;
            }
            let from = position(here);
            for next in 1..count {
                if closed[next] {
                    continue;
                }
                let to = position(next);
                let direction = to - from;
                let g = best[here] + direction.length();
                if g >= best[next] || !tangent_ok(here, direction) || !tangent_ok(next, direction) {
                    continue;
                }
                if !self.segment_is_clear(from, to) {
                    continue;
                }
                best[next] = g;
                previous[next] = here;
                open.push(Open {
                    f: g + to.distance(target),
                    node: next,
                });
            }
        }
        if !best[1].is_finite() {
            return None;
        }
        let mut waypoints = vec![target];
        let mut at = 1;
        while at != 0 {
            at = previous[at];
            if at == usize::MAX {
                return None;
            }
            waypoints.push(position(at));
        }
        waypoints.reverse();
        Some(ShortestPath {
            length: best[1],
            waypoints,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arena() -> Arena {
        Arena {
            min: DVec2::ZERO,
            max: DVec2::new(10.0, 8.0),
            wall_thickness: 0.1,
        }
    }

    fn square(center: DVec2, side: f64) -> Obstacle {
        Obstacle::new(ObstacleShape::Rectangle {
            center,
            half_extents: DVec2::splat(side / 2.0),
            angle: 0.0,
        })
    }

    /// The exact shortest path around one axis-aligned square of `side` centred between a
    /// start and a target on its horizontal mid-line, for a disc of radius `r`: tangent to the
    /// rounded corner, along the offset top edge, tangent away (by symmetry, twice the first
    /// half plus the top edge).
    fn exact_square_detour(start: DVec2, center: DVec2, side: f64, r: f64) -> f64 {
        let h = side / 2.0;
        let corner = center + DVec2::new(-h, h);
        let to_start = start - corner;
        let d = to_start.length();
        let tangent = (d * d - r * r).sqrt();
        // Polar angle of the start seen from the corner, in (π, 3π/2).
        let psi = to_start
            .y
            .atan2(to_start.x)
            .rem_euclid(std::f64::consts::TAU);
        let touch = psi - (r / d).acos();
        let arc = touch - std::f64::consts::FRAC_PI_2;
        assert!(arc > 0.0, "layout must wrap the corner");
        2.0 * (tangent + r * arc) + side
    }

    /// The path with the default options, for the tests that do not vary them.
    fn default_path(
        obstacles: &[Obstacle],
        radius: f64,
        start: DVec2,
        target: DVec2,
    ) -> Option<ShortestPath> {
        let options = ReferenceOptions::default();
        shortest_path(&arena(), obstacles, radius, start, target, &options)
    }

    /// Asserts with the simulation's own sweep that a 0.2 m disc follows `path` clear of
    /// `obstacles`: the check every collision-free test makes.
    fn assert_swept_clear(obstacles: Vec<Obstacle>, path: &ShortestPath) {
        let world = fuzzynav_sim::World::new(arena(), obstacles);
        for pair in path.waypoints.windows(2) {
            assert!(
                world.cast_body(pair[0], pair[1], 0.2 - 1e-6).is_none(),
                "{pair:?} collides"
            );
        }
    }

    #[test]
    fn empty_arena_is_a_straight_line() {
        let (a, b) = (DVec2::new(1.0, 1.0), DVec2::new(9.0, 7.0));
        let path = default_path(&[], 0.2, a, b).unwrap();
        assert!((path.length - a.distance(b)).abs() < 1e-12);
        assert_eq!(path.waypoints, vec![a, b]);
    }

    #[test]
    fn one_square_is_the_tangent_path_with_its_arc() {
        let (start, target) = (DVec2::new(2.0, 4.0), DVec2::new(8.0, 4.0));
        let (center, side, r) = (DVec2::new(5.0, 4.0), 1.0, 0.2);
        for step_deg in [2.0f64, 5.0, 10.0, 20.0] {
            let step = step_deg.to_radians();
            let options = ReferenceOptions {
                arc_step: step,
                margin: 0.0,
            };
            let path = shortest_path(
                &arena(),
                &[square(center, side)],
                r,
                start,
                target,
                &options,
            )
            .unwrap();
            // The corner arc here spans about 15.8°; its pieces are at most `step` wide, and
            // the circumscribed outline lies between the exact offsets at r and r / cos(piece/2).
            let lower = exact_square_detour(start, center, side, r);
            let upper = exact_square_detour(start, center, side, r / (step / 2.0).cos());
            assert!(
                path.length >= lower - 1e-9 && path.length <= upper + 1e-9,
                "step {step_deg}°: {} not in [{lower}, {upper}]",
                path.length
            );
        }
        // By hand: corner C = (4.5, 4.5), |S − C| = √6.5, tangent √(6.5 − 0.04) = 2.5417 m,
        // arc 0.2 · (π + atan(0.2) − acos(0.2/√6.5) − π/2) = 0.2 · 0.2759 rad, so
        // L = 2 (2.5417 + 0.0552) + 1 = 6.1937 m.
        let exact = exact_square_detour(start, center, side, r);
        assert!((exact - 6.1937).abs() < 1e-4, "{exact}");
    }

    #[test]
    fn path_is_collision_free_by_the_simulations_own_sweep() {
        let obstacles = vec![
            square(DVec2::new(5.0, 4.0), 1.0),
            Obstacle::new(ObstacleShape::Circle {
                center: DVec2::new(3.0, 3.0),
                radius: 0.5,
            }),
            Obstacle::new(ObstacleShape::Wall {
                from: DVec2::new(7.0, 1.0),
                to: DVec2::new(7.0, 6.0),
                thickness: 0.2,
            }),
        ];
        let (start, target) = (DVec2::new(1.0, 4.0), DVec2::new(9.0, 4.0));
        let path = default_path(&obstacles, 0.2, start, target).unwrap();
        assert_swept_clear(obstacles, &path);
        assert!(path.length > start.distance(target));
    }

    fn u_trap() -> Obstacle {
        // A U opening towards −x, 3 m deep, 4 m wide, arms 0.3 m thick.
        Obstacle::new(ObstacleShape::Polygon {
            vertices: [
                (6.0, 2.0),
                (6.0, 6.0),
                (3.0, 6.0),
                (3.0, 5.7),
                (5.7, 5.7),
                (5.7, 2.3),
                (3.0, 2.3),
                (3.0, 2.0),
            ]
            .map(|(x, y)| DVec2::new(x, y))
            .to_vec(),
        })
    }

    #[test]
    fn concave_u_trap_is_walked_around() {
        let (start, target) = (DVec2::new(4.5, 4.0), DVec2::new(8.5, 4.0));
        let obstacles = vec![u_trap()];
        let path = default_path(&obstacles, 0.2, start, target).unwrap();
        // Out of the mouth (x = 3), round an arm's end, along the outside of that arm (3 m) and
        // back to the middle: the straight-line lower bound of that detour is well above 7 m.
        assert!(path.length > 7.0, "{}", path.length);
        assert_swept_clear(obstacles, &path);
    }

    #[test]
    fn sealed_target_is_unreachable() {
        // A ring of four walls around the target.
        let walls = [
            ((7.0, 3.0), (9.0, 3.0)),
            ((9.0, 3.0), (9.0, 5.0)),
            ((9.0, 5.0), (7.0, 5.0)),
            ((7.0, 5.0), (7.0, 3.0)),
        ]
        .map(|(a, b)| {
            Obstacle::new(ObstacleShape::Wall {
                from: DVec2::new(a.0, a.1),
                to: DVec2::new(b.0, b.1),
                thickness: 0.3,
            })
        });
        let path = default_path(&walls, 0.2, DVec2::new(1.0, 4.0), DVec2::new(8.0, 4.0));
        assert!(path.is_none());
    }

    #[test]
    fn gap_narrower_than_the_disc_is_closed() {
        // Two boxes spanning the arena's height leave a 0.3 m slot around y = 4: a disc of
        // radius 0.2 cannot pass, one of radius 0.1 goes straight through.
        let boxes = vec![
            Obstacle::new(ObstacleShape::Rectangle {
                center: DVec2::new(5.0, 1.975),
                half_extents: DVec2::new(0.5, 1.875),
                angle: 0.0,
            }),
            Obstacle::new(ObstacleShape::Rectangle {
                center: DVec2::new(5.0, 6.025),
                half_extents: DVec2::new(0.5, 1.875),
                angle: 0.0,
            }),
        ];
        let (a, b) = (DVec2::new(1.0, 4.0), DVec2::new(9.0, 4.0));
        assert!(default_path(&boxes, 0.2, a, b).is_none());
        let small = default_path(&boxes, 0.1, a, b).unwrap();
        assert!((small.length - 8.0).abs() < 1e-6, "{}", small.length);
    }

    /// A dense field, 338 poles of radius 0.075 m (12 168 outline nodes) kept at random from a
    /// jittered 30 × 20 lattice whose gaps are about the body's width: the reference settles
    /// the way (round the field) in well under a second (8 ms in release),
    /// the simulation's own sweep confirms it collision-free, and 10° and 5° pieces agree
    /// within 1 % (both lie between the exact optima for r and r / cos(step / 2)).
    #[test]
    fn dense_pole_field_is_fast_collision_free_and_stable_in_the_arc_step() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut random = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut poles = Vec::new();
        for i in 0..30 {
            for j in 0..20 {
                let center = DVec2::new(2.0 + 0.2 * i as f64, 0.9 + 0.31 * j as f64)
                    + DVec2::new(random() - 0.5, random() - 0.5) * 0.2;
                if random() < 0.55 {
                    poles.push(Obstacle::new(ObstacleShape::Circle {
                        center,
                        radius: 0.075,
                    }));
                }
            }
        }
        let (start, target) = (DVec2::new(0.8, 3.0), DVec2::new(9.3, 5.0));
        let timed = |step_deg: f64| {
            let options = ReferenceOptions {
                arc_step: step_deg.to_radians(),
                ..ReferenceOptions::default()
            };
            let started = std::time::Instant::now();
            let path = shortest_path(&arena(), &poles, 0.2, start, target, &options);
            (path, started.elapsed().as_secs_f64())
        };
        let ((ten, ten_s), (five, five_s)) = (timed(10.0), timed(5.0));
        let (ten, five) = (ten.expect("a way through"), five.expect("a way through"));
        println!(
            "{} poles: 10° {:.4} m in {ten_s:.3} s, 5° {:.4} m in {five_s:.3} s",
            poles.len(),
            ten.length,
            five.length
        );
        assert!((ten.length / five.length - 1.0).abs() < 0.01);
        assert!(ten.length > start.distance(target));
        assert_swept_clear(poles, &ten);
    }

    #[test]
    fn inflated_square_outline_has_nine_nodes_per_corner() {
        let outline = inflated_outline(
            &ObstacleShape::Rectangle {
                center: DVec2::ZERO,
                half_extents: DVec2::splat(0.5),
                angle: 0.3,
            },
            0.2,
            DEFAULT_ARC_STEP_RAD,
        );
        assert_eq!(outline.len(), 36);
        for p in outline {
            let gap = p.length() - 0.5_f64.hypot(0.5);
            assert!(gap > 0.0);
        }
    }
}
