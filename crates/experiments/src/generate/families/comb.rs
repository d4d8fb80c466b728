//! `comb`: a long wall with 3–6 pockets (teeth) facing the start, each 1–3 m wide and
//! 1.5–4 m deep, the whole comb at most 13 m long; the target is 1–3 m behind the wall, so the
//! way leads past every pocket to the comb's end. Tests that a method which escaped one pocket
//! does not enter the next.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, place_in_arena};

const ARENA: DVec2 = DVec2::new(20.0, 16.0);

/// Longest comb (m).
const MAX_LENGTH: f64 = 13.0;

/// One attempt; the back wall along y at x = 0, the teeth towards −x.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let thickness = uniform(rng, 0.1, 0.3);
    let wanted = rng.random_range(3..=6usize);
    let depth = uniform(rng, 1.5, 4.0);
    let mut widths = Vec::new();
    let mut length = thickness;
    for _ in 0..wanted {
        let width = uniform(rng, 1.0, 3.0);
        if length + width + thickness > MAX_LENGTH {
            break;
        }
        widths.push(width);
        length += width + thickness;
    }
    if widths.len() < 3 {
        return None;
    }
    let half = length / 2.0;
    let mut piece = Piece::default();
    piece.wall(DVec2::new(0.0, -half), DVec2::new(0.0, half), thickness);
    let mut y = -half + thickness / 2.0;
    let mut pockets = Vec::new();
    let mut longest: f64 = 0.0;
    for i in 0..=widths.len() {
        let tooth = uniform(rng, (depth - 0.3).max(1.5), (depth + 0.3).min(4.0));
        longest = longest.max(tooth);
        piece.wall(DVec2::new(0.0, y), DVec2::new(-tooth, y), thickness);
        if let Some(width) = widths.get(i) {
            pockets.push((y + thickness / 2.0 + width / 2.0, tooth));
            y += width + thickness;
        }
    }
    let keep = body_radius + 0.3;
    piece.start = if rng.random_bool(0.3) {
        let (center, tooth) = pockets[rng.random_range(0..pockets.len())];
        DVec2::new(-uniform(rng, thickness / 2.0 + keep, 0.7 * tooth), center)
    } else {
        DVec2::new(
            -longest - uniform(rng, 1.0, 3.5),
            uniform(rng, -half + 0.5, half - 0.5),
        )
    };
    piece.target = DVec2::new(uniform(rng, 1.0, 3.0), uniform(rng, -half, half));
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}
