//! Routes through what the robot remembers: A* over the evidence grid, with every cell the
//! robot has not seen taken as free (the free-space assumption of D* and TangentBug). The
//! route is only ever a source of *intermediate targets* for the fuzzy controllers; it never
//! drives the wheels. Because a dead end, once seen, is remembered, a route never leads back
//! into it: the robot leaves a trap by the way it came in, whatever the trap's shape.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::DVec2;

use super::memory::{Cell, OccupancyMemory};

/// The constants of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerParams {
    /// Extra cost per metre for each unit of proximity (see `MemoryParams::soft_radius`): at
    /// 0.03, a cell next to a wall (proximity ≈ 20–30) costs about twice a free one, so routes
    /// run through the middle of gaps without detours around every pole.
    pub(crate) proximity_cost: f64,
    /// Extra cost (m) of entering a cell within the hard radius of an obstacle but not on it:
    /// allowed, so that a robot already there can leave and a passage the grid rounds shut is
    /// still tried, but only when nothing else is open. A hole an echo left in a wall costs
    /// this alone, so at 3 m routes probed every pocket of a comb through such holes.
    pub(crate) hard_cost: f64,
    /// Cost factor of a cell no reading has covered yet. Above 1, a route prefers the way
    /// the robot has seen open to an equally short guess through unseen space, so it probes
    /// fewer pockets on the way along a comb or a wall of dead ends; the heuristic stays
    /// admissible because seen cells still cost 1.
    pub(crate) unknown_cost: f64,
    /// Extra cost (m) of entering an occupied cell whose obstacle is not placed (see
    /// `OccupancyMemory::is_placed`) and that no surface echo raised: such a cell may be the
    /// guess of a small thing's arc, so a route may cross it where the way round is longer by
    /// more than this and the hard cost together.
    pub(crate) unplaced_cost: f64,
    /// The same for an unplaced cell of a surface (`OccupancyMemory::is_surface`): 4 m, with
    /// the hard cost 10 m, so a route tries a wall seen from one side only when the way round
    /// is much longer.
    pub(crate) surface_cost: f64,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            proximity_cost: 0.03,
            hard_cost: 6.0,
            unknown_cost: 1.3,
            unplaced_cost: 1.0,
            surface_cost: 4.0,
        }
    }
}

impl PlannerParams {
    /// What a metre through `cell` costs: 1, or `unknown_cost` for a cell no reading has
    /// covered, plus the proximity term. The search and the re-pricing of a route being
    /// followed (`guidance`) both use it, so the two compare like with like.
    pub(crate) fn cost_per_metre(&self, memory: &OccupancyMemory, cell: Cell) -> f64 {
        let unknown = if memory.is_unknown(cell) {
            self.unknown_cost
        } else {
            1.0
        };
        unknown + self.proximity_cost * f64::from(memory.proximity(cell))
    }

    /// What entering an unplaced occupied cell costs on top of the hard cost: a surface's
    /// cell costs more than a small thing's arc (see `surface_cost`).
    pub(crate) fn crossing_cost(&self, surface: bool) -> f64 {
        if surface {
            self.surface_cost
        } else {
            self.unplaced_cost
        }
    }
}

/// A route from the robot to the target, as world points (cell centres), start first.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Route {
    pub points: Vec<DVec2>,
    /// The grid revision it was planned on.
    pub revision: u64,
    /// Its cost (m, proximity included).
    pub cost: f64,
    /// Per point: whether it lay in an occupied cell when the route was planned (a cell
    /// whose obstacle is not placed, which the route crosses on purpose).
    pub(crate) crossed: Vec<bool>,
}

impl Route {
    /// The points from `progress` on, the last one at least (a route always has one): what is
    /// left of it once the robot has followed it that far.
    pub(crate) fn points_from(&self, progress: usize) -> &[DVec2] {
        &self.points[progress.min(self.points.len() - 1)..]
    }
}

/// A* search state, kept between searches so nothing is allocated per plan.
#[derive(Debug, Clone, Default)]
pub(crate) struct Planner {
    params: PlannerParams,
    /// One record per cell: a search touches a cell's cost, parent and stamps together, and
    /// over a 40 × 40 m window four separate arrays missed the cache four times.
    cells: Vec<SearchCell>,
    generation: u32,
    /// Open cells as `priority << 32 | cell`: ordered exactly as the pair (priority, cell),
    /// but compared in one step (the pair's compare was a twelfth of a step's time).
    heap: BinaryHeap<Reverse<u128>>,
}

/// A heap entry for a cell at a priority (ties go to the lower cell index).
fn entry(priority: u64, cell: u32) -> Reverse<u128> {
    Reverse(u128::from(priority) << 32 | u128::from(cell))
}

/// What a search knows of one cell; the stamps say which search it was.
#[derive(Debug, Clone, Copy, Default)]
struct SearchCell {
    cost: f64,
    parent: u32,
    /// Reached in this search (`cost` and `parent` are valid).
    visit: u32,
    /// Expanded in this search.
    closed: u32,
}

const NEIGHBOURS: [(i32, i32, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

impl Planner {
    /// A planner with the given constants.
    pub fn new(params: PlannerParams) -> Self {
        Self {
            params,
            ..Self::default()
        }
    }

    /// The constants in use.
    pub fn params(&self) -> &PlannerParams {
        &self.params
    }

    /// The cheapest route from `from` to `to` through cells not known occupied, or `None` when
    /// the memory closes every way. The search has no budget of its own: each cell is expanded
    /// at most once, so memory's grid (which it caps) bounds it. A
    /// fixed budget of 60,000 cells (2,400 m² of grid) failed on a 120 × 100 m floor
    /// plan: the robot drove with no route at all and searched again, in vain, at every
    /// scan.
    pub fn plan(&mut self, memory: &OccupancyMemory, from: DVec2, to: DVec2) -> Option<Route> {
        self.search(memory, from, to, None)
    }

    /// [`Planner::plan`] when only a route cheaper than `bound` would be used: `None` as soon
    /// as none can be. A* takes cells in order of g + h, which never decreases along the
    /// search (the straight-line heuristic is consistent: a metre costs at least 1), so once
    /// the cheapest open cell lies beyond the bound, so does every route still to be found.
    /// Any route cheaper than the bound is found exactly as `plan` finds it. The check allows
    /// two micrometres for the rounding of the keys.
    pub(crate) fn plan_below(
        &mut self,
        memory: &OccupancyMemory,
        from: DVec2,
        to: DVec2,
        bound: f64,
    ) -> Option<Route> {
        self.search(memory, from, to, Some(bound))
    }

    fn search(
        &mut self,
        memory: &OccupancyMemory,
        from: DVec2,
        to: DVec2,
        bound: Option<f64>,
    ) -> Option<Route> {
        let (width, height) = memory.size();
        let count = (width * height) as usize;
        if self.cells.len() != count {
            self.cells = vec![SearchCell::default(); count];
            self.generation = 0;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.cells.fill(SearchCell::default());
            self.generation = 1;
        }
        let start = memory.cell_of(from);
        let goal = memory.cell_of(to);
        if !memory.contains(start) || !memory.contains(goal) {
            return None;
        }
        let index = |c: Cell| (c.1 * width + c.0) as u32;
        let cell_of = |i: u32| ((i as i32) % width, (i as i32) / width);
        let cell_size = memory.params().cell;
        let heuristic = |c: Cell| {
            let (dx, dy) = (f64::from(c.0 - goal.0), f64::from(c.1 - goal.1));
            (dx * dx + dy * dy).sqrt() * cell_size
        };
        let key = |f: f64| (f * 1e6) as u64;
        let generation = self.generation;
        let layers = memory.layers();
        self.heap.clear();
        let s = index(start);
        self.cells[s as usize].cost = 0.0;
        self.cells[s as usize].parent = s;
        self.cells[s as usize].visit = generation;
        self.heap.push(entry(key(heuristic(start)), s));
        let goal_index = index(goal);
        let beyond = bound
            .filter(|b| b.is_finite() && *b >= 0.0)
            .map(|b| key(b).saturating_add(2));
        while let Some(Reverse(open)) = self.heap.pop() {
            if beyond.is_some_and(|beyond| (open >> 32) as u64 > beyond) {
                return None;
            }
            let current = open as u32;
            let ci = current as usize;
            if self.cells[ci].closed == generation {
                continue;
            }
            self.cells[ci].closed = generation;
            if current == goal_index {
                return Some(self.route(memory, s, goal_index, &cell_of, from, to));
            }
            let c = cell_of(current);
            let current_blocked = layers.occupied[ci] || layers.hard[ci] > 0;
            for (dx, dy, length) in NEIGHBOURS {
                let n = (c.0 + dx, c.1 + dy);
                if n.0 < 0 || n.1 < 0 || n.0 >= width || n.1 >= height {
                    continue;
                }
                let ni = index(n);
                let nu = ni as usize;
                if layers.occupied[nu]
                    && n != goal
                    && (layers.placed[nu] || memory.is_impassable(n))
                {
                    continue;
                }
                // No corner cutting past an occupied cell (both corners are inside the grid),
                // placed or not: a ring of arcs is crossed through a cell, at its price.
                if dx != 0
                    && dy != 0
                    && (layers.occupied[index((c.0 + dx, c.1)) as usize]
                        || layers.occupied[index((c.0, c.1 + dy)) as usize])
                {
                    continue;
                }
                if self.cells[nu].closed == generation {
                    continue;
                }
                // `PlannerParams::cost_per_metre`, from the layers.
                let unknown = if layers.evidence[nu] == 0.0 {
                    self.params.unknown_cost
                } else {
                    1.0
                };
                let per_metre = unknown + self.params.proximity_cost * f64::from(layers.soft[nu]);
                let mut step = length * cell_size * per_metre;
                if (layers.occupied[nu] || layers.hard[nu] > 0) && !current_blocked {
                    step += self.params.hard_cost;
                }
                if layers.occupied[nu] && !layers.occupied[ci] {
                    step += self.params.crossing_cost(layers.surface[nu]);
                }
                let candidate = self.cells[ci].cost + step;
                let cell = &mut self.cells[nu];
                if cell.visit != generation || candidate < cell.cost {
                    cell.visit = generation;
                    cell.cost = candidate;
                    cell.parent = current;
                    self.heap.push(entry(key(candidate + heuristic(n)), ni));
                }
            }
        }
        None
    }

    fn route(
        &self,
        memory: &OccupancyMemory,
        start: u32,
        goal: u32,
        cell_of: &impl Fn(u32) -> Cell,
        from: DVec2,
        to: DVec2,
    ) -> Route {
        let mut cells = vec![goal];
        let mut at = goal;
        while at != start {
            at = self.cells[at as usize].parent;
            cells.push(at);
        }
        cells.reverse();
        let mut points: Vec<DVec2> = cells
            .iter()
            .map(|&i| memory.center_of(cell_of(i)))
            .collect();
        points[0] = from;
        if let Some(last) = points.last_mut() {
            *last = to;
        }
        let crossed = points
            .iter()
            .map(|&p| memory.is_occupied(memory.cell_of(p)))
            .collect();
        Route {
            points,
            revision: memory.revision(),
            cost: self.cells[goal as usize].cost,
            crossed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::memory::MemoryParams;

    #[test]
    fn a_route_goes_round_a_remembered_wall() {
        let mut memory =
            OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::new(6.0, 0.0));
        for k in -15..=15 {
            memory.mark_occupied(DVec2::new(3.0, 0.1 * f64::from(k)));
        }
        let mut planner = Planner::new(PlannerParams::default());
        let route = planner
            .plan(&memory, DVec2::ZERO, DVec2::new(6.0, 0.0))
            .expect("a way round");
        let widest = route.points.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
        assert!(widest > 1.5, "the route passes the wall's end: {widest}");
        for pair in route.points.windows(2) {
            assert!(!memory.is_occupied(memory.cell_of(pair[1])));
        }
    }

    #[test]
    fn a_route_crosses_a_ring_no_echo_placed_but_never_a_placed_wall() {
        let target = DVec2::new(6.0, 0.0);
        let ring = |memory: &mut OccupancyMemory, placed: bool| {
            for k in 0..120 {
                let point = 1.5 * DVec2::from_angle(f64::from(k) * std::f64::consts::TAU / 120.0);
                if placed {
                    memory.mark_occupied(point);
                } else {
                    memory.mark_unplaced(point);
                }
            }
        };
        let mut planner = Planner::new(PlannerParams::default());
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, target);
        ring(&mut memory, false);
        let route = planner
            .plan(&memory, DVec2::ZERO, target)
            .expect("across the ring");
        assert!(
            route.crossed.iter().any(|&c| c),
            "the route crosses the ring"
        );
        let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, target);
        ring(&mut memory, true);
        assert!(planner.plan(&memory, DVec2::ZERO, target).is_none());
    }

    #[test]
    fn a_route_crosses_a_small_things_arc_sooner_than_a_surface_seen_from_one_side() {
        let target = DVec2::new(6.0, 0.0);
        // A wall 10 m long across the way, its cells occupied but not placed: the way round
        // its end costs more than crossing a small thing's arc (7 m with the hard cost) and
        // less than crossing a surface (10 m).
        let wall = |surface: bool| {
            let mut memory = OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, target);
            for k in -50..=50 {
                let point = DVec2::new(3.0, 0.1 * f64::from(k));
                if surface {
                    memory.mark_unplaced_surface(point);
                } else {
                    memory.mark_unplaced(point);
                }
            }
            memory
        };
        let mut planner = Planner::new(PlannerParams::default());
        let arcs = planner
            .plan(&wall(false), DVec2::ZERO, target)
            .expect("a way");
        assert!(
            arcs.crossed.iter().any(|&c| c),
            "the arcs of small things are crossed"
        );
        let surface = wall(true);
        let round = planner.plan(&surface, DVec2::ZERO, target).expect("a way");
        assert!(
            !round.crossed.iter().any(|&c| c),
            "a surface is not crossed when the way round costs less than its price"
        );
        let widest = round.points.iter().map(|p| p.y.abs()).fold(0.0, f64::max);
        assert!(widest > 4.9, "the route passes the wall's end: {widest}");
    }

    #[test]
    fn a_bounded_search_finds_the_same_route_or_none_when_none_is_cheaper() {
        let mut memory =
            OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::new(6.0, 0.0));
        for k in -15..=15 {
            memory.mark_occupied(DVec2::new(3.0, 0.1 * f64::from(k)));
        }
        let (from, to) = (DVec2::ZERO, DVec2::new(6.0, 0.0));
        let mut planner = Planner::new(PlannerParams::default());
        let full = planner.plan(&memory, from, to).expect("a way round");
        let above = planner.plan_below(&memory, from, to, full.cost + 1e-3);
        assert_eq!(above.as_ref(), Some(&full));
        // Just at the cost the route is still found (the keys' rounding is allowed for) ...
        assert_eq!(
            planner.plan_below(&memory, from, to, full.cost).as_ref(),
            Some(&full)
        );
        // ... and below it the search gives up, as early as the straight line tells it to.
        assert!(
            planner
                .plan_below(&memory, from, to, 0.9 * full.cost)
                .is_none()
        );
        assert!(planner.plan_below(&memory, from, to, 5.0).is_none());
    }

    #[test]
    fn a_route_is_found_across_a_large_floor_plan() {
        // 110 x 90 m between the corners (a grid of 650 x 550 cells with the margin), and a
        // wall across nearly all of it: the way round runs about 170 m, and the search covers
        // far more than any fixed budget of the old kind (60,000 cells) would allow.
        let (from, to) = (DVec2::new(5.0, 5.0), DVec2::new(115.0, 95.0));
        let mut memory = OccupancyMemory::new(MemoryParams::default(), from, to);
        for k in 0..=1100 {
            memory.mark_occupied(DVec2::new(-5.0 + 0.1 * f64::from(k), 50.0));
        }
        let mut planner = Planner::new(PlannerParams::default());
        let route = planner
            .plan(&memory, from, to)
            .expect("a way round the wall");
        let rightmost = route.points.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        assert!(
            rightmost > 105.0,
            "the route passes the wall's end: {rightmost}"
        );
        let length: f64 = route.points.windows(2).map(|w| w[0].distance(w[1])).sum();
        assert!(length > 150.0 && length < 200.0, "{length}");
    }

    #[test]
    fn a_closed_box_has_no_route() {
        let mut memory =
            OccupancyMemory::new(MemoryParams::default(), DVec2::ZERO, DVec2::new(6.0, 0.0));
        for k in 0..=40 {
            let t = f64::from(k) / 40.0 * std::f64::consts::TAU;
            for r in [1.0, 1.1] {
                memory.mark_occupied(DVec2::new(6.0, 0.0) + r * DVec2::from_angle(t));
            }
        }
        let mut planner = Planner::new(PlannerParams::default());
        assert!(
            planner
                .plan(&memory, DVec2::ZERO, DVec2::new(6.0, 0.0))
                .is_none()
        );
    }
}
