//! `corner`: an L (30 %) or V corner, the apex pointing at the target and the opening facing
//! the start: V angle 30–120°, arms 2–6 m, walls 0.1–0.3 m. The robot starts inside the corner
//! or in front of its opening; the target is 1–3 m behind the apex. The narrower the V, the
//! deeper the local minimum of a potential-field-like method.

use std::f64::consts::PI;

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, dir, uniform};
use super::{Layout, place_in_arena};

const ARENA: DVec2 = DVec2::new(16.0, 12.0);

/// The corner with its apex at the origin, opening towards −x, with a start and a target.
pub(super) fn piece(rng: &mut Pcg64Mcg, body_radius: f64) -> Piece {
    let angle = if rng.random_bool(0.3) {
        PI / 2.0
    } else {
        uniform(rng, 30f64.to_radians(), 120f64.to_radians())
    };
    let (arm1, arm2) = (uniform(rng, 2.0, 6.0), uniform(rng, 2.0, 6.0));
    let t = uniform(rng, 0.1, 0.3);
    let mut piece = Piece::default();
    piece.polyline(
        &[
            dir(PI - angle / 2.0) * arm1,
            DVec2::ZERO,
            dir(PI + angle / 2.0) * arm2,
        ],
        t,
    );
    let half = angle / 2.0;
    let nearest = (body_radius + 0.35 + t / 2.0) / half.sin();
    let farthest = arm1.min(arm2) * half.cos() + 2.5;
    piece.start = DVec2::new(-uniform(rng, nearest, farthest), uniform(rng, -0.3, 0.3));
    piece.target = DVec2::new(uniform(rng, 1.0, 3.0), uniform(rng, -1.0, 1.0));
    piece
}

/// One attempt: the element at a random angle somewhere in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let piece = piece(rng, body_radius);
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}
