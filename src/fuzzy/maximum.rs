//! Exact maximum-based defuzzifiers (smallest, mean and largest of maximum) of any output set:
//! every term kind, implication and aggregation, without sampling.
//!
//! The range is cut at the knots of the quadrature (`OutputSet::collect_knots`: every fired
//! term's vertices, centres and extrema, and its crossings of the level where the implication
//! bends it). Between two knots every contribution is smooth, so the aggregated set `f` is
//! smooth but for the kinks of the aggregation (two contributions crossing under Maximum, a
//! saturating sum reaching 1). Each piece is scanned at `SCAN + 1` points for `f` and its
//! derivative `f'` (exact derivatives of the terms, carried through the implication and the
//! aggregation by the chain rule), and:
//!
//! * where `f'` changes from positive to negative between two scan points, the maximum of
//!   that bracket is the root of `f'` (bracketed root search; at a kink, where `f'` jumps, the
//!   same search converges to the kink);
//! * where `f'` is zero at both scan points and `f` takes the same value, `f` is a plateau;
//!   where it turns flat (or jumps to a flat level) between them, the plateau's edge is found
//!   by bisection on `f >= level`;
//! * a knot is a candidate unless the set keeps rising beyond it on either side.
//!
//! The maximum is the largest candidate value; the smallest (largest) of maximum is the start
//! (end) of the first (last) candidate with that value, and the mean of maximum the middle of
//! the first run of touching candidates with it (the first plateau, as fuzzylite takes it).

use super::ops::{SNorm, TNorm};
use super::quadrature::{OutputSet, QuadBuf};
use super::terms::root;

/// Scan intervals per piece between knots.
const SCAN: usize = 16;

/// The most candidates one piece and its left knot add (one per scan interval, two limits
/// at its ends, the knot): what the buffers are sized for, so that a search allocates nothing.
pub(crate) const CANDIDATES_PER_PIECE: usize = SCAN + 3;

/// fuzzylite's tolerance inside the drastic and nilpotent norms (`ops.rs`).
const MACHEPS: f64 = 1e-6;

fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS
}

/// A scan point `(x, value, slope)`.
type ScanPoint = (f64, f64, f64);

/// Which maximum-based defuzzifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MaxKind {
    /// Smallest x where the maximum is reached.
    Smallest,
    /// Middle of the first plateau (or point) where the maximum is reached.
    Mean,
    /// Largest x where the maximum is reached.
    Largest,
}

/// The derivative of `implication(m, h)` in `m` (slope `dm`), `h` held.
fn implication_slope(imp: TNorm, m: f64, dm: f64, h: f64) -> f64 {
    match imp {
        TNorm::Minimum => {
            if m < h {
                dm
            } else {
                0.0
            }
        }
        TNorm::AlgebraicProduct => dm * h,
        TNorm::BoundedDifference => {
            if m + h - 1.0 > 0.0 {
                dm
            } else {
                0.0
            }
        }
        TNorm::DrasticProduct => {
            if is_eq(m.max(h), 1.0) && m < h {
                dm
            } else {
                0.0
            }
        }
        TNorm::EinsteinProduct => {
            let d = 2.0 - (m + h - m * h);
            (h * d + m * h * (1.0 - h)) / (d * d) * dm
        }
        TNorm::HamacherProduct => {
            let d = m + h - m * h;
            if d == 0.0 { 0.0 } else { h * h / (d * d) * dm }
        }
        TNorm::NilpotentMinimum => {
            let s = m + h;
            if s > 1.0 && !is_eq(s, 1.0) && m < h {
                dm
            } else {
                0.0
            }
        }
    }
}

/// The derivative of `aggregation(a, b)` where `a` and `b` have slopes `da` and `db`.
fn aggregation_slope(agg: SNorm, (a, da): (f64, f64), (b, db): (f64, f64)) -> f64 {
    let max_slope = || {
        if a > b {
            da
        } else if b > a {
            db
        } else {
            da.max(db)
        }
    };
    match agg {
        SNorm::Maximum => max_slope(),
        SNorm::AlgebraicSum => da * (1.0 - b) + db * (1.0 - a),
        SNorm::BoundedSum => {
            if a + b < 1.0 {
                da + db
            } else {
                0.0
            }
        }
        SNorm::DrasticSum => {
            if is_eq(a.min(b), 0.0) {
                max_slope()
            } else {
                0.0
            }
        }
        SNorm::EinsteinSum => {
            let (n, d) = (a + b, 1.0 + a * b);
            ((da + db) * d - n * (da * b + a * db)) / (d * d)
        }
        SNorm::HamacherSum => {
            let p = a * b;
            if p == 1.0 {
                0.0
            } else {
                let dp = da * b + a * db;
                let (n, d) = (a + b - 2.0 * p, 1.0 - p);
                ((da + db - 2.0 * dp) * d + n * dp) / (d * d)
            }
        }
        SNorm::NilpotentMaximum => {
            let s = a + b;
            if s < 1.0 && !is_eq(s, 1.0) {
                max_slope()
            } else {
                0.0
            }
        }
        SNorm::NormalizedSum => {
            if a + b < 1.0 {
                da + db
            } else {
                0.0
            }
        }
        SNorm::UnboundedSum => da + db,
    }
}

/// The leftmost `x` in `[a, b]` with `f(x) >= level`, given `f(b) >= level` (bisection).
fn leftmost_at_least(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, level: f64) -> f64 {
    if f(a) >= level {
        return a;
    }
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            break;
        }
        if f(m) >= level {
            b = m;
        } else {
            a = m;
        }
    }
    b
}

/// The rightmost `x` in `[a, b]` with `f(x) >= level`, given `f(a) >= level`.
fn rightmost_at_least(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, level: f64) -> f64 {
    if f(b) >= level {
        return b;
    }
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            break;
        }
        if f(m) >= level {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

impl OutputSet<'_> {
    /// The aggregated membership of `contribs` at `x` and its derivative.
    fn value_slope(&self, contribs: &[(usize, f64)], x: f64) -> (f64, f64) {
        let mut acc = (0.0, 0.0);
        for &(t, h) in contribs {
            let shape = &self.terms[t].shape;
            let m = shape.membership(x);
            let c = (
                self.implication.compute(m, h),
                implication_slope(self.implication, m, shape.slope(x), h),
            );
            acc = (
                self.aggregation.compute(acc.0, c.0),
                aggregation_slope(self.aggregation, acc, c),
            );
        }
        acc
    }

    /// The aggregated membership of `contribs` at `x`.
    fn value_at(&self, contribs: &[(usize, f64)], x: f64) -> f64 {
        let mut mu = 0.0;
        for &(t, h) in contribs {
            mu = self.aggregation.compute(
                mu,
                self.implication
                    .compute(self.terms[t].shape.membership(x), h),
            );
        }
        mu
    }

    /// The candidates of the piece `(u, v)` between two knots, appended to `out`; returns the
    /// first and last scan points `(value, slope)` (`None` for a piece too narrow to scan).
    fn piece_candidates(
        &self,
        contribs: &[(usize, f64)],
        u: f64,
        v: f64,
        out: &mut Vec<(f64, f64, f64)>,
    ) -> Option<(ScanPoint, ScanPoint)> {
        let delta = 1e-10 * (v - u);
        let (x0, x1) = (u + delta, v - delta);
        if !(x0 > u && x1 < v && x1 > x0) {
            return None;
        }
        let f = |x: f64| self.value_at(contribs, x);
        // A slope that cannot change the value by a rounding step over the whole piece is
        // flat: the set is numerically constant there.
        let slope = |x: f64| {
            let (y, d) = self.value_slope(contribs, x);
            let flat = d.abs() * (v - u) <= 2.0 * f64::EPSILON * y.abs();
            (y, if flat { 0.0 } else { d })
        };
        let flat_at = |x: f64| slope(x).1 == 0.0;
        let mut scan = [(0.0, 0.0, 0.0); SCAN + 1];
        for (i, s) in scan.iter_mut().enumerate() {
            let x = if i == 0 {
                x0
            } else if i == SCAN {
                x1
            } else {
                u + (v - u) * (i as f64 / SCAN as f64)
            };
            let (y, d) = slope(x);
            *s = (x, y, d);
        }
        let start = out.len();
        // Where the set jumps down at a knot and falls (or stays) from it, its supremum is
        // the limit at the knot, not reached: the knot stands for it.
        let (first, last) = (scan[0], scan[SCAN]);
        if first.2 < 0.0 && first.1 > self.value_at(contribs, u) {
            out.push((u, u, first.1));
        }
        for w in scan.windows(2) {
            let ((a, ya, da), (b, yb, db)) = (w[0], w[1]);
            if da == 0.0 && db == 0.0 && ya == yb {
                out.push((a, b, ya));
            } else if db == 0.0 && yb > ya {
                // A plateau begins (unless the set is only rising too slowly to show).
                // (Judged inside the plateau: at its edge the rising side's slope shows.)
                let x = leftmost_at_least(f, a, b, yb);
                if flat_at(0.5 * (x + b)) {
                    out.push((x, b, yb));
                }
            } else if da == 0.0 && ya > yb {
                let x = rightmost_at_least(f, a, b, ya);
                if flat_at(0.5 * (a + x)) {
                    out.push((a, x, ya));
                }
            } else if da > 0.0 && db <= 0.0 {
                let g = |x: f64| {
                    let d = self.value_slope(contribs, x).1;
                    if d == 0.0 { -f64::MIN_POSITIVE } else { d }
                };
                let x = root(g, a, b);
                out.push((x, x, f(x)));
            }
        }
        // A plateau that reaches the first or last scan point reaches the knot, or an edge
        // between the two.
        if let Some(first) = out.get_mut(start)
            && first.0 == x0
        {
            first.0 = leftmost_at_least(f, u, x0, first.2);
        }
        let n = out.len();
        if n > start
            && let Some(last) = out.last_mut()
            && last.1 == x1
        {
            last.1 = rightmost_at_least(f, x1, v, last.2);
        }
        if last.2 > 0.0 && last.1 > self.value_at(contribs, v) {
            out.push((v, v, last.1));
        }
        Some((first, last))
    }

    /// Smallest, mean or largest of maximum of the aggregated set of `buf.contribs`; `None`
    /// when the set is zero everywhere.
    pub(crate) fn maximum(&self, buf: &mut QuadBuf, kind: MaxKind) -> Option<f64> {
        self.collect_knots(buf);
        let mut cands = std::mem::take(&mut buf.stretches);
        cands.clear();
        let mut piece = std::mem::take(&mut buf.piece_stretches);
        let contribs = &buf.contribs;
        let knots = &buf.knots;
        // The last scan point of the piece left of the current knot.
        let mut left: Option<ScanPoint> = None;
        for k in 0..knots.len() {
            let u = knots[k];
            piece.clear();
            let ends = knots
                .get(k + 1)
                .and_then(|&v| self.piece_candidates(contribs, u, v, &mut piece));
            let yu = self.value_at(contribs, u);
            // A knot is no maximum where the set goes on rising (without a jump) beyond it.
            let rising_left = left.is_some_and(|(_, y, d)| d < 0.0 && y >= yu - 1e-9);
            let rising_right = ends.is_some_and(|((_, y, d), _)| d > 0.0 && y >= yu - 1e-9);
            if !rising_left && !rising_right {
                cands.push((u, u, yu));
            }
            cands.extend_from_slice(&piece);
            left = ends.map(|e| e.1);
        }
        let ymax = cands.iter().fold(0.0_f64, |m, c| m.max(c.2));
        // Values within a few rounding steps of the maximum are the maximum: the norms'
        // rounding makes a flat stretch of the set noisy at that level.
        let floor = ymax * (1.0 - 4.0 * f64::EPSILON);
        let is_top = |y: f64| y >= floor;
        let result = if ymax > 0.0 && ymax.is_finite() {
            let mut tops = cands.iter().filter(|c| is_top(c.2));
            match kind {
                MaxKind::Smallest => tops.next().map(|c| c.0),
                MaxKind::Largest => tops.next_back().map(|c| c.1),
                MaxKind::Mean => tops.next().map(|first| {
                    let (s, mut e) = (first.0, first.1);
                    // Touching top candidates (up to the bisections' last steps) continue the
                    // first plateau.
                    let gap = 1e-12 * (self.hi - self.lo);
                    for c in cands.iter().skip_while(|c| c.0 < s || !is_top(c.2)).skip(1) {
                        if is_top(c.2) && c.0 <= e + gap {
                            e = e.max(c.1);
                        } else if c.0 > e + gap {
                            break;
                        }
                    }
                    0.5 * (s + e)
                }),
            }
        } else {
            None
        };
        buf.stretches = cands;
        buf.piece_stretches = piece;
        result
    }
}
