//! Unit tests of terms, operators, defuzzifiers, rules, explanation, editing, errors, and
//! the exact-integration property test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use fuzzynav_fuzzy::{Defuzzifier, Engine, Integration, Outcome, SNorm, Shape, TNorm, Term};
use proptest::prelude::*;

// ---------- allocation counter (per thread) ----------
struct Counting;
thread_local! { static ALLOCS: Cell<usize> = const { Cell::new(0) }; }
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}
#[global_allocator]
static GLOBAL: Counting = Counting;
fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

fn eq(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-12, "{a} != {b}");
}

// ---------- terms ----------
#[test]
fn triangle_membership() {
    let t = Shape::Triangle {
        a: 0.0,
        b: 1.0,
        c: 3.0,
    };
    for (x, m) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (0.5, 0.5),
        (1.0, 1.0),
        (2.0, 0.5),
        (3.0, 0.0),
        (4.0, 0.0),
    ] {
        eq(t.membership(x), m);
    }
    assert_eq!(t.membership(f64::NAN), 0.0);
    let shoulder = Shape::Triangle {
        a: 0.0,
        b: 0.0,
        c: 2.0,
    };
    eq(shoulder.membership(0.0), 1.0);
    eq(shoulder.membership(1.0), 0.5);
    eq(shoulder.membership(-0.1), 0.0);
    let open = Shape::Triangle {
        a: f64::NEG_INFINITY,
        b: 0.0,
        c: 1.0,
    };
    eq(open.membership(-100.0), 1.0);
}

#[test]
fn trapezoid_membership_and_shoulders() {
    let t = Shape::Trapezoid {
        a: 0.0,
        b: 1.0,
        c: 2.0,
        d: 4.0,
    };
    for (x, m) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (0.5, 0.5),
        (1.0, 1.0),
        (1.5, 1.0),
        (2.0, 1.0),
        (3.0, 0.5),
        (4.0, 0.0),
        (5.0, 0.0),
    ] {
        eq(t.membership(x), m);
    }
    let left = Shape::Trapezoid {
        a: 0.0,
        b: 0.0,
        c: 1.0,
        d: 2.0,
    };
    eq(left.membership(0.0), 1.0);
    eq(left.membership(1.5), 0.5);
    let right = Shape::Trapezoid {
        a: 1.0,
        b: 2.0,
        c: 3.0,
        d: 3.0,
    };
    eq(right.membership(3.0), 1.0);
    eq(right.membership(3.0001), 0.0);
    let inf = Shape::Trapezoid {
        a: 1.0,
        b: 2.0,
        c: 3.0,
        d: f64::INFINITY,
    };
    eq(inf.membership(1e9), 1.0);
}

#[test]
fn rectangle_gaussian_constant_ramp_membership() {
    let r = Shape::Rectangle {
        start: 1.0,
        end: 2.0,
    };
    for (x, m) in [(0.99, 0.0), (1.0, 1.0), (1.5, 1.0), (2.0, 1.0), (2.01, 0.0)] {
        eq(r.membership(x), m);
    }
    let g = Shape::Gaussian {
        mean: 1.0,
        sigma: 2.0,
    };
    eq(g.membership(1.0), 1.0);
    eq(g.membership(3.0), (-0.5f64).exp());
    eq(g.membership(-1.0), (-0.5f64).exp());
    let c = Shape::Constant { value: 0.7 };
    eq(c.membership(-5.0), 0.7);
    eq(c.membership(123.0), 0.7);
    let up = Shape::Ramp {
        start: 1.0,
        end: 3.0,
    };
    for (x, m) in [(0.0, 0.0), (1.0, 0.0), (2.0, 0.5), (3.0, 1.0), (9.0, 1.0)] {
        eq(up.membership(x), m);
    }
    let down = Shape::Ramp {
        start: 3.0,
        end: 1.0,
    };
    for (x, m) in [(0.0, 1.0), (1.0, 1.0), (2.0, 0.5), (3.0, 0.0), (9.0, 0.0)] {
        eq(down.membership(x), m);
    }
}

#[test]
fn term_validation() {
    let range = (0.0, 10.0);
    assert!(
        Shape::Triangle {
            a: 0.0,
            b: 5.0,
            c: 10.0
        }
        .validate(range)
        .is_ok()
    );
    // touching the range at its bound is fine (shoulder beyond the range)
    assert!(
        Shape::Triangle {
            a: -5.0,
            b: 0.0,
            c: 5.0
        }
        .validate(range)
        .is_ok()
    );
    assert!(
        Shape::Triangle {
            a: -5.0,
            b: -2.0,
            c: 0.0
        }
        .validate(range)
        .is_ok()
    );
    let e = Shape::Triangle {
        a: 2.0,
        b: 1.0,
        c: 3.0,
    }
    .validate(range)
    .unwrap_err()
    .to_string();
    assert!(e.contains("ordered"), "{e}");
    let e = Shape::Triangle {
        a: 11.0,
        b: 12.0,
        c: 13.0,
    }
    .validate(range)
    .unwrap_err()
    .to_string();
    assert!(e.contains("outside the range"), "{e}");
    let e = Shape::Trapezoid {
        a: 0.0,
        b: 3.0,
        c: 2.0,
        d: 4.0,
    }
    .validate(range)
    .unwrap_err()
    .to_string();
    assert!(e.contains("ordered"), "{e}");
    let e = Shape::Gaussian {
        mean: 5.0,
        sigma: 0.0,
    }
    .validate(range)
    .unwrap_err()
    .to_string();
    assert!(e.contains("sigma must be positive"), "{e}");
    let e = Shape::Gaussian {
        mean: 5.0,
        sigma: -1.0,
    }
    .validate(range)
    .unwrap_err()
    .to_string();
    assert!(e.contains("sigma"), "{e}");
    assert!(
        Shape::Rectangle {
            start: 2.0,
            end: 1.0
        }
        .validate(range)
        .is_err()
    );
    assert!(
        Shape::Ramp {
            start: 1.0,
            end: 1.0
        }
        .validate(range)
        .is_err()
    );
    assert!(
        Shape::Triangle {
            a: f64::NAN,
            b: 1.0,
            c: 2.0
        }
        .validate(range)
        .is_err()
    );
}

// ---------- operators ----------
#[test]
fn operators() {
    eq(TNorm::Minimum.compute(0.3, 0.6), 0.3);
    eq(TNorm::AlgebraicProduct.compute(0.3, 0.6), 0.18);
    eq(SNorm::Maximum.compute(0.3, 0.6), 0.6);
    eq(SNorm::AlgebraicSum.compute(0.3, 0.6), 0.72);
    eq(TNorm::Minimum.compute(1.0, 0.0), 0.0);
    eq(SNorm::AlgebraicSum.compute(1.0, 0.5), 1.0);
}

// ---------- helpers: engine with one input per output term, input value = activation ----------
fn probe_engine(
    terms: &[(&str, &str)],
    range: (f64, f64),
    imp: &str,
    agg: &str,
    defuzz: &str,
) -> Engine {
    let mut s = String::from("Engine: probe\n");
    for (i, _) in terms.iter().enumerate() {
        s += &format!("InputVariable: a{i}\n  range: 0 1\n  term: one Ramp 0 1\n");
    }
    s += &format!(
        "OutputVariable: out\n  range: {} {}\n  aggregation: {agg}\n  defuzzifier: {defuzz}\n  default: nan\n",
        range.0, range.1
    );
    for (name, shape) in terms {
        s += &format!("  term: {name} {shape}\n");
    }
    s += &format!(
        "RuleBlock:\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: {imp}\n"
    );
    for (i, (name, _)) in terms.iter().enumerate() {
        s += &format!("  rule: if a{i} is one then out is {name}\n");
    }
    Engine::from_fll(&s).unwrap_or_else(|e| panic!("{e}\n{s}"))
}

fn eval1(e: &Engine, x: &[f64]) -> f64 {
    let mut y = [0.0];
    let mut s = e.scratch();
    e.evaluate(x, &mut y, &mut s);
    y[0]
}

const AB: [(&str, &str); 2] = [("A", "Triangle 0 1 2"), ("B", "Triangle 2 3 4")];

#[test]
fn centroid_exact_hand_computed() {
    let e = probe_engine(&AB, (0.0, 4.0), "Minimum", "Maximum", "Centroid 1000");
    eq(eval1(&e, &[1.0, 0.0]), 1.0);
    // A full (area 1, moment 1) + B clipped at 0.5 (area 0.75, centre 3): 3.25 / 1.75
    eq(eval1(&e, &[1.0, 0.5]), 3.25 / 1.75);
    let p = probe_engine(
        &AB,
        (0.0, 4.0),
        "AlgebraicProduct",
        "Maximum",
        "Centroid 1000",
    );
    // B scaled by 0.5: area 0.5, moment 1.5
    eq(eval1(&p, &[1.0, 0.5]), 2.5 / 1.5);
    // overlapping triangles cross at 1.5: symmetric, centroid 1.5
    let o = probe_engine(
        &[("A", "Triangle 0 1 2"), ("B", "Triangle 1 2 3")],
        (0.0, 3.0),
        "Minimum",
        "Maximum",
        "Centroid 10",
    );
    eq(eval1(&o, &[1.0, 1.0]), 1.5);
    let x = o.explain(&[1.0, 1.0]);
    let agg = &x.outputs[0].aggregated;
    assert!(
        agg.breakpoints().iter().any(|&b| (b - 1.5).abs() < 1e-12),
        "{:?}",
        agg.breakpoints()
    );
    eq(agg.membership(1.5), 0.5);
    eq(agg.membership(1.0), 1.0);
}

#[test]
fn bisector_and_mom_exact_hand_computed() {
    let b = probe_engine(&AB, (0.0, 4.0), "Minimum", "Maximum", "Bisector 1000");
    // total 1.75, half 0.875 reached in A's falling side at x = 1.5
    eq(eval1(&b, &[1.0, 0.5]), 1.5);
    eq(eval1(&b, &[1.0, 0.0]), 1.0);
    let m = probe_engine(&AB, (0.0, 4.0), "Minimum", "Maximum", "MeanOfMaximum 1000");
    eq(eval1(&m, &[1.0, 0.5]), 1.0);
    // both clipped at 0.5: plateaus [0.5,1.5] and [2.5,3.5]; first plateau wins (as fuzzylite)
    eq(eval1(&m, &[0.5, 0.5]), 1.0);
    eq(eval1(&m, &[0.4, 0.5]), 3.0);
    let mp = probe_engine(
        &AB,
        (0.0, 4.0),
        "AlgebraicProduct",
        "Maximum",
        "MeanOfMaximum 1000",
    );
    eq(eval1(&mp, &[0.4, 0.5]), 3.0);
}

#[test]
fn sampled_mode_uses_midpoints_of_resolution_intervals() {
    // Rectangle 0 1 on [0, 4] with resolution 4: samples 0.5 1.5 2.5 3.5 -> only 0.5 inside.
    let e = probe_engine(
        &[("R", "Rectangle 0 1")],
        (0.0, 4.0),
        "Minimum",
        "Maximum",
        "Centroid 4",
    )
    .with_integration(Integration::Sampled);
    eq(eval1(&e, &[1.0]), 0.5);
    let exact = e.with_integration(Integration::Exact);
    eq(eval1(&exact, &[1.0]), 0.5);
    let tri = probe_engine(
        &[("T", "Triangle 0 3 4")],
        (0.0, 4.0),
        "Minimum",
        "Maximum",
        "Centroid 4",
    );
    eq(eval1(&tri, &[1.0]), 7.0 / 3.0);
    // samples: 0.5->1/6, 1.5->1/2, 2.5->5/6, 3.5->1/2
    let sampled = tri.with_integration(Integration::Sampled);
    let w = [1.0 / 6.0, 0.5, 5.0 / 6.0, 0.5];
    let xs = [0.5, 1.5, 2.5, 3.5];
    let c = w.iter().zip(xs).map(|(w, x)| w * x).sum::<f64>() / w.iter().sum::<f64>();
    eq(eval1(&sampled, &[1.0]), c);
}

#[test]
fn algebraic_sum_aggregation_is_sampled_per_rule() {
    let e = probe_engine(&AB, (0.0, 4.0), "Minimum", "AlgebraicSum", "Centroid 1000");
    assert!(!e.is_exact(0));
    let v = eval1(&e, &[1.0, 0.5]);
    // disjoint supports: same as max aggregation up to sampling
    assert!((v - 3.25 / 1.75).abs() < 1e-5, "{v}");
}

#[test]
fn weighted_average_per_term_and_per_rule() {
    let text = |agg: &str| {
        format!(
            "Engine: wa\nInputVariable: x\n  range: 0 1\n  term: lo Ramp 1 0\n  term: hi Ramp 0 1\n\
             OutputVariable: z\n  range: 0 10\n  aggregation: {agg}\n  defuzzifier: WeightedAverage\n\
             term: L Constant 2\n  term: H Constant 8\n\
             RuleBlock:\n  implication: none\n\
             rule: if x is lo then z is L\n  rule: if x is hi then z is H\n  rule: if x is hi then z is H with 0.5\n"
        )
    };
    let per_term = Engine::from_fll(&text("Maximum")).unwrap();
    let per_rule = Engine::from_fll(&text("none")).unwrap();
    // x = 0.75: lo 0.25, hi 0.75 (and 0.375 for the weighted rule)
    eq(
        eval1(&per_term, &[0.75]),
        (0.25 * 2.0 + 0.75 * 8.0) / (0.25 + 0.75),
    );
    eq(
        eval1(&per_rule, &[0.75]),
        (0.25 * 2.0 + 0.75 * 8.0 + 0.375 * 8.0) / (0.25 + 0.75 + 0.375),
    );
    assert_eq!(per_term.fuzzylite6_divergent_outputs(), vec![0]);
    assert!(
        per_term
            .to_fll()
            .contains("# fuzzynav: 'z' is a per-term weighted average")
    );
    assert!(per_rule.fuzzylite6_divergent_outputs().is_empty());
}

#[test]
fn no_rule_fired_gives_declared_default_and_outcome() {
    let text = "Engine: d\nInputVariable: x\n  range: 0 1\n  term: mid Triangle 0.4 0.5 0.6\n\
        OutputVariable: a\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: t Triangle 0 0.5 1\n\
        OutputVariable: b\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: 0.25\n  term: t Triangle 0 0.5 1\n\
        RuleBlock:\n  implication: Minimum\n  rule: if x is mid then a is t and b is t\n";
    let e = Engine::from_fll(text).unwrap();
    let mut s = e.scratch();
    let mut y = [0.0; 2];
    e.evaluate(&[0.1], &mut y, &mut s);
    assert!(y[0].is_nan());
    eq(y[1], 0.25);
    assert_eq!(s.outcomes(), &[Outcome::NoRuleFired, Outcome::NoRuleFired]);
    e.evaluate(&[0.5], &mut y, &mut s);
    eq(y[0], 0.5);
    assert_eq!(s.outcomes()[0], Outcome::Defuzzified);
    // NaN input: no rule fires, not even through `not`
    let n = Engine::from_fll(&text.replace("if x is mid", "if x is not mid")).unwrap();
    n.evaluate(&[f64::NAN], &mut y, &mut s);
    assert_eq!(s.outcomes(), &[Outcome::NoRuleFired, Outcome::NoRuleFired]);
    // missing inputs are NaN; no panic on short slices
    n.evaluate(&[], &mut [], &mut s);
}

#[test]
fn out_of_range_inputs_follow_lock_range() {
    let text = |lock: bool| {
        format!(
            "Engine: r\nInputVariable: x\n  range: 0 1\n  lock-range: {lock}\n  term: hi Ramp 0 1\n  term: far Ramp 1 2\n\
             OutputVariable: z\n  range: 0 10\n  aggregation: Maximum\n  defuzzifier: WeightedAverage\n  term: H Constant 8\n  term: F Constant 2\n\
             RuleBlock:\n  rule: if x is hi then z is H\n  rule: if x is far then z is F\n"
        )
    };
    let free = Engine::from_fll(&text(false)).unwrap();
    let locked = Engine::from_fll(&text(true)).unwrap();
    // x = 2: not clamped -> hi 1, far 1 -> 5; clamped to 1 -> far 0 -> 8
    eq(eval1(&free, &[2.0]), 5.0);
    eq(eval1(&locked, &[2.0]), 8.0);
}

#[test]
fn rules_parse_precedence_parentheses_not_weights() {
    let text = "Engine: p\nInputVariable: a\n  range: 0 1\n  term: t Ramp 0 1\n\
        InputVariable: b\n  range: 0 1\n  term: t Ramp 0 1\n\
        InputVariable: c\n  range: 0 1\n  term: t Ramp 0 1\n\
        OutputVariable: z\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: WeightedAverage\n  term: one Constant 1\n\
        RuleBlock:\n  conjunction: Minimum\n  disjunction: Maximum\n\
        rule: if a is t or b is t and c is t then z is one\n\
        rule: if (a is t or b is t) and c is not t then z is one with 0.5\n";
    let e = Engine::from_fll(text).unwrap();
    assert_eq!(
        e.rules()[0].to_string(),
        "if a is t or b is t and c is t then z is one"
    );
    assert_eq!(
        e.rules()[1].to_string(),
        "if (a is t or b is t) and c is not t then z is one with 0.5"
    );
    let x = e.explain(&[0.9, 0.2, 0.3]);
    // `and` binds tighter: max(0.9, min(0.2, 0.3)) = 0.9; second: 0.5 * min(0.9, 0.7)
    eq(x.activations[0], 0.9);
    eq(x.activations[1], 0.35);
    eq(x.memberships[0][0], 0.9);
    assert_eq!(x.outputs[0].outcome, Outcome::Defuzzified);
}

#[test]
fn evaluate_allocates_nothing() {
    for name in [
        "mamdani_min_max_centroid",
        "product_sum_bisector_mom",
        "weighted_average",
        "bench_4in_2out_25rules",
    ] {
        let text = std::fs::read_to_string(format!(
            "{}/../../tests/fll/{name}.fll",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        for e in [
            Engine::from_fll(&text).unwrap(),
            Engine::from_fll(&text)
                .unwrap()
                .with_integration(Integration::Sampled),
        ] {
            let mut s = e.scratch();
            let n = e.inputs().len();
            let mut x = vec![0.0; n];
            let mut y = vec![0.0; e.outputs().len()];
            let before = allocs();
            for k in 0..200 {
                for (i, v) in e.inputs().iter().enumerate() {
                    let (lo, hi) = v.range();
                    x[i] = lo + (hi - lo) * (((k * 7 + i * 13) % 37) as f64 / 36.0);
                }
                e.evaluate(&x, &mut y, &mut s);
            }
            assert_eq!(allocs(), before, "{name}: evaluate allocated");
        }
    }
}

#[test]
fn with_term_builds_a_new_validated_engine() {
    let e = probe_engine(&AB, (0.0, 4.0), "Minimum", "Maximum", "Centroid 1000");
    let moved = e
        .with_term(
            "out",
            1,
            Term::new(
                "Bnew",
                Shape::Triangle {
                    a: 3.0,
                    b: 3.5,
                    c: 4.0,
                },
            ),
        )
        .unwrap();
    assert_ne!(moved, e);
    assert_eq!(e.outputs()[0].terms()[1].name, "B");
    assert_eq!(
        moved.rules()[1].to_string(),
        "if a1 is one then out is Bnew"
    );
    eq(eval1(&moved, &[0.0, 1.0]), 3.5);
    let bad = e.with_term(
        "out",
        0,
        Term::new(
            "A",
            Shape::Triangle {
                a: 2.0,
                b: 1.0,
                c: 3.0,
            },
        ),
    );
    assert!(bad.unwrap_err().to_string().contains("ordered"));
    assert!(
        e.with_term("nope", 0, Term::new("A", Shape::Constant { value: 1.0 }))
            .is_err()
    );
    assert!(
        e.with_term("out", 9, Term::new("A", Shape::Constant { value: 1.0 }))
            .is_err()
    );
    // round trip of the edited engine
    assert_eq!(Engine::from_fll(&moved.to_fll()).unwrap(), moved);
}

#[test]
fn gaussian_outputs_are_integrated_by_quadrature() {
    let e = probe_engine(
        &[("G", "Gaussian 2 0.5")],
        (0.0, 4.0),
        "Minimum",
        "Maximum",
        "Centroid 1000",
    );
    assert!(!e.is_exact(0));
    assert!(e.is_quadrature(0));
    assert!(!e.with_integration(Integration::Sampled).is_quadrature(0));
    assert!((eval1(&e, &[1.0]) - 2.0).abs() < 1e-9);
    assert_eq!(
        e.outputs()[0].defuzzifier(),
        Defuzzifier::Centroid { resolution: 1000 }
    );
}

// ---------- malformed FLL and rule text ----------
const GOOD: &str = "Engine: m
InputVariable: x
  range: 0 1
  term: lo Triangle 0 0 1
  term: hi Triangle 0 1 1
OutputVariable: z
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  term: small Triangle 0 0 1
RuleBlock:
  conjunction: Minimum
  disjunction: none
  implication: Minimum
  rule: if x is lo then z is small
";

fn bad(replace: &str, with: &str) -> fuzzynav_fuzzy::FllError {
    assert!(GOOD.contains(replace), "{replace}");
    let text = GOOD.replacen(replace, with, 1);
    match Engine::from_fll(&text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn malformed_fll_errors_have_lines_and_words() {
    assert!(Engine::from_fll(GOOD).is_ok());
    let cases: Vec<(&str, &str, usize, &str, Option<&str>)> = vec![
        (
            "term: hi Triangle 0 1 1",
            "term: hi Triangle 1 0.5 1",
            5,
            "ordered",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: hi Triangle 0 1",
            5,
            "takes 3 parameters",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: hi Triangle 0 x 1",
            5,
            "'x' is not a number",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: hi Blob 0 1 1",
            5,
            "unsupported term type 'Blob'",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: hi Gaussian 0.5 0",
            5,
            "sigma must be positive",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: hi Triangle 2 3 4",
            5,
            "outside the range",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: lo Triangle 0 1 1",
            5,
            "duplicate term name",
            None,
        ),
        (
            "term: hi Triangle 0 1 1",
            "term: 9hi Triangle 0 1 1",
            5,
            "[A-Za-z_]",
            None,
        ),
        (
            "  range: 0 1\n  term: lo",
            "  range: 1 0\n  term: lo",
            2,
            "minimum < maximum",
            None,
        ),
        (
            "defuzzifier: Centroid 100",
            "defuzzifier: Centroid -5",
            9,
            "positive integer",
            None,
        ),
        (
            "defuzzifier: Centroid 100",
            "defuzzifier: MeanOfMaxima 100",
            9,
            "unsupported 'MeanOfMaxima'",
            None,
        ),
        (
            "aggregation: Maximum",
            "aggregation: EinsteinSumm",
            8,
            "unsupported S-norm",
            None,
        ),
        (
            "  range: 0 1\n  aggregation",
            "  rnage: 0 1\n  aggregation",
            7,
            "unknown key 'rnage'",
            None,
        ),
        (
            "if x is lo then",
            "if x is lw then",
            15,
            "unknown term for input 'x'",
            Some("lw"),
        ),
        (
            "if x is lo then",
            "if y is lo then",
            15,
            "unknown input variable",
            Some("y"),
        ),
        (
            "if x is lo then",
            "if x lo then",
            15,
            "expected 'is'",
            Some("lo"),
        ),
        (
            "if x is lo then",
            "if (x is lo then",
            15,
            "expected ')'",
            Some("then"),
        ),
        (
            "if x is lo then",
            "if x is lo or x is hi then",
            15,
            "disjunction is none",
            Some("or"),
        ),
        (
            "then z is small",
            "then z is huge",
            15,
            "unknown term for output 'z'",
            Some("huge"),
        ),
        (
            "then z is small",
            "then z is small with 2",
            15,
            "weight must be a number in [0, 1]",
            Some("2"),
        ),
        (
            "then z is small",
            "then z is small z",
            15,
            "expected 'and', 'with' or end of rule",
            Some("z"),
        ),
        (
            "if x is lo then",
            "if x is quite lo then",
            15,
            "unknown term for input 'x' (or unknown hedge",
            Some("quite"),
        ),
        (
            "if x is lo then",
            "x is lo then",
            15,
            "expected 'if'",
            Some("x"),
        ),
        (
            "if x is lo then",
            "if z is small then",
            15,
            "output variables cannot appear",
            Some("z"),
        ),
        (
            "then z is small",
            "then",
            15,
            "expected an output variable",
            Some(""),
        ),
        ("lock-range: false", "lock-range: false", 0, "", None), // placeholder removed below
    ];
    for (from, to, line, msg, word) in cases.into_iter().filter(|c| c.2 != 0) {
        let e = bad(from, to);
        assert_eq!(e.line, line, "{to}: {e}");
        assert!(e.to_string().starts_with(&format!("line {line}: ")), "{e}");
        assert!(
            e.message.contains(msg),
            "{to}: expected '{msg}' in '{}'",
            e.message
        );
        assert_eq!(e.word.as_deref(), word, "{to}: {e}");
    }
    // structural errors
    let e = Engine::from_fll("InputVariable: x\n").unwrap_err();
    assert_eq!(e.line, 1);
    let e =
        Engine::from_fll("Engine: e\nInputVariable: x\n  term: a Triangle 0 1 2\n").unwrap_err();
    assert!(e.message.contains("no range"), "{e}");
    let e = Engine::from_fll("Engine: e\nnonsense\n").unwrap_err();
    assert_eq!((e.line, e.message.contains("key: value")), (2, true));
    let col = bad("if x is lo then", "if x is lw then");
    assert!(col.message.contains("at 'lw' (column 9)"), "{col}");
}

#[test]
fn garbage_never_panics() {
    let samples = [
        "",
        "Engine:",
        "Engine: e\nRuleBlock:\n  rule: if",
        "Engine: e\nOutputVariable: z\n",
        "Engine: e\nInputVariable: x\n range: nan nan\n",
        "Engine: e\nRuleBlock: a\nRuleBlock: b\n",
        "rule: ((((",
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Ramp 0 1\nOutputVariable: z\n  range: 0 1\n  defuzzifier: WeightedAverage\n  term: c Constant 1\nRuleBlock:\n  rule: if ((((((((x is a then z is c\n",
    ];
    for s in samples {
        let _ = Engine::from_fll(s);
    }
    let deep = format!(
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Ramp 0 1\nOutputVariable: z\n  range: 0 1\n  defuzzifier: WeightedAverage\n  term: c Constant 1\nRuleBlock:\n  rule: if {}x is a{} then z is c\n",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let e = Engine::from_fll(&deep).unwrap_err();
    assert!(e.message.contains("nested too deeply"), "{e}");
}

// ---------- property: exact centroid vs 1,000,000-point midpoint rule ----------
fn pl_shape(kind: u8, lo: f64, hi: f64, p: [f64; 4]) -> String {
    let w = hi - lo;
    let mut v: Vec<f64> = p.iter().map(|t| lo - 0.2 * w + t * 1.4 * w).collect();
    v.sort_by(f64::total_cmp);
    let clampi = |x: f64| x.clamp(lo - 0.2 * w, hi + 0.2 * w);
    let f = |x: f64| format!("{}", clampi(x));
    // make sure the term touches the range
    let (a, b, c, d) = (v[0].min(hi), v[1], v[2], v[3].max(lo));
    let (b, c) = (b.clamp(a, d), c.clamp(a, d));
    match kind % 4 {
        0 => format!("Triangle {} {} {}", f(a), f(b), f(d.max(a + 1e-3 * w))),
        1 => format!(
            "Trapezoid {} {} {} {}",
            f(a),
            f(b),
            f(c),
            f(d.max(a + 1e-3 * w))
        ),
        2 => {
            // Jumps sit on the boundaries of the 1e6 midpoint cells, where the midpoint rule
            // is exact for a jump (elsewhere its error is O(dx), not O(dx^2)).
            let dx = w / 1e6;
            let snap = |x: f64| lo + ((x - lo) / dx).round() * dx;
            let s = snap(a.max(lo - 0.1 * w));
            let e = snap(d.max(s + 1e-3 * w));
            format!("Rectangle {s} {e}")
        }
        _ => {
            // A ramp's support runs from its start to infinity in the direction it rises, so
            // a rising one must start at or below `hi` and a falling one at or above `lo`.
            let (s, e) = if p[0] < 0.5 {
                (b.min(hi), c.max(b + 1e-3 * w))
            } else {
                (c.max(b + 1e-3 * w).max(lo), b)
            };
            format!("Ramp {} {}", f(s), f(e))
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]
    #[test]
    fn exact_centroid_matches_million_point_midpoint_rule(
        lo in -5.0f64..5.0,
        width in 0.5f64..20.0,
        product in any::<bool>(),
        terms in prop::collection::vec((0u8..4, [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0], 0.05f64..1.0), 1..6),
    ) {
        let hi = lo + width;
        let shapes: Vec<(String, String)> = terms
            .iter()
            .enumerate()
            .map(|(i, (k, p, _))| (format!("t{i}"), pl_shape(*k, lo, hi, *p)))
            .collect();
        let refs: Vec<(&str, &str)> = shapes.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
        let imp = if product { "AlgebraicProduct" } else { "Minimum" };
        let e = probe_engine(&refs, (lo, hi), imp, "Maximum", "Centroid 1000");
        prop_assert!(e.is_exact(0));
        let acts: Vec<f64> = terms.iter().map(|t| t.2).collect();
        let exact = eval1(&e, &acts);
        let x = e.explain(&acts);
        let agg = &x.outputs[0].aggregated;
        let bis = eval1(&probe_engine(&refs, (lo, hi), imp, "Maximum", "Bisector 1000"), &acts);
        let n = 1_000_000;
        let dx = width / n as f64;
        let (mut m, mut a, mut left, mut peak) = (0.0, 0.0, 0.0, 0.0_f64);
        for i in 0..n {
            let xi = lo + (i as f64 + 0.5) * dx;
            let y = agg.membership(xi);
            m += y * xi;
            a += y;
            peak = peak.max(y);
            if xi < bis {
                left += y;
            }
        }
        if a > 0.0 {
            let numeric = m / a;
            // The midpoint rule is second order where the set is smooth on the scale of a
            // cell, but an edge that rises within one cell (a triangle whose foot and peak
            // nearly meet, clipped low by the implication) acts as a jump the rule places only
            // to its cell: it moves the numeric centroid by up to that cell's share, peak / a,
            // of the width. Each term has at most two such edges (1e-9 alone failed on a
            // triangle rising over 4e-6 of a 0.5 range, clipped at 0.05: off by 2e-8).
            let edges = 2.0 * terms.len() as f64;
            let tolerance = (1e-9 + edges * peak / a) * width;
            prop_assert!((exact - numeric).abs() <= tolerance, "exact {} numeric {} diff {} (tolerance {})", exact, numeric, (exact - numeric).abs() / width, tolerance);
            // The bisector splits the area in halves, to the resolution of the 1e6 grid: the
            // sample the bisector falls beside moves the left share by up to its own share,
            // peak / a (a narrow set spans few samples, so a fixed 1e-5 failed on one).
            let resolution = 1e-6 + peak / a;
            prop_assert!((left / a - 0.5).abs() <= resolution, "bisector {} left fraction {} (resolution {})", bis, left / a, resolution);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, .. ProptestConfig::default() })]
    /// Random edits of a valid file never panic the importer, and whatever imports evaluates
    /// (and explains) without panicking on arbitrary inputs, NaN included.
    #[test]
    fn mutated_fll_never_panics(
        edits in prop::collection::vec((0usize..400, prop::sample::select(vec![
            "", " ", "(", ")", "and", "or", "not", "is", "x", "z", "lo", "0", "-1", "nan", "inf",
            "1e308", ":", "\n", "Triangle", "Constant", "with", "then", "#",
        ])), 1..6),
        xs in prop::collection::vec(prop::num::f64::ANY, 0..3),
    ) {
        let mut text = GOOD.to_string();
        for (pos, s) in edits {
            let mut p = pos.min(text.len());
            while !text.is_char_boundary(p) { p -= 1; }
            let end = (p + 2).min(text.len());
            let end = if text.is_char_boundary(end) { end } else { p };
            text.replace_range(p..end, s);
        }
        if let Ok(e) = Engine::from_fll(&text) {
            let mut s = e.scratch();
            let mut y = vec![0.0; e.outputs().len()];
            e.evaluate(&xs, &mut y, &mut s);
            let _ = e.explain(&xs);
            prop_assert_eq!(Engine::from_fll(&e.to_fll()).ok(), Some(e.clone()));
        }
    }
}

// ---------- property: curved output terms, quadrature vs 1,000,000-point midpoint rule ----------
fn curved_shape(kind: u8, lo: f64, hi: f64, p: [f64; 4]) -> String {
    let w = hi - lo;
    let at = |t: f64| lo + t * w;
    match kind % 12 {
        0 => format!("Gaussian {} {}", at(p[0]), (0.02 + 0.3 * p[1]) * w),
        1 => format!(
            "Bell {} {} {}",
            at(p[0]),
            (0.05 + 0.3 * p[1]) * w,
            0.5 + 4.0 * p[2]
        ),
        2 => {
            let slope = (1.0 + 20.0 * p[1]) / w * if p[2] < 0.5 { -1.0 } else { 1.0 };
            format!("Sigmoid {} {slope}", at(p[0]))
        }
        3 | 4 => {
            let start = at(0.8 * p[0]);
            let end = start + (0.05 + 0.5 * p[1]) * w;
            let kind = if kind % 12 == 3 { "SShape" } else { "ZShape" };
            format!("{kind} {start} {end}")
        }
        5 => {
            let mut v = p.map(at);
            v.sort_by(f64::total_cmp);
            let d = v[3].max(v[0] + 1e-3 * w);
            format!("PiShape {} {} {} {}", v[0], v[1], v[2].min(d), d)
        }
        6 => format!(
            "GaussianProduct {} {} {} {}",
            at(p[0]),
            (0.02 + 0.2 * p[1]) * w,
            at(p[2]),
            (0.02 + 0.2 * p[3]) * w
        ),
        7 => format!("Cosine {} {}", at(p[0]), (0.1 + 0.8 * p[1]) * w),
        8 => format!("Spike {} {}", at(p[0]), (0.1 + p[1]) * w),
        9 => {
            let end = at(p[0]);
            let d = (0.05 + 0.5 * p[1]) * w;
            let inflection = if p[2] < 0.5 { end - d } else { end + d };
            format!("Concave {inflection} {end}")
        }
        10 => {
            let left = at(0.6 * p[0]);
            format!(
                "SigmoidDifference {left} {} {} {}",
                (2.0 + 20.0 * p[1]) / w,
                (2.0 + 20.0 * p[2]) / w,
                left + (0.1 + 0.4 * p[3]) * w
            )
        }
        _ => {
            let left = at(0.6 * p[0]);
            format!(
                "SigmoidProduct {left} {} {} {}",
                (2.0 + 20.0 * p[1]) / w,
                -(2.0 + 20.0 * p[2]) / w,
                left + (0.1 + 0.4 * p[3]) * w
            )
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]
    /// The quadrature of curved sets (every curved kind, a piecewise-linear one mixed in,
    /// min or product implication, max / algebraic-sum / Einstein-sum aggregation) agrees
    /// with a 10^6-point midpoint integral of the same aggregated set to 1e-9 of the range.
    #[test]
    fn curved_centroid_matches_million_point_midpoint_rule(
        lo in -5.0f64..5.0,
        width in 0.5f64..20.0,
        product in any::<bool>(),
        aggregation in 0u8..3,
        terms in prop::collection::vec((0u8..12, [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0], 0.05f64..1.0), 1..6),
        linear in (0u8..4, [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0]),
    ) {
        let hi = lo + width;
        let mut shapes: Vec<(String, String)> = terms
            .iter()
            .enumerate()
            .map(|(i, (k, p, _))| (format!("t{i}"), curved_shape(*k, lo, hi, *p)))
            .collect();
        // One piecewise-linear term among the curved ones (its jumps snapped to the grid).
        shapes.push(("pl".into(), pl_shape(linear.0, lo, hi, linear.1)));
        let refs: Vec<(&str, &str)> = shapes.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
        let imp = if product { "AlgebraicProduct" } else { "Minimum" };
        let agg = ["Maximum", "AlgebraicSum", "EinsteinSum"][usize::from(aggregation)];
        let e = probe_engine(&refs, (lo, hi), imp, agg, "Centroid 1000");
        prop_assert!(e.is_quadrature(0));
        let mut acts: Vec<f64> = terms.iter().map(|t| t.2).collect();
        acts.push(0.5);
        let exact = eval1(&e, &acts);
        let x = e.explain(&acts);
        let set = &x.outputs[0].aggregated;
        let n = 1_000_000;
        let dx = width / n as f64;
        let (mut m, mut a) = (0.0, 0.0);
        for i in 0..n {
            let xi = lo + (i as f64 + 0.5) * dx;
            let y = set.membership(xi);
            m += y * xi;
            a += y;
        }
        if a > 0.0 {
            let numeric = m / a;
            prop_assert!(
                (exact - numeric).abs() <= 1e-9 * width,
                "exact {} numeric {} diff {:.3e} of the range",
                exact, numeric, (exact - numeric).abs() / width
            );
        }
    }
}
