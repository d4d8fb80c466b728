//! `poles`: a corridor 3–6 m wide between two walls that span the arena, filled with small
//! round poles; the start is at one end, the target at the other. The poles come from a
//! cellular automaton on 0.15 m cells (random fill 40–47 %, 2–4 smoothing steps of the
//! 4-5 rule); each connected blob becomes poles of radius 0.07–0.3 m (from its area): one at its
//! centroid, then one on each of its cells that keeps 0.5 m from every pole so far (a small
//! blob gives one pole, a large one a cluster); 8–150 poles. The layout must be
//! reachable for a disc twice the body's size, so there is always a way with gaps of at least
//! two body diameters. Tests dense, noisy sonar returns and narrow gaps.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::{Piece, uniform};
use super::{Layout, interior};

const ARENA: DVec2 = DVec2::new(18.0, 8.0);

/// Cell size of the automaton (m).
const CELL: f64 = 0.15;

/// Fewest and most poles of a layout (the reference is a visibility graph: keep it small).
const MIN_POLES: usize = 8;
const MAX_POLES: usize = 150;

/// Smallest gap between two poles (m).
const MIN_GAP: f64 = 0.5;

/// An occupancy grid, row-major.
struct Grid {
    columns: usize,
    rows: usize,
    cells: Vec<bool>,
}

impl Grid {
    fn random(columns: usize, rows: usize, fill: f64, rng: &mut Pcg64Mcg) -> Grid {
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

    /// The 8-connected blobs, each as its cells (column, row) in flood order, in scan order.
    fn blobs(&self) -> Vec<Vec<DVec2>> {
        let mut seen = vec![false; self.cells.len()];
        let mut blobs = Vec::new();
        for start in 0..self.cells.len() {
            if !self.cells[start] || seen[start] {
                continue;
            }
            seen[start] = true;
            let mut stack = vec![start];
            let mut cells = Vec::new();
            while let Some(index) = stack.pop() {
                let (column, row) = (index % self.columns, index / self.columns);
                cells.push(DVec2::new(column as f64, row as f64));
                for dr in -1..=1isize {
                    for dc in -1..=1isize {
                        let (c, r) = (column as isize + dc, row as isize + dr);
                        if self.get(c, r) {
                            let next = r as usize * self.columns + c as usize;
                            if !seen[next] {
                                seen[next] = true;
                                stack.push(next);
                            }
                        }
                    }
                }
            }
            blobs.push(cells);
        }
        blobs
    }
}

/// One attempt, drawn directly in the arena.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<Layout> {
    let (lo, hi) = interior(ARENA);
    let width = uniform(rng, 3.0, 6.0);
    let t = uniform(rng, 0.1, 0.3);
    let room = (hi.y - lo.y - width) / 2.0 - t - 0.2;
    let middle = ARENA.y / 2.0 + uniform(rng, -room, room);
    let (low, high) = (
        middle - width / 2.0 - t / 2.0,
        middle + width / 2.0 + t / 2.0,
    );
    let mut piece = Piece::default();
    piece.wall(DVec2::new(0.0, low), DVec2::new(ARENA.x, low), t);
    piece.wall(DVec2::new(0.0, high), DVec2::new(ARENA.x, high), t);

    // The field: between 2.5 m from either end, 0.2 m off the walls.
    let field_lo = DVec2::new(2.5, middle - width / 2.0 + 0.2);
    let field_hi = DVec2::new(ARENA.x - 2.5, middle + width / 2.0 - 0.2);
    let size = field_hi - field_lo;
    let (columns, rows) = ((size.x / CELL) as usize, (size.y / CELL) as usize);
    let mut grid = Grid::random(columns, rows, uniform(rng, 0.40, 0.47), rng);
    for _ in 0..rng.random_range(2..=4u32) {
        grid = grid.smooth();
    }
    let mut poles: Vec<(DVec2, f64)> = Vec::new();
    for cells in grid.blobs() {
        let area = cells.len() as f64 * CELL * CELL;
        let radius = (0.6 * (area / std::f64::consts::PI).sqrt()).clamp(0.07, 0.3);
        let centroid = cells.iter().copied().sum::<DVec2>() / cells.len() as f64;
        // The centroid first, then every cell of the blob, each kept when it is apart from
        // the poles kept so far: a small blob becomes one pole, a large one a cluster.
        for cell in std::iter::once(centroid).chain(cells) {
            let center = field_lo + (cell + DVec2::splat(0.5)) * CELL;
            let apart = poles
                .iter()
                .all(|(c, r)| c.distance(center) - r - radius >= MIN_GAP);
            if apart {
                poles.push((center, radius));
            }
        }
    }
    if !(MIN_POLES..=MAX_POLES).contains(&poles.len()) {
        return None;
    }
    for (center, radius) in poles {
        piece.circle(center, radius);
    }
    let lane = width / 2.0 - body_radius - 0.4;
    let near = DVec2::new(uniform(rng, 0.8, 1.5), middle + uniform(rng, -lane, lane));
    let far = DVec2::new(
        ARENA.x - uniform(rng, 0.8, 1.5),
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
