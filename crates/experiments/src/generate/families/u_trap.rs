//! `u-trap`: one U between the start and the target, the classic local-minimum trap. Inside
//! 1–6 m wide and 2–8 m deep, walls 0.1–0.3 m thick; the robot starts inside it, in front of
//! its mouth or on the far side of the start–target line, and the target lies behind its
//! bottom (within ±60° of its axis in 70 % of the layouts, within ±120° otherwise).

use std::f64::consts::PI;

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, dir, u_outline, uniform};
use super::{Layout, place_in_arena};

/// The arena of this family (m): room for the deepest U with a way around it.
const ARENA: DVec2 = DVec2::new(20.0, 16.0);

/// A U trap with its bottom at the origin and its mouth towards −x, with a start and a target.
pub(super) fn piece(rng: &mut Pcg64Mcg, body_radius: f64) -> Piece {
    let width = uniform(rng, 1.0, 6.0);
    let depth = uniform(rng, 2.0, 8.0);
    let thickness = uniform(rng, 0.1, 0.3);
    let mut piece = Piece::default();
    piece.polyline(
        &u_outline(DVec2::ZERO, DVec2::X, width, depth, thickness),
        thickness,
    );
    let off_axis = if rng.random_bool(0.7) {
        uniform(rng, -PI / 3.0, PI / 3.0)
    } else {
        uniform(rng, -2.0 * PI / 3.0, 2.0 * PI / 3.0)
    };
    let towards_target = dir(off_axis);
    piece.target = towards_target * uniform(rng, thickness / 2.0 + 1.0, 4.0);
    let keep = body_radius + 0.3;
    let lateral = (width / 2.0 - keep).max(0.0);
    piece.start = match rng.random_range(0..3u32) {
        0 if lateral > 0.0 => DVec2::new(
            -uniform(rng, thickness / 2.0 + keep, 0.8 * depth),
            uniform(rng, -lateral, lateral),
        ),
        1 => DVec2::new(
            -depth - uniform(rng, 0.5, 2.5),
            uniform(rng, -width / 4.0, width / 4.0),
        ),
        _ => -towards_target * uniform(rng, depth + 1.0, depth + 4.0),
    };
    piece
}

/// One attempt: the U at a random angle somewhere in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let piece = piece(rng, body_radius);
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}
