//! fuzzylite compatibility mode (`Integration::Fuzzylite`, `fis eval --compat fuzzylite`):
//! row for row the outputs fuzzylite 6's own command line wrote for every engine under
//! `tests/fll/` (FLL and MATLAB .fis, the bundled controllers through both), within 1e-9.
//! The reference files come from `scripts/fuzzylite-reference.sh`,
//! `scripts/controller-reference.sh` and `scripts/fuzzylite-compat-reference.sh`; no fuzzylite
//! is needed here. The default, exact mode differs from these by fuzzylite's sampling error
//! and its 1e-6 activation floor (docs/fuzzy-engine.md).

use std::path::{Path, PathBuf};

use fuzzynav_fuzzy::{Engine, Integration};

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fll")
}

fn rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|w| {
                    w.parse::<f64>()
                        .unwrap_or_else(|_| panic!("{}: {w}", path.display()))
                })
                .collect()
        })
        .collect()
}

fn import(path: &Path) -> Engine {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let e = if path.extension().is_some_and(|x| x == "fis") {
        Engine::from_fis(&text).map_err(|e| e.to_string())
    } else {
        Engine::from_fll(&text).map_err(|e| e.to_string())
    };
    e.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The largest |ours - fuzzylite| of `engine` in compatibility mode over the grid `inputs`
/// against `reference` (NaN matching NaN), and, if `with_exact`, the same for the default
/// exact mode (else 0).
fn worst(engine: &Path, inputs: &Path, reference: &Path, with_exact: bool) -> (f64, f64) {
    let exact = import(engine);
    let compat = exact.with_integration(Integration::Fuzzylite);
    let (xs, refs) = (rows(inputs), rows(reference));
    assert_eq!(
        xs.len(),
        refs.len(),
        "{}: grid and reference lengths",
        engine.display()
    );
    assert!(!xs.is_empty());
    let mut y = vec![0.0; exact.outputs().len()];
    let (mut s, mut se) = (compat.scratch(), exact.scratch());
    let (mut w, mut we) = (0.0_f64, 0.0_f64);
    let diff = |a: f64, b: f64| {
        if a.is_nan() && b.is_nan() {
            0.0
        } else if a.is_nan() || b.is_nan() {
            f64::INFINITY
        } else {
            (a - b).abs()
        }
    };
    // Every row, but every third one where fuzzylite samples 100,000 points per output (the
    // feature engines' high-resolution outputs), to keep the test quick in a debug build.
    let stride = if exact
        .outputs()
        .iter()
        .any(|v| v.defuzzifier().resolution().is_some_and(|r| r > 10_000))
    {
        3
    } else {
        1
    };
    for (k, (x, r)) in xs.iter().zip(&refs).enumerate().step_by(stride) {
        compat.evaluate(x, &mut y, &mut s);
        for (o, (&ours, &theirs)) in y.iter().zip(r).enumerate() {
            let d = diff(ours, theirs);
            assert!(
                d <= 1e-9,
                "{} row {k} {x:?} output {}: compat {ours}, fuzzylite {theirs}",
                engine.display(),
                exact.outputs()[o].name()
            );
            w = w.max(d);
        }
        if with_exact {
            exact.evaluate(x, &mut y, &mut se);
            for (&ours, &theirs) in y.iter().zip(r) {
                we = we.max(diff(ours, theirs));
            }
        }
    }
    let exact_note = if with_exact {
        format!(" (exact mode: {we:.1e})")
    } else {
        String::new()
    };
    eprintln!(
        "{}: {} rows, max |compat - fuzzylite| {w:.1e}{exact_note}",
        engine.strip_prefix(dir()).unwrap_or(engine).display(),
        xs.len().div_ceil(stride)
    );
    (w, we)
}

#[test]
fn compat_matches_fuzzylite_on_the_parity_engines() {
    for name in [
        "mamdani_min_max_centroid",
        "product_sum_bisector_mom",
        "weighted_average",
        "bench_4in_2out_25rules",
    ] {
        let d = dir();
        worst(
            &d.join(format!("{name}.export.fll")),
            &d.join(format!("{name}.in.fld")),
            &d.join(format!("{name}.ref.fld")),
            false,
        );
    }
}

#[test]
fn compat_matches_fuzzylite_on_curved_benchmark_engines() {
    for name in [
        "bench_4in_2out_25rules_gaussian",
        "bench_curved_maximum",
        "bench_curved_algebraicsum",
    ] {
        let d = dir();
        let (_, exact) = worst(
            &d.join(format!("{name}.fll")),
            &d.join(format!("{name}.in.fld")),
            &d.join(format!("{name}.ref.fld")),
            true,
        );
        // The exact default is not fuzzylite's sampled answer: the check can tell them apart.
        assert!(
            exact > 1e-7,
            "{name}: exact mode agrees with fuzzylite to {exact}"
        );
    }
}

#[test]
fn compat_matches_fuzzylite_on_every_feature_engine() {
    let d = dir().join("features");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "fll" || x == "fis"))
        .filter(|p| !p.to_string_lossy().ends_with(".fis.fl6.fll"))
        .collect();
    names.sort();
    // One thread an engine: most sample 100,000 points per output, and one after another
    // they kept a debug test run waiting on one core.
    std::thread::scope(|scope| {
        for engine in &names {
            scope.spawn(|| compat_engine(&d, engine));
        }
    });
    // 24 FLL engines and 3 .fis files.
    assert!(names.len() >= 27, "only {} feature engines", names.len());
}

/// [`worst`] of one feature engine against its reference file.
fn compat_engine(d: &Path, engine: &Path) {
    let stem = engine.file_stem().unwrap().to_string_lossy().to_string();
    let reference = if engine.extension().is_some_and(|x| x == "fis") {
        d.join(format!("{stem}.fis.compat.fld"))
    } else {
        d.join(format!("{stem}.ref.fld"))
    };
    worst(engine, &d.join(format!("{stem}.in.fld")), &reference, false);
}

#[test]
fn compat_matches_fuzzylite_on_the_bundled_controllers_as_fll_and_fis() {
    let d = dir().join("controllers");
    for name in ["behaviour", "motion", "virtual_targets"] {
        let inputs = d.join(format!("{name}.inputs.fld"));
        worst(
            &d.join(format!("{name}.exported.fll")),
            &inputs,
            &d.join(format!("{name}.fuzzylite.fld")),
            false,
        );
        worst(
            &d.join(format!("{name}.fis")),
            &inputs,
            &d.join(format!("{name}.fis.fuzzylite.fld")),
            false,
        );
    }
}
