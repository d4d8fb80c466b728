//! Parity with fuzzylite 6 and FLL round trips. Reference data under tests/fll/ is produced
//! by scripts/fuzzylite-reference.sh, so this test needs no fuzzylite installed.

use std::path::PathBuf;

use fuzzynav_fuzzy::{Defuzzifier, Engine, Integration};

const ENGINES: [&str; 4] = [
    "mamdani_min_max_centroid",
    "product_sum_bisector_mom",
    "weighted_average",
    "bench_4in_2out_25rules",
];

fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fll")
        .join(name)
}

fn read(name: &str) -> String {
    std::fs::read_to_string(path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn engine(name: &str) -> Engine {
    Engine::from_fll(&read(&format!("{name}.fll"))).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn rows(name: &str) -> Vec<Vec<f64>> {
    read(name)
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|w| {
                    w.parse::<f64>()
                        .unwrap_or_else(|_| panic!("{name}: bad number {w}"))
                })
                .collect()
        })
        .collect()
}

/// Writes (with UPDATE_SNAPSHOTS=1, the variable every golden uses) or checks the committed exports that fuzzylite was run on.
#[test]
fn bless_exports() {
    for name in ENGINES {
        let e = engine(name);
        let out = e.to_fll();
        let golden = format!("{name}.export.fll");
        if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1" || v == "true") {
            std::fs::write(path(&golden), &out).expect("write export");
        } else {
            assert_eq!(
                out,
                read(&golden),
                "{name}: export changed; rerun the reference script"
            );
        }
    }
}

#[test]
fn round_trip_import_export_import_is_identical() {
    for name in ENGINES {
        let e = engine(name);
        let again = Engine::from_fll(&e.to_fll()).expect("re-import");
        assert_eq!(e, again, "{name}");
        assert_eq!(e.to_fll(), again.to_fll(), "{name}");
    }
}

#[test]
fn fuzzylite_reexport_imports_to_the_same_engine() {
    for name in ENGINES {
        let e = engine(name);
        let fl6 = Engine::from_fll(&read(&format!("{name}.fl6.fll")))
            .unwrap_or_else(|err| panic!("{name}.fl6.fll: {err}"));
        assert_eq!(e, fl6, "{name}");
    }
}

fn close(ours: f64, theirs: f64, tol: f64) -> bool {
    (ours.is_nan() && theirs.is_nan()) || (ours - theirs).abs() <= tol
}

fn parity(name: &str, stride: usize) {
    let e = engine(name);
    let sampled = e.with_integration(Integration::Sampled);
    let inputs = rows(&format!("{name}.in.fld"));
    let refs = rows(&format!("{name}.ref.fld"));
    assert_eq!(
        inputs.len(),
        refs.len(),
        "{name}: grid and reference differ in length"
    );
    let mut s = e.scratch();
    let mut y = vec![0.0; e.outputs().len()];
    let mut ye = vec![0.0; e.outputs().len()];
    let mut max_err = vec![0.0_f64; e.outputs().len()];
    let mut max_exact = vec![0.0_f64; e.outputs().len()];
    for (k, (x, r)) in inputs.iter().zip(&refs).enumerate().step_by(stride) {
        assert_eq!(r.len(), y.len());
        sampled.evaluate(x, &mut y, &mut s);
        e.evaluate(x, &mut ye, &mut s);
        for (o, v) in e.outputs().iter().enumerate() {
            let (lo, hi) = v.range();
            let tol = match v.defuzzifier() {
                Defuzzifier::WeightedAverage => 1e-9,
                _ => 1e-6 * (hi - lo),
            };
            assert!(
                close(y[o], r[o], tol),
                "{name} row {k} {x:?} output {}: ours {} fuzzylite {}",
                v.name(),
                y[o],
                r[o]
            );
            if y[o].is_finite() {
                max_err[o] = max_err[o].max((y[o] - r[o]).abs() / (hi - lo));
                max_exact[o] = max_exact[o].max((ye[o] - r[o]).abs() / (hi - lo));
            }
        }
    }
    for (o, v) in e.outputs().iter().enumerate() {
        eprintln!(
            "{name}/{}: sampled max |err|/range = {:.3e}; exact vs fuzzylite max |diff|/range = {:.3e}",
            v.name(),
            max_err[o],
            max_exact[o]
        );
    }
}

#[test]
fn parity_mamdani_min_max_centroid() {
    parity("mamdani_min_max_centroid", 1);
}

#[test]
fn parity_product_sum_bisector_mom() {
    parity("product_sum_bisector_mom", 1);
}

#[test]
fn parity_weighted_average() {
    parity("weighted_average", 1);
}

#[test]
fn parity_bench_engine() {
    parity("bench_4in_2out_25rules", 1);
}
