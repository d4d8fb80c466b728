//! The engine: immutable controller definition, allocation-free evaluation, explanation.
//!
//! Split by concern: `definition.rs` (variables, defuzzifiers, rule block), `error.rs`,
//! `validate.rs` (the checks a definition passes), `evaluate.rs` (the hot path) and
//! `explain.rs` (one evaluation recorded for plotting).

mod definition;
mod error;
mod evaluate;
mod explain;
mod validate;

pub use definition::{
    Defuzzifier, EngineParts, InputVariable, Integration, OutputVariable, RuleBlock,
};
pub use error::EngineError;
pub use evaluate::{Outcome, Scratch};
pub use explain::{AggregatedSet, Explanation, OutputExplanation};
pub use validate::valid_name;

use super::fixed_rule::FixedRule;
use super::ops::{SNorm, TNorm};
use super::program::Program;
use super::rule::{Names, Rule, parse_rule};
use super::terms::{Segment, Shape, Term, segments};
use validate::{check_input_terms, check_outputs, check_rule_operators, check_variables};

/// A complete controller. Immutable: editing builds a new engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub(crate) name: String,
    pub(crate) description: String,
    pub(crate) inputs: Vec<InputVariable>,
    pub(crate) outputs: Vec<OutputVariable>,
    pub(crate) block: RuleBlock,
    pub(crate) rules: Vec<Rule>,
    pub(crate) integration: Integration,
    in_off: Vec<usize>,
    out_off: Vec<usize>,
    segs: Vec<Option<Vec<Segment>>>,
    out_rules: Vec<Vec<usize>>,
    pieces_cap: usize,
    pl_ok: Vec<bool>,
    has_linear: bool,
    sizes: [usize; 3],
    program: Program,
    /// Per output, the quadrature rule fixed at build time where its set allows one.
    fixed: Vec<Option<FixedRule>>,
}

/// Where each variable's terms sit in the flat per-term arrays of a [`Scratch`], with the output
/// terms' piecewise-linear segments and the room the exact envelope may need: computed once so
/// that an evaluation allocates nothing.
struct Layout {
    in_off: Vec<usize>,
    out_off: Vec<usize>,
    segs: Vec<Option<Vec<Segment>>>,
    pieces_cap: usize,
}

impl Layout {
    fn new(inputs: &[InputVariable], outputs: &[OutputVariable]) -> Self {
        let mut in_off = Vec::with_capacity(inputs.len());
        let mut n = 0;
        for v in inputs {
            in_off.push(n);
            n += v.terms.len();
        }
        let mut out_off = Vec::with_capacity(outputs.len());
        let mut segs = Vec::new();
        let mut pieces_cap = 0;
        let mut m = 0;
        for v in outputs {
            out_off.push(m);
            m += v.terms.len();
            let mut cap = 0;
            for t in &v.terms {
                let s = segments(&t.shape, v.range.0, v.range.1);
                cap += s.as_ref().map_or(0, Vec::len) * 2 + 2;
                segs.push(s);
            }
            pieces_cap = pieces_cap.max(cap * (v.terms.len() + 1));
        }
        Self {
            in_off,
            out_off,
            segs,
            pieces_cap,
        }
    }
}

/// For each output, the rules that conclude on it (each once, in rule order): what an
/// explanation of one output lists.
fn rules_per_output(rules: &[Rule], output_count: usize) -> Vec<Vec<usize>> {
    let mut out_rules = vec![Vec::new(); output_count];
    for (ri, r) in rules.iter().enumerate() {
        for c in &r.consequents {
            if !out_rules[c.output].contains(&ri) {
                out_rules[c.output].push(ri);
            }
        }
    }
    out_rules
}

/// Which outputs the exact envelope integrates: maximum aggregation of clipped or scaled
/// piecewise-linear terms under an integral defuzzifier.
fn piecewise_linear_outputs(
    outputs: &[OutputVariable],
    block: &RuleBlock,
    layout: &Layout,
) -> Vec<bool> {
    let clip_or_scale = matches!(
        block.implication,
        Some(TNorm::Minimum | TNorm::AlgebraicProduct)
    );
    outputs
        .iter()
        .enumerate()
        .map(|(o, v)| {
            v.aggregation == Some(SNorm::Maximum)
                && clip_or_scale
                && !v.defuzzifier.is_weighted()
                && (0..v.terms.len()).all(|t| layout.segs[layout.out_off[o] + t].is_some())
        })
        .collect()
}

/// Each input's and each output's name with its terms: what rule texts are parsed against and
/// rendered from.
fn term_lists<'a>(
    inputs: &'a [InputVariable],
    outputs: &'a [OutputVariable],
) -> [Vec<(&'a str, &'a [Term])>; 2] {
    [
        inputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect(),
        outputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect(),
    ]
}

/// The rules of `parts`, parsed against its variables; the first that fails names its index.
fn parse_rules(parts: &EngineParts) -> Result<Vec<Rule>, EngineError> {
    let [inputs, outputs] = term_lists(&parts.inputs, &parts.outputs);
    let names = Names {
        inputs: &inputs,
        outputs: &outputs,
    };
    parts
        .rules
        .iter()
        .enumerate()
        .map(|(index, text)| {
            parse_rule(text, &names).map_err(|error| EngineError::Rule { index, error })
        })
        .collect()
}

impl Engine {
    /// Validates and builds an engine from parts with textual rules.
    pub fn build(parts: EngineParts) -> Result<Engine, EngineError> {
        let rules = parse_rules(&parts)?;
        Engine::assemble(
            parts.name,
            parts.description,
            parts.inputs,
            parts.outputs,
            parts.block,
            rules,
            Integration::Exact,
        )
    }

    fn assemble(
        name: String,
        description: String,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        block: RuleBlock,
        rules: Vec<Rule>,
        integration: Integration,
    ) -> Result<Engine, EngineError> {
        check_variables(&inputs, &outputs)?;
        check_outputs(&inputs, &outputs, &block)?;
        check_input_terms(&inputs)?;
        check_rule_operators(&rules, &block)?;
        let layout = Layout::new(&inputs, &outputs);
        let out_rules = rules_per_output(&rules, outputs.len());
        let pl_ok = piecewise_linear_outputs(&outputs, &block, &layout);
        let has_linear = outputs.iter().any(|v| {
            v.terms
                .iter()
                .any(|t| matches!(t.shape, Shape::Linear { .. }))
        });
        let mut e = Engine {
            name,
            description,
            inputs,
            outputs,
            block,
            rules,
            integration,
            in_off: layout.in_off,
            out_off: layout.out_off,
            segs: layout.segs,
            out_rules,
            pieces_cap: layout.pieces_cap,
            pl_ok,
            has_linear,
            sizes: [0; 3],
            program: Program::default(),
            fixed: Vec::new(),
        };
        e.fixed = FixedRule::for_outputs(&e.outputs, e.block.implication);
        e.sizes = [
            e.inputs.iter().map(|v| v.terms.len()).sum(),
            e.outputs.iter().map(|v| v.terms.len()).sum(),
            e.rules.iter().map(|r| r.nodes.len()).max().unwrap_or(0),
        ];
        let outputs: Vec<_> = e
            .outputs
            .iter()
            .map(|v| {
                (
                    v.aggregation,
                    v.terms.iter().map(|t| t.shape.clone()).collect(),
                )
            })
            .collect();
        e.program = Program::compile(&e.rules, &e.in_off, &e.out_off, &outputs, e.sizes[0]);
        e.rerender();
        Ok(e)
    }

    fn rerender(&mut self) {
        let [ni, no] = term_lists(&self.inputs, &self.outputs);
        let texts: Vec<String> = self.rules.iter().map(|r| r.render(&ni, &no)).collect();
        for (r, t) in self.rules.iter_mut().zip(texts) {
            r.text = t;
        }
    }

    /// Engine name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Free-text description (FLL `description:`).
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }
    /// Inputs in evaluation order.
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }
    /// Outputs in evaluation order.
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }
    /// The rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }
    /// The rule block's operators.
    pub fn rule_block(&self) -> &RuleBlock {
        &self.block
    }
    /// Exact or sampled integration.
    pub fn integration(&self) -> Integration {
        self.integration
    }

    /// A copy of this engine that integrates as `integration` says (FLL does not store this).
    pub fn with_integration(&self, integration: Integration) -> Engine {
        let mut e = self.clone();
        e.integration = integration;
        e
    }

    /// A copy with term `term_idx` of variable `var` (input or output name) replaced.
    /// Validates the new term against the range; rule texts follow a renamed term.
    pub fn with_term(&self, var: &str, term_idx: usize, term: Term) -> Result<Engine, EngineError> {
        let mut inputs = self.inputs.clone();
        let mut outputs = self.outputs.clone();
        let slot = if let Some(i) = self.input_index(var) {
            inputs[i].terms.get_mut(term_idx)
        } else if let Some(o) = self.output_index(var) {
            outputs[o].terms.get_mut(term_idx)
        } else {
            None
        };
        match slot {
            Some(s) => *s = term,
            None => {
                return Err(EngineError::NoSuchTerm {
                    variable: var.to_owned(),
                    index: term_idx,
                });
            }
        }
        Engine::assemble(
            self.name.clone(),
            self.description.clone(),
            inputs,
            outputs,
            self.block.clone(),
            self.rules.clone(),
            self.integration,
        )
    }
}
