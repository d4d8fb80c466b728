//! Exact maximum-based defuzzifiers (smallest, mean and largest of maximum) of any output set:
//! every term kind, implication and aggregation, without sampling.
//!
//! The range is cut at the knots of the quadrature (`OutputSet::collect_all_knots`: every
//! fired term's vertices, centres and extrema, and all its crossings of the level where the
//! implication bends it). Between two knots every contribution is smooth, so the aggregated
//! set `f` is smooth but for the kinks of the aggregation (two contributions crossing under
//! Maximum, a saturating sum reaching 1). Each piece is scanned at `SCAN + 1` points for `f`
//! and its derivative `f'` (exact derivatives of the terms, carried through the implication
//! and the aggregation by the chain rule), and:
//!
//! * where `f'` changes from positive to negative between two scan points, the maximum of
//!   that bracket is the root of `f'` (bracketed root search; at a kink, where `f'` jumps, the
//!   same search converges to the kink), or the start of a plateau between them;
//! * where `f'` is zero at both scan points and `f` takes the same value, `f` is a plateau;
//!   where it turns flat (or jumps to a flat level) between them, the plateau's edge is found
//!   by bisection on `f >= level`;
//! * under a sum that saturates, where the saturation margin turns between two scan points,
//!   the set may leave or reach saturation unseen by them;
//! * every knot is a candidate, with the higher of its two sides' values at a jump.
//!
//! The maximum `M` is the largest candidate value, and a candidate is at the maximum when its
//! value is within `TOP_TOL * M` of it (docs/fuzzy-engine.md states the definition). The
//! smallest (largest) of maximum is the start (end) of the first (last) candidate at the
//! maximum, and the mean of maximum the middle of the first run: the first candidate at the
//! maximum and those after it that the set reaches without dropping below `(1 - TOP_TOL) M`
//! (the first plateau, as fuzzylite takes it, with a near-flat stretch counted whole).

use super::ops::{SNorm, TNorm};
use super::quadrature::{OutputSet, QuadBuf};
use super::terms::root;

/// Scan intervals per piece between knots.
const SCAN: usize = 16;

/// The most candidates one piece and its left knot add (one per scan interval, or two where a
/// saturating sum leaves or reaches saturation inside it, and the knot): what the buffers are
/// sized for, so that a search allocates nothing.
pub(crate) const CANDIDATES_PER_PIECE: usize = 2 * SCAN + 1;

/// Memberships within this fraction of the maximum are at the maximum (the piecewise-linear
/// path's `integrate::*_of_maximum` take the same). Far above rounding: a curved term's tail
/// tilts a clipped plateau by 1e-16 to 1e-13, which the norms' rounding turns into a
/// staircase, and the stretch is then one stretch at the maximum however the rounding falls.
/// Far below what a defuzzified value resolves.
pub(crate) const TOP_TOL: f64 = 1e-12;

/// fuzzylite's tolerance inside the drastic and nilpotent norms (`ops.rs`).
const MACHEPS: f64 = 1e-6;

fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS
}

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
    /// Term `t`'s implied membership at `x`, fired at `h`, and its derivative: what each
    /// contribution brings to the aggregation.
    pub(super) fn contribution_slope(&self, t: usize, h: f64, x: f64) -> (f64, f64) {
        let shape = &self.terms[t].shape;
        let m = shape.membership(x);
        (
            self.implication.compute(m, h),
            implication_slope(self.implication, m, shape.slope(x), h),
        )
    }

    /// The aggregated membership of `contribs` at `x` and its derivative.
    fn value_slope(&self, contribs: &[(usize, f64)], x: f64) -> (f64, f64) {
        let mut acc = (0.0, 0.0);
        for &(t, h) in contribs {
            let c = self.contribution_slope(t, h, x);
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

    /// Under a sum that saturates at 1 (bounded, normalized, nilpotent, drastic), how far the
    /// contributions at `x` are into saturation (the set is 1 where this is not negative) and
    /// its slope. The set is flat at 1 however the contributions under it vary, and flat at
    /// its largest contribution where a clipped one is on top, so a dip out of saturation or
    /// a hump into it between two scan points shows only here.
    fn saturation(&self, contribs: &[(usize, f64)], x: f64) -> Option<(f64, f64)> {
        if !matches!(
            self.aggregation,
            SNorm::BoundedSum | SNorm::NormalizedSum | SNorm::NilpotentMaximum | SNorm::DrasticSum
        ) {
            return None;
        }
        let mut sum = (0.0, 0.0);
        // The two largest contributions: the nilpotent maximum saturates where they add up
        // to 1, the drastic sum where the smaller one is not zero (to fuzzylite's 1e-6).
        let mut top = [(0.0, 0.0); 2];
        for &(t, h) in contribs {
            let c = self.contribution_slope(t, h, x);
            sum = (sum.0 + c.0, sum.1 + c.1);
            if c.0 > top[0].0 {
                top = [c, top[0]];
            } else if c.0 > top[1].0 {
                top[1] = c;
            }
        }
        Some(match self.aggregation {
            SNorm::NilpotentMaximum => (top[0].0 + top[1].0 - (1.0 - MACHEPS), top[0].1 + top[1].1),
            SNorm::DrasticSum => (top[1].0 - MACHEPS, top[1].1),
            _ => (sum.0 - 1.0, sum.1),
        })
    }

    /// Where the saturation margin turns between `a` and `b` so as to change sides unseen: a
    /// minimum below zero of a margin not negative at both (the set drops out of saturation
    /// between them), or a maximum not below zero of one negative at both (it reaches 1).
    fn margin_turn(&self, contribs: &[(usize, f64)], a: f64, b: f64) -> Option<f64> {
        let (ma, da) = self.saturation(contribs, a)?;
        let (mb, db) = self.saturation(contribs, b)?;
        let saturated = ma >= 0.0;
        if (mb >= 0.0) != saturated
            || !(if saturated {
                da < 0.0 && db > 0.0
            } else {
                da > 0.0 && db < 0.0
            })
        {
            return None;
        }
        let x = root(
            |x| {
                let d = self.saturation(contribs, x).map_or(0.0, |s| s.1);
                if saturated { d } else { -d }
            },
            a,
            b,
        );
        ((self.saturation(contribs, x)?.0 >= 0.0) != saturated).then_some(x)
    }

    /// The membership at `x` as the maximum takes it: at a jump the higher side's limit (the
    /// value one float beside it), so that whether a term's edge point belongs to its high or
    /// its low side changes no answer.
    fn upper_at(&self, contribs: &[(usize, f64)], x: f64) -> f64 {
        let mut y = self.value_at(contribs, x);
        if x > self.lo {
            y = y.max(self.value_at(contribs, x.next_down()));
        }
        if x < self.hi {
            y = y.max(self.value_at(contribs, x.next_up()));
        }
        y
    }

    /// Whether the set stays at or above `level` between `a` and `b` (inside one piece): at
    /// `SCAN + 1` points and at every minimum between two of them (of the set, or of a
    /// saturating sum's margin).
    fn stays_at_least(&self, contribs: &[(usize, f64)], a: f64, b: f64, level: f64) -> bool {
        let (a, b) = (a.next_up(), b.next_down());
        let mut prev: Option<(f64, f64)> = None;
        for i in 0..=SCAN {
            let x = if i == SCAN {
                b
            } else {
                a + (b - a) * (i as f64 / SCAN as f64)
            };
            if x > b {
                break;
            }
            let (y, d) = self.value_slope(contribs, x);
            if y < level {
                return false;
            }
            if let Some((xa, da)) = prev {
                if da < 0.0 && d > 0.0 {
                    let m = root(|x| self.value_slope(contribs, x).1, xa, x);
                    if self.value_at(contribs, m) < level {
                        return false;
                    }
                }
                if let Some(m) = self.margin_turn(contribs, xa, x)
                    && self.value_at(contribs, m) < level
                {
                    return false;
                }
            }
            prev = Some((x, d));
        }
        true
    }

    /// Appends the candidates inside the piece `(u, v)` between two knots to `out`.
    fn piece_candidates(
        &self,
        contribs: &[(usize, f64)],
        u: f64,
        v: f64,
        out: &mut Vec<(f64, f64, f64)>,
    ) {
        // The first and last scan points stay clear of the knots, by at least a float.
        let delta = 1e-10 * (v - u);
        let (x0, x1) = ((u + delta).max(u.next_up()), (v - delta).min(v.next_down()));
        if x1 <= x0 {
            return;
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
        for w in scan.windows(2) {
            let ((a, ya, da), (b, yb, db)) = (w[0], w[1]);
            let turn = self.margin_turn(contribs, a, b);
            let from = out.len();
            if da == 0.0 && db == 0.0 && ya == yb {
                if let Some(m) = turn.filter(|_| f(a) >= 1.0) {
                    out.push((a, rightmost_at_least(f, a, m, ya), ya));
                    out.push((leftmost_at_least(f, m, b, ya), b, ya));
                } else {
                    out.push((a, b, ya));
                }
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
                let y = f(x);
                // The root is where the slope stops being positive: a peak, or the start of a
                // plateau that lies between the two scan points.
                let end = rightmost_at_least(f, x, b, y);
                if end > x && flat_at(0.5 * (x + end)) {
                    out.push((x, end, y));
                } else {
                    out.push((x, x, y));
                }
            }
            // A sum that reaches saturation between two scan points below it: a plateau at 1.
            if let Some(m) = turn.filter(|&m| f(a) < 1.0 && f(m) >= 1.0) {
                let y = f(m);
                out.push((
                    leftmost_at_least(f, a, m, y),
                    rightmost_at_least(f, m, b, y),
                    y,
                ));
                out[from..].sort_by(|p, q| p.0.total_cmp(&q.0));
            }
        }
        // A plateau that reaches the first or last scan point reaches the knot, or an edge
        // between the two.
        if let Some(first) = out.get_mut(start)
            && first.0 == x0
        {
            first.0 = leftmost_at_least(f, u, x0, first.2);
        }
        if out.len() > start
            && let Some(last) = out.last_mut()
            && last.1 == x1
        {
            last.1 = rightmost_at_least(f, x1, v, last.2);
        }
    }

    /// Smallest, mean or largest of maximum of the aggregated set of `buf.contribs`; `None`
    /// when the set is zero everywhere.
    pub(crate) fn maximum(&self, buf: &mut QuadBuf, kind: MaxKind) -> Option<f64> {
        self.collect_all_knots(buf);
        let mut cands = std::mem::take(&mut buf.stretches);
        cands.clear();
        let contribs = &buf.contribs;
        let knots = &buf.knots;
        // Every knot is a candidate: where a near-flat stretch begins or ends at a knot, the
        // knot is the stretch's end whichever way rounding tilts the stretch.
        for k in 0..knots.len() {
            let u = knots[k];
            cands.push((u, u, self.upper_at(contribs, u)));
            if let Some(&v) = knots.get(k + 1) {
                self.piece_candidates(contribs, u, v, &mut cands);
            }
        }
        let ymax = cands.iter().fold(0.0_f64, |m, c| m.max(c.2));
        let floor = ymax - TOP_TOL * ymax;
        let is_top = |y: f64| y >= floor;
        let result = if ymax > 0.0 && ymax.is_finite() {
            match kind {
                MaxKind::Smallest => cands.iter().find(|c| is_top(c.2)).map(|c| c.0),
                MaxKind::Largest => cands.iter().rev().find(|c| is_top(c.2)).map(|c| c.1),
                MaxKind::Mean => cands.iter().position(|c| is_top(c.2)).map(|i| {
                    let (s, mut e) = (cands[i].0, cands[i].1);
                    // The first run: top candidates that touch the run (up to the bisections'
                    // last steps) or that the set reaches without dropping below the floor.
                    let gap = 1e-12 * (self.hi - self.lo);
                    for c in &cands[i + 1..] {
                        if c.0 <= e + gap {
                            if is_top(c.2) {
                                e = e.max(c.1);
                            }
                        } else if is_top(c.2) && self.stays_at_least(contribs, e, c.0, floor) {
                            e = e.max(c.1);
                        } else {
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
        result
    }
}
