//! `import-map`: a ROS map_server map (PGM + YAML) with a known floor plan imports to the
//! expected rectangles, and the robot reaches a target through the gap in its wall.

use std::path::{Path, PathBuf};

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::map::{MapError, MapOptions, OccupancyMap, import_map};
use fuzzynav::scenario::{Coord, ObstacleSpec, PointSpec, Scenario, StartSpec};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A 10 m × 6 m room at 0.1 m per pixel (100 × 60), walled on all four sides, with an inner
/// wall at x ∈ [4.8, 5.2) from the floor up to y = 4.0: the way from the left half to the
/// right half goes over it, through the 1.9 m gap below the ceiling wall. Written as a binary
/// PGM (P5) whose first row is the top of the map, as map_server's are; walls 0 (black),
/// floor 254, and an unknown (205) patch in the left half that must come out as free.
fn write_floor_plan(dir: &Path) -> PathBuf {
    let (width, height) = (100usize, 60usize);
    let mut pixels = vec![254u8; width * height];
    for row_from_top in 0..height {
        let y_cell = height - 1 - row_from_top; // row 0 of the map is the bottom
        for x in 0..width {
            let border = x == 0 || x == width - 1 || y_cell == 0 || y_cell == height - 1;
            let inner = (48..52).contains(&x) && y_cell < 40;
            let unknown = (10..14).contains(&x) && (45..50).contains(&y_cell);
            pixels[row_from_top * width + x] = if border || inner {
                0
            } else if unknown {
                205
            } else {
                254
            };
        }
    }
    let mut pgm = format!("P5\n{width} {height}\n255\n").into_bytes();
    pgm.extend_from_slice(&pixels);
    std::fs::write(dir.join("room.pgm"), pgm).expect("write PGM");
    let yaml = "image: room.pgm\nresolution: 0.1\norigin: [-2.0, 1.0, 0.0]\n\
                occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\nmode: trinary\n";
    let path = dir.join("room.yaml");
    std::fs::write(&path, yaml).expect("write YAML");
    path
}

fn rect(min: (f64, f64), max: (f64, f64)) -> ObstacleSpec {
    ObstacleSpec::Rectangle {
        name: String::new(),
        min: Coord(min.0, min.1),
        max: Coord(max.0, max.1),
        angle_deg: 0.0,
    }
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
    let mut obstacles = scenario.obstacles.clone();
    let key = |o: &ObstacleSpec| match o {
        ObstacleSpec::Rectangle { min, max, .. } => (
            (min.0 * 1e3) as i64,
            (min.1 * 1e3) as i64,
            (max.0 * 1e3) as i64,
            (max.1 * 1e3) as i64,
        ),
        _ => panic!("only rectangles"),
    };
    obstacles.sort_by_key(key);
    let mut expected = vec![
        rect((-2.0, 1.0), (8.0, 1.1)),  // floor wall
        rect((-2.0, 1.1), (-1.9, 7.0)), // left wall (the rest of column 0)
        rect((7.9, 1.1), (8.0, 7.0)),   // right wall
        rect((-1.9, 6.9), (7.9, 7.0)),  // ceiling wall between them
        rect((2.8, 1.1), (3.2, 5.0)),   // inner wall, columns 48..52, rows 1..40
    ];
    expected.sort_by_key(key);
    assert_eq!(
        obstacles, expected,
        "the unknown patch is free, the walls one block each"
    );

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
    let options = MapOptions {
        unknown_occupied: true,
        ..MapOptions::default()
    };
    let map = OccupancyMap::load(&yaml, options).expect("loads");
    assert_eq!(
        map.obstacles().len(),
        6,
        "the 4 x 5 unknown patch is one more block"
    );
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
