//! Near echoes the ring has lost sight of. Adjacent cones leave a strip about 0.1 m wide
//! between their parallel edges that no sonar sees, and the rear half of the body sees nothing
//! at all. A pole of a few centimetres that one cone read a moment ago can slip into such a
//! strip as the robot turns, and the evidence grid, whose 0.2 m cells spread each echo over its
//! arc, holds too little of it to keep the body off. This keeps the arc samples of the recent
//! near echoes in the world frame until a cone shows the place free (it reads past them), the
//! robot has moved away, or they are old; the emergency layer treats them as possibly there.

use glam::DVec2;

use crate::ring::{ARC_FRACTIONS, RingFrame, STAND_OUT, stands_out};
use fuzzynav_sim::{Pose, SonarReadings};

/// Echoes read nearer than this (m, from the cone's apex) are kept.
const KEEP_RANGE: f64 = 0.45;
/// Points farther than this from the robot's centre (m) are dropped: the emergency layer looks
/// half a second ahead, well within it, and a vanished echo (below) is lost up to about a
/// metre out.
const KEEP_RADIUS: f64 = 1.6;
/// An echo read up to this far from its apex (m) that vanishes from its cone, on a side where
/// the neighbouring cone read past it, may have slipped into the strip between the two: the
/// sample at that edge of its arc is kept (see [`RecentEchoes::keep_vanished`]). A 2.6 cm
/// speck lost by the front cone at 0.8 m stayed in the strip beside it for 0.8 m of a turning
/// approach and was hit.
const VANISH_RANGE: f64 = 1.5;
/// A vanished echo is kept this far (rad) outside the edge of the cone that lost it, in the
/// strip where it went, for a turn that carried it well out of the cone ...
const OUTSIDE_EDGE: f64 = 0.05;
/// ... and at each of these angles (rad, outward from the edge, on the arc it was read on):
/// the part of the arc the robot's motion since then has carried outside the cone, which is
/// where the echo may be now; the candidates still inside the cone, which reads past them, are
/// not kept. Between two samplings the robot moves 3 cm or turns 0.05 rad, which carries at
/// most about 0.08 rad of a near arc out of its cone. With the outer point alone, a speck that
/// left the front cone just past its edge lay 4 cm nearer that cone than the kept point: the
/// neighbouring cone reached the point first, read past it and dropped it, and the body met
/// the speck in the strip a second later.
const VANISHED_OFFSETS: [f64; 7] = [OUTSIDE_EDGE, 0.0, -0.01, -0.02, -0.035, -0.05, -0.08];
/// The candidates of a vanished echo are kept down to this far apart (m), finer than
/// [`DUPLICATE`], so that the one nearest the cone's edge is not merged into its neighbour.
const CANDIDATE_SPACING: f64 = 0.01;
/// Points older than this (s) are dropped, so the samples of an arc that were not the echo do
/// not stand in the way for ever.
const MAX_AGE: f64 = 15.0;
/// Points nearer than this to the robot's centre (m) do not age: the band beside the body is
/// narrower than a speck for every cone, so nothing there can be seen again while the robot
/// stays, and a robot that rocked on the spot for 13 s beside a 2 cm speck, 5 cm from its body,
/// crept into it once the speck's echo had aged out.
const BESIDE: f64 = 0.32;
/// A cone shows a point free when it reads at least this much farther (m): sonar noise of a
/// few centimetres, and the arc's own samples, must not clear an echo.
const FREE_SLACK: f64 = 0.06;
/// New samples are taken when the robot has moved or turned this much since the last ones.
const MOVE: f64 = 0.03;
const TURN: f64 = 0.05;
/// A new sample this close to a kept one (m) is not added.
const DUPLICATE: f64 = 0.03;
/// At most this many points are kept (the oldest go first): up to 14 candidates of each
/// vanished echo, besides the arcs of the near ones.
const CAPACITY: usize = 96;

/// The recent near echoes (see the module documentation).
#[derive(Debug, Clone, Default)]
pub(crate) struct RecentEchoes {
    /// World position and the time it was read.
    points: Vec<(DVec2, f64)>,
    /// The kept points that no cone held at the last update: the only ones the emergency
    /// layer needs, since a point a cone holds is at or beyond that cone's arc, which the layer
    /// checks anyway.
    unseen: Vec<DVec2>,
    /// `unseen` in the robot frame of the current step (see [`RecentEchoes::in_robot_frame`]).
    local: Vec<DVec2>,
    /// The pose and readings at the last sampling: when to sample again, and what vanished.
    sampled: Option<(Pose, [f64; fuzzynav_sim::SONAR_COUNT])>,
}

impl RecentEchoes {
    /// Folds in this step's readings: drops what the ring now shows free, what is far or old,
    /// and adds the arcs of the near echoes that stand out from a neighbouring cone's reading,
    /// once the robot has moved or turned a little.
    pub fn update(
        &mut self,
        pose: Pose,
        time: f64,
        readings: &SonarReadings,
        frame: &RingFrame,
        vouched_free: impl Fn(DVec2) -> bool,
    ) {
        let due = self
            .sampled
            .is_none_or(|(last, _)| crate::memory::moved_since(last, pose, MOVE, TURN));
        if !due {
            return;
        }
        let previous = self.sampled.replace((pose, readings.ranges));
        let rotation = pose.direction();
        // One pass: drop what is old, far or shown free; note what no cone holds.
        self.unseen.clear();
        let unseen = &mut self.unseen;
        self.points.retain(|&(point, read_at)| {
            let local = unrotate(rotation, point - pose.position);
            let beside = local.length_squared() < BESIDE * BESIDE;
            if (time - read_at > MAX_AGE && !beside)
                || local.length_squared() > KEEP_RADIUS * KEEP_RADIUS
                || vouched_free(point)
            {
                return false;
            }
            let mut held = false;
            for i in 0..readings.ranges.len() {
                if let Some(distance) = frame.holds(i, local) {
                    // Shown free by a cone that holds it and reads past it.
                    if readings.ranges[i] >= distance + FREE_SLACK {
                        return false;
                    }
                    held = true;
                }
            }
            if !held {
                unseen.push(point);
            }
            true
        });
        let ranges = &readings.ranges;
        for (i, &range) in ranges.iter().enumerate() {
            // Only an echo that stands out from a neighbour's reading: a small obstacle, an
            // end or a corner, what can slip into a strip. A wall read alike by neighbouring
            // cones is in memory, and its samples slowed the robot in narrow pockets.
            if !(range < KEEP_RANGE && stands_out(ranges, i)) {
                continue;
            }
            for direction in frame.arc[i] {
                let point = pose.position + rotation.rotate(frame.apex[i] + range * direction);
                self.add(point, time);
            }
        }
        if let Some((last, before)) = previous {
            self.keep_vanished(last, pose, &before, ranges, time, frame);
        }
        if self.points.len() > CAPACITY {
            let excess = self.points.len() - CAPACITY;
            self.points.drain(..excess);
        }
    }

    /// Keeps where each echo that vanished since the last sampling may be (see
    /// [`VANISH_RANGE`]): at each edge whose neighbouring cone read past it, whichever way the
    /// robot turns, the candidates of [`VANISHED_OFFSETS`] on the arc as it was read from the
    /// pose of `then` that the cone no longer holds from the pose of `now`. Keeping only the
    /// edge on the side the robot had turned toward missed specks: the turn at the moment of
    /// losing one is not the turn that follows (a speck lost by the front cone's left edge
    /// while the robot turned right, at 0.5 m, stayed in the strip as it then turned left, and
    /// was hit a second later).
    fn keep_vanished(
        &mut self,
        then: Pose,
        now: Pose,
        before: &[f64; fuzzynav_sim::SONAR_COUNT],
        ranges: &[f64; fuzzynav_sim::SONAR_COUNT],
        time: f64,
        frame: &RingFrame,
    ) {
        let rotation = then.direction();
        let now_rotation = now.direction();
        let last = ARC_FRACTIONS.len() - 1;
        // Each edge: its arc sample, the neighbour beyond it, and the way out of the cone.
        let sides = [(last, -1_isize, 1.0_f64), (0, 1, -1.0)];
        for (i, &range) in before.iter().enumerate() {
            if !(KEEP_RANGE..VANISH_RANGE).contains(&range) || ranges[i] < range + STAND_OUT {
                continue;
            }
            for (edge, step, out) in sides {
                let Some(&beside) = i.checked_add_signed(step).and_then(|j| before.get(j)) else {
                    continue;
                };
                if beside < range + STAND_OUT {
                    continue;
                }
                for offset in VANISHED_OFFSETS {
                    let direction = DVec2::from_angle(out * offset).rotate(frame.arc[i][edge]);
                    let point = then.position + rotation.rotate(frame.apex[i] + range * direction);
                    // Still inside the cone, which now reads past it: not where the echo went.
                    let local = unrotate(now_rotation, point - now.position);
                    if frame.holds(i, local).is_none() {
                        self.add_within(point, time, CANDIDATE_SPACING);
                    }
                }
            }
        }
    }

    /// Keeps `point`, read at `time`, unless a kept one lies within [`DUPLICATE`] of it.
    fn add(&mut self, point: DVec2, time: f64) {
        self.add_within(point, time, DUPLICATE);
    }

    /// Keeps `point` unless a kept one lies within `duplicate` of it.
    fn add_within(&mut self, point: DVec2, time: f64, duplicate: f64) {
        if self
            .points
            .iter()
            .all(|(kept, _)| kept.distance_squared(point) > duplicate * duplicate)
        {
            self.points.push((point, time));
        }
    }

    /// The kept points no cone held at the last update, in the robot frame at `pose` (x
    /// ahead, y left).
    pub(crate) fn in_robot_frame(&mut self, pose: Pose) -> &[DVec2] {
        let rotation = pose.direction();
        self.local.clear();
        self.local.extend(
            self.unseen
                .iter()
                .map(|point| unrotate(rotation, *point - pose.position)),
        );
        &self.local
    }
}

/// `v` turned back by the unit vector `rotation` (world frame into the robot's).
fn unrotate(rotation: DVec2, v: DVec2) -> DVec2 {
    DVec2::new(rotation.x, -rotation.y).rotate(v)
}

/// Room for every kept point.
pub(crate) const MAX_RECENT: usize = CAPACITY;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_near_echo_is_kept_after_the_ring_loses_it_and_dropped_once_a_cone_reads_past_it() {
        let frame = RingFrame::for_tests();
        let mut echoes = RecentEchoes::default();
        let far = [3.0; 7];
        let mut near = far;
        near[3] = 0.3; // the front cone reads something 0.3 m ahead of its apex
        let pose = Pose::new(DVec2::ZERO, 0.0);
        echoes.update(pose, 0.0, &SonarReadings::new(near), &frame, |_| false);
        assert_eq!(echoes.points.len(), ARC_FRACTIONS.len());
        // The robot turned a little and no cone sees it any more: the echo may be in a strip.
        let turned = Pose::new(DVec2::ZERO, 0.25);
        echoes.update(turned, 0.1, &SonarReadings::new([3.0; 7]), &frame, |_| {
            false
        });
        let kept = echoes.points.len();
        assert!(kept > 0, "samples outside every cone now stay");
        // A cone that holds the samples and reads far past them shows them free.
        echoes.update(pose, 0.2, &SonarReadings::new(far), &frame, |_| false);
        assert!(
            echoes.points.len() < kept,
            "{} of {kept}",
            echoes.points.len()
        );
        for p in echoes.in_robot_frame(pose) {
            // What stays is outside the front cone's wedge (its edges at ±15°).
            assert!(frame.holds(3, *p).is_none(), "{p}");
        }
    }

    /// How far outside cone `i`'s wedge (rad) a robot-frame point lies, seen from its apex.
    fn outside(frame: &RingFrame, i: usize, local: DVec2) -> f64 {
        let offset = local - frame.apex[i];
        offset.angle_to(frame.arc[i][ARC_FRACTIONS.len() / 2]).abs() - frame.half_aperture
    }

    #[test]
    fn a_far_echo_that_vanishes_beside_a_clear_neighbour_leaves_its_edge() {
        let frame = RingFrame::for_tests();
        let mut echoes = RecentEchoes::default();
        let mut seen = [3.0; 7];
        seen[3] = 0.8; // the front cone reads a speck 0.8 m out; the +30° cone reads past it
        seen[4] = 0.9; // and the -30° cone something about as far
        let pose = Pose::new(DVec2::ZERO, 0.0);
        echoes.update(pose, 0.0, &SonarReadings::new(seen), &frame, |_| false);
        assert!(echoes.points.is_empty(), "a far echo alone is not kept");
        // A little later the front cone reads past it: the speck left the cone. Whichever way
        // the robot turned, candidates are kept beside the clear neighbour, on the arc as it
        // was read, outside the cone (in the strip), and none beside the -30° cone, which
        // read about as far.
        let mut lost = [3.0; 7];
        lost[4] = 0.9;
        let left_edge = frame.arc[3][ARC_FRACTIONS.len() - 1];
        for turn in [0.02, -0.02] {
            let mut echoes = RecentEchoes::default();
            echoes.update(pose, 0.0, &SonarReadings::new(seen), &frame, |_| false);
            let on = Pose::new(DVec2::new(0.05, 0.0), turn);
            echoes.update(on, 0.1, &SonarReadings::new(lost), &frame, |_| false);
            let outer = frame.apex[3] + 0.8 * DVec2::from_angle(OUTSIDE_EDGE).rotate(left_edge);
            assert!(
                echoes.points.iter().any(|(p, _)| p.distance(outer) < 1e-12),
                "turning {turn}: the point well outside the edge"
            );
            let mut nearest = f64::INFINITY;
            for (p, _) in &echoes.points {
                let offset = *p - frame.apex[3];
                assert!((offset.length() - 0.8).abs() < 1e-9, "on the arc read");
                let from_edge = left_edge.angle_to(offset);
                assert!(
                    (-0.081..=OUTSIDE_EDGE + 1e-9).contains(&from_edge),
                    "{from_edge}"
                );
                let local = unrotate(on.direction(), *p - on.position);
                let out = outside(&frame, 3, local);
                assert!(out > 0.0, "turning {turn}: outside the cone that lost it");
                nearest = nearest.min(out);
            }
            if turn < 0.0 {
                // Turning away from the left edge and driving on carried part of the arc out
                // of the cone: the candidate nearest the cone's new edge is just beside it.
                assert!(echoes.points.len() > 2, "{}", echoes.points.len());
                assert!(nearest < 0.015, "{nearest}");
            } else {
                // Turning toward it kept nearly all of the arc inside the cone.
                assert_eq!(echoes.points.len(), 1);
            }
        }
        let on = Pose::new(DVec2::new(0.05, 0.0), 0.02);
        // An echo that only grows a little (noise, a wall's slope) leaves nothing.
        let mut echoes = RecentEchoes::default();
        echoes.update(pose, 0.0, &SonarReadings::new(seen), &frame, |_| false);
        let mut nearly = seen;
        nearly[3] = 0.9;
        echoes.update(on, 0.1, &SonarReadings::new(nearly), &frame, |_| false);
        assert!(echoes.points.is_empty());
    }

    #[test]
    fn a_speck_lost_just_past_the_edge_stays_kept_after_the_neighbour_clears_the_outer_point() {
        let frame = RingFrame::for_tests();
        let mut echoes = RecentEchoes::default();
        let mut seen = [3.0; 7];
        seen[3] = 0.8;
        let open = SonarReadings::new([3.0; 7]);
        echoes.update(
            Pose::new(DVec2::ZERO, 0.0),
            0.0,
            &SonarReadings::new(seen),
            &frame,
            |_| false,
        );
        // Driving straight on, the front cone lost it at the next sampling.
        echoes.update(
            Pose::new(DVec2::new(0.05, 0.0), 0.0),
            0.1,
            &open,
            &frame,
            |_| false,
        );
        let left_edge = frame.arc[3][ARC_FRACTIONS.len() - 1];
        let outer = frame.apex[3] + 0.8 * DVec2::from_angle(OUTSIDE_EDGE).rotate(left_edge);
        assert!(echoes.points.iter().any(|(p, _)| p.distance(outer) < 1e-12));
        // 0.25 m on, the world has flowed across the strip beside the front cone: the +30°
        // cone holds the outer point and reads past it, but the candidates nearer the front
        // cone's edge are still in the strip, where the speck may be.
        let on = Pose::new(DVec2::new(0.30, 0.0), 0.0);
        assert!(
            frame
                .holds(2, unrotate(on.direction(), outer - on.position))
                .is_some()
        );
        echoes.update(on, 0.6, &open, &frame, |_| false);
        assert!(echoes.points.iter().all(|(p, _)| p.distance(outer) > 1e-9));
        let left: Vec<_> = echoes
            .points
            .iter()
            .map(|(p, _)| unrotate(on.direction(), *p - on.position))
            .filter(|local| local.y > 0.0)
            .collect();
        assert!(
            !left.is_empty(),
            "the candidates beside the front cone stay"
        );
        for local in &left {
            assert!(
                (0..7).all(|i| frame.holds(i, *local).is_none()),
                "{local}: in the strip"
            );
        }
        assert_eq!(echoes.in_robot_frame(on).len(), echoes.points.len());
    }

    #[test]
    fn old_and_distant_points_go() {
        let frame = RingFrame::for_tests();
        let mut echoes = RecentEchoes::default();
        let mut near = [3.0; 7];
        near[0] = 0.2;
        echoes.update(
            Pose::new(DVec2::ZERO, 0.0),
            0.0,
            &SonarReadings::new(near),
            &frame,
            |_| false,
        );
        assert!(!echoes.points.is_empty());
        // Driven 2 m away.
        echoes.update(
            Pose::new(DVec2::new(2.0, 0.0), 0.0),
            1.0,
            &SonarReadings::new([3.0; 7]),
            &frame,
            |_| false,
        );
        assert!(echoes.points.is_empty());
        echoes.update(
            Pose::new(DVec2::ZERO, 0.0),
            2.0,
            &SonarReadings::new(near),
            &frame,
            |_| false,
        );
        assert!(!echoes.points.is_empty());
        echoes.update(
            Pose::new(DVec2::new(0.0, 0.05), 0.0),
            2.0 + MAX_AGE + 0.1,
            &SonarReadings::new([0.01; 7]),
            &frame,
            |_| false,
        );
        assert!(echoes.points.iter().all(|(_, at)| *at > 2.0 + MAX_AGE));
    }

    #[test]
    fn a_point_beside_the_body_does_not_age_while_the_robot_stays() {
        let frame = RingFrame::for_tests();
        let mut echoes = RecentEchoes::default();
        let mut near = [3.0; 7];
        near[0] = 0.05; // the left cone reads a speck 5 cm from the body
        let pose = Pose::new(DVec2::ZERO, 0.0);
        echoes.update(pose, 0.0, &SonarReadings::new(near), &frame, |_| false);
        let kept = echoes.points.len();
        assert!(kept > 0);
        // Long after, rocking on the spot (no cone holds the speck any more): still kept.
        let rocked = Pose::new(DVec2::ZERO, 0.3);
        let open = SonarReadings::new([3.0; 7]);
        echoes.update(rocked, 3.0 * MAX_AGE, &open, &frame, |_| false);
        assert!(
            echoes
                .points
                .iter()
                .any(|(p, _)| p.length() < BESIDE && frame.apex[0].distance(*p) < 0.06),
            "the speck's samples beside the body stay"
        );
        // Once the robot has moved on, they age as any other.
        let on = Pose::new(DVec2::new(1.0, 0.0), 0.3);
        echoes.update(on, 3.0 * MAX_AGE + 0.1, &open, &frame, |_| false);
        assert!(echoes.points.is_empty());
    }
}
