//! The search space: an unconstrained real vector (what CMA-ES samples) mapped onto the terms
//! of chosen variables and, optionally, the rule weights of one controller, so that every
//! vector gives a valid engine. Nothing is rejected after the fact: the map itself keeps term
//! vertices ordered, inside their variable's range and apart, and weights in [0, 1].
//!
//! ## The map
//! - Each term's finite parameters are reduced to their distinct values `u_1 < … < u_m` (ties
//!   are kept: a shoulder `Triangle a a c` stays a shoulder; an infinite vertex stays where it
//!   is). A variable whose terms are all `Constant` (a centre-average output) is one group, so
//!   its singletons keep their order.
//! - A group of `m` values on the range `[lo, hi]` takes `m + 1` coordinates, one per gap:
//!   `lo → u_1 → … → u_m → hi`. The two outer gaps are `max(z, 0)` (so a vertex can sit on the
//!   range's end, as the defaults' shoulders do), the inner ones `softplus(z) + ε` (so vertices
//!   never meet: no zero-width term). The values are `u_i = lo + (hi − lo)·S_i / S`, `S_i` the
//!   sum of the first `i` gaps, `S` the sum of all of them: ordered and inside the range.
//! - A Gaussian's sigma takes one more coordinate: `(hi − lo)·(softplus(z) + ε) / 4`.
//! - A rule weight is `clamp(z, 0, 1)`.
//! - Every coordinate is read through [`sanitize`] first: NaN counts as 0 and values are
//!   clamped to ±[`Z_LIMIT`], so no sum overflows whatever the optimiser proposes.
//!
//! [`SearchSpace::encode`] is the inverse on the base engine, up to rounding: the initial mean
//! of the search. A vertex outside its range (allowed for shoulders) is pulled onto it there.

use fuzzynav_fuzzy::{Engine, EngineParts, Shape, Term, fmt_num};

use super::TuneError;

/// Coordinates are clamped to ±this before use; `softplus(50)` is 50 to double precision.
pub(crate) const Z_LIMIT: f64 = 50.0;

/// The smallest inner gap, relative to the mean gap (1): vertices stay apart.
pub(crate) const MIN_GAP: f64 = 1e-3;

/// A coordinate as the map reads it: NaN as 0, clamped to ±[`Z_LIMIT`].
pub(crate) fn sanitize(z: f64) -> f64 {
    if z.is_nan() {
        0.0
    } else {
        z.clamp(-Z_LIMIT, Z_LIMIT)
    }
}

fn softplus(z: f64) -> f64 {
    if z > 30.0 { z } else { z.exp().ln_1p() }
}

/// The inverse of `softplus` for `y > 0`.
fn softplus_inverse(y: f64) -> f64 {
    if y > 30.0 { y } else { y.exp_m1().ln() }
}

/// Where one parameter of a term comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    /// The group's `i`-th distinct value.
    Value(usize),
    /// An infinite vertex, kept.
    Fixed(f64),
    /// A Gaussian's sigma, at this coordinate.
    Sigma(usize),
}

/// The terms that share one ordered set of values.
#[derive(Debug, Clone)]
struct Group {
    variable: String,
    range: (f64, f64),
    /// First coordinate of the gaps; `values + 1` of them.
    offset: usize,
    values: usize,
    /// (term index, its shape's kind, one slot per FLL parameter, the term's name).
    terms: Vec<(usize, &'static str, Vec<Slot>, String)>,
}

/// What the optimiser tunes in one controller, and the map from its vector to an engine.
#[derive(Debug, Clone)]
pub struct SearchSpace {
    base: Engine,
    groups: Vec<Group>,
    /// First coordinate of the rule weights, when they are tuned.
    weights_offset: Option<usize>,
    dimensions: usize,
}

/// A variable's range and terms by name (input or output).
fn variable<'a>(engine: &'a Engine, name: &str) -> Option<((f64, f64), &'a [Term])> {
    if let Some(i) = engine.input_index(name) {
        let v = &engine.inputs()[i];
        return Some((v.range(), v.terms()));
    }
    engine.output_index(name).map(|o| {
        let v = &engine.outputs()[o];
        (v.range(), v.terms())
    })
}

impl SearchSpace {
    /// The space of the terms of `variables` (input or output names of `base`) and, with
    /// `rule_weights`, of every rule's weight. Fails on an unknown name or when nothing is left
    /// to tune.
    pub fn new(
        base: &Engine,
        variables: &[String],
        rule_weights: bool,
    ) -> Result<SearchSpace, TuneError> {
        let mut groups = Vec::new();
        let mut dimensions = 0;
        for name in variables {
            let (range, terms) =
                variable(base, name).ok_or_else(|| TuneError::UnknownVariable {
                    engine: base.name().to_string(),
                    name: name.clone(),
                })?;
            let all_constant = terms
                .iter()
                .all(|t| matches!(t.shape, Shape::Constant { .. }));
            if all_constant {
                let mut distinct: Vec<f64> = terms.iter().flat_map(|t| t.shape.params()).collect();
                distinct.sort_by(f64::total_cmp);
                distinct.dedup();
                let members = terms
                    .iter()
                    .enumerate()
                    .map(|(i, t)| {
                        let slots = t
                            .shape
                            .params()
                            .iter()
                            .map(|v| Slot::Value(distinct.partition_point(|d| d < v)))
                            .collect();
                        (i, t.shape.kind(), slots, t.name.clone())
                    })
                    .collect();
                groups.push(Group {
                    variable: name.clone(),
                    range,
                    offset: dimensions,
                    values: distinct.len(),
                    terms: members,
                });
                dimensions += distinct.len() + 1;
                continue;
            }
            for (i, term) in terms.iter().enumerate() {
                let gaussian = matches!(term.shape, Shape::Gaussian { .. });
                // Searched as ordered places on the axis when its parameters all are (plus a
                // Gaussian's width, which has a coordinate of its own). Terms whose parameters
                // are widths, slopes, coefficients or (x, y) pairs (Bell, Sigmoid, Cosine,
                // Spike, Discrete, Linear, ...) stay as they are: moving them as places would
                // give shapes that mean something else.
                if !(term.shape.axis_places().all() || gaussian) {
                    continue;
                }
                let params = term.shape.params();
                let ordered: &[f64] = if gaussian { &params[..1] } else { &params };
                let mut distinct: Vec<f64> =
                    ordered.iter().copied().filter(|v| v.is_finite()).collect();
                distinct.sort_by(f64::total_cmp);
                distinct.dedup();
                let offset = dimensions;
                dimensions += distinct.len() + 1;
                let mut slots: Vec<Slot> = ordered
                    .iter()
                    .map(|&v| {
                        if v.is_finite() {
                            Slot::Value(distinct.partition_point(|d| *d < v))
                        } else {
                            Slot::Fixed(v)
                        }
                    })
                    .collect();
                if gaussian {
                    slots.push(Slot::Sigma(dimensions));
                    dimensions += 1;
                }
                groups.push(Group {
                    variable: name.clone(),
                    range,
                    offset,
                    values: distinct.len(),
                    terms: vec![(i, term.shape.kind(), slots, term.name.clone())],
                });
            }
        }
        let weights_offset = (rule_weights && !base.rules().is_empty()).then_some(dimensions);
        if weights_offset.is_some() {
            dimensions += base.rules().len();
        }
        if dimensions == 0 {
            return Err(TuneError::NothingToTune);
        }
        Ok(SearchSpace {
            base: base.clone(),
            groups,
            weights_offset,
            dimensions,
        })
    }

    /// The number of coordinates the optimiser works on.
    pub fn dimensions(&self) -> usize {
        self.dimensions
    }

    /// The engine the space was built on.
    pub fn base(&self) -> &Engine {
        &self.base
    }

    /// The group's values from its gap coordinates.
    fn values(group: &Group, z: &[f64]) -> Vec<f64> {
        let n = group.values;
        let gaps: Vec<f64> = (0..=n)
            .map(|j| {
                let zj = sanitize(z[group.offset + j]);
                if j == 0 || j == n {
                    zj.max(0.0)
                } else {
                    softplus(zj) + MIN_GAP
                }
            })
            .collect();
        let (lo, hi) = group.range;
        let total: f64 = gaps.iter().sum();
        if n == 1 && total == 0.0 {
            // Both outer gaps closed: the middle of the range.
            return vec![lo + 0.5 * (hi - lo)];
        }
        let mut cumulative = 0.0;
        gaps[..n]
            .iter()
            .map(|g| {
                cumulative += g;
                (lo + (hi - lo) * (cumulative / total)).clamp(lo, hi)
            })
            .collect()
    }

    /// The engine of vector `z` (length [`Self::dimensions`]; missing coordinates count as 0).
    /// Always valid by construction; the error is there only because the engine API checks.
    pub fn decode(&self, z: &[f64]) -> Result<Engine, TuneError> {
        let mut padded;
        let z = if z.len() < self.dimensions {
            padded = z.to_vec();
            padded.resize(self.dimensions, 0.0);
            &padded[..]
        } else {
            z
        };
        let mut engine = match self.weights_offset {
            Some(offset) => self.with_weights(&z[offset..offset + self.base.rules().len()])?,
            None => self.base.clone(),
        };
        for group in &self.groups {
            let values = Self::values(group, z);
            let (lo, hi) = group.range;
            for (index, kind, slots, name) in &group.terms {
                let params: Vec<f64> = slots
                    .iter()
                    .map(|slot| match *slot {
                        Slot::Value(i) => values[i],
                        Slot::Fixed(v) => v,
                        Slot::Sigma(at) => (hi - lo) * (softplus(sanitize(z[at])) + MIN_GAP) / 4.0,
                    })
                    .collect();
                let shape = Shape::from_kind(kind, &params).map_err(TuneError::CandidateTerm)?;
                engine = engine
                    .with_term(&group.variable, *index, Term::new(name.clone(), shape))
                    .map_err(TuneError::CandidateEngine)?;
            }
        }
        Ok(engine.with_integration(self.base.integration()))
    }

    /// The base engine with rule weights `clamp(z, 0, 1)`, rebuilt from its rule texts.
    fn with_weights(&self, z: &[f64]) -> Result<Engine, TuneError> {
        let rules = self
            .base
            .rules()
            .iter()
            .zip(z)
            .map(|(rule, &zr)| {
                let text = rule.to_string();
                let bare = if rule.weight() == 1.0 {
                    text.as_str()
                } else {
                    text.strip_suffix(&format!(" with {}", fmt_num(rule.weight())))
                        .unwrap_or(&text)
                };
                let weight = sanitize(zr).clamp(0.0, 1.0);
                if weight == 1.0 {
                    bare.to_string()
                } else {
                    format!("{bare} with {}", fmt_num(weight))
                }
            })
            .collect();
        Engine::build(EngineParts {
            name: self.base.name().to_string(),
            description: self.base.description().to_string(),
            inputs: self.base.inputs().to_vec(),
            outputs: self.base.outputs().to_vec(),
            block: self.base.rule_block().clone(),
            rules,
        })
        .map_err(TuneError::CandidateEngine)
    }

    /// A vector whose engine is the base engine (up to rounding; vertices outside their range
    /// are pulled onto it): the initial mean of the search.
    pub fn encode(&self) -> Vec<f64> {
        let mut z = vec![0.0; self.dimensions];
        for group in &self.groups {
            let (lo, hi) = group.range;
            let terms = variable(&self.base, &group.variable)
                .map(|(_, terms)| terms)
                .unwrap_or(&[]);
            let mut values = vec![f64::NAN; group.values];
            for (index, _, slots, _) in &group.terms {
                let params = terms[*index].shape.params();
                for (slot, &p) in slots.iter().zip(&params) {
                    match *slot {
                        Slot::Value(i) => values[i] = p.clamp(lo, hi),
                        Slot::Sigma(at) => {
                            let y = (4.0 * p / (hi - lo) - MIN_GAP).max(MIN_GAP);
                            z[at] = softplus_inverse(y).clamp(-Z_LIMIT, Z_LIMIT);
                        }
                        Slot::Fixed(_) => {}
                    }
                }
            }
            // Gaps in units where they add up to n + 1 (a mean gap of 1).
            let n = group.values;
            let scale = (n + 1) as f64 / (hi - lo);
            let mut previous = lo;
            for j in 0..=n {
                let next = if j == n { hi } else { values[j] };
                let gap = ((next - previous) * scale).max(0.0);
                z[group.offset + j] = if j == 0 || j == n {
                    gap.min(Z_LIMIT)
                } else {
                    softplus_inverse((gap - MIN_GAP).max(MIN_GAP)).clamp(-Z_LIMIT, Z_LIMIT)
                };
                previous = next;
            }
        }
        if let Some(offset) = self.weights_offset {
            for (k, rule) in self.base.rules().iter().enumerate() {
                z[offset + k] = rule.weight();
            }
        }
        z
    }

    /// One line per tuned item, for `--help`-like listings and the docs: `variable.term` or
    /// `rule weights`.
    pub fn describe(&self) -> Vec<String> {
        let mut lines: Vec<String> = self
            .groups
            .iter()
            .flat_map(|g| {
                g.terms
                    .iter()
                    .map(move |(_, kind, _, name)| format!("{}.{name} ({kind})", g.variable))
            })
            .collect();
        if self.weights_offset.is_some() {
            lines.push(format!("{} rule weights", self.base.rules().len()));
        }
        lines
    }
}
