//! Snapshots of the paper's four environments after a full run of each method, rendered headless
//! on the software rasterizer and compared with reviewed goldens in `tests/snapshots/` by the
//! metric of `tests/common/snapshot.rs` (a pixel differs when a channel differs by more than 8; at most
//! 0.1 % of pixels may differ). `UPDATE_SNAPSHOTS=1` re-blesses; a failure writes
//! `NAME.new.png` and `NAME.diff.png` beside the golden.

use crate::common::snapshot as snap;

use std::path::Path;

use fuzzynav::experiment::run_scenario;
use fuzzynav::nav::{Controllers, Method};
use fuzzynav::render::{HeadlessOptions, HeadlessRenderer, RenderOptions, SceneView};
use fuzzynav::scenario::Scenario;

fn check(scenario_file: &str, method: Method) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::load(&root.join("scenarios").join(scenario_file))
        .unwrap_or_else(|e| panic!("{e}"));
    let controllers = Controllers::defaults().expect("embedded controllers parse");
    let (_, sim) = run_scenario(&scenario, method, None, &controllers).expect("controllers bind");
    let overlay = sim.navigator_overlay();
    let options = RenderOptions::default();
    let view = SceneView::from_simulation(&sim, &overlay, &options);
    let mut renderer = HeadlessRenderer::new(HeadlessOptions {
        software: true,
        no_msaa: false,
    })
    .unwrap_or_else(|error| panic!("snapshot tests need the software rasterizer: {error}"));
    let (image, _) = renderer
        .render_fitted(&view, (960, 640))
        .unwrap_or_else(|error| panic!("{error}"));
    let name = format!(
        "paper_{}_{}",
        scenario_file.trim_end_matches(".ron"),
        method
    );
    if let Err(error) = snap::check(&root.join("tests/snapshots"), &name, &image) {
        panic!("{error}");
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
