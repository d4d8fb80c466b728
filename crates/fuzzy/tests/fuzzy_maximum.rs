//! The maximum-based defuzzifiers (smallest, mean and largest of maximum) are exact for every
//! term kind under every aggregation: checked against a reference that finds the maximum of
//! the aggregated set itself (the set's knots, a dense scan, then golden-section search and a
//! local model of the peak), not by sampling at the declared resolution, under the definition
//! of docs/fuzzy-engine.md (a jump's higher side counts; values within 1e-12 of the maximum
//! are at it).

use fuzzynav_fuzzy::{Engine, Integration};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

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
/// smooth maximum or the crossing of the two sides' lines for a kink. And how far off that
/// may be.
fn refine_peak(
    f: &dyn Fn(f64) -> f64,
    (mut a, mut b): (f64, f64),
    x: f64,
    (lo, hi): (f64, f64),
) -> (f64, f64) {
    let start = x;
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
    // At a jump the search ends on either side of it: take the higher one. (And a top
    // narrower than the bracket's first parts can escape the search: the scan's point then
    // stays the best.)
    let x = [0.5 * (a + b), a, b, start]
        .into_iter()
        .fold(
            0.5 * (a + b),
            |best, t| if f(t) > f(best) { t } else { best },
        );
    let (at, unc) = peak_model(f, x, lo, hi);
    // A model that places the peak lower than the search found it (beyond rounding) is
    // off: the search's point, as far from the model's as that.
    if f(at) < f(x) * (1.0 - 4.0 * f64::EPSILON) {
        (x, unc.max((at - x).abs()))
    } else {
        (at, unc)
    }
}

/// The peak near `x` (where golden-section search ended) from a local model: see
/// [`refine_peak`].
fn peak_model(f: &dyn Fn(f64) -> f64, x: f64, lo: f64, hi: f64) -> (f64, f64) {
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
/// point `next` (and beyond while it stays within rounding of `y`), if it is an edge: a
/// departure at a knot (a clip crossing, an S-shape meeting its top) or a drop (the set jumps
/// or falls away linearly). `None` where the set only drifts off the level, as on a stretch a
/// curved tail tilts or on the top of a bump too flat to tell from rounding: no plateau ends
/// there.
fn plateau_edge(
    f: &dyn Fn(f64) -> f64,
    y: f64,
    (inside, next): (f64, f64),
    (lo, hi): (f64, f64),
    knots: &[f64],
) -> Option<f64> {
    let level = y * (1.0 - 4.0 * f64::EPSILON);
    // Where the set rises above the level on the way out, this side is no plateau's.
    let above = |x: f64| f(x) > y * (1.0 + 8.0 * f64::EPSILON);
    let mut outside = next;
    let mut k = next - inside;
    while f(outside) >= level {
        if outside <= lo || outside >= hi || above(outside) {
            return None;
        }
        k *= 2.0;
        outside = (inside + k).clamp(lo, hi);
    }
    let (mut a, mut b) = (inside, outside);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if f(m) >= level { a = m } else { b = m }
    }
    let x = a;
    if above(0.5 * (inside + x)) {
        return None;
    }
    let dir = (next - inside).signum();
    // A knot just inside that edge, which the set leaves (linearly or tangentially) as
    // slowly as it falls to the edge: the edge is the knot. (Only 4 ulps tell the edge from
    // the knot, and a dampened flank or an S-shape's end stays within them for a while.)
    let at_knot = knots
        .iter()
        .copied()
        .filter(|&k| (k - inside) * dir >= 0.0 && (x - k) * dir > 0.0)
        .max_by(|a, b| ((a - inside) * dir).total_cmp(&((b - inside) * dir)))
        .filter(|&k| y - f((k + 2.0 * (x - k)).clamp(lo, hi)) <= 32.0 * f64::EPSILON * y);
    // A drop: somewhere from a billionth to a millionth of the range further out the set is
    // clearly lower, and at twice the distance not 3 times as low (a jump, a slope; a tail's
    // tilt is lower by rounding only, a bump's flat top 4 times as low).
    let deficit = |d: f64| y - f((x + dir * d * (hi - lo)).clamp(lo, hi));
    let drop = [1e-9, 1e-8, 1e-7, 1e-6].into_iter().any(|d| {
        let (d1, d2) = (deficit(d), deficit(2.0 * d));
        d1 > 1e3 * f64::EPSILON * y && d2 < 3.0 * d1
    });
    at_knot.or(drop.then_some(x))
}

/// The knots of a term given as FLL text, as docs/fuzzy-engine.md lists them (its vertices,
/// edges, centres and extrema, the S-shapes' middles, the flanks' and logistics' inflections),
/// read from the text's own numbers.
fn knots_of(shape: &str) -> Vec<f64> {
    let mut words = shape.split(' ');
    let kind = words.next().unwrap_or_default();
    let p: Vec<f64> = words.map(|w| w.parse().unwrap()).collect();
    match kind {
        "Binary" | "Spike" | "Sigmoid" => vec![p[0]],
        "Concave" => vec![p[1]],
        "Discrete" => p.iter().step_by(2).copied().collect(),
        "Gaussian" | "Bell" => vec![p[0], p[0] - p[1], p[0] + p[1]],
        "Cosine" => vec![p[0] - 0.5 * p[1], p[0], p[0] + 0.5 * p[1]],
        "PiShape" => vec![
            p[0],
            0.5 * (p[0] + p[1]),
            p[1],
            p[2],
            0.5 * (p[2] + p[3]),
            p[3],
        ],
        "SShape" | "ZShape" => vec![p[0], 0.5 * (p[0] + p[1]), p[1]],
        "GaussianProduct" => {
            let mut k = vec![p[0], p[2], p[0] - p[1], p[2] + p[3]];
            if p[0] > p[2] {
                let (va, vb) = (p[1] * p[1], p[3] * p[3]);
                k.push((p[0] * vb + p[2] * va) / (va + vb));
            }
            k
        }
        // Where the two logistics cross (|a - b| has a kink there, and vanishes).
        "SigmoidDifference" => vec![(p[1] * p[0] - p[2] * p[3]) / (p[1] - p[2]), p[0], p[3]],
        "SigmoidProduct" => vec![p[0], p[3]],
        _ => p, // Triangle, Trapezoid, Rectangle, Ramp: every parameter is a vertex
    }
}

/// Where the term `shape` crosses the level `h` inside `(lo, hi)`: a 20,001-point scan of its
/// membership (and its knots) for a change of side, then bisection.
fn crossings(shape: &str, lo: f64, hi: f64, h: f64, knots: &[f64]) -> Vec<f64> {
    let e = probe_engine(
        &[shape.to_string()],
        (lo, hi),
        "Minimum",
        "Maximum",
        "Centroid",
    );
    let why = e.explain(&[1.0]);
    let g = |x: f64| why.outputs[0].aggregated.membership(x);
    let mut xs = grid(lo, hi, knots);
    xs.dedup();
    let mut out = Vec::new();
    for w in xs.windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let above = g(a) >= h;
        if (g(b) >= h) == above {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if !(m > a && m < b) {
                break;
            }
            if (g(m) >= h) == above { a = m } else { b = m }
        }
        // The side at or above the level.
        out.push(if above { a } else { b });
    }
    out
}

/// 20,001 evenly spaced points of `[lo, hi]` and `extra` points inside it, sorted.
fn grid(lo: f64, hi: f64, extra: &[f64]) -> Vec<f64> {
    let mut xs: Vec<f64> = (0..=20_000)
        .map(|i| lo + (hi - lo) * (f64::from(i) / 20_000.0))
        .collect();
    xs.extend(extra.iter().filter(|&&x| x > lo && x < hi));
    xs.sort_by(f64::total_cmp);
    xs
}

/// A place the maximum may be: a point (`x0 == x1`) or a plateau, its value, and how far the
/// reference may have misplaced it (zero but for smooth peaks next to a knot).
#[derive(Debug, Clone, Copy)]
struct Cand {
    x0: f64,
    x1: f64,
    y: f64,
    unc: f64,
}

/// What the reference knows of a set: its scan and its candidates, sorted by start.
struct Scan {
    xs: Vec<f64>,
    ys: Vec<f64>,
    cands: Vec<Cand>,
}

/// The set's value at `x` as the maximum takes it: at a jump, the higher of the two sides.
fn upper(f: &dyn Fn(f64) -> f64, x: f64, lo: f64, hi: f64) -> f64 {
    let mut y = f(x);
    if x > lo {
        y = y.max(f(x.next_down()));
    }
    if x < hi {
        y = y.max(f(x.next_up()));
    }
    y
}

/// The candidates of `f` on `[lo, hi]`: every knot (they include the points where a
/// SigmoidDifference vanishes, where under the drastic and nilpotent sums the set dips over a
/// width no grid resolves) with the higher side's value at a jump, and every local maximum of a
/// 20,001-point scan near the top, refined: a plateau to its edges, a peak by
/// [`refine_peak`]. `extra` are more points for the scan. `None` when the set is zero.
fn scan(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64, knots: &[f64], extra: &[f64]) -> Option<Scan> {
    let mut xs = grid(lo, hi, &[knots, extra].concat());
    xs.dedup();
    let n = xs.len() - 1;
    let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let top = ys.iter().fold(0.0_f64, |m, &y| m.max(y));
    if top <= 0.0 {
        return None;
    }
    let mut cands: Vec<Cand> = [lo, hi]
        .iter()
        .chain(knots)
        .filter(|&&k| k >= lo && k <= hi)
        .map(|&k| Cand {
            x0: k,
            x1: k,
            y: upper(f, k, lo, hi),
            unc: 0.0,
        })
        .collect();
    let knot_count = cands.len();
    // Runs of values equal to rounding (to their first), each a local maximum where both
    // neighbours are lower.
    let same = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs());
    let mut i = 0;
    while i <= n {
        let mut j = i;
        while j < n && same(ys[j + 1], ys[i]) {
            j += 1;
        }
        let y = ys[i..=j].iter().fold(ys[i], |m, &v| m.min(v));
        // (Lower than the run's highest value: a run over the flat top of a bump starts
        // and ends lower than its neighbours may be.)
        let highest = ys[i..=j].iter().fold(ys[i], |m, &v| m.max(v));
        let left_lower = i == 0 || ys[i - 1] < highest;
        let right_lower = j == n || ys[j + 1] < highest;
        if left_lower && right_lower && ys[i] >= top - 1e-3 {
            if j > i {
                // A plateau where both ends are edges; an edge alone is a point where the
                // set is highest (a tilted stretch ends there); with neither, the run is the
                // top of a bump, refined as a peak.
                let x0 = if i == 0 && f(lo) >= y {
                    Some(lo)
                } else {
                    plateau_edge(f, y, (xs[i], xs[i - 1]), (lo, hi), knots)
                };
                let x1 = if j == n && f(hi) >= y {
                    Some(hi)
                } else {
                    plateau_edge(f, y, (xs[j], xs[j + 1]), (lo, hi), knots)
                };
                let (x0, x1, unc) = match (x0, x1) {
                    (Some(a), Some(b)) => (a, b, 0.0),
                    (Some(x), None) | (None, Some(x)) => (x, x, 0.0),
                    (None, None) => {
                        let a = if i == 0 { lo } else { xs[i - 1] };
                        let b = if j == n { hi } else { xs[j + 1] };
                        let at = (i..=j).max_by(|&p, &q| ys[p].total_cmp(&ys[q])).unwrap();
                        let (x, unc) = refine_peak(f, (a, b), xs[at], (lo, hi));
                        (x, x, unc)
                    }
                };
                cands.push(Cand {
                    x0,
                    x1,
                    y: if x0 == x1 { upper(f, x0, lo, hi) } else { y },
                    unc,
                });
            } else {
                // A point that is not higher than the scan's 8 points on either side by more
                // than rounding is a ripple of a flat stretch, not a peak (a peak, however
                // flat, falls 64 times as far over 8 steps as over one).
                let (l, r) = (i.saturating_sub(8), (i + 8).min(n));
                let highest = ys[l..=r].iter().all(|&v| v <= y);
                let beside = if highest { ys[l].max(ys[r]) } else { y };
                if y - beside > 16.0 * f64::EPSILON * y {
                    let a = if i == 0 { lo } else { xs[i - 1] };
                    let b = if i == n { hi } else { xs[i + 1] };
                    let (x, unc) = refine_peak(f, (a, b), xs[i], (lo, hi));
                    // A plateau narrower than a step of the scan (a sum saturated over a
                    // moment): both sides are edges, and the set is clearly lower as far
                    // beyond them as the plateau is wide (not so beside a kink).
                    let (y, range) = (f(x), (lo, hi));
                    let edges = (
                        plateau_edge(f, y, (x, a), range, knots),
                        plateau_edge(f, y, (x, b), range, knots),
                    );
                    let lower = |x: f64| y - f(x.clamp(lo, hi)) > 1e3 * f64::EPSILON * y;
                    let (x0, x1, unc) = match edges {
                        (Some(x0), Some(x1))
                            if x1 > x0 && lower(2.0 * x0 - x1) && lower(2.0 * x1 - x0) =>
                        {
                            (x0, x1, 0.0)
                        }
                        _ => (x, x, unc),
                    };
                    cands.push(Cand { x0, x1, y, unc });
                }
            }
        }
        i = j + 1;
    }
    // A refined peak beside a knot that is as high (to rounding) may be that knot's peak,
    // misplaced where the set is flat to rounding around it (the flatter, the farther: a
    // bump 1e-12 high is placed only to 1e-4): the reference cannot tell the two apart, and
    // takes the distance as its own uncertainty.
    let exact: Vec<(f64, f64)> = cands[..knot_count].iter().map(|c| (c.x0, c.y)).collect();
    for c in cands[knot_count..].iter_mut().filter(|c| c.x0 == c.x1) {
        for &(k, y) in &exact {
            let d = (c.x0 - k).abs();
            let near = (1e-5 * (hi - lo)).max(4.0 * c.unc);
            if d > 0.0 && d < near && y >= c.y * (1.0 - 4.0 * f64::EPSILON) {
                c.unc = c.unc.max(d);
            }
        }
    }
    cands.sort_by(|a, b| a.x0.total_cmp(&b.x0));
    Some(Scan { xs, ys, cands })
}

/// Golden-section search for the least value of `f` on `[a, b]`.
fn least(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) <= f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    f(0.5 * (a + b))
}

/// The reference maximum `M` and, where the values within `tol` of it count as the maximum,
/// the smallest, mean and largest of maximum: the first (last) candidate at the maximum, and
/// the middle of the first run of them (those the set joins without dropping below
/// `(1 - tol) M`). Each is a range, as wide as the candidates' uncertainty.
fn answers(f: &dyn Fn(f64) -> f64, s: &Scan, tol: f64) -> (f64, [(f64, f64); 3]) {
    let m = s.cands.iter().fold(0.0_f64, |m, c| m.max(c.y));
    let floor = m - tol * m;
    // A plateau that a curved tail tilts by more than the tolerance is no plateau: its ends
    // are knots (or peaks), candidates of their own.
    let tops: Vec<&Cand> = s
        .cands
        .iter()
        .filter(|c| c.y >= floor && (c.x0 == c.x1 || (f(c.x0) >= floor && f(c.x1) >= floor)))
        .collect();
    // Whether the set stays at or above the floor strictly between a and b: at the scan's
    // points there and, near a local minimum of the scan close to the floor, at the least
    // value between its neighbours.
    let stays = |a: f64, b: f64| {
        let (i0, i1) = (
            s.xs.partition_point(|&x| x <= a),
            s.xs.partition_point(|&x| x < b),
        );
        if i0 >= i1 {
            return least(f, a, b) >= floor;
        }
        (i0..i1).all(|k| {
            let (l, r) = (k.saturating_sub(1), (k + 1).min(s.xs.len() - 1));
            let dip = s.ys[k] < s.ys[l] && s.ys[k] <= s.ys[r] && s.ys[k] < floor + 1e-9 * m;
            s.ys[k] >= floor && !(dip && least(f, s.xs[l].max(a), s.xs[r].min(b)) < floor)
        })
    };
    // The first run: its end is the largest end of the candidates it joins.
    let gap = 1e-12 * (s.xs[s.xs.len() - 1] - s.xs[0]);
    let mut run = vec![tops[0]];
    let mut end = tops[0].x1;
    for c in &tops[1..] {
        if c.x0 <= end + gap || stays(end, c.x0) {
            end = end.max(c.x1);
            run.push(c);
        } else {
            break;
        }
    }
    // Where each candidate may be: its place give or take twice its uncertainty.
    let least_of = |cs: &[&Cand], x: fn(&Cand) -> f64| {
        cs.iter().fold((f64::INFINITY, f64::INFINITY), |r, c| {
            (r.0.min(x(c) - 2.0 * c.unc), r.1.min(x(c) + 2.0 * c.unc))
        })
    };
    let most_of = |cs: &[&Cand], x: fn(&Cand) -> f64| {
        cs.iter()
            .fold((f64::NEG_INFINITY, f64::NEG_INFINITY), |r, c| {
                (r.0.max(x(c) - 2.0 * c.unc), r.1.max(x(c) + 2.0 * c.unc))
            })
    };
    let (first, last) = (least_of(&tops, |c| c.x0), most_of(&tops, |c| c.x1));
    let run_end = most_of(&run, |c| c.x1);
    (
        m,
        [
            first,
            (0.5 * (first.0 + run_end.0), 0.5 * (first.1 + run_end.1)),
            last,
        ],
    )
}

/// The tolerance of the maximum (docs/fuzzy-engine.md): memberships within this fraction of
/// the maximum are at it.
const TOP_TOL: f64 = 1e-12;

/// One case of the property: `terms` as the strategy draws them, `(kind, parameters,
/// activation)`.
fn check(
    lo: f64,
    width: f64,
    product: bool,
    aggregation: usize,
    terms: &[(u8, [f64; 4], f64)],
) -> Result<(), TestCaseError> {
    let hi = lo + width;
    let shapes: Vec<String> = terms
        .iter()
        .map(|(k, p, _)| shape(*k, lo, hi, *p))
        .collect();
    let imp = if product {
        "AlgebraicProduct"
    } else {
        "Minimum"
    };
    let agg = AGGREGATIONS[aggregation];
    let acts: Vec<f64> = terms.iter().map(|t| t.2).collect();
    let som = probe_engine(&shapes, (lo, hi), imp, agg, "SmallestOfMaximum 100");
    let x = som.explain(&acts);
    let set = &x.outputs[0].aggregated;
    let f = |x: f64| set.membership(x);
    // The set's knots: the terms' own and, under min implication, where each term crosses
    // its activation (where the implication clips it).
    let mut knots = Vec::new();
    for (s, &h) in shapes.iter().zip(&acts) {
        let own = knots_of(s);
        if !product {
            knots.extend(crossings(s, lo, hi, h, &own));
        }
        knots.extend(own);
    }
    // Under the nilpotent maximum and the drastic sum the two largest contributions decide
    // saturation, and where two contributions cross the set can drop out of it for a moment
    // narrower than a step of the scan: the scan takes in those crossings too.
    let mut crossings_of_two = Vec::new();
    if matches!(agg, "NilpotentMaximum" | "DrasticSum") {
        let whys: Vec<_> = shapes
            .iter()
            .zip(&acts)
            .map(|(s, &h)| {
                probe_engine(
                    std::slice::from_ref(s),
                    (lo, hi),
                    imp,
                    "Maximum",
                    "Centroid",
                )
                .explain(&[h])
            })
            .collect();
        let c = |p: usize, x: f64| whys[p].outputs[0].aggregated.membership(x);
        let xs = grid(lo, hi, &knots);
        for p in 0..whys.len() {
            for q in p + 1..whys.len() {
                let above = |x: f64| c(p, x) > c(q, x);
                for w in xs.windows(2) {
                    let (mut a, mut b) = (w[0], w[1]);
                    let side = above(a);
                    if above(b) == side {
                        continue;
                    }
                    for _ in 0..100 {
                        let m = 0.5 * (a + b);
                        if above(m) == side { a = m } else { b = m }
                    }
                    crossings_of_two.push(a);
                }
            }
        }
    }
    let Some(scan) = scan(&f, lo, hi, &knots, &crossings_of_two) else {
        return Ok(());
    };
    // Where a candidate sits on the tolerance's edge, either side is an answer: the engine
    // must agree with the reference at a tolerance 10% smaller or larger.
    let refs: Vec<_> = [1.0, 0.9, 1.1]
        .iter()
        .map(|k| answers(&f, &scan, k * TOP_TOL).1)
        .collect();
    let (m, _) = answers(&f, &scan, TOP_TOL);
    let scanned = scan.ys.iter().fold(0.0_f64, |m, &y| m.max(y));

    prop_assert!(
        scanned <= m + TOP_TOL * m,
        "the reference missed a top of {:?}: {} scanned, {} found",
        shapes,
        scanned,
        m
    );
    for (k, defuzz) in ["SmallestOfMaximum", "MeanOfMaximum", "LargestOfMaximum"]
        .into_iter()
        .enumerate()
    {
        let e = probe_engine(&shapes, (lo, hi), imp, agg, &format!("{defuzz} 100"));
        let got = eval1(&e, &acts);
        let (a, b) = refs[0][k];
        if b > a && k != 1 {
            // Where the reference cannot place a point to 1e-9, the answer must be within
            // its spread and at the maximum.
            prop_assert!(
                upper(&f, got, lo, hi) >= m - 1.1 * TOP_TOL * m,
                "{} of {:?}: f({}) = {} below the maximum {}",
                defuzz,
                shapes,
                got,
                f(got),
                m
            );
        }
        let tol = 1e-9 * width;
        prop_assert!(
            refs.iter()
                .any(|r| got >= r[k].0 - tol && got <= r[k].1 + tol),
            "{} of {:?} under {} / {}: got {} reference {:?} ({:.2e} of the range)",
            defuzz,
            shapes,
            agg,
            imp,
            got,
            (a, b),
            (got - 0.5 * (a + b)).abs() / width
        );
    }
    Ok(())
}

/// A fixed seed and 300 cases unless PROPTEST_RNG_SEED / PROPTEST_CASES ask for others (a
/// wider search by hand, which saves nothing to the regressions file: add what it finds).
fn config() -> ProptestConfig {
    let env = ProptestConfig::default();
    let by_hand = std::env::var_os("PROPTEST_RNG_SEED").is_some();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            env.cases
        } else {
            300
        },
        rng_seed: if by_hand {
            env.rng_seed
        } else {
            proptest::test_runner::RngSeed::Fixed(25)
        },
        failure_persistence: if by_hand {
            None
        } else {
            env.failure_persistence
        },
        ..env
    }
}

proptest! {
    // A fixed seed: the same 300 cases on every run, so a run fails only on a change (the
    // file of regressions adds the hard cases found so far).
    #![proptest_config(config())]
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
        check(lo, width, product, aggregation, &terms)?;
    }
}

/// Replays the cases of `tests/fuzzy_maximum.cases`, the failures that searches with other
/// seeds found (shrunk), and those of the file named by FUZZY_MAXIMUM_CASES, for a search by
/// hand. One case a line: lo, width, product 0/1, aggregation, then kind, 4 parameters and
/// activation per term; `#` starts a comment.
#[test]
fn replay_cases_found_by_searches() {
    let mut text = include_str!("fuzzy_maximum.cases").to_string();
    if let Some(path) = std::env::var_os("FUZZY_MAXIMUM_CASES") {
        text += &std::fs::read_to_string(path).unwrap();
    }
    let mut failed = 0;
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or_default().trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect();
        let terms: Vec<(u8, [f64; 4], f64)> = v[4..]
            .chunks(6)
            .map(|t| (t[0] as u8, [t[1], t[2], t[3], t[4]], t[5]))
            .collect();
        if let Err(e) = check(v[0], v[1], v[2] != 0.0, v[3] as usize, &terms) {
            failed += 1;
            println!("{line}\n  {e}");
        }
    }
    assert_eq!(failed, 0);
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

/// Smallest, mean and largest of maximum of the set of `(FLL shape, activation)` terms.
fn three(terms: &[(&str, f64)], range: (f64, f64), imp: &str, agg: &str) -> [f64; 3] {
    let shapes: Vec<String> = terms.iter().map(|t| t.0.to_string()).collect();
    let acts: Vec<f64> = terms.iter().map(|t| t.1).collect();
    ["SmallestOfMaximum", "MeanOfMaximum", "LargestOfMaximum"].map(|d| {
        eval1(
            &probe_engine(&shapes, range, imp, agg, &format!("{d} 100")),
            &acts,
        )
    })
}

/// Issue 25's case (b): a Binary step, a Spike and a Triangle, each fired at 0.05 under
/// EinsteinSum. The Binary and the clipped Triangle make `0.1 / 1.0025` from where the
/// Triangle reaches 0.05 (0.0177232) to the Binary's edge (0.2119456), and the Spike and the
/// Triangle make the same level on [0.4502, 0.4725832]. The Spike's exponential tail, never
/// zero, lifts the first stretch by up to 7e-16 towards the edge: computed exactly, the set
/// is highest at the Binary's edge and nowhere else (what the engine answered for all three
/// before), while the reference of the property test, comparing neighbours to 4 ulps, saw the
/// rise as flat and lost the edge (0.450 for the smallest). Both stretches are within 1e-12
/// of the maximum, so both are at it: the first is the first run.
#[test]
fn a_stretch_a_tail_tilts_by_rounding_is_at_the_maximum_whole() {
    let terms = [
        ("Binary 0.2119456 -inf", 0.05),
        ("Spike 0.472576 0.0746", 0.05),
        ("Triangle 0.01 0.164464 0.4888", 0.05),
    ];
    let got = three(&terms, (0.0, 0.5), "Minimum", "EinsteinSum");
    let (start, edge, end) = (
        0.01 + 0.05 * (0.164464 - 0.01),
        0.2119456,
        0.4888 - 0.05 * (0.4888 - 0.164464),
    );
    let want = [start, 0.5 * (start + edge), end];
    for k in 0..3 {
        assert!(
            (got[k] - want[k]).abs() < 1e-12,
            "{k}: {got:?}, want {want:?}"
        );
    }
    // The tilt is there, and below the tolerance.
    let e = probe_engine(
        &terms.map(|t| t.0.to_string()),
        (0.0, 0.5),
        "Minimum",
        "EinsteinSum",
        "Centroid",
    );
    let why = e.explain(&[0.05; 3]);
    let f = |x: f64| why.outputs[0].aggregated.membership(x);
    assert!(
        f(edge) > f(0.1) && f(edge) > f(0.46),
        "{} {} {}",
        f(edge),
        f(0.1),
        f(0.46)
    );
    assert!(f(edge) - f(0.46) < 1e-12 * f(edge));
    // The case as the property test draws it.
    check(
        0.0,
        0.5,
        false,
        4,
        &[
            (5, [0.4009, 0.9510, 0.0, 0.0], 0.05),
            (16, [0.9637, 0.0492, 0.0, 0.0], 0.05),
            (0, [0.9975, 0.0, 0.8637, 0.3218], 0.05),
        ],
    )
    .unwrap();
}

/// At a jump the higher side counts, whatever the edge point's own value: under the drastic
/// product a triangle's consequent is its activation only where the triangle is within 1e-6
/// of 1 (an open interval around the apex) and 0 at the interval's ends themselves; the
/// smallest and largest of maximum are those ends.
#[test]
fn a_jump_counts_from_its_higher_side() {
    let got = three(
        &[("Triangle 0.2 0.5 0.8", 0.7)],
        (0.0, 1.0),
        "DrasticProduct",
        "Maximum",
    );
    let r = 0.3 * 1e-6;
    let want = [0.5 - r, 0.5, 0.5 + r];
    for k in 0..3 {
        assert!(
            (got[k] - want[k]).abs() < 1e-12,
            "{k}: {got:?}, want {want:?}"
        );
    }
}

/// A saturated sum is flat at 1 however the terms under it vary, and may drop out of
/// saturation between two of the search's scan points: here the nilpotent maximum is 1
/// where the Gaussian (or the Triangle) and the Concave add up to 1, on two plateaus with a
/// dip 0.003 wide between them, and the mean of maximum is the middle of the first, the
/// Gaussian's mean (the search used to run over the dip to the second plateau's end).
#[test]
fn a_saturated_sum_that_dips_between_scan_points_ends_its_plateau() {
    let terms = [
        (
            "Triangle 0.0708236931363184 0.37389197740282487 0.4384520541507697",
            0.9136871439956001,
        ),
        (
            "Gaussian 0.12062540988810527 0.04886201213566557",
            0.574524124102474,
        ),
        (
            "Concave 0.5005275602983122 0.4755275602983123",
            0.6815008035002034,
        ),
    ];
    let got = three(&terms, (0.0, 0.5), "AlgebraicProduct", "NilpotentMaximum");
    let (mean, sigma) = (0.12062540988810527, 0.04886201213566557);
    // Where 0.5745 g + 0.6815 reaches 1 - 1e-6.
    let g: f64 = (1.0 - 1e-6 - 0.6815008035002034) / 0.574524124102474;
    let r = sigma * (-2.0 * g.ln()).sqrt();
    assert!((got[0] - (mean - r)).abs() < 1e-12, "{got:?}");
    assert!((got[1] - mean).abs() < 1e-12, "{got:?}");
}

/// A SigmoidProduct clipped just below its peak: its two clip crossings, 0.0064 apart, fell
/// in one part of the crossing search and inside one scan interval, and the search took the
/// top for a single point where the set stops rising (all three answers 0.07468).
#[test]
fn a_top_clipped_between_two_scan_points_is_a_plateau() {
    let h = 0.8047834799528811;
    let terms = [(
        "SigmoidProduct 0.01 30.242167436055126 -37.792888789890824 0.13880303886719308",
        h,
    )];
    let got = three(&terms, (0.0, 0.5), "Minimum", "Maximum");
    let e = probe_engine(
        &[terms[0].0.to_string()],
        (0.0, 0.5),
        "Minimum",
        "Maximum",
        "Centroid",
    );
    let why = e.explain(&[1.0]);
    let m = |x: f64| why.outputs[0].aggregated.membership(x);
    // The ends are where the term crosses its activation, and the mean is their middle.
    for x in [got[0], got[2]] {
        assert!((m(x) - h).abs() < 1e-12, "{got:?}: {}", m(x));
    }
    assert!(got[2] - got[0] > 0.006, "{got:?}");
    assert!((got[1] - 0.5 * (got[0] + got[2])).abs() < 1e-15, "{got:?}");
}
