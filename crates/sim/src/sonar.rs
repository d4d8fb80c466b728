//! The ring of seven ultrasonic sonars. Each is a cone; its reading is the distance to the
//! nearest obstacle point inside the cone's sector (exact, not a few rays).
//!
//! The sector of a cone is the intersection of a wedge (apex, axis, half-angle) with the disc of
//! radius `max_range` about the apex. For a wedge no wider than a half-plane both sets are
//! convex, so the obstacle points inside the sector nearest to the apex are found exactly:
//! - a segment is clipped to the wedge's two half-planes (Liang–Barsky), and the distance, a
//!   convex function along the segment, is minimised by clamping the perpendicular foot to the
//!   clipped interval; the result counts if it is within `max_range`;
//! - a disc: if its centre lies in the wedge the nearest point is on the line to the centre;
//!   otherwise it lies on one of the two boundary rays, where it is the ray's entry point;
//! - an apex inside a solid reads 0.
//!
//! Wider cones (half-angle above π/2) are split into two convex halves.

use glam::DVec2;
use parry2d::bounding_volume::{Aabb, BoundingVolume};
use parry2d::query::PointQuery;
use rand::Rng;
use rand_distr::{Distribution, Normal};

use super::robot::{Pose, wrap_angle};
use super::world::{Collider, Neighbourhood, Solid, World};

/// How many colliders one ring read gathers on the stack; a denser neighbourhood falls back to
/// one BVH walk per cone.
const RING_CANDIDATES: usize = 96;

/// How far (m, per axis) the robot may move before a run's [`Neighbourhood`] gathers again.
/// The robot covers a few millimetres per step, so one BVH walk serves some tens of steps,
/// while the box stays little larger than the ring's reach (fewer candidates for each cone to
/// skip).
const NEIGHBOURHOOD_MARGIN: f64 = 0.25;

/// The paper's robot carries seven sonars, numbered 1..7 from left to right.
pub const SONAR_COUNT: usize = 7;

/// Sonar configuration; SI units (angles in rad, relative to the heading, CCW positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarParams {
    /// Mounting angle of sensors 1..7 (index 0..6) relative to the heading.
    pub mounting_angles: [f64; SONAR_COUNT],
    /// Half of each cone's aperture.
    pub half_aperture: f64,
    /// d_max: a reading with nothing in range equals this.
    pub max_range: f64,
    /// d_th: a sensor "senses an obstacle" when its reading is at or below this.
    pub detection_threshold: f64,
    /// Standard deviation of additive Gaussian range noise (m); 0 disables noise.
    pub noise_std: f64,
}

impl Default for SonarParams {
    /// paper-spec §2: +90, +60, +30, 0, −30, −60, −90°, half-angle 15°, 3 m; d_th = 1.1 m, tuned
    /// down from the spec's 1.2 m (see docs/method.md).
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            mounting_angles: [90.0, 60.0, 30.0, 0.0, -30.0, -60.0, -90.0].map(|a| a * deg),
            half_aperture: 15.0 * deg,
            max_range: 3.0,
            detection_threshold: 1.1,
            noise_std: 0.0,
        }
    }
}

/// One step's readings of the whole ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarReadings {
    /// d_1..d_7 (m), each in [0, max_range].
    pub ranges: [f64; SONAR_COUNT],
}

impl SonarReadings {
    /// Wraps seven ranges (index 0 = sensor 1, the leftmost).
    pub fn new(ranges: [f64; SONAR_COUNT]) -> Self {
        Self { ranges }
    }

    /// The smallest range among sensors `first..=last` (0-based indices), e.g. a group minimum.
    pub fn min_of(&self, first: usize, last: usize) -> f64 {
        self.ranges[first.min(SONAR_COUNT - 1)..=last.min(SONAR_COUNT - 1)]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }
}

/// One sensor's field of view in the world: the sector the reading is taken over and the shape
/// the renderer draws, so that what is drawn is what is modelled.
///
/// Build one with [`Cone::new`] or [`SonarRing::cone`]. The public fields are for reading:
/// the wedge edges the queries clip against are computed from them when the cone is built, so
/// a cone with a changed `direction` or `half_angle` must be built again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// The sensor's position on the body circle.
    pub apex_in_world: DVec2,
    /// Direction of the cone's axis in the world frame (rad).
    pub direction: f64,
    /// Half of the aperture (rad).
    pub half_angle: f64,
    /// Radius of the sector (m).
    pub max_range: f64,
    /// The unit edge directions (left, right) of its one or two convex wedges, and how many:
    /// the sector the readings are taken over and the shape `contains` tests.
    edges: [[DVec2; 2]; 2],
    wedge_count: usize,
}

/// The nearest point found in a cone, with its distance from the apex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeHit {
    /// Distance from the apex (m).
    pub distance: f64,
    /// The nearest point itself.
    pub point_in_world: DVec2,
}

/// A convex wedge (half-angle ≤ π/2) given by its two edge directions.
#[derive(Debug, Clone, Copy)]
struct Wedge {
    apex: DVec2,
    /// Unit direction of the counter-clockwise edge (axis + half-angle).
    left: DVec2,
    /// Unit direction of the clockwise edge (axis − half-angle).
    right: DVec2,
}

fn closer(best: Option<ConeHit>, candidate: Option<ConeHit>) -> Option<ConeHit> {
    match (best, candidate) {
        (Some(b), Some(c)) => Some(if c.distance < b.distance { c } else { b }),
        (b, c) => b.or(c),
    }
}

impl Wedge {
    /// Whether a point (relative to the apex) is inside the wedge, edges included.
    fn contains_relative(&self, q: DVec2) -> bool {
        self.right.perp_dot(q) >= 0.0 && q.perp_dot(self.left) >= 0.0
    }

    /// The nearest point of the segment [a, b] inside the wedge, with no range limit.
    fn nearest_on_segment(&self, a: DVec2, b: DVec2) -> Option<ConeHit> {
        let p0 = a - self.apex;
        let d = b - a;
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        // Half-planes n·q ≥ 0 with n·q = right × q and n·q = q × left.
        let normals = [
            DVec2::new(-self.right.y, self.right.x),
            DVec2::new(self.left.y, -self.left.x),
        ];
        for n in normals {
            let offset = n.dot(p0);
            let rate = n.dot(d);
            if rate == 0.0 {
                if offset < 0.0 {
                    return None;
                }
            } else {
                let t = -offset / rate;
                if rate > 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let len2 = d.length_squared();
        let foot = if len2 > 0.0 { -p0.dot(d) / len2 } else { 0.0 };
        let t = foot.clamp(t0, t1);
        let q = p0 + d * t;
        Some(ConeHit {
            distance: q.length(),
            point_in_world: self.apex + q,
        })
    }

    /// The nearest point of the disc (centre, radius) inside the wedge, with no range limit.
    fn nearest_on_disc(&self, center: DVec2, radius: f64) -> Option<ConeHit> {
        let c = center - self.apex;
        let center_distance = c.length();
        if center_distance <= radius {
            return Some(ConeHit {
                distance: 0.0,
                point_in_world: self.apex,
            });
        }
        if self.contains_relative(c) {
            let distance = center_distance - radius;
            return Some(ConeHit {
                distance,
                point_in_world: self.apex + c * (distance / center_distance),
            });
        }
        // The constrained minimum lies on an edge ray: its entry point into the disc.
        let mut best = None;
        for edge in [self.left, self.right] {
            let along = edge.dot(c);
            let across = edge.perp_dot(c);
            if along > 0.0 && across.abs() <= radius {
                let distance = (along - (radius * radius - across * across).sqrt()).max(0.0);
                best = closer(
                    best,
                    Some(ConeHit {
                        distance,
                        point_in_world: self.apex + edge * distance,
                    }),
                );
            }
        }
        best
    }
}

/// The edge directions of a cone's one or two convex wedges (two halves when it is wider than
/// π/2), relative to its axis when `axis_angle` is 0, or in the world for the axis's angle.
fn wedge_edges(axis_angle: f64, half_angle: f64) -> ([[DVec2; 2]; 2], usize) {
    use std::f64::consts::FRAC_PI_2;
    let half = half_angle.clamp(0.0, std::f64::consts::PI * (1.0 - 1e-12));
    let edges = |direction: f64, half: f64| {
        [
            DVec2::from_angle(direction + half),
            DVec2::from_angle(direction - half),
        ]
    };
    if half <= FRAC_PI_2 {
        let e = edges(axis_angle, half);
        ([e, e], 1)
    } else {
        let quarter = half / 2.0;
        (
            [
                edges(axis_angle + quarter, quarter),
                edges(axis_angle - quarter, quarter),
            ],
            2,
        )
    }
}

impl Cone {
    /// A cone from its apex, axis angle, half-angle and range.
    pub fn new(apex_in_world: DVec2, direction: f64, half_angle: f64, max_range: f64) -> Cone {
        let (edges, wedge_count) = wedge_edges(direction, half_angle);
        Cone {
            apex_in_world,
            direction,
            half_angle,
            max_range,
            edges,
            wedge_count,
        }
    }

    /// The convex wedges that make up this cone (one, or two halves when wider than π/2).
    fn wedges(&self) -> ([Wedge; 2], usize) {
        let wedge = |[left, right]: [DVec2; 2]| Wedge {
            apex: self.apex_in_world,
            left,
            right,
        };
        (
            [wedge(self.edges[0]), wedge(self.edges[1])],
            self.wedge_count,
        )
    }

    /// Whether a world point lies inside the sector (wedge and range), edges included.
    pub fn contains(&self, point_in_world: DVec2) -> bool {
        let q = point_in_world - self.apex_in_world;
        if q.length() > self.max_range {
            return false;
        }
        let (wedges, count) = self.wedges();
        wedges[..count].iter().any(|w| w.contains_relative(q))
    }

    /// The wedges and range, computed once per cone and reused for every primitive.
    fn sector(&self) -> Sector {
        let (wedges, count) = self.wedges();
        Sector {
            wedges,
            count,
            max_range: self.max_range,
        }
    }

    /// The sector's axis-aligned bounding box (apex, the two rim corners and any axis-extreme
    /// point of the arc), to cull obstacles through the world's BVH.
    pub(crate) fn aabb(&self) -> Aabb {
        let a = self.apex_in_world;
        let r = self.max_range;
        let half = self.half_angle.clamp(0.0, std::f64::consts::PI);
        let mut aabb = Aabb::new(a, a);
        aabb.take_point(a + DVec2::from_angle(self.direction + half) * r);
        aabb.take_point(a + DVec2::from_angle(self.direction - half) * r);
        for k in 0..4 {
            let axis_angle = k as f64 * std::f64::consts::FRAC_PI_2;
            if wrap_angle(axis_angle - self.direction).abs() <= half {
                aabb.take_point(a + DVec2::from_angle(axis_angle) * r);
            }
        }
        Aabb::new(
            aabb.mins - DVec2::splat(1e-9),
            aabb.maxs + DVec2::splat(1e-9),
        )
    }

    /// [`Cone::aabb`] for a cone no wider than a right angle, given the unit directions of its
    /// two rim edges, which its single wedge has already computed: which axis extremes the arc
    /// reaches follows from two cross products instead of four angle wraps and `sin_cos`. The
    /// box only culls, so it need only contain the sector; it is padded by 1e-9 m.
    fn aabb_with(&self, left: DVec2, right: DVec2) -> Aabb {
        let a = self.apex_in_world;
        let r = self.max_range;
        let mut aabb = Aabb::new(a, a);
        aabb.take_point(a + left * r);
        aabb.take_point(a + right * r);
        for axis in [DVec2::X, DVec2::Y, DVec2::NEG_X, DVec2::NEG_Y] {
            if right.perp_dot(axis) >= 0.0 && axis.perp_dot(left) >= 0.0 {
                aabb.take_point(a + axis * r);
            }
        }
        Aabb::new(
            aabb.mins - DVec2::splat(1e-9),
            aabb.maxs + DVec2::splat(1e-9),
        )
    }

    /// The prepared sector and the box that culls for it. Up to a right angle the sector is one
    /// wedge whose edges are the rim's (the same clamp), so the box reuses them.
    fn sector_and_box(&self) -> (Sector, Aabb) {
        let sector = self.sector();
        let aabb = if sector.count == 1 && self.half_angle <= std::f64::consts::FRAC_PI_2 {
            self.aabb_with(sector.wedges[0].left, sector.wedges[0].right)
        } else {
            self.aabb()
        };
        (sector, aabb)
    }

    /// The exact nearest obstacle point of the real world inside this sector.
    pub(crate) fn nearest_in_world(&self, world: &World) -> Option<ConeHit> {
        let (sector, aabb) = self.sector_and_box();
        let apex = self.apex_in_world;
        let mut best: Option<ConeHit> = None;
        world.for_each_collider_in(&aabb, |collider| {
            best = closer(best, sector.nearest_on_collider(apex, collider, best));
        });
        best
    }

    /// [`Cone::nearest_in_world`] over colliders already gathered for the whole ring, in the
    /// order the world's BVH visits them (a depth-first walk keeps any subset in the same
    /// order, so ties between equally near obstacles resolve as a per-cone query would).
    fn nearest_among(&self, world: &World, candidates: &[u32]) -> Option<ConeHit> {
        let (sector, aabb) = self.sector_and_box();
        let apex = self.apex_in_world;
        let mut best: Option<ConeHit> = None;
        for &index in candidates {
            let collider = world.collider_at(index);
            if collider.aabb.intersects(&aabb) {
                best = closer(best, sector.nearest_on_collider(apex, collider, best));
            }
        }
        best
    }
}

/// The squared distance from `p` to the bounding box of the segment [a, b]: a lower bound of
/// the distance to any point of it.
fn box_distance_squared(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let below = a.min(b) - p;
    let above = p - a.max(b);
    let gap = below.max(above).max(DVec2::ZERO);
    gap.length_squared()
}

/// A cone prepared for queries: its convex wedges and its range.
#[derive(Debug, Clone, Copy)]
struct Sector {
    wedges: [Wedge; 2],
    count: usize,
    max_range: f64,
}

impl Sector {
    /// Whether a box lies wholly beyond one edge of a single-wedge sector (by more than a
    /// nanometre, so rounding cannot matter): nothing in it is inside the wedge, and the apex
    /// is not in it either (it lies on both edges), so it can give no reading and is skipped
    /// without clipping its edges. The maximum of a linear function over a box is its value
    /// at the centre plus the half-extents weighted by the normal's magnitudes.
    fn misses_box(&self, aabb: &Aabb) -> bool {
        if self.count != 1 {
            return false;
        }
        let wedge = &self.wedges[0];
        let centre = aabb.center() - wedge.apex;
        let half = aabb.half_extents();
        let beyond = |normal: DVec2| {
            normal.dot(centre) + normal.x.abs() * half.x + normal.y.abs() * half.y < -1e-9
        };
        beyond(DVec2::new(-wedge.right.y, wedge.right.x))
            || beyond(DVec2::new(wedge.left.y, -wedge.left.x))
    }

    /// The nearest point of one collider inside the sector, if it can beat `best` (a hit no
    /// nearer than `best` is never returned in its place, so skipping it changes nothing).
    fn nearest_on_collider(
        &self,
        apex: DVec2,
        collider: &Collider,
        best: Option<ConeHit>,
    ) -> Option<ConeHit> {
        if self.misses_box(&collider.aabb) {
            return None;
        }
        // Nothing in this collider can be nearer than its AABB: it cannot beat the best so
        // far, nor be read when the box lies out of range (a nanometre of slack).
        let box_distance = collider.aabb.distance_to_local_point(apex, true);
        if box_distance > self.max_range + 1e-9 || best.is_some_and(|b| box_distance >= b.distance)
        {
            return None;
        }
        match &collider.solid {
            Solid::Circle { center, radius } => self.nearest_on_disc(*center, *radius),
            Solid::Polygon { vertices } => {
                if collider.aabb.contains_local_point(apex) && collider.solid.contains(apex) {
                    return Some(ConeHit {
                        distance: 0.0,
                        point_in_world: apex,
                    });
                }
                let n = vertices.len();
                let mut nearest = None;
                for i in 0..n {
                    let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                    // An edge whose box lies beyond the best so far cannot win: it would have
                    // to be strictly nearer (a nanometre of slack covers the bound's rounding).
                    if let Some(bound) = closer(best, nearest).map(|h| h.distance + 1e-9)
                        && box_distance_squared(apex, a, b) >= bound * bound
                    {
                        continue;
                    }
                    nearest = closer(nearest, self.nearest_on_segment(a, b));
                }
                nearest
            }
        }
    }

    fn nearest_on_segment(&self, a: DVec2, b: DVec2) -> Option<ConeHit> {
        self.wedges[..self.count]
            .iter()
            .map(|w| w.nearest_on_segment(a, b))
            .fold(None, closer)
            .filter(|h| h.distance <= self.max_range)
    }

    fn nearest_on_disc(&self, center: DVec2, radius: f64) -> Option<ConeHit> {
        self.wedges[..self.count]
            .iter()
            .map(|w| w.nearest_on_disc(center, radius))
            .fold(None, closer)
            .filter(|h| h.distance <= self.max_range)
    }
}

/// The sonar ring: its parameters and the noise distribution built from them.
#[derive(Debug, Clone)]
pub struct SonarRing {
    params: SonarParams,
    body_radius: f64,
    noise: Option<Normal<f64>>,
    /// Each sensor's axis and wedge edges relative to the heading, turned by the heading's
    /// unit vector at a pose: one `sin_cos` per read instead of three per cone.
    mounts: [Mount; SONAR_COUNT],
}

/// A sensor's directions in the robot frame.
#[derive(Debug, Clone, Copy)]
struct Mount {
    axis: DVec2,
    edges: [[DVec2; 2]; 2],
    wedge_count: usize,
}

impl SonarRing {
    /// A ring with sensors on the body circle of radius `RobotParams::default().body_radius`;
    /// use [`SonarRing::with_body_radius`] for another body.
    pub fn new(params: SonarParams) -> Self {
        Self::with_body_radius(params, super::robot::RobotParams::default().body_radius)
    }

    /// A ring whose sensors sit on a body circle of the given radius.
    pub fn with_body_radius(params: SonarParams, body_radius: f64) -> Self {
        let noise = if params.noise_std > 0.0 && params.noise_std.is_finite() {
            Normal::new(0.0, params.noise_std).ok()
        } else {
            None
        };
        let mounts = params.mounting_angles.map(|angle| {
            let (edges, wedge_count) = wedge_edges(angle, params.half_aperture);
            Mount {
                axis: DVec2::from_angle(angle),
                edges,
                wedge_count,
            }
        });
        Self {
            params,
            body_radius,
            noise,
            mounts,
        }
    }

    /// The parameters the ring was built with.
    pub fn params(&self) -> &SonarParams {
        &self.params
    }

    /// The radius of the body circle the sensors sit on (m).
    pub fn body_radius(&self) -> f64 {
        self.body_radius
    }

    /// The field of view of sensor `index` (0 = sensor 1, leftmost) at a pose. Indices past the
    /// last sensor are clamped to it.
    pub fn cone(&self, index: usize, pose: Pose) -> Cone {
        self.turned_cone(index, pose, DVec2::from_angle(pose.heading))
    }

    /// [`SonarRing::cone`] given the heading's unit vector, shared by all seven cones.
    fn turned_cone(&self, index: usize, pose: Pose, heading: DVec2) -> Cone {
        let index = index.min(SONAR_COUNT - 1);
        let mount = &self.mounts[index];
        let turn = |e: [DVec2; 2]| [heading.rotate(e[0]), heading.rotate(e[1])];
        Cone {
            apex_in_world: pose.position + heading.rotate(mount.axis) * self.body_radius,
            direction: pose.heading + self.params.mounting_angles[index],
            half_angle: self.params.half_aperture,
            max_range: self.params.max_range,
            edges: [turn(mount.edges[0]), turn(mount.edges[1])],
            wedge_count: mount.wedge_count,
        }
    }

    /// All seven cones at a pose.
    pub fn cones(&self, pose: Pose) -> [Cone; SONAR_COUNT] {
        let heading = DVec2::from_angle(pose.heading);
        std::array::from_fn(|i| self.turned_cone(i, pose, heading))
    }

    /// Exact readings with no noise.
    ///
    /// ```
    /// use fuzzynav_sim::{Arena, DVec2, Obstacle, ObstacleShape, Pose, SonarParams, SonarRing, World};
    ///
    /// let arena = Arena { min: DVec2::splat(-10.0), max: DVec2::splat(10.0), wall_thickness: 0.1 };
    /// let pole = ObstacleShape::Circle { center: DVec2::new(2.0, 0.0), radius: 0.1 };
    /// let world = World::new(arena, vec![Obstacle::new(pole)]);
    /// let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
    /// let readings = sonar.read_exact(&world, Pose::new(DVec2::ZERO, 0.0));
    /// // Sensor 4 looks ahead from (0.2, 0): the pole's surface is 1.7 m away.
    /// assert!((readings.ranges[3] - 1.7).abs() < 1e-12);
    /// ```
    pub fn read_exact(&self, world: &World, pose: Pose) -> SonarReadings {
        self.read_with_hits(world, pose, None::<&mut rand_pcg::Pcg64Mcg>)
            .0
    }

    /// The readings at a pose: for each sensor the exact nearest obstacle distance in its sector,
    /// or `max_range` when nothing is in range. With `noise_std > 0` and an RNG, Gaussian noise
    /// is added to readings that saw something, then clamped to [0, max_range].
    pub fn read<R: Rng + ?Sized>(
        &self,
        world: &World,
        pose: Pose,
        noise_rng: Option<&mut R>,
    ) -> SonarReadings {
        self.read_with_hits(world, pose, noise_rng).0
    }

    /// Like [`SonarRing::read`], also returning each sensor's nearest point (before noise), for
    /// drawing echoes and for hit-point memories.
    pub fn read_with_hits<R: Rng + ?Sized>(
        &self,
        world: &World,
        pose: Pose,
        noise_rng: Option<&mut R>,
    ) -> (SonarReadings, [Option<DVec2>; SONAR_COUNT]) {
        // One BVH walk for the whole ring instead of one per cone: every cone lies within
        // the ring's reach of the centre.
        let reach = self.reach();
        let ring_box = Aabb::new(
            pose.position - DVec2::splat(reach),
            pose.position + DVec2::splat(reach),
        );
        let mut buffer = [0_u32; RING_CANDIDATES];
        let candidates = world.colliders_in(&ring_box, &mut buffer);
        self.read_among(world, pose, candidates, noise_rng)
    }

    /// [`SonarRing::read_with_hits`] for a robot that moves a little each call (a run): the
    /// colliders near it are gathered once into `near` for a box a margin wider than the
    /// ring's reach, and every read while the ring's box stays inside it filters that list
    /// instead of walking the BVH. The readings are the same bits as an uncached read: each
    /// cone still tests exactly the colliders that meet its own box, in the BVH's order.
    pub fn read_near<R: Rng + ?Sized>(
        &self,
        world: &World,
        pose: Pose,
        near: &mut Neighbourhood,
        noise_rng: Option<&mut R>,
    ) -> (SonarReadings, [Option<DVec2>; SONAR_COUNT]) {
        match world.refresh_neighbourhood(near, pose.position, self.reach(), NEIGHBOURHOOD_MARGIN) {
            Some(found) => self.read_among(world, pose, Some(found), noise_rng),
            None => self.read_with_hits(world, pose, noise_rng),
        }
    }

    /// How far from the robot's centre any cone reaches (m), with a micrometre of slack.
    fn reach(&self) -> f64 {
        self.body_radius.max(0.0) + self.params.max_range + 1e-6
    }

    /// The readings from colliders gathered for a box that holds every cone (`None`: too
    /// many, so each cone walks the BVH itself).
    fn read_among<R: Rng + ?Sized>(
        &self,
        world: &World,
        pose: Pose,
        candidates: Option<&[u32]>,
        mut noise_rng: Option<&mut R>,
    ) -> (SonarReadings, [Option<DVec2>; SONAR_COUNT]) {
        let max_range = self.params.max_range;
        let mut ranges = [max_range; SONAR_COUNT];
        let mut hits = [None; SONAR_COUNT];
        let reach = self.reach();
        let cones = self.cones(pose);
        for (i, cone) in cones.iter().enumerate() {
            let hit = match candidates {
                Some(found) if reach.is_finite() => cone.nearest_among(world, found),
                _ => cone.nearest_in_world(world),
            };
            if let Some(hit) = hit {
                let mut range = hit.distance;
                if let (Some(noise), Some(rng)) = (&self.noise, noise_rng.as_deref_mut()) {
                    range += noise.sample(rng);
                }
                ranges[i] = range.clamp(0.0, max_range);
                hits[i] = Some(hit.point_in_world);
            }
        }
        (SonarReadings { ranges }, hits)
    }

    /// A virtual sonar pass over open polylines given as segments (a navigator's virtual
    /// obstacles): the same exact sector maths, no noise, `max_range` when nothing is seen.
    pub fn read_segments(&self, segments: &[(DVec2, DVec2)], pose: Pose) -> [f64; SONAR_COUNT] {
        let cones = self.cones(pose);
        std::array::from_fn(|i| {
            let sector = cones[i].sector();
            segments
                .iter()
                .filter_map(|(a, b)| sector.nearest_on_segment(*a, *b))
                .map(|h| h.distance)
                .fold(self.params.max_range, f64::min)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The box a read culls with is the general sector box, without the trigonometry.
    #[test]
    fn the_fast_box_matches_the_general_one() {
        for step in 0..720 {
            let direction = -7.0 + f64::from(step) * 0.0391;
            for half_deg in [0.0, 1.0, 15.0, 44.9, 45.0, 60.0, 90.0] {
                let cone = Cone::new(
                    DVec2::new(1.5, -2.0),
                    direction,
                    half_deg * std::f64::consts::PI / 180.0,
                    3.0,
                );
                let sector = cone.sector();
                let fast = cone.aabb_with(sector.wedges[0].left, sector.wedges[0].right);
                let general = cone.aabb();
                let gap = (fast.mins - general.mins)
                    .abs()
                    .max((fast.maxs - general.maxs).abs());
                assert!(
                    gap.max_element() < 1e-12,
                    "direction {direction}, half {half_deg}°: {fast:?} vs {general:?}"
                );
            }
        }
    }
}
