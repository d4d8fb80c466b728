//! `specks`: open ground (14 × 9 m) strewn with 20–120 things a sonar ring barely sees, discs of
//! 2–6 cm diameter (four in five) and squares of 2–5 cm, a third of them within 0.6 m of the
//! straight line from the start to the target; sometimes one or two ordinary boxes or discs
//! (0.3–0.6 m) as well. The start is near one end, the target near the other. Tests
//! collisions with obstacles too small for the cones to return reliably.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, interior};
use fuzzynav_sim::ObstacleShape;

const ARENA: DVec2 = DVec2::new(14.0, 9.0);

/// Fewest and most specks of a layout.
const SPECKS: (u32, u32) = (20, 120);

/// One attempt, drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let margin = body_radius + 0.5;
    let near = DVec2::new(
        uniform(rng, lo.x + margin, lo.x + 2.0),
        uniform(rng, lo.y + margin, hi.y - margin),
    );
    let far = DVec2::new(
        uniform(rng, hi.x - 2.0, hi.x - margin),
        uniform(rng, lo.y + margin, hi.y - margin),
    );
    let (start, target) = if rng.random_bool(0.5) {
        (near, far)
    } else {
        (far, near)
    };
    let mut piece = Piece {
        start,
        target,
        ..Piece::default()
    };
    // Keeps every obstacle off the start and the target by this much beyond its own size.
    let keep = body_radius + 0.4;
    let clear_of_ends =
        |p: DVec2, size: f64| p.distance(start) >= keep + size && p.distance(target) >= keep + size;
    for _ in 0..rng.random_range(0..=2u32) {
        let size = uniform(rng, 0.3, 0.6);
        let p = start.lerp(target, uniform(rng, 0.3, 0.7))
            + (target - start).normalize_or_zero().perp() * uniform(rng, -1.5, 1.5);
        if !clear_of_ends(p, size) {
            continue;
        }
        if rng.random_bool(0.5) {
            piece.circle(p, size / 2.0);
        } else {
            piece.shapes.push(ObstacleShape::Rectangle {
                center: p,
                half_extents: DVec2::splat(size / 2.0),
                angle: uniform(rng, 0.0, std::f64::consts::FRAC_PI_2),
            });
        }
    }
    let count = rng.random_range(SPECKS.0..=SPECKS.1);
    let axis = (target - start).normalize_or_zero();
    let mut placed = 0;
    // Draws until `count` specks stand clear of the start and the target (a bounded number
    // of tries, so a bad draw cannot loop).
    for _ in 0..4 * count {
        if placed == count {
            break;
        }
        let p = if rng.random_bool(1.0 / 3.0) {
            start.lerp(target, uniform(rng, 0.1, 0.9)) + axis.perp() * uniform(rng, -0.6, 0.6)
        } else {
            DVec2::new(
                uniform(rng, lo.x + 0.3, hi.x - 0.3),
                uniform(rng, lo.y + 0.3, hi.y - 0.3),
            )
        };
        if !clear_of_ends(p, 0.03) {
            continue;
        }
        if rng.random_bool(0.8) {
            // Diameter 2–6 cm.
            piece.circle(p, uniform(rng, 0.010, 0.030));
        } else {
            let side = mm_side(uniform(rng, 0.02, 0.05));
            piece.shapes.push(ObstacleShape::Rectangle {
                center: p,
                half_extents: DVec2::splat(side / 2.0),
                angle: 0.0,
            });
        }
        placed += 1;
    }
    if placed < count {
        return None;
    }
    Some(Layout {
        arena: ARENA,
        piece,
        extra: Vec::new(),
    })
}

/// A square's side rounded to 2 mm, so its half extent is a whole millimetre.
fn mm_side(side: f64) -> f64 {
    (side * 500.0).round() / 500.0
}
