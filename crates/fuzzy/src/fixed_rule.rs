//! A quadrature rule fixed per output, for outputs whose aggregated set is an analytic
//! function of the terms' memberships with breakpoints that do not move with the rules'
//! activations: AlgebraicProduct implication (no clip level) under a smooth sum
//! (AlgebraicSum, EinsteinSum, HamacherSum, UnboundedSum). Its nodes and every term's
//! membership at them are computed once, when the engine is built; an evaluation then only
//! folds the cached memberships with the activations, node by node.
//!
//! The rule is composite Gauss–Kronrod 15 on the pieces between all terms' knots, bisected
//! until each term alone, its fourth power (the aggregated set is a polynomial in the
//! memberships) and its first moment are integrated within `REL` of the term's area (QUADPACK's
//! error estimate, which assumes what holds here: the integrands are analytic on each piece).

use super::engine::{Defuzzifier, OutputVariable};
use super::ops::{SNorm, TNorm};
use super::quadrature::{WG, WGK, kronrod_offset};
use super::terms::Term;

/// Accuracy asked of every term's area and moment, relative to the term's area.
const REL: f64 = 1e-13;

/// Deepest bisection of a piece between knots.
const MAX_DEPTH: u32 = 40;

/// Most pieces a rule may have (beyond that the output keeps the adaptive quadrature).
const MAX_PIECES: usize = 2048;

/// The cached rule of one output.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FixedRule {
    /// Pieces `(u, v)`; piece `p` owns nodes `15 p .. 15 p + 15`.
    pub pieces: Vec<(f64, f64)>,
    /// Node abscissae and Kronrod weights (the weights include the half-width).
    x: Vec<f64>,
    w: Vec<f64>,
    /// `mu[k * terms + t]`: membership of term `t` at node `k`.
    mu: Vec<f64>,
    terms: usize,
}

/// The 15 nodes of `[u, v]` and their Kronrod and Gauss weights (times the half-width).
fn nodes(u: f64, v: f64) -> [(f64, f64, f64); 15] {
    let (c, h) = (0.5 * (u + v), 0.5 * (v - u));
    let mut out = [(0.0, 0.0, 0.0); 15];
    for (k, o) in out.iter_mut().enumerate() {
        let j = if k < 8 { k } else { 14 - k };
        let off = kronrod_offset(k);
        let wg = if j % 2 == 1 { WG[j / 2] } else { 0.0 };
        *o = (c + h * off, WGK[j] * h, wg * h);
    }
    out
}

/// Whether `(u, v)` integrates `g` well enough: QUADPACK's scaled `|K15 - G7|` within `tol`.
fn accurate(nodes: &[(f64, f64, f64); 15], g: impl Fn(f64) -> f64, tol: f64) -> bool {
    let ys: [f64; 15] = std::array::from_fn(|k| g(nodes[k].0));
    let (mut rk, mut rg) = (0.0, 0.0);
    for (k, &(_, wk, wg)) in nodes.iter().enumerate() {
        rk += wk * ys[k];
        rg += wg * ys[k];
    }
    let width: f64 = nodes.iter().map(|n| n.1).sum();
    let mean = if width > 0.0 { rk / width } else { 0.0 };
    let resasc: f64 = nodes
        .iter()
        .enumerate()
        .map(|(k, n)| n.1 * (ys[k] - mean).abs())
        .sum();
    let diff = (rk - rg).abs();
    let err = if resasc > 0.0 && diff > 0.0 {
        let r = 200.0 * diff / resasc;
        resasc * (r * r.sqrt()).min(1.0)
    } else {
        diff
    };
    err <= tol
}

impl FixedRule {
    /// The rule of each output whose Centroid or Bisector set allows one (`None` for the
    /// others), for an engine whose implication is `implication`.
    pub(crate) fn for_outputs(
        outputs: &[OutputVariable],
        implication: Option<TNorm>,
    ) -> Vec<Option<FixedRule>> {
        let implication = implication.unwrap_or(TNorm::Minimum);
        outputs
            .iter()
            .map(|v| {
                let integral = matches!(
                    v.defuzzifier,
                    Defuzzifier::Centroid { .. } | Defuzzifier::Bisector { .. }
                );
                let agg = v.aggregation?;
                integral
                    .then(|| FixedRule::build(&v.terms, implication, agg, v.range))
                    .flatten()
            })
            .collect()
    }

    /// The rule for an output, if its set qualifies (see the module comment) and the rule
    /// stays within `MAX_PIECES`.
    pub(crate) fn build(
        terms: &[Term],
        implication: TNorm,
        aggregation: SNorm,
        (lo, hi): (f64, f64),
    ) -> Option<FixedRule> {
        let smooth_sum = matches!(
            aggregation,
            SNorm::AlgebraicSum | SNorm::EinsteinSum | SNorm::HamacherSum | SNorm::UnboundedSum
        );
        if implication != TNorm::AlgebraicProduct || !smooth_sum || terms.is_empty() {
            return None;
        }
        let mut knots = vec![lo, hi];
        for t in terms {
            if !t.shape.monotone_between_knots() {
                return None;
            }
            t.shape.knots(lo, hi, &mut knots);
        }
        knots.sort_unstable_by(f64::total_cmp);
        knots.dedup();
        let range = hi - lo;
        let xm = 0.5 * (lo + hi);
        // Each term's area over the range (a first, coarse pass is enough for a tolerance).
        let mut areas = vec![0.0; terms.len()];
        for w in knots.windows(2) {
            for n in nodes(w[0], w[1]) {
                for (t, a) in terms.iter().zip(areas.iter_mut()) {
                    *a += n.1 * t.shape.membership(n.0);
                }
            }
        }
        let mut pieces = Vec::new();
        let mut stack: Vec<(f64, f64, u32)> =
            knots.windows(2).rev().map(|w| (w[0], w[1], 0)).collect();
        while let Some((u, v, depth)) = stack.pop() {
            if v <= u {
                continue;
            }
            let ns = nodes(u, v);
            let share = (v - u) / range;
            let good = terms.iter().zip(&areas).all(|(t, &a)| {
                let tol = REL * a.max(f64::MIN_POSITIVE) * share;
                let m = |x: f64| t.shape.membership(x);
                accurate(&ns, m, tol)
                    && accurate(&ns, |x| m(x).powi(4), tol)
                    && accurate(&ns, |x| (x - xm) * m(x), tol * 0.5 * range)
            });
            if good || depth >= MAX_DEPTH {
                pieces.push((u, v));
                if pieces.len() > MAX_PIECES {
                    return None;
                }
            } else {
                let m = 0.5 * (u + v);
                stack.push((m, v, depth + 1));
                stack.push((u, m, depth + 1));
            }
        }
        let n = terms.len();
        let mut x = Vec::with_capacity(15 * pieces.len());
        let mut w = Vec::with_capacity(15 * pieces.len());
        let mut mu = Vec::with_capacity(15 * pieces.len() * n);
        for &(u, v) in &pieces {
            for (xk, wk, _) in nodes(u, v) {
                x.push(xk);
                w.push(wk);
                mu.extend(terms.iter().map(|t| t.shape.membership(xk)));
            }
        }
        Some(FixedRule {
            pieces,
            x,
            w,
            mu,
            terms: n,
        })
    }

    /// Area and first moment about `xm` of the aggregated set of `contribs` (`(term,
    /// activation)` in aggregation order) on every piece, passed to `leaf(u, v, area,
    /// moment)`; returns the totals.
    pub(crate) fn integrate(
        &self,
        contribs: &[(usize, f64)],
        aggregation: SNorm,
        xm: f64,
        mut leaf: impl FnMut(f64, f64, f64, f64),
    ) -> (f64, f64) {
        let (mut area, mut moment) = (0.0, 0.0);
        for (p, &(u, v)) in self.pieces.iter().enumerate() {
            let (mut a, mut m) = (0.0, 0.0);
            for k in 15 * p..15 * p + 15 {
                let row = &self.mu[k * self.terms..(k + 1) * self.terms];
                let mut f = 0.0;
                for &(t, h) in contribs {
                    f = aggregation.compute(f, row[t] * h);
                }
                a += self.w[k] * f;
                m += self.w[k] * (self.x[k] - xm) * f;
            }
            leaf(u, v, a, m);
            area += a;
            moment += m;
        }
        (area, moment)
    }
}
