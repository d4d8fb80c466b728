//! Centroid and bisector of output sets that are not piecewise linear (curved terms, or any
//! aggregation and implication other than max / min-or-product), without uniform sampling.
//!
//! The output range is cut at every fired term's knots (vertices, centres, means: see
//! `Shape::knots`) and at the points where a term crosses the level at which the
//! implication bends it (the clip level `h` under Minimum, `1 - h` under the bounded and
//! nilpotent norms). On each resulting interval every contribution `I(mu_j(x), h_j)` is
//! smooth and monotone, so its bounds are its end values, and under Maximum aggregation the
//! contributions that stay below another one are dropped. What is left is integrated:
//!
//! * in closed form when one scaled or clipped Gaussian (or a constant) remains;
//! * otherwise by 15-point Gauss–Kronrod; under Maximum, where the top contribution changes
//!   between two nodes, the interval is split at the exact crossing (a root search) so that
//!   each part is smooth. Where one contribution is on top at both ends and at every node,
//!   a finer bracketing of each other contribution's slope difference looks for a peak above
//!   it between the nodes (two rising curves that touch twice), and splits there.
//!
//! Every Gauss–Kronrod piece carries QUADPACK's error estimate; pieces whose estimate exceeds
//! their share of `REL_TOL * area` (share proportional to width) are bisected until it does.
//! Summed, the area and the first moment about the range's middle are then within
//! `REL_TOL * area` and `REL_TOL * area * range / 2`, which bounds the centroid's error by
//! `REL_TOL * range`; the bisector is found by safeguarded Newton on the same pieces.

mod closed_form;

use super::fixed_rule::FixedRule;
use super::ops::{SNorm, TNorm};
use super::terms::{Shape, Term, root};
use closed_form::{GaussForm, cosine_piece, gauss_crossing, gauss_piece};

/// Relative accuracy asked of the area and moment; the centroid is then within this much of
/// the output range (see the module comment).
pub(crate) const REL_TOL: f64 = 1e-11;

/// Outputs with at most this many terms share membership evaluations between the rules
/// that conclude the same term (`OutputSet::value`).
const MEMO_TERMS: usize = 16;

/// Deepest bisection of one piece (widths down to `range * 2^-50`).
const MAX_DEPTH: u8 = 50;

/// Most pieces per evaluation: a safety net for pathological sets (jumps of drastic norms).
const MAX_LEAVES: usize = 20_000;

/// Gauss–Kronrod 15 abscissae (descending; the last is the centre) and weights, and the
/// weights of the embedded 7-point Gauss rule on abscissae 1, 3, 5 and 7.
pub(crate) const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// The offset from the centre, in half-widths, of node `k` of 15 in ascending order: the
/// abscissae mirrored to the left, the centre, then the abscissae on the right.
pub(crate) fn kronrod_offset(k: usize) -> f64 {
    if k < 7 {
        -XGK[k]
    } else if k == 7 {
        0.0
    } else {
        XGK[14 - k]
    }
}

pub(crate) const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
pub(crate) const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// A change of regime between two scan points `(a, b)`: from regime `i` to `k`.
type Change = (f64, f64, usize, usize);

/// One integrated piece of the output range.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Leaf {
    u: f64,
    v: f64,
    area: f64,
    /// First moment about the range's middle.
    moment: f64,
    err_area: f64,
    err_moment: f64,
    depth: u8,
}

/// Reused buffers; sized once, cleared per call.
#[derive(Debug, Clone, Default)]
pub(crate) struct QuadBuf {
    /// `(term index, degree)` of each contribution, in aggregation order; set by the caller.
    pub contribs: Vec<(usize, f64)>,
    /// The knots of the last [`OutputSet::collect_knots`].
    pub(crate) knots: Vec<f64>,
    /// Candidate stretches `(start, end, value)` of the maximum search (`maximum.rs`).
    pub(crate) stretches: Vec<(f64, f64, f64)>,
    term_knots: Vec<f64>,
    live: Vec<usize>,
    bounds: Vec<f64>,
    all: Vec<usize>,
    leaves: Vec<Leaf>,
}

impl QuadBuf {
    /// Buffers that hold `contribs` contributions, `knots` knots and the usual number of
    /// pieces without growing (only pathological sets that need thousands of pieces grow them),
    /// and, for `maximum_based` outputs, the candidates of the maximum search.
    pub(crate) fn with_capacity(contribs: usize, knots: usize, maximum_based: bool) -> QuadBuf {
        let per_piece = if maximum_based {
            super::maximum::CANDIDATES_PER_PIECE
        } else {
            0
        };
        QuadBuf {
            contribs: Vec::with_capacity(contribs),
            knots: Vec::with_capacity(knots),
            stretches: Vec::with_capacity(per_piece * knots),
            term_knots: Vec::with_capacity(knots),
            live: Vec::with_capacity(contribs),
            bounds: Vec::with_capacity(contribs),
            all: Vec::with_capacity(contribs),
            leaves: Vec::with_capacity(2048.max(8 * knots)),
        }
    }
}

/// The aggregated output set being integrated.
#[derive(Clone, Copy)]
pub(crate) struct OutputSet<'a> {
    /// The output's terms.
    pub terms: &'a [Term],
    /// Implication (activation of each consequent).
    pub implication: TNorm,
    /// Aggregation of the contributions.
    pub aggregation: SNorm,
    /// Output range.
    pub lo: f64,
    /// Output range.
    pub hi: f64,
}

impl OutputSet<'_> {
    #[inline]
    fn contribution(&self, (t, h): (usize, f64), x: f64) -> f64 {
        self.implication
            .compute(self.terms[t].shape.membership(x), h)
    }

    /// Whether the aggregation saturates at 1 once the plain sum of the contributions
    /// reaches 1 (a kink or jump that is no term's knot): the saturating sums.
    fn saturates(&self) -> bool {
        matches!(
            self.aggregation,
            SNorm::BoundedSum | SNorm::NormalizedSum | SNorm::NilpotentMaximum
        )
    }

    /// The aggregated membership at `x` over the contributions `live` (indices into
    /// `contribs`), and its regime: under Maximum which contribution is largest, under a
    /// saturating sum whether the plain sum has reached 1 (a change of regime between two
    /// points means a kink between them).
    #[inline]
    fn value(&self, contribs: &[(usize, f64)], live: &[usize], x: f64) -> (f64, usize) {
        let mut mu: f64 = 0.0;
        let mut best = usize::MAX;
        let mut top = f64::NEG_INFINITY;
        let mut sum = 0.0;
        // Several rules concluding the same term (per-rule aggregation) share one membership
        // evaluation per point: the same numbers, computed once.
        let mut memo = [f64::NAN; MEMO_TERMS];
        let memoize = self.aggregation != SNorm::Maximum && self.terms.len() <= MEMO_TERMS;
        for &j in live {
            let (t, h) = contribs[j];
            let c = if memoize {
                let m = if memo[t].is_nan() {
                    memo[t] = self.terms[t].shape.membership(x);
                    memo[t]
                } else {
                    memo[t]
                };
                self.implication.compute(m, h)
            } else {
                self.contribution(contribs[j], x)
            };
            if self.aggregation == SNorm::Maximum {
                if c > top {
                    top = c;
                    best = j;
                }
                mu = mu.max(c);
            } else {
                sum += c;
                mu = self.aggregation.compute(mu, c);
            }
        }
        if self.saturates() {
            best = usize::from(sum >= 1.0);
        }
        (mu, best)
    }

    /// The point in `[a, b]` where the regime found at `a` (`i`) gives way to the one at
    /// `b` (`k`): a crossing of two contributions, or the plain sum reaching 1.
    fn regime_change(
        &self,
        contribs: &[(usize, f64)],
        live: &[usize],
        (a, b): (f64, f64),
        (i, k): (usize, usize),
    ) -> f64 {
        if self.aggregation == SNorm::Maximum {
            let (ci, ck) = (contribs[i], contribs[k]);
            let mid = 0.5 * (a + b);
            if let (Some(fi), Some(fk)) = (self.gauss_form(ci, mid), self.gauss_form(ck, mid))
                && let Some(x) = gauss_crossing(fi, fk, a, b)
            {
                return x;
            }
            root(
                |x| self.contribution(ci, x) - self.contribution(ck, x),
                a,
                b,
            )
        } else {
            let sum = |x: f64| {
                live.iter()
                    .map(|&j| self.contribution(contribs[j], x))
                    .sum::<f64>()
            };
            root(|x| sum(x) - 1.0, a, b)
        }
    }

    fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Gauss–Kronrod 15 on `[u, v]`; under Maximum also the first pair of neighbouring nodes
    /// between which the top contribution changes, with the two contributions.
    fn gk15(
        &self,
        contribs: &[(usize, f64)],
        live: &[usize],
        u: f64,
        v: f64,
        depth: u8,
    ) -> (Leaf, Option<Change>, Option<usize>) {
        let c = 0.5 * (u + v);
        let h = 0.5 * (v - u);
        let xm = self.mid();
        let track = (self.aggregation == SNorm::Maximum && live.len() > 1) || self.saturates();
        // Between knots every contribution is analytic; so is their aggregation when it has
        // no kink of its own (one contribution, or a smooth S-norm).
        let smooth = live.len() == 1
            || matches!(
                self.aggregation,
                SNorm::AlgebraicSum | SNorm::EinsteinSum | SNorm::HamacherSum | SNorm::UnboundedSum
            );
        let mut fx = [0.0; 15];
        let mut xs = [0.0; 15];
        let mut change = None;
        // The scan for a change of the top contribution starts and ends just inside the
        // interval, so that a crossing between an end and the outermost node is found too.
        let eps = 1e-12 * (v - u);
        let mut prev: Option<usize> = None;
        let mut prev_x = u + eps;
        if track {
            prev = Some(self.value(contribs, live, prev_x).1);
        }
        for k in 0..15 {
            let x = c + h * kronrod_offset(k);
            let (y, arg) = self.value(contribs, live, x);
            xs[k] = x;
            fx[k] = y;
            if track {
                if let Some(p) = prev
                    && p != arg
                    && change.is_none()
                {
                    change = Some((prev_x, x, p, arg));
                }
                prev = Some(arg);
                prev_x = x;
            }
        }
        if track && change.is_none() {
            let x = v - eps;
            let arg = self.value(contribs, live, x).1;
            if let Some(p) = prev
                && p != arg
            {
                change = Some((prev_x, x, p, arg));
            }
        }
        let single_top = if track && change.is_none() && self.aggregation == SNorm::Maximum {
            prev
        } else {
            None
        };
        let weight_k = |k: usize| if k < 8 { WGK[k] } else { WGK[14 - k] };
        let weight_g = |k: usize| {
            let j = if k < 8 { k } else { 14 - k };
            if j % 2 == 1 { WG[j / 2] } else { 0.0 }
        };
        let mut stats = [[0.0; 4]; 2];
        for (which, s) in stats.iter_mut().enumerate() {
            let g = |k: usize| {
                if which == 0 {
                    fx[k]
                } else {
                    (xs[k] - xm) * fx[k]
                }
            };
            let (mut rk, mut rg, mut rabs) = (0.0, 0.0, 0.0);
            for k in 0..15 {
                let y = g(k);
                rk += weight_k(k) * y;
                rg += weight_g(k) * y;
                rabs += weight_k(k) * y.abs();
            }
            let diff = ((rk - rg) * h).abs();
            // |K15 - G7| where a kink may hide between the nodes; QUADPACK's
            // `resasc min(1, (200 |K15 - G7| / resasc)^1.5)` where the integrand is known to
            // be analytic on the piece (that scaling assumes it, and would hide a missed kink).
            let err = if smooth {
                let mean = 0.5 * rk;
                let resasc = (0..15)
                    .map(|k| weight_k(k) * (g(k) - mean).abs())
                    .sum::<f64>()
                    * h;
                if resasc > 0.0 && diff > 0.0 {
                    let r = 200.0 * diff / resasc;
                    resasc * (r * r.sqrt()).min(1.0)
                } else {
                    diff
                }
            } else {
                diff
            };
            let err = err.max(50.0 * f64::EPSILON * rabs * h);
            *s = [rk * h, err, 0.0, 0.0];
        }
        (
            Leaf {
                u,
                v,
                area: stats[0][0],
                moment: stats[1][0],
                err_area: stats[0][1],
                err_moment: stats[1][1],
                depth,
            },
            change,
            single_top,
        )
    }

    /// Integrates `[u, v]` (a piece between knots, or a part of one) into `leaves`.
    fn piece(&self, buf: &mut QuadBuf, u0: f64, v0: f64, depth0: u8) {
        let mut stack = [(0.0, 0.0, 0u8); 12];
        let mut top = 1;
        stack[0] = (u0, v0, depth0);
        while top > 0 {
            top -= 1;
            let (u, v, depth) = stack[top];
            if v.partial_cmp(&u) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            self.prune(buf, u, v);
            if buf.live.is_empty() {
                continue;
            }
            if buf.live.len() == 1
                && let Some(leaf) = self.closed_form(buf.contribs[buf.live[0]], u, v, depth)
            {
                buf.leaves.push(leaf);
                continue;
            }
            // Two monotone contributions under Maximum whose order flips between the ends
            // cross inside: split there first (each side then has one on top, often in
            // closed form), instead of integrating the whole piece to find the crossing.
            if self.aggregation == SNorm::Maximum
                && buf.live.len() >= 2
                && top + 2 <= stack.len()
                && let Some(r) = self.flip_crossing(buf, u, v)
            {
                stack[top] = (u, r, depth);
                stack[top + 1] = (r, v, depth);
                top += 2;
                continue;
            }
            // All Gaussians under Maximum: crossings in closed form, no quadrature at all.
            match self.gauss_top(buf, u, v) {
                Some(Ok(i)) => {
                    if let Some(cf) = self.closed_form(buf.contribs[i], u, v, depth) {
                        buf.leaves.push(cf);
                        continue;
                    }
                }
                Some(Err(r)) if top + 2 <= stack.len() => {
                    stack[top] = (u, r, depth);
                    stack[top + 1] = (r, v, depth);
                    top += 2;
                    continue;
                }
                _ => {}
            }
            let (leaf, change, single_top) = self.gk15(&buf.contribs, &buf.live, u, v, depth);
            // The same contribution on top at every node and both ends can still hide a
            // narrow stretch where another one rises above it between two nodes (two
            // increasing curves that touch twice); neither the closed form nor the nodes see
            // it. Split at its peak: each side then has a flip, found above.
            if let Some(i) = single_top
                && buf.live.len() >= 2
                && top + 2 <= stack.len()
                && let Some(r) = self.hidden_peak(buf, i, u, v)
            {
                stack[top] = (u, r, depth);
                stack[top + 1] = (r, v, depth);
                top += 2;
                continue;
            }
            // The same contribution on top at every node and both ends: the set is that
            // contribution here unless another one peeks above between nodes, which would
            // make the closed form and the quadrature disagree.
            if let Some(i) = single_top
                && let Some(cf) = self.closed_form(buf.contribs[i], u, v, depth)
                && (cf.area - leaf.area).abs() <= 1e-12 * cf.area.abs()
                && (cf.moment - leaf.moment).abs() <= 1e-12 * cf.area.abs() * (self.hi - self.lo)
            {
                buf.leaves.push(cf);
                continue;
            }
            if let Some((a, b, i, k)) = change
                && top + 2 <= stack.len()
            {
                let r = self.regime_change(&buf.contribs, &buf.live, (a, b), (i, k));
                if r > u && r < v {
                    stack[top] = (u, r, depth);
                    stack[top + 1] = (r, v, depth);
                    top += 2;
                    continue;
                }
            }
            buf.leaves.push(leaf);
        }
    }

    /// Keeps in `buf.live` the contributions that can matter on `(u, v)`: not zero there and,
    /// under Maximum, not below another one. Bounds come from the values just inside the
    /// ends (contributions are monotone between knots).
    fn prune(&self, buf: &mut QuadBuf, u: f64, v: f64) {
        buf.live.clear();
        buf.bounds.clear();
        let eps = 1e-12 * (v - u);
        let (xl, xr) = (u + eps, v - eps);
        let max_agg = self.aggregation == SNorm::Maximum;
        let mut best_lb = f64::NEG_INFINITY;
        let mut best = usize::MAX;
        // First pass: bounds; keep the ones that are not zero.
        for (j, &cj) in buf.contribs.iter().enumerate() {
            if !self.terms[cj.0].shape.monotone_between_knots() {
                buf.live.push(j);
                buf.bounds.push(f64::INFINITY);
                continue;
            }
            let (a, b) = (self.contribution(cj, xl), self.contribution(cj, xr));
            if a.max(b) <= 0.0 {
                continue;
            }
            if max_agg && a.min(b) > best_lb {
                best_lb = a.min(b);
                best = j;
            }
            buf.live.push(j);
            buf.bounds.push(a.max(b));
        }
        if !max_agg || buf.live.len() < 2 {
            return;
        }
        // Second pass: under Maximum, drop what stays below the best lower bound.
        let mut kept = 0;
        for k in 0..buf.live.len() {
            let j = buf.live[k];
            if j == best || buf.bounds[k] > best_lb {
                buf.live[kept] = j;
                kept += 1;
            }
        }
        buf.live.truncate(kept);
    }

    /// Under Maximum, with live contribution `i` on top at both ends of `(u, v)` and at the
    /// quadrature's nodes: a point inside where another live contribution is above it, if
    /// there is one. Each difference `c_j - c_i` is smooth here; its interior maxima are the
    /// roots of its slope where the slope turns from rising to falling, bracketed on a grid
    /// finer than the nodes' spacing.
    fn hidden_peak(&self, buf: &QuadBuf, i: usize, u: f64, v: f64) -> Option<f64> {
        const GRID: usize = 24;
        let (ti, hi) = buf.contribs[i];
        if !self.terms[ti].shape.monotone_between_knots() {
            return None;
        }
        let eps = 1e-12 * (v - u);
        let (xl, xr) = (u + eps, v - eps);
        let step = (xr - xl) / GRID as f64;
        for &j in &buf.live {
            if j == i {
                continue;
            }
            let (tj, hj) = buf.contribs[j];
            if !self.terms[tj].shape.monotone_between_knots() {
                continue;
            }
            let slope = |x: f64| {
                self.contribution_slope(tj, hj, x).1 - self.contribution_slope(ti, hi, x).1
            };
            let mut a = xl;
            let mut sa = slope(a);
            for k in 1..=GRID {
                let b = if k == GRID { xr } else { xl + k as f64 * step };
                let sb = slope(b);
                if sa > 0.0 && sb <= 0.0 {
                    let x = root(slope, a, b);
                    let above = self.contribution(buf.contribs[j], x)
                        - self.contribution(buf.contribs[i], x);
                    if above > 1e-12 && x > u && x < v {
                        return Some(x);
                    }
                }
                (a, sa) = (b, sb);
            }
        }
        None
    }

    /// Where the live contribution on top at the start of `(u, v)` and the one on top at its
    /// end cross inside, when they differ and both are monotone there (closed form for two
    /// Gaussians, else a root search). Any split is correct; this one falls on a kink when
    /// only those two take turns on top.
    fn flip_crossing(&self, buf: &QuadBuf, u: f64, v: f64) -> Option<f64> {
        let eps = 1e-12 * (v - u);
        let (xl, xr) = (u + eps, v - eps);
        let top_at = |x: f64| {
            let mut best = (f64::NEG_INFINITY, usize::MAX);
            for &j in &buf.live {
                let c = self.contribution(buf.contribs[j], x);
                if c > best.0 {
                    best = (c, j);
                }
            }
            best.1
        };
        let (i, k) = (top_at(xl), top_at(xr));
        if i == k || i == usize::MAX || k == usize::MAX {
            return None;
        }
        let (p, q) = (buf.contribs[i], buf.contribs[k]);
        if !(self.terms[p.0].shape.monotone_between_knots()
            && self.terms[q.0].shape.monotone_between_knots())
        {
            return None;
        }
        let dl = self.contribution(p, xl) - self.contribution(q, xl);
        let dr = self.contribution(p, xr) - self.contribution(q, xr);
        if !((dl > 0.0 && dr < 0.0) || (dl < 0.0 && dr > 0.0)) {
            return None;
        }
        let mid = 0.5 * (u + v);
        if let (Some(fp), Some(fq)) = (self.gauss_form(p, mid), self.gauss_form(q, mid))
            && let Some(x) = gauss_crossing(fp, fq, u, v)
        {
            return Some(x);
        }
        let r = root(
            |x| self.contribution(p, x) - self.contribution(q, x),
            xl,
            xr,
        );
        (r > u && r < v).then_some(r)
    }

    /// Under Maximum, when every live contribution is a clipped or scaled Gaussian: the one
    /// on top of the whole of `(u, v)` (`Ok`), or the first point inside where two of them
    /// cross (`Err`); `None` otherwise.
    fn gauss_top(&self, buf: &QuadBuf, u: f64, v: f64) -> Option<Result<usize, f64>> {
        if self.aggregation != SNorm::Maximum || buf.live.len() > 8 {
            return None;
        }
        let mid = 0.5 * (u + v);
        let mut forms = [GaussForm::Level(0.0); 8];
        let mut best = (f64::NEG_INFINITY, usize::MAX);
        for (k, &j) in buf.live.iter().enumerate() {
            forms[k] = self.gauss_form(buf.contribs[j], mid)?;
            let y = self.contribution(buf.contribs[j], mid);
            if y > best.0 {
                best = (y, j);
            }
        }
        let n = buf.live.len();
        let mut first = f64::INFINITY;
        for p in 0..n {
            for q in p + 1..n {
                if let Some(x) = gauss_crossing(forms[p], forms[q], u, v) {
                    first = first.min(x);
                }
            }
        }
        Some(if first < v { Err(first) } else { Ok(best.1) })
    }

    /// What a Gaussian contribution is on an interval without clip crossings, judged at `x`:
    /// the clip level, or `s * exp(-(x - m)^2 / (2 sigma^2))`.
    fn gauss_form(&self, (t, h): (usize, f64), x: f64) -> Option<GaussForm> {
        let Shape::Gaussian { mean, sigma } = self.terms[t].shape else {
            return None;
        };
        match self.implication {
            TNorm::Minimum if self.terms[t].shape.membership(x) >= h => Some(GaussForm::Level(h)),
            TNorm::Minimum => Some(GaussForm::Scaled(1.0, mean, sigma)),
            TNorm::AlgebraicProduct => Some(GaussForm::Scaled(h, mean, sigma)),
            _ => None,
        }
    }

    /// Closed-form area and moment of one contribution on `[u, v]` where one exists:
    /// a clipped term (a constant: between knots a term that is monotone there is above its
    /// clip level everywhere or nowhere), a clipped or scaled piecewise-linear term (linear
    /// between knots), a scaled Cosine or a scaled Gaussian.
    fn closed_form(&self, (t, h): (usize, f64), u: f64, v: f64, depth: u8) -> Option<Leaf> {
        let leaf = |(area, moment): (f64, f64)| Leaf {
            u,
            v,
            area,
            moment,
            err_area: 0.0,
            err_moment: 0.0,
            depth,
        };
        let shape = &self.terms[t].shape;
        let xm = self.mid();
        let w = v - u;
        let clipped = self.implication == TNorm::Minimum
            && shape.monotone_between_knots()
            && shape.membership(0.5 * (u + v)) >= h;
        if clipped {
            let area = h * w;
            return Some(leaf((area, area * (0.5 * (u + v) - xm))));
        }
        let scale = match self.implication {
            TNorm::Minimum => 1.0,
            TNorm::AlgebraicProduct => h,
            _ => return None,
        };
        let linear = matches!(
            shape,
            Shape::Triangle { .. }
                | Shape::Trapezoid { .. }
                | Shape::Rectangle { .. }
                | Shape::Ramp { .. }
                | Shape::Binary { .. }
                | Shape::Discrete { .. }
        );
        if linear {
            // The line through two inner points (a jump at a knot is no part of the piece).
            let (p, q) = (u + 0.25 * w, v - 0.25 * w);
            let (yp, yq) = (shape.membership(p), shape.membership(q));
            let slope = (yq - yp) / (q - p);
            let (ya, yb) = (
                scale * (yp - slope * (p - u)),
                scale * (yq + slope * (v - q)),
            );
            let area = 0.5 * (ya + yb) * w;
            let (a, b) = (u - xm, v - xm);
            let moment = w / 6.0 * (ya * (2.0 * a + b) + yb * (a + 2.0 * b));
            return Some(leaf((area, moment)));
        }
        if let Shape::Cosine { center, width } = *shape {
            return Some(leaf(cosine_piece(scale, center, width, u, v, xm)));
        }
        let Shape::Gaussian { mean, sigma } = *shape else {
            return None;
        };
        let (area, moment) = match self.implication {
            TNorm::Minimum => {
                if self.terms[t].shape.membership(0.5 * (u + v)) >= h {
                    let area = h * (v - u);
                    (area, area * (0.5 * (u + v) - xm))
                } else {
                    gauss_piece(1.0, mean, sigma, u, v, xm)
                }
            }
            TNorm::AlgebraicProduct => gauss_piece(h, mean, sigma, u, v, xm),
            _ => return None,
        };
        Some(leaf((area, moment)))
    }

    /// Collects into `buf.knots` (sorted, without duplicates) the range's ends, every
    /// contribution's knots and the points where a term crosses the level at which the
    /// implication bends it: between two of them every contribution is smooth.
    pub(crate) fn collect_knots(&self, buf: &mut QuadBuf) {
        self.collect(buf, false);
    }

    /// [`collect_knots`](Self::collect_knots) for the maximum search, which takes every clip
    /// crossing as a candidate: the sigmoid combinations are not monotone between their
    /// knots, and the two crossings of a top clipped just below its peak can fall in one of
    /// the 16 parts the crossing search tries, so their extrema (where the slope changes sign)
    /// split the pieces first. The quadrature does without: it subdivides where a piece is
    /// not smooth.
    pub(crate) fn collect_all_knots(&self, buf: &mut QuadBuf) {
        self.collect(buf, true);
    }

    fn collect(&self, buf: &mut QuadBuf, extrema: bool) {
        let (lo, hi) = (self.lo, self.hi);
        buf.knots.clear();
        buf.knots.push(lo);
        buf.knots.push(hi);
        for &(t, h) in &buf.contribs {
            let shape = &self.terms[t].shape;
            let start = buf.knots.len();
            shape.knots(lo, hi, &mut buf.knots);
            let level = match self.implication {
                TNorm::Minimum => Some(h),
                TNorm::BoundedDifference => Some(1.0 - h),
                TNorm::NilpotentMinimum => Some(1.0 - h),
                TNorm::DrasticProduct => Some(1.0 - 1e-6),
                _ => None,
            };
            if let Some(level) = level {
                buf.term_knots.clear();
                buf.term_knots.push(lo);
                buf.term_knots.extend_from_slice(&buf.knots[start..]);
                buf.term_knots.push(hi);
                buf.term_knots.sort_unstable_by(f64::total_cmp);
                buf.term_knots.dedup();
                if extrema && !shape.monotone_between_knots() {
                    for i in 0..buf.term_knots.len() - 1 {
                        let (p, q) = (buf.term_knots[i], buf.term_knots[i + 1]);
                        let at = |k: usize| p + (q - p) * (k as f64 / 16.0);
                        for k in 0..16 {
                            let (a, b) = (at(k), at(k + 1));
                            if (shape.slope(a) > 0.0) != (shape.slope(b) > 0.0) {
                                let x = root(|x| shape.slope(x), a, b);
                                buf.term_knots.push(x);
                            }
                        }
                    }
                    buf.term_knots.sort_unstable_by(f64::total_cmp);
                    buf.term_knots.dedup();
                }
                shape.crossings(level, &buf.term_knots, &mut buf.knots);
                if self.implication == TNorm::NilpotentMinimum {
                    shape.crossings(h, &buf.term_knots, &mut buf.knots);
                }
            }
        }
        buf.knots.sort_unstable_by(f64::total_cmp);
        buf.knots.dedup();
    }

    /// Integrates the set over the range into `buf.leaves`; returns the total area and first
    /// moment about the range's middle.
    fn integrate(&self, buf: &mut QuadBuf) -> (f64, f64) {
        let (lo, hi) = (self.lo, self.hi);
        buf.leaves.clear();
        self.collect_knots(buf);
        // Under a sum of several contributions, a piece wider than an eighth of the range
        // nearly always needs bisecting: it starts in parts of at most that width (the same
        // rule on each, without first integrating the whole piece once for nothing).
        let widest = if self.aggregation != SNorm::Maximum && buf.contribs.len() > 1 {
            (hi - lo) / 8.0
        } else {
            f64::INFINITY
        };
        for k in 0..buf.knots.len() - 1 {
            let (u, v) = (buf.knots[k], buf.knots[k + 1]);
            let parts = ((v - u) / widest).ceil().clamp(1.0, 8.0);
            if parts > 1.0 {
                for i in 0..parts as usize {
                    let a = u + (v - u) * (i as f64 / parts);
                    let b = if i + 1 == parts as usize {
                        v
                    } else {
                        u + (v - u) * ((i + 1) as f64 / parts)
                    };
                    self.piece(buf, a, b, 1);
                }
            } else {
                self.piece(buf, u, v, 0);
            }
        }
        let area0: f64 = buf.leaves.iter().map(|l| l.area).sum();
        if !(area0 > 0.0 && area0.is_finite()) {
            return (area0, 0.0);
        }
        let range = hi - lo;
        let density = REL_TOL * area0 / range;
        let mut i = 0;
        while i < buf.leaves.len() {
            let l = buf.leaves[i];
            let w = l.v - l.u;
            let refine = (l.err_area > density * w || l.err_moment > density * w * 0.5 * range)
                && l.depth < MAX_DEPTH
                && buf.leaves.len() < MAX_LEAVES;
            if refine {
                buf.leaves.swap_remove(i);
                let m = 0.5 * (l.u + l.v);
                self.piece(buf, l.u, m, l.depth + 1);
                self.piece(buf, m, l.v, l.depth + 1);
            } else {
                i += 1;
            }
        }
        let mut area = 0.0;
        let mut moment = 0.0;
        for l in &buf.leaves {
            area += l.area;
            moment += l.moment;
        }
        (area, moment)
    }

    /// Area and moment by the output's fixed rule when it has one, else by the adaptive
    /// quadrature; the pieces in `buf.leaves` either way.
    fn area_moment(&self, buf: &mut QuadBuf, rule: Option<&FixedRule>) -> (f64, f64) {
        match rule {
            Some(rule) => {
                buf.leaves.clear();
                let leaves = &mut buf.leaves;
                rule.integrate(
                    &buf.contribs,
                    self.aggregation,
                    self.mid(),
                    |u, v, area, moment| {
                        leaves.push(Leaf {
                            u,
                            v,
                            area,
                            moment,
                            ..Leaf::default()
                        })
                    },
                )
            }
            None => self.integrate(buf),
        }
    }

    /// The centroid of the set, `None` if its area is zero.
    pub(crate) fn centroid(&self, buf: &mut QuadBuf, rule: Option<&FixedRule>) -> Option<f64> {
        let (area, moment) = self.area_moment(buf, rule);
        (area > 0.0 && area.is_finite() && moment.is_finite()).then(|| self.mid() + moment / area)
    }

    /// The bisector (leftmost x with half the area on each side), `None` for zero area.
    pub(crate) fn bisector(&self, buf: &mut QuadBuf, rule: Option<&FixedRule>) -> Option<f64> {
        let (area, _) = self.area_moment(buf, rule);
        if !(area > 0.0 && area.is_finite()) {
            return None;
        }
        buf.leaves.sort_unstable_by(|a, b| a.u.total_cmp(&b.u));
        let mut target = 0.5 * area;
        buf.all.clear();
        buf.all.extend(0..buf.contribs.len());
        let all = &buf.all;
        for l in &buf.leaves {
            if l.area < target || l.area <= 0.0 {
                target -= l.area;
                continue;
            }
            // Safeguarded Newton for F(t) = target on [u, v], F by Gauss–Kronrod from u.
            let partial = |t: f64| {
                if t <= l.u {
                    0.0
                } else {
                    self.gk15(&buf.contribs, all, l.u, t, 0).0.area
                }
            };
            let (mut a, mut b) = (l.u, l.v);
            let mut t = l.u + (l.v - l.u) * (target / l.area);
            for _ in 0..60 {
                let e = partial(t) - target;
                if e.abs() <= 1e-15 * area {
                    break;
                }
                if e > 0.0 {
                    b = t;
                } else {
                    a = t;
                }
                if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
                    break;
                }
                let f = self.value(&buf.contribs, all, t).0;
                let newton = t - e / f;
                t = if f > 0.0 && newton > a && newton < b {
                    newton
                } else {
                    0.5 * (a + b)
                };
            }
            return Some(t);
        }
        buf.leaves.last().map(|l| l.v)
    }
}
