//! `doorway`: a wall across the whole arena (up to ±20° off the perpendicular) with one to
//! three doorways 0.8–2.0 m wide (the gap between the wall ends), at random places along it;
//! the start is in front of the wall and the target behind it, so the doorway is seldom on the
//! straight line. Tests finding and passing a narrow opening instead of following the wall.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, interior};

const ARENA: DVec2 = DVec2::new(16.0, 12.0);

/// Closest two doorways come along the wall (m).
const DOORWAY_SPACING: f64 = 1.0;

/// A wall from `bottom` to `top` (both on the arena's outer edge, inside its walls) with
/// `count` doorways of 0.8–2.0 m; `None` when they do not fit apart.
pub(super) fn doorway_wall(
    piece: &mut Piece,
    bottom: DVec2,
    top: DVec2,
    count: usize,
    thickness: f64,
    rng: &mut Pcg64Mcg,
) -> Option<()> {
    let length = bottom.distance(top);
    let along = (top - bottom) / length;
    // Gaps as (start, end) distances from `bottom`, kept 0.6 m off the arena walls.
    let mut gaps: Vec<(f64, f64)> = Vec::new();
    for _ in 0..count {
        let width = uniform(rng, 0.8, 2.0);
        let center = uniform(rng, 0.7 + width / 2.0, length - 0.7 - width / 2.0);
        let gap = (center - width / 2.0, center + width / 2.0);
        if gaps
            .iter()
            .any(|g| gap.0 < g.1 + DOORWAY_SPACING && g.0 < gap.1 + DOORWAY_SPACING)
        {
            return None;
        }
        gaps.push(gap);
    }
    gaps.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut from = 0.0;
    for (a, b) in gaps {
        piece.wall(bottom + along * from, bottom + along * a, thickness);
        from = b;
    }
    piece.wall(bottom + along * from, top, thickness);
    Some(())
}

/// How many doorways: one (50 %), two (35 %) or three.
pub(super) fn doorway_count(rng: &mut Pcg64Mcg) -> usize {
    match rng.random::<f64>() {
        p if p < 0.5 => 1,
        p if p < 0.85 => 2,
        _ => 3,
    }
}

/// One attempt, drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let center = uniform(rng, 0.4 * ARENA.x, 0.6 * ARENA.x);
    let slant = uniform(rng, -20f64.to_radians(), 20f64.to_radians()).tan() * ARENA.y / 2.0;
    let (bottom, top) = (
        DVec2::new(center - slant, 0.0),
        DVec2::new(center + slant, ARENA.y),
    );
    let thickness = uniform(rng, 0.1, 0.3);
    let mut piece = Piece::default();
    doorway_wall(&mut piece, bottom, top, doorway_count(rng), thickness, rng)?;
    let reach = slant.abs() + thickness / 2.0 + 2.0;
    let keep = body_radius + 0.4;
    let front = DVec2::new(
        uniform(rng, lo.x + keep, center - reach),
        uniform(rng, lo.y + keep, hi.y - keep),
    );
    let behind = DVec2::new(
        uniform(rng, center + reach, hi.x - keep),
        uniform(rng, lo.y + keep, hi.y - keep),
    );
    (piece.start, piece.target) = if rng.random_bool(0.5) {
        (front, behind)
    } else {
        (behind, front)
    };
    Some(Layout {
        arena: ARENA,
        piece,
        extra: Vec::new(),
    })
}
