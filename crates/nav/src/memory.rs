//! What the robot remembers of its sonar readings: an evidence grid in the world frame.
//!
//! The paper's robot keeps only on-axis hit points for the virtual obstacle algorithm. That is
//! enough to estimate the mouth of a narrow pocket, but not to tell, later, which way out of a
//! wide, nested or hooked trap is still open. The grid keeps both kinds of knowledge a sonar
//! gives: the cone up to the reading is free, and something lies on the arc at the reading.
//! The arc's evidence is spread over its cells (a sonar does not tell where on the arc the echo
//! came from), so a doorway seen from afar looks closed at first and opens as soon as a cone
//! looks through it from nearer; walls seen from many poses add up.
//!
//! Nothing here knows the arena: the grid covers a window around the start and the target,
//! set when the first reading arrives and widened toward the robot when it nears an edge
//! ([`OccupancyMemory::grow_toward`]); cells outside it are unknown (free).

use glam::DVec2;

use super::ring::{RAYS_PER_CONE, RingFrame, stands_out};
use fuzzynav_sim::{Pose, SonarReadings, SonarRing};

/// The constants of the grid (m, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryParams {
    /// Side of one cell. 0.2 m: half a body diameter, so a 0.8 m doorway keeps free cells
    /// between its inflated edges, and a planning pass over a 30 × 20 m window stays well under
    /// a millisecond.
    pub cell: f64,
    /// The window reaches this far beyond the start–target box on every side.
    pub margin: f64,
    /// Evidence one echo spreads over its arc's cells (each cell gets at most `hit_weight`).
    pub(crate) hit_weight: f32,
    /// Evidence one free sighting removes from a cell.
    pub(crate) free_weight: f32,
    /// A cell with at least this much evidence is occupied.
    pub(crate) occupied_threshold: f32,
    /// Evidence is clamped to [-evidence_floor, evidence_cap].
    pub(crate) evidence_cap: f32,
    pub(crate) evidence_floor: f32,
    /// Readings at or beyond `max_range − this` are "nothing in range" (noise included).
    pub(crate) max_range_slack: f64,
    /// Echo evidence is placed this far beyond the reading (inside the obstacle).
    pub(crate) echo_depth: f64,
    /// The free part of a cone ends this short of the reading, so the echo's own cells are not
    /// cleared by the noise of the next reading.
    pub(crate) free_clearance: f64,
    /// A new scan is folded in when the robot has moved or turned this much since the last.
    pub(crate) update_distance: f64,
    pub(crate) update_turn: f64,
    /// ... or at the latest after this long (s), so a robot turning slowly in place still sees.
    pub(crate) update_period: f64,
    /// Cells whose centre lies within this of an occupied cell's centre cannot hold the body.
    pub(crate) hard_radius: f64,
    /// Cells within this of an occupied cell carry a cost that falls off with distance, so
    /// routes keep off walls and through the middle of gaps.
    pub(crate) soft_radius: f64,
    /// A remembered obstacle is *placed* only where echoes from different directions agree
    /// (bins of this many around the circle, by the bearing from the sonar to the cell).
    /// Routes never cross a placed cell; an occupied cell that is not placed only costs
    /// `PlannerParams::unplaced_cost` (or `surface_cost`) to cross. See
    /// [`OccupancyMemory::is_placed`] and [`OccupancyMemory::is_surface`].
    pub(crate) view_bins: u32,
}

impl Default for MemoryParams {
    fn default() -> Self {
        Self {
            cell: 0.2,
            margin: 10.0,
            hit_weight: 1.0,
            free_weight: 0.6,
            occupied_threshold: 1.0,
            evidence_cap: 2.0,
            evidence_floor: 2.0,
            max_range_slack: 0.05,
            echo_depth: 0.1,
            free_clearance: 0.25,
            update_distance: 0.1,
            update_turn: 0.15,
            update_period: 0.25,
            hard_radius: 0.22,
            soft_radius: 0.7,
            view_bins: 16,
        }
    }
}

/// The largest grid a window may grow to (cells): 1.5 million, about 245 × 245 m at 0.2 m,
/// some 70 MB with the planner's search state.
const MAX_CELLS: usize = 1_500_000;

/// A scan taken this near the edge of the window (m: the sonar range and a metre) widens it
/// first, so what the robot is about to see is remembered and routes can lead on past the old
/// edge.
const GROW_DISTANCE: f64 = 4.0;

/// A cell index in the grid.
pub type Cell = (i32, i32);

/// What one cell holds, saved to be put back (see [`OccupancyMemory::evidence_at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Evidence {
    all: f32,
    placed: f32,
}

/// Borrowed layers of an [`OccupancyMemory`], indexed `y * width + x` (see `size`).
pub(crate) struct Layers<'a> {
    pub occupied: &'a [bool],
    pub placed: &'a [bool],
    pub hard: &'a [u16],
    pub(crate) soft: &'a [u16],
    pub evidence: &'a [f32],
    pub surface: &'a [bool],
}

/// The evidence grid with its inflation layers.
#[derive(Debug, Clone)]
pub struct OccupancyMemory {
    params: MemoryParams,
    origin: DVec2,
    width: i32,
    height: i32,
    evidence: Vec<f32>,
    occupied: Vec<bool>,
    /// The evidence counting repeated views from one direction once (see
    /// [`Self::is_placed`]), and the directions (bits of `view_bins`) echoes came into each
    /// cell from since a cone last looked through it.
    placed_evidence: Vec<f32>,
    views: Vec<u32>,
    placed: Vec<bool>,
    /// Occupied cells that an echo not standing out from its neighbours' readings raised (see
    /// [`Self::is_surface`]).
    surface: Vec<bool>,
    /// How many occupied cells lie within `hard_radius` (the body cannot be here).
    hard: Vec<u16>,
    /// Summed proximity weights of the occupied cells within `soft_radius`.
    soft: Vec<u16>,
    /// Stamps to visit each cell once per scan.
    stamp: Vec<u32>,
    scan: u32,
    /// Offsets and weights of the inflation stamps.
    hard_offsets: Vec<Cell>,
    soft_offsets: Vec<(Cell, u16)>,
    last_update: Option<(Pose, f64)>,
    /// The ring's geometry, taken from the first ring observed.
    frame: Option<RingFrame>,
    /// Bumped whenever a cell turns occupied or free, so a route knows when to re-check.
    revision: u64,
    /// Bumped whenever a cell's obstacle is placed or unplaced.
    placements: u64,
    occupied_count: usize,
}

impl OccupancyMemory {
    /// A grid covering the start–target box plus the margin.
    pub fn new(params: MemoryParams, start: DVec2, target: DVec2) -> Self {
        let lo = start.min(target) - DVec2::splat(params.margin);
        let hi = start.max(target) + DVec2::splat(params.margin);
        let width = ((hi.x - lo.x) / params.cell).ceil().max(1.0) as i32;
        let height = ((hi.y - lo.y) / params.cell).ceil().max(1.0) as i32;
        let count = (width * height) as usize;
        let reach = |radius: f64| (radius / params.cell).floor() as i32;
        let mut hard_offsets = Vec::new();
        let mut soft_offsets = Vec::new();
        let soft_reach = reach(params.soft_radius);
        for dy in -soft_reach..=soft_reach {
            for dx in -soft_reach..=soft_reach {
                let distance = params.cell * f64::from(dx * dx + dy * dy).sqrt();
                if distance <= params.hard_radius {
                    hard_offsets.push((dx, dy));
                }
                if distance <= params.soft_radius {
                    let weight = (10.0 * (1.0 - distance / params.soft_radius)).round() as u16;
                    if weight > 0 {
                        soft_offsets.push(((dx, dy), weight));
                    }
                }
            }
        }
        Self {
            params,
            origin: lo,
            width,
            height,
            evidence: vec![0.0; count],
            occupied: vec![false; count],
            placed_evidence: vec![0.0; count],
            views: vec![0; count],
            placed: vec![false; count],
            surface: vec![false; count],
            hard: vec![0; count],
            soft: vec![0; count],
            stamp: vec![0; count],
            scan: 0,
            hard_offsets,
            soft_offsets,
            last_update: None,
            frame: None,
            revision: 0,
            placements: 0,
            occupied_count: 0,
        }
    }

    /// The constants in use.
    pub fn params(&self) -> &MemoryParams {
        &self.params
    }

    /// Grid size in cells.
    pub fn size(&self) -> (i32, i32) {
        (self.width, self.height)
    }

    /// Changes whenever a cell turns occupied or free.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The cell holding a world point (possibly outside the grid).
    pub fn cell_of(&self, point: DVec2) -> Cell {
        let local = (point - self.origin) / self.params.cell;
        (fast_floor(local.x), fast_floor(local.y))
    }

    /// The centre of a cell in the world frame.
    pub(crate) fn center_of(&self, cell: Cell) -> DVec2 {
        self.origin + (DVec2::new(f64::from(cell.0), f64::from(cell.1)) + 0.5) * self.params.cell
    }

    /// Whether a cell lies inside the grid.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.0 >= 0 && cell.1 >= 0 && cell.0 < self.width && cell.1 < self.height
    }

    fn index(&self, cell: Cell) -> Option<usize> {
        self.contains(cell)
            .then(|| (cell.1 * self.width + cell.0) as usize)
    }

    /// Whether the cell is remembered as holding an obstacle.
    pub fn is_occupied(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| self.occupied[i])
    }

    /// Whether the obstacle of an occupied cell is placed there: by echoes from at least two
    /// directions, by one echo narrow enough to fill the cell alone, or by the robot itself (a
    /// virtual obstacle). A sonar does not tell where on its 30° arc an echo came from, and an
    /// arc seen again and again from one place fills every cell of the arc: among poles the
    /// robot remembered a closed ring of wall around itself at the range its cones read, and
    /// turned back. Such cells stay occupied (the emergency layer and the way-open checks
    /// keep off them, and a speck seen head-on keeps its wide berth), but a route may cross
    /// them at a price, and the cones then see what is there.
    pub(crate) fn is_placed(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| self.placed[i])
    }

    /// Whether an occupied cell was raised by an echo that did not stand out from its
    /// neighbouring cones' readings: a surface several cones see alike (a wall, the back of a
    /// comb's pocket), not the arc of a small thing whose echo fills only part of it. Both
    /// may be unplaced, seen from one direction only, but a route may cross a small thing's
    /// arc cheaply (a pole is in one of its cells; the others are likely the gap beside it)
    /// and a surface's only at the full price: in a comb, cheap crossings of the pockets'
    /// back walls sent the robot into every pocket in turn.
    pub(crate) fn is_surface(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| self.surface[i])
    }

    /// Whether a route may never cross the cell: its obstacle is placed, or the cell is
    /// occupied and lies between two placed cells (opposite neighbours), a gap of one cell in a
    /// wall, which the body could not pass even if the cell were free. Without the second
    /// rule, routes crossed real walls at a cell an echo happened to reach from one direction
    /// only.
    pub(crate) fn is_impassable(&self, cell: Cell) -> bool {
        let Some(i) = self.index(cell) else {
            return false;
        };
        if self.placed[i] {
            return true;
        }
        if !self.occupied[i] {
            return false;
        }
        let placed = |dx: i32, dy: i32| self.is_placed((cell.0 + dx, cell.1 + dy));
        [(1, 0), (0, 1), (1, 1), (1, -1)]
            .iter()
            .any(|&(dx, dy)| placed(dx, dy) && placed(-dx, -dy))
    }

    /// Every occupied cell as its centre and whether its obstacle is placed, for display.
    pub(crate) fn occupied_cells(&self) -> impl Iterator<Item = (DVec2, bool)> + '_ {
        self.occupied
            .iter()
            .enumerate()
            .filter(|&(_, &occupied)| occupied)
            .map(|(i, _)| {
                let i = i as i32;
                let cell = (i % self.width, i / self.width);
                (self.center_of(cell), self.placed[i as usize])
            })
    }

    /// Whether the body's centre cannot be in this cell (an obstacle within the hard radius).
    pub(crate) fn is_blocked(&self, cell: Cell) -> bool {
        self.index(cell)
            .is_some_and(|i| self.occupied[i] || self.hard[i] > 0)
    }

    /// Whether some cone has looked through the cell more often than echoes put something
    /// there: an echo cannot have come from it.
    pub(crate) fn is_seen_free(&self, point: DVec2) -> bool {
        self.index(self.cell_of(point))
            .is_some_and(|i| self.evidence[i] < 0.0)
    }

    /// Whether no reading has ever told anything about the cell.
    pub(crate) fn is_unknown(&self, cell: Cell) -> bool {
        self.index(cell).is_none_or(|i| self.evidence[i] == 0.0)
    }

    /// The proximity cost of a cell (0 far from every remembered obstacle).
    pub(crate) fn proximity(&self, cell: Cell) -> u16 {
        self.index(cell).map_or(0, |i| self.soft[i])
    }

    /// The grid's layers as flat slices, for the planner's inner loop, which would otherwise
    /// re-check the bounds of the same cell in every accessor.
    pub(crate) fn layers(&self) -> Layers<'_> {
        Layers {
            occupied: &self.occupied,
            placed: &self.placed,
            hard: &self.hard,
            soft: &self.soft,
            evidence: &self.evidence,
            surface: &self.surface,
        }
    }

    /// Folds a scan in when the robot has moved or turned enough since the last one (or the
    /// update period has passed), widening the window first if the robot nears its edge (see
    /// [`Self::grow_toward`]). Returns whether it did.
    pub(crate) fn observe(
        &mut self,
        pose: Pose,
        time: f64,
        readings: &SonarReadings,
        sonar: &SonarRing,
    ) -> bool {
        let due = self.last_update.is_none_or(|(last, at)| {
            moved_since(
                last,
                pose,
                self.params.update_distance,
                self.params.update_turn,
            ) || time - at >= self.params.update_period
        });
        if !due {
            return false;
        }
        self.grow_toward(pose.position, GROW_DISTANCE);
        self.last_update = Some((pose, time));
        let frame = *self.frame.get_or_insert_with(|| RingFrame::new(sonar));
        let max_range = frame.max_range;
        let rotation = pose.direction();
        let apex = |i: usize| pose.position + rotation.rotate(frame.apex[i]);
        // Free space first, so this scan's echoes win over this scan's free sightings.
        self.next_scan();
        for (i, &range) in readings.ranges.iter().enumerate() {
            if !range.is_finite() {
                continue;
            }
            let free_to = (range - self.params.free_clearance).min(max_range);
            if free_to <= 0.0 {
                continue;
            }
            for k in 0..RAYS_PER_CONE {
                self.carve_ray(apex(i), rotation.rotate(frame.rays[i][k]), free_to);
            }
        }
        // The body stands where it stands: its own footprint is free.
        let reach = (frame.body_radius / self.params.cell).ceil() as i32;
        let centre = self.cell_of(pose.position);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let cell = (centre.0 + dx, centre.1 + dy);
                if self.center_of(cell).distance(pose.position) <= frame.body_radius
                    && let Some(i) = self.index(cell)
                {
                    self.set_placed(i, -self.params.evidence_floor);
                    self.set_evidence(cell, i, -self.params.evidence_floor);
                }
            }
        }
        for (i, &range) in readings.ranges.iter().enumerate() {
            if !range.is_finite() || range >= max_range - self.params.max_range_slack {
                continue;
            }
            // The echo's surface is a boundary; half a cell beyond it is inside the obstacle,
            // so the evidence lands in the obstacle's own cells, not in the free cell in front
            // of it that later grazing cones rightly clear.
            let depth = range + self.params.echo_depth;
            let edge = rotation.rotate(frame.edge[i]);
            let surface = !stands_out(&readings.ranges, i);
            self.spread_echo(apex(i), edge, frame.half_aperture, depth, surface);
        }
        true
    }

    /// Widens the window by the margin on each side that `point` lies within `distance` of,
    /// keeping everything remembered; false when nothing was near an edge or the grid would
    /// exceed [`MAX_CELLS`]. The window is set around the start and the target, but the way
    /// between them can lead far outside it (round a long wall of a large floor plan), and
    /// outside the window memory can neither route nor remember.
    pub(crate) fn grow_toward(&mut self, point: DVec2, distance: f64) -> bool {
        let cell = self.params.cell;
        let extra = (self.params.margin / cell).ceil().max(1.0) as i32;
        let hi = self.origin + DVec2::new(f64::from(self.width), f64::from(self.height)) * cell;
        let side = |near: bool| if near { extra } else { 0 };
        let left = side(point.x < self.origin.x + distance);
        let bottom = side(point.y < self.origin.y + distance);
        let right = side(point.x > hi.x - distance);
        let top = side(point.y > hi.y - distance);
        if left + bottom + right + top == 0 {
            return false;
        }
        let (width, height) = (self.width + left + right, self.height + bottom + top);
        let count = width as usize * height as usize;
        if count > MAX_CELLS {
            return false;
        }
        let old = (self.width as usize, self.height as usize);
        let new = (width as usize, (left as usize, bottom as usize));
        self.evidence = widen(&self.evidence, old, new, count);
        self.occupied = widen(&self.occupied, old, new, count);
        self.placed_evidence = widen(&self.placed_evidence, old, new, count);
        self.views = widen(&self.views, old, new, count);
        self.placed = widen(&self.placed, old, new, count);
        self.surface = widen(&self.surface, old, new, count);
        self.stamp = vec![0; count];
        self.scan = 0;
        self.origin -= DVec2::new(f64::from(left), f64::from(bottom)) * cell;
        self.width = width;
        self.height = height;
        // The inflation of cells near the old edge was cut off there: build it again.
        self.hard = vec![0; count];
        self.soft = vec![0; count];
        let w = width as usize;
        for i in 0..count {
            if self.occupied[i] {
                self.inflate(((i % w) as i32, (i / w) as i32), true);
            }
        }
        self.revision += 1;
        true
    }

    fn next_scan(&mut self) {
        self.scan = self.scan.wrapping_add(1);
        if self.scan == 0 {
            self.stamp.fill(0);
            self.scan = 1;
        }
    }

    fn carve_ray(&mut self, from: DVec2, direction: DVec2, length: f64) {
        let step = 0.75 * self.params.cell;
        let samples = (length / step).floor() as usize;
        for s in 0..=samples {
            let point = from + direction * (s as f64 * step).min(length);
            let cell = self.cell_of(point);
            let Some(i) = self.index(cell) else { continue };
            if self.stamp[i] == self.scan {
                continue;
            }
            self.stamp[i] = self.scan;
            let value =
                (self.evidence[i] - self.params.free_weight).max(-self.params.evidence_floor);
            let placed = (self.placed_evidence[i] - self.params.free_weight)
                .max(-self.params.evidence_floor);
            self.set_placed(i, placed);
            self.set_evidence(cell, i, value);
        }
    }

    /// Spreads one echo over the cells of its arc; `surface` when the echo did not stand out
    /// from its neighbours' readings (see [`Self::is_surface`]).
    fn spread_echo(&mut self, apex: DVec2, edge: DVec2, half: f64, range: f64, surface: bool) {
        self.next_scan();
        let arc = 2.0 * half * range;
        let samples = ((arc / (0.5 * self.params.cell)).ceil() as usize).max(1);
        let step = DVec2::from_angle(2.0 * half / samples as f64);
        let mut direction = edge;
        let mut cells: [(Cell, u32); 64] = [((0, 0), 0); 64];
        let mut count = 0;
        // The bearing of each sample picks its direction bin: one arctangent per echo.
        let bins = self.params.view_bins.clamp(1, 32);
        let bin_width = std::f64::consts::TAU / f64::from(bins);
        let first = edge.y.atan2(edge.x).rem_euclid(std::f64::consts::TAU);
        let sample_angle = 2.0 * half / samples as f64;
        for k in 0..=samples {
            let cell = self.cell_of(apex + range * direction);
            direction = step.rotate(direction);
            let Some(i) = self.index(cell) else { continue };
            if self.stamp[i] != self.scan && count < cells.len() {
                self.stamp[i] = self.scan;
                let bin = ((first + k as f64 * sample_angle) / bin_width) as u32 % bins;
                cells[count] = (cell, 1 << bin);
                count += 1;
            }
        }
        if count == 0 {
            return;
        }
        let weight = (self.params.hit_weight * 2.0 / count as f32).min(self.params.hit_weight);
        // A cell some cone has already looked through is free: the echo came from another
        // part of the arc. Only a fraction of the weight goes there, so a cell wrongly
        // cleared by noise still fills up when it keeps echoing.
        let share = |evidence: f32| if evidence < 0.0 { 0.25 } else { 1.0 };
        for &(cell, view) in &cells[..count] {
            if let Some(i) = self.index(cell) {
                let value = (self.evidence[i] + share(self.evidence[i]) * weight)
                    .min(self.params.evidence_cap);
                // Seen again from a direction it was already seen from, an echo says nothing
                // new about where on the arc the obstacle is: the cell rises to this echo's
                // own weight (a nearer, narrower arc weighs more) but does not add up.
                let added = share(self.placed_evidence[i]) * weight;
                let placed = if self.views[i] & view == 0 {
                    self.placed_evidence[i] + added
                } else {
                    self.placed_evidence[i].max(added)
                };
                self.views[i] |= view;
                self.set_placed(i, placed.min(self.params.evidence_cap));
                self.set_evidence(cell, i, value);
                if surface && self.occupied[i] {
                    self.surface[i] = true;
                }
            }
        }
    }

    /// Sets the direction-aware evidence of a cell (call before [`Self::set_evidence`],
    /// which bumps the revision).
    fn set_placed(&mut self, i: usize, value: f32) {
        self.placed_evidence[i] = value;
        if value < 0.0 {
            // Looked through: the directions the cell's echoes came from no longer count.
            self.views[i] = 0;
        }
        let placed = value >= self.params.occupied_threshold;
        // No revision bump: a cell's obstacle is placed only where the cell is occupied
        // already, and the revision moved when it turned occupied. The routes that cross such a
        // cell are checked again at the next change of the grid, which comes with nearly every
        // scan; a bump here as well re-ran the periodic search for a better route after every
        // placing, and routes flipped between ways round.
        if self.placed[i] != placed {
            self.placements += 1;
        }
        self.placed[i] = placed;
    }

    /// Changes whenever a cell's obstacle is placed or unplaced, which [`Self::revision`]
    /// does not count: a route search's result depends on both.
    pub(crate) fn placements(&self) -> u64 {
        self.placements
    }

    /// The evidence of the cell holding `point`, if it is in the grid (to restore it later).
    pub(crate) fn evidence_at(&self, point: DVec2) -> Option<Evidence> {
        self.index(self.cell_of(point)).map(|i| Evidence {
            all: self.evidence[i],
            placed: self.placed_evidence[i],
        })
    }

    /// Sets the evidence of the cell holding `point` (undoing a [`Self::mark_occupied`]).
    pub(crate) fn restore_evidence(&mut self, point: DVec2, value: Evidence) {
        let cell = self.cell_of(point);
        if let Some(i) = self.index(cell) {
            self.set_placed(i, value.placed);
            self.set_evidence(cell, i, value.all);
        }
    }

    /// Marks a cell occupied outright (a virtual obstacle, which the robot built itself).
    pub(crate) fn mark_occupied(&mut self, point: DVec2) {
        let cell = self.cell_of(point);
        if let Some(i) = self.index(cell) {
            self.set_placed(i, self.params.evidence_cap);
            self.set_evidence(cell, i, self.params.evidence_cap);
        }
    }

    /// Marks a cell occupied as an arc seen from one direction would, without placing an
    /// obstacle there.
    #[cfg(test)]
    pub(crate) fn mark_unplaced(&mut self, point: DVec2) {
        let cell = self.cell_of(point);
        if let Some(i) = self.index(cell) {
            self.set_evidence(cell, i, self.params.evidence_cap);
        }
    }

    /// [`Self::mark_unplaced`] for an echo of a surface (see [`Self::is_surface`]).
    #[cfg(test)]
    pub(crate) fn mark_unplaced_surface(&mut self, point: DVec2) {
        self.mark_unplaced(point);
        if let Some(i) = self.index(self.cell_of(point)) {
            self.surface[i] = true;
        }
    }

    fn set_evidence(&mut self, cell: Cell, i: usize, value: f32) {
        self.evidence[i] = value;
        let occupied = value >= self.params.occupied_threshold;
        if !occupied {
            self.surface[i] = false;
        }
        if occupied != self.occupied[i] {
            self.occupied[i] = occupied;
            self.revision += 1;
            if occupied {
                self.occupied_count += 1;
            } else {
                self.occupied_count -= 1;
            }
            self.inflate(cell, occupied);
        }
    }

    fn inflate(&mut self, cell: Cell, add: bool) {
        for k in 0..self.hard_offsets.len() {
            let (dx, dy) = self.hard_offsets[k];
            if let Some(j) = self.index((cell.0 + dx, cell.1 + dy)) {
                self.hard[j] = if add {
                    self.hard[j].saturating_add(1)
                } else {
                    self.hard[j].saturating_sub(1)
                };
            }
        }
        for k in 0..self.soft_offsets.len() {
            let ((dx, dy), weight) = self.soft_offsets[k];
            if let Some(j) = self.index((cell.0 + dx, cell.1 + dy)) {
                self.soft[j] = if add {
                    self.soft[j].saturating_add(weight)
                } else {
                    self.soft[j].saturating_sub(weight)
                };
            }
        }
    }

    /// Whether the straight segment between two points crosses no occupied cell: what the
    /// robot could see along, which is looser than what its body could drive.
    pub(crate) fn sight_clear(&self, from: DVec2, to: DVec2) -> bool {
        let length = from.distance(to);
        let step = 0.5 * self.params.cell;
        let samples = (length / step).ceil().max(1.0) as usize;
        (1..samples)
            .all(|s| !self.is_occupied(self.cell_of(from.lerp(to, s as f64 / samples as f64))))
    }

    /// Whether the straight segment between two points keeps well off every remembered
    /// obstacle: no blocked cell and no cell with a proximity above `max_proximity`.
    pub(crate) fn segment_open(&self, from: DVec2, to: DVec2, max_proximity: u16) -> bool {
        self.segment_clear(from, to) && {
            let length = from.distance(to);
            let step = 0.5 * self.params.cell;
            let samples = (length / step).ceil().max(1.0) as usize;
            let skip = (0.5 / step).ceil() as usize;
            (skip.min(samples)..=samples).all(|s| {
                self.proximity(self.cell_of(from.lerp(to, s as f64 / samples as f64)))
                    <= max_proximity
            })
        }
    }

    /// Whether the straight segment between two points crosses no blocked cell (the body could
    /// drive it, as far as the robot knows). Cells outside the grid count as free.
    pub(crate) fn segment_clear(&self, from: DVec2, to: DVec2) -> bool {
        self.first_blocked_on(from, to).is_none()
    }

    /// The first blocked cell on a segment, walking from `from`; cells the segment starts in
    /// are skipped while they are blocked, so a robot hugging a wall can still look ahead.
    pub(crate) fn first_blocked_on(&self, from: DVec2, to: DVec2) -> Option<Cell> {
        let length = from.distance(to);
        let step = 0.5 * self.params.cell;
        let samples = (length / step).ceil() as usize;
        let mut leaving_start = true;
        for s in 0..=samples {
            let point = from.lerp(
                to,
                if samples == 0 {
                    1.0
                } else {
                    s as f64 / samples as f64
                },
            );
            let cell = self.cell_of(point);
            let blocked = self.is_blocked(cell) && !(self.is_occupied(cell) && s == samples);
            if leaving_start {
                if blocked && !self.is_occupied(cell) {
                    continue;
                }
                leaving_start = false;
            }
            if blocked {
                return Some(cell);
            }
        }
        None
    }
}

/// `old`, a row-major layer `old_size` cells (columns, rows), copied into a zeroed layer of
/// `count` cells `new.0` columns wide with its first cell at `new.1` (column, row).
fn widen<T: Copy + Default>(
    old: &[T],
    old_size: (usize, usize),
    new: (usize, (usize, usize)),
    count: usize,
) -> Vec<T> {
    let (width, (column, row)) = new;
    let mut grown = vec![T::default(); count];
    for r in 0..old_size.1 {
        let from = r * old_size.0;
        let to = (r + row) * width + column;
        grown[to..to + old_size.0].copy_from_slice(&old[from..from + old_size.0]);
    }
    grown
}

/// Whether the robot at `now` has moved `distance` (m) or turned `turn` (rad) since `last`:
/// when the grid, the fine sightings and the kept echoes fold in a new look.
pub(crate) fn moved_since(last: Pose, now: Pose, distance: f64, turn: f64) -> bool {
    last.position.distance(now.position) >= distance
        || fuzzynav_sim::robot::wrap_angle(last.heading - now.heading).abs() >= turn
}

/// `floor` without the libm call (x86-64 without SSE4.1 has no rounding instruction); the
/// grid's coordinates always fit an i32. The fine sightings' grid uses it too.
pub(crate) fn fast_floor(x: f64) -> i32 {
    let truncated = x as i32;
    if f64::from(truncated) > x {
        truncated - 1
    } else {
        truncated
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_sim::{Arena, Obstacle, ObstacleShape, SonarParams, World};

    fn world_with_wall() -> World {
        let arena = Arena {
            min: DVec2::splat(-10.0),
            max: DVec2::splat(10.0),
            wall_thickness: 0.1,
        };
        let wall = ObstacleShape::Rectangle {
            center: DVec2::new(2.1, 0.0),
            half_extents: DVec2::new(0.1, 2.0),
            angle: 0.0,
        };
        World::new(arena, vec![Obstacle::new(wall)])
    }

    #[test]
    fn a_wall_seen_from_a_few_poses_is_remembered_where_it_is() {
        let world = world_with_wall();
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
        for k in 0..10 {
            let pose = Pose::new(DVec2::new(0.1 * k as f64, 0.0), 0.0);
            let readings = sonar.read_exact(&world, pose);
            assert!(memory.observe(pose, k as f64, &readings, &sonar));
        }
        // The wall ahead is occupied; the way to it is free.
        assert!(memory.is_occupied(memory.cell_of(DVec2::new(2.05, 0.0))));
        assert!(!memory.is_blocked(memory.cell_of(DVec2::new(1.2, 0.0))));
        assert!(!memory.segment_clear(DVec2::new(0.5, 0.0), DVec2::new(4.0, 0.0)));
        assert!(memory.segment_clear(DVec2::new(0.5, 0.0), DVec2::new(1.4, 0.0)));
        // Nothing was remembered behind the robot.
        assert!(!memory.is_blocked(memory.cell_of(DVec2::new(-1.0, 0.0))));
    }

    #[test]
    fn the_window_grows_toward_the_robot_and_keeps_what_it_holds() {
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
        let (width, height) = memory.size();
        // The window spans x = -10 .. 15 m; a wall cell half a cell inside its right edge.
        let edge = DVec2::new(14.9, 0.0);
        memory.mark_occupied(edge);
        let beyond = DVec2::new(15.1, 0.0);
        assert!(!memory.contains(memory.cell_of(beyond)));
        assert!(
            !memory.grow_toward(DVec2::new(2.0, 0.0), 4.0),
            "far from every edge"
        );
        let revision = memory.revision();
        assert!(memory.grow_toward(DVec2::new(12.0, 0.0), 4.0));
        assert!(memory.revision() > revision, "routes are checked again");
        assert_eq!(memory.size(), (width + 50, height), "only toward the right");
        assert!(memory.is_occupied(memory.cell_of(edge)) && memory.is_placed(memory.cell_of(edge)));
        // The inflation past the old edge, cut off before, is there now.
        assert!(memory.contains(memory.cell_of(beyond)));
        assert!(memory.is_blocked(memory.cell_of(beyond)));
        assert!(!memory.is_blocked(memory.cell_of(DVec2::new(16.0, 0.0))));
    }

    #[test]
    fn free_sightings_clear_an_echo_that_was_misplaced() {
        let world = world_with_wall();
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
        let phantom = DVec2::new(1.0, 0.0);
        memory.mark_occupied(phantom);
        assert!(memory.is_occupied(memory.cell_of(phantom)));
        let before = memory.revision();
        for k in 0..12 {
            let pose = Pose::new(DVec2::new(0.0, 0.0), 0.0);
            let readings = sonar.read_exact(&world, pose);
            memory.observe(pose, k as f64, &readings, &sonar);
        }
        assert!(!memory.is_occupied(memory.cell_of(phantom)));
        assert!(memory.revision() > before);
    }

    /// One pole, 1.5 m ahead: the cells its 30° arc spreads over.
    fn pole_ahead() -> (World, SonarRing, DVec2) {
        let arena = Arena {
            min: DVec2::splat(-10.0),
            max: DVec2::splat(10.0),
            wall_thickness: 0.1,
        };
        let pole = DVec2::new(1.6, 0.0);
        let shape = ObstacleShape::Circle {
            center: pole,
            radius: 0.05,
        };
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        (World::new(arena, vec![Obstacle::new(shape)]), sonar, pole)
    }

    #[test]
    fn an_arc_seen_again_from_one_direction_is_occupied_but_not_placed() {
        let (world, sonar, pole) = pole_ahead();
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
        // Creeping straight at the pole from 1.4 m to 1.0 m: the same bearing every scan.
        for k in 0..5 {
            let pose = Pose::new(DVec2::new(0.1 * k as f64, 0.0), 0.0);
            let readings = sonar.read_exact(&world, pose);
            assert!(memory.observe(pose, k as f64, &readings, &sonar));
        }
        let edge = memory.cell_of(pole + DVec2::new(0.1, 0.3));
        assert!(memory.is_occupied(edge), "the arc's edge is remembered");
        assert!(
            !memory.is_placed(edge),
            "but nothing places an obstacle there"
        );
        assert!(!memory.is_placed(memory.cell_of(pole)));
    }

    #[test]
    fn echoes_from_two_directions_place_the_obstacle() {
        let (world, sonar, pole) = pole_ahead();
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
        // Passing the pole sideways at 1 m: the bearing to it turns through 60°.
        for k in 0..12 {
            let position = DVec2::new(1.0 + 0.1 * k as f64, -1.0);
            let pose = Pose::new(position, (pole - position).to_angle());
            let readings = sonar.read_exact(&world, pose);
            assert!(memory.observe(pose, k as f64, &readings, &sonar));
        }
        assert!(memory.is_placed(memory.cell_of(pole + DVec2::new(0.0, 0.06))));
    }

    #[test]
    fn a_wall_read_alike_by_neighbouring_cones_is_a_surface_and_a_lone_pole_is_not() {
        let sonar = SonarRing::with_body_radius(SonarParams::default(), 0.2);
        let creep = |world: &World| {
            let mut memory =
                OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::X * 5.0);
            for k in 0..5 {
                let pose = Pose::new(DVec2::new(0.1 * k as f64, 0.0), 0.0);
                let readings = sonar.read_exact(world, pose);
                assert!(memory.observe(pose, k as f64, &readings, &sonar));
            }
            memory
        };
        // Head-on to a wall 2 m across: the front cone and both ±30° cones read it alike.
        let memory = creep(&world_with_wall());
        let face = memory.cell_of(DVec2::new(2.05, 0.0));
        assert!(memory.is_occupied(face) && !memory.is_placed(face));
        assert!(
            memory.is_surface(face),
            "a wall seen from one side is a surface"
        );
        // Head-on to a 10 cm pole: its neighbours read past it, so its arc is a guess.
        let (world, _, pole) = pole_ahead();
        let memory = creep(&world);
        let edge = memory.cell_of(pole + DVec2::new(0.1, 0.3));
        assert!(memory.is_occupied(edge));
        assert!(
            !memory.is_surface(edge),
            "a small thing's arc is not a surface"
        );
        assert!(!memory.is_surface(memory.cell_of(pole)));
    }
}
