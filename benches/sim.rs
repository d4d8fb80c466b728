//! `cargo bench`: the hot paths one at a time — one fuzzy inference of each controller, one
//! sonar-ring read, one full simulation step of each method, and one whole paper scenario of
//! each method — on the paper's complex field (`scenarios/complex_field.ron`) unless named.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use fuzzynav::experiment::build_simulation;
use fuzzynav::nav::{ControllerKind, Controllers, Method};
use fuzzynav::scenario::Scenario;
use fuzzynav::sim::{Simulation, StepStatus, World};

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

criterion_group!(
    benches,
    fuzzy_inference,
    sonar_read,
    full_step,
    whole_scenario
);
criterion_main!(benches);
