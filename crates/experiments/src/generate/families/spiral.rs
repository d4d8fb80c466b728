//! `spiral`: spirals and hooks. In 60 % of the layouts a polygonal spiral of 1.5–2.5 turns
//! (6, 8 or 12 wall segments per turn, 1.5–2.2 m between turns, innermost radius 0.9–1.3 m):
//! the robot starts at its centre and must wind out to a target outside, or starts outside and
//! the target lies behind it. Otherwise a U (2.5–6 m wide, 2.5–7 m deep) whose arm hooks back
//! across the mouth (J) and on towards the bottom (G), target behind the bottom. Both punish
//! methods that follow a wall too long or lock a turning side too early.

use std::f64::consts::{PI, TAU};

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, dir, u_outline, uniform};
use super::{Layout, place_in_arena};

const ARENA: DVec2 = DVec2::new(20.0, 16.0);

/// One attempt.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let mut piece = if rng.random_bool(0.6) {
        spiral(rng)
    } else {
        hook(rng, body_radius)
    };
    if rng.random_bool(0.5) {
        piece.mirror_y();
    }
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}

/// A polygonal Archimedean spiral around the origin.
fn spiral(rng: &mut Pcg64Mcg) -> Piece {
    let per_turn = [6usize, 8, 12][rng.random_range(0..3usize)];
    let turns = uniform(rng, 1.5, 2.5);
    let pitch = uniform(rng, 1.5, 2.2);
    let inner = uniform(rng, 0.9, 1.3);
    let thickness = uniform(rng, 0.1, 0.25);
    let step = TAU / per_turn as f64;
    let count = (turns * per_turn as f64).floor() as usize;
    let points: Vec<DVec2> = (0..=count)
        .map(|j| {
            let angle = j as f64 * step;
            dir(angle) * (inner + pitch * angle / TAU)
        })
        .collect();
    let end_angle = count as f64 * step;
    let outer = inner + pitch * end_angle / TAU;
    let mut piece = Piece::default();
    piece.polyline(&points, thickness);
    if rng.random_bool(0.4) {
        // From the centre out.
        piece.start = DVec2::ZERO;
        piece.target = dir(uniform(rng, 0.0, TAU)) * (outer + uniform(rng, 1.0, 3.0));
    } else {
        // From outside, beside the mouth, to the far side.
        let side = end_angle + uniform(rng, 0.4, 1.0);
        piece.start = dir(side) * (outer + uniform(rng, 0.8, 2.0));
        piece.target = dir(side + PI + uniform(rng, -0.5, 0.5)) * (outer + uniform(rng, 1.0, 3.0));
    }
    piece
}

/// A U (bottom at the origin, mouth towards −x) whose second arm hooks back inside: across
/// the mouth (J) and, half the time, on towards the bottom (G).
pub(super) fn hook(rng: &mut Pcg64Mcg, body_radius: f64) -> Piece {
    let width = uniform(rng, 2.5, 6.0);
    let depth = uniform(rng, 2.5, 7.0);
    let thickness = uniform(rng, 0.1, 0.3);
    let [a, b, c, d] = u_outline(DVec2::ZERO, DVec2::X, width, depth, thickness);
    let across = d + DVec2::Y * uniform(rng, 0.3 * width, (width - 1.2).max(0.3 * width));
    let mut points = vec![a, b, c, d, across];
    if rng.random_bool(0.5) {
        points.push(across + DVec2::X * uniform(rng, 0.3 * depth, 0.7 * depth));
    }
    let mut piece = Piece::default();
    piece.polyline(&points, thickness);
    let keep = body_radius + 0.3;
    let lateral = (width / 2.0 - keep).max(0.0);
    piece.start = if rng.random_bool(0.5) {
        DVec2::new(
            -uniform(rng, thickness / 2.0 + keep, 0.8 * depth),
            uniform(rng, -lateral, lateral),
        )
    } else {
        DVec2::new(
            -depth - uniform(rng, 0.6, 2.5),
            uniform(rng, -width / 2.0, width / 2.0),
        )
    };
    piece.target = dir(uniform(rng, -PI / 3.0, PI / 3.0)) * uniform(rng, 1.0, 3.5);
    piece
}
