//! Trajectory goldens: the trace of each paper scenario with each method, sampled every
//! `STRIDE` steps, is compared with a reviewed CSV under `tests/golden/trajectories/` within
//! `TOLERANCE`, so any behaviour change in the simulation, the controllers or the navigators
//! shows up here without a GPU. `UPDATE_SNAPSHOTS=1` re-blesses; a missing golden fails and writes
//! `NAME.new.csv` beside where it belongs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::scenario::Scenario;

/// One sampled row every this many steps (plus the last step).
const STRIDE: usize = 50;
/// Largest allowed difference in any column (m, rad, or the unitless B_v).
const TOLERANCE: f64 = 1e-6;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/trajectories")
}

fn sampled_trace(scenario_file: &str, method: Method) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(scenario_file);
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let (_, sim) = run_scenario(&scenario, method, None, &controllers).expect("controllers bind");
    let trace = sim.trace();
    let mut out = String::from("step,t_s,x_m,y_m,heading_rad,behaviour_value,virtual_obstacles\n");
    for (i, row) in trace.iter().enumerate() {
        if i % STRIDE == 0 || i + 1 == trace.len() {
            writeln!(
                out,
                "{},{},{},{},{},{},{}",
                i,
                row.time,
                row.pose.position.x,
                row.pose.position.y,
                row.pose.heading,
                row.mode_value.unwrap_or(f64::NAN),
                row.active_polylines
            )
            .expect("writing to a String cannot fail");
        }
    }
    out
}

fn parse(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|line| {
            line.split(',')
                .map(|v| v.parse::<f64>().expect("numeric golden"))
                .collect()
        })
        .collect()
}

fn check(scenario_file: &str, method: Method) {
    let name = format!("{}_{}", scenario_file.trim_end_matches(".ron"), method);
    let golden_path = golden_dir().join(format!("{name}.csv"));
    let actual = sampled_trace(scenario_file, method);
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1" || v == "true") {
        std::fs::create_dir_all(golden_dir()).expect("create golden dir");
        std::fs::write(&golden_path, &actual).expect("write golden");
        return;
    }
    let Ok(expected) = std::fs::read_to_string(&golden_path) else {
        let new_path = golden_path.with_extension("new.csv");
        std::fs::create_dir_all(golden_dir()).expect("create golden dir");
        std::fs::write(&new_path, &actual).expect("write new trace");
        panic!(
            "missing golden {}; wrote {} (UPDATE_SNAPSHOTS=1 blesses)",
            golden_path.display(),
            new_path.display()
        );
    };
    let (expected_rows, actual_rows) = (parse(&expected), parse(&actual));
    let mismatch = if expected_rows.len() != actual_rows.len() {
        Some(format!(
            "{} sampled rows, golden has {}",
            actual_rows.len(),
            expected_rows.len()
        ))
    } else {
        expected_rows.iter().zip(&actual_rows).find_map(|(e, a)| {
            e.iter()
                .zip(a)
                .position(|(x, y)| !((x - y).abs() <= TOLERANCE || (x.is_nan() && y.is_nan())))
                .map(|column| {
                    format!(
                        "step {}: column {column} is {} , golden {}",
                        a[0], a[column], e[column]
                    )
                })
        })
    };
    if let Some(message) = mismatch {
        let new_path = golden_path.with_extension("new.csv");
        std::fs::write(&new_path, &actual).expect("write new trace");
        panic!(
            "{name}: trajectory differs from its golden: {message}; actual in {}",
            new_path.display()
        );
    }
}

#[test]
fn simple_field_paper() {
    check("simple_field.ron", Method::Paper);
}
#[test]
fn simple_field_baseline() {
    check("simple_field.ron", Method::Baseline);
}
#[test]
fn deep_u_trap_paper() {
    check("deep_u_trap.ron", Method::Paper);
}
#[test]
fn deep_u_trap_baseline() {
    check("deep_u_trap.ron", Method::Baseline);
}
#[test]
fn complex_field_paper() {
    check("complex_field.ron", Method::Paper);
}
#[test]
fn complex_field_baseline() {
    check("complex_field.ron", Method::Baseline);
}
#[test]
fn complex_field_deep_trap_paper() {
    check("complex_field_deep_trap.ron", Method::Paper);
}
#[test]
fn complex_field_deep_trap_baseline() {
    check("complex_field_deep_trap.ron", Method::Baseline);
}
