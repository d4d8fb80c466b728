//! Snapshot tests of the scene renderer, on the software rasterizer (lavapipe).
//!
//! Metric (see `tests/common/snapshot.rs`): a pixel differs when a channel differs by more than
//! 8 counts; at most 0.1 % of pixels may differ. On failure `tests/snapshots/NAME.new.png` and
//! `NAME.diff.png` are written;
//! `UPDATE_SNAPSHOTS=1 cargo test --test integration render_snapshots::` re-blesses. A missing
//! golden fails. Adding a scene is three lines:
//! `snapshot("name", &view, (1280, 800));`.

use crate::common::snapshot as snap;

use std::path::{Path, PathBuf};

use fuzzynav::nav::Behaviour;
use fuzzynav::render::{
    Camera, FrameStats, GhostView, HeadlessOptions, HeadlessRenderer, RenderError, RenderOptions,
    SceneView, default_camera, trail_from_points,
};
use fuzzynav::sim::reference::GoToGoal;
use fuzzynav::sim::{
    Arena, DVec2, NavOverlay, Obstacle, ObstacleShape, OverlayCell, OverlayPolyline, Pose,
    RobotParams, Simulation, SimulationConfig, SonarParams, SonarRing, TraceRow, World,
};

fn snapshot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("snapshots")
}

/// The software adapter, so goldens are reproducible on any machine.
fn renderer() -> HeadlessRenderer {
    match HeadlessRenderer::new(HeadlessOptions {
        software: true,
        no_msaa: false,
    }) {
        Ok(r) => r,
        Err(error) => panic!("snapshot tests need the software rasterizer: {error}"),
    }
}

fn render(
    view: &SceneView<'_>,
    camera: Option<Camera>,
    size: (u32, u32),
) -> (image::RgbaImage, FrameStats) {
    let mut r = renderer();
    let camera = camera.unwrap_or_else(|| default_camera(view, size));
    match r.render(view, &camera, size) {
        Ok(result) => result,
        Err(error) => panic!("render failed: {error}"),
    }
}

/// Renders `view` with the default camera and compares it with `tests/snapshots/NAME.png`.
fn snapshot(name: &str, view: &SceneView<'_>, size: (u32, u32)) {
    snapshot_with_camera(name, view, None, size);
}

fn snapshot_with_camera(
    name: &str,
    view: &SceneView<'_>,
    camera: Option<Camera>,
    size: (u32, u32),
) {
    let (image, _) = render(view, camera, size);
    if let Err(error) = snap::check(&snapshot_dir(), name, &image) {
        panic!("{error}");
    }
}

// ---------------------------------------------------------------- hand-made scenes

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> ObstacleShape {
    ObstacleShape::Rectangle {
        center: DVec2::new((x0 + x1) / 2.0, (y0 + y1) / 2.0),
        half_extents: DVec2::new((x1 - x0) / 2.0, (y1 - y0) / 2.0),
        angle: 0.0,
    }
}

fn arena() -> Arena {
    Arena {
        min: DVec2::ZERO,
        max: DVec2::new(12.0, 8.0),
        wall_thickness: 0.1,
    }
}

/// paper-spec §8 A.
fn paper_a_obstacles() -> Vec<Obstacle> {
    [
        (3.0, 3.3, 3.8, 4.5),
        (5.5, 5.2, 6.3, 6.6),
        (5.8, 1.2, 6.5, 2.6),
        (8.0, 3.6, 8.8, 4.6),
        (9.8, 5.6, 10.5, 6.4),
    ]
    .iter()
    .enumerate()
    .map(|(i, &(x0, y0, x1, y1))| Obstacle {
        name: Some(format!("A{}", i + 1)),
        shape: rect(x0, y0, x1, y1),
    })
    .collect()
}

/// Every kind of shape: A's rectangles, a rotated rectangle, a circle, a concave polygon, a wall.
fn all_shapes() -> Vec<Obstacle> {
    let mut obstacles = paper_a_obstacles();
    obstacles.push(Obstacle {
        name: Some("rotated".into()),
        shape: ObstacleShape::Rectangle {
            center: DVec2::new(2.0, 6.5),
            half_extents: DVec2::new(0.6, 0.2),
            angle: 0.5,
        },
    });
    obstacles.push(Obstacle::new(ObstacleShape::Circle {
        center: DVec2::new(7.2, 6.8),
        radius: 0.45,
    }));
    obstacles.push(Obstacle {
        name: Some("U".into()),
        shape: ObstacleShape::Polygon {
            vertices: vec![
                DVec2::new(1.5, 0.8),
                DVec2::new(3.5, 0.8),
                DVec2::new(3.5, 2.2),
                DVec2::new(3.2, 2.2),
                DVec2::new(3.2, 1.1),
                DVec2::new(1.8, 1.1),
                DVec2::new(1.8, 2.2),
                DVec2::new(1.5, 2.2),
            ],
        },
    });
    obstacles.push(Obstacle::new(ObstacleShape::Wall {
        from: DVec2::new(10.8, 1.0),
        to: DVec2::new(11.4, 3.0),
        thickness: 0.12,
    }));
    obstacles
}

/// A trail from (1, 4) weaving around A1 through all four behaviours.
fn hand_made_trail() -> Vec<TraceRow> {
    let mut points = Vec::new();
    let mut push_segment = |from: DVec2, to: DVec2, behaviour: Behaviour, n: usize| {
        for k in 0..n {
            points.push((from.lerp(to, k as f64 / n as f64), Some(behaviour.mode())));
        }
    };
    let waypoints = [
        (
            DVec2::new(1.0, 4.0),
            DVec2::new(2.4, 4.0),
            Behaviour::TargetReaching,
        ),
        (
            DVec2::new(2.4, 4.0),
            DVec2::new(2.6, 4.9),
            Behaviour::ObstacleAvoiding,
        ),
        (
            DVec2::new(2.6, 4.9),
            DVec2::new(3.9, 5.0),
            Behaviour::WallFollowing,
        ),
        (
            DVec2::new(3.9, 5.0),
            DVec2::new(4.6, 4.4),
            Behaviour::TargetReaching,
        ),
        (
            DVec2::new(4.6, 4.4),
            DVec2::new(4.9, 4.1),
            Behaviour::EmergencyPreventing,
        ),
        (
            DVec2::new(4.9, 4.1),
            DVec2::new(7.3, 3.3),
            Behaviour::TargetReaching,
        ),
        (
            DVec2::new(7.3, 3.3),
            DVec2::new(8.0, 3.1),
            Behaviour::WallFollowing,
        ),
        (
            DVec2::new(8.0, 3.1),
            DVec2::new(9.1, 3.3),
            Behaviour::WallFollowing,
        ),
    ];
    for (from, to, behaviour) in waypoints {
        push_segment(from, to, behaviour, 120);
    }
    trail_from_points(&points)
}

fn hand_made_overlay() -> NavOverlay {
    NavOverlay {
        current_target: Some(DVec2::new(9.6, 2.6)),
        markers: vec![DVec2::new(4.8, 2.9), DVec2::new(9.6, 2.6)],
        polylines: vec![
            OverlayPolyline {
                points: vec![
                    DVec2::new(3.2, 3.0),
                    DVec2::new(3.0, 2.6),
                    DVec2::new(4.6, 2.6),
                    DVec2::new(4.4, 3.0),
                ],
                active: true,
            },
            OverlayPolyline {
                points: vec![
                    DVec2::new(8.9, 4.9),
                    DVec2::new(9.2, 5.2),
                    DVec2::new(9.2, 3.1),
                    DVec2::new(8.9, 3.3),
                ],
                active: false,
            },
        ],
        ..NavOverlay::default()
    }
}

const HAND_MADE_POSE: Pose = Pose {
    position: DVec2::new(9.1, 3.3),
    heading: 0.17453292519943295,
};

struct HandMade {
    obstacles: Vec<Obstacle>,
    trail: Vec<TraceRow>,
    overlay: NavOverlay,
    options: RenderOptions,
    /// Exact readings of the sim's sonar ring at [`HAND_MADE_POSE`] in this world.
    ranges: [f64; 7],
}

impl HandMade {
    fn new() -> Self {
        let obstacles = all_shapes();
        let world = World::new(arena(), obstacles.clone());
        let ranges = SonarRing::new(SonarParams::default())
            .read_exact(&world, HAND_MADE_POSE)
            .ranges;
        Self {
            ranges,
            obstacles,
            trail: hand_made_trail(),
            overlay: hand_made_overlay(),
            options: RenderOptions::default(),
        }
    }

    fn view(&self) -> SceneView<'_> {
        SceneView {
            arena: arena(),
            obstacles: &self.obstacles,
            robot: RobotParams::default(),
            pose: HAND_MADE_POSE,
            sonar: SonarParams::default(),
            ranges: Some(self.ranges),
            trail: &self.trail,
            target: DVec2::new(10.5, 4.0),
            overlay: &self.overlay,
            modes: &Behaviour::MODES,
            ghost: None,
            options: &self.options,
            edit_generation: 0,
            time_s: Some(42.5),
        }
    }
}

#[test]
fn hand_made_scene_shows_every_element() {
    let scene = HandMade::new();
    snapshot("hand_made_all_elements", &scene.view(), (1280, 800));
}

/// A memory of 0.2 m cells along the hand-made scene's first rectangle (guessed on its near
/// face, sure at its corners), a guessed arc across open floor that holds nothing, and a
/// route round the rectangle to the current target.
fn hand_made_memory() -> (Vec<OverlayCell>, Vec<DVec2>) {
    let cell = |x: f64, y: f64, certain: bool| OverlayCell {
        center: DVec2::new(x, y),
        size: 0.2,
        certain,
    };
    let mut cells: Vec<OverlayCell> = (0..6)
        .map(|k| cell(3.1, 3.4 + 0.2 * f64::from(k), k == 0 || k == 5))
        .collect();
    cells.extend((0..5).map(|k| cell(6.9 + 0.2 * f64::from(k), 5.3, false)));
    let route = vec![
        DVec2::new(9.1, 3.3),
        DVec2::new(9.3, 3.1),
        DVec2::new(9.5, 2.7),
        DVec2::new(9.6, 2.6),
    ];
    (cells, route)
}

#[test]
fn memory_layer_shows_remembered_cells_and_the_route() {
    let mut scene = HandMade::new();
    (scene.overlay.cells, scene.overlay.route) = hand_made_memory();
    // Off by default: the scene is the one without memory, pixel for pixel.
    let (without, _) = render(&scene.view(), None, (640, 400));
    let (plain, _) = render(&HandMade::new().view(), None, (640, 400));
    assert_eq!(without.as_raw(), plain.as_raw());
    scene.options.memory = true;
    snapshot("hand_made_memory", &scene.view(), (1280, 800));
}

/// paper-spec §8 B: a U 2 m wide and 3 m deep whose opening faces the start.
fn paper_b_obstacles() -> Vec<Obstacle> {
    [
        (4.0, 5.0, 7.0, 5.2),
        (4.0, 2.8, 7.0, 3.0),
        (7.0, 2.8, 7.2, 5.2),
    ]
    .iter()
    .map(|&(x0, y0, x1, y1)| Obstacle::new(rect(x0, y0, x1, y1)))
    .collect()
}

#[test]
fn close_up_shows_cones_intermediate_target_and_virtual_obstacle() {
    // During an ESP escape from the U: the robot drives out through the mouth towards G; the
    // side sonars see the arms; the virtual obstacle across the mouth is still pending (it
    // activates once the robot is out).
    let obstacles = paper_b_obstacles();
    let mut points = Vec::new();
    let mut leg = |from: DVec2, to: DVec2, behaviour: Behaviour| {
        for k in 0..100 {
            points.push((from.lerp(to, f64::from(k) / 100.0), Some(behaviour.mode())));
        }
    };
    leg(
        DVec2::new(1.0, 4.0),
        DVec2::new(4.2, 3.9),
        Behaviour::TargetReaching,
    );
    leg(
        DVec2::new(4.2, 3.9),
        DVec2::new(5.6, 3.9),
        Behaviour::WallFollowing,
    );
    leg(
        DVec2::new(5.6, 3.9),
        DVec2::new(6.3, 3.95),
        Behaviour::ObstacleAvoiding,
    );
    leg(
        DVec2::new(6.3, 3.95),
        DVec2::new(6.2, 4.2),
        Behaviour::EmergencyPreventing,
    );
    leg(
        DVec2::new(6.2, 4.2),
        DVec2::new(4.5, 4.12),
        Behaviour::EmergencyPreventing,
    );
    let trail = trail_from_points(&points);
    let g = DVec2::new(2.8, 4.0);
    let overlay = NavOverlay {
        current_target: Some(g),
        markers: vec![g],
        polylines: vec![OverlayPolyline {
            points: vec![
                DVec2::new(4.3, 5.1),
                DVec2::new(3.8, 5.1),
                DVec2::new(3.8, 2.9),
                DVec2::new(4.3, 2.9),
            ],
            active: false,
        }],
        ..NavOverlay::default()
    };
    let pose = Pose::new(DVec2::new(4.5, 4.12), 178f64.to_radians());
    let world = World::new(arena(), obstacles.clone());
    let ranges = SonarRing::new(SonarParams::default())
        .read_exact(&world, pose)
        .ranges;
    let options = RenderOptions::default();
    let view = SceneView {
        arena: arena(),
        obstacles: &obstacles,
        robot: RobotParams::default(),
        pose,
        sonar: SonarParams::default(),
        ranges: Some(ranges),
        trail: &trail,
        target: DVec2::new(10.5, 4.0),
        overlay: &overlay,
        modes: &Behaviour::MODES,
        ghost: None,
        options: &options,
        edit_generation: 0,
        time_s: Some(31.2),
    };
    let camera = Camera::centered(DVec2::new(4.6, 4.0), 135.0, DVec2::new(800.0, 600.0));
    snapshot_with_camera("close_up_cones", &view, Some(camera), (800, 600));
}

#[test]
fn compare_mode_draws_the_ghost_faded() {
    let scene = HandMade::new();
    let ghost_points: Vec<_> = (0..=600)
        .map(|k| {
            let t = k as f64 / 600.0;
            (
                DVec2::new(1.0 + 6.0 * t, 4.0 - 1.4 * (t * std::f64::consts::PI).sin()),
                Some(Behaviour::TargetReaching.mode()),
            )
        })
        .collect();
    let ghost_trail = trail_from_points(&ghost_points);
    let mut view = scene.view();
    view.ghost = Some(GhostView {
        pose: Pose::new(DVec2::new(7.0, 4.0), 0.3),
        trail: &ghost_trail,
        label: "baseline",
        modes: &[],
    });
    snapshot("compare_ghost", &view, (1280, 800));
}

#[test]
fn odd_sizes_read_back_without_skew() {
    // 501 px rows are 2004 bytes, padded to 2048 on the GPU.
    let scene = HandMade::new();
    snapshot("odd_size_501x301", &scene.view(), (501, 301));
}

#[test]
fn display_switches_turn_off_grid_cones_legend_and_names() {
    let mut scene = HandMade::new();
    scene.options = RenderOptions {
        grid: false,
        cones: false,
        legend: false,
        obstacle_names: false,
        ..RenderOptions::default()
    };
    snapshot("options_off", &scene.view(), (640, 400));
}

#[test]
fn without_msaa_the_scene_still_renders() {
    let scene = HandMade::new();
    let view = scene.view();
    let Ok(mut r) = HeadlessRenderer::new(HeadlessOptions {
        software: true,
        no_msaa: true,
    }) else {
        panic!("no software adapter")
    };
    assert_eq!(r.sample_count(), 1);
    let camera = default_camera(&view, (320, 200));
    let Ok((image, stats)) = r.render(&view, &camera, (320, 200)) else {
        panic!("render failed")
    };
    let (msaa, _) = render(&view, None, (320, 200));
    let (comparison, _) = snap::compare(&msaa, &image);
    // Only edges differ.
    assert!(
        comparison.differing_pixels < comparison.total_pixels / 10,
        "{comparison:?}"
    );
    assert!(stats.draw_calls <= 6);
}

#[test]
fn render_simulation_png_writes_the_requested_size() {
    let sim = paper_a_simulation(1.0);
    let dir = std::env::temp_dir().join(format!("fuzzynav-render-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("sim.png");
    if let Err(error) = fuzzynav::render::render_simulation_png(&sim, (400, 300), &path) {
        panic!("{error}");
    }
    let Ok(image) = image::open(&path) else {
        panic!("no PNG at {}", path.display())
    };
    assert_eq!((image.width(), image.height()), (400, 300));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------- simulated scenes

fn paper_a_simulation(seconds: f64) -> Simulation {
    let config = SimulationConfig {
        obstacles: paper_a_obstacles(),
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, Box::new(GoToGoal::default()));
    fuzzynav::cli::render::advance(&mut sim, Some(seconds));
    sim
}

#[test]
fn go_to_goal_on_paper_arena_a() {
    let sim = paper_a_simulation(20.0);
    let overlay = sim.navigator_overlay();
    let options = RenderOptions::default();
    // Go-to-goal declares no modes (its trail is grey); the legend keys the paper's behaviours
    // as the other pictures of the paper's arenas do.
    let view = SceneView {
        modes: &Behaviour::MODES,
        ..SceneView::from_simulation(&sim, &overlay, &options)
    };
    snapshot("go_to_goal_paper_a", &view, (1280, 800));
}

// ---------------------------------------------------------------- properties

#[test]
fn the_same_scene_renders_identically_twice() {
    let scene = HandMade::new();
    let view = scene.view();
    let (first, _) = render(&view, None, (640, 400));
    // A second, fresh renderer and a second frame of the same renderer.
    let (second, _) = render(&view, None, (640, 400));
    let mut r = renderer();
    let camera = default_camera(&view, (640, 400));
    let third = r.render(&view, &camera, (640, 400)).map(|(i, _)| i);
    let fourth = r.render(&view, &camera, (640, 400)).map(|(i, _)| i);
    assert!(first.as_raw() == second.as_raw(), "two renderers disagree");
    match (third, fourth) {
        (Ok(third), Ok(fourth)) => {
            assert!(first.as_raw() == third.as_raw());
            assert!(
                third.as_raw() == fourth.as_raw(),
                "a second frame of one renderer differs"
            );
        }
        (a, b) => panic!("render failed: {:?} {:?}", a.err(), b.err()),
    }
}

#[test]
fn uploads_follow_what_changed_and_draw_calls_stay_constant() {
    let scene = HandMade::new();
    let mut r = renderer();
    let size = (320, 200);
    let full = scene.trail.len();
    let mut view = scene.view();
    view.trail = &scene.trail[..full - 50];
    let camera = default_camera(&view, size);
    let Ok((_, first)) = r.render(&view, &camera, size) else {
        panic!("render failed")
    };
    assert!(first.world_rebuilt && first.overlay_rebuilt);
    assert!(first.draw_calls <= 6, "{first:?}");

    // The same view again: only the per-frame layer (robot, cones, trail tail) is uploaded.
    let Ok((_, steady)) = r.render(&view, &camera, size) else {
        panic!("render failed")
    };
    assert!(!steady.world_rebuilt && !steady.overlay_rebuilt && steady.trail_segments_added == 0);
    assert!(steady.bytes_uploaded < first.bytes_uploaded, "{steady:?}");

    // Fifty more trail rows: no static re-upload; at most the new segments (136 B each: 4
    // vertices and 6 indices) on top of the per-frame layer.
    view.trail = &scene.trail;
    let Ok((_, second)) = r.render(&view, &camera, size) else {
        panic!("render failed")
    };
    assert!(
        !second.world_rebuilt && !second.overlay_rebuilt,
        "{second:?}"
    );
    // (New rows on a straight leg may only extend the open tail: no finished segment yet.)
    assert!(second.trail_segments_added <= 50, "{second:?}");
    let segment_bytes = 4 * 28 + 6 * 4;
    assert!(
        second.bytes_uploaded
            <= steady.bytes_uploaded + (second.trail_segments_added + 1) * segment_bytes,
        "{steady:?} vs {second:?}"
    );

    // Zoom and pan do not re-tessellate anything.
    let mut zoomed = camera;
    zoomed.zoom_at(DVec2::new(100.0, 80.0), 3.0);
    let Ok((_, third)) = r.render(&view, &zoomed, size) else {
        panic!("render failed")
    };
    assert!(!third.world_rebuilt && third.trail_segments_added == 0);

    // An edited obstacle is re-uploaded even without a generation bump; draw calls do not grow.
    let mut obstacles = scene.obstacles.clone();
    for k in 0..200 {
        let x = 0.5 + (k % 20) as f64 * 0.55;
        let y = 0.5 + (k / 20) as f64 * 0.7;
        obstacles.push(Obstacle::new(rect(x, y, x + 0.2, y + 0.2)));
    }
    view.obstacles = &obstacles;
    let Ok((_, fourth)) = r.render(&view, &camera, size) else {
        panic!("render failed")
    };
    assert!(fourth.world_rebuilt);
    assert_eq!(fourth.draw_calls, first.draw_calls);

    // A shorter trail (a restarted run) starts the trail over.
    view.trail = &scene.trail[..10];
    let Ok((_, fifth)) = r.render(&view, &camera, size) else {
        panic!("render failed")
    };
    assert!(fifth.trail_segments < 10, "{fifth:?}");
}

#[test]
fn no_adapter_is_an_error_naming_the_driver_package() {
    let error = RenderError::NoAdapter {
        details: "none".into(),
    };
    let message = error.to_string();
    assert!(message.contains("mesa-vulkan-drivers"), "{message}");
    assert!(message.contains("libgl1-mesa-dri"), "{message}");
}

/// Runs the adapter request in a child process that sees no Vulkan driver and no GL backend.
#[test]
fn a_machine_without_drivers_gets_no_adapter_not_a_panic() {
    if std::env::var_os("FUZZYNAV_NO_ADAPTER_CHILD").is_some() {
        let result = HeadlessRenderer::new(HeadlessOptions::default());
        match result {
            Err(RenderError::NoAdapter { .. }) => {}
            other => panic!("expected NoAdapter, got {other:?}"),
        }
        return;
    }
    let Ok(exe) = std::env::current_exe() else {
        panic!("no test executable path")
    };
    let output = std::process::Command::new(exe)
        .args([
            "a_machine_without_drivers_gets_no_adapter_not_a_panic",
            "--test-threads=1",
        ])
        .env("FUZZYNAV_NO_ADAPTER_CHILD", "1")
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output();
    let Ok(output) = output else {
        panic!("could not start the child test")
    };
    assert!(
        output.status.success(),
        "child failed:\n{}\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}
