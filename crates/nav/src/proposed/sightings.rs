//! Where the cones have shown, to within a few centimetres, that nothing is: a fine grid
//! around the robot of the cells that lay wholly inside some cone, nearer than what that cone
//! read. The ring's sector model is exact (a reading is the distance to the nearest point of
//! anything in the cone), so such a cell holds nothing, whatever its size, for as long as the
//! world stands still. The evidence grid's 0.2 m cells cannot say as much: a cell a ray
//! passed through may still hold a pole's edge, so the emergency layer never trusted it near
//! the body, and kept off every sample of every near arc. Among poles that closed ways the
//! body fits: with the true clearance in place of the readings (an experiment only), pole
//! fields were crossed in 75 % of runs instead of 61 %. The emergency layer drops an arc
//! sample, a strip point, a kept echo or a remembered cell only where this grid vouches for it.

use glam::DVec2;

use crate::memory::fast_floor as floor;
use crate::ring::RingFrame;
use fuzzynav_sim::{Pose, SonarReadings};

/// Side of a cell (m): a tenth of the narrowest ways the body can take (0.5 m), and small
/// beside the 5 cm the emergency layer keeps.
const CELL: f64 = 0.05;
/// Cells per side of the window (6 m): the robot stays within a quarter of it of the centre,
/// and everything the layer asks about lies within 1.6 m of the robot.
const SIDE: i32 = 120;
/// A cone vouches for its sector up to this far from its apex (m): the emergency layer weighs
/// arc samples read at most 0.6 m from their apex, and carving farther cost more speed than
/// it gained arrivals (0.8 m: 12–20 % of the default method's steps per second).
const CARVE_RANGE: f64 = 0.6;
/// A cell is vouched for only this far (m) short of the reading: four standard deviations of
/// the sonar noise the suites run with (0.02 m), so a long noisy reading does not clear the
/// cell the echo came from.
const NOISE_SLACK: f64 = 0.08;
/// A cone is carved only while it or a neighbouring cone reads nearer than this (m): with
/// nothing near, the emergency layer has nothing to drop, and the cones will be carved again,
/// from nearer, on the way to whatever comes near later.
const NEAR: f64 = 1.6;
/// New sightings are folded in once the robot has moved or turned this much (m, rad).
const MOVE: f64 = 0.03;
const TURN: f64 = 0.05;
/// ... but at most once per this long (s): a robot turning on the spot at full rate would
/// otherwise carve every other step, and the carving would cost more than the rest of the step.
const MIN_INTERVAL: f64 = 0.05;

/// The fine grid of vouched-for cells (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct FreeSightings {
    /// World position of the grid's lower-left corner.
    origin: DVec2,
    free: Vec<bool>,
    /// The buffer the window moves into, kept so moving allocates nothing.
    spare: Vec<bool>,
    last: Option<(Pose, f64)>,
}

impl Default for FreeSightings {
    fn default() -> Self {
        Self {
            origin: DVec2::ZERO,
            free: vec![false; (SIDE * SIDE) as usize],
            spare: Vec::new(),
            last: None,
        }
    }
}

impl FreeSightings {
    /// Folds in this step's readings once the robot has moved or turned a little.
    pub fn update(&mut self, pose: Pose, time: f64, readings: &SonarReadings, frame: &RingFrame) {
        let due = self.last.is_none_or(|(last, at)| {
            time - at >= MIN_INTERVAL && crate::memory::moved_since(last, pose, MOVE, TURN)
        });
        if !due {
            return;
        }
        if self.last.is_none() {
            self.origin = pose.position - DVec2::splat(0.5 * f64::from(SIDE) * CELL);
        }
        self.last = Some((pose, time));
        self.follow(pose.position);
        if !readings.ranges.iter().any(|&r| r < NEAR) {
            return;
        }
        let rotation = pose.direction();
        let last = frame.arc[0].len() - 1;
        let ranges = &readings.ranges;
        for (i, &range) in ranges.iter().enumerate() {
            // A cone is carved only while it or a neighbour reads something near: that is
            // where the emergency layer will weigh echoes, and in open space most cones see
            // nothing near (carving all seven cost a seventh of the steps' time).
            let near = ranges[i.saturating_sub(1)..(i + 2).min(ranges.len())]
                .iter()
                .any(|&r| r < NEAR);
            if !range.is_finite() || !near {
                continue;
            }
            let reach = (range - NOISE_SLACK).min(CARVE_RANGE);
            if reach <= CELL {
                continue;
            }
            let apex = pose.position + rotation.rotate(frame.apex[i]);
            let left = rotation.rotate(frame.arc[i][last]);
            let right = rotation.rotate(frame.arc[i][0]);
            self.carve(apex, left, right, reach);
        }
    }

    /// Whether the cell holding a world point, and the eight around it, each lay wholly inside
    /// a cone nearer than its reading: nothing is within a cell (5 cm) of the point. The
    /// points this is asked about stand for an echo somewhere near them (an arc sample, a
    /// kept echo), so the cell alone would not do.
    pub fn vouches(&self, point: DVec2) -> bool {
        let Some(i) = self.index(point) else {
            return false;
        };
        let (x, y) = (i as i32 % SIDE, i as i32 / SIDE);
        if x == 0 || y == 0 || x == SIDE - 1 || y == SIDE - 1 {
            return false;
        }
        // The point's own cell first: most points asked about are not vouched for at all.
        self.free[i]
            && [-SIDE - 1, -SIDE, -SIDE + 1, -1, 1, SIDE - 1, SIDE, SIDE + 1]
                .iter()
                .all(|&offset| self.free[(i as i32 + offset) as usize])
    }

    fn index(&self, point: DVec2) -> Option<usize> {
        let local = (point - self.origin) * (1.0 / CELL);
        let (x, y) = (floor(local.x), floor(local.y));
        (x >= 0 && y >= 0 && x < SIDE && y < SIDE).then(|| (y * SIDE + x) as usize)
    }

    /// Moves the window (keeping what overlaps) when the robot strays a quarter of it from
    /// the centre.
    fn follow(&mut self, position: DVec2) {
        let centre = self.origin + DVec2::splat(0.5 * f64::from(SIDE) * CELL);
        if (position - centre).abs().max_element() < 0.25 * f64::from(SIDE) * CELL {
            return;
        }
        let shift = ((position - centre) / CELL).round();
        let (dx, dy) = (shift.x as i32, shift.y as i32);
        // Row by row into the spare buffer: the cells that stay in the window keep their
        // value, the ones that enter it start unknown.
        let mut moved = std::mem::take(&mut self.spare);
        moved.clear();
        moved.resize(self.free.len(), false);
        let (x0, x1) = ((-dx).max(0), (SIDE - dx).min(SIDE));
        if x0 < x1 {
            for y in 0..SIDE {
                let from_y = y + dy;
                if !(0..SIDE).contains(&from_y) {
                    continue;
                }
                let to = (y * SIDE + x0) as usize..(y * SIDE + x1) as usize;
                let from = (from_y * SIDE + x0 + dx) as usize;
                moved[to.clone()].copy_from_slice(&self.free[from..from + to.len()]);
            }
        }
        self.spare = std::mem::replace(&mut self.free, moved);
        self.origin += DVec2::new(f64::from(dx), f64::from(dy)) * CELL;
    }

    /// Marks every cell wholly inside the sector (apex, unit left and right edges, radius). The
    /// sector is convex (its half-angle is under 90°), so a cell is inside when its four
    /// corners are: row by row, the cells whose span lies within the sector's chord on both the
    /// row's lower and upper grid line.
    fn carve(&mut self, apex: DVec2, left: DVec2, right: DVec2, radius: f64) {
        let axis = (left + right).normalize();
        // Inward normals of the two straight edges.
        let normals = [-left.perp(), right.perp()];
        let corners = [
            apex,
            apex + radius * left,
            apex + radius * right,
            apex + radius * axis,
        ];
        let (lo, hi) = corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                (lo.min(c.y), hi.max(c.y))
            });
        let first = floor((lo - self.origin.y) / CELL).max(0);
        let last = (floor((hi - self.origin.y) / CELL) + 1).min(SIDE);
        // Each edge's half-plane n.x (x − apex.x) + n.y dy ≥ 0 bounds x from below (n.x > 0)
        // or above (n.x < 0) at apex.x − dy n.y / n.x; an edge along the grid lines bounds dy.
        let bounds = normals.map(|n| {
            if n.x.abs() < 1e-12 {
                (0, n.y)
            } else {
                (if n.x > 0.0 { 1 } else { -1 }, n.y / n.x)
            }
        });
        // The sector's chord along the horizontal grid line `y` (world x), if any.
        let chord = |y: f64| -> Option<(f64, f64)> {
            let dy = y - apex.y;
            let room = radius * radius - dy * dy;
            if room < 0.0 {
                return None;
            }
            let half_chord = room.sqrt();
            let (mut from, mut to) = (apex.x - half_chord, apex.x + half_chord);
            for (side, k) in bounds {
                match side {
                    1 => from = from.max(apex.x - k * dy),
                    -1 => to = to.min(apex.x - k * dy),
                    _ if k * dy < 0.0 => return None,
                    _ => {}
                }
            }
            (from < to).then_some((from, to))
        };
        let line = |row: i32| self.origin.y + f64::from(row) * CELL;
        let mut below = chord(line(first));
        for row in first..last {
            let above = chord(line(row + 1));
            if let (Some((a0, a1)), Some((b0, b1))) = (below, above) {
                let (from, to) = (a0.max(b0), a1.min(b1));
                let x0 = (-floor((self.origin.x - from) / CELL)).max(0);
                let x1 = floor((to - self.origin.x) / CELL).min(SIDE);
                if x1 > x0 {
                    let start = (row * SIDE + x0) as usize;
                    for cell in &mut self.free[start..start + (x1 - x0) as usize] {
                        *cell = true;
                    }
                }
            }
            below = above;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cone_vouches_for_its_sector_short_of_the_reading_and_nothing_beside_it() {
        let frame = RingFrame::for_tests();
        let mut sightings = FreeSightings::default();
        let mut ranges = [3.0; 7];
        ranges[3] = 0.8; // the front cone reads something 0.8 m ahead of its apex
        sightings.update(
            Pose::new(DVec2::ZERO, 0.0),
            0.0,
            &SonarReadings::new(ranges),
            &frame,
        );
        let apex = frame.apex[3];
        // On the axis, short of the echo and of the carve range, where the cone is wide enough
        // for the point's cell and its neighbours: vouched for.
        assert!(sightings.vouches(apex + DVec2::new(0.45, 0.0)));
        // Nearer the apex the cone is narrower than three cells: not.
        assert!(!sightings.vouches(apex + DVec2::new(0.15, 0.0)));
        // Beyond the carve range, at the echo, and just short of it (within the noise slack,
        // with a longer carve range): not.
        assert!(!sightings.vouches(apex + DVec2::new(0.62, 0.0)));
        assert!(!sightings.vouches(apex + DVec2::new(0.8, 0.0)));
        let mut near = FreeSightings::default();
        let mut close = [3.0; 7];
        close[3] = 0.5;
        near.update(
            Pose::new(DVec2::ZERO, 0.0),
            0.0,
            &SonarReadings::new(close),
            &frame,
        );
        assert!(!near.vouches(apex + DVec2::new(0.45, 0.0)));
        // In the strip between the front cone and its left neighbour: not.
        let (start, direction) = frame.strip[2];
        assert!(!sightings.vouches(start + 0.5 * direction));
        // Behind the body: not.
        assert!(!sightings.vouches(DVec2::new(-0.4, 0.0)));
    }

    #[test]
    fn with_nothing_near_nothing_is_carved_and_the_window_follows_the_robot() {
        let frame = RingFrame::for_tests();
        let mut sightings = FreeSightings::default();
        let open = SonarReadings::new([3.0; 7]);
        sightings.update(Pose::new(DVec2::ZERO, 0.0), 0.0, &open, &frame);
        assert!(!sightings.vouches(frame.apex[3] + DVec2::new(0.45, 0.0)));
        // Something near the front cone: it and its neighbours are carved, the cones two or
        // more away from it are not.
        let mut near = [3.0; 7];
        near[3] = 1.0;
        sightings.update(
            Pose::new(DVec2::new(0.1, 0.0), 0.0),
            0.1,
            &SonarReadings::new(near),
            &frame,
        );
        let ahead = DVec2::new(0.1, 0.0) + frame.apex[3] + DVec2::new(0.45, 0.0);
        assert!(sightings.vouches(ahead));
        let carved = |i: usize| {
            let point = DVec2::new(0.1, 0.0) + frame.apex[i] + 0.4 * frame.arc[i][2];
            sightings.free[sightings.index(point).unwrap()]
        };
        assert!(carved(2) && carved(4));
        assert!(!carved(0) && !carved(1) && !carved(5) && !carved(6));
        // Far off, the window re-centres and keeps what it had where the two overlap.
        sightings.update(
            Pose::new(DVec2::new(2.0, 0.0), 0.0),
            0.2,
            &SonarReadings::new([3.0; 7]),
            &frame,
        );
        assert!(sightings.vouches(ahead));
    }
}
