//! `import-map`: ROS map_server maps (PGM + YAML) import to a few outlines that cover their
//! occupied cells and leave their free space free: a small room, a wall with 1 m doorways the
//! robot drives through, and a warehouse-sized scan made here (walls, shelving, pillars,
//! ragged faces, specks) held to an obstacle count and to its cells.

use crate::common::temp_dir;

use std::path::{Path, PathBuf};

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::map::{MapError, MapOptions, OccupancyMap, import_map};
use fuzzynav::scenario::{Coord, ObstacleSpec, PointSpec, Scenario, StartSpec};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Writes `name.pgm` (first row the top of the map, as map_server's are) and `name.yaml` from
/// pixels given bottom row first; returns the YAML's path.
fn write_map(
    dir: &Path,
    name: &str,
    (width, height): (usize, usize),
    pixels_bottom_first: &[u8],
    resolution: f64,
    origin: (f64, f64),
) -> PathBuf {
    let mut pgm = format!("P5\n{width} {height}\n255\n").into_bytes();
    for row in (0..height).rev() {
        pgm.extend_from_slice(&pixels_bottom_first[row * width..(row + 1) * width]);
    }
    std::fs::write(dir.join(format!("{name}.pgm")), pgm).expect("write PGM");
    let yaml = format!(
        "image: {name}.pgm\nresolution: {resolution}\norigin: [{}, {}, 0.0]\n\
         occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\nmode: trinary\n",
        origin.0, origin.1
    );
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, yaml).expect("write YAML");
    path
}

/// A 10 m × 6 m room at 0.1 m per pixel (100 × 60), walled on all four sides, with an inner
/// wall at x ∈ [4.8, 5.2) from the floor up to y = 4.0: the way from the left half to the
/// right half goes over it, through the 1.9 m gap below the ceiling wall. Walls 0 (black),
/// floor 254, and an unknown (205) patch in the left half that must come out as free.
fn write_floor_plan(dir: &Path) -> PathBuf {
    let (width, height) = (100usize, 60usize);
    let mut pixels = vec![254u8; width * height];
    for y in 0..height {
        for x in 0..width {
            let border = x == 0 || x == width - 1 || y == 0 || y == height - 1;
            let inner = (48..52).contains(&x) && y < 40;
            let unknown = (10..14).contains(&x) && (45..50).contains(&y);
            pixels[y * width + x] = if border || inner {
                0
            } else if unknown {
                205
            } else {
                254
            };
        }
    }
    write_map(dir, "room", (width, height), &pixels, 0.1, (-2.0, 1.0))
}

/// How many obstacles cover each cell centre of a map, by scanlines: every row's centre line
/// crosses each outline at points that bound the runs of covered centres.
fn coverage(map: &OccupancyMap, obstacles: &[ObstacleSpec]) -> Vec<u8> {
    let (w, h, res) = (map.width, map.height, map.resolution_m);
    let mut count = vec![0u8; w * h];
    let column_of = |x: f64| (x - map.origin.x) / res - 0.5;
    for obstacle in obstacles {
        let mut spans: Vec<(usize, f64, f64)> = Vec::new(); // (row, x from, x to)
        match obstacle {
            ObstacleSpec::Rectangle {
                min,
                max,
                angle_deg,
                ..
            } => {
                assert_eq!(*angle_deg, 0.0, "traced rectangles are axis-aligned");
                for row in 0..h {
                    let y = map.origin.y + (row as f64 + 0.5) * res;
                    if y >= min.1 && y <= max.1 {
                        spans.push((row, min.0, max.0));
                    }
                }
            }
            ObstacleSpec::Circle { center, radius, .. } => {
                for row in 0..h {
                    let y = map.origin.y + (row as f64 + 0.5) * res;
                    let dy = y - center.1;
                    if dy.abs() <= *radius {
                        let half = (radius * radius - dy * dy).sqrt();
                        spans.push((row, center.0 - half, center.0 + half));
                    }
                }
            }
            ObstacleSpec::Polygon { vertices, .. } => {
                let n = vertices.len();
                let (lo, hi) = vertices
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v.1), hi.max(v.1))
                    });
                let first = (((lo - map.origin.y) / res - 0.5).ceil().max(0.0)) as usize;
                for row in first..h {
                    let y = map.origin.y + (row as f64 + 0.5) * res;
                    if y > hi {
                        break;
                    }
                    let mut xs: Vec<f64> = (0..n)
                        .filter_map(|i| {
                            let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                            ((a.1 <= y) != (b.1 <= y))
                                .then(|| a.0 + (y - a.1) / (b.1 - a.1) * (b.0 - a.0))
                        })
                        .collect();
                    xs.sort_by(f64::total_cmp);
                    for pair in xs.chunks_exact(2) {
                        spans.push((row, pair[0], pair[1]));
                    }
                }
            }
            ObstacleSpec::Wall { .. } => panic!("no walls are traced"),
        }
        for (row, from, to) in spans {
            let first = column_of(from).ceil().max(0.0) as usize;
            let last = column_of(to).floor().min(w as f64 - 1.0);
            if last < 0.0 {
                continue;
            }
            for column in first..=last as usize {
                let c = &mut count[row * w + column];
                *c = c.saturating_add(1);
            }
        }
    }
    count
}

/// Free cells whose centre is more than `clearance_m` from every occupied cell.
fn clear_cells(map: &OccupancyMap, clearance_m: f64) -> Vec<bool> {
    let (w, h, res) = (map.width, map.height, map.resolution_m);
    let reach = (clearance_m / res).ceil() as isize + 1;
    let mut clear: Vec<bool> = map.occupied.iter().map(|&o| !o).collect();
    for row in 0..h {
        for column in 0..w {
            if !map.occupied[row * w + column] {
                continue;
            }
            for dr in -reach..=reach {
                for dc in -reach..=reach {
                    let (c, r) = (column as isize + dc, row as isize + dr);
                    if c < 0 || r < 0 || c >= w as isize || r >= h as isize {
                        continue;
                    }
                    // From the centre of (c, r) to the nearest point of the occupied cell.
                    let gap = |d: isize| (d.unsigned_abs() as f64 - 0.5).max(0.0) * res;
                    if gap(dc).hypot(gap(dr)) <= clearance_m {
                        clear[r as usize * w + c as usize] = false;
                    }
                }
            }
        }
    }
    clear
}

/// What share of the occupied cells an obstacle covers, and of the clear free cells.
fn shares(map: &OccupancyMap, obstacles: &[ObstacleSpec]) -> (f64, f64) {
    let count = coverage(map, obstacles);
    let clear = clear_cells(map, 0.1);
    let (mut occupied, mut covered, mut free, mut intruded) = (0usize, 0usize, 0usize, 0usize);
    for i in 0..count.len() {
        if map.occupied[i] {
            occupied += 1;
            covered += usize::from(count[i] > 0);
        } else if clear[i] {
            free += 1;
            intruded += usize::from(count[i] > 0);
        }
    }
    (
        covered as f64 / occupied.max(1) as f64,
        intruded as f64 / free.max(1) as f64,
    )
}

#[test]
fn a_floor_plan_imports_to_its_walls_and_the_robot_drives_through_the_gap() {
    let dir = temp_dir("map-import");
    let yaml = write_floor_plan(&dir);
    // World x = −2 + 0.1 column, y = 1 + 0.1 row.
    let start = StartSpec {
        x: 0.0,
        y: 2.5,
        heading_deg: 0.0,
    };
    let target = PointSpec { x: 5.0, y: 2.5 };
    let scenario = import_map(&yaml, MapOptions::default(), start, target).expect("imports");

    assert_eq!(scenario.arena.min, Coord(-2.0, 1.0));
    assert_eq!(scenario.arena.max, Coord(8.0, 7.0));
    // The walls are one connected region around the room (a hole): a few simple pieces, every
    // wall cell in one, the unknown patch and the floor outside all of them.
    assert!(
        (2..=6).contains(&scenario.obstacles.len()),
        "{:?}",
        scenario.obstacles
    );
    let map = OccupancyMap::load(&yaml, MapOptions::default()).expect("loads");
    let count = coverage(&map, &scenario.obstacles);
    for (i, &occupied) in map.occupied.iter().enumerate() {
        assert_eq!(count[i] > 0, occupied, "cell ({}, {})", i % 100, i / 100);
    }

    // The file round-trips and runs: the robot goes over the inner wall to the target.
    let ron = dir.join("room.ron");
    scenario.save(&ron).expect("saves");
    let loaded = Scenario::load(&ron).expect("the written scenario loads");
    assert_eq!(loaded, scenario);
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let (summary, _) = run_scenario(&loaded, Method::Proposed, None, &controllers).expect("binds");
    assert!(summary.reached(), "{summary:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_cells_can_count_as_obstacles() {
    let dir = temp_dir("map-unknown");
    let yaml = write_floor_plan(&dir);
    let free = OccupancyMap::load(&yaml, MapOptions::default()).expect("loads");
    let options = MapOptions {
        unknown_occupied: true,
        ..MapOptions::default()
    };
    let map = OccupancyMap::load(&yaml, options).expect("loads");
    let patch = map.obstacles(false);
    assert_eq!(
        patch.len(),
        free.obstacles(false).len() + 1,
        "the 4 x 5 unknown patch is one more block"
    );
    assert!(patch.contains(&ObstacleSpec::Rectangle {
        name: String::new(),
        min: Coord(-1.0, 5.5),
        max: Coord(-0.6, 6.0),
        angle_deg: 0.0,
    }));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs of 3–8 cells along a face, each grown by up to two cells or worn by one, as a laser
/// scan leaves a wall: the offset of each cell along `0..length`.
fn ragged(rng: &mut Pcg64Mcg, length: usize) -> Vec<isize> {
    let mut out = Vec::with_capacity(length);
    while out.len() < length {
        let run = rng.random_range(3..=8usize);
        let offset = match rng.random_range(0..10u32) {
            0..=4 => 0,
            5 => -1,
            6..=7 => 1,
            _ => 2,
        };
        out.extend(std::iter::repeat_n(offset, run));
    }
    out.truncate(length);
    out
}

/// A grid being drawn, row 0 at the bottom.
struct Canvas {
    width: usize,
    height: usize,
    cells: Vec<bool>,
}

impl Canvas {
    fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            cells: vec![false; width * height],
        }
    }

    fn set(&mut self, column: isize, row: isize, value: bool) {
        if column >= 0 && row >= 0 && (column as usize) < self.width && (row as usize) < self.height
        {
            self.cells[row as usize * self.width + column as usize] = value;
        }
    }

    fn fill(&mut self, (c0, c1): (isize, isize), (r0, r1): (isize, isize), value: bool) {
        for r in r0..r1 {
            for c in c0..c1 {
                self.set(c, r, value);
            }
        }
    }

    /// A block of columns `c0..c1`, rows `r0..r1` whose four faces are ragged.
    fn ragged_block(
        &mut self,
        rng: &mut Pcg64Mcg,
        (c0, c1): (isize, isize),
        (r0, r1): (isize, isize),
    ) {
        self.fill((c0, c1), (r0, r1), true);
        let (w, h) = ((c1 - c0) as usize, (r1 - r0) as usize);
        for (k, d) in ragged(rng, w).into_iter().enumerate() {
            let c = c0 + k as isize;
            self.face(c, r0, -d, false);
            self.face(c, r1 - 1, d, false);
        }
        for (k, d) in ragged(rng, h).into_iter().enumerate() {
            let r = r0 + k as isize;
            self.face(c0, r, -d, true);
            self.face(c1 - 1, r, d, true);
        }
    }

    /// Grows (`by` away from the block's inside, signed as the face's outward axis) or wears
    /// one cell of the face at (`c`, `r`).
    fn face(&mut self, c: isize, r: isize, by: isize, horizontal: bool) {
        let step = |k: isize| if horizontal { (c + k, r) } else { (c, r + k) };
        if by > 0 {
            for k in 1..=by {
                let (x, y) = step(k);
                self.set(x, y, true);
            }
        } else if by < 0 {
            for k in by + 1..=0 {
                let (x, y) = step(k);
                self.set(x, y, false);
            }
        }
    }
}

/// A scanned warehouse of 1000 × 1700 cells at 0.03 m (30 m × 51 m): outer walls 4–5 cells
/// thick with ragged faces and a few doors, an office in one corner, eight double rows of
/// shelving 1.2 m deep with cross aisles, a grid of 0.4 m pillars, laser streaks beyond the
/// outer walls, and 150 specks of one to three cells in the aisles.
fn warehouse(rng: &mut Pcg64Mcg) -> Canvas {
    let (w, h) = (1000isize, 1700isize);
    let mut canvas = Canvas::new(w as usize, h as usize);
    let m = |metres: f64| (metres / 0.03).round() as isize;
    // Outer walls 0.6 m in from the map's edge, 5 cells thick.
    let (lo, hi) = (m(0.6), (w - m(0.6), h - m(0.6)));
    canvas.ragged_block(rng, (lo, hi.0), (lo, lo + 5));
    canvas.ragged_block(rng, (lo, hi.0), (hi.1 - 5, hi.1));
    canvas.ragged_block(rng, (lo, lo + 5), (lo, hi.1));
    canvas.ragged_block(rng, (hi.0 - 5, hi.0), (lo, hi.1));
    // Loading doors in the bottom wall.
    for x in [m(6.0), m(15.0)] {
        canvas.fill((x, x + m(3.0)), (lo - 4, lo + 9), false);
    }
    // An office of 8 m × 6 m in the top-left corner, walls 4 cells, a 1 m door.
    let (ox, oy) = (lo + m(8.0), hi.1 - m(6.0));
    canvas.ragged_block(rng, (ox, ox + 4), (oy, hi.1));
    canvas.ragged_block(rng, (lo, ox + 4), (oy, oy + 4));
    canvas.fill((lo + m(3.0), lo + m(4.0)), (oy - 3, oy + 7), false);
    // Shelving: eight rows 1.2 m deep along y, 2.4 m aisles, cut by two cross aisles.
    for row in 0..8 {
        let x = lo + m(2.5) + row * m(3.4);
        for (y0, y1) in [(3.0, 14.0), (16.5, 27.5), (30.0, 42.0)] {
            canvas.ragged_block(rng, (x, x + m(1.2)), (lo + m(y0), lo + m(y1)));
        }
    }
    // Pillars of 0.4 m on a 6 m × 8 m grid, where no shelf stands.
    for i in 0..5 {
        for j in 0..6 {
            let (x, y) = (lo + m(1.2 + 6.0 * i as f64), lo + m(1.5 + 8.0 * j as f64));
            let c = x;
            if (0..w).contains(&c) {
                canvas.fill((x, x + m(0.4)), (y, y + m(0.4)), true);
            }
        }
    }
    // Laser streaks outside: short rays of one cell's width beyond the outer walls.
    for _ in 0..60 {
        let along = rng.random_range(lo as i64..hi.0 as i64) as isize;
        let length = rng.random_range(3..15i64) as isize;
        let (c, r) = if rng.random_bool(0.5) {
            (along, lo - length)
        } else {
            (along, hi.1)
        };
        canvas.fill((c, c + 1), (r, r + length), true);
    }
    // Specks in the aisles and cross aisles.
    let mut specks = 0;
    while specks < 150 {
        let (c, r) = (
            rng.random_range(lo as i64 + 10..hi.0 as i64 - 10) as isize,
            rng.random_range(lo as i64 + 10..hi.1 as i64 - 10) as isize,
        );
        let near =
            (-4..=4).any(|dr| (-4..=4).any(|dc| canvas.cells[((r + dr) * w + c + dc) as usize]));
        if near {
            continue;
        }
        let cells: &[(isize, isize)] = match rng.random_range(0..4u32) {
            0 | 1 => &[(0, 0)],
            2 => &[(0, 0), (1, 0)],
            _ => &[(0, 0), (0, 1), (1, 1)],
        };
        for (dc, dr) in cells {
            canvas.set(c + dc, r + dr, true);
        }
        specks += 1;
    }
    canvas
}

#[test]
fn a_warehouse_scan_imports_to_few_outlines_that_cover_it() {
    let dir = temp_dir("map-warehouse");
    let mut rng = Pcg64Mcg::seed_from_u64(26);
    let canvas = warehouse(&mut rng);
    let pixels: Vec<u8> = canvas
        .cells
        .iter()
        .map(|&o| if o { 0 } else { 254 })
        .collect();
    let yaml = write_map(
        &dir,
        "warehouse",
        (canvas.width, canvas.height),
        &pixels,
        0.03,
        (-12.0, -20.0),
    );
    if let Ok(keep) = std::env::var("KEEP_WAREHOUSE") {
        std::fs::create_dir_all(&keep).unwrap();
        for f in ["warehouse.yaml", "warehouse.pgm"] {
            std::fs::copy(dir.join(f), Path::new(&keep).join(f)).unwrap();
        }
    }
    let started = std::time::Instant::now();
    let start = StartSpec {
        x: -12.0 + 1.4,
        y: -20.0 + 0.6 + 5.0,
        heading_deg: 90.0,
    };
    let target = PointSpec {
        x: -12.0 + 25.8,
        y: -20.0 + 0.6 + 28.7,
    };
    let scenario = import_map(&yaml, MapOptions::default(), start, target).expect("imports");
    let took = started.elapsed();
    let map = OccupancyMap::load(&yaml, MapOptions::default()).expect("loads");
    assert_eq!((map.width, map.height), (1000, 1700));
    let obstacles = &scenario.obstacles;
    let kinds = |f: fn(&ObstacleSpec) -> bool| obstacles.iter().filter(|o| f(o)).count();
    let circles = kinds(|o| matches!(o, ObstacleSpec::Circle { .. }));
    let polygons = kinds(|o| matches!(o, ObstacleSpec::Polygon { .. }));
    let rectangles = kinds(|o| matches!(o, ObstacleSpec::Rectangle { .. }));
    let (covered, intruded) = shares(&map, obstacles);
    eprintln!(
        "warehouse: {} obstacles ({polygons} polygons, {rectangles} rectangles, {circles} \
         circles) in {took:?}; {:.3} % of occupied cells covered, {:.4} % of clear free \
         cells inside one",
        obstacles.len(),
        covered * 100.0,
        intruded * 100.0
    );
    assert!(obstacles.len() <= 400, "{} obstacles", obstacles.len());
    assert!(covered >= 0.98, "{covered}");
    assert!(intruded <= 0.005, "{intruded}");
    // The specks are kept, as circles (the coverage above holds their cells too): a robot
    // must not drive through one. A few lie within 0.12 m of another and merge with it.
    assert!(circles >= 140, "{circles} circles");
    let dropped = MapOptions {
        drop_specks: true,
        ..MapOptions::default()
    };
    let without = import_map(&yaml, dropped, start, target).expect("imports");
    assert!(
        without
            .obstacles
            .iter()
            .all(|o| !matches!(o, ObstacleSpec::Circle { .. })),
        "--drop-specks leaves no circles"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 14 m × 8 m hall at 0.05 m with a ragged wall across it at x = 7 m: two doorways 1 m wide
/// are the only ways from the left half to the right.
#[test]
fn the_robot_drives_through_a_one_metre_doorway_of_an_imported_map() {
    let dir = temp_dir("map-doorway");
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let (w, h) = (280isize, 160isize);
    let mut canvas = Canvas::new(w as usize, h as usize);
    canvas.ragged_block(&mut rng, (0, w), (0, 4));
    canvas.ragged_block(&mut rng, (0, w), (h - 4, h));
    canvas.ragged_block(&mut rng, (0, 4), (0, h));
    canvas.ragged_block(&mut rng, (w - 4, w), (0, h));
    canvas.ragged_block(&mut rng, (138, 142), (0, h));
    // Doorways of 1 m (20 cells) at y = 2 m and 6 m, cut clean through the ragged faces.
    for y in [40, 120] {
        canvas.fill((130, 150), (y - 10, y + 10), false);
    }
    let pixels: Vec<u8> = canvas
        .cells
        .iter()
        .map(|&o| if o { 0 } else { 254 })
        .collect();
    let yaml = write_map(
        &dir,
        "hall",
        (w as usize, h as usize),
        &pixels,
        0.05,
        (0.0, 0.0),
    );
    let start = StartSpec {
        x: 3.0,
        y: 5.0,
        heading_deg: 0.0,
    };
    let target = PointSpec { x: 11.0, y: 3.0 };
    let scenario = import_map(&yaml, MapOptions::default(), start, target).expect("imports");
    let map = OccupancyMap::load(&yaml, MapOptions::default()).expect("loads");
    let (covered, intruded) = shares(&map, &scenario.obstacles);
    assert!(covered >= 0.98 && intruded == 0.0, "{covered} {intruded}");
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let (summary, _) =
        run_scenario(&scenario, Method::Proposed, None, &controllers).expect("binds");
    assert!(summary.reached(), "{summary:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_maps_are_errors_naming_the_file_and_field() {
    let dir = temp_dir("map-errors");
    let yaml = write_floor_plan(&dir);
    let start = StartSpec {
        x: 0.0,
        y: 2.5,
        heading_deg: 0.0,
    };
    let target = PointSpec { x: 5.0, y: 2.5 };
    let bad = dir.join("bad.yaml");

    std::fs::write(&bad, "image: room.pgm\nresolution: 0\norigin: [0, 0, 0]\n").unwrap();
    let error = import_map(&bad, MapOptions::default(), start, target).unwrap_err();
    let text = error.to_string();
    assert!(
        text.contains("bad.yaml") && text.contains("resolution"),
        "{text}"
    );

    std::fs::write(&bad, "image: room.pgm\nresolution: 0.1\norigin: [0, 0]\n").unwrap();
    let text = import_map(&bad, MapOptions::default(), start, target)
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("bad.yaml") && text.contains("origin"),
        "{text}"
    );

    std::fs::write(
        &bad,
        "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    )
    .unwrap();
    let text = import_map(&bad, MapOptions::default(), start, target)
        .unwrap_err()
        .to_string();
    assert!(text.contains("missing.pgm"), "{text}");

    std::fs::write(&bad, "resolution: 0.1\norigin: [0, 0, 0]\n").unwrap();
    let error = import_map(&bad, MapOptions::default(), start, target).unwrap_err();
    assert!(matches!(error, MapError::Yaml(_)), "{error}");
    assert!(error.to_string().contains("image"), "{error}");

    // A start inside the inner wall: the scenario's own check, naming the map and field.
    let inside = StartSpec {
        x: 3.0,
        y: 2.5,
        heading_deg: 0.0,
    };
    let text = import_map(&yaml, MapOptions::default(), inside, target)
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("room.yaml") && text.contains("start"),
        "{text}"
    );

    // A bare image needs its resolution.
    let pgm = dir.join("room.pgm");
    let text = import_map(&pgm, MapOptions::default(), start, target)
        .unwrap_err()
        .to_string();
    assert!(text.contains("--resolution"), "{text}");
    let options = MapOptions {
        resolution_m: Some(0.1),
        ..MapOptions::default()
    };
    let scenario = import_map(
        &pgm,
        options,
        StartSpec { x: 2.0, ..start },
        PointSpec { x: 7.0, y: 1.5 },
    )
    .expect("a bare image at the origin");
    assert_eq!(scenario.arena.min, Coord(0.0, 0.0));
    let _ = std::fs::remove_dir_all(&dir);
}
