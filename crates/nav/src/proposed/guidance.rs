//! Intermediate targets from memory: while the straight way to the target is open as far as
//! the robot remembers, the fuzzy controllers steer to the target itself, exactly as in the
//! paper. Once a remembered obstacle closes it, a route is planned through the memory and the
//! controllers steer to a point a short way along it, which keeps moving ahead as the robot
//! follows. This is the paper's intermediate target, found from the whole hit memory rather
//! than from the mouth of one pocket, so wide, nested and hooked traps, dead-end corridors and
//! walls with a doorway off the straight line are left the way a person would leave them.

use glam::DVec2;

use crate::memory::{Cell, Evidence, MemoryParams, OccupancyMemory};
use crate::planner::{Planner, PlannerParams, Route};
use fuzzynav_sim::{Pose, SonarReadings, SonarRing};

/// The constants of the guidance layer (m, s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceParams {
    pub memory: MemoryParams,
    pub planner: PlannerParams,
    /// The intermediate target lies at most this far along the route. Short enough that the
    /// sensing cap min(d_th, d_it) keeps the sides of a doorway from counting as obstacles
    /// before the robot is in it; long enough to smooth the grid's staircase.
    pub(crate) lookahead: f64,
    /// Nearer than this to the lookahead point, the route is followed to its next point.
    pub(crate) min_lookahead: f64,
    /// A route is planned again at most this often (s) unless memory closed it.
    pub(crate) replan_period: f64,
    /// A robot this far from its route has left it: plan again.
    pub(crate) off_route: f64,
    /// A robot that has stayed within `stuck_radius` of one point for `stuck_time` (s) while
    /// the way on looked open cannot pass where memory says it can (a gap too tight for the
    /// sonar-guided body, a doorway approached at a bad angle): the tightest point of the way
    /// ahead, within `stuck_lookahead`, is closed with a virtual obstacle `closure_width` wide.
    pub(crate) stuck_radius: f64,
    pub(crate) stuck_time: f64,
    pub(crate) stuck_lookahead: f64,
    pub(crate) closure_width: f64,
    /// A route planned anew replaces the one being followed only when it costs less than
    /// this share of what is left of the old one.
    pub(crate) switch_factor: f64,
    /// What a periodic switch to a way starting behind the robot must save on top (m), while
    /// the way being followed leads on ahead.
    pub(crate) turn_penalty: f64,
    /// The target is steered to directly only while the straight way to it keeps off every
    /// remembered obstacle by about 0.3 m (proximity at most this; past the first 0.5 m,
    /// which the robot's own surroundings decide). Nearer passes go by the route, which runs
    /// through the middle of a doorway rather than at its edge.
    pub(crate) direct_max_proximity: u16,
}

impl Default for GuidanceParams {
    fn default() -> Self {
        Self {
            memory: MemoryParams::default(),
            planner: PlannerParams::default(),
            lookahead: 1.2,
            min_lookahead: 0.5,
            replan_period: 1.0,
            off_route: 0.8,
            switch_factor: 0.8,
            turn_penalty: 2.0,
            stuck_radius: 1.0,
            stuck_time: 15.0,
            stuck_lookahead: 3.0,
            closure_width: 1.0,
            direct_max_proximity: 12,
        }
    }
}

/// Between scans the lookahead point is searched for again once the robot moved this far (m).
const LOOKAHEAD_MOVE: f64 = 0.03;

/// Where the guidance layer sends the robot now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Heading {
    /// The way to the final target is open in memory.
    Direct,
    /// Following a planned route; the point is the intermediate target.
    Route(DVec2),
    /// Memory closes every way (or the robot left the grid): steer to the target and let the
    /// reactive behaviours work, as the paper's robot would.
    NoRoute,
}

/// The memory, the planner and the route being followed.
#[derive(Debug, Clone)]
pub struct Guidance {
    params: GuidanceParams,
    memory: Option<OccupancyMemory>,
    planner: Planner,
    route: Option<Route>,
    /// Index of the route point nearest the robot at the last check.
    progress: usize,
    planned_at: f64,
    heading: Heading,
    plans: u32,
    /// The memory revision the route was last planned or checked against: with nothing new
    /// remembered, the periodic search for a better route is skipped.
    checked_revision: u64,
    /// Where the lookahead point was last searched for.
    lookahead_from: Option<DVec2>,
    /// Where and when the robot last left the stuck radius.
    anchor: Option<(DVec2, f64)>,
    /// What the last search that found no route was run on (see [`search_key`]).
    found_none: Option<SearchKey>,
    /// Passages closed because the robot could not pass them: the segment, and the evidence
    /// its cells had before, so they can be reopened when memory closes every other way.
    closures: Vec<Closure>,
}

/// A passage memory called open that the robot failed to pass, closed by the guidance layer.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Closure {
    /// The closing segment across the way (m, world frame).
    pub segment: [DVec2; 2],
    restore: Vec<(DVec2, Evidence)>,
}

impl Guidance {
    /// A guidance layer with nothing remembered yet.
    pub fn new(params: GuidanceParams) -> Self {
        Self {
            params,
            memory: None,
            planner: Planner::new(params.planner),
            route: None,
            progress: 0,
            planned_at: f64::NEG_INFINITY,
            heading: Heading::Direct,
            plans: 0,
            checked_revision: u64::MAX,
            lookahead_from: None,
            anchor: None,
            found_none: None,
            closures: Vec::new(),
        }
    }

    /// The memory grid, once the first reading arrived.
    pub fn memory(&self) -> Option<&OccupancyMemory> {
        self.memory.as_ref()
    }

    /// What the layer decided at the last step.
    pub fn heading(&self) -> Heading {
        self.heading
    }

    /// What is left of the route being followed, from the robot on (empty when the robot
    /// steers straight to the target).
    pub fn route_ahead(&self) -> &[DVec2] {
        match (self.heading, self.route.as_ref()) {
            (Heading::Route(_), Some(route)) => route.points_from(self.progress),
            _ => &[],
        }
    }

    /// Routes planned so far.
    pub fn plans(&self) -> u32 {
        self.plans
    }

    /// Closes the tightest point of `way` (points ahead of the robot, nearest first) within
    /// the stuck lookahead; false when nothing on it is near a remembered obstacle.
    fn close_bottleneck(&mut self, position: DVec2, way: &[DVec2]) -> bool {
        let Some(memory) = self.memory.as_mut() else {
            return false;
        };
        let mut tightest: Option<(u16, usize)> = None;
        for (k, &point) in way.iter().enumerate() {
            if point.distance(position) > self.params.stuck_lookahead {
                break;
            }
            let proximity = memory.proximity(memory.cell_of(point));
            if proximity > 0 && tightest.is_none_or(|(best, _)| proximity > best) {
                tightest = Some((proximity, k));
            }
        }
        let Some((_, k)) = tightest else {
            return false;
        };
        let before = way[k.saturating_sub(1)];
        let after = way[(k + 1).min(way.len() - 1)];
        let along = (after - before).normalize_or(DVec2::X);
        let half = 0.5 * self.params.closure_width * along.perp();
        let segment = [way[k] - half, way[k] + half];
        let step = 0.5 * memory.params().cell;
        let samples = (self.params.closure_width / step).ceil() as usize;
        let mut restore = Vec::with_capacity(samples + 1);
        for s in 0..=samples {
            let point = segment[0].lerp(segment[1], s as f64 / samples as f64);
            if let Some(value) = memory.evidence_at(point) {
                restore.push((point, value));
            }
            memory.mark_occupied(point);
        }
        self.closures.push(Closure { segment, restore });
        true
    }

    /// Reopens every closed passage (memory closed every other way).
    fn reopen_all(&mut self) {
        let Some(memory) = self.memory.as_mut() else {
            return;
        };
        for closure in self.closures.drain(..).rev() {
            for &(point, value) in closure.restore.iter().rev() {
                memory.restore_evidence(point, value);
            }
        }
    }

    /// The stuck rule (see [`GuidanceParams::stuck_time`]); true when it closed a passage.
    fn check_stuck(&mut self, position: DVec2, time: f64, target: DVec2) -> bool {
        let Some((anchor, since)) = self.anchor else {
            self.anchor = Some((position, time));
            return false;
        };
        if anchor.distance(position) > self.params.stuck_radius {
            self.anchor = Some((position, time));
            return false;
        }
        if time - since < self.params.stuck_time {
            return false;
        }
        self.anchor = Some((position, time));
        let ahead = self.route_ahead();
        let way: Vec<DVec2> = if ahead.is_empty() {
            let samples = (position.distance(target) / 0.1).ceil().max(1.0) as usize;
            (0..=samples)
                .map(|s| position.lerp(target, s as f64 / samples as f64))
                .collect()
        } else {
            ahead.to_vec()
        };
        self.close_bottleneck(position, &way)
    }

    /// Marks a virtual obstacle's polyline in memory, so routes respect it like a wall.
    pub(crate) fn remember_virtual_obstacle(&mut self, points: &[DVec2]) {
        let Some(memory) = self.memory.as_mut() else {
            return;
        };
        let step = 0.5 * memory.params().cell;
        for pair in points.windows(2) {
            let samples = (pair[0].distance(pair[1]) / step).ceil().max(1.0) as usize;
            for s in 0..=samples {
                memory.mark_occupied(pair[0].lerp(pair[1], s as f64 / samples as f64));
            }
        }
    }

    /// The cost of the cheapest way memory leaves from `from` to `to`: `None` when there is
    /// none, `Some(0)` before the first reading.
    pub(crate) fn route_cost(&mut self, from: DVec2, to: DVec2) -> Option<f64> {
        match self.memory.as_ref() {
            Some(memory) => self.planner.plan(memory, from, to).map(|route| route.cost),
            None => Some(0.0),
        }
    }

    /// Folds this step's readings into memory and decides where to steer.
    pub fn update(
        &mut self,
        pose: Pose,
        time: f64,
        target: DVec2,
        readings: &SonarReadings,
        sonar: &SonarRing,
    ) -> Heading {
        let memory = self
            .memory
            .get_or_insert_with(|| OccupancyMemory::new(self.params.memory, pose.position, target));
        let observed = memory.observe(pose, time, readings, sonar);
        if !observed {
            // Between scans only the lookahead point moves on, once the robot has moved a
            // little (it is a line-of-sight search along the route).
            let moved = self
                .lookahead_from
                .is_none_or(|from| from.distance(pose.position) >= LOOKAHEAD_MOVE);
            if let (Heading::Route(_), Some(route), true) =
                (self.heading, self.route.as_ref(), moved)
            {
                self.lookahead_from = Some(pose.position);
                self.heading = Heading::Route(lookahead_point(
                    memory,
                    route,
                    &mut self.progress,
                    pose.position,
                    &self.params,
                ));
            }
            return self.heading;
        }
        let position = pose.position;
        if !memory.contains(memory.cell_of(position)) {
            self.heading = Heading::NoRoute;
            return self.heading;
        }
        if self.check_stuck(position, time, target) {
            self.route = None;
        }
        let Some(memory) = self.memory.as_ref() else {
            return self.heading;
        };
        if memory.segment_open(position, target, self.params.direct_max_proximity) {
            self.route = None;
            self.heading = Heading::Direct;
            return self.heading;
        }
        let usable = self.route.as_ref().is_some_and(|route| {
            route
                .points
                .last()
                .is_some_and(|end| end.distance(target) < 0.05)
                && (route.revision == memory.revision()
                    || route_still_open(memory, route, self.progress))
                && distance_to_route(route, self.progress, position) < self.params.off_route
        });
        if !usable {
            // The same search on the same memory found no way a moment ago, and would again:
            // over a large window a failed search visits every cell the robot could reach,
            // and with an unreachable target it ran at every scan.
            let repeat = self.route.is_none()
                && self.found_none == Some(search_key(memory, position, target));
            if !repeat {
                self.planned_at = time;
                self.checked_revision = memory.revision();
                self.plans += 1;
                self.route = self.planner.plan(memory, position, target);
                if self.route.is_none() && !self.closures.is_empty() {
                    self.reopen_all();
                    if let Some(memory) = self.memory.as_ref() {
                        self.route = self.planner.plan(memory, position, target);
                    }
                }
                // Keyed after the search: reopening closures changes memory.
                self.found_none = match (self.route.as_ref(), self.memory.as_ref()) {
                    (None, Some(memory)) => Some(search_key(memory, position, target)),
                    _ => None,
                };
                self.progress = 0;
            }
        } else if time - self.planned_at >= self.params.replan_period
            && memory.revision() != self.checked_revision
        {
            self.checked_revision = memory.revision();
            // Memory has grown since: look for a better way, but only switch to one that is
            // clearly cheaper than what is left of this one, so the echo noise of a pole
            // field does not flip the robot between two ways round every second.
            self.planned_at = time;
            if let Some(current) = self.route.as_ref() {
                let remaining = remaining_cost(
                    memory,
                    self.planner.params(),
                    current,
                    self.progress,
                    position,
                );
                let bound = self.params.switch_factor * remaining;
                // Only a clearly cheaper way is taken, so the search stops once none can be.
                // A way that starts behind the robot while the current one leads on must be
                // cheaper by a turn on the spot as well: among poles, memory changes with every
                // scan, and better-looking ways behind turned the robot round 16 times in 100 s.
                let ahead = |route: &Route, from: usize| {
                    leading_direction(route, from, position)
                        .is_none_or(|d| d.dot(pose.direction()) > 0.0)
                };
                let current_ahead = ahead(current, self.progress);
                if let Some(candidate) = self.planner.plan_below(memory, position, target, bound)
                    && candidate.cost
                        + if current_ahead && !ahead(&candidate, 0) {
                            self.params.turn_penalty
                        } else {
                            0.0
                        }
                        < bound
                {
                    self.plans += 1;
                    self.route = Some(candidate);
                    self.progress = 0;
                }
            }
        }
        let Some(memory) = self.memory.as_ref() else {
            return self.heading;
        };
        self.heading = match self.route.as_ref() {
            Some(route) => Heading::Route(lookahead_point(
                memory,
                route,
                &mut self.progress,
                position,
                &self.params,
            )),
            None => Heading::NoRoute,
        };
        self.heading
    }
}

/// Everything whether a route exists depends on: memory's occupied cells (its revision) and
/// placed ones (its placements), the start cell and the goal cell.
type SearchKey = (u64, u64, Cell, Cell);

/// The [`SearchKey`] of a search from `from` to `to` on `memory` now.
fn search_key(memory: &OccupancyMemory, from: DVec2, to: DVec2) -> SearchKey {
    (
        memory.revision(),
        memory.placements(),
        memory.cell_of(from),
        memory.cell_of(to),
    )
}

/// What is left of a route from the robot on, priced as the planner prices a step now.
fn remaining_cost(
    memory: &OccupancyMemory,
    params: &PlannerParams,
    route: &Route,
    progress: usize,
    position: DVec2,
) -> f64 {
    let mut previous = position;
    let mut previous_occupied = memory.is_occupied(memory.cell_of(position));
    let mut cost = 0.0;
    for &point in route.points_from(progress) {
        let cell = memory.cell_of(point);
        cost += previous.distance(point) * params.cost_per_metre(memory, cell);
        if memory.is_blocked(cell) {
            cost += params.hard_cost;
        }
        let occupied = memory.is_occupied(cell);
        if occupied && !previous_occupied {
            cost += params.crossing_cost(memory.is_surface(cell));
        }
        previous = point;
        previous_occupied = occupied;
    }
    cost
}

/// Whether no point of the route ahead of `from` has become occupied (a route may cross an
/// occupied cell that is not placed, when it was planned so; see
/// [`OccupancyMemory::is_placed`]).
fn route_still_open(memory: &OccupancyMemory, route: &Route, from: usize) -> bool {
    let from = from.min(route.points.len() - 1);
    route.points[from..]
        .iter()
        .zip(&route.crossed[from..])
        .all(|(&p, &crossed)| {
            let cell = memory.cell_of(p);
            !memory.is_occupied(cell) || (crossed && !memory.is_impassable(cell))
        })
}

/// How far along a route (m) the direction it starts in is judged: past the grid's first
/// staircase step, well short of a turn round a pole.
const LEADING_DISTANCE: f64 = 0.6;

/// The direction from the robot to the first point of the route at least
/// [`LEADING_DISTANCE`] away (from `progress` on): which way following it starts.
fn leading_direction(route: &Route, progress: usize, position: DVec2) -> Option<DVec2> {
    route
        .points_from(progress)
        .iter()
        .find(|p| p.distance(position) >= LEADING_DISTANCE)
        .map(|p| (*p - position).normalize_or_zero())
}

fn distance_to_route(route: &Route, progress: usize, position: DVec2) -> f64 {
    route
        .points_from(progress)
        .iter()
        .take(12)
        .map(|p| p.distance(position))
        .fold(f64::INFINITY, f64::min)
}

/// The farthest route point within the lookahead that the robot could drive to in a straight
/// line, as far as it remembers.
fn lookahead_point(
    memory: &OccupancyMemory,
    route: &Route,
    progress: &mut usize,
    position: DVec2,
    params: &GuidanceParams,
) -> DVec2 {
    let points = &route.points;
    let last = points.len() - 1;
    // Advance the progress marker to the nearest point among the next few.
    let window = (*progress..=(*progress + 15).min(last))
        .min_by(|&a, &b| {
            points[a]
                .distance_squared(position)
                .total_cmp(&points[b].distance_squared(position))
        })
        .unwrap_or(*progress);
    *progress = window.max(*progress);
    // The farthest point within the lookahead with no remembered obstacle on the way, but at
    // least the first point past the minimum lookahead (whatever lies between), so the target
    // never sits on top of the robot: the motion rules for a near target only creep.
    let mut chosen = None;
    for &point in &points[*progress..] {
        let d = point.distance(position);
        if d < params.min_lookahead {
            continue;
        }
        if d > params.lookahead {
            chosen = chosen.or(Some(point));
            break;
        }
        if chosen.is_some() && !memory.sight_clear(position, point) {
            break;
        }
        chosen = Some(point);
    }
    chosen.unwrap_or(points[last])
}
