//! The rule base flattened for the hot loop: conjunction chains as flat literal lists, and the
//! consequents as ready indices into the aggregation table.
//!
//! Nearly every controller rule is `a is X and b is Y and ...`. Walking its antecedent tree node
//! by node costs a branch per node and a store per value; a flat chain is a fold that can stop at
//! the first literal that is zero, which in a fuzzy partition is most of them (an input sits in
//! at most two terms of a ruler partition, so most rules do not fire). Stopping early gives the
//! same activation bit for bit: the activation is clamped at 0 and every norm of a zero is zero
//! or below. Rules of any other shape keep the tree walk.

use std::ops::Range;

use super::hedge::Hedges;
use super::ops::SNorm;
use super::rule::{Node, Rule};
use super::terms::Shape;

/// One literal of a conjunction chain: a membership index and its hedges. Plain and `not`
/// literals (all the bundled controllers use) are told by two flags, so the hot loop does
/// exactly what it did before hedges existed; other hedge lists take the general path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Literal {
    /// Index into the flat membership table.
    pub memb: usize,
    /// The input variable (for `not` of a missing input, which fires nothing).
    pub input: usize,
    /// `is not`.
    pub negated: bool,
    /// Hedges other than a single `not`: `hedges` applies.
    pub hedged: bool,
    /// The hedges, read only when `hedged`.
    pub hedges: Hedges,
}

/// One consequent, resolved: where its activation is aggregated, and with what.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Target {
    /// Index into the flat per-output-term activation table.
    pub term_act: usize,
    /// The output variable.
    pub output: usize,
    /// The output's aggregation (`none` aggregates like `Maximum` in the table).
    pub aggregation: SNorm,
    /// The term's value when it is a `Constant` (weighted-average numerator), else `None`.
    pub constant: Option<f64>,
    /// Whether the term is a Takagi–Sugeno `Linear` term (its value is in the scratch).
    pub linear: bool,
}

/// One rule, compiled.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RuleProgram {
    /// The rule weight.
    pub weight: f64,
    /// The literals of a pure conjunction chain, or `None` for an antecedent of another shape.
    pub chain: Option<Range<usize>>,
    /// The rule's consequents in [`Program::targets`].
    pub targets: Range<usize>,
}

/// The whole rule base, compiled once when the engine is built.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Program {
    pub rules: Vec<RuleProgram>,
    pub literals: Vec<Literal>,
    pub targets: Vec<Target>,
}

impl Program {
    /// Compiles `rules`; `in_off`/`out_off` give each variable's first index in the flat
    /// membership and activation tables, `outputs` each output's aggregation and terms.
    pub fn compile(
        rules: &[Rule],
        in_off: &[usize],
        out_off: &[usize],
        outputs: &[(Option<SNorm>, Vec<Shape>)],
        n_memb: usize,
    ) -> Program {
        let mut p = Program::default();
        for r in rules {
            let start = p.literals.len();
            // A chain reads every literal's membership slot, so each must exist (`x is any`
            // points at its input's first slot, which an input without terms does not have).
            let chain = if push_chain(r.nodes(), in_off, &mut p.literals)
                && p.literals[start..].iter().all(|l| l.memb < n_memb)
            {
                Some(start..p.literals.len())
            } else {
                p.literals.truncate(start);
                None
            };
            let first = p.targets.len();
            for c in r.consequents() {
                let (aggregation, shapes) = &outputs[c.output];
                p.targets.push(Target {
                    term_act: out_off[c.output] + c.term,
                    output: c.output,
                    aggregation: aggregation.unwrap_or(SNorm::Maximum),
                    constant: match shapes[c.term] {
                        Shape::Constant { value } => Some(value),
                        _ => None,
                    },
                    linear: matches!(shapes[c.term], Shape::Linear { .. }),
                });
            }
            p.rules.push(RuleProgram {
                weight: r.weight(),
                chain,
                targets: first..p.targets.len(),
            });
        }
        p
    }
}

/// Appends the literals of `nodes` if it is a left-deep chain of `and`s (the parser's shape for
/// `a and b and c`: `a, b, And(0, 1), c, And(2, 3)`) or a single literal; `false` otherwise.
fn push_chain(nodes: &[Node], in_off: &[usize], out: &mut Vec<Literal>) -> bool {
    let literal = |n: &Node| match *n {
        Node::Is(p) => Some(Literal {
            memb: in_off[p.input] + p.term,
            input: p.input,
            negated: p.hedges == Hedges::NOT,
            hedged: !p.hedges.is_empty() && p.hedges != Hedges::NOT,
            hedges: p.hedges,
        }),
        _ => None,
    };
    let literal = |k: usize| literal(&nodes[k]);
    if nodes.is_empty() {
        return false;
    }
    let Some(first) = literal(0) else {
        return false;
    };
    out.push(first);
    let mut acc = 0;
    let mut i = 1;
    while i < nodes.len() {
        let (Some(lit), Some(&Node::And(l, r))) = (literal(i), nodes.get(i + 1)) else {
            return false;
        };
        if l != acc || r != i {
            return false;
        }
        out.push(lit);
        acc = i + 1;
        i += 2;
    }
    true
}
