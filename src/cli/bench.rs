//! `fuzzynav bench`: how fast the hot paths are, in generated scenes of 50, 500 and 5,000
//! obstacles (`bench::scene`, one density), on one core, and how a batch scales from one
//! thread to two. Every figure of issue 15 has a line here and a criterion bench in
//! `benches/sim.rs`.
//!
//! Each measurement is one [`measure`] call, so adding a navigation method is one more line in
//! [`run`] through [`measure_navigator`]; the measuring itself is the library's
//! ([`crate::bench`]), this prints it.

use std::time::Duration;

use crate::bench::scene::{BENCH_SCENE_SIZES, BenchScene};
use crate::bench::throughput::{
    ScalingRow, ThroughputOptions, batch_scaling, load_average, scenario_throughput_with,
};
use crate::bench::{Measurement, measure, measure_navigator};
use crate::nav::{Controllers, Method};
use crate::sim::SonarRing;
use crate::sim::reference::GoToGoal;

/// Options of `fuzzynav bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Seconds spent on each measurement in the first scene (a quarter of it in the others).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Obstacle counts of the generated scenes, comma-separated. Every scene measures the ring
    /// read, go-to-goal, proposed and baseline; the first also the paper variant.
    #[arg(long, value_delimiter = ',', default_values_t = BENCH_SCENE_SIZES)]
    pub obstacles: Vec<usize>,
    /// Seed of the generated scenes.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Skip the whole-scenario throughput of the paper's four scenarios.
    #[arg(long)]
    pub(crate) no_scenarios: bool,
    /// Skip the batch scaling measurement (1 thread, then 2).
    #[arg(long)]
    pub(crate) no_scaling: bool,
    /// What a user's controller files cost per step: every measurement runs with them.
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

/// Ring reads per second at the scene's free poses, in turn.
fn measure_ring(scene: &BenchScene, budget: Duration) -> Measurement {
    let config = &scene.config;
    let sonar = SonarRing::with_body_radius(config.sonar, config.robot.body_radius);
    let mut index = 0;
    measure(
        "sonar ring read (7 exact cones)",
        "ring reads",
        budget,
        || {
            for _ in 0..256 {
                let pose = scene.poses[index % scene.poses.len()];
                std::hint::black_box(sonar.read_exact(&scene.world, pose));
                index += 1;
            }
            256
        },
    )
}

/// The measurements of one scene: the ring read, a step of go-to-goal (the simulation without
/// a controller, to tell its cost from the navigators') and a step of each method.
fn measure_scene(
    scene: &BenchScene,
    budget: Duration,
    methods: &[Method],
    controllers: &Controllers,
    seed: u64,
) -> anyhow::Result<Vec<Measurement>> {
    let mut results = vec![
        measure_ring(scene, budget),
        measure_navigator("step, go-to-goal", budget, scene, || {
            Box::new(GoToGoal::default())
        }),
    ];
    for &method in methods {
        // Binding can only fail for a broken controller definition; check it once here.
        crate::nav::build_navigator(method, controllers, seed)?;
        results.push(measure_navigator(
            &format!("step, {method}"),
            budget,
            scene,
            || {
                crate::nav::build_navigator(method, controllers, seed)
                    .expect("the same controllers bound a moment ago")
            },
        ));
    }
    Ok(results)
}

/// `println!` through [`crate::cli::print_out`]: a closed pipe ends the bench quietly.
macro_rules! out {
    ($($arg:tt)*) => {
        crate::cli::print_out(&format!("{}\n", format_args!($($arg)*)))?
    };
}

fn print_measurements(results: &[Measurement]) -> anyhow::Result<()> {
    for m in results {
        out!(
            "{:<36} {:>12.0} {}/s  ({} in {:.2} s) {}",
            m.name,
            m.per_second(),
            m.unit,
            m.count,
            m.elapsed.as_secs_f64(),
            m.note
        );
    }
    Ok(())
}

/// Cost per unit in every scene against the first: what grows with the obstacle count.
fn print_growth(scenes: &[(usize, Vec<Measurement>)]) -> anyhow::Result<()> {
    let Some((first_count, first)) = scenes.first() else {
        return Ok(());
    };
    if scenes.len() < 2 {
        return Ok(());
    }
    out!("\ncost per unit against {first_count} obstacles:");
    let mut header = format!("{:<36}", "");
    for (count, _) in scenes {
        header.push_str(&format!(" {:>16}", format!("{count} obstacles")));
    }
    out!("{header}");
    for base in first {
        let mut line = format!("{:<36}", base.name);
        let mut any = false;
        for (_, results) in scenes {
            match results.iter().find(|m| m.name == base.name) {
                Some(m) if base.nanos_per_unit() > 0.0 => {
                    any = true;
                    line.push_str(&format!(
                        " {:>8.0} ns {:>4.2}x",
                        m.nanos_per_unit(),
                        m.nanos_per_unit() / base.nanos_per_unit()
                    ));
                }
                _ => line.push_str(&format!(" {:>16}", "-")),
            }
        }
        if any {
            out!("{line}");
        }
    }
    Ok(())
}

/// The batch scaling measurement: the paper's four scenarios × both methods × 8 seeds, on one
/// thread and then on two; rows must be identical.
fn measure_scaling(controllers: &Controllers) -> anyhow::Result<Vec<ScalingRow>> {
    let paths: Vec<std::path::PathBuf> = crate::cli::compare::PAPER_SCENARIOS
        .iter()
        .map(std::path::PathBuf::from)
        .collect();
    let scenarios = crate::batch::collect_scenarios(&paths)?;
    let config = crate::batch::BatchConfig {
        methods: Method::ALL.to_vec(),
        seeds: 0..8,
        progress: false,
        ..crate::batch::BatchConfig::default()
    };
    Ok(batch_scaling(&scenarios, &config, controllers, &[1, 2])?)
}

fn print_scaling(rows: &[ScalingRow]) -> anyhow::Result<()> {
    out!(
        "\nbatch scaling, the paper's 4 scenarios x 2 methods x 8 seeds (load {}):",
        load_average().unwrap_or_else(|| "unknown".into())
    );
    let Some(one) = rows.first() else {
        return Ok(());
    };
    for row in rows {
        let cpu = row
            .cpu_time_s
            .map_or_else(|| "-".to_string(), |c| format!("{c:.2}"));
        let cpus_used = row.cpu_time_s.map_or_else(
            || "-".to_string(),
            |c| format!("{:.2}", c / row.wall_time_s),
        );
        out!(
            "{} threads: {} runs in {:.2} s ({:.1} runs/s), {} CPU-s ({} CPUs busy), \
             speed-up x{:.2}",
            row.threads,
            row.runs,
            row.wall_time_s,
            row.runs_per_second(),
            cpu,
            cpus_used,
            one.wall_time_s / row.wall_time_s
        );
    }
    Ok(())
}

/// Which controller files the figures were measured with, for the first lines of the output.
fn controller_sources(args: &super::ControllerArgs) -> String {
    let name = |path: &Option<std::path::PathBuf>| {
        path.as_ref()
            .map_or_else(|| "built-in".to_string(), |p| p.display().to_string())
    };
    format!(
        "behaviour {}, motion {}, virtual targets {}",
        name(&args.behaviour),
        name(&args.motion),
        name(&args.virtual_targets)
    )
}

/// Runs every measurement and prints one line each.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        anyhow::bail!("--seconds must be positive, got {}", args.seconds);
    }
    anyhow::ensure!(!args.obstacles.is_empty(), "--obstacles names no scene");
    let controllers = args.controllers.controllers()?;
    out!(
        "load average {}",
        load_average().unwrap_or_else(|| "unknown".into())
    );
    out!("controllers: {}", controller_sources(&args.controllers));
    let mut scenes = Vec::new();
    for (i, &count) in args.obstacles.iter().enumerate() {
        let scene = BenchScene::new(count, args.seed);
        let side = scene.config.arena.max.x;
        out!(
            "\nscene: {} obstacles ({} parry2d shapes with the arena walls), {side:.0} x {side:.0} m, seed {}",
            scene.config.obstacles.len(),
            scene.world.shape_count(),
            args.seed
        );
        let (budget, methods): (Duration, &[Method]) = if i == 0 {
            (Duration::from_secs_f64(args.seconds), &Method::EVERY)
        } else {
            (Duration::from_secs_f64(args.seconds / 4.0), &Method::ALL)
        };
        let results = measure_scene(&scene, budget, methods, &controllers, args.seed)?;
        print_measurements(&results)?;
        scenes.push((count, results));
    }
    print_growth(&scenes)?;
    if !args.no_scaling {
        print_scaling(&measure_scaling(&controllers)?)?;
    }
    if !args.no_scenarios {
        out!("\nthe paper's scenarios, one core:");
        let rows = scenario_throughput_with(
            &crate::cli::compare::PAPER_SCENARIOS,
            &ThroughputOptions::default(),
            &controllers,
        )?;
        crate::cli::print_out(&crate::bench::throughput::throughput_table(&rows))?;
    }
    Ok(())
}
