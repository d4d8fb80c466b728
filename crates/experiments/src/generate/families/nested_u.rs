//! `nested-u`: a U inside a wider U, both opening towards the start (the inner one rotated by
//! up to ±25° in 30 % of the layouts), the target behind both bottoms. A method that escapes
//! the inner trap must not fall into the outer one. Outer: 4–7 m wide, 4–8 m deep; inner: at
//! least 1.2 m wide with 1.0–1.6 m between the arms and 0.9–1.5 m between the bottoms.

use std::f64::consts::PI;

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, dir, u_outline, uniform};
use super::{Layout, place_in_arena};

const ARENA: DVec2 = DVec2::new(20.0, 16.0);

/// One attempt; `None` when the inner U does not fit inside the outer one.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let outer_width = uniform(rng, 4.0, 7.0);
    let outer_depth = uniform(rng, 4.0, 8.0);
    let outer_t = uniform(rng, 0.1, 0.3);
    let inner_t = uniform(rng, 0.1, 0.3);
    let side_gap = uniform(rng, 1.0, 1.6);
    let bottom_gap = uniform(rng, 0.9, 1.5);
    let inner_width_max = outer_width - 2.0 * side_gap - 2.0 * inner_t;
    if inner_width_max < 1.2 {
        return None;
    }
    let inner_width = uniform(rng, 1.2, inner_width_max);
    let inner_depth = uniform(rng, 1.5, outer_depth - bottom_gap - 0.5);
    let inner_bottom = DVec2::new(-(outer_t / 2.0 + bottom_gap + inner_t / 2.0), 0.0);
    let inner_axis = if rng.random_bool(0.3) {
        dir(uniform(rng, -25f64.to_radians(), 25f64.to_radians()))
    } else {
        DVec2::X
    };
    let inner = u_outline(inner_bottom, inner_axis, inner_width, inner_depth, inner_t);
    // The inner U stays clear of the outer walls (so a rotated one cannot seal a passage).
    let clear = 0.6 + inner_t;
    let inside = inner.iter().all(|p| {
        p.x <= -outer_t / 2.0 - clear
            && p.x >= -outer_depth + 0.3
            && p.y.abs() <= outer_width / 2.0 - clear
    });
    if !inside {
        return None;
    }
    let mut piece = Piece::default();
    piece.polyline(
        &u_outline(DVec2::ZERO, DVec2::X, outer_width, outer_depth, outer_t),
        outer_t,
    );
    piece.polyline(&inner, inner_t);
    let keep = body_radius + 0.3;
    let lateral = (inner_width / 2.0 - keep).max(0.0);
    piece.start = match rng.random_range(0..3u32) {
        0 => {
            inner_bottom - inner_axis * uniform(rng, inner_t / 2.0 + keep, 0.8 * inner_depth)
                + inner_axis.perp() * uniform(rng, -lateral, lateral)
        }
        1 => inner_bottom - inner_axis * (inner_depth + uniform(rng, 0.4, 1.0)),
        _ => DVec2::new(
            -outer_depth - uniform(rng, 0.5, 2.5),
            uniform(rng, -outer_width / 4.0, outer_width / 4.0),
        ),
    };
    piece.target = dir(uniform(rng, -PI / 4.0, PI / 4.0)) * uniform(rng, 1.0, 3.5);
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}
