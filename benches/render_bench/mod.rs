//! The headless frame-time benchmark: a heavy scene (200 obstacles, a 100 000-point trail) at
//! 1280x800, timed as render + readback, with the per-frame upload size. `cargo bench --bench
//! render` prints it. It lives with the benches, not in the shipped library.

use std::time::{Duration, Instant};

use glam::DVec2;

use fuzzynav::nav::Behaviour;
use fuzzynav::render::FrameStats;
use fuzzynav::render::{HeadlessOptions, HeadlessRenderer};
use fuzzynav::render::{RenderError, default_camera};
use fuzzynav::render::{RenderOptions, SceneView, trail_from_points};
use fuzzynav::sim::{
    Arena, Mode, NavOverlay, Obstacle, ObstacleShape, OverlayPolyline, Pose, RobotParams,
    SonarParams,
};

/// Benchmark parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchConfig {
    pub size: (u32, u32),
    pub obstacles: usize,
    pub trail_points: usize,
    /// Frames timed in each phase.
    pub frames: usize,
    /// Trail points appended per frame in the "live run" phase.
    pub points_per_frame: usize,
}

impl Default for BenchConfig {
    fn default() -> Self {
        Self {
            size: (1280, 800),
            obstacles: 200,
            trail_points: 100_000,
            frames: 30,
            points_per_frame: 10,
        }
    }
}

/// Timings of one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseReport {
    pub median: Duration,
    pub mean: Duration,
    pub max: Duration,
    /// Scene bytes uploaded per frame (median), and the egui label pass's.
    pub bytes_uploaded: u64,
    pub label_bytes_uploaded: u64,
    pub draw_calls: u32,
    pub label_draw_calls: u32,
}

/// What the benchmark measured.
#[derive(Debug, Clone)]
pub struct BenchReport {
    pub adapter: String,
    pub backend: String,
    pub sample_count: u32,
    pub config: BenchConfig,
    /// Device and renderer creation.
    pub setup: Duration,
    /// The first frame: pipelines, font atlas, the whole static layer and trail uploaded.
    pub first_frame: Duration,
    pub first_frame_stats: FrameStats,
    /// The same view again (nothing changed but the dynamic layer).
    pub steady: PhaseReport,
    /// A live run: `points_per_frame` new trail points each frame.
    pub live: PhaseReport,
    /// Trail segments on the GPU at the end (points closer than 5 mm are merged).
    pub trail_segments: u64,
}

impl std::fmt::Display for BenchReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let c = &self.config;
        writeln!(
            f,
            "render bench: {}x{}, {} obstacles, {}-point trail ({} GPU segments), MSAA {}x, adapter {} ({})",
            c.size.0,
            c.size.1,
            c.obstacles,
            c.trail_points,
            self.trail_segments,
            self.sample_count,
            self.adapter,
            self.backend
        )?;
        writeln!(f, "  setup (device + renderer):  {:8.2} ms", ms(self.setup))?;
        writeln!(
            f,
            "  first frame (cold upload):  {:8.2} ms, {} B uploaded, {} scene draw calls",
            ms(self.first_frame),
            self.first_frame_stats.bytes_uploaded,
            self.first_frame_stats.draw_calls
        )?;
        for (name, phase) in [
            ("steady frame", &self.steady),
            ("live frame (+points)", &self.live),
        ] {
            writeln!(
                f,
                "  {name:<27} median {:7.2} ms, mean {:7.2} ms, max {:7.2} ms; upload {} B scene + {} B labels; {} scene + {} label draw calls",
                ms(phase.median),
                ms(phase.mean),
                ms(phase.max),
                phase.bytes_uploaded,
                phase.label_bytes_uploaded,
                phase.draw_calls,
                phase.label_draw_calls
            )?;
        }
        Ok(())
    }
}

fn bench_obstacles(count: usize) -> Vec<Obstacle> {
    let columns = 20;
    (0..count)
        .map(|k| {
            let (i, j) = ((k % columns) as f64, (k / columns) as f64);
            let center = DVec2::new(0.6 + i * 0.56, 0.6 + j * 0.7);
            let shape = match k % 4 {
                0 => ObstacleShape::Rectangle {
                    center,
                    half_extents: DVec2::new(0.12, 0.08),
                    angle: k as f64 * 0.3,
                },
                1 => ObstacleShape::Circle {
                    center,
                    radius: 0.1,
                },
                2 => ObstacleShape::Polygon {
                    vertices: vec![
                        center + DVec2::new(-0.12, -0.1),
                        center + DVec2::new(0.12, -0.1),
                        center + DVec2::new(0.12, 0.1),
                        center + DVec2::new(0.0, 0.0),
                        center + DVec2::new(-0.12, 0.1),
                    ],
                },
                _ => ObstacleShape::Wall {
                    from: center - DVec2::new(0.15, 0.05),
                    to: center + DVec2::new(0.15, 0.05),
                    thickness: 0.04,
                },
            };
            Obstacle::new(shape)
        })
        .collect()
}

/// A wandering trail with steps of about 5 mm (a robot at 0.5 m/s sampled every 10 ms) that
/// switches behaviour every 700 points.
fn bench_trail_points(count: usize) -> Vec<(DVec2, Option<Mode>)> {
    (0..count)
        .map(|k| {
            let t = k as f64 * 0.01 / 3.0;
            let p = DVec2::new(
                6.0 + 5.2 * (0.31 * t).sin() * (0.05 * t).cos(),
                4.0 + 3.4 * (0.23 * t).sin(),
            );
            (p, Some(Behaviour::ALL[(k / 700) % 4].mode()))
        })
        .collect()
}

fn phase(frames: &[(Duration, FrameStats)]) -> PhaseReport {
    let mut times: Vec<Duration> = frames.iter().map(|(t, _)| *t).collect();
    times.sort();
    let mut bytes: Vec<u64> = frames.iter().map(|(_, s)| s.bytes_uploaded).collect();
    bytes.sort_unstable();
    let mut label_bytes: Vec<u64> = frames.iter().map(|(_, s)| s.label_bytes_uploaded).collect();
    label_bytes.sort_unstable();
    let n = times.len().max(1);
    let total: Duration = times.iter().sum();
    PhaseReport {
        median: times.get(n / 2).copied().unwrap_or_default(),
        mean: total / n as u32,
        max: times.last().copied().unwrap_or_default(),
        bytes_uploaded: bytes.get(n / 2).copied().unwrap_or_default(),
        label_bytes_uploaded: label_bytes.get(n / 2).copied().unwrap_or_default(),
        draw_calls: frames.last().map(|(_, s)| s.draw_calls).unwrap_or_default(),
        label_draw_calls: frames
            .last()
            .map(|(_, s)| s.label_draw_calls)
            .unwrap_or_default(),
    }
}

/// Runs the benchmark on the adapter `options` pick.
pub fn run_render_bench(
    config: BenchConfig,
    options: HeadlessOptions,
) -> Result<BenchReport, RenderError> {
    let start = Instant::now();
    let mut renderer = HeadlessRenderer::new(options)?;
    let setup = start.elapsed();

    let obstacles = bench_obstacles(config.obstacles);
    let extra = config.points_per_frame * config.frames;
    let points = bench_trail_points(config.trail_points + extra);
    let trail = trail_from_points(&points);
    let overlay = NavOverlay {
        current_target: Some(DVec2::new(2.0, 7.0)),
        markers: vec![DVec2::new(2.0, 7.0)],
        polylines: vec![OverlayPolyline {
            points: vec![
                DVec2::new(1.0, 6.5),
                DVec2::new(3.0, 6.5),
                DVec2::new(3.0, 7.5),
            ],
            active: true,
        }],
        ..NavOverlay::default()
    };
    let render_options = RenderOptions::default();
    let mut view = SceneView {
        arena: Arena {
            min: DVec2::ZERO,
            max: DVec2::new(12.0, 8.0),
            wall_thickness: 0.1,
        },
        obstacles: &obstacles,
        robot: RobotParams::default(),
        pose: Pose::new(DVec2::new(6.0, 4.0), 0.4),
        sonar: SonarParams::default(),
        ranges: Some([0.8, 1.1, 2.0, 3.0, 3.0, 1.4, 0.9]),
        trail: &trail[..config.trail_points],
        target: DVec2::new(10.5, 4.0),
        overlay: &overlay,
        modes: &Behaviour::MODES,
        ghost: None,
        options: &render_options,
        edit_generation: 0,
        time_s: Some(1000.0),
    };
    let camera = default_camera(&view, config.size);

    let start = Instant::now();
    let (_, first_frame_stats) = renderer.render(&view, &camera, config.size)?;
    let first_frame = start.elapsed();

    let mut steady = Vec::with_capacity(config.frames);
    for _ in 0..config.frames {
        let start = Instant::now();
        let (_, stats) = renderer.render(&view, &camera, config.size)?;
        steady.push((start.elapsed(), stats));
    }

    let mut live = Vec::with_capacity(config.frames);
    let mut trail_segments = 0;
    for frame in 1..=config.frames {
        view.trail = &trail[..config.trail_points + frame * config.points_per_frame];
        view.pose = view.trail.last().map(|row| row.pose).unwrap_or(view.pose);
        let start = Instant::now();
        let (_, stats) = renderer.render(&view, &camera, config.size)?;
        live.push((start.elapsed(), stats));
        trail_segments = stats.trail_segments;
    }

    let info = renderer.adapter_info();
    Ok(BenchReport {
        adapter: info.name.clone(),
        backend: format!("{:?}", info.backend),
        sample_count: renderer.sample_count(),
        config,
        setup,
        first_frame,
        first_frame_stats,
        steady: phase(&steady),
        live: phase(&live),
        trail_segments,
    })
}
