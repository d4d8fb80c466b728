//! `poles`: a dense pole field in a corridor between two walls, at one of six difficulty
//! levels. The field comes from a cellular automaton on 0.15 m cells: a random fill, then k
//! smoothing passes of the 4-5 rule; every occupied cell becomes one pole of diameter 0.15 m at
//! the cell's centre, so neighbouring cells give touching poles and blobs become scalloped
//! walls. The start is 1–1.5 m before the field, the target 1–1.5 m after it (the shortest
//! path is 9–12 m, 18–24 s at full speed). The level sets the corridor width, the fill and
//! the passes together ([`LEVELS`]); it is a function of the layout seed
//! ([`level_of_seed`]), so any six consecutive seeds hold every level once. Tests dense,
//! noisy sonar returns, gaps barely wider than the body and walls made of many small arcs.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, mm, uniform};
use super::{Layout, interior};

/// The arena (m): the corridor's walls span its length.
const ARENA: DVec2 = DVec2::new(12.0, 8.0);

/// Cell size of the automaton and diameter of a pole (m).
pub(super) const CELL: f64 = 0.15;

/// The field spans x = 2.5 … 9.5 m.
const FIELD_X: (f64, f64) = (2.5, 9.5);

/// The field keeps this far (m) from the corridor walls.
const FIELD_INSET: f64 = 0.2;

/// How many difficulty levels the family has.
pub(super) const LEVEL_COUNT: u8 = 6;

/// One difficulty level: what the automaton is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Level {
    /// Clear width of the corridor (m).
    pub corridor: f64,
    /// Probability that a cell starts occupied.
    pub fill: f64,
    /// Smoothing passes of the 4-5 rule.
    pub passes: u32,
}

/// The levels, easiest first, found by drawing (30 draws each, the reachable share in
/// brackets, with the level's margin): 1 a forest of single poles (raw fill 3 %, no smoothing,
/// 52 poles, 100 %); 2–6 blobs from 2–4 passes at a rising fill in a narrowing corridor (125,
/// 176, 243, 253 and 359 poles; 100, 70, 53, 30 and 40 %). Every cell is a pole, so a raw
/// fill above ≈ 5 % without smoothing already closes the field for the body disc: density
/// comes from smoothing, which gathers the cells into blobs and opens channels between them.
/// Level 6 is the densest that leaves a way in a useful share of draws, for a margin of
/// [`super::DENSE_POLES_MARGIN`].
pub(super) const LEVELS: [Level; LEVEL_COUNT as usize] = [
    Level {
        corridor: 6.0,
        fill: 0.03,
        passes: 0,
    },
    Level {
        corridor: 5.7,
        fill: 0.34,
        passes: 2,
    },
    Level {
        corridor: 5.4,
        fill: 0.37,
        passes: 2,
    },
    Level {
        corridor: 5.1,
        fill: 0.42,
        passes: 3,
    },
    Level {
        corridor: 4.8,
        fill: 0.44,
        passes: 3,
    },
    Level {
        corridor: 4.5,
        fill: 0.47,
        passes: 4,
    },
];

/// The level (1 ..= 6) of the layout drawn for `seed`: consecutive seeds cycle through them.
pub(super) fn level_of_seed(seed: u64) -> u8 {
    (seed % u64::from(LEVEL_COUNT)) as u8 + 1
}

/// An occupancy grid, row-major.
pub(super) struct Grid {
    columns: usize,
    rows: usize,
    cells: Vec<bool>,
}

impl Grid {
    fn random(columns: usize, rows: usize, fill: f64, rng: &mut Pcg64Mcg) -> Grid {
        let fill = fill.clamp(0.0, 1.0);
        let cells = (0..columns * rows).map(|_| rng.random_bool(fill)).collect();
        Grid {
            columns,
            rows,
            cells,
        }
    }

    fn get(&self, column: isize, row: isize) -> bool {
        column >= 0
            && row >= 0
            && (column as usize) < self.columns
            && (row as usize) < self.rows
            && self.cells[row as usize * self.columns + column as usize]
    }

    fn neighbours(&self, column: usize, row: usize) -> usize {
        let (c, r) = (column as isize, row as isize);
        (-1..=1)
            .flat_map(|dr| (-1..=1).map(move |dc| (dc, dr)))
            .filter(|&(dc, dr)| (dc, dr) != (0, 0) && self.get(c + dc, r + dr))
            .count()
    }

    /// One step of the 4-5 rule: five or more occupied neighbours fill a cell, three or fewer
    /// empty it, four keep it. Cells outside count as empty, so blobs shrink off the edges.
    fn smooth(&self) -> Grid {
        let mut cells = Vec::with_capacity(self.cells.len());
        for row in 0..self.rows {
            for column in 0..self.columns {
                cells.push(match self.neighbours(column, row) {
                    n if n >= 5 => true,
                    n if n <= 3 => false,
                    _ => self.cells[row * self.columns + column],
                });
            }
        }
        Grid {
            columns: self.columns,
            rows: self.rows,
            cells,
        }
    }

    /// The occupied cells as (column, row), in scan order.
    fn occupied(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.cells
            .iter()
            .enumerate()
            .filter(|(_, occupied)| **occupied)
            .map(|(i, _)| (i % self.columns, i / self.columns))
    }
}

/// One attempt at `level` (1 ..= 6), drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64, level: u8) -> Option<Layout> {
    let index = usize::from(level.clamp(1, LEVEL_COUNT) - 1);
    draw_with(rng, body_radius, LEVELS[index])
}

/// One attempt with the automaton's parameters given.
pub(super) fn draw_with(rng: &mut Pcg64Mcg, body_radius: f64, level: Level) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let width = level.corridor;
    let t = uniform(rng, 0.1, 0.3);
    let room = ((hi.y - lo.y - width) / 2.0 - t - 0.2).max(0.0);
    let middle = ARENA.y / 2.0 + uniform(rng, -room, room);
    let (low, high) = (
        middle - width / 2.0 - t / 2.0,
        middle + width / 2.0 + t / 2.0,
    );
    let mut piece = Piece::default();
    piece.wall(DVec2::new(0.0, low), DVec2::new(ARENA.x, low), t);
    piece.wall(DVec2::new(0.0, high), DVec2::new(ARENA.x, high), t);

    // The field's lower-left corner on the millimetre grid, so every pole centre is too.
    let field_lo = DVec2::new(FIELD_X.0, mm(middle - width / 2.0 + FIELD_INSET));
    let size = DVec2::new(FIELD_X.1 - FIELD_X.0, width - 2.0 * FIELD_INSET);
    let (columns, rows) = ((size.x / CELL) as usize, (size.y / CELL) as usize);
    let mut grid = Grid::random(columns, rows, level.fill, rng);
    for _ in 0..level.passes {
        grid = grid.smooth();
    }
    let mut poles = 0;
    for (column, row) in grid.occupied() {
        let center = field_lo + (DVec2::new(column as f64, row as f64) + 0.5) * CELL;
        piece.circle(center, CELL / 2.0);
        poles += 1;
    }
    if poles == 0 {
        return None;
    }
    let lane = width / 2.0 - body_radius - 0.4;
    let near = DVec2::new(
        FIELD_X.0 - uniform(rng, 1.0, 1.5),
        middle + uniform(rng, -lane, lane),
    );
    let far = DVec2::new(
        FIELD_X.1 + uniform(rng, 1.0, 1.5),
        middle + uniform(rng, -lane, lane),
    );
    (piece.start, piece.target) = if rng.random_bool(0.5) {
        (near, far)
    } else {
        (far, near)
    };
    Some(Layout {
        arena: ARENA,
        piece,
        extra: Vec::new(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_cycle_with_the_seed() {
        let levels: Vec<u8> = (1000..1012).map(level_of_seed).collect();
        assert_eq!(levels[..6], levels[6..]);
        let mut sorted = levels[..6].to_vec();
        sorted.sort_unstable();
        assert_eq!(sorted, vec![1, 2, 3, 4, 5, 6]);
    }
}
