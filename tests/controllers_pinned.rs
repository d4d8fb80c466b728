//! The three built-in controllers, pinned: each is exported by our engine and evaluated by
//! fuzzylite 6 on a grid of inputs (`scripts/controller-reference.sh`, outputs committed under
//! `tests/fll/controllers/`), and our engine must give the same values. This pins every rule and
//! term: a change to a controller shows up here, and fuzzylite users get what we compute.
//!
//! Tolerances: weighted-average outputs (behaviour, virtual targets) within 1e-9; centroid
//! outputs (motion) within 1e-6 of the output range in our sampled mode at fuzzylite's
//! resolution, and within 1e-5 of the range in our exact mode (the difference is fuzzylite's
//! sampling error, not ours).

use std::path::Path;

use fuzzynav::fuzzy::{Engine, Integration};
use fuzzynav::nav::ControllerKind;

fn read_rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            line.split_whitespace()
                .map(|v| v.parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

fn check(kind: ControllerKind, exact_tolerance: f64, sampled_tolerance: f64) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fll/controllers");
    let name = kind.name();
    let inputs = read_rows(&dir.join(format!("{name}.inputs.fld")));
    let expected = read_rows(&dir.join(format!("{name}.fuzzylite.fld")));
    assert_eq!(
        inputs.len(),
        expected.len(),
        "{name}: grid and reference differ in length"
    );
    let exact = Engine::from_fll(kind.default_fll()).expect("built-in controller parses");
    // The exported file is what fuzzylite evaluated; it must be the same engine.
    let exported =
        std::fs::read_to_string(dir.join(format!("{name}.exported.fll"))).expect("exported file");
    assert_eq!(
        Engine::from_fll(&exported).expect("export parses"),
        exact,
        "{name}: export is stale"
    );
    let sampled = exact.clone().with_integration(Integration::Sampled);
    for (engine, tolerance, mode) in [
        (&exact, exact_tolerance, "exact"),
        (&sampled, sampled_tolerance, "sampled"),
    ] {
        let mut scratch = engine.scratch();
        let mut outputs = vec![0.0; engine.outputs().len()];
        let mut worst = 0.0f64;
        for (row, (input, reference)) in inputs.iter().zip(&expected).enumerate() {
            engine.evaluate(input, &mut outputs, &mut scratch);
            for (o, (&ours, &theirs)) in outputs.iter().zip(reference).enumerate() {
                let (lo, hi) = engine.outputs()[o].range();
                let error = (ours - theirs).abs() / (hi - lo);
                worst = worst.max(error);
                assert!(
                    error <= tolerance || (ours.is_nan() && theirs.is_nan()),
                    "{name} ({mode}) row {row} {input:?}: output {o} is {ours}, fuzzylite {theirs}"
                );
            }
        }
        println!(
            "{name} {mode}: worst error {worst:e} of range over {} rows",
            inputs.len()
        );
    }
}

#[test]
fn behaviour_controller_matches_fuzzylite() {
    check(ControllerKind::Behaviour, 1e-9, 1e-9);
}

#[test]
fn motion_controller_matches_fuzzylite() {
    check(ControllerKind::Motion, 1e-5, 1e-6);
}

#[test]
fn virtual_targets_controller_matches_fuzzylite() {
    check(ControllerKind::VirtualTargets, 1e-9, 1e-9);
}

/// The reference values of paper-spec §3 and §4, which fixed the rule bases.
#[test]
fn spec_reference_values() {
    let behaviour = Engine::from_fll(ControllerKind::Behaviour.default_fll()).expect("parses");
    let mut scratch = behaviour.scratch();
    let mut out = [0.0];
    for (inputs, expected) in [
        ([3.0, 3.0, 3.0, 6.0], 1.0),
        ([2.0, 3.0, 3.0, 0.0], 0.8333),
        ([0.0, 0.0, 0.0, 0.0], 0.0),
        ([0.0, 1.0, 3.0, -20.0], 0.3333),
        ([1.0, 0.0, 0.0, 30.0], 0.2222),
        ([3.0, 1.0, 3.0, 0.0], 0.0),
        ([0.0, 1.0, 0.0, 0.0], 0.6667),
        ([1.0, 3.0, 1.0, 0.0], 0.6667),
        ([3.0, 3.0, 3.0, 90.0], 0.6667),
    ] {
        // input order in the file: n_left, n_front, n_right, phi_target_deg
        behaviour.evaluate(&inputs, &mut out, &mut scratch);
        assert!(
            (out[0] - expected).abs() < 1e-4,
            "{inputs:?}: {} vs {expected}",
            out[0]
        );
    }
    let motion = Engine::from_fll(ControllerKind::Motion.default_fll()).expect("parses");
    let mut scratch = motion.scratch();
    let mut out = [0.0; 2];
    for (inputs, expected) in [
        ([0.0, 5.0, 0.0, 3.0], [9.168, 9.168]),
        ([0.0, 5.0, 40.0, 3.0], [0.714, 6.669]),
        ([0.0, 5.0, -90.0, 3.0], [5.0, -5.0]),
        ([0.0, 0.5, 10.0, 3.0], [2.744, 3.613]),
        ([1.0 / 3.0, 5.0, 0.0, 0.5], [4.5, 7.5]),
        ([2.0 / 3.0, 5.0, 0.0, 1.0], [0.633, 5.633]),
        ([0.5, 5.0, 0.0, 0.6], [1.777, 6.25]),
        ([1.0, 5.0, 120.0, 2.0], [-5.0, 2.5]),
    ] {
        motion.evaluate(&inputs, &mut out, &mut scratch);
        for (ours, theirs) in out.iter().zip(expected) {
            assert!(
                (ours - theirs).abs() <= 0.02,
                "{inputs:?}: {out:?} vs {expected:?}"
            );
        }
    }
}
