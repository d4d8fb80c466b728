//! `dead-end`: a corridor 1.0–2.5 m wide and 3–8 m long whose entrance lies at the start and
//! points at the target, closed at the far end; in half the layouts it branches (a closed side
//! corridor, or a closed T at its end). The target is 1.5–4 m beyond the end, so the real way
//! is back out and around. Tests memory of explored places (a reactive method re-enters).

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, place_in_arena};

const ARENA: DVec2 = DVec2::new(20.0, 16.0);

/// The corridor along +x from its entrance at the origin, with a start and a target.
pub(super) fn piece(rng: &mut Pcg64Mcg, body_radius: f64) -> Piece {
    let width = uniform(rng, 1.0, 2.5);
    let length = uniform(rng, 3.0, 8.0);
    let t = uniform(rng, 0.1, 0.3);
    let side = width / 2.0 + t / 2.0;
    let mut piece = Piece::default();
    let mut far_end = length;
    match rng.random_range(0..4u32) {
        // A side corridor off one wall, closed.
        0 if length > 4.2 => {
            let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            let gap = uniform(rng, 1.0, 2.0);
            let at = uniform(rng, 1.0 + gap / 2.0, length - 1.0 - gap / 2.0);
            let reach = uniform(rng, 1.5, 4.0);
            let (a, b) = (at - gap / 2.0 - t / 2.0, at + gap / 2.0 + t / 2.0);
            piece.wall(
                DVec2::new(0.0, -sign * side),
                DVec2::new(length, -sign * side),
                t,
            );
            piece.wall(DVec2::new(0.0, sign * side), DVec2::new(a, sign * side), t);
            piece.wall(
                DVec2::new(b, sign * side),
                DVec2::new(length, sign * side),
                t,
            );
            let tip = sign * (width / 2.0 + reach);
            piece.polyline(
                &[
                    DVec2::new(a, sign * side),
                    DVec2::new(a, tip),
                    DVec2::new(b, tip),
                    DVec2::new(b, sign * side),
                ],
                t,
            );
            piece.wall(
                DVec2::new(length, -side - t / 2.0),
                DVec2::new(length, side + t / 2.0),
                t,
            );
        }
        // A T at the end: a cross corridor closed at both ends.
        1 => {
            let cross = uniform(rng, 1.0, 2.0);
            let arm = uniform(rng, 1.5, 3.0);
            let back = length + cross + t;
            let tip = width / 2.0 + arm;
            for sign in [-1.0, 1.0] {
                piece.polyline(
                    &[
                        DVec2::new(0.0, sign * side),
                        DVec2::new(length, sign * side),
                        DVec2::new(length, sign * tip),
                        DVec2::new(back, sign * tip),
                    ],
                    t,
                );
            }
            piece.wall(
                DVec2::new(back, -tip - t / 2.0),
                DVec2::new(back, tip + t / 2.0),
                t,
            );
            far_end = back;
        }
        // A plain closed corridor.
        _ => piece.polyline(
            &[
                DVec2::new(0.0, side),
                DVec2::new(length, side),
                DVec2::new(length, -side),
                DVec2::new(0.0, -side),
            ],
            t,
        ),
    }
    let keep = body_radius + 0.3;
    let lateral = (width / 2.0 - keep).max(0.0);
    piece.start = if rng.random_bool(0.4) && lateral > 0.0 {
        DVec2::new(
            uniform(rng, 0.6, (length / 2.0).min(2.0)),
            uniform(rng, -lateral, lateral),
        )
    } else {
        DVec2::new(
            -uniform(rng, 0.5, 2.0),
            uniform(rng, -width / 4.0, width / 4.0),
        )
    };
    piece.target = DVec2::new(far_end + uniform(rng, 1.5, 4.0), uniform(rng, -1.5, 1.5));
    piece
}

/// One attempt: the element at a random angle somewhere in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let piece = piece(rng, body_radius);
    place_in_arena(piece, ARENA, 1.2, body_radius, rng)
}
