//! The virtual obstacle algorithm (paper §3, a modification of Liu et al.'s virtual obstacle
//! concept): when the behaviour controller reports an emergency situation, estimate the mouth of
//! the concave obstacle from remembered sonar hits, place an intermediate target G outside it,
//! and close the mouth with a virtual obstacle once the robot is out, so the same trap cannot
//! catch it again. Every constant below is paper-spec §5 (a proposal; the paper gives none).

use glam::DVec2;

use fuzzynav_sim::{Pose, SonarReadings, SonarRing};

/// Tunable constants of the algorithm (m, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualObstacleParams {
    /// A hit point is stored each time the robot has moved this far.
    pub(crate) memory_spacing: f64,
    /// At most this many hit points are kept (oldest dropped).
    pub(crate) memory_capacity: usize,
    /// B_v at or above this counts toward the trigger (μ_ESP ≥ 0.4).
    pub(crate) trigger_behaviour_value: f64,
    /// ... for this many consecutive steps.
    pub(crate) trigger_steps: u32,
    /// No new episode for this long after one ends.
    pub(crate) cooldown: f64,
    /// An episode still open after this long is aborted.
    pub(crate) episode_timeout: f64,
    /// The episode ends when the robot is this close to G.
    pub(crate) goal_tolerance: f64,
    /// The pending virtual obstacle activates when the robot is this far outside the mouth
    /// line, beyond its body radius.
    pub(crate) activation_margin: f64,
    /// The episode also ends, with the obstacle active, once the robot is this far outside the
    /// mouth line beyond its body radius: it is "outside of the local minimum" (paper §1), even
    /// if G, placed in unexplored space, turns out to be hard to reach.
    pub(crate) exit_margin: f64,
    /// Lateral extent of each side's search band (t ≤ this).
    pub(crate) side_band: f64,
    /// Points nearer the pocket axis than this belong to neither side.
    pub(crate) axis_gap: f64,
    /// Outward extent of the search (s ≤ this) and inward slack (s ≥ −this).
    pub(crate) search_depth: f64,
    pub(crate) search_inward: f64,
    /// A side must have a point this near the robot (s ≤ this).
    pub(crate) side_start: f64,
    /// Walking outward along a side stops at a gap longer than this.
    pub(crate) max_gap: f64,
    /// The mouth segment is extended by this at each end.
    pub(crate) mouth_extension: f64,
    /// Length of the flaps that reach from the mouth into the pocket.
    pub(crate) flap_length: f64,
    /// Accepted mouth widths.
    pub(crate) min_mouth: f64,
    pub(crate) max_mouth: f64,
    /// G is placed this far outside the mouth at first, growing by `goal_offset_step` up to
    /// `goal_offset_max` until it keeps `goal_clearance` (beyond the body radius) from every
    /// remembered hit.
    pub(crate) goal_offset: f64,
    pub(crate) goal_offset_step: f64,
    pub(crate) goal_offset_max: f64,
    pub(crate) goal_clearance: f64,
    /// paper-spec §5's fallback when no valid mouth is found: G `fallback_backoff` back from
    /// the robot, away from the target, with no virtual obstacle. Off by default: in our runs
    /// every trigger without a valid mouth was a false alarm (a gap between two obstacles or a
    /// flat wall with the target behind it), and backing off only made the robot come back to
    /// it again and again; without an episode the ESP motion rules carry it on.
    pub fallback: bool,
    pub(crate) fallback_backoff: f64,
    /// The pocket must be closed toward the target: the sonar aimed closest to the target
    /// reads at most this (m). A narrow passage or a gap between two obstacles with the target
    /// beyond also reads as ESP (every group counts obstacles), but the way ahead is open and
    /// there is nothing to escape from.
    pub(crate) bottom_search_depth: f64,
    /// Both arms must reach at least this far outward past the robot (s_tip ≥ this): a flat
    /// wall with the target behind it also reads as ESP, but it has no mouth to close.
    pub(crate) min_pocket_depth: f64,
    /// At most this many virtual obstacles are kept.
    pub(crate) max_virtual_obstacles: usize,
}

impl Default for VirtualObstacleParams {
    fn default() -> Self {
        Self {
            memory_spacing: 0.02,
            memory_capacity: 20_000,
            trigger_behaviour_value: 0.8,
            trigger_steps: 5,
            cooldown: 2.0,
            episode_timeout: 60.0,
            goal_tolerance: 0.3,
            activation_margin: 0.1,
            exit_margin: 0.5,
            side_band: 2.5,
            axis_gap: 0.1,
            search_depth: 8.0,
            search_inward: 0.5,
            side_start: 0.5,
            max_gap: 0.6,
            mouth_extension: 0.2,
            flap_length: 0.5,
            min_mouth: 0.6,
            max_mouth: 5.0,
            goal_offset: 1.0,
            goal_offset_step: 0.25,
            goal_offset_max: 3.0,
            goal_clearance: 0.3,
            fallback: false,
            fallback_backoff: 2.0,
            min_pocket_depth: 0.3,
            bottom_search_depth: 1.5,
            max_virtual_obstacles: 16,
        }
    }
}

/// One virtual obstacle: a polyline the virtual sonar senses like a wall (never collided with).
/// The navigator's overlay shows it as a polyline, active or pending.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualObstacle {
    /// The polyline's vertices in the world frame (m).
    pub points: Vec<DVec2>,
    /// Whether the virtual sonar senses it yet (it is pending until the robot leaves the pocket).
    pub active: bool,
}

/// The mouth of a concave obstacle as estimated at the trigger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mouth {
    /// The two arm tips, on the robot's left (A) and right (B) of the pocket axis.
    pub a: DVec2,
    pub b: DVec2,
    /// Unit normal of AB pointing out of the pocket (away from where the robot was).
    pub outward: DVec2,
}

/// One ESP episode: from the trigger until the robot reaches G (or gives up).
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// The intermediate target G.
    pub goal: DVec2,
    /// Where the robot was at the trigger (P).
    pub origin: DVec2,
    pub mouth: Option<Mouth>,
    /// The virtual obstacle waiting for the robot to leave the pocket.
    pub pending: Option<Vec<DVec2>>,
    pub(crate) started_at: f64,
    /// No valid mouth was found; G is a plain back-off and no obstacle is built.
    pub(crate) degraded: bool,
}

/// How an episode ended, for counters and the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EpisodeEnd {
    ReachedGoal,
    /// Far enough outside the mouth, with the virtual obstacle active.
    LeftPocket,
    TimedOut,
}

/// The algorithm's memory: remembered hits, the open episode, the built obstacles.
#[derive(Debug, Clone)]
pub struct VirtualObstacleAlgorithm {
    params: VirtualObstacleParams,
    /// Ring buffer of on-axis hit points in world coordinates.
    hits_in_world: Vec<DVec2>,
    next_hit_slot: usize,
    last_store_position: Option<DVec2>,
    episode: Option<Episode>,
    cooldown_until: f64,
    high_behaviour_steps: u32,
    obstacles: Vec<VirtualObstacle>,
    /// Segments of the active obstacles, for the virtual sonar pass.
    active_segments: Vec<(DVec2, DVec2)>,
    intermediate_targets: Vec<DVec2>,
    episodes_started: u32,
    episodes_degraded: u32,
    /// Triggers for which neither a mouth nor a clear back-off was found.
    triggers_without_escape: u32,
    /// Scratch for the trigger's side search (kept to avoid allocating per trigger).
    side_scratch: Vec<(f64, f64)>,
}

impl VirtualObstacleAlgorithm {
    /// A fresh algorithm with no memory.
    pub fn new(params: VirtualObstacleParams) -> Self {
        Self {
            params,
            hits_in_world: Vec::new(),
            next_hit_slot: 0,
            last_store_position: None,
            episode: None,
            cooldown_until: f64::NEG_INFINITY,
            high_behaviour_steps: 0,
            obstacles: Vec::new(),
            active_segments: Vec::new(),
            intermediate_targets: Vec::new(),
            episodes_started: 0,
            episodes_degraded: 0,
            triggers_without_escape: 0,
            side_scratch: Vec::new(),
        }
    }

    /// The constants in use.
    pub fn params(&self) -> &VirtualObstacleParams {
        &self.params
    }

    /// Segments of the active virtual obstacles (sensed by the virtual sonar pass).
    pub(crate) fn active_segments(&self) -> &[(DVec2, DVec2)] {
        &self.active_segments
    }

    /// All virtual obstacles built so far, pending ones included (flagged inactive).
    pub fn obstacles(&self) -> Vec<VirtualObstacle> {
        let mut all = self.obstacles.clone();
        if let Some(points) = self.episode.as_ref().and_then(|e| e.pending.clone()) {
            all.push(VirtualObstacle {
                points,
                active: false,
            });
        }
        all
    }

    /// The virtual obstacle activated last, if any.
    pub(crate) fn last_active(&self) -> Option<&VirtualObstacle> {
        self.obstacles.last()
    }

    /// Number of active virtual obstacles.
    pub(crate) fn active_count(&self) -> usize {
        self.obstacles.len()
    }

    /// The open episode, if ESP is in charge.
    pub(crate) fn episode(&self) -> Option<&Episode> {
        self.episode.as_ref()
    }

    /// Every intermediate target computed so far.
    pub(crate) fn intermediate_targets(&self) -> &[DVec2] {
        &self.intermediate_targets
    }

    /// Episodes started, and how many of them found no valid mouth.
    pub(crate) fn episode_counts(&self) -> (u32, u32) {
        (self.episodes_started, self.episodes_degraded)
    }

    /// The target to steer to: G while an episode is open, otherwise the final target.
    pub fn current_target(&self, final_target: DVec2) -> DVec2 {
        self.episode.as_ref().map_or(final_target, |e| e.goal)
    }

    /// Step 2: remember the on-axis hit point of every reading shorter than the maximum range,
    /// each time the robot has moved `memory_spacing`.
    pub(crate) fn remember(&mut self, pose: Pose, readings: &SonarReadings, sonar: &SonarRing) {
        let moved_enough = self
            .last_store_position
            .is_none_or(|last| last.distance(pose.position) >= self.params.memory_spacing);
        if !moved_enough {
            return;
        }
        self.last_store_position = Some(pose.position);
        let max_range = sonar.params().max_range;
        for (i, &range) in readings.ranges.iter().enumerate() {
            if range < max_range {
                let cone = sonar.cone(i, pose);
                let hit_in_world = cone.apex_in_world + range * DVec2::from_angle(cone.direction);
                self.store_hit(hit_in_world);
            }
        }
    }

    fn store_hit(&mut self, hit_in_world: DVec2) {
        if self.hits_in_world.len() < self.params.memory_capacity {
            self.hits_in_world.push(hit_in_world);
        } else if !self.hits_in_world.is_empty() {
            self.hits_in_world[self.next_hit_slot] = hit_in_world;
            self.next_hit_slot = (self.next_hit_slot + 1) % self.hits_in_world.len();
        }
    }

    /// Step 3: activate the pending obstacle once the robot is outside the mouth, end the
    /// episode at G, abort it after the timeout.
    pub(crate) fn update_episode(
        &mut self,
        position: DVec2,
        time: f64,
        body_radius: f64,
    ) -> Option<EpisodeEnd> {
        let episode = self.episode.as_mut()?;
        if let (Some(mouth), true) = (episode.mouth, episode.pending.is_some()) {
            let outside = (position - mouth.a).dot(mouth.outward);
            if outside >= body_radius + self.params.activation_margin {
                let points = episode.pending.take().unwrap_or_default();
                self.activate(points);
            }
        }
        let episode = self.episode.as_mut()?;
        let outside_mouth = episode.pending.is_none()
            && episode.mouth.is_some_and(|mouth| {
                (position - mouth.a).dot(mouth.outward) >= body_radius + self.params.exit_margin
            });
        let end = if position.distance(episode.goal) < self.params.goal_tolerance {
            Some(EpisodeEnd::ReachedGoal)
        } else if outside_mouth {
            Some(EpisodeEnd::LeftPocket)
        } else if time - episode.started_at > self.params.episode_timeout {
            Some(EpisodeEnd::TimedOut)
        } else {
            None
        };
        if let Some(end) = end {
            let pending = episode.pending.take();
            if let (EpisodeEnd::ReachedGoal, Some(points)) = (end, pending) {
                self.activate(points);
            }
            self.episode = None;
            self.cooldown_until = time + self.params.cooldown;
        }
        end
    }

    /// Ends the open episode, just started, without building its virtual obstacle (the
    /// guidance layer found that G lies far round a wall, so the mouth was misjudged); the
    /// cooldown starts. Its G is no longer among the intermediate targets: the robot never
    /// steered to it, and drawn, such a G stood beyond walls and outside the arena, where the
    /// estimate of a mouth that was not there had put it.
    pub(crate) fn abandon_episode(&mut self, time: f64) {
        if let Some(episode) = self.episode.take() {
            self.cooldown_until = time + self.params.cooldown;
            if self.intermediate_targets.last() == Some(&episode.goal) {
                self.intermediate_targets.pop();
            }
        }
    }

    /// Removes the most recently activated virtual obstacle: the guidance layer found that it
    /// closes the last way to the target, so it cannot be the mouth of a trap.
    pub(crate) fn discard_last(&mut self) -> Option<VirtualObstacle> {
        let removed = self.obstacles.pop()?;
        let segments = removed.points.len().saturating_sub(1);
        let keep = self.active_segments.len().saturating_sub(segments);
        self.active_segments.truncate(keep);
        Some(removed)
    }

    fn activate(&mut self, points: Vec<DVec2>) {
        if self.obstacles.len() >= self.params.max_virtual_obstacles {
            return;
        }
        for pair in points.windows(2) {
            self.active_segments.push((pair[0], pair[1]));
        }
        self.obstacles.push(VirtualObstacle {
            points,
            active: true,
        });
    }

    /// Step 4: count steps with a high B_v (the previous step's value) and, when the count is
    /// reached outside an episode and its cooldown, start an episode. `way_ahead` is the reading
    /// of the sonar aimed closest to the target (the pocket's bottom, if any). Returns whether
    /// one started.
    pub(crate) fn consider_trigger(
        &mut self,
        previous_behaviour_value: f64,
        way_ahead: f64,
        position: DVec2,
        final_target: DVec2,
        time: f64,
        body_radius: f64,
    ) -> bool {
        if previous_behaviour_value >= self.params.trigger_behaviour_value {
            self.high_behaviour_steps = self.high_behaviour_steps.saturating_add(1);
        } else {
            self.high_behaviour_steps = 0;
        }
        if self.high_behaviour_steps < self.params.trigger_steps
            || self.episode.is_some()
            || time < self.cooldown_until
        {
            return false;
        }
        self.high_behaviour_steps = 0;
        if way_ahead > self.params.bottom_search_depth {
            self.triggers_without_escape += 1;
            self.cooldown_until = time + self.params.cooldown;
            return false;
        }
        let Some(episode) = self.plan_episode(position, final_target, time, body_radius) else {
            self.triggers_without_escape += 1;
            self.cooldown_until = time + self.params.cooldown;
            return false;
        };
        self.episodes_started += 1;
        if episode.degraded {
            self.episodes_degraded += 1;
        }
        self.intermediate_targets.push(episode.goal);
        self.episode = Some(episode);
        true
    }

    /// Estimates the mouth of the pocket the robot at `origin` is in, and plans G and the
    /// virtual obstacle (paper-spec §5 step 4).
    pub(crate) fn plan_episode(
        &mut self,
        origin: DVec2,
        final_target: DVec2,
        time: f64,
        body_radius: f64,
    ) -> Option<Episode> {
        let into_pocket = (final_target - origin).normalize_or(DVec2::X);
        let left = into_pocket.perp();
        let left_tip = self.side_tip(origin, into_pocket, left, 1.0);
        let right_tip = self.side_tip(origin, into_pocket, left, -1.0);
        let (Some((s_left, t_left)), Some((s_right, t_right))) = (left_tip, right_tip) else {
            return self.fallback_episode(origin, into_pocket, time, body_radius);
        };
        if s_left.min(s_right) < self.params.min_pocket_depth {
            return self.fallback_episode(origin, into_pocket, time, body_radius);
        }
        let tip = |s: f64, t: f64| origin - s * into_pocket + t * left;
        let a = tip(s_left, t_left);
        let b = tip(s_right, t_right);
        let width = a.distance(b);
        if !(self.params.min_mouth..=self.params.max_mouth).contains(&width) {
            return self.fallback_episode(origin, into_pocket, time, body_radius);
        }
        // The robot must lie between the two sides (laterally; the mouth itself may be skewed
        // when one arm reaches farther out than the other).
        if !(t_right < 0.0 && 0.0 < t_left) {
            return self.fallback_episode(origin, into_pocket, time, body_radius);
        }
        let along = (b - a) / width;
        let mut outward = along.perp();
        if (origin - a).dot(outward) > 0.0 {
            outward = -outward;
        }
        let a_far = a - self.params.mouth_extension * along;
        let b_far = b + self.params.mouth_extension * along;
        let inward = -outward;
        let points = vec![
            a_far + self.params.flap_length * inward,
            a_far,
            b_far,
            b_far + self.params.flap_length * inward,
        ];
        let middle = 0.5 * (a + b);
        let clearance = body_radius + self.params.goal_clearance;
        let mut offset = self.params.goal_offset;
        let mut goal = middle + offset * outward;
        while offset < self.params.goal_offset_max && !self.clear_of_hits(goal, clearance) {
            offset = (offset + self.params.goal_offset_step).min(self.params.goal_offset_max);
            goal = middle + offset * outward;
        }
        Some(Episode {
            goal,
            origin,
            mouth: Some(Mouth { a, b, outward }),
            pending: Some(points),
            started_at: time,
            degraded: false,
        })
    }

    /// paper-spec §5's fallback when no valid mouth is found: back off 2 m away from the target,
    /// with no virtual obstacle. We only take a back-off whose straight path keeps clear of every
    /// remembered hit (trying directions fanned out from straight back), and open no episode at
    /// all when none is clear: a back-off into a remembered wall would only pin the robot there.
    fn fallback_episode(
        &self,
        origin: DVec2,
        into_pocket: DVec2,
        time: f64,
        body_radius: f64,
    ) -> Option<Episode> {
        if !self.params.fallback {
            return None;
        }
        let clearance = body_radius + self.params.activation_margin;
        let back = -into_pocket;
        let fan = [0.0f64, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0];
        fan.iter().find_map(|&degrees| {
            let direction = DVec2::from_angle(degrees.to_radians()).rotate(back);
            let goal = origin + self.params.fallback_backoff * direction;
            self.path_clear_of_hits(origin, goal, clearance)
                .then_some(Episode {
                    goal,
                    origin,
                    mouth: None,
                    pending: None,
                    started_at: time,
                    degraded: true,
                })
        })
    }

    fn path_clear_of_hits(&self, from: DVec2, to: DVec2, clearance: f64) -> bool {
        let clearance_squared = clearance * clearance;
        let segment = to - from;
        let length_squared = segment.length_squared().max(f64::MIN_POSITIVE);
        self.hits_in_world.iter().all(|hit| {
            let along = ((*hit - from).dot(segment) / length_squared).clamp(0.0, 1.0);
            hit.distance_squared(from + along * segment) >= clearance_squared
        })
    }

    fn clear_of_hits(&self, point: DVec2, clearance: f64) -> bool {
        let clearance_squared = clearance * clearance;
        self.hits_in_world
            .iter()
            .all(|hit| hit.distance_squared(point) >= clearance_squared)
    }

    /// One side's arm tip as (s_tip, t_tip): s outward from the robot along −u, t toward the
    /// side (`side_sign` +1 left, −1 right). None when the side has no arm beside the robot.
    fn side_tip(
        &mut self,
        origin: DVec2,
        into_pocket: DVec2,
        left: DVec2,
        side_sign: f64,
    ) -> Option<(f64, f64)> {
        let p = self.params;
        self.side_scratch.clear();
        for hit in &self.hits_in_world {
            let relative = *hit - origin;
            let s = -relative.dot(into_pocket);
            let t = relative.dot(left) * side_sign;
            if t > p.axis_gap
                && t <= p.side_band
                && (-p.search_inward..=p.search_depth).contains(&s)
            {
                self.side_scratch.push((s, t));
            }
        }
        self.side_scratch.sort_by(|x, y| x.0.total_cmp(&y.0));
        let first = self.side_scratch.first()?;
        if first.0 > p.side_start {
            return None;
        }
        let mut s_tip = first.0;
        for &(s, _) in &self.side_scratch[1..] {
            if s - s_tip > p.max_gap {
                break;
            }
            s_tip = s;
        }
        let mut lateral: Vec<f64> = self
            .side_scratch
            .iter()
            .filter(|(s, _)| *s >= s_tip - 1.0 && *s <= s_tip)
            .map(|&(_, t)| t)
            .collect();
        lateral.sort_by(f64::total_cmp);
        let median = lateral.get(lateral.len() / 2).copied()?;
        Some((s_tip, median * side_sign))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fills the memory with hits along a U 2 m wide inside, mouth at x = 2, bottom at x = 7,
    /// opening toward −x: the shape of `scenarios/u_trap.ron`.
    fn u_trap_memory(algorithm: &mut VirtualObstacleAlgorithm) {
        let mut x = 2.0;
        while x <= 7.0 {
            algorithm.store_hit(DVec2::new(x, 5.0));
            algorithm.store_hit(DVec2::new(x, 3.0));
            x += 0.05;
        }
        let mut y = 3.0;
        while y <= 5.0 {
            algorithm.store_hit(DVec2::new(7.0, y));
            y += 0.05;
        }
    }

    #[test]
    fn a_u_trap_gets_its_mouth_closed_and_a_goal_outside() {
        let mut algorithm = VirtualObstacleAlgorithm::new(VirtualObstacleParams::default());
        u_trap_memory(&mut algorithm);
        let robot = DVec2::new(6.3, 4.0);
        let target = DVec2::new(10.0, 4.0);
        let episode = algorithm
            .plan_episode(robot, target, 0.0, 0.2)
            .expect("a real pocket");
        assert!(!episode.degraded);
        let mouth = episode.mouth.expect("a mouth");
        // The arm tips are the arms' open ends, 2 m apart.
        assert!(
            (mouth.a - DVec2::new(2.0, 5.0)).length() < 0.1,
            "A = {}",
            mouth.a
        );
        assert!(
            (mouth.b - DVec2::new(2.0, 3.0)).length() < 0.1,
            "B = {}",
            mouth.b
        );
        assert!((mouth.outward - DVec2::NEG_X).length() < 1e-6);
        // G lies outside the mouth, at least the required clearance from every hit.
        assert!(episode.goal.x < 2.0 - 0.9, "G = {}", episode.goal);
        assert!((episode.goal.y - 4.0).abs() < 0.1);
        // The pending obstacle spans the mouth, extended, with flaps into the pocket.
        let points = episode.pending.expect("a pending obstacle");
        assert_eq!(points.len(), 4);
        assert!(points[1].y > 5.1 && points[2].y < 2.9, "{points:?}");
        assert!(
            points[0].x > points[1].x && points[3].x > points[2].x,
            "flaps point inward"
        );
    }

    #[test]
    fn an_abandoned_episode_leaves_no_intermediate_target_behind() {
        let mut algorithm = VirtualObstacleAlgorithm::new(VirtualObstacleParams::default());
        u_trap_memory(&mut algorithm);
        let (robot, target) = (DVec2::new(6.3, 4.0), DVec2::new(10.0, 4.0));
        let trigger = |algorithm: &mut VirtualObstacleAlgorithm, from: f64| {
            (0..5).any(|k| {
                algorithm.consider_trigger(0.9, 0.6, robot, target, from + 0.01 * f64::from(k), 0.2)
            })
        };
        assert!(trigger(&mut algorithm, 0.0));
        let kept = algorithm.episode().map(|e| e.goal).expect("an episode");
        // Left by its mouth: its G stays among the intermediate targets.
        assert_eq!(
            algorithm.update_episode(DVec2::new(1.25, 4.3), 11.0, 0.2),
            Some(EpisodeEnd::LeftPocket)
        );
        assert!(trigger(&mut algorithm, 20.0));
        assert_eq!(algorithm.intermediate_targets().len(), 2);
        algorithm.abandon_episode(20.05);
        assert!(algorithm.episode().is_none());
        assert_eq!(algorithm.intermediate_targets(), &[kept][..]);
        assert_eq!(algorithm.current_target(target), target);
    }

    #[test]
    fn a_flat_wall_is_no_pocket() {
        let mut algorithm = VirtualObstacleAlgorithm::new(VirtualObstacleParams::default());
        let mut y = 2.0;
        while y <= 6.0 {
            algorithm.store_hit(DVec2::new(7.0, y));
            y += 0.05;
        }
        let episode = algorithm.plan_episode(DVec2::new(6.4, 4.0), DVec2::new(10.0, 4.0), 0.0, 0.2);
        assert_eq!(
            episode, None,
            "no arms reach past the robot, and no back-off by default"
        );
    }

    #[test]
    fn an_open_way_ahead_starts_no_episode() {
        let mut algorithm = VirtualObstacleAlgorithm::new(VirtualObstacleParams::default());
        u_trap_memory(&mut algorithm);
        let (robot, target) = (DVec2::new(6.3, 4.0), DVec2::new(10.0, 4.0));
        for step in 0..10 {
            // B_v high, but the sonar toward the target reads 3 m: a gap, not a bottom.
            assert!(!algorithm.consider_trigger(1.0, 3.0, robot, target, step as f64 * 0.01, 0.2));
        }
        assert!(algorithm.episode().is_none());
    }

    #[test]
    fn the_trigger_waits_for_five_high_steps_then_the_episode_ends_outside_the_mouth() {
        let mut algorithm = VirtualObstacleAlgorithm::new(VirtualObstacleParams::default());
        u_trap_memory(&mut algorithm);
        let (robot, target) = (DVec2::new(6.3, 4.0), DVec2::new(10.0, 4.0));
        for step in 0..4 {
            assert!(!algorithm.consider_trigger(0.9, 0.6, robot, target, step as f64 * 0.01, 0.2));
        }
        assert!(algorithm.consider_trigger(0.9, 0.6, robot, target, 0.04, 0.2));
        assert_eq!(
            algorithm.current_target(target),
            algorithm.episode().map(|e| e.goal).unwrap_or(target)
        );
        assert!(
            algorithm.active_segments().is_empty(),
            "pending until the robot is out"
        );
        // Just outside the mouth: the obstacle activates, the episode stays open.
        assert_eq!(
            algorithm.update_episode(DVec2::new(1.65, 4.0), 10.0, 0.2),
            None
        );
        assert_eq!(algorithm.active_count(), 1);
        assert_eq!(algorithm.active_segments().len(), 3);
        // Farther out: the robot has left the local minimum.
        assert_eq!(
            algorithm.update_episode(DVec2::new(1.25, 4.3), 11.0, 0.2),
            Some(EpisodeEnd::LeftPocket)
        );
        assert_eq!(algorithm.current_target(target), target);
        // The cooldown keeps a new trigger off for 2 s.
        for step in 0..6 {
            assert!(!algorithm.consider_trigger(
                0.9,
                0.6,
                robot,
                target,
                11.0 + step as f64 * 0.01,
                0.2
            ));
        }
    }
}
