//! Parity with fuzzylite 6 for every term, hedge, T-norm, S-norm, defuzzifier, Takagi–Sugeno
//! output and MATLAB .fis file. The engines are `tests/fll/features/NAME.{fll,fis}`; the
//! reference outputs `NAME.ref.fld` come from the fuzzylite 6 command line
//! (`scripts/fuzzylite-reference.sh`), so this test needs no fuzzylite installed.
//!
//! Tolerances, relative to the output range R:
//! * values that involve no integral (memberships, hedges, norms as rule activations,
//!   weighted averages and sums): 1e-12 absolute, the rounding of a few operations;
//! * our sampled mode against fuzzylite at the same resolution: 1e-9 R, they do the same
//!   arithmetic in a different order;
//! * our exact centroid and bisector against fuzzylite at resolution N = 100000: the
//!   midpoint rule's own error, O((R/N)^2) for continuous sets (1e-7 R) and O(R/N) where the
//!   set jumps (drastic and nilpotent norms, Rectangle, Binary: 1e-4 R); the accuracy of
//!   the exact path itself is checked against a 10^6-point integral in
//!   `tests/fuzzy_engine.rs` (1e-9 R).

use std::path::PathBuf;

use fuzzynav_fuzzy::{Engine, Integration, Outcome};

fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fll/features")
        .join(name)
}

fn read(name: &str) -> String {
    std::fs::read_to_string(path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn rows(name: &str) -> Vec<Vec<f64>> {
    read(name)
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|w| w.parse::<f64>().unwrap_or_else(|_| panic!("{name}: {w}")))
                .collect()
        })
        .collect()
}

fn fll(name: &str) -> Engine {
    let e =
        Engine::from_fll(&read(&format!("{name}.fll"))).unwrap_or_else(|e| panic!("{name}: {e}"));
    let again = Engine::from_fll(&e.to_fll()).expect("re-import of the export");
    assert_eq!(e, again, "{name}: import -> export -> import");
    e
}

/// Runs `check` on every item at once: the norm engines each sample 100,000 points per
/// output, and one after another they kept a debug test run waiting on one core.
fn each_in_parallel<T: Sync>(items: &[T], check: impl Fn(&T) + Sync) {
    std::thread::scope(|scope| {
        for item in items {
            let check = &check;
            scope.spawn(move || check(item));
        }
    });
}

/// How closely an output must match: absolute for non-integral outputs, else relative to
/// the output's range.
#[derive(Clone, Copy)]
enum Tol {
    Abs(f64),
    Range(f64),
}

/// fuzzylite 6 fires a rule only when its activation exceeds 1e-6; below that it reports
/// NaN (no rule fired) where we report the tiny activation's result.
fn matches(ours: f64, theirs: f64, tol: f64, tiny_fired: bool) -> bool {
    (ours.is_nan() && theirs.is_nan())
        || (ours - theirs).abs() <= tol
        || (theirs.is_nan() && tiny_fired)
}

/// Checks `engine` (exact mode, then sampled mode) on the committed grid against fuzzylite;
/// `tol(o)` is the exact-mode tolerance of output `o`. Returns the largest error per output.
fn parity(name: &str, engine: &Engine, tol: impl Fn(usize) -> Tol, sampled_too: bool) {
    let inputs = rows(&format!("{name}.in.fld"));
    let refs = rows(&format!("{name}.ref.fld"));
    assert_eq!(
        inputs.len(),
        refs.len(),
        "{name}: grid and reference lengths"
    );
    assert!(!inputs.is_empty());
    let sampled = engine.with_integration(Integration::Sampled);
    let n = engine.outputs().len();
    let mut s = engine.scratch();
    let (mut y, mut ys) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = vec![0.0_f64; n];
    for (k, (x, r)) in inputs.iter().zip(&refs).enumerate() {
        assert_eq!(r.len(), n, "{name}: reference columns");
        engine.evaluate(x, &mut y, &mut s);
        let dropped = s.activations().iter().any(|&a| a > 0.0 && a <= 1e-6);
        let tiny: Vec<bool> = (0..n)
            .map(|o| {
                s.outcomes()[o] != Outcome::Defuzzified
                    || s.activations().iter().all(|&a| a <= 1e-6)
            })
            .collect();
        for o in 0..n {
            let v = &engine.outputs()[o];
            let (lo, hi) = v.range();
            let t = match tol(o) {
                Tol::Abs(t) => t,
                Tol::Range(t) => t * (hi - lo),
            };
            let tiny_fired = tiny[o] || y[o].abs() < 1e-6;
            // fuzzylite 6 drops rules whose activation is at most 1e-6; such a rule moves a
            // weighted sum by its activation, an integral output by about its activation
            // times the range over the set's area.
            let t = if dropped { t.max(1e-5 * (hi - lo)) } else { t };
            assert!(
                matches(y[o], r[o], t, tiny_fired),
                "{name} row {k} {x:?} output {}: ours {} fuzzylite {} (tol {t})",
                v.name(),
                y[o],
                r[o]
            );
            if y[o].is_finite() && r[o].is_finite() {
                worst[o] = worst[o].max((y[o] - r[o]).abs() / (hi - lo));
            }
        }
        if sampled_too {
            sampled.evaluate(x, &mut ys, &mut s);
            for o in 0..n {
                let (lo, hi) = engine.outputs()[o].range();
                let t = if dropped { 1e-5 } else { 1e-9 } * (hi - lo);
                assert!(
                    matches(ys[o], r[o], t, ys[o].abs() < 1e-6 || tiny[o]),
                    "{name} row {k} {x:?} output {} sampled: ours {} fuzzylite {}",
                    engine.outputs()[o].name(),
                    ys[o],
                    r[o]
                );
            }
        }
    }
    for (o, v) in engine.outputs().iter().enumerate() {
        eprintln!(
            "{name}/{}: max |exact - fuzzylite| / range = {:.2e}",
            v.name(),
            worst[o]
        );
    }
}

#[test]
fn parity_every_term_kind() {
    let e = fll("terms_membership");
    assert_eq!(e.outputs().len(), 23);
    parity("terms_membership", &e, |_| Tol::Abs(1e-12), false);
}

#[test]
fn parity_hedges() {
    let e = fll("hedges");
    parity("hedges", &e, |_| Tol::Abs(1e-12), false);
}

#[test]
fn parity_tnorms_as_conjunction_and_implication() {
    let norms = [
        "AlgebraicProduct",
        "BoundedDifference",
        "DrasticProduct",
        "EinsteinProduct",
        "HamacherProduct",
        "Minimum",
        "NilpotentMinimum",
    ];
    each_in_parallel(&norms, |&norm| {
        let name = format!("tnorm_{norm}");
        let e = fll(&name);
        // NilpotentMinimum keeps `min(mu, h)` only where `mu > 1 - h`: with small h, bumps
        // of a few dozen of fuzzylite's samples with jumps at both ends (row 16: 1.9e-4 R).
        let jumps = matches!(norm, "DrasticProduct" | "NilpotentMinimum");
        // BoundedDifference implication leaves only bumps of width ~6h above 1 - h: with small
        // activations they span a few hundred of fuzzylite's samples, and its midpoint rule
        // is then off by up to ~1e-6 R (`bounded_difference_bumps_match_their_closed_form`).
        let narrow = norm == "BoundedDifference";
        // DrasticProduct implication keeps a term only where it is within 1e-6 of 1: spikes
        // of width ~1e-5 that fuzzylite's step (1e-4) can miss entirely (row 16: ours 7.4924
        // from the triangle's spike at 5 and the Gaussian's at 7.5, fuzzylite sees only the
        // latter, 7.5). Its sampled replica is still checked to 1e-9 R below.
        let spikes = norm == "DrasticProduct";
        parity(
            &name,
            &e,
            |o| match o {
                0 => Tol::Abs(1e-12),
                _ if spikes => Tol::Range(1e-2),
                _ if jumps => Tol::Range(1e-3),
                _ if narrow => Tol::Range(2e-6),
                _ => Tol::Range(1e-7),
            },
            true,
        );
    });
}

#[test]
fn parity_snorms_as_disjunction_and_aggregation() {
    let norms = [
        "AlgebraicSum",
        "BoundedSum",
        "DrasticSum",
        "EinsteinSum",
        "HamacherSum",
        "Maximum",
        "NilpotentMaximum",
        "NormalizedSum",
        "UnboundedSum",
    ];
    each_in_parallel(&norms, |&norm| {
        let name = format!("snorm_{norm}");
        let e = fll(&name);
        let jumps = matches!(norm, "DrasticSum" | "NilpotentMaximum");
        parity(
            &name,
            &e,
            |o| match o {
                0 => Tol::Abs(1e-12),
                _ if jumps => Tol::Range(1e-4),
                _ => Tol::Range(1e-7),
            },
            true,
        );
    });
}

#[test]
fn parity_defuzzifiers() {
    let e = fll("defuzzifiers");
    // fuzzylite samples at the declared 1000: the exact answer is within one sample step of
    // its (the maximum-based ones) or a fraction of one (centroid, bisector).
    parity("defuzzifiers", &e, |_| Tol::Range(1.5e-3), true);
}

#[test]
fn parity_curved_output_sets_exact_centroid_and_bisector() {
    for name in [
        "curved_maximum_minimum",
        "curved_maximum_algebraicproduct",
        "curved_algebraicsum_minimum",
        "curved_algebraicsum_algebraicproduct",
    ] {
        let e = fll(name);
        assert!((0..4).all(|o| e.is_quadrature(o)), "{name}");
        // Bisectors: fuzzylite's alternating accumulation is within one sample of the
        // true bisector (R / N = 1e-5 R).
        parity(
            name,
            &e,
            |o| {
                if o % 2 == 0 {
                    Tol::Range(1e-7)
                } else {
                    Tol::Range(2e-5)
                }
            },
            false,
        );
    }
}

#[test]
fn parity_takagi_sugeno() {
    let e = fll("takagi_sugeno");
    parity("takagi_sugeno", &e, |_| Tol::Abs(1e-12), false);
}

#[test]
fn parity_fis_through_fuzzylites_importer() {
    for name in [
        "mamdani_all_mfs",
        "mamdani_prod_probor_bisector",
        "sugeno_linear",
    ] {
        let text = read(&format!("{name}.fis"));
        let e = Engine::from_fis(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Our export reads back to the same engine.
        let again = Engine::from_fis(&e.to_fis().expect("export")).expect("re-import");
        assert_eq!(e, again, "{name}");
        let sugeno = name.starts_with("sugeno");
        parity(
            name,
            &e,
            |o| {
                if sugeno {
                    Tol::Abs(1e-9)
                } else if name.contains("bisector") {
                    Tol::Range(2e-5)
                } else {
                    let _ = o;
                    Tol::Range(1e-7)
                }
            },
            false,
        );
    }
}

/// The row where fuzzylite's sampled centroid is farthest from ours under BoundedDifference
/// implication, against its closed form: two bumps, `max(0, tri + hb - 1)` (a triangle of
/// height hb and half-width 3 hb at 5) and `max(0, g + hc - 1)` around the Gaussian's mean.
#[test]
fn bounded_difference_bumps_match_their_closed_form() {
    let e = fll("tnorm_BoundedDifference");
    let x = [0.0008125, 1.0];
    let mut y = [0.0; 2];
    e.evaluate(&x, &mut y, &mut e.scratch());
    let hb = (0.0008125_f64 / 0.5 + 1.0 - 1.0).max(0.0);
    let hc = 0.0008125_f64;
    let a1 = 3.0 * hb * hb;
    let sigma = 1.4_f64;
    let r = sigma * (-2.0 * (1.0 - hc).ln()).sqrt();
    // The Gaussian's integral over |x - 7.5| < r by its series (no erf in std): the bump is
    // so narrow that four terms of exp's series are exact to 1e-20.
    let z = r / sigma;
    let gauss = 2.0 * sigma * (z - z.powi(3) / 6.0 + z.powi(5) / 40.0 - z.powi(7) / 336.0);
    let a2 = gauss - 2.0 * r * (1.0 - hc);
    let centroid = (5.0 * a1 + 7.5 * a2) / (a1 + a2);
    assert!(
        (y[1] - centroid).abs() < 1e-9,
        "ours {} closed form {centroid}",
        y[1]
    );
}
