//! One evaluation recorded for plotting: memberships, activations and the aggregated sets.

use super::super::integrate::{self, ExactBuf};
use super::super::ops::{SNorm, TNorm};
use super::super::terms::Shape;
use super::{Engine, Outcome};

impl Engine {
    /// Evaluates once and records everything a tuning panel plots. Allocates (not for loops).
    pub fn explain(&self, inputs: &[f64]) -> Explanation {
        let mut s = self.scratch();
        self.fire(inputs, &mut s);
        let memberships = self
            .inputs
            .iter()
            .enumerate()
            .map(|(i, v)| s.memb[self.in_off[i]..self.in_off[i] + v.terms.len()].to_vec())
            .collect();
        let activations = s.act.clone();
        let mut outputs = Vec::with_capacity(self.outputs.len());
        for o in 0..self.outputs.len() {
            let (value, outcome) = self.defuzzify(o, &mut s);
            let v = &self.outputs[o];
            let off = self.out_off[o];
            let term_activations = s.term_act[off..off + v.terms.len()].to_vec();
            let implication = self.block.implication.unwrap_or(TNorm::Minimum);
            let wa = v.defuzzifier.is_weighted();
            let mut contributions = Vec::new();
            if v.aggregation == Some(SNorm::Maximum) || wa {
                for (t, &h) in term_activations.iter().enumerate() {
                    if h > 0.0 {
                        contributions.push((v.terms[t].shape.clone(), h));
                    }
                }
            } else {
                for &ri in &self.out_rules[o] {
                    if s.act[ri] > 0.0 {
                        for c in &self.rules[ri].consequents {
                            if c.output == o {
                                contributions.push((v.terms[c.term].shape.clone(), s.act[ri]));
                            }
                        }
                    }
                }
            }
            let mut breakpoints = Vec::new();
            if wa {
                breakpoints = contributions
                    .iter()
                    .filter_map(|(sh, _)| match sh {
                        Shape::Constant { value } => Some(*value),
                        _ => None,
                    })
                    .collect();
                breakpoints.sort_by(f64::total_cmp);
            } else if outcome != Outcome::NoRuleFired {
                let mut buf = ExactBuf::default();
                let all_pl = contributions.iter().all(|(sh, _)| sh.pl_points().is_some());
                if all_pl && v.aggregation == Some(SNorm::Maximum) {
                    for (t, &h) in term_activations.iter().enumerate() {
                        if h > 0.0 {
                            buf.active.push((t, h));
                        }
                    }
                    integrate::envelope(
                        &self.segs[off..off + v.terms.len()],
                        implication,
                        v.range.0,
                        v.range.1,
                        &mut buf,
                    );
                    breakpoints.push(v.range.0);
                    for p in &buf.pieces {
                        for x in [p.x0, p.x1] {
                            if breakpoints.last().is_some_and(|&b| x > b) {
                                breakpoints.push(x);
                            }
                        }
                    }
                    if breakpoints.last().is_some_and(|&b| v.range.1 > b) {
                        breakpoints.push(v.range.1);
                    }
                }
            }
            outputs.push(OutputExplanation {
                value,
                outcome,
                term_activations,
                aggregated: AggregatedSet {
                    range: v.range,
                    implication,
                    aggregation: v.aggregation.unwrap_or(SNorm::Maximum),
                    singletons: wa,
                    contributions,
                    breakpoints,
                },
            });
        }
        Explanation {
            memberships,
            activations,
            outputs,
        }
    }
}

/// Everything about one evaluation that a tuning panel plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// `memberships[input][term]`: fuzzified inputs.
    pub memberships: Vec<Vec<f64>>,
    /// Firing strength of each rule (weight included).
    pub activations: Vec<f64>,
    /// Per output: value, outcome, activations and the aggregated set.
    pub outputs: Vec<OutputExplanation>,
}

/// One output of an explanation.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputExplanation {
    /// The value `evaluate` writes.
    pub value: f64,
    /// Whether rules fired.
    pub outcome: Outcome,
    /// Aggregated activation per output term (the `h_j` of the centre average).
    pub term_activations: Vec<f64>,
    /// The aggregated output set.
    pub aggregated: AggregatedSet,
}

/// The aggregated output set as a plottable function.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregatedSet {
    range: (f64, f64),
    implication: TNorm,
    aggregation: SNorm,
    singletons: bool,
    contributions: Vec<(Shape, f64)>,
    breakpoints: Vec<f64>,
}

impl AggregatedSet {
    /// Membership of the aggregated set at `x` (0 outside the output range). For a
    /// weighted-average output the set is the singletons `h_j` at each term's value.
    pub fn membership(&self, x: f64) -> f64 {
        if !(x >= self.range.0 && x <= self.range.1) {
            return 0.0;
        }
        let mut mu = 0.0;
        for (shape, h) in &self.contributions {
            let h = *h;
            let m = if self.singletons {
                match *shape {
                    Shape::Constant { value } if value == x => h,
                    _ => 0.0,
                }
            } else {
                self.implication.compute(shape.membership(x), h)
            };
            mu = self.aggregation.compute(mu, m);
        }
        mu
    }
    /// Sorted x where the set is not linear (exact mode): plotting the membership at these
    /// points (and their neighbourhoods for jumps) draws it exactly. Empty when sampled.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }
    /// The output range.
    pub fn range(&self) -> (f64, f64) {
        self.range
    }
}
