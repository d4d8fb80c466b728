//! Occupied cells of a map traced into outlines: the few simple shapes an editor can select and
//! the sonar can read quickly, instead of one rectangle per run of cells.
//!
//! The steps, all on the cell grid:
//! 1. A closing by [`CLOSING_M`] (at least one cell) fills the narrow gaps between occupied
//!    cells and the notches of ragged faces (nothing a robot fits through), and a diagonal pair of occupied cells gets one of its free corners
//!    filled, so that every region's boundary is a set of simple loops that never touch.
//! 2. Each 4-connected region is traced along its cell edges: one loop around it, one loop
//!    around each hole.
//! 3. A region that fits in a [`SPECK_M`] square becomes a circle around its cells (or is left
//!    out when asked).
//! 4. Any other region with a hole is cut straight across its longer side through the hole
//!    nearest its middle, and the parts are traced again until none has a hole: a hole becomes
//!    a notch of the parts around it and stays free.
//! 5. An outer loop is simplified by a one-sided Douglas–Peucker: its chords run outside the
//!    cells, never through them, by at most [`TOLERANCE_CELLS`];
//!    one still above [`MAX_VERTICES`] corners, or one of more than [`SPARSE_MIN_VERTICES`]
//!    corners longer than [`SPARSE_SPAN_M`] that fills less than [`MIN_FILL`] of its bounding
//!    box (a ragged L or U of walls), is cut in two across its longer side. Four corners at right angles come out as a rectangle.

use std::collections::VecDeque;

use glam::{DVec2, IVec2};

use fuzzynav_sim::geometry::{doubled_signed_area, point_segment_distance, polygon_fault};

/// The reach of the closing (m, rounded down to whole cells, at least one): gaps up to twice
/// this wide are filled, and no cell farther than this (in cells along both axes) from an
/// occupied one is.
pub(crate) const CLOSING_M: f64 = 0.06;
/// A region whose cells fit in a square this wide (m) is a speck: a circle, or nothing.
pub(crate) const SPECK_M: f64 = 0.15;
/// How far (in cells) a simplified outline may depart from the cell edges it replaces.
pub(crate) const TOLERANCE_CELLS: f64 = 1.0;
/// The most corners of one traced polygon: every sonar cone that meets its box reads every
/// edge, so long ragged outlines are cut into pieces of at most this many.
pub(crate) const MAX_VERTICES: usize = 48;

/// A piece longer than this (m) whose outline fills less than [`MIN_FILL`] of its bounding
/// box is cut in two across its longer side.
pub(crate) const SPARSE_SPAN_M: f64 = 2.0;
/// See [`SPARSE_SPAN_M`].
pub(crate) const MIN_FILL: f64 = 0.3;
/// A sprawling piece of at most this many corners is not cut (see [`SPARSE_SPAN_M`]).
pub(crate) const SPARSE_MIN_VERTICES: usize = 16;

/// One traced shape, in world metres.
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// An axis-aligned block of cells.
    Rectangle { min: DVec2, max: DVec2 },
    /// A speck: the circle through the corners of its cells' bounding box.
    Circle { center: DVec2, radius: f64 },
    /// A simple polygon, counter-clockwise.
    Polygon { vertices: Vec<DVec2> },
}

/// How the cells are read and what is kept.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceOptions {
    /// Metres per cell.
    pub resolution_m: f64,
    /// World position of the lower-left corner of cell (0, 0).
    pub origin: DVec2,
    /// Leave specks out instead of keeping them as circles.
    pub drop_specks: bool,
}

/// A block of cells, row 0 at the bottom; `origin` is where its cell (0, 0) sits in the map.
#[derive(Debug, Clone)]
struct Grid {
    width: usize,
    height: usize,
    origin: IVec2,
    cells: Vec<bool>,
}

impl Grid {
    fn at(&self, column: isize, row: isize) -> bool {
        column >= 0
            && row >= 0
            && (column as usize) < self.width
            && (row as usize) < self.height
            && self.cells[row as usize * self.width + column as usize]
    }
}

/// Traces the occupied cells (`width × height`, row-major from the bottom row) into outlines
/// that cover every occupied cell to within [`TOLERANCE_CELLS`] (specks dropped on request).
pub fn trace(
    width: usize,
    height: usize,
    occupied: &[bool],
    options: TraceOptions,
) -> Vec<Outline> {
    if width == 0 || height == 0 || occupied.len() != width * height {
        return Vec::new();
    }
    let mut grid = Grid {
        width,
        height,
        origin: IVec2::ZERO,
        cells: close(
            width,
            height,
            occupied,
            ((CLOSING_M / options.resolution_m + 1e-9).floor() as isize).max(1),
        ),
    };
    split_saddles(&mut grid);
    let to_world = |p: IVec2| {
        let world = options.origin + p.as_dvec2() * options.resolution_m;
        DVec2::new(micro(world.x), micro(world.y))
    };
    let speck_cells = (SPECK_M / options.resolution_m).floor() as usize;
    let mut out = Vec::new();
    for region in regions(&grid) {
        if region.width <= speck_cells && region.height <= speck_cells {
            if !options.drop_specks {
                let lo = to_world(region.origin);
                let hi =
                    to_world(region.origin + IVec2::new(region.width as i32, region.height as i32));
                out.push(Outline::Circle {
                    center: (lo + hi) / 2.0,
                    radius: micro(lo.distance(hi) / 2.0),
                });
            }
            continue;
        }
        pieces(region, &to_world, &mut out);
    }
    out
}

/// Rounds to micrometres, as the scenario file writes coordinates.
fn micro(value: f64) -> f64 {
    (value * 1e6).round() / 1e6
}

/// Morphological closing with a square of side `2 reach + 1` cells: a free cell becomes
/// occupied when every cell of its square has an occupied cell in its own square. Every cell
/// it adds has an occupied cell within `reach` cells along both axes, so no free cell farther
/// than that from an obstacle changes.
fn close(width: usize, height: usize, occupied: &[bool], reach: isize) -> Vec<bool> {
    // Separable: a pass along rows, then along columns (OR to dilate, AND to erode); cells
    // beyond the map count as free, so nothing is added along the map's edge.
    let pass = |cells: &[bool], along_rows: bool, any: bool| -> Vec<bool> {
        let mut out = vec![false; cells.len()];
        for row in 0..height {
            for column in 0..width {
                let mut value = !any;
                for d in -reach..=reach {
                    let (c, r) = if along_rows {
                        (column as isize + d, row as isize)
                    } else {
                        (column as isize, row as isize + d)
                    };
                    if c < 0 || r < 0 || c as usize >= width || r as usize >= height {
                        value = value && any;
                        continue;
                    }
                    let v = cells[r as usize * width + c as usize];
                    value = if any { value || v } else { value && v };
                }
                out[row * width + column] = value;
            }
        }
        out
    };
    let dilated = pass(&pass(occupied, true, true), false, true);
    let closed = pass(&pass(&dilated, true, false), false, false);
    closed.iter().zip(occupied).map(|(&c, &o)| c || o).collect()
}

/// Fills one free corner of every 2 × 2 block whose occupied cells touch only diagonally,
/// until none is left: then a region's loops are simple and two loops never share a corner.
fn split_saddles(grid: &mut Grid) {
    let (w, h) = (grid.width, grid.height);
    if w < 2 || h < 2 {
        return;
    }
    loop {
        let mut changed = false;
        for row in 0..h - 1 {
            for column in 0..w - 1 {
                let i = row * w + column;
                let (a, b, c, d) = (
                    grid.cells[i],
                    grid.cells[i + 1],
                    grid.cells[i + w],
                    grid.cells[i + w + 1],
                );
                if a && d && !b && !c {
                    grid.cells[i + 1] = true;
                    changed = true;
                } else if b && c && !a && !d {
                    grid.cells[i] = true;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

/// The 4-connected regions of occupied cells, each as its own grid cut to its bounding box.
fn regions(grid: &Grid) -> Vec<Grid> {
    let (w, h) = (grid.width, grid.height);
    let mut label = vec![u32::MAX; w * h];
    let mut out = Vec::new();
    let mut members = Vec::new();
    for start in 0..w * h {
        if !grid.cells[start] || label[start] != u32::MAX {
            continue;
        }
        let id = out.len() as u32;
        label[start] = id;
        members.clear();
        let mut queue = VecDeque::from([start]);
        let (mut lo, mut hi) = ((w, h), (0, 0));
        while let Some(i) = queue.pop_front() {
            members.push(i);
            let (c, r) = (i % w, i / w);
            lo = (lo.0.min(c), lo.1.min(r));
            hi = (hi.0.max(c), hi.1.max(r));
            let mut visit = |n: usize| {
                if grid.cells[n] && label[n] == u32::MAX {
                    label[n] = id;
                    queue.push_back(n);
                }
            };
            if c > 0 {
                visit(i - 1);
            }
            if c + 1 < w {
                visit(i + 1);
            }
            if r > 0 {
                visit(i - w);
            }
            if r + 1 < h {
                visit(i + w);
            }
        }
        let (rw, rh) = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1);
        let mut cells = vec![false; rw * rh];
        for &i in &members {
            let (c, r) = (i % w - lo.0, i / w - lo.1);
            cells[r * rw + c] = true;
        }
        out.push(Grid {
            width: rw,
            height: rh,
            origin: grid.origin + IVec2::new(lo.0 as i32, lo.1 as i32),
            cells,
        });
    }
    out
}

/// The boundary loops of a grid's cells, along cell edges with the cells on the left (outer
/// loops counter-clockwise, holes clockwise), corners only, in the grid's own cell units.
fn loops(grid: &Grid) -> Vec<Vec<IVec2>> {
    let (w, h) = (grid.width, grid.height);
    let stride = w + 1;
    let vertex = |c: usize, r: usize| r * stride + c;
    // Without diagonal touches every corner has at most one boundary edge leaving it.
    let mut next = vec![u32::MAX; stride * (h + 1)];
    for r in 0..h {
        for c in 0..w {
            if !grid.cells[r * w + c] {
                continue;
            }
            let (ci, ri) = (c as isize, r as isize);
            if !grid.at(ci, ri - 1) {
                next[vertex(c, r)] = vertex(c + 1, r) as u32;
            }
            if !grid.at(ci + 1, ri) {
                next[vertex(c + 1, r)] = vertex(c + 1, r + 1) as u32;
            }
            if !grid.at(ci, ri + 1) {
                next[vertex(c + 1, r + 1)] = vertex(c, r + 1) as u32;
            }
            if !grid.at(ci - 1, ri) {
                next[vertex(c, r + 1)] = vertex(c, r) as u32;
            }
        }
    }
    let point = |v: usize| IVec2::new((v % stride) as i32, (v / stride) as i32);
    let mut out = Vec::new();
    for start in 0..next.len() {
        if next[start] == u32::MAX {
            continue;
        }
        let mut path = Vec::new();
        let mut at = start;
        while next[at] != u32::MAX {
            let to = next[at] as usize;
            next[at] = u32::MAX;
            path.push(point(at));
            at = to;
        }
        // Corners only: drop the points where the direction does not change.
        let n = path.len();
        let corners: Vec<IVec2> = (0..n)
            .filter(|&i| {
                let (prev, here, after) = (path[(i + n - 1) % n], path[i], path[(i + 1) % n]);
                (here - prev).perp_dot(after - here) != 0
            })
            .map(|i| path[i])
            .collect();
        if corners.len() >= 4 {
            out.push(corners);
        }
    }
    out
}

/// Twice the signed area of a loop of grid points.
fn doubled_area(points: &[IVec2]) -> i64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            i64::from(a.x) * i64::from(b.y) - i64::from(b.x) * i64::from(a.y)
        })
        .sum()
}

/// The cells of `grid` in columns (`vertical`) or rows `from..to`, as a grid of their own.
fn slice(grid: &Grid, vertical: bool, from: usize, to: usize) -> Grid {
    let (w, h) = (grid.width, grid.height);
    let (nw, nh) = if vertical {
        (to - from, h)
    } else {
        (w, to - from)
    };
    let mut cells = vec![false; nw * nh];
    for r in 0..nh {
        for c in 0..nw {
            let (sc, sr) = if vertical {
                (c + from, r)
            } else {
                (c, r + from)
            };
            cells[r * nw + c] = grid.cells[sr * w + sc];
        }
    }
    let shift = if vertical {
        IVec2::new(from as i32, 0)
    } else {
        IVec2::new(0, from as i32)
    };
    Grid {
        width: nw,
        height: nh,
        origin: grid.origin + shift,
        cells,
    }
}

/// Cuts a region at column or row `at` (strictly inside it) and traces both sides again.
fn cut(
    grid: Grid,
    vertical: bool,
    at: usize,
    to_world: &impl Fn(IVec2) -> DVec2,
    out: &mut Vec<Outline>,
) {
    let end = if vertical { grid.width } else { grid.height };
    for part in [
        slice(&grid, vertical, 0, at),
        slice(&grid, vertical, at, end),
    ] {
        for region in regions(&part) {
            pieces(region, to_world, out);
        }
    }
}

/// The outlines of one 4-connected region (see the module's steps 4 and 5).
fn pieces(region: Grid, to_world: &impl Fn(IVec2) -> DVec2, out: &mut Vec<Outline>) {
    let mut all = loops(&region);
    let outer_index = all
        .iter()
        .enumerate()
        .max_by_key(|(_, l)| doubled_area(l))
        .map(|(i, _)| i);
    let Some(outer_index) = outer_index else {
        return;
    };
    let outer = all.swap_remove(outer_index);
    // The remaining loops are holes (clockwise). Cut across the region's longer side through
    // the hole nearest its middle, so that the parts come out about even and a region with
    // many holes (a floor of rooms) is split in few rounds.
    let boxes: Vec<(IVec2, IVec2)> = all
        .iter()
        .map(|hole| {
            hole.iter()
                .fold((hole[0], hole[0]), |(lo, hi), &p| (lo.min(p), hi.max(p)))
        })
        .collect();
    let twice_middle = IVec2::new(region.width as i32, region.height as i32);
    let vertical = region.width >= region.height;
    let off_middle = |(lo, hi): &(IVec2, IVec2)| {
        let twice_centre = *lo + *hi;
        if vertical {
            (twice_centre.x - twice_middle.x).abs()
        } else {
            (twice_centre.y - twice_middle.y).abs()
        }
    };
    if let Some(&(lo, hi)) = boxes.iter().min_by_key(|b| off_middle(b)) {
        let at = if vertical {
            (lo.x + hi.x) / 2
        } else {
            (lo.y + hi.y) / 2
        } as usize;
        cut(region, vertical, at, to_world, out);
        return;
    }
    let world: Vec<DVec2> = outer.iter().map(|&p| to_world(p + region.origin)).collect();
    let long_side = region.width.max(region.height);
    let mut simplified = None;
    for tolerance in [TOLERANCE_CELLS, TOLERANCE_CELLS / 2.0, 0.0] {
        let kept = douglas_peucker(&outer, tolerance);
        if kept.len() > MAX_VERTICES && long_side >= 2 {
            break;
        }
        let vertices: Vec<DVec2> = kept.iter().map(|&i| world[i]).collect();
        if polygon_fault(&vertices).is_none() {
            simplified = Some(vertices);
            break;
        }
    }
    // A sprawling ragged piece (an L or a U of scanned walls) is cut too: its box is mostly
    // free floor, and every sonar cone that meets the box reads all of its edges. A clean one
    // of few corners stays whole: it costs the sonar little and the editor keeps it as one.
    let sparse = |vertices: &Vec<DVec2>| {
        if vertices.len() <= SPARSE_MIN_VERTICES {
            return false;
        }
        let (lo, hi) = vertices
            .iter()
            .fold((vertices[0], vertices[0]), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let size = hi - lo;
        let area = doubled_signed_area(vertices).abs() / 2.0;
        size.max_element() > SPARSE_SPAN_M && area < MIN_FILL * size.x * size.y
    };
    let Some(vertices) = simplified.filter(|v| long_side < 2 || !sparse(v)) else {
        let vertical = region.width >= region.height;
        let at = long_side / 2;
        cut(region, vertical, at, to_world, out);
        return;
    };
    if let [a, b, c, d] = vertices[..]
        && is_axis_aligned_box([a, b, c, d])
    {
        let (min, max) = (a.min(b).min(c).min(d), a.max(b).max(c).max(d));
        out.push(Outline::Rectangle { min, max });
    } else {
        out.push(Outline::Polygon { vertices });
    }
}

/// Whether four corners in order are an axis-aligned rectangle.
fn is_axis_aligned_box(p: [DVec2; 4]) -> bool {
    (0..4).all(|i| {
        let (a, b) = (p[i], p[(i + 1) % 4]);
        a.x == b.x || a.y == b.y
    })
}

/// The indices of the corners Douglas–Peucker keeps of a counter-clockwise loop, one-sided so
/// that the simplified polygon still holds every cell: the lowest-leftmost corner and the one
/// farthest from it always, then between each kept pair the corner farthest outside the chord
/// (to its right) if any, else the one farthest inside it while that is more than `tolerance`
/// away. A chord thus only ever runs outside the cells, by at most `tolerance`.
fn douglas_peucker(points: &[IVec2], tolerance: f64) -> Vec<usize> {
    let n = points.len();
    let p = |i: usize| points[i % n].as_dvec2();
    let first = (0..n)
        .min_by_key(|&i| (points[i].x, points[i].y))
        .unwrap_or(0);
    let far = (0..n)
        .max_by_key(|&i| (points[i] - points[first]).length_squared())
        .unwrap_or(0);
    let far = if far < first { far + n } else { far };
    let mut keep = vec![false; 2 * n];
    keep[first] = true;
    keep[far] = true;
    let mut stack = vec![(first, far), (far, first + n)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (pa, pb) = (p(a), p(b));
        let (mut best, mut best_score) = (a, (false, -1.0));
        for i in a + 1..b {
            let outside = (pb - pa).perp_dot(p(i) - pa) < 0.0;
            let score = (outside, point_segment_distance(p(i), pa, pb));
            if (score.0 && !best_score.0) || (score.0 == best_score.0 && score.1 > best_score.1) {
                (best, best_score) = (i, score);
            }
        }
        if best_score.0 || best_score.1 > tolerance {
            keep[best] = true;
            stack.push((a, best));
            stack.push((best, b));
        }
    }
    (first..first + n)
        .filter(|&i| keep[i])
        .map(|i| i % n)
        .collect()
}

/// Grids drawn as text rows (`#` occupied, `.` free), shared by the outline and the map tests
/// so both read a drawing the same way.
#[cfg(test)]
pub(crate) mod test_grid {
    /// The rows of a walled room `width` cells wide: a full row of wall above and below
    /// `inner_rows` rows with `side` wall cells at each end.
    pub(crate) fn walled_room(width: usize, inner_rows: usize, side: usize) -> Vec<String> {
        let wall = "#".repeat(side);
        let mut rows = vec!["#".repeat(width)];
        for _ in 0..inner_rows {
            rows.push(format!("{wall}{}{wall}", ".".repeat(width - 2 * side)));
        }
        rows.push("#".repeat(width));
        rows
    }

    /// Rows listed top first: width, height and the cells row by row from the bottom.
    pub(crate) fn cells(rows_top_first: &[&str]) -> (usize, usize, Vec<bool>) {
        let height = rows_top_first.len();
        let width = rows_top_first[0].len();
        let mut occupied = vec![false; width * height];
        for (y, line) in rows_top_first.iter().enumerate() {
            for (x, ch) in line.chars().enumerate() {
                occupied[(height - 1 - y) * width + x] = ch == '#';
            }
        }
        (width, height, occupied)
    }
}

#[cfg(test)]
mod tests {
    use super::test_grid::{cells, walled_room};
    use super::*;
    use fuzzynav_sim::geometry::polygon_contains;

    const OPTIONS: TraceOptions = TraceOptions {
        resolution_m: 0.1,
        origin: DVec2::ZERO,
        drop_specks: false,
    };

    fn contains(outline: &Outline, p: DVec2) -> bool {
        match outline {
            Outline::Rectangle { min, max } => p.cmpge(*min).all() && p.cmple(*max).all(),
            Outline::Circle { center, radius } => center.distance(p) <= *radius,
            Outline::Polygon { vertices } => polygon_contains(vertices, p),
        }
    }

    fn centre(column: usize, row: usize) -> DVec2 {
        (DVec2::new(column as f64, row as f64) + 0.5) * OPTIONS.resolution_m
    }

    #[test]
    fn a_block_is_one_rectangle() {
        let (w, h, c) = cells(&["......", ".####.", ".####.", "......"]);
        let out = trace(w, h, &c, OPTIONS);
        assert_eq!(
            out,
            vec![Outline::Rectangle {
                min: DVec2::new(0.1, 0.1),
                max: DVec2::new(0.5, 0.3)
            }]
        );
    }

    #[test]
    fn a_ring_is_cut_into_simple_pieces_and_its_hole_stays_free() {
        let rows = walled_room(30, 12, 3);
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let (w, h, c) = cells(&rows);
        let out = trace(w, h, &c, OPTIONS);
        assert!((2..=4).contains(&out.len()), "{out:?}");
        for o in &out {
            if let Outline::Polygon { vertices } = o {
                assert_eq!(polygon_fault(vertices), None, "{vertices:?}");
            }
        }
        for row in 0..h {
            for column in 0..w {
                let inside = out.iter().any(|o| contains(o, centre(column, row)));
                assert_eq!(inside, c[row * w + column], "cell ({column}, {row})");
            }
        }
    }

    #[test]
    fn specks_are_circles_or_dropped() {
        let (w, h, c) = cells(&[".......", ".#.....", ".....#.", "....##."]);
        let out = trace(
            w,
            h,
            &c,
            TraceOptions {
                resolution_m: 0.05,
                ..OPTIONS
            },
        );
        assert_eq!(out.len(), 2, "{out:?}");
        assert!(out.iter().all(|o| matches!(o, Outline::Circle { .. })));
        let Outline::Circle { center, radius } = out[1] else {
            unreachable!()
        };
        assert!(
            (center - DVec2::new(0.075, 0.125)).length() < 1e-9,
            "{center}"
        );
        assert!((radius - 0.05 * 0.5f64.sqrt()).abs() < 1e-6, "{radius}");
        let dropped = TraceOptions {
            resolution_m: 0.05,
            drop_specks: true,
            ..OPTIONS
        };
        assert!(trace(w, h, &c, dropped).is_empty());
    }

    #[test]
    fn ragged_regions_give_valid_polygons_near_their_cells() {
        // A pseudo-random field of blobs, diagonal touches included.
        let (w, h) = (90usize, 70usize);
        let mut state = 12345u64;
        let mut random = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize
        };
        let mut c = vec![false; w * h];
        for _ in 0..60 {
            let (x, y, s) = (random() % w, random() % h, 2 + random() % 9);
            for r in y..(y + s).min(h) {
                for col in x..(x + s + random() % 4).min(w) {
                    c[r * w + col] = random() % 7 != 0;
                }
            }
        }
        let out = trace(w, h, &c, OPTIONS);
        let mut covered = 0;
        let occupied = c.iter().filter(|&&o| o).count();
        for o in &out {
            if let Outline::Polygon { vertices } = o {
                assert_eq!(polygon_fault(vertices), None, "{vertices:?}");
                assert!(vertices.len() <= MAX_VERTICES);
            }
        }
        for row in 0..h {
            for column in 0..w {
                let inside = out.iter().any(|o| contains(o, centre(column, row)));
                if c[row * w + column] {
                    covered += usize::from(inside);
                } else if inside {
                    // A free cell inside lies next to an occupied one (within the closing
                    // and the tolerance).
                    let near = (-2isize..=2).any(|dr| {
                        (-2isize..=2).any(|dc| {
                            let (cc, rr) = (column as isize + dc, row as isize + dr);
                            cc >= 0
                                && rr >= 0
                                && (cc as usize) < w
                                && (rr as usize) < h
                                && c[rr as usize * w + cc as usize]
                        })
                    });
                    assert!(near, "free cell ({column}, {row}) inside an outline");
                }
            }
        }
        assert!(covered * 100 >= occupied * 97, "{covered} of {occupied}");
    }
}
