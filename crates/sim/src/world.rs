//! The arena and its obstacles, kept as parry2d shapes so that collision, sonar and drawing all
//! use one geometry.
//!
//! Every obstacle is built once into a [`Collider`]: a parry2d shape with its pose (used by the
//! swept collision test of the body disc), its world-frame boundary (polygon vertices or an exact
//! circle, used by the exact sonar sector queries and by point distances) and its AABB (a leaf of
//! the BVH that culls both).

use std::fmt;

use glam::DVec2;

use super::geometry::{
    PolygonFault, box_corners, point_segment_distance, polygon_contains, polygon_fault,
};
use parry2d::bounding_volume::{Aabb, BoundingVolume};
use parry2d::math::Pose as ParryPose;
use parry2d::partitioning::{Bvh, BvhBuildStrategy};
use parry2d::query::{PointQuery, ShapeCastOptions, cast_shapes, intersection_test};
use parry2d::shape::{Ball, Capsule, SharedShape};

/// With fewer colliders than this a linear scan of the AABBs is as fast as the BVH.
const BVH_MIN_COLLIDERS: usize = 12;

/// Walls thinner than this are thickened to it, so an arena wall is never a zero-width box.
const MIN_WALL_THICKNESS: f64 = 1e-3;

/// The rectangular arena; its walls lie inside [min, max] with the given thickness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arena {
    /// Lower-left corner of the outer wall faces (m).
    pub min: DVec2,
    /// Upper-right corner of the outer wall faces (m).
    pub max: DVec2,
    /// Thickness of the four walls, measured inwards (m).
    pub wall_thickness: f64,
}

impl Arena {
    /// Checks the arena the way [`ObstacleShape::validate`] checks obstacles, so that the
    /// scenario loader can report it precisely instead of building a broken world.
    pub fn validate(&self) -> Result<(), ShapeError> {
        if !(self.min.is_finite() && self.max.is_finite() && self.wall_thickness.is_finite()) {
            return Err(ShapeError::NonFinite);
        }
        if self.min.x >= self.max.x || self.min.y >= self.max.y {
            return Err(ShapeError::EmptyArena);
        }
        if self.wall_thickness <= 0.0 {
            return Err(ShapeError::NonPositive {
                what: "wall thickness",
                value: self.wall_thickness,
            });
        }
        let size = self.max - self.min;
        if 2.0 * self.wall_thickness >= size.min_element() {
            return Err(ShapeError::EmptyArena);
        }
        Ok(())
    }

    /// The four walls as axis-aligned rectangles inside [min, max]: bottom, top, left, right.
    pub(crate) fn wall_shapes(&self) -> [ObstacleShape; 4] {
        let t = self.wall_thickness.max(MIN_WALL_THICKNESS);
        let (min, max) = (self.min, self.max);
        let rect = |lo: DVec2, hi: DVec2| ObstacleShape::Rectangle {
            center: (lo + hi) / 2.0,
            half_extents: (hi - lo) / 2.0,
            angle: 0.0,
        };
        [
            rect(min, DVec2::new(max.x, min.y + t)),
            rect(DVec2::new(min.x, max.y - t), max),
            rect(min, DVec2::new(min.x + t, max.y)),
            rect(DVec2::new(max.x - t, min.y), max),
        ]
    }
}

/// Why a shape cannot be used; the scenario module wraps it with the obstacle's location.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("a coordinate, size or angle is not finite")]
    NonFinite,
    #[error("the {what} must be positive, got {value}")]
    NonPositive { what: &'static str, value: f64 },
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    #[error("polygon vertex {0} coincides with the next one")]
    RepeatedVertex(usize),
    #[error("the polygon has zero area")]
    ZeroArea,
    #[error("polygon edges {first} and {second} intersect")]
    SelfIntersecting { first: usize, second: usize },
    #[error("the wall's two end points coincide")]
    ZeroLengthWall,
    #[error("the arena is empty: min must be below max and the walls must leave room inside")]
    EmptyArena,
}

/// The shape of one real obstacle, in world coordinates (m, rad).
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A rectangle rotated by `angle` about its centre.
    Rectangle {
        center: DVec2,
        half_extents: DVec2,
        angle: f64,
    },
    Circle {
        center: DVec2,
        radius: f64,
    },
    /// A simple polygon, convex or concave, either winding.
    Polygon {
        vertices: Vec<DVec2>,
    },
    /// A straight wall of the given thickness between two points (a capsule-free box).
    Wall {
        from: DVec2,
        to: DVec2,
        thickness: f64,
    },
}

/// The unit vector along a wall from `from` to `to` (zero for a zero-length wall): one
/// definition for the wall's corners and its point test, so the two cannot drift apart.
#[inline]
fn wall_axis(from: DVec2, to: DVec2) -> DVec2 {
    (to - from).normalize_or_zero()
}

impl ObstacleShape {
    /// Checks finiteness, positive sizes and (for polygons) ≥ 3 distinct vertices, non-zero area
    /// and no self-intersection, so that an invalid scenario is rejected with a reason instead of
    /// producing a world with NaN boxes or inside-out polygons.
    pub fn validate(&self) -> Result<(), ShapeError> {
        let finite = |ok: bool| {
            if ok {
                Ok(())
            } else {
                Err(ShapeError::NonFinite)
            }
        };
        let positive = |what: &'static str, value: f64| {
            if value > 0.0 {
                Ok(())
            } else {
                Err(ShapeError::NonPositive { what, value })
            }
        };
        match self {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => {
                finite(center.is_finite() && half_extents.is_finite() && angle.is_finite())?;
                positive("half extent", half_extents.x)?;
                positive("half extent", half_extents.y)
            }
            ObstacleShape::Circle { center, radius } => {
                finite(center.is_finite() && radius.is_finite())?;
                positive("radius", *radius)
            }
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => {
                finite(from.is_finite() && to.is_finite() && thickness.is_finite())?;
                positive("thickness", *thickness)?;
                if from == to {
                    return Err(ShapeError::ZeroLengthWall);
                }
                Ok(())
            }
            ObstacleShape::Polygon { vertices } => {
                finite(vertices.iter().all(|v| v.is_finite()))?;
                match polygon_fault(vertices) {
                    None => Ok(()),
                    Some(PolygonFault::TooFewVertices(n)) => Err(ShapeError::TooFewVertices(n)),
                    Some(PolygonFault::RepeatedVertex(i)) => Err(ShapeError::RepeatedVertex(i)),
                    Some(PolygonFault::Collinear | PolygonFault::ZeroArea) => {
                        Err(ShapeError::ZeroArea)
                    }
                    Some(PolygonFault::SelfIntersecting { first, second }) => {
                        Err(ShapeError::SelfIntersecting { first, second })
                    }
                }
            }
        }
    }

    /// The corners of a polygonal shape in the world frame, counter-clockwise for rectangles and
    /// walls, in the given order for polygons; `None` for a circle (handled exactly elsewhere).
    pub fn corners(&self) -> Option<Vec<DVec2>> {
        match self {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => Some(box_corners(*center, *half_extents, *angle).to_vec()),
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => {
                let side = wall_axis(*from, *to).perp() * (thickness / 2.0);
                Some(vec![*from - side, *to - side, *to + side, *from + side])
            }
            ObstacleShape::Polygon { vertices } => Some(vertices.clone()),
            ObstacleShape::Circle { .. } => None,
        }
    }

    /// A closed outline for drawing: the exact corners, or `circle_segments` points on a circle.
    /// Queries never use the circle's polygon; it is only what gets drawn.
    pub fn outline(&self, circle_segments: usize) -> Vec<DVec2> {
        match self {
            ObstacleShape::Circle { center, radius } => {
                let n = circle_segments.max(3);
                (0..n)
                    .map(|k| {
                        let angle = std::f64::consts::TAU * k as f64 / n as f64;
                        *center + DVec2::from_angle(angle) * *radius
                    })
                    .collect()
            }
            _ => self.corners().unwrap_or_default(),
        }
    }

    /// The shape turned about the origin by `rotation` (a unit vector, the turn's cosine and
    /// sine) and then moved by `offset`: how a generator places a piece it drew in its own frame.
    pub fn transformed(&self, rotation: DVec2, offset: DVec2) -> ObstacleShape {
        let turn = rotation.to_angle();
        self.mapped(|p| rotation.rotate(p) + offset, |angle| angle + turn)
    }

    /// The shape mirrored across the x axis (y to -y): a spiral that turns the other way.
    pub fn mirrored_y(&self) -> ObstacleShape {
        self.mapped(|p| DVec2::new(p.x, -p.y), |angle| -angle)
    }

    /// The shape with every point moved by `point` and its orientation by `angle`; sizes
    /// stay. For maps that keep lengths (turns, moves, mirrors), which keep the shape valid.
    fn mapped(&self, point: impl Fn(DVec2) -> DVec2, angle: impl Fn(f64) -> f64) -> ObstacleShape {
        match self {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle: a,
            } => ObstacleShape::Rectangle {
                center: point(*center),
                half_extents: *half_extents,
                angle: angle(*a),
            },
            ObstacleShape::Circle { center, radius } => ObstacleShape::Circle {
                center: point(*center),
                radius: *radius,
            },
            ObstacleShape::Polygon { vertices } => ObstacleShape::Polygon {
                vertices: vertices.iter().map(|v| point(*v)).collect(),
            },
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => ObstacleShape::Wall {
                from: point(*from),
                to: point(*to),
                thickness: *thickness,
            },
        }
    }

    /// Signed distance from a world point to the shape's outline (m): negative inside. What
    /// the scenario validator keeps the start and target clear by and what the editor picks
    /// the obstacle under the pointer with, so both measure the shape the simulation builds.
    pub fn signed_distance(&self, point_in_world: DVec2) -> f64 {
        match self {
            ObstacleShape::Circle { center, radius } => center.distance(point_in_world) - radius,
            _ => {
                let corners = self.corners().unwrap_or_default();
                let n = corners.len();
                let outside = (0..n)
                    .map(|i| {
                        point_segment_distance(point_in_world, corners[i], corners[(i + 1) % n])
                    })
                    .fold(f64::INFINITY, f64::min);
                if polygon_contains(&corners, point_in_world) {
                    -outside
                } else {
                    outside
                }
            }
        }
    }

    /// Whether a world point lies in the solid shape (boundary included, up to rounding).
    pub fn contains_point(&self, point_in_world: DVec2) -> bool {
        match self {
            ObstacleShape::Circle { center, radius } => {
                center.distance_squared(point_in_world) <= radius * radius
            }
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => {
                let point_in_shape = DVec2::from_angle(-angle).rotate(point_in_world - *center);
                point_in_shape.x.abs() <= half_extents.x && point_in_shape.y.abs() <= half_extents.y
            }
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => {
                let along = wall_axis(*from, *to);
                let d = point_in_world - *from;
                let s = d.dot(along);
                s >= 0.0 && s <= to.distance(*from) && along.perp_dot(d).abs() <= thickness / 2.0
            }
            ObstacleShape::Polygon { vertices } => polygon_contains(vertices, point_in_world),
        }
    }

    /// The parry2d shape and its pose in the world: Cuboid, Ball, or (for polygons, convex or
    /// not) the closed boundary Polyline, completed by a point-in-polygon test in the queries.
    /// Public so that every other user of obstacle geometry (the shortest-path reference) works
    /// on exactly the shapes the simulation senses and collides with.
    pub(crate) fn parry_shape(&self) -> (SharedShape, ParryPose) {
        match self {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => (
                SharedShape::cuboid(half_extents.x, half_extents.y),
                ParryPose::new(*center, *angle),
            ),
            ObstacleShape::Circle { center, radius } => (
                SharedShape::ball(*radius),
                ParryPose::from_translation(*center),
            ),
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => {
                let d = *to - *from;
                (
                    SharedShape::cuboid(d.length() / 2.0, thickness / 2.0),
                    ParryPose::new((*from + *to) / 2.0, d.y.atan2(d.x)),
                )
            }
            ObstacleShape::Polygon { vertices } => {
                let n = vertices.len() as u32;
                let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
                (
                    SharedShape::polyline(vertices.clone(), Some(indices)),
                    ParryPose::IDENTITY,
                )
            }
        }
    }
}

/// One obstacle of the scenario; the optional name (e.g. "OBS1") is shown in the UI.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Display name, e.g. "OBS1".
    pub name: Option<String>,
    /// The geometry, in world coordinates.
    pub shape: ObstacleShape,
}

impl Obstacle {
    /// An unnamed obstacle, the common case in code-built scenes.
    pub fn new(shape: ObstacleShape) -> Self {
        Self { name: None, shape }
    }
}

/// The world-frame boundary of a collider, in the form the exact queries use.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Solid {
    /// An exact disc.
    Circle { center: DVec2, radius: f64 },
    /// A closed simple polygon (last vertex joins the first).
    Polygon { vertices: Vec<DVec2> },
}

impl Solid {
    /// Whether the world point is inside the solid.
    pub(crate) fn contains(&self, point: DVec2) -> bool {
        match self {
            Solid::Circle { center, radius } => center.distance_squared(point) <= radius * radius,
            Solid::Polygon { vertices } => polygon_contains(vertices, point),
        }
    }

    /// Distance from a world point to the solid (0 inside).
    pub(crate) fn distance(&self, point: DVec2) -> f64 {
        match self {
            Solid::Circle { center, radius } => (center.distance(point) - radius).max(0.0),
            Solid::Polygon { vertices } => {
                if polygon_contains(vertices, point) {
                    return 0.0;
                }
                let n = vertices.len();
                (0..n)
                    .map(|i| point_segment_distance(point, vertices[i], vertices[(i + 1) % n]))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// The nearest collider to a point among those considered so far. Ties go to the lowest
/// collider index whatever order they come in, so a BVH walk finds what a scan in index order
/// finds.
#[derive(Debug, Clone, Copy)]
struct Nearest {
    distance: f64,
    index: Option<usize>,
}

impl Default for Nearest {
    fn default() -> Self {
        Self {
            distance: f64::INFINITY,
            index: None,
        }
    }
}

impl Nearest {
    fn consider(&mut self, colliders: &[Collider], point: DVec2, index: usize) {
        let collider = &colliders[index];
        // The AABB distance is a lower bound; skip colliders that cannot beat the best.
        let lower_bound = collider.aabb.distance_to_local_point(point, true);
        if lower_bound > self.distance
            || (lower_bound == self.distance && self.index.is_none_or(|best| index > best))
        {
            return;
        }
        let distance = collider.solid.distance(point);
        if distance < self.distance
            || (distance == self.distance && self.index.is_some_and(|best| index < best))
        {
            *self = Self {
                distance,
                index: Some(index),
            };
        }
    }

    /// The distance and the obstacle (`None` for an arena wall or when nothing was found).
    fn found(&self, colliders: &[Collider]) -> (f64, Option<usize>) {
        (
            self.distance,
            self.index.and_then(|index| colliders[index].obstacle),
        )
    }
}

/// One obstacle or arena wall, built for queries.
#[derive(Clone)]
pub(crate) struct Collider {
    /// Index into `World::obstacles()`, or `None` for an arena wall.
    pub(crate) obstacle: Option<usize>,
    pub(crate) solid: Solid,
    shape: SharedShape,
    world_from_shape: ParryPose,
    pub(crate) aabb: Aabb,
}

/// Where the swept body disc first touched something during a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyHit {
    /// Fraction of the move in [0, 1] at which the disc touched.
    pub fraction: f64,
    /// Index into `World::obstacles()`, or `None` for an arena wall.
    pub obstacle: Option<usize>,
}

/// The real world: arena walls and obstacles, built once into query-ready shapes.
#[derive(Clone)]
pub struct World {
    arena: Arena,
    obstacles: Vec<Obstacle>,
    colliders: Vec<Collider>,
    bvh: Bvh,
    /// Obstacles that got no shape, with why: kept so that nothing is left out silently.
    skipped: Vec<(usize, ShapeError)>,
}

impl fmt::Debug for World {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("World")
            .field("arena", &self.arena)
            .field("obstacles", &self.obstacles)
            .field("shape_count", &self.colliders.len())
            .field("skipped", &self.skipped)
            .finish()
    }
}

/// How many colliders a [`Neighbourhood`] keeps; a denser neighbourhood is asked through
/// the BVH.
const NEIGHBOURHOOD_CAPACITY: usize = 192;

/// The colliders near a moving robot, gathered by one BVH walk for a box a margin wider than
/// what the run asks each step (the ring's reach), and reused by every query whose box fits
/// inside it: a step's ring read, swept-body test and clearance. A query filters the list by
/// its own box, which keeps the BVH's order (a depth-first walk visits any subset in the same
/// order), so the answers are the same bits as through the BVH. It belongs to one world: a
/// run keeps one beside its world.
#[derive(Debug, Clone)]
pub struct Neighbourhood {
    /// The box the colliders were gathered for; `None` before the first gathering.
    gathered: Option<Aabb>,
    /// How many of `indices` hold colliders; `None` when the box held more than `indices`
    /// can, and queries go through the BVH until the next gathering.
    count: Option<usize>,
    indices: [u32; NEIGHBOURHOOD_CAPACITY],
}

impl Default for Neighbourhood {
    fn default() -> Self {
        Self {
            gathered: None,
            count: None,
            indices: [0; NEIGHBOURHOOD_CAPACITY],
        }
    }
}

impl Neighbourhood {
    /// The gathered colliders, when they include every collider that meets `aabb`.
    fn covering(&self, aabb: &Aabb) -> Option<&[u32]> {
        let count = self.count?;
        self.gathered
            .is_some_and(|gathered| box_holds(&gathered, aabb))
            .then(|| &self.indices[..count])
    }
}

/// Whether `outer` contains `inner` (boundaries included).
fn box_holds(outer: &Aabb, inner: &Aabb) -> bool {
    outer.mins.cmple(inner.mins).all() && inner.maxs.cmple(outer.maxs).all()
}

impl World {
    /// Makes `near` cover the box `centre ± reach`: when it does not yet, it gathers again for
    /// that box grown by `margin` on every side, so the next queries of a robot that moves
    /// less than `margin` find their colliders in it. Returns the colliders that cover the box
    /// (`None`: too many, or a box that is not finite).
    pub(crate) fn refresh_neighbourhood<'a>(
        &self,
        near: &'a mut Neighbourhood,
        centre: DVec2,
        reach: f64,
        margin: f64,
    ) -> Option<&'a [u32]> {
        let wanted = Aabb::new(centre - DVec2::splat(reach), centre + DVec2::splat(reach));
        if !(centre.is_finite() && reach.is_finite() && margin.is_finite()) {
            return None;
        }
        if !near.gathered.is_some_and(|g| box_holds(&g, &wanted)) {
            let wide = wanted.loosened(margin.max(0.0));
            near.gathered = Some(wide);
            near.count = self
                .colliders_in(&wide, &mut near.indices)
                .map(<[u32]>::len);
        }
        near.covering(&wanted)
    }

    /// [`World::for_each_collider_index_in`] from a neighbourhood when it covers `aabb`.
    fn for_each_collider_index_near(
        &self,
        aabb: &Aabb,
        near: Option<&Neighbourhood>,
        mut visit: impl FnMut(u32),
    ) {
        match near.and_then(|n| n.covering(aabb)) {
            Some(list) => {
                for &index in list {
                    if self.colliders[index as usize].aabb.intersects(aabb) {
                        visit(index);
                    }
                }
            }
            None => self.for_each_collider_index_in(aabb, visit),
        }
    }

    /// Builds the shapes of every obstacle and of the four arena walls, and a BVH over them.
    /// Obstacles that fail [`ObstacleShape::validate`] are kept in `obstacles()` but get no
    /// shape (they would poison the BVH with NaN) and are listed by [`World::skipped`]; use
    /// [`World::try_new`] to reject them instead.
    pub fn new(arena: Arena, obstacles: Vec<Obstacle>) -> World {
        let mut colliders = Vec::with_capacity(obstacles.len() + 4);
        let mut skipped = Vec::new();
        for (index, obstacle) in obstacles.iter().enumerate() {
            match obstacle.shape.validate() {
                Ok(()) => colliders.push(Self::collider(&obstacle.shape, Some(index))),
                Err(why) => skipped.push((index, why)),
            }
        }
        if arena.min.is_finite() && arena.max.is_finite() {
            for wall in arena.wall_shapes() {
                colliders.push(Self::collider(&wall, None));
            }
        }
        let aabbs: Vec<Aabb> = colliders.iter().map(|c| c.aabb).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs);
        World {
            arena,
            obstacles,
            colliders,
            bvh,
            skipped,
        }
    }

    /// The obstacles that were left out of the queries because their shape is invalid (index
    /// into [`World::obstacles`], and why); empty for a validated configuration.
    pub fn skipped(&self) -> &[(usize, ShapeError)] {
        &self.skipped
    }

    fn collider(shape: &ObstacleShape, obstacle: Option<usize>) -> Collider {
        let (parry_shape, world_from_shape) = shape.parry_shape();
        let aabb = parry_shape.compute_aabb(&world_from_shape);
        let solid = match shape {
            ObstacleShape::Circle { center, radius } => Solid::Circle {
                center: *center,
                radius: *radius,
            },
            _ => Solid::Polygon {
                vertices: shape.corners().unwrap_or_default(),
            },
        };
        Collider {
            obstacle,
            solid,
            shape: parry_shape,
            world_from_shape,
            aabb,
        }
    }

    /// The arena the world was built with.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// The real obstacles, in scenario order (the indices used by `Outcome::Collided`).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// How many parry2d shapes the world holds: valid obstacles plus the four arena walls.
    pub fn shape_count(&self) -> usize {
        self.colliders.len()
    }

    /// Calls `visit` for every collider whose AABB meets `aabb` (BVH when there are many).
    pub(crate) fn for_each_collider_in(&self, aabb: &Aabb, mut visit: impl FnMut(&Collider)) {
        self.for_each_collider_index_in(aabb, |index| visit(&self.colliders[index as usize]));
    }

    fn for_each_collider_index_in(&self, aabb: &Aabb, mut visit: impl FnMut(u32)) {
        if self.colliders.len() >= BVH_MIN_COLLIDERS {
            for leaf in self.bvh.intersect_aabb(aabb) {
                if (leaf as usize) < self.colliders.len() {
                    visit(leaf);
                }
            }
        } else {
            for (index, collider) in self.colliders.iter().enumerate() {
                if collider.aabb.intersects(aabb) {
                    visit(index as u32);
                }
            }
        }
    }

    /// The indices of the colliders whose box meets `aabb`, in the order
    /// [`World::for_each_collider_in`] visits them, written into `out`; `None` when there are
    /// more than `out` holds.
    pub(crate) fn colliders_in<'a>(&self, aabb: &Aabb, out: &'a mut [u32]) -> Option<&'a [u32]> {
        let mut count = 0;
        let mut overflow = false;
        self.for_each_collider_index_in(aabb, |index| {
            if let Some(slot) = out.get_mut(count) {
                *slot = index;
                count += 1;
            } else {
                overflow = true;
            }
        });
        (!overflow).then_some(&out[..count])
    }

    /// A collider by the index [`World::colliders_in`] gave.
    pub(crate) fn collider_at(&self, index: u32) -> &Collider {
        &self.colliders[index as usize]
    }

    /// Distance from a world point to the nearest obstacle or arena wall surface (0 inside one),
    /// and which obstacle it is (`None` for an arena wall). Used for clearance and to reject a
    /// start or target placed inside an obstacle.
    pub fn distance_to_obstacles(&self, point_in_world: DVec2) -> (f64, Option<usize>) {
        self.distance_to_obstacles_near(point_in_world, None)
    }

    /// [`World::distance_to_obstacles`] with the colliders a run has gathered near the robot
    /// (the same answer, without a BVH walk when they cover the search box).
    pub fn distance_to_obstacles_near(
        &self,
        point_in_world: DVec2,
        near: Option<&Neighbourhood>,
    ) -> (f64, Option<usize>) {
        let mut nearest = Nearest::default();
        if self.colliders.len() >= BVH_MIN_COLLIDERS && point_in_world.is_finite() {
            // Through the BVH, in boxes that grow until the nearest surface lies inside one:
            // every collider within `reach` meets the box, so nothing outside it can be nearer.
            let mut reach = 1.0;
            for _ in 0..6 {
                let window = Aabb::new(
                    point_in_world - DVec2::splat(reach),
                    point_in_world + DVec2::splat(reach),
                );
                nearest = Nearest::default();
                self.for_each_collider_index_near(&window, near, |index| {
                    nearest.consider(&self.colliders, point_in_world, index as usize);
                });
                if nearest.distance <= reach {
                    return nearest.found(&self.colliders);
                }
                reach *= 4.0;
            }
            nearest = Nearest::default();
        }
        for index in 0..self.colliders.len() {
            nearest.consider(&self.colliders, point_in_world, index);
        }
        nearest.found(&self.colliders)
    }

    /// Whether a disc of `radius` centred at `center` keeps off every obstacle (the arena walls
    /// are not asked): its centre is in none and each surface is at least `radius` away, by
    /// parry2d's distance to the obstacle's own shape. The shortest-path reference asks this of
    /// its graph nodes, so it tests the very shapes the run collides with.
    pub fn obstacles_clear_of_disc(&self, center: DVec2, radius: f64) -> bool {
        let window = Aabb::new(center, center).loosened(radius.max(0.0) + 1e-9);
        let mut clear = true;
        self.for_each_collider_in(&window, |collider| {
            if clear && collider.obstacle.is_some() {
                clear = !collider.solid.contains(center)
                    && collider
                        .shape
                        .distance_to_point(&collider.world_from_shape, center, true)
                        >= radius;
            }
        });
        clear
    }

    /// Whether the capsule of `radius` around the segment [a, b] meets no obstacle boundary (the
    /// arena walls are not asked). A capsule wholly inside a polygon meets no boundary either:
    /// callers check the end points with [`World::obstacles_clear_of_disc`] first.
    pub fn obstacles_clear_of_capsule(&self, a: DVec2, b: DVec2, radius: f64) -> bool {
        let radius = radius.max(0.0);
        let window = Aabb::from_points([a, b]).loosened(radius + 1e-9);
        let capsule = Capsule::new(a, b, radius);
        let mut clear = true;
        self.for_each_collider_in(&window, |collider| {
            if clear && collider.obstacle.is_some() {
                clear = match intersection_test(
                    &ParryPose::IDENTITY,
                    &capsule,
                    &collider.world_from_shape,
                    collider.shape.as_ref(),
                ) {
                    Ok(hit) => !hit.intersecting,
                    // Every shape built here is supported; refuse rather than guess.
                    Err(_) => false,
                };
            }
        });
        clear
    }

    /// Sweeps the body disc (radius `radius`) in a straight line from `from` to `to` and returns
    /// the first contact with a real obstacle or wall, if any. Continuous: no thickness of wall
    /// and no speed can be tunnelled through. A disc that ends with its centre inside a polygon
    /// (whose parry2d shape is only its boundary) also counts as a hit at the end.
    pub fn cast_body(&self, from: DVec2, to: DVec2, radius: f64) -> Option<BodyHit> {
        self.cast_body_near(from, to, radius, None)
    }

    /// [`World::cast_body`] with the colliders a run has gathered near the robot (the same
    /// answer, without a BVH walk when they cover the swept box).
    pub fn cast_body_near(
        &self,
        from: DVec2,
        to: DVec2,
        radius: f64,
        near: Option<&Neighbourhood>,
    ) -> Option<BodyHit> {
        let ball = Ball::new(radius);
        let motion = to - from;
        let swept = Aabb::from_points([from, to]).loosened(radius + 1e-9);
        let start = ParryPose::from_translation(from);
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        let mut first: Option<BodyHit> = None;
        self.for_each_collider_index_near(&swept, near, |index| {
            let collider = &self.colliders[index as usize];
            if motion == DVec2::ZERO {
                // Nothing to sweep (a spin in place): the disc either overlaps or it does not.
                if collider.solid.distance(from) < radius && first.is_none() {
                    first = Some(BodyHit {
                        fraction: 0.0,
                        obstacle: collider.obstacle,
                    });
                }
                return;
            }
            let fraction = match cast_shapes(
                &start,
                motion,
                &ball,
                &collider.world_from_shape,
                DVec2::ZERO,
                collider.shape.as_ref(),
                options,
            ) {
                Ok(Some(hit)) => Some(hit.time_of_impact.clamp(0.0, 1.0)),
                Ok(None) => None,
                // Every shape built here is supported; fall back to the exact end-point test.
                Err(_) => (collider.solid.distance(to) < radius).then_some(1.0),
            };
            let fraction = fraction.or_else(|| collider.solid.contains(to).then_some(1.0));
            if let Some(fraction) = fraction
                && first.is_none_or(|f| fraction < f.fraction)
            {
                first = Some(BodyHit {
                    fraction,
                    obstacle: collider.obstacle,
                });
            }
        });
        first
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A placed or mirrored rectangle has the corners of its placed or mirrored outline: the
    /// box turns with the rotation and its angle flips with the mirror.
    #[test]
    fn moved_and_mirrored_shapes_keep_their_outline() {
        let rectangle = ObstacleShape::Rectangle {
            center: DVec2::new(2.0, 1.0),
            half_extents: DVec2::new(1.0, 0.25),
            angle: 0.3,
        };
        let (rotation, offset) = (DVec2::from_angle(1.1), DVec2::new(-3.0, 0.5));
        let corners = rectangle.corners().unwrap();
        let placed = rectangle.transformed(rotation, offset).corners().unwrap();
        for (c, p) in corners.iter().zip(&placed) {
            assert!((rotation.rotate(*c) + offset).distance(*p) < 1e-12);
        }
        let mirrored = rectangle.mirrored_y().corners().unwrap();
        for c in &corners {
            let flipped = DVec2::new(c.x, -c.y);
            assert!(mirrored.iter().any(|m| m.distance(flipped) < 1e-12));
        }
    }

    #[test]
    fn a_concave_polygon_is_a_valid_shape_at_a_distance_from_its_pocket() {
        // An L: the pocket is the missing upper-right square.
        let l = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        let shape = ObstacleShape::Polygon {
            vertices: l.clone(),
        };
        assert_eq!(shape.validate(), Ok(()));
        let solid = Solid::Polygon { vertices: l };
        assert!((solid.distance(DVec2::new(1.5, 1.5)) - 0.5).abs() < 1e-12);
        assert_eq!(solid.distance(DVec2::new(0.5, 0.5)), 0.0);
    }

    #[test]
    fn an_invalid_obstacle_is_listed_as_skipped_not_dropped_silently() {
        let arena = Arena {
            min: DVec2::ZERO,
            max: DVec2::new(10.0, 10.0),
            wall_thickness: 0.1,
        };
        let good = Obstacle::new(ObstacleShape::Circle {
            center: DVec2::new(5.0, 5.0),
            radius: 1.0,
        });
        let bad = Obstacle::new(ObstacleShape::Circle {
            center: DVec2::new(2.0, 2.0),
            radius: -1.0,
        });
        let world = World::new(arena, vec![good, bad]);
        assert_eq!(world.obstacles().len(), 2);
        assert_eq!(world.skipped().len(), 1);
        assert_eq!(world.skipped()[0].0, 1);
        assert!(World::new(arena, Vec::new()).skipped().is_empty());
    }
}
