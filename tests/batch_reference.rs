//! The shortest-path reference against an independent method: Dijkstra on a fine 8-connected
//! grid over the cells whose disc is clear (the simulation's own `World::distance_to_obstacles`).
//! An 8-connected grid path overestimates the Euclidean optimum by at most 1/cos(22.5°) ≈ 8.24 %,
//! and the reference is an upper bound within 0.4 % of its arcs, so the two must bracket each
//! other within those factors (plus the snapping of start and target to cell centres).

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::path::Path;

use fuzzynav::generate::families::{Family, generate_family_level};
use fuzzynav::generate::{GeneratorParams, generate};
use fuzzynav::scenario::Scenario;
use fuzzynav::shortest_path::{ReferenceOptions, scenario_shortest_path};
use fuzzynav::sim::{DVec2, World};

/// Cell size of the grid (m).
const CELL: f64 = 0.025;

/// Shortest 8-connected grid path (m) for the scenario's disc, or `None` when the grid finds
/// none. Start and target go to their cell centres; the snapping is added back as straight
/// pieces.
fn grid_length(s: &Scenario) -> Option<f64> {
    let config = s.simulation_config();
    let r = config.robot.body_radius;
    let world = World::new(config.arena, config.obstacles.clone());
    let (min, max) = (config.arena.min, config.arena.max);
    let (nx, ny) = (
        ((max.x - min.x) / CELL) as usize,
        ((max.y - min.y) / CELL) as usize,
    );
    let center =
        |i: usize, j: usize| min + DVec2::new((i as f64 + 0.5) * CELL, (j as f64 + 0.5) * CELL);
    let free: Vec<bool> = (0..nx * ny)
        .map(|k| world.distance_to_obstacles(center(k % nx, k / nx)).0 >= r)
        .collect();
    let cell_of = |p: DVec2| {
        let i = (((p.x - min.x) / CELL) as usize).min(nx - 1);
        let j = (((p.y - min.y) / CELL) as usize).min(ny - 1);
        (i, j)
    };
    let (si, sj) = cell_of(config.start.position);
    let (ti, tj) = cell_of(config.target);
    let (start, goal) = (sj * nx + si, tj * nx + ti);
    if !free[start] || !free[goal] {
        return None;
    }
    // Integer costs: 1000 per straight step, 1414 per diagonal.
    let mut best = vec![u64::MAX; nx * ny];
    let mut heap = BinaryHeap::new();
    best[start] = 0;
    heap.push(Reverse((0u64, start)));
    while let Some(Reverse((cost, k))) = heap.pop() {
        if cost > best[k] {
            continue;
        }
        if k == goal {
            break;
        }
        let (i, j) = ((k % nx) as i64, (k / nx) as i64);
        for (di, dj, step) in [
            (1, 0, 1000),
            (-1, 0, 1000),
            (0, 1, 1000),
            (0, -1, 1000),
            (1, 1, 1414),
            (1, -1, 1414),
            (-1, 1, 1414),
            (-1, -1, 1414),
        ] {
            let (a, b) = (i + di, j + dj);
            if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                continue;
            }
            let next = b as usize * nx + a as usize;
            // A diagonal step needs both side cells free, so it cannot cut a corner.
            if !free[next]
                || (di != 0
                    && dj != 0
                    && !(free[j as usize * nx + a as usize] && free[b as usize * nx + i as usize]))
            {
                continue;
            }
            let c = cost + step;
            if c < best[next] {
                best[next] = c;
                heap.push(Reverse((c, next)));
            }
        }
    }
    (best[goal] != u64::MAX).then(|| {
        best[goal] as f64 / 1000.0 * CELL
            + config.start.position.distance(center(si, sj))
            + config.target.distance(center(ti, tj))
    })
}

fn check(s: &Scenario, what: &str) {
    let reference = scenario_shortest_path(s, &ReferenceOptions::default())
        .unwrap_or_else(|| panic!("{what}: the reference finds no path"));
    let grid = grid_length(s).unwrap_or_else(|| panic!("{what}: the grid finds no path"));
    let slack = 4.0 * CELL;
    assert!(
        reference.length <= grid * 1.005 + slack,
        "{what}: reference {} longer than the grid path {grid}",
        reference.length
    );
    assert!(
        reference.length * 1.0824 + slack >= grid,
        "{what}: grid path {grid} more than 8.24 % over the reference {}",
        reference.length
    );
}

#[test]
fn reference_brackets_a_fine_grid_search_on_the_shipped_scenarios() {
    let mut files: Vec<_> = std::fs::read_dir("scenarios")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 4);
    for path in files {
        let s = Scenario::load(Path::new(&path)).unwrap();
        check(&s, &path.display().to_string());
    }
}

#[test]
fn reference_brackets_a_fine_grid_search_on_generated_layouts() {
    let params = GeneratorParams::default();
    for seed in 0..12 {
        let s = generate(&params, seed).unwrap();
        check(&s, &format!("generated seed {seed}"));
    }
}

/// The families like the places robots are tested in: a pole field of every level (hundreds of
/// poles at the top levels), a floor plan of ragged walls, a warehouse and a field of specks.
#[test]
fn reference_brackets_a_fine_grid_search_on_the_dense_families() {
    let params = GeneratorParams::default();
    for level in 1..=Family::Poles.levels() {
        let s = generate_family_level(Family::Poles, &params, 1000, Some(level)).unwrap();
        check(&s, &format!("poles level {level}"));
    }
    for family in [Family::Floorplan, Family::Warehouse, Family::Specks] {
        let s = generate_family_level(family, &params, 1000, None).unwrap();
        check(&s, &s.name.clone());
    }
}
