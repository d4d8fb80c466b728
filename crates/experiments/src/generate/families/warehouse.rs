//! `warehouse`: a 20 × 14 m hall of racking. Shelves 0.6–1.2 m deep run along the hall in rows
//! with aisles 1.0–2.0 m wide between them, cut into two or three blocks by cross aisles
//! 1.5–2.0 m wide; open ground 2.5–3.5 m deep stays at both ends and 1.2–2.0 m along the side
//! walls. Pillars (0.3–0.5 m squares or discs) stand on a 4.5–6.5 m grid wherever they leave
//! 0.8 m to everything else, and 2–6 pallets (1.0 × 1.2 m) stand in the open areas. The start
//! is at one end of one aisle, the target at the other end of another. Tests long corridors
//! of flat walls, aisle changes and turns at aisle ends.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, interior};
use fuzzynav_sim::ObstacleShape;

const ARENA: DVec2 = DVec2::new(20.0, 14.0);

/// Clearance (m) every pillar and pallet keeps from everything else.
const CLEAR: f64 = 0.8;

/// An axis-aligned box (m) that something occupies.
#[derive(Debug, Clone, Copy)]
struct Box2 {
    lo: DVec2,
    hi: DVec2,
}

impl Box2 {
    /// The gap between two boxes (0 when they overlap).
    fn gap(&self, other: &Box2) -> f64 {
        let d = (other.lo - self.hi)
            .max(self.lo - other.hi)
            .max(DVec2::ZERO);
        d.length()
    }
}

/// One attempt, drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, _body_radius: f64) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let mut piece = Piece::default();
    let mut taken: Vec<Box2> = Vec::new();
    let rectangle = |piece: &mut Piece, taken: &mut Vec<Box2>, b: Box2| {
        piece.shapes.push(ObstacleShape::Rectangle {
            center: (b.lo + b.hi) / 2.0,
            half_extents: (b.hi - b.lo) / 2.0,
            angle: 0.0,
        });
        taken.push(b);
    };

    // The racking's extent along x, split by cross aisles into blocks.
    let (x0, x1) = (lo.x + uniform(rng, 2.5, 3.5), hi.x - uniform(rng, 2.5, 3.5));
    let blocks = rng.random_range(2..=3usize);
    let mut spans = Vec::new();
    let cross: Vec<f64> = (0..blocks - 1).map(|_| uniform(rng, 1.5, 2.0)).collect();
    let shelf_length = (x1 - x0 - cross.iter().sum::<f64>()) / blocks as f64;
    let mut x = x0;
    for k in 0..blocks {
        let length = shelf_length * uniform(rng, 0.9, 1.1);
        let end = if k + 1 == blocks { x1 } else { x + length };
        spans.push((x, end));
        x = end + cross.get(k).copied().unwrap_or(0.0);
    }
    // Rows of shelves up the hall; the aisles between them.
    let mut y = lo.y + uniform(rng, 1.2, 2.0);
    let top = hi.y - 1.2;
    let mut aisles = Vec::new();
    loop {
        let depth = uniform(rng, 0.6, 1.2);
        if y + depth > top {
            break;
        }
        for &(a, b) in &spans {
            rectangle(
                &mut piece,
                &mut taken,
                Box2 {
                    lo: DVec2::new(a, y),
                    hi: DVec2::new(b, y + depth),
                },
            );
        }
        y += depth;
        let aisle = uniform(rng, 1.0, 2.0);
        if y + aisle + 0.6 > top {
            break;
        }
        aisles.push(y + aisle / 2.0);
        y += aisle;
    }
    if aisles.len() < 2 {
        return None;
    }

    // Pillars on a grid, where they leave room.
    let pitch = DVec2::new(uniform(rng, 4.5, 6.5), uniform(rng, 4.5, 6.5));
    let phase = DVec2::new(uniform(rng, 0.0, pitch.x), uniform(rng, 0.0, pitch.y));
    let side = uniform(rng, 0.3, 0.5);
    let round = rng.random_bool(0.5);
    let mut p = DVec2::new(lo.x + phase.x, 0.0);
    while p.x < hi.x {
        p.y = lo.y + phase.y;
        while p.y < hi.y {
            let b = Box2 {
                lo: p - side / 2.0,
                hi: p + side / 2.0,
            };
            let inside = b.lo.cmpge(lo + CLEAR).all() && b.hi.cmple(hi - CLEAR).all();
            if inside && taken.iter().all(|t| t.gap(&b) >= CLEAR) {
                if round {
                    piece.circle(p, side / 2.0);
                    taken.push(b);
                } else {
                    rectangle(&mut piece, &mut taken, b);
                }
            }
            p.y += pitch.y;
        }
        p.x += pitch.x;
    }

    // The start at one end of one aisle, the target at the other end of another.
    let first = rng.random_range(0..aisles.len());
    let mut second = rng.random_range(0..aisles.len() - 1);
    if second >= first {
        second += 1;
    }
    let (near, far) = (
        DVec2::new(x0 + uniform(rng, 0.5, 1.5), aisles[first]),
        DVec2::new(x1 - uniform(rng, 0.5, 1.5), aisles[second]),
    );
    (piece.start, piece.target) = if rng.random_bool(0.5) {
        (near, far)
    } else {
        (far, near)
    };
    // Pallets in the open ground, clear of everything and of the start and target.
    let ends = [piece.start, piece.target].map(|e| Box2 {
        lo: e - 0.3,
        hi: e + 0.3,
    });
    for _ in 0..rng.random_range(2..=6u32) {
        for _ in 0..30 {
            let size = if rng.random_bool(0.5) {
                DVec2::new(1.0, 1.2)
            } else {
                DVec2::new(1.2, 1.0)
            };
            let c = DVec2::new(uniform(rng, lo.x, hi.x), uniform(rng, lo.y, hi.y));
            let b = Box2 {
                lo: c - size / 2.0,
                hi: c + size / 2.0,
            };
            let inside = b.lo.cmpge(lo + CLEAR).all() && b.hi.cmple(hi - CLEAR).all();
            if inside && taken.iter().chain(&ends).all(|t| t.gap(&b) >= CLEAR) {
                rectangle(&mut piece, &mut taken, b);
                break;
            }
        }
    }
    Some(Layout {
        arena: ARENA,
        piece,
        extra: Vec::new(),
    })
}
