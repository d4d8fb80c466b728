//! `floorplan`: a building as a scan would map it, drawn as an occupancy grid of 0.05 m cells
//! (12–20 m a side) and turned into a scenario by [`OccupancyMap`]'s own methods, the code path
//! of `fuzzynav import-map`. A corridor 1.2–2 m wide crosses the building; the strips on
//! either side are cut into one or two rows of rooms 3–6 m wide; every room has a door
//! (0.8–1.2 m) to the corridor or to the room next to it on the corridor's side, and some
//! neighbouring rooms share another. Walls are 3–4 cells thick with ragged faces (runs of
//! 3–8 cells grown by up to two cells or worn by one, as a laser scan leaves them); 1–4 square
//! pillars stand 0.5–0.8 m from a wall, and 20–60 specks of one to three cells lie in the free
//! space. The start and the target are in different rooms at least 5 m apart.

use glam::DVec2;
use rand::Rng;
use rand_pcg::Pcg64Mcg;

use super::geometry::uniform;
use fuzzynav_scenario::map::OccupancyMap;

/// Cell size of the map (m).
pub(super) const RESOLUTION: f64 = 0.05;

/// A room's free interior (m).
#[derive(Debug, Clone, Copy)]
struct Room {
    lo: DVec2,
    hi: DVec2,
}

impl Room {
    fn center(&self) -> DVec2 {
        (self.lo + self.hi) / 2.0
    }
}

/// What a draw produced: the map, and the start and target in world metres.
pub(super) struct FloorPlan {
    pub map: OccupancyMap,
    pub start: DVec2,
    pub target: DVec2,
}

/// The grid being drawn, with cell helpers in metres.
struct Canvas {
    width: usize,
    height: usize,
    cells: Vec<bool>,
}

impl Canvas {
    fn cell(value: f64) -> isize {
        (value / RESOLUTION).round() as isize
    }

    fn set(&mut self, column: isize, row: isize, occupied: bool) {
        if column >= 0 && row >= 0 && (column as usize) < self.width && (row as usize) < self.height
        {
            self.cells[row as usize * self.width + column as usize] = occupied;
        }
    }

    fn get(&self, column: isize, row: isize) -> bool {
        column >= 0
            && row >= 0
            && (column as usize) < self.width
            && (row as usize) < self.height
            && self.cells[row as usize * self.width + column as usize]
    }

    /// Fills (or clears) the cells of columns `c0..c1`, rows `r0..r1`.
    fn fill(&mut self, (c0, c1): (isize, isize), (r0, r1): (isize, isize), occupied: bool) {
        for row in r0..r1 {
            for column in c0..c1 {
                self.set(column, row, occupied);
            }
        }
    }

    /// A wall along x (`horizontal`) or y, centred on `at` (m) across and spanning `from..to`
    /// (m) along, `thickness` cells thick; each face is cut into runs of 3–8 cells, each grown
    /// by up to two cells or worn by one (the wall never gets thinner than one cell).
    fn ragged_wall(
        &mut self,
        horizontal: bool,
        at: f64,
        (from, to): (f64, f64),
        thickness: isize,
        rng: &mut Pcg64Mcg,
    ) {
        let low = Canvas::cell(at) - thickness / 2;
        let high = low + thickness;
        let (start, end) = (Canvas::cell(from), Canvas::cell(to));
        let mut along = start;
        while along < end {
            let run = (rng.random_range(3..=8i64) as isize).min(end - along);
            let offset = |rng: &mut Pcg64Mcg| match rng.random_range(0..10u32) {
                0..=4 => 0,
                5 => -1,
                6..=7 => 1,
                _ => 2,
            };
            let (grow_low, grow_high) = (offset(rng), offset(rng));
            let (a, b) = (low - grow_low, high + grow_high);
            let span = (along, along + run);
            if horizontal {
                self.fill(span, (a, b), true);
            } else {
                self.fill((a, b), span, true);
            }
            along += run;
        }
    }

    /// Clears a door of `width` (m) centred at `center` along a wall at `at`, wide enough
    /// across to cut through the wall and its noise.
    fn door(&mut self, horizontal: bool, at: f64, center: f64, width: f64) {
        let across = (Canvas::cell(at) - 6, Canvas::cell(at) + 7);
        let along = (
            Canvas::cell(center - width / 2.0),
            Canvas::cell(center + width / 2.0),
        );
        if horizontal {
            self.fill(along, across, false);
        } else {
            self.fill(across, along, false);
        }
    }
}

/// Cuts `lo..hi` (m) into pieces 3–6 m long; the cut positions, `lo` and `hi` included.
fn cuts(lo: f64, hi: f64, rng: &mut Pcg64Mcg) -> Vec<f64> {
    let mut at = vec![lo];
    let mut here = lo;
    while hi - here > 6.0 {
        here += uniform(rng, 3.0, (hi - here - 3.0).min(6.0));
        at.push(here);
    }
    at.push(hi);
    at
}

/// One attempt; `None` when the rooms leave no start and target far enough apart.
pub(super) fn draw(rng: &mut Pcg64Mcg, body_radius: f64) -> Option<FloorPlan> {
    let size = DVec2::new(uniform(rng, 12.0, 20.0), uniform(rng, 12.0, 20.0));
    let (width, height) = (
        (size.x / RESOLUTION).round() as usize,
        (size.y / RESOLUTION).round() as usize,
    );
    let size = DVec2::new(width as f64, height as f64) * RESOLUTION;
    let mut canvas = Canvas {
        width,
        height,
        cells: vec![false; width * height],
    };
    let thickness = rng.random_range(3..=4i64) as isize;
    let half = thickness as f64 * RESOLUTION / 2.0;
    // The building's outer walls, their inner faces ragged.
    let edge = half + RESOLUTION;
    canvas.ragged_wall(true, edge, (0.0, size.x), thickness, rng);
    canvas.ragged_wall(true, size.y - edge, (0.0, size.x), thickness, rng);
    canvas.ragged_wall(false, edge, (0.0, size.y), thickness, rng);
    canvas.ragged_wall(false, size.x - edge, (0.0, size.y), thickness, rng);

    // The corridor and the strips beside it.
    let corridor = uniform(rng, 1.2, 2.0);
    let middle = size.y / 2.0 + uniform(rng, -1.0, 1.0);
    let (c_lo, c_hi) = (
        middle - corridor / 2.0 - half,
        middle + corridor / 2.0 + half,
    );
    canvas.ragged_wall(true, c_lo, (edge, size.x - edge), thickness, rng);
    canvas.ragged_wall(true, c_hi, (edge, size.x - edge), thickness, rng);
    let mut doors: Vec<(bool, f64, f64, f64)> = Vec::new();
    let mut rooms: Vec<Room> = Vec::new();
    // Each strip: (the corridor-side wall, the outer wall), as y positions of wall centres.
    for (inner, outer) in [(c_lo, edge), (c_hi, size.y - edge)] {
        let depth = (inner - outer).abs();
        let rows: Vec<f64> = if depth > 6.5 {
            let split = outer + (inner - outer) * uniform(rng, 0.4, 0.6);
            vec![inner, split, outer]
        } else {
            vec![inner, outer]
        };
        for (k, pair) in rows.windows(2).enumerate() {
            let (near, far) = (pair[0], pair[1]);
            if k > 0 {
                canvas.ragged_wall(true, near, (edge, size.x - edge), thickness, rng);
            }
            let xs = cuts(edge, size.x - edge, rng);
            for x in &xs[1..xs.len() - 1] {
                canvas.ragged_wall(false, *x, (near.min(far), near.max(far)), thickness, rng);
            }
            let (y_lo, y_hi) = (near.min(far) + half, near.max(far) - half);
            for (j, span) in xs.windows(2).enumerate() {
                let room = Room {
                    lo: DVec2::new(span[0] + half, y_lo),
                    hi: DVec2::new(span[1] - half, y_hi),
                };
                // The door on the corridor's side (to the corridor or to the inner row).
                let door = uniform(rng, 0.8, 1.2);
                let inner_rooms: Vec<Room> = if k == 0 {
                    Vec::new()
                } else {
                    rooms
                        .iter()
                        .copied()
                        .filter(|r| (r.lo.y - near).abs() < 0.5 || (r.hi.y - near).abs() < 0.5)
                        .collect()
                };
                let (lo, hi) = if k == 0 {
                    (room.lo.x, room.hi.x)
                } else {
                    // The inner room with the longest shared wall.
                    inner_rooms
                        .iter()
                        .map(|r| (r.lo.x.max(room.lo.x), r.hi.x.min(room.hi.x)))
                        .max_by(|a, b| (a.1 - a.0).total_cmp(&(b.1 - b.0)))?
                };
                let (lo, hi) = (lo + 0.2 + door / 2.0, hi - 0.2 - door / 2.0);
                if hi <= lo {
                    return None;
                }
                doors.push((true, near, uniform(rng, lo, hi), door));
                // Sometimes a door to the previous room of the row.
                if j > 0 && rng.random_bool(0.3) {
                    let door = uniform(rng, 0.8, 1.2);
                    let (lo, hi) = (y_lo + 0.2 + door / 2.0, y_hi - 0.2 - door / 2.0);
                    doors.push((false, span[0], uniform(rng, lo, hi), door));
                }
                rooms.push(room);
            }
        }
    }
    for &(horizontal, at, center, width) in &doors {
        canvas.door(horizontal, at, center, width);
    }

    // Pillars: squares of 0.3–0.4 m, 0.5–0.8 m from a room's wall.
    for _ in 0..rng.random_range(1..=4u32) {
        let room = rooms[rng.random_range(0..rooms.len())];
        let side = uniform(rng, 0.3, 0.4);
        let gap = uniform(rng, 0.5, 0.8);
        let extent = room.hi - room.lo;
        if extent.min_element() < 2.0 * (gap + side) + 0.8 {
            continue;
        }
        let along = |rng: &mut Pcg64Mcg, lo: f64, hi: f64| uniform(rng, lo + 0.6, hi - 0.6 - side);
        let corner = match rng.random_range(0..4u32) {
            0 => DVec2::new(along(rng, room.lo.x, room.hi.x), room.lo.y + gap),
            1 => DVec2::new(along(rng, room.lo.x, room.hi.x), room.hi.y - gap - side),
            2 => DVec2::new(room.lo.x + gap, along(rng, room.lo.y, room.hi.y)),
            _ => DVec2::new(room.hi.x - gap - side, along(rng, room.lo.y, room.hi.y)),
        };
        canvas.fill(
            (Canvas::cell(corner.x), Canvas::cell(corner.x + side)),
            (Canvas::cell(corner.y), Canvas::cell(corner.y + side)),
            true,
        );
    }

    // Start and target in two rooms at least 5 m apart, 0.8 m inside their walls.
    let inside = |rng: &mut Pcg64Mcg, room: Room| {
        let (lo, hi) = (room.lo + 0.8, room.hi - 0.8);
        DVec2::new(uniform(rng, lo.x, hi.x), uniform(rng, lo.y, hi.y))
    };
    let mut pair = None;
    for _ in 0..20 {
        let a = rooms[rng.random_range(0..rooms.len())];
        let b = rooms[rng.random_range(0..rooms.len())];
        if a.center().distance(b.center()) >= 5.0 {
            pair = Some((inside(rng, a), inside(rng, b)));
            break;
        }
    }
    let (start, target) = pair?;

    // Specks of one to three cells, kept off the start and the target.
    let keep = body_radius + 0.5;
    for _ in 0..rng.random_range(20..=60u32) {
        let p = DVec2::new(
            uniform(rng, edge + 0.3, size.x - edge - 0.3),
            uniform(rng, edge + 0.3, size.y - edge - 0.3),
        );
        if p.distance(start) < keep || p.distance(target) < keep {
            continue;
        }
        let (c, r) = (Canvas::cell(p.x), Canvas::cell(p.y));
        if canvas.get(c, r) {
            continue;
        }
        let cells: &[(isize, isize)] = match rng.random_range(0..5u32) {
            0 | 1 => &[(0, 0)],
            2 => &[(0, 0), (1, 0)],
            3 => &[(0, 0), (0, 1)],
            _ => &[(0, 0), (1, 0), (0, 1)],
        };
        for (dc, dr) in cells {
            canvas.set(c + dc, r + dr, true);
        }
    }
    let map = OccupancyMap {
        width,
        height,
        resolution_m: RESOLUTION,
        origin: DVec2::ZERO,
        occupied: canvas.cells,
    };
    Some(FloorPlan { map, start, target })
}
