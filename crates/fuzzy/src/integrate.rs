//! Defuzzification of the aggregated output set: exact integration of piecewise-linear sets
//! and fuzzylite-compatible midpoint sampling.

use super::maximum::TOP_TOL;
use super::ops::TNorm;
use super::terms::Segment;

/// Reused buffers for the exact integration; sized once, cleared per call.
#[derive(Debug, Clone, Default)]
pub(crate) struct ExactBuf {
    pub knots: Vec<f64>,
    pub lines: Vec<(f64, f64)>,
    pub cursors: Vec<usize>,
    pub active: Vec<(usize, f64)>,
    pub pieces: Vec<Segment>,
}

/// Builds the upper envelope of `implication(term_j, h_j)` over `[lo, hi]` into `buf.pieces`
/// (pieces where the set is zero are left out).
/// `buf.active` holds `(term index, h_j)` and `segs[term]` the term's segments on `[lo, hi]`.
pub(crate) fn envelope(
    segs: &[Option<Vec<Segment>>],
    implication: TNorm,
    lo: f64,
    hi: f64,
    buf: &mut ExactBuf,
) {
    let ExactBuf {
        knots,
        lines,
        cursors,
        active,
        pieces,
    } = buf;
    knots.clear();
    pieces.clear();
    knots.push(lo);
    knots.push(hi);
    for &(t, h) in active.iter() {
        let Some(ss) = &segs[t] else { continue };
        for s in ss {
            knots.push(s.x0);
            if implication == TNorm::Minimum && (s.y0 - h) * (s.y1 - h) < 0.0 {
                let x = s.x0 + (h - s.y0) / (s.y1 - s.y0) * (s.x1 - s.x0);
                if x > s.x0 && x < s.x1 {
                    knots.push(x);
                }
            }
        }
    }
    knots.sort_unstable_by(f64::total_cmp);
    knots.dedup();
    cursors.clear();
    cursors.resize(active.len(), 0);
    for k in 0..knots.len().saturating_sub(1) {
        let (u, v) = (knots[k], knots[k + 1]);
        if v <= u || v.is_nan() {
            continue;
        }
        let mid = 0.5 * (u + v);
        lines.clear();
        for (ai, &(t, h)) in active.iter().enumerate() {
            let Some(ss) = &segs[t] else { continue };
            let mut c = cursors[ai];
            while c + 1 < ss.len() && ss[c].x1 <= mid {
                c += 1;
            }
            cursors[ai] = c;
            let s = &ss[c];
            let (yu, yv) = (s.at(u), s.at(v));
            // Only Minimum and AlgebraicProduct reach here (`Engine::pl_ok`).
            let (yu, yv) = if implication == TNorm::Minimum {
                (yu.min(h), yv.min(h))
            } else {
                (yu * h, yv * h)
            };
            // Lines that are zero on the whole interval never raise the envelope.
            if yu > 0.0 || yv > 0.0 {
                lines.push((yu, yv));
            }
        }
        upper_envelope(lines, u, v, pieces);
    }
}

/// Upper envelope of lines given by their values at `u` and `v`, appended as segments.
fn upper_envelope(lines: &[(f64, f64)], u: f64, v: f64, out: &mut Vec<Segment>) {
    if lines.is_empty() {
        return;
    }
    let w = v - u;
    let slope = |l: (f64, f64)| (l.1 - l.0) / w;
    let at = |l: (f64, f64), x: f64| {
        if x == u {
            l.0
        } else if x == v {
            l.1
        } else {
            l.0 + (l.1 - l.0) * ((x - u) / w)
        }
    };
    // Top line at u (ties: larger value at v, i.e. larger slope).
    let mut cur = 0;
    for (i, &l) in lines.iter().enumerate().skip(1) {
        let c = lines[cur];
        if l.0 > c.0 || (l.0 == c.0 && l.1 > c.1) {
            cur = i;
        }
    }
    let mut x = u;
    let mut guard = 0;
    loop {
        let c = lines[cur];
        let sc = slope(c);
        let mut best: Option<(f64, usize)> = None;
        for (i, &l) in lines.iter().enumerate() {
            if i == cur {
                continue;
            }
            let sl = slope(l);
            if sl <= sc {
                continue;
            }
            // Crossing: c.0 + (t-u) sc = l.0 + (t-u) sl.
            let t = u + (c.0 - l.0) / (sl - sc);
            if t > x && t < v {
                match best {
                    Some((bt, bi)) if t > bt || (t == bt && sl <= slope(lines[bi])) => {}
                    _ => best = Some((t, i)),
                }
            }
        }
        guard += 1;
        match best {
            Some((t, i)) if guard <= lines.len() + 1 => {
                out.push(Segment {
                    x0: x,
                    x1: t,
                    y0: at(c, x),
                    y1: at(c, t),
                });
                x = t;
                cur = i;
            }
            _ => {
                out.push(Segment {
                    x0: x,
                    x1: v,
                    y0: at(c, x),
                    y1: c.1,
                });
                break;
            }
        }
    }
}

/// Area and first moment of a linear piece.
#[inline]
fn area_moment(s: &Segment) -> (f64, f64) {
    let w = s.x1 - s.x0;
    let area = 0.5 * (s.y0 + s.y1) * w;
    let moment = w / 6.0 * (s.y0 * (2.0 * s.x0 + s.x1) + s.y1 * (s.x0 + 2.0 * s.x1));
    (area, moment)
}

/// Exact centroid of the pieces, or `None` for zero area.
pub(crate) fn centroid(pieces: &[Segment]) -> Option<f64> {
    let (mut a, mut m) = (0.0, 0.0);
    for s in pieces {
        let (da, dm) = area_moment(s);
        a += da;
        m += dm;
    }
    (a > 0.0 && a.is_finite()).then(|| m / a)
}

/// Exact bisector (leftmost x with half the area on each side), or `None` for zero area.
pub(crate) fn bisector(pieces: &[Segment]) -> Option<f64> {
    let total: f64 = pieces.iter().map(|s| area_moment(s).0).sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let mut target = 0.5 * total;
    for s in pieces {
        let (a, _) = area_moment(s);
        if a >= target && a > 0.0 {
            let w = s.x1 - s.x0;
            let k = (s.y1 - s.y0) / w;
            // Solve y0 d + k d^2 / 2 = target (stable form).
            let disc = (s.y0 * s.y0 + 2.0 * k * target).max(0.0);
            let denom = s.y0 + disc.sqrt();
            let d = if denom > 0.0 {
                2.0 * target / denom
            } else {
                0.0
            };
            return Some(s.x0 + d.clamp(0.0, w));
        }
        target -= a;
    }
    pieces.last().map(|s| s.x1)
}

/// Exact mean of maximum: the middle of the first plateau (or point) where the maximum is
/// reached, as fuzzylite's MeanOfMaximum takes the first maximal plateau.
pub(crate) fn mean_of_maximum(pieces: &[Segment]) -> Option<f64> {
    let ymax = pieces.iter().fold(0.0_f64, |m, s| m.max(s.y0).max(s.y1));
    if ymax <= 0.0 || ymax.is_nan() {
        return None;
    }
    let tol = TOP_TOL * ymax;
    let top = |y: f64| y >= ymax - tol;
    let mut start: Option<f64> = None;
    let mut end = 0.0;
    for s in pieces {
        match start {
            None => {
                if top(s.y0) {
                    start = Some(s.x0);
                    end = s.x0;
                    if top(s.y1) {
                        end = s.x1;
                    } else {
                        break;
                    }
                } else if top(s.y1) {
                    start = Some(s.x1);
                    end = s.x1;
                }
            }
            Some(_) => {
                if top(s.y0) && top(s.y1) && s.x0 <= end {
                    end = s.x1;
                } else {
                    break;
                }
            }
        }
    }
    start.map(|s0| 0.5 * (s0 + end))
}

/// The smallest x where the pieces reach their maximum (same tolerance as
/// [`mean_of_maximum`]).
pub(crate) fn smallest_of_maximum(pieces: &[Segment]) -> Option<f64> {
    let ymax = pieces.iter().fold(0.0_f64, |m, s| m.max(s.y0).max(s.y1));
    if ymax <= 0.0 || ymax.is_nan() {
        return None;
    }
    let top = |y: f64| y >= ymax - TOP_TOL * ymax;
    pieces.iter().find_map(|s| {
        if top(s.y0) {
            Some(s.x0)
        } else if top(s.y1) {
            Some(s.x1)
        } else {
            None
        }
    })
}

/// The largest x where the pieces reach their maximum.
pub(crate) fn largest_of_maximum(pieces: &[Segment]) -> Option<f64> {
    let ymax = pieces.iter().fold(0.0_f64, |m, s| m.max(s.y0).max(s.y1));
    if ymax <= 0.0 || ymax.is_nan() {
        return None;
    }
    let top = |y: f64| y >= ymax - TOP_TOL * ymax;
    pieces.iter().rev().find_map(|s| {
        if top(s.y1) {
            Some(s.x1)
        } else if top(s.y0) {
            Some(s.x0)
        } else {
            None
        }
    })
}

/// Which fuzzylite integral defuzzifier to replicate when sampling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SampledKind {
    Centroid,
    Bisector,
    MeanOfMaximum,
    SmallestOfMaximum,
    LargestOfMaximum,
}

const MACHEPS: f64 = 1e-6;
fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS
}

/// fuzzylite 6's sampled defuzzifiers, reproduced step for step: midpoints of `resolution`
/// equal intervals, and its `macheps = 1e-6` comparisons.
pub(crate) fn sampled(
    kind: SampledKind,
    lo: f64,
    hi: f64,
    resolution: u32,
    f: impl Fn(f64) -> f64,
) -> Option<f64> {
    let n = resolution.max(1);
    let dx = (hi - lo) / f64::from(n);
    match kind {
        SampledKind::Centroid => {
            let (mut xc, mut area) = (0.0, 0.0);
            for i in 0..n {
                let x = lo + (f64::from(i) + 0.5) * dx;
                let y = f(x);
                xc += y * x;
                area += y;
            }
            (area > 0.0).then(|| xc / area)
        }
        SampledKind::Bisector => {
            let (mut left, mut right) = (0u32, 0u32);
            let (mut la, mut ra) = (0.0, 0.0);
            let (mut xl, mut xr) = (lo, hi);
            for _ in 0..n {
                if la <= ra || is_eq(la, ra) {
                    xl = lo + (f64::from(left) + 0.5) * dx;
                    la += f(xl);
                    left += 1;
                } else {
                    xr = hi - (f64::from(right) + 0.5) * dx;
                    ra += f(xr);
                    right += 1;
                }
            }
            (la + ra > 0.0).then(|| (la * xr + ra * xl) / (la + ra))
        }
        SampledKind::MeanOfMaximum => {
            let mut ymax = -1.0;
            let (mut xs, mut xl) = (lo, hi);
            let mut same = false;
            for i in 0..n {
                let x = lo + (f64::from(i) + 0.5) * dx;
                let y = f(x);
                if !is_eq(y, ymax) && y > ymax {
                    ymax = y;
                    xs = x;
                    xl = x;
                    same = true;
                } else if is_eq(y, ymax) && same {
                    xl = x;
                } else if !is_eq(y, ymax) && y < ymax {
                    same = false;
                }
            }
            (ymax > 0.0).then_some(0.5 * (xl + xs))
        }
        SampledKind::SmallestOfMaximum => {
            let mut ymax = -1.0;
            let mut xs = lo;
            for i in 0..n {
                let x = lo + (f64::from(i) + 0.5) * dx;
                let y = f(x);
                if y > ymax && !is_eq(y, ymax) {
                    ymax = y;
                    xs = x;
                }
            }
            (ymax > 0.0).then_some(xs)
        }
        SampledKind::LargestOfMaximum => {
            let mut ymax = -1.0;
            let mut xl = hi;
            for i in 0..n {
                let x = lo + (f64::from(i) + 0.5) * dx;
                let y = f(x);
                if y > ymax || is_eq(y, ymax) {
                    ymax = y;
                    xl = x;
                }
            }
            (ymax > 0.0).then_some(xl)
        }
    }
}

/// What fuzzylite 6's sampled defuzzifiers give for a set that is zero at every sample
/// (rules fired, but not within the range): NaN for Centroid and Bisector (`0 / 0`), the first
/// sample for SmallestOfMaximum, the last for LargestOfMaximum and the middle of the two for
/// MeanOfMaximum (every sample ties with the maximum 0).
pub(crate) fn sampled_of_zero(kind: SampledKind, lo: f64, hi: f64, resolution: u32) -> f64 {
    let n = resolution.max(1);
    let dx = (hi - lo) / f64::from(n);
    let first = lo + 0.5 * dx;
    let last = lo + (f64::from(n - 1) + 0.5) * dx;
    match kind {
        SampledKind::Centroid | SampledKind::Bisector => f64::NAN,
        SampledKind::SmallestOfMaximum => first,
        SampledKind::LargestOfMaximum => last,
        SampledKind::MeanOfMaximum => 0.5 * (first + last),
    }
}
