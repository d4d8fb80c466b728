//! The shapes a family draws before they become file obstacles: walls and circles in
//! SI units, grouped with a start and a target into a [`Piece`] that is composed in its own frame
//! (the way to the target along +x), then rotated and moved into the arena as one. Keeping the
//! geometry here lets every family share the rounding, the bounds and the placement.

use glam::DVec2;
use rand::Rng;

pub(super) use crate::generate::mm;
use fuzzynav_scenario::ObstacleSpec;
use fuzzynav_sim::ObstacleShape;

/// Uniform on `[lo, hi)`; `lo` when the interval is empty, so computed bounds never panic.
pub(super) fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        lo + (hi - lo) * rng.random::<f64>()
    } else {
        lo
    }
}

/// The unit vector at `angle` (rad, CCW from +x).
pub(super) fn dir(angle: f64) -> DVec2 {
    DVec2::from_angle(angle)
}

/// A box that contains a drawn obstacle (a wall's ends grown by half its thickness; the
/// corners' box for the kinds the families do not draw).
fn bounds(shape: &ObstacleShape) -> (DVec2, DVec2) {
    match shape {
        ObstacleShape::Wall {
            from,
            to,
            thickness,
        } => {
            let half = DVec2::splat(thickness / 2.0);
            (from.min(*to) - half, from.max(*to) + half)
        }
        ObstacleShape::Circle { center, radius } => (
            *center - DVec2::splat(*radius),
            *center + DVec2::splat(*radius),
        ),
        ObstacleShape::Rectangle {
            center,
            half_extents,
            angle,
        } => {
            let (sin, cos) = (angle.sin().abs(), angle.cos().abs());
            let reach = DVec2::new(
                half_extents.x * cos + half_extents.y * sin,
                half_extents.x * sin + half_extents.y * cos,
            );
            (*center - reach, *center + reach)
        }
        other => {
            let corners = other.corners().unwrap_or_default();
            corners.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), &c| (lo.min(c), hi.max(c)),
            )
        }
    }
}

/// The file form of a drawn obstacle, rounded to the millimetre as generated files are.
pub(super) fn to_spec(shape: &ObstacleShape) -> ObstacleSpec {
    let rounded = match shape {
        ObstacleShape::Wall {
            from,
            to,
            thickness,
        } => ObstacleShape::Wall {
            from: mm_point(*from),
            to: mm_point(*to),
            thickness: mm(*thickness),
        },
        ObstacleShape::Circle { center, radius } => ObstacleShape::Circle {
            center: mm_point(*center),
            radius: mm(*radius),
        },
        ObstacleShape::Rectangle {
            center,
            half_extents,
            angle,
        } => ObstacleShape::Rectangle {
            center: mm_point(*center),
            half_extents: mm_point(*half_extents),
            // To the milliradian: a millimetre at a metre.
            angle: (angle * 1e3).round() / 1e3,
        },
        other => other.clone(),
    };
    ObstacleSpec::from_shape(&rounded, "")
}

/// A point rounded to the millimetre.
fn mm_point(p: DVec2) -> DVec2 {
    DVec2::new(mm(p.x), mm(p.y))
}

/// A family's element: obstacles with the start and the target they were drawn for.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Piece {
    pub shapes: Vec<ObstacleShape>,
    pub start: DVec2,
    pub target: DVec2,
}

impl Piece {
    /// Adds a straight wall.
    pub fn wall(&mut self, from: DVec2, to: DVec2, thickness: f64) {
        self.shapes.push(ObstacleShape::Wall {
            from,
            to,
            thickness,
        });
    }

    /// Adds a pole.
    pub fn circle(&mut self, center: DVec2, radius: f64) {
        self.shapes.push(ObstacleShape::Circle { center, radius });
    }

    /// Adds walls along a polyline; each wall is extended by half the thickness at the inner
    /// joints, so consecutive walls overlap and the corner leaves no slit.
    pub fn polyline(&mut self, points: &[DVec2], thickness: f64) {
        let last = points.len().saturating_sub(2);
        for (i, pair) in points.windows(2).enumerate() {
            let (a, b) = (pair[0], pair[1]);
            let along = (b - a).normalize_or_zero() * (thickness / 2.0);
            let from = if i > 0 { a - along } else { a };
            let to = if i < last { b + along } else { b };
            self.wall(from, to, thickness);
        }
    }

    /// Rotates everything by `angle` (rad) about the local origin.
    pub fn rotate(&mut self, angle: f64) {
        self.transform(dir(angle), DVec2::ZERO);
    }

    /// Moves everything by `offset`.
    pub fn translate(&mut self, offset: DVec2) {
        self.transform(DVec2::X, offset);
    }

    fn transform(&mut self, rotation: DVec2, offset: DVec2) {
        for shape in &mut self.shapes {
            *shape = shape.transformed(rotation, offset);
        }
        self.start = rotation.rotate(self.start) + offset;
        self.target = rotation.rotate(self.target) + offset;
    }

    /// Mirrors the piece across its local x axis (y → −y), e.g. a spiral turning the other way.
    pub(crate) fn mirror_y(&mut self) {
        let flip = |p: DVec2| DVec2::new(p.x, -p.y);
        for shape in &mut self.shapes {
            *shape = shape.mirrored_y();
        }
        self.start = flip(self.start);
        self.target = flip(self.target);
    }

    /// The box around every obstacle, or `None` for a piece without obstacles.
    pub(crate) fn obstacle_bounds(&self) -> Option<(DVec2, DVec2)> {
        self.shapes
            .iter()
            .map(bounds)
            .reduce(|(lo, hi), (a, b)| (lo.min(a), hi.max(b)))
    }

    /// Moves the piece by a random offset so that its obstacles stay `obstacle_margin` and its
    /// start and target `point_margin` inside the region `[lo, hi]`; `false` (piece unchanged)
    /// when it does not fit.
    pub(crate) fn fit_into(
        &mut self,
        lo: DVec2,
        hi: DVec2,
        obstacle_margin: f64,
        point_margin: f64,
        rng: &mut impl Rng,
    ) -> bool {
        let points = (self.start.min(self.target), self.start.max(self.target));
        let (mut min_offset, mut max_offset) = (
            lo + DVec2::splat(point_margin) - points.0,
            hi - DVec2::splat(point_margin) - points.1,
        );
        if let Some((a, b)) = self.obstacle_bounds() {
            min_offset = min_offset.max(lo + DVec2::splat(obstacle_margin) - a);
            max_offset = max_offset.min(hi - DVec2::splat(obstacle_margin) - b);
        }
        if !(min_offset.is_finite() && max_offset.is_finite()) || min_offset.cmpgt(max_offset).any()
        {
            return false;
        }
        let offset = DVec2::new(
            uniform(rng, min_offset.x, max_offset.x),
            uniform(rng, min_offset.y, max_offset.y),
        );
        self.translate(offset);
        true
    }
}

/// The four corners of a U's walls as a polyline: the bottom wall's centre line is centred on
/// `bottom`, the arms run `depth` back against `axis` (the mouth faces −axis), and `width` is
/// the clear width between the arms.
pub(super) fn u_outline(
    bottom: DVec2,
    axis: DVec2,
    width: f64,
    depth: f64,
    thickness: f64,
) -> [DVec2; 4] {
    let side = axis.perp() * (width / 2.0 + thickness / 2.0);
    let mouth = bottom - axis * depth;
    [mouth + side, bottom + side, bottom - side, mouth - side]
}
