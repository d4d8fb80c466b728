//! `mixed`: two or three elements in one 24 × 16 m arena: a doorway wall (one or two doorways,
//! up to ±10° off the perpendicular), a trap on the start's side (a U, a corner, a dead-end
//! corridor or a hooked U, turned by up to ±25° off the way to the target) and 3–6 pieces of
//! convex clutter, in one of the combinations wall + trap + clutter, wall + trap,
//! trap + clutter, wall + clutter. Tests that the behaviours work one after another.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::doorway::{doorway_count, doorway_wall};
use super::geometry::{Piece, uniform};
use super::{Layout, corner, dead_end, interior, spiral, u_trap};
use crate::generate::convex_shape;
use fuzzynav_scenario::{ObstacleSpec, signed_distance};

const ARENA: DVec2 = DVec2::new(24.0, 16.0);

/// One attempt, drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let keep = body_radius + 0.4;
    let (wall, trap, clutter) = match rng.random_range(0..4u32) {
        0 => (true, true, true),
        1 => (true, true, false),
        2 => (false, true, true),
        _ => (true, false, true),
    };
    let mut piece = Piece::default();
    // The start side ends here (m, x), the target side begins here.
    let (mut front_end, mut back_start) = (hi.x, lo.x);
    if wall {
        let center = uniform(rng, 0.55 * ARENA.x, 0.65 * ARENA.x);
        let slant = uniform(rng, -10f64.to_radians(), 10f64.to_radians()).tan() * ARENA.y / 2.0;
        let thickness = uniform(rng, 0.1, 0.3);
        let count = doorway_count(rng).min(2);
        doorway_wall(
            &mut piece,
            DVec2::new(center - slant, 0.0),
            DVec2::new(center + slant, ARENA.y),
            count,
            thickness,
            rng,
        )?;
        front_end = center - slant.abs() - thickness / 2.0 - 1.0;
        back_start = center + slant.abs() + thickness / 2.0 + 2.0;
    }
    let random_point = |rng: &mut Pcg64Mcg, x_lo: f64, x_hi: f64| {
        DVec2::new(
            uniform(rng, x_lo + keep, x_hi - keep),
            uniform(rng, lo.y + keep, hi.y - keep),
        )
    };
    if trap {
        let mut element = match rng.random_range(0..4u32) {
            0 => u_trap::piece(rng, body_radius),
            1 => corner::piece(rng, body_radius),
            2 => dead_end::piece(rng, body_radius),
            _ => spiral::hook(rng, body_radius),
        };
        element.rotate(uniform(rng, -25f64.to_radians(), 25f64.to_radians()));
        if !element.fit_into(lo, DVec2::new(front_end, hi.y), 1.2, keep, rng) {
            return None;
        }
        piece.shapes.extend(element.shapes);
        piece.start = element.start;
        piece.target = element.target;
    } else {
        piece.start = random_point(rng, lo.x, front_end.min(0.4 * ARENA.x));
    }
    if wall {
        piece.target = random_point(rng, back_start, hi.x);
    }
    let mut extra = Vec::new();
    if clutter {
        let specs: Vec<ObstacleSpec> = piece.shapes.iter().map(super::geometry::to_spec).collect();
        for _ in 0..rng.random_range(3..=6u32) {
            if let Some(spec) = place_clutter(rng, &specs, &extra, &piece, body_radius) {
                extra.push(spec);
            }
        }
    }
    Some(Layout {
        arena: ARENA,
        piece,
        extra,
    })
}

/// One convex obstacle by rejection sampling: inside the arena, clear of the start and the
/// target by 0.6 m, and a robot diameter (plus 0.1 m) away from everything placed.
fn place_clutter(
    rng: &mut Pcg64Mcg,
    placed: &[ObstacleSpec],
    extra: &[ObstacleSpec],
    piece: &Piece,
    body_radius: f64,
) -> Option<ObstacleSpec> {
    let (lo, hi) = interior(ARENA);
    for _ in 0..60 {
        let center = DVec2::new(uniform(rng, lo.x, hi.x), uniform(rng, lo.y, hi.y));
        let candidate = convex_shape(rng, center);
        let bound = candidate.bound;
        let inside = center.cmpge(lo + DVec2::splat(bound + 0.5)).all()
            && center.cmple(hi - DVec2::splat(bound + 0.5)).all();
        let clear = bound + 0.6 + body_radius;
        let apart = placed
            .iter()
            .chain(extra)
            .all(|o| signed_distance(o, center) >= bound + 2.0 * body_radius + 0.1);
        if inside
            && apart
            && center.distance(piece.start) >= clear
            && center.distance(piece.target) >= clear
        {
            return Some(candidate.spec);
        }
    }
    None
}
