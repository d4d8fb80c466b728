//! `cargo bench`: the hot paths one at a time — one fuzzy inference of each controller, one
//! sonar-ring read, one full simulation step of each method, and one whole paper scenario of
//! each method — on the paper's complex field (`scenarios/complex_field.ron`) unless named;
//! the ring read and the step again in the generated scenes of 50, 500 and 5,000 obstacles
//! (`bench::scene`, one density); and one small batch on 1 and 2 threads. These are the
//! figures of issue 15; `fuzzynav bench` prints the same ones without criterion.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fuzzynav::batch::{BatchConfig, collect_scenarios, run_batch};
use fuzzynav::bench::scene::{BENCH_SCENE_SIZES, BenchScene};
use fuzzynav::experiment::build_simulation;
use fuzzynav::nav::{ControllerKind, Controllers, Method};
use fuzzynav::scenario::Scenario;
use fuzzynav::sim::{Simulation, SonarRing, StepStatus, World};

const COMPLEX: &str = "scenarios/complex_field.ron";
const PAPER: [&str; 4] = [
    "scenarios/simple_field.ron",
    "scenarios/complex_field.ron",
    "scenarios/deep_u_trap.ron",
    "scenarios/complex_field_deep_trap.ron",
];

fn load(path: &str) -> Scenario {
    Scenario::load(Path::new(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn simulation(scenario: &Scenario, method: Method, controllers: &Controllers) -> Simulation {
    let mut sim = build_simulation(scenario, method, None, controllers).unwrap();
    sim.set_record_trace(false);
    sim
}

/// One evaluation of each default controller, cycling through 64 input vectors spread over
/// the input ranges so no single rule path is measured.
fn fuzzy_inference(c: &mut Criterion) {
    let controllers = Controllers::defaults().unwrap();
    let mut group = c.benchmark_group("fuzzy_inference");
    for kind in ControllerKind::ALL {
        let engine = controllers.get(kind).clone();
        let inputs: Vec<Vec<f64>> = (0..64)
            .map(|k| {
                engine
                    .inputs()
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        let (lo, hi) = v.range();
                        let t = ((k * 7 + i * 13) % 64) as f64 / 63.0;
                        lo + t * (hi - lo)
                    })
                    .collect()
            })
            .collect();
        let mut outputs = vec![0.0; engine.outputs().len()];
        let mut scratch = engine.scratch();
        let mut k = 0;
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                k = (k + 1) % inputs.len();
                engine.evaluate(black_box(&inputs[k]), &mut outputs, &mut scratch);
                black_box(&outputs);
            })
        });
    }
    group.finish();
}

/// One exact read of the seven-sonar ring along a recorded trajectory of the complex field.
fn sonar_read(c: &mut Criterion) {
    let scenario = load(COMPLEX);
    let controllers = Controllers::defaults().unwrap();
    let mut sim = build_simulation(&scenario, Method::Proposed, None, &controllers).unwrap();
    sim.run_to_end();
    let poses: Vec<_> = sim.trace().iter().map(|row| row.pose).collect();
    assert!(!poses.is_empty());
    let config = scenario.simulation_config();
    let world = World::new(config.arena, config.obstacles.clone());
    let ring = sim.sonar().clone();
    let mut k = 0;
    c.bench_function("sonar_ring_read/complex_field", |b| {
        b.iter(|| {
            k = (k + 1) % poses.len();
            black_box(ring.read_exact(&world, black_box(poses[k])))
        })
    });
}

/// One full step (sense, decide, integrate, check) of each method on the complex field,
/// starting the run over when it ends.
fn full_step(c: &mut Criterion) {
    let scenario = load(COMPLEX);
    let controllers = Controllers::defaults().unwrap();
    let mut group = c.benchmark_group("step/complex_field");
    for method in Method::ALL {
        let mut sim = simulation(&scenario, method, &controllers);
        group.bench_function(method.name(), |b| {
            b.iter(|| {
                if let StepStatus::Finished(_) = sim.step() {
                    sim = simulation(&scenario, method, &controllers);
                }
            })
        });
    }
    group.finish();
}

/// One whole run of each paper scenario with each method (trace off), start to end.
fn whole_scenario(c: &mut Criterion) {
    let controllers = Controllers::defaults().unwrap();
    let mut group = c.benchmark_group("scenario");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for path in PAPER {
        let scenario = load(path);
        let stem = Path::new(path)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        for method in Method::ALL {
            group.bench_function(format!("{stem}/{}", method.name()), |b| {
                b.iter(|| {
                    let mut sim = simulation(&scenario, method, &controllers);
                    black_box(sim.run_to_end())
                })
            });
        }
    }
    group.finish();
}

/// One exact ring read at the free poses of each bench scene, in turn.
fn scene_sonar_read(c: &mut Criterion) {
    let mut group = c.benchmark_group("sonar_ring_read");
    for count in BENCH_SCENE_SIZES {
        let scene = BenchScene::new(count, 1);
        let config = &scene.config;
        let ring = SonarRing::with_body_radius(config.sonar, config.robot.body_radius);
        let mut k = 0;
        group.bench_function(format!("scene_{count}"), |b| {
            b.iter(|| {
                k = (k + 1) % scene.poses.len();
                black_box(ring.read_exact(&scene.world, black_box(scene.poses[k])))
            })
        });
    }
    group.finish();
}

/// One full step of each method in each bench scene, from start/target pair to pair (trace
/// off, loop detection after 20 s). Only the steps are timed (`iter_custom`): building the
/// next run (BVH, memory grid) is left out, as in `fuzzynav bench`.
fn scene_step(c: &mut Criterion) {
    let controllers = Controllers::defaults().unwrap();
    for count in BENCH_SCENE_SIZES {
        let scene = BenchScene::new(count, 1);
        let mut group = c.benchmark_group(format!("step/scene_{count}"));
        for method in Method::ALL {
            let make = |k: usize| {
                let navigator = fuzzynav::nav::build_navigator(method, &controllers, 1).unwrap();
                Simulation::new(scene.run_config(k), navigator)
            };
            let mut runs = 0;
            let mut sim = make(runs);
            group.bench_function(method.name(), |b| {
                b.iter_custom(|iters| {
                    let mut timed = Duration::ZERO;
                    let mut done = 0;
                    while done < iters {
                        let started = std::time::Instant::now();
                        let mut finished = false;
                        while done < iters {
                            done += 1;
                            if let StepStatus::Finished(_) = sim.step() {
                                finished = true;
                                break;
                            }
                        }
                        timed += started.elapsed();
                        if finished {
                            runs += 1;
                            sim = make(runs);
                        }
                    }
                    timed
                })
            });
        }
        group.finish();
    }
}

/// One batch — the paper's four scenarios × proposed, baseline × 2 seeds, noise and jitter —
/// on 1 and on 2 threads: the ratio of the two times is the 2-thread scaling (compare on an
/// idle machine; `scripts/batch-scaling.sh` also reports CPU time and the load).
fn batch_scaling(c: &mut Criterion) {
    let paths: Vec<std::path::PathBuf> = PAPER.iter().map(std::path::PathBuf::from).collect();
    let scenarios = collect_scenarios(&paths).unwrap();
    let controllers = Controllers::defaults().unwrap();
    let mut group = c.benchmark_group("batch_scaling");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    for threads in [1, 2] {
        let config = BatchConfig {
            methods: Method::ALL.to_vec(),
            seeds: 0..2,
            jitter: fuzzynav::batch::Jitter {
                start_m: 0.1,
                target_m: 0.1,
                obstacle_m: 0.05,
                sonar_noise_std_m: Some(0.01),
                ..fuzzynav::batch::Jitter::default()
            },
            threads: Some(threads),
            progress: false,
            ..BatchConfig::default()
        };
        group.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(run_batch(&scenarios, &config, &controllers).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    fuzzy_inference,
    sonar_read,
    scene_sonar_read,
    full_step,
    scene_step,
    whole_scenario,
    batch_scaling
);
criterion_main!(benches);
