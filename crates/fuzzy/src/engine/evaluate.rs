//! Allocation-free evaluation: fuzzification, rule firing and defuzzification into a reusable
//! [`Scratch`].

use super::super::integrate::{self, ExactBuf, SampledKind};
use super::super::maximum::MaxKind;
use super::super::ops::{SNorm, TNorm};
use super::super::program::Literal;
use super::super::quadrature::{OutputSet, QuadBuf};
use super::super::rule::literal_value;
use super::super::terms::Shape;
use super::{Defuzzifier, Engine, Integration};

/// The smallest activation fuzzylite 6 fires a rule with: `Op::isGt(a, 0)` is false below
/// `1e-6`.
const FUZZYLITE_FLOOR: f64 = 1e-6;

/// What an output evaluation produced; `evaluate` stores one per output in the scratch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// At least one rule fired and the set was defuzzified.
    Defuzzified,
    /// No rule with this output in its consequent fired: the output's default was written.
    NoRuleFired,
    /// Rules fired but the aggregated set has zero area / zero weight within the range:
    /// the default was written (fuzzylite would report NaN).
    EmptySet,
}

/// Reusable evaluation buffers sized for one engine, so `evaluate` allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pub(super) memb: Vec<f64>,
    pub(super) nan_input: Vec<bool>,
    pub(super) act: Vec<f64>,
    pub(super) node_vals: Vec<f64>,
    pub(super) term_act: Vec<f64>,
    pub(super) wa_num: Vec<f64>,
    pub(super) wa_den: Vec<f64>,
    pub(super) outcomes: Vec<Outcome>,
    pub(super) exact: ExactBuf,
    pub(super) xs: Vec<f64>,
    pub(super) term_z: Vec<f64>,
    pub(super) quad: QuadBuf,
}

impl Scratch {
    /// Outcome of each output from the last `evaluate`, in engine output order.
    pub fn outcomes(&self) -> &[Outcome] {
        &self.outcomes
    }
    /// Rule activations (weight included) from the last `evaluate`.
    pub fn activations(&self) -> &[f64] {
        &self.act
    }
}

/// The value of a conjunction chain, folded left as the tree would be, stopping at the first
/// zero: the activation is clamped at zero, so the rest cannot change it.
#[inline]
fn chain_value(
    lits: &[Literal],
    memb: &[f64],
    nan_input: &[bool],
    conj: impl Fn(f64, f64) -> f64,
) -> f64 {
    let mut acc = 0.0;
    for (i, l) in lits.iter().enumerate() {
        let v = if l.hedged {
            literal_value(memb, l.memb, l.hedges, nan_input[l.input])
        } else {
            let m = memb[l.memb];
            if !l.negated {
                m
            } else if nan_input[l.input] {
                0.0
            } else {
                1.0 - m
            }
        };
        acc = if i == 0 { v } else { conj(acc, v) };
        if acc == 0.0 {
            return 0.0;
        }
    }
    acc
}

impl Engine {
    /// Buffers sized for this engine; reuse one per thread across `evaluate` calls.
    pub fn scratch(&self) -> Scratch {
        let n_memb = self.inputs.iter().map(|v| v.terms.len()).sum();
        let n_out_terms: usize = self.outputs.iter().map(|v| v.terms.len()).sum();
        let max_terms = self
            .outputs
            .iter()
            .map(|v| v.terms.len())
            .max()
            .unwrap_or(0);
        Scratch {
            memb: vec![0.0; n_memb],
            nan_input: vec![false; self.inputs.len()],
            act: vec![0.0; self.rules.len()],
            node_vals: vec![0.0; self.rules.iter().map(|r| r.nodes.len()).max().unwrap_or(0)],
            term_act: vec![0.0; n_out_terms],
            wa_num: vec![0.0; self.outputs.len()],
            wa_den: vec![0.0; self.outputs.len()],
            outcomes: vec![Outcome::NoRuleFired; self.outputs.len()],
            xs: vec![0.0; self.inputs.len()],
            term_z: vec![0.0; n_out_terms],
            quad: self.quad_buf(),
            exact: ExactBuf {
                knots: Vec::with_capacity(self.pieces_cap),
                lines: Vec::with_capacity(max_terms),
                cursors: Vec::with_capacity(max_terms),
                active: Vec::with_capacity(max_terms),
                pieces: Vec::with_capacity(self.pieces_cap),
            },
        }
    }

    /// Quadrature buffers large enough for the biggest output of this engine.
    fn quad_buf(&self) -> QuadBuf {
        let mut contribs = 0;
        let mut knots = 2;
        for (o, v) in self.outputs.iter().enumerate() {
            let per_rule: usize = self.out_rules[o]
                .iter()
                .map(|&r| self.rules[r].consequents.len())
                .sum();
            let c = per_rule.max(v.terms.len());
            let per_term = v
                .terms
                .iter()
                .map(|t| 2 * (t.shape.params().len() + 6) + 34)
                .max()
                .unwrap_or(0);
            contribs = contribs.max(c);
            knots = knots.max(2 + c * per_term);
        }
        let maximum_based = self.outputs.iter().any(|v| {
            matches!(
                v.defuzzifier,
                Defuzzifier::MeanOfMaximum { .. }
                    | Defuzzifier::SmallestOfMaximum { .. }
                    | Defuzzifier::LargestOfMaximum { .. }
            )
        });
        QuadBuf::with_capacity(contribs, knots, maximum_based)
    }

    fn fit(&self, s: &mut Scratch) {
        let [n_memb, n_out_terms, max_nodes] = self.sizes;
        if s.memb.len() != n_memb
            || s.act.len() != self.rules.len()
            || s.term_act.len() != n_out_terms
            || s.outcomes.len() != self.outputs.len()
            || s.wa_num.len() != self.outputs.len()
            || s.wa_den.len() != self.outputs.len()
            || s.nan_input.len() != self.inputs.len()
            || s.xs.len() != self.inputs.len()
            || s.term_z.len() != n_out_terms
            || s.node_vals.len() < max_nodes
        {
            *s = self.scratch();
        }
    }

    /// Fuzzifies and fires the rules into the scratch (memberships, activations, per-term
    /// aggregated activations, per-rule weighted sums).
    pub(super) fn fire(&self, inputs: &[f64], s: &mut Scratch) {
        for (i, v) in self.inputs.iter().enumerate() {
            let mut x = inputs.get(i).copied().unwrap_or(f64::NAN);
            if v.lock_range && !x.is_nan() {
                x = x.clamp(v.range.0, v.range.1);
            }
            s.nan_input[i] = x.is_nan();
            let off = self.in_off[i];
            for (t, term) in v.terms.iter().enumerate() {
                s.memb[off + t] = term.shape.membership(x);
            }
        }
        let conj = self.block.conjunction.unwrap_or(TNorm::Minimum);
        let disj = self.block.disjunction.unwrap_or(SNorm::Maximum);
        s.term_act.iter_mut().for_each(|v| *v = 0.0);
        s.wa_num.iter_mut().for_each(|v| *v = 0.0);
        s.wa_den.iter_mut().for_each(|v| *v = 0.0);
        if self.has_linear {
            self.linear_values(inputs, s);
        }
        // The conjunction is fixed per engine: the chains get it as a closure, so the hot
        // loop carries no dispatch on the norm (same arithmetic, so the same bits).
        match conj {
            TNorm::Minimum => self.fire_rules(s, conj, disj, f64::min),
            TNorm::AlgebraicProduct => self.fire_rules(s, conj, disj, |a, b| a * b),
            other => self.fire_rules(s, conj, disj, move |a, b| other.compute(a, b)),
        }
    }

    /// The rule loop of [`Engine::fire`], for one conjunction `and`.
    #[inline(always)]
    fn fire_rules(
        &self,
        s: &mut Scratch,
        conj: TNorm,
        disj: SNorm,
        and: impl Fn(f64, f64) -> f64 + Copy,
    ) {
        let p = &self.program;
        // Activations at or below `floor` do not fire: 0 unless fuzzylite's floor is asked for.
        let floor = if self.integration == Integration::Fuzzylite {
            f64::from_bits(FUZZYLITE_FLOOR.to_bits() - 1)
        } else {
            0.0
        };
        for (ri, rp) in p.rules.iter().enumerate() {
            let antecedent = match &rp.chain {
                Some(lits) => chain_value(&p.literals[lits.clone()], &s.memb, &s.nan_input, and),
                None => self.rules[ri].antecedent(
                    &mut s.node_vals,
                    &s.memb,
                    &self.in_off,
                    &s.nan_input,
                    conj,
                    disj,
                ),
            };
            let a = rp.weight * antecedent;
            let a = if a > floor { a } else { 0.0 };
            s.act[ri] = a;
            if a <= 0.0 {
                continue;
            }
            for t in &p.targets[rp.targets.clone()] {
                s.term_act[t.term_act] = t.aggregation.compute(s.term_act[t.term_act], a);
                if let Some(value) = t.constant {
                    s.wa_num[t.output] += a * value;
                    s.wa_den[t.output] += a;
                } else if t.linear {
                    s.wa_num[t.output] += a * s.term_z[t.term_act];
                    s.wa_den[t.output] += a;
                }
            }
        }
    }

    /// Evaluates the controller: `inputs` in engine input order, `outputs` written in engine
    /// output order. Allocates nothing once `scratch` fits this engine (a scratch made for
    /// another engine is resized). Missing inputs count as NaN; extra outputs are untouched.
    /// Per-output outcomes are in `scratch.outcomes()`.
    pub fn evaluate(&self, inputs: &[f64], outputs: &mut [f64], scratch: &mut Scratch) {
        self.fit(scratch);
        self.fire(inputs, scratch);
        for o in 0..self.outputs.len() {
            let (value, outcome) = self.defuzzify(o, scratch);
            scratch.outcomes[o] = outcome;
            if let Some(slot) = outputs.get_mut(o) {
                *slot = value;
            }
        }
    }

    /// Whether output `o` is integrated exactly under the current settings.
    pub fn is_exact(&self, o: usize) -> bool {
        self.integration == Integration::Exact && self.pl_ok.get(o).copied().unwrap_or(false)
    }

    /// Takagi–Sugeno values of the `Linear` output terms for the current inputs (fuzzylite's
    /// order of operations: the products in input order, then the constant).
    fn linear_values(&self, inputs: &[f64], s: &mut Scratch) {
        let n = self.inputs.len();
        for (i, v) in self.inputs.iter().enumerate() {
            let mut x = inputs.get(i).copied().unwrap_or(f64::NAN);
            if v.lock_range && !x.is_nan() {
                x = x.clamp(v.range.0, v.range.1);
            }
            s.xs[i] = x;
        }
        for (o, v) in self.outputs.iter().enumerate() {
            for (t, term) in v.terms.iter().enumerate() {
                if let Shape::Linear { coefficients } = &term.shape {
                    let mut z = 0.0;
                    for (c, x) in coefficients.iter().zip(&s.xs) {
                        z += c * x;
                    }
                    if coefficients.len() > n {
                        z += coefficients[n];
                    }
                    s.term_z[self.out_off[o] + t] = z;
                }
            }
        }
    }

    pub(super) fn defuzzify(&self, o: usize, s: &mut Scratch) -> (f64, Outcome) {
        let v = &self.outputs[o];
        let off = self.out_off[o];
        let n = v.terms.len();
        let fired = s.term_act[off..off + n].iter().any(|&h| h > 0.0);
        if !fired {
            return (v.default, Outcome::NoRuleFired);
        }
        let (lo, hi) = v.range;
        let implication = self.block.implication.unwrap_or(TNorm::Minimum);
        let result = match v.defuzzifier {
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
                let sum_only = v.defuzzifier == Defuzzifier::WeightedSum;
                let (num, den) = match v.aggregation {
                    None => (s.wa_num[o], s.wa_den[o]),
                    Some(_) => {
                        let (mut num, mut den) = (0.0, 0.0);
                        for (t, term) in v.terms.iter().enumerate() {
                            let h = s.term_act[off + t];
                            if h > 0.0 {
                                let z = match term.shape {
                                    Shape::Constant { value } => value,
                                    Shape::Linear { .. } => s.term_z[off + t],
                                    _ => continue,
                                };
                                num += h * z;
                                den += h;
                            }
                        }
                        (num, den)
                    }
                };
                if sum_only {
                    (den > 0.0).then_some(num)
                } else {
                    (den > 0.0).then(|| num / den)
                }
            }
            d => {
                s.exact.active.clear();
                for t in 0..n {
                    let h = s.term_act[off + t];
                    if h > 0.0 {
                        s.exact.active.push((t, h));
                    }
                }
                let agg = v.aggregation.unwrap_or(SNorm::Maximum);
                if self.is_exact(o) {
                    integrate::envelope(
                        &self.segs[off..off + n],
                        implication,
                        lo,
                        hi,
                        &mut s.exact,
                    );
                    let p = &s.exact.pieces;
                    match d {
                        Defuzzifier::Centroid { .. } => integrate::centroid(p),
                        Defuzzifier::Bisector { .. } => integrate::bisector(p),
                        Defuzzifier::SmallestOfMaximum { .. } => integrate::smallest_of_maximum(p),
                        Defuzzifier::LargestOfMaximum { .. } => integrate::largest_of_maximum(p),
                        _ => integrate::mean_of_maximum(p),
                    }
                } else if self.is_quadrature(o) || self.integration == Integration::Exact {
                    let q = &mut s.quad;
                    q.contribs.clear();
                    if agg == SNorm::Maximum {
                        q.contribs.extend_from_slice(&s.exact.active);
                    } else {
                        for &ri in &self.out_rules[o] {
                            let a = s.act[ri];
                            if a > 0.0 {
                                for c in &self.rules[ri].consequents {
                                    if c.output == o {
                                        q.contribs.push((c.term, a));
                                    }
                                }
                            }
                        }
                    }
                    let set = OutputSet {
                        terms: &v.terms,
                        implication,
                        aggregation: agg,
                        lo,
                        hi,
                    };
                    match d {
                        Defuzzifier::Centroid { .. } => set.centroid(q, self.fixed[o].as_ref()),
                        Defuzzifier::Bisector { .. } => set.bisector(q, self.fixed[o].as_ref()),
                        Defuzzifier::SmallestOfMaximum { .. } => set.maximum(q, MaxKind::Smallest),
                        Defuzzifier::LargestOfMaximum { .. } => set.maximum(q, MaxKind::Largest),
                        _ => set.maximum(q, MaxKind::Mean),
                    }
                } else {
                    let kind = match d {
                        Defuzzifier::Centroid { .. } => SampledKind::Centroid,
                        Defuzzifier::Bisector { .. } => SampledKind::Bisector,
                        Defuzzifier::SmallestOfMaximum { .. } => SampledKind::SmallestOfMaximum,
                        Defuzzifier::LargestOfMaximum { .. } => SampledKind::LargestOfMaximum,
                        _ => SampledKind::MeanOfMaximum,
                    };
                    let res = d.resolution().unwrap_or(1000);
                    let value = if agg == SNorm::Maximum {
                        let active = &s.exact.active;
                        integrate::sampled(kind, lo, hi, res, |x| {
                            let mut mu: f64 = 0.0;
                            for &(t, h) in active {
                                mu = mu.max(implication.compute(v.terms[t].shape.membership(x), h));
                            }
                            mu
                        })
                    } else {
                        let act = &s.act;
                        integrate::sampled(kind, lo, hi, res, |x| {
                            self.per_rule_membership(o, act, x)
                        })
                    };
                    if self.integration == Integration::Fuzzylite {
                        value.or_else(|| Some(integrate::sampled_of_zero(kind, lo, hi, res)))
                    } else {
                        value
                    }
                }
            }
        };
        match result {
            Some(mut value) if value.is_finite() => {
                if v.lock_range {
                    value = value.clamp(lo, hi);
                }
                (value, Outcome::Defuzzified)
            }
            // fuzzylite writes what its defuzzifier gives, NaN included.
            Some(value) if self.integration == Integration::Fuzzylite => (value, Outcome::EmptySet),
            _ => (v.default, Outcome::EmptySet),
        }
    }

    /// Whether output `o` is integrated by the quadrature of `quadrature.rs` (centroid or
    /// bisector of a set that is not piecewise linear under max, in exact mode).
    pub fn is_quadrature(&self, o: usize) -> bool {
        self.integration == Integration::Exact
            && !self.pl_ok.get(o).copied().unwrap_or(true)
            && self.outputs.get(o).is_some_and(|v| {
                matches!(
                    v.defuzzifier,
                    Defuzzifier::Centroid { .. } | Defuzzifier::Bisector { .. }
                )
            })
    }

    /// Aggregated membership of output `o` at `x`, one contribution per fired rule (as
    /// fuzzylite does); needed for non-idempotent aggregation such as AlgebraicSum.
    fn per_rule_membership(&self, o: usize, act: &[f64], x: f64) -> f64 {
        let v = &self.outputs[o];
        let agg = v.aggregation.unwrap_or(SNorm::Maximum);
        let imp = self.block.implication.unwrap_or(TNorm::Minimum);
        let mut mu = 0.0;
        for &ri in &self.out_rules[o] {
            let a = act[ri];
            if a <= 0.0 {
                continue;
            }
            for c in &self.rules[ri].consequents {
                if c.output == o {
                    mu = agg.compute(mu, imp.compute(v.terms[c.term].shape.membership(x), a));
                }
            }
        }
        mu
    }
}
