//! `fuzzynav bench`: how fast the hot paths are, in a fixed 50-obstacle scene built in code.
//!
//! Each measurement is one [`measure`] call, so adding a navigation method is one more line in
//! [`run`] through [`measure_navigator`].

use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use crate::sim::reference::GoToGoal;
use crate::sim::{
    Arena, DVec2, Navigator, Obstacle, ObstacleShape, Outcome, Pose, Simulation, SimulationConfig,
    SonarRing, StepStatus, TimeoutReason, World,
};

/// Options of `fuzzynav bench`.
#[derive(Debug, Clone, clap::Args)]
pub struct BenchArgs {
    /// Seconds spent on each measurement.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Obstacles in the generated scene.
    #[arg(long, default_value_t = 50)]
    pub obstacles: usize,
    /// Seed of the generated scene.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Skip the whole-scenario throughput of the paper's four scenarios.
    #[arg(long)]
    pub no_scenarios: bool,
}

/// One measured rate: `count` units of work in `elapsed`.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// What was measured.
    pub name: String,
    /// What one unit is ("ring reads", "steps"), for the printout.
    pub unit: &'static str,
    /// Units done.
    pub count: u64,
    /// Wall-clock time they took.
    pub elapsed: Duration,
    /// Extra context for the printout (e.g. how the runs ended); empty when none.
    pub note: String,
}

impl Measurement {
    /// Units per second (0 when nothing was timed).
    pub fn per_second(&self) -> f64 {
        let seconds = self.elapsed.as_secs_f64();
        if seconds > 0.0 {
            self.count as f64 / seconds
        } else {
            0.0
        }
    }
}

/// Calls `batch` (which returns how many units it did) until `budget` has passed.
pub fn measure(
    name: &str,
    unit: &'static str,
    budget: Duration,
    mut batch: impl FnMut() -> u64,
) -> Measurement {
    let start = Instant::now();
    let mut count = 0;
    while start.elapsed() < budget {
        count += batch();
    }
    Measurement {
        name: name.to_owned(),
        unit,
        count,
        elapsed: start.elapsed(),
        note: String::new(),
    }
}

/// Whole simulation steps per second of a navigator in the scene, restarting from the next
/// start/target pair whenever a run ends (trace off, loop detection after 20 s).
pub fn measure_navigator(
    name: &str,
    budget: Duration,
    config: &SimulationConfig,
    endpoints: &[(Pose, DVec2)],
    make: impl Fn() -> Box<dyn Navigator>,
) -> Measurement {
    let build = |k: usize| {
        let mut run = config.clone();
        if let Some((start, target)) = endpoints.get(k % endpoints.len().max(1)) {
            run.start = *start;
            run.target = *target;
        }
        run.record_trace = false;
        run.loop_timeout = Some(20.0);
        Simulation::new(run, make())
    };
    let mut runs = 0;
    let mut tally = [0_u64; 4]; // reached, collided, time limit, loop
    let mut sim = build(runs);
    let mut measurement = measure(name, "steps", budget, || {
        for _ in 0..1000 {
            if let StepStatus::Finished(outcome) = sim.step() {
                tally[match outcome {
                    Outcome::ReachedTarget => 0,
                    Outcome::Collided { .. } => 1,
                    Outcome::TimedOut {
                        reason: TimeoutReason::TimeLimit,
                    } => 2,
                    Outcome::TimedOut {
                        reason: TimeoutReason::Loop,
                    } => 3,
                }] += 1;
                runs += 1;
                sim = build(runs);
            }
        }
        1000
    });
    measurement.note = format!(
        "{runs} runs ended: {} reached, {} collided, {} time limit, {} loop",
        tally[0], tally[1], tally[2], tally[3]
    );
    measurement
}

/// A 20×20 m arena with `count` seeded random rectangles, circles and star-shaped (concave)
/// polygons of 0.2–0.8 m, kept off the corners (1.5, 1.5) and (18.5, 18.5).
pub fn bench_scene(count: usize, seed: u64) -> SimulationConfig {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let arena = Arena {
        min: DVec2::ZERO,
        max: DVec2::splat(20.0),
        wall_thickness: 0.1,
    };
    let keep_clear = [DVec2::splat(1.5), DVec2::splat(18.5)];
    let mut obstacles = Vec::with_capacity(count);
    while obstacles.len() < count {
        let center = DVec2::new(rng.random_range(1.0..19.0), rng.random_range(1.0..19.0));
        let size = rng.random_range(0.2..0.8);
        if keep_clear.iter().any(|p| p.distance(center) < size + 1.0) {
            continue;
        }
        let shape = match obstacles.len() % 3 {
            0 => ObstacleShape::Rectangle {
                center,
                half_extents: DVec2::new(size, rng.random_range(0.1..size)),
                angle: rng.random_range(-3.1..3.1),
            },
            1 => ObstacleShape::Circle {
                center,
                radius: size,
            },
            _ => {
                let n = rng.random_range(5..9);
                let vertices = (0..n)
                    .map(|k| {
                        let angle = std::f64::consts::TAU * k as f64 / n as f64;
                        let radius = if k % 2 == 0 {
                            size
                        } else {
                            size * rng.random_range(0.3..0.7)
                        };
                        center + DVec2::from_angle(angle) * radius
                    })
                    .collect();
                ObstacleShape::Polygon { vertices }
            }
        };
        obstacles.push(Obstacle::new(shape));
    }
    SimulationConfig {
        arena,
        obstacles,
        start: Pose::new(keep_clear[0], 0.0),
        target: keep_clear[1],
        ..SimulationConfig::default()
    }
}

/// Seeded random poses whose body disc is clear of every obstacle.
fn free_poses(world: &World, count: usize, body_radius: f64, rng: &mut Pcg64Mcg) -> Vec<Pose> {
    let mut poses = Vec::with_capacity(count);
    while poses.len() < count {
        let position = DVec2::new(rng.random_range(0.5..19.5), rng.random_range(0.5..19.5));
        if world.distance_to_obstacles(position).0 > body_radius + 0.05 {
            poses.push(Pose::new(position, rng.random_range(-3.1..3.1)));
        }
    }
    poses
}

/// Runs every measurement and prints one line each.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    if !(args.seconds.is_finite() && args.seconds > 0.0) {
        anyhow::bail!("--seconds must be positive, got {}", args.seconds);
    }
    let budget = Duration::from_secs_f64(args.seconds);
    let config = bench_scene(args.obstacles, args.seed);
    let world = World::new(config.arena, config.obstacles.clone());
    let sonar = SonarRing::with_body_radius(config.sonar, config.robot.body_radius);
    let mut rng = Pcg64Mcg::seed_from_u64(args.seed);
    let poses = free_poses(&world, 1024, config.robot.body_radius, &mut rng);
    let endpoints: Vec<(Pose, DVec2)> = poses
        .chunks_exact(2)
        .map(|pair| (pair[0], pair[1].position))
        .collect();

    println!(
        "scene: {} obstacles ({} parry2d shapes with the arena walls), 20 x 20 m, seed {}",
        config.obstacles.len(),
        world.shape_count(),
        args.seed
    );
    let mut results = Vec::new();
    let mut index = 0;
    results.push(measure(
        "sonar ring read (7 exact cones)",
        "ring reads",
        budget,
        || {
            for _ in 0..256 {
                let readings = sonar.read_exact(&world, poses[index % poses.len()]);
                std::hint::black_box(readings);
                index += 1;
            }
            256
        },
    ));
    results.push(measure_navigator(
        "step, go-to-goal",
        budget,
        &config,
        &endpoints,
        || Box::new(GoToGoal::default()),
    ));
    let controllers = crate::nav::Controllers::defaults()?;
    for method in crate::nav::Method::EVERY {
        let name = format!("step, {method}");
        // Binding can only fail for a broken controller definition; check it once here.
        crate::nav::build_navigator(method, &controllers, args.seed)?;
        results.push(measure_navigator(
            &name,
            budget,
            &config,
            &endpoints,
            || {
                crate::nav::build_navigator(method, &controllers, args.seed)
                    .expect("the same controllers bound a moment ago")
            },
        ));
    }
    for m in &results {
        println!(
            "{:<36} {:>12.0} {}/s  ({} in {:.2} s) {}",
            m.name,
            m.per_second(),
            m.unit,
            m.count,
            m.elapsed.as_secs_f64(),
            m.note
        );
    }
    if !args.no_scenarios {
        println!("\nthe paper's scenarios, one core:");
        crate::batch::scenario_throughput(&crate::cli::compare::PAPER_SCENARIOS)?;
    }
    Ok(())
}
