//! A traced outline is one obstacle in the editor: clicking anywhere on an imported wall
//! selects all of it, and it moves, loses or gains a vertex position and is deleted as one
//! shape, each edit one undo step.

#![cfg(feature = "window")]

use fuzzynav::app::editor::{Editor, Selection};
use fuzzynav::scenario::map::OccupancyMap;
use fuzzynav::scenario::{Coord, ObstacleSpec, PointSpec, StartSpec};
use fuzzynav::sim::DVec2;

/// A 5 m × 3 m map at 0.05 m: an L of walls 0.2 m thick (arms 1.5 m and 1.2 m, ragged along
/// the long arm's top face) and a square pillar, nothing else.
fn map() -> OccupancyMap {
    let (width, height) = (100usize, 60usize);
    let mut occupied = vec![false; width * height];
    let mut set = |c: usize, r: usize| occupied[r * width + c] = true;
    for c in 20..50 {
        let bump = usize::from((c / 4) % 3 == 0);
        for r in 10..14 + bump {
            set(c, r);
        }
    }
    for r in 14..34 {
        for c in 20..24 {
            set(c, r);
        }
    }
    for c in 70..76 {
        for r in 30..36 {
            set(c, r);
        }
    }
    OccupancyMap {
        width,
        height,
        resolution_m: 0.05,
        origin: DVec2::ZERO,
        occupied,
    }
}

fn vertices(o: &ObstacleSpec) -> Vec<DVec2> {
    match o {
        ObstacleSpec::Polygon { vertices, .. } => vertices.iter().map(|v| v.to_dvec2()).collect(),
        other => panic!("not a polygon: {other:?}"),
    }
}

#[test]
fn a_traced_wall_is_selected_moved_reshaped_and_deleted_whole_with_undo() {
    let scenario = map().to_scenario(
        "outline",
        StartSpec {
            x: 4.0,
            y: 0.5,
            heading_deg: 0.0,
        },
        PointSpec { x: 4.0, y: 2.5 },
        false,
    );
    // The L is one polygon, the pillar one rectangle.
    assert_eq!(scenario.obstacles.len(), 2, "{:?}", scenario.obstacles);
    let l = scenario
        .obstacles
        .iter()
        .position(|o| matches!(o, ObstacleSpec::Polygon { .. }))
        .expect("the L is a polygon");
    assert!(matches!(
        scenario.obstacles[1 - l],
        ObstacleSpec::Rectangle {
            min: Coord(3.5, 1.5),
            max: Coord(3.8, 1.8),
            ..
        }
    ));
    let original = vertices(&scenario.obstacles[l]);
    let mut editor = Editor::new(scenario.clone());
    editor.snap.enabled = false;
    let tolerance = 0.02;

    // A click on the far end of the long arm selects the whole L; a drag moves all of it.
    let on_arm = DVec2::new(2.3, 0.6);
    editor.pointer_down(on_arm, tolerance);
    assert_eq!(editor.selection(), Some(Selection::Obstacle(l)));
    let by = DVec2::new(0.4, 0.25);
    editor.pointer_drag(on_arm + by * 0.5);
    editor.pointer_drag(on_arm + by);
    editor.pointer_up(on_arm + by);
    let moved = vertices(&editor.scenario().obstacles[l]);
    assert_eq!(moved.len(), original.len());
    for (m, o) in moved.iter().zip(&original) {
        assert!((*m - (*o + by)).length() < 1e-9, "{m} vs {o}");
    }
    assert!(editor.undo());
    assert_eq!(editor.scenario(), &scenario);

    // With the L selected, its outer corner is a handle: dragging it moves that vertex only.
    editor.pointer_down(on_arm, tolerance);
    editor.pointer_up(on_arm);
    let corner = *original
        .iter()
        .min_by(|a, b| (a.x + a.y).total_cmp(&(b.x + b.y)))
        .expect("vertices");
    let k = original.iter().position(|v| *v == corner).expect("corner");
    let to = corner + DVec2::new(-0.1, -0.1);
    editor.pointer_down(corner, tolerance);
    editor.pointer_drag(to);
    editor.pointer_up(to);
    let reshaped = vertices(&editor.scenario().obstacles[l]);
    for (i, (r, o)) in reshaped.iter().zip(&original).enumerate() {
        let expected = if i == k { to } else { *o };
        assert!(
            (*r - expected).length() < 1e-9,
            "vertex {i}: {r} vs {expected}"
        );
    }
    assert!(editor.undo());
    assert_eq!(editor.scenario(), &scenario);

    // Delete removes the whole outline; undo brings it back.
    editor.pointer_down(on_arm, tolerance);
    editor.pointer_up(on_arm);
    editor.delete_selected().expect("deletes");
    assert_eq!(editor.scenario().obstacles.len(), 1);
    assert!(matches!(
        editor.scenario().obstacles[0],
        ObstacleSpec::Rectangle { .. }
    ));
    assert!(editor.undo());
    assert_eq!(editor.scenario(), &scenario);
}
