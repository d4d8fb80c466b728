//! The maximum-based defuzzifiers (smallest, mean and largest of maximum) are exact for every
//! term kind under every aggregation: checked against a reference that finds the maximum of
//! the aggregated set itself (a dense scan, then golden-section search and a local model of
//! the peak), not by sampling at the declared resolution.

use fuzzynav::fuzzy::{Engine, Integration};
use proptest::prelude::*;

const AGGREGATIONS: [&str; 9] = [
    "Maximum",
    "AlgebraicSum",
    "BoundedSum",
    "DrasticSum",
    "EinsteinSum",
    "HamacherSum",
    "NilpotentMaximum",
    "NormalizedSum",
    "UnboundedSum",
];

/// One input per output term; the input's value is the activation of the rule of that term.
fn probe_engine(terms: &[String], range: (f64, f64), imp: &str, agg: &str, defuzz: &str) -> Engine {
    let mut s = String::from("Engine: probe\n");
    for i in 0..terms.len() {
        s += &format!("InputVariable: a{i}\n  range: 0 1\n  term: one Ramp 0 1\n");
    }
    s += &format!(
        "OutputVariable: out\n  range: {} {}\n  aggregation: {agg}\n  defuzzifier: {defuzz}\n  default: nan\n",
        range.0, range.1
    );
    for (i, shape) in terms.iter().enumerate() {
        s += &format!("  term: t{i} {shape}\n");
    }
    s += &format!(
        "RuleBlock:\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: {imp}\n"
    );
    for i in 0..terms.len() {
        s += &format!("  rule: if a{i} is one then out is t{i}\n");
    }
    Engine::from_fll(&s).unwrap_or_else(|e| panic!("{e}\n{s}"))
}

fn eval1(e: &Engine, x: &[f64]) -> f64 {
    let mut y = [0.0];
    let mut s = e.scratch();
    e.evaluate(x, &mut y, &mut s);
    y[0]
}

/// A term of kind `kind % 18` (every kind an integral output accepts) inside `[lo, hi]`.
fn shape(kind: u8, lo: f64, hi: f64, p: [f64; 4]) -> String {
    let w = hi - lo;
    // Peaks stay 2% inside the range: the reference's local model of a peak needs room on
    // both sides of it.
    let at = |t: f64| lo + (0.02 + 0.96 * t) * w;
    let mut v = p.map(at);
    v.sort_by(f64::total_cmp);
    let d = v[3].max(v[0] + 0.01 * w);
    match kind % 18 {
        0 => format!("Triangle {} {} {}", v[0], v[1].min(d), d),
        1 => format!("Trapezoid {} {} {} {}", v[0], v[1].min(d), v[2].min(d), d),
        2 => format!("Rectangle {} {}", v[0], d),
        3 => {
            if p[3] < 0.5 {
                format!("Ramp {} {}", v[0], d)
            } else {
                format!("Ramp {} {}", d, v[0])
            }
        }
        4 => format!(
            "Discrete {} 0 {} {} {} {} {} 0",
            v[0],
            v[1] + 0.001 * w,
            0.2 + 0.8 * p[0],
            v[2] + 0.002 * w,
            0.2 + 0.8 * p[1],
            d + 0.003 * w
        ),
        5 => format!(
            "Binary {} {}",
            at(0.1 + 0.8 * p[0]),
            if p[1] < 0.5 { "inf" } else { "-inf" }
        ),
        6 => format!("Gaussian {} {}", at(p[0]), (0.02 + 0.3 * p[1]) * w),
        7 => format!(
            "GaussianProduct {} {} {} {}",
            at(p[0]),
            (0.02 + 0.2 * p[1]) * w,
            at(p[2]),
            (0.02 + 0.2 * p[3]) * w
        ),
        // Slope 1 (the top goes as |u|^(2 slope)): below 1 the top is a cusp, above it flat
        // to second order, and next to either a reference working from values alone cannot
        // place a peak that another term shifts off the centre to 1e-9 of the range.
        8 => format!("Bell {} {} 1", at(p[0]), (0.05 + 0.3 * p[1]) * w),
        9 => format!("PiShape {} {} {} {}", v[0], v[1].min(d), v[2].min(d), d),
        10 => format!("SShape {} {}", v[0], d),
        11 => format!("ZShape {} {}", v[0], d),
        12 => {
            let slope = (1.0 + 20.0 * p[1]) / w * if p[2] < 0.5 { -1.0 } else { 1.0 };
            format!("Sigmoid {} {slope}", at(p[0]))
        }
        13 => {
            let left = at(0.6 * p[0]);
            format!(
                "SigmoidDifference {left} {} {} {}",
                (2.0 + 20.0 * p[1]) / w,
                (2.0 + 20.0 * p[2]) / w,
                left + (0.1 + 0.4 * p[3]) * w
            )
        }
        14 => {
            let left = at(0.6 * p[0]);
            format!(
                "SigmoidProduct {left} {} {} {}",
                (2.0 + 20.0 * p[1]) / w,
                -(2.0 + 20.0 * p[2]) / w,
                left + (0.1 + 0.4 * p[3]) * w
            )
        }
        15 => format!("Cosine {} {}", at(p[0]), (0.1 + 0.8 * p[1]) * w),
        16 => format!("Spike {} {}", at(p[0]), (0.1 + p[1]) * w),
        _ => {
            let end = at(p[0]);
            let d = (0.05 + 0.5 * p[1]) * w;
            let inflection = if p[2] < 0.5 { end - d } else { end + d };
            format!("Concave {inflection} {end}")
        }
    }
}

/// Where `f` peaks near `x` (within the bracket `(a, b)`), found from `f` alone: golden-section
/// search, then, away from the range's ends and jumps, a parabola through the peak for a
/// smooth maximum or the crossing of the two sides' lines for a kink.
fn refine_peak(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, lo: f64, hi: f64) -> (f64, f64) {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    for _ in 0..200 {
        if f(c) >= f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    // At a jump the search ends on either side of it: take the higher one.
    let x = [0.5 * (a + b), a, b]
        .into_iter()
        .fold(
            0.5 * (a + b),
            |best, t| if f(t) > f(best) { t } else { best },
        );
    let w = hi - lo;
    // Next to an end that is at least as high, the end is the maximum (peaks stay clear of
    // the ends, see `shape`).
    if hi - x < 1e-6 * w && f(hi) >= f(x) {
        return (hi, 0.0);
    }
    if x - lo < 1e-6 * w && f(lo) >= f(x) {
        return (lo, 0.0);
    }
    // Near an end of the range the differences below shrink so as to stay inside it.
    let h = (1e-5 * w).min((x - lo) / 300.0).min((hi - x) / 300.0);
    if h <= 1e-13 * w {
        return (if x - lo < hi - x { lo } else { hi }, 0.0);
    }
    if f(x) - f(x + h).max(f(x - h)) > 1e-4 {
        return (x, 0.0); // a spike of width below h
    }
    let step = (f(x + h) - f(x - h)).abs();
    if step > 1e-4 && (f(x + 0.01 * h) - f(x - 0.01 * h)).abs() > 0.5 * step {
        // A jump (the step does not shrink with h): the search has converged near it;
        // bisection between the two levels finds it, and the maximum is on its high side.
        let (yl, yr) = (f(x - h), f(x + h));
        let mid_level = 0.5 * (yl + yr);
        let (mut high, mut low) = if yl > yr {
            (x - h, x + h)
        } else {
            (x + h, x - h)
        };
        for _ in 0..100 {
            let m = 0.5 * (high + low);
            if f(m) > mid_level { high = m } else { low = m }
        }
        return (high, 0.0);
    }
    // The zero of the symmetric difference f(x + h) - f(x - h) near x: the peak itself
    // where the peak is symmetric (any power), within O(h^2) where it is smooth.
    let dzero = |h: f64| {
        let d = |t: f64| f(t + h) - f(t - h);
        let (mut a, mut b) = (x - 0.5 * h, x + 0.5 * h);
        if !(d(a) > 0.0 && d(b) < 0.0) {
            return None;
        }
        for _ in 0..100 {
            let m = 0.5 * (a + b);
            if d(m) > 0.0 { a = m } else { b = m }
        }
        Some(0.5 * (a + b))
    };
    // A smooth peak: the estimates at 100 h, 10 h and h agree up to their O(h^2) bias, which
    // Richardson's step removes from the two larger ones (the smaller h is noisier). Estimates
    // that disagree (or no zero near x) mean a kink.
    if let (Some(v1), Some(v2), Some(v3)) = (dzero(100.0 * h), dzero(10.0 * h), dzero(h))
        && (v1 - v2).abs() <= 1e-3 * w
        && (v2 - v3).abs() <= 1e-5 * w
    {
        let x = v2 - (v1 - v2) / 99.0;
        // Next to a knot (a jump of the curvature) the bias is not O(h^2): the spread of
        // the estimates bounds what this model can tell.
        return (
            x,
            (v3 - x)
                .abs()
                .max((v2 - x).abs() / 10.0)
                .max((v1 - v2).abs() / 10.0),
        );
    }
    // A kink: the lines through two points on each side meet at it.
    let k = 0.1 * h;
    let sl = (f(x - k) - f(x - 2.0 * k)) / k;
    let sr = (f(x + 2.0 * k) - f(x + k)) / k;
    let (yl, yr) = (f(x - k), f(x + k));
    // yl + sl (t - (x - k)) = yr + sr (t - (x + k))
    // A kink jumps the slope by much more than the curvature turns it over 3 k (else it is
    // a smooth peak beside a knot, placed only to about k).
    let sll = (f(x - 2.0 * k) - f(x - 3.0 * k)) / k;
    let srr = (f(x + 3.0 * k) - f(x + 2.0 * k)) / k;
    let turn = 3.0 * (sll - sl).abs().max((sr - srr).abs());
    if sl > 1e-6 && sr < -1e-6 && sl - sr > 10.0 * turn {
        ((yr - yl + sl * (x - k) - sr * (x + k)) / (sl - sr), 0.0)
    } else {
        // Flat on a side (a jump of the curvature only): no line to meet.
        (x, 10.0 * h)
    }
}

/// Where the set leaves its plateau at level `y` going from `inside` towards the next scan
/// point `next` (and beyond while the set has not dropped enough): the last point with
/// `f >= y`, or, where the set leaves tangentially (as an S-shape meets its top), the edges
/// `x(t)` of `f >= y - t` for `t`, `4 t` and `16 t` extrapolated to `t = 0` (`x(t) - x(0)`
/// goes as `sqrt(t)` there, plus a term in `t`).
fn plateau_edge(f: &dyn Fn(f64) -> f64, y: f64, inside: f64, next: f64, lo: f64, hi: f64) -> f64 {
    let t = 1e-9 * y;
    let mut outside = next;
    let mut k = next - inside;
    while f(outside) >= y - 16.0 * t && outside > lo && outside < hi {
        k *= 2.0;
        outside = (inside + k).clamp(lo, hi);
    }
    let edge = |level: f64| {
        let (mut a, mut b) = (inside, outside);
        for _ in 0..100 {
            let m = 0.5 * (a + b);
            if f(m) >= level { a = m } else { b = m }
        }
        a
    };
    let (x1, x4, x16) = (edge(y - t), edge(y - 4.0 * t), edge(y - 16.0 * t));
    let (d1, d2) = (x4 - x1, x16 - x4);
    // A transversal edge (x(t) linear in t: ratio 4) or a jump is where f drops below y; a
    // tangential one (ratio 2) is found by the extrapolation, as the set stays within
    // rounding of y for a while beyond it.
    if d1 != 0.0 && d2 / d1 < 2.5 {
        // x(t) = x(0) + a sqrt(t) + b t: the three edges give a and b.
        x1 - d1 + (d2 - 2.0 * d1) / 3.0
    } else {
        edge(y * (1.0 - 4.0 * f64::EPSILON))
    }
}

/// The reference smallest, mean and largest of maximum of `f` on `[lo, hi]`, and how far
/// the reference itself may be off (zero but for smooth peaks next to a knot).
/// `zeros` are points where a term vanishes inside its support (a SigmoidDifference's
/// logistics cross): under the drastic and nilpotent sums the set dips there over a width
/// no grid resolves, so the scan includes them.
fn reference(
    f: &dyn Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    zeros: &[f64],
) -> Option<([f64; 3], [f64; 3])> {
    let mut xs: Vec<f64> = (0..=20_000)
        .map(|i| lo + (hi - lo) * (f64::from(i) / 20_000.0))
        .collect();
    xs.extend(zeros.iter().filter(|&&z| z > lo && z < hi));
    xs.sort_by(f64::total_cmp);
    let n = xs.len() - 1;
    let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let top = ys.iter().fold(0.0_f64, |m, &y| m.max(y));
    if top <= 0.0 {
        return None;
    }
    // Local maxima of the scan (runs of equal values), each refined.
    let mut cands: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut i = 0;
    while i <= n {
        // Values within a few rounding steps of each other are equal (rounding noise).
        let same = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs());
        let mut j = i;
        while j < n && same(ys[j + 1], ys[i]) {
            j += 1;
        }
        let y = ys[i..=j].iter().fold(ys[i], |m, &v| m.min(v));
        let left_lower = i == 0 || (ys[i - 1] < y && !same(ys[i - 1], y));
        let right_lower = j == n || (ys[j + 1] < y && !same(ys[j + 1], y));
        if left_lower && right_lower && ys[i] >= top - 1e-3 {
            if j > i {
                // A plateau: its edges where the set leaves it.
                let s1 = if i == 0 && f(lo) >= y {
                    lo
                } else {
                    plateau_edge(f, y, xs[i], xs[i - 1], lo, hi)
                };
                let e0 = if j == n && f(hi) >= y {
                    hi
                } else {
                    plateau_edge(f, y, xs[j], xs[j + 1], lo, hi)
                };
                cands.push((s1, e0, y, 0.0));
            } else {
                let a = if i == 0 { lo } else { xs[i - 1] };
                let b = if i == n { hi } else { xs[i + 1] };
                let (x, unc) = refine_peak(f, a, b, lo, hi);
                cands.push((x, x, f(x).max(y), unc));
            }
        }
        i = j + 1;
    }
    let ymax = cands.iter().fold(0.0_f64, |m, c| m.max(c.2));
    // Values within a few rounding steps of the maximum are the maximum (rounding noise).
    let tops: Vec<_> = cands
        .iter()
        .filter(|c| c.2 >= ymax * (1.0 - 4.0 * f64::EPSILON))
        .collect();
    let (first, last) = (tops.first()?, tops.last()?);
    // A plateau that curved tails tilt by more than rounding (its ends and middle differ by
    // more than a few ulps) has no well-defined extent: where the first plateau of maximum
    // ends depends on rounding, so its mean is not compared (infinite spread).
    let (a, m, b) = (f(first.0), f(0.5 * (first.0 + first.1)), f(first.1));
    let tilted = first.1 > first.0
        && (a.max(m).max(b) - a.min(m).min(b)) > 4.0 * f64::EPSILON * a.max(m).max(b);
    let mean_spread = if tilted { f64::INFINITY } else { first.3 };
    Some((
        [first.0, 0.5 * (first.0 + first.1), last.1],
        [first.3, mean_spread, last.3],
    ))
}

proptest! {
    // A fixed seed: the same 300 cases on every run, so a run fails only on a change (the
    // file of regressions adds the hard cases found so far).
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_seed: proptest::test_runner::RngSeed::Fixed(25),
        .. ProptestConfig::default()
    })]
    /// Smallest, mean and largest of maximum of random sets of every term kind under every
    /// aggregation (and min or product implication) lie within 1e-9 of the range of the
    /// reference maximum. Sampling at the declared resolution (100 here) misses by up to
    /// half a sample, 5e-3 of the range.
    #[test]
    fn maximum_defuzzifiers_are_exact(
        lo in -5.0f64..5.0,
        width in 0.5f64..20.0,
        product in any::<bool>(),
        aggregation in 0usize..9,
        terms in prop::collection::vec((0u8..18, [0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0], 0.05f64..1.0), 1..5),
    ) {
        let hi = lo + width;
        let shapes: Vec<String> = terms.iter().map(|(k, p, _)| shape(*k, lo, hi, *p)).collect();
        let imp = if product { "AlgebraicProduct" } else { "Minimum" };
        let agg = AGGREGATIONS[aggregation];
        let acts: Vec<f64> = terms.iter().map(|t| t.2).collect();
        let som = probe_engine(&shapes, (lo, hi), imp, agg, "SmallestOfMaximum 100");
        let x = som.explain(&acts);
        let set = &x.outputs[0].aggregated;
        let f = |x: f64| set.membership(x);
        let zeros: Vec<f64> = shapes
            .iter()
            .filter_map(|s| {
                let p: Vec<f64> = s.strip_prefix("SigmoidDifference ")?.split(' ').map(|v| v.parse().unwrap()).collect();
                Some((p[1] * p[0] - p[2] * p[3]) / (p[1] - p[2]))
            })
            .collect();
        let Some((wants, uncs)) = reference(&f, lo, hi, &zeros) else {
            return Ok(());
        };
        let ymax = wants.iter().fold(0.0_f64, |m, &x| m.max(f(x)));
        for (k, defuzz) in ["SmallestOfMaximum", "MeanOfMaximum", "LargestOfMaximum"].into_iter().enumerate() {
            let e = probe_engine(&shapes, (lo, hi), imp, agg, &format!("{defuzz} 100"));
            let got = eval1(&e, &acts);
            let want = wants[k];
            if uncs[k].is_infinite() {
                continue;
            }
            if uncs[k] > 0.0 && k != 1 {
                // Where the reference cannot place the peak to 1e-9, the answer must be
                // within its spread and as high as the reference's point (to the rounding of
                // the memberships' products, 1e-13).
                prop_assert!(f(got) >= ymax * (1.0 - 1e-13), "{} {:?}: f({}) = {} below {}", defuzz, shapes, got, f(got), ymax);
            }
            prop_assert!(
                (got - want).abs() <= 1e-9 * width + 2.0 * uncs[k],
                "{} of {:?} under {} / {}: got {} reference {} ({:.2e} of the range)",
                defuzz, shapes, agg, imp, got, want, (got - want).abs() / width
            );
        }
    }
}

/// A set whose maximum is a plateau that starts at a trapezoid's vertex: the smallest of
/// maximum is that vertex, not the first sample after it.
#[test]
fn smallest_of_maximum_of_a_normalized_sum_starts_at_the_plateau() {
    let terms = [
        "Trapezoid 0.2 0.45 0.6 0.8".to_string(),
        "Trapezoid 0.5 0.7 0.9 1".to_string(),
    ];
    for (defuzz, want) in [
        ("SmallestOfMaximum", 0.45),
        ("LargestOfMaximum", 0.6 + 0.2 * 0.3),
        ("MeanOfMaximum", 0.5 * (0.45 + 0.66)),
    ] {
        let e = probe_engine(
            &terms,
            (0.0, 1.0),
            "Minimum",
            "NormalizedSum",
            &format!("{defuzz} 1000"),
        );
        let got = eval1(&e, &[1.0, 0.3]);
        assert!((got - want).abs() < 1e-12, "{defuzz}: {got}, want {want}");
        // Sampling at the declared resolution is still there when asked for.
        // (The sampled mean of maximum happens to land on the exact one here.)
        let sampled = eval1(&e.with_integration(Integration::Sampled), &[1.0, 0.3]);
        if defuzz != "MeanOfMaximum" {
            assert!((sampled - want).abs() > 1e-4, "{defuzz} sampled: {sampled}");
        }
    }
}
