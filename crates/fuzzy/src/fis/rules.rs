//! `.fis` rule lines (`1 -2 0, 1 (0.5) : 1`) read into FLL rule text, and flat rule trees
//! written back as antecedent indices.

use std::fmt::Write as _;

use super::super::engine::{InputVariable, OutputVariable};
use super::super::hedge::Hedge;
use super::super::rule::Node;
use super::super::terms::fmt_num;
use super::read::parse_f64;
use super::{FisError, err};

/// Why a rule has no `.fis` form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum FisRuleError {
    /// A hedge other than `not` (`.fis` indices only carry a sign).
    #[error("hedges other than 'not' have no .fis form")]
    Hedges,
    /// One input named twice (`.fis` has one index per input).
    #[error("an input appears twice")]
    InputTwice,
    /// Both connectives in one rule.
    #[error("mixes 'and' and 'or' (.fis rules use one connective)")]
    MixedConnectives,
}

/// Collects a flat `and` / `or` tree into `.fis` antecedent indices (negative for `not`).
pub(super) fn flat(
    nodes: &[Node],
    idx: usize,
    or: &mut Option<bool>,
    ante: &mut [i64],
) -> Result<(), FisRuleError> {
    match nodes[idx] {
        Node::Is(p) => {
            let negated = match p.hedges.as_slice() {
                [] => false,
                [Hedge::Not] => true,
                _ => return Err(FisRuleError::Hedges),
            };
            if ante[p.input] != 0 {
                return Err(FisRuleError::InputTwice);
            }
            let k = p.term as i64 + 1;
            ante[p.input] = if negated { -k } else { k };
            Ok(())
        }
        Node::And(l, r) | Node::Or(l, r) => {
            let this = matches!(nodes[idx], Node::Or(..));
            if or.is_some_and(|o| o != this) {
                return Err(FisRuleError::MixedConnectives);
            }
            *or = Some(this);
            flat(nodes, l, or, ante)?;
            flat(nodes, r, or, ante)
        }
    }
}

/// `1 -2 0, 1 (0.5) : 1` into FLL rule text.
pub(super) fn rule_text(
    text: &str,
    line: usize,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<String, FisError> {
    let bad = |m: String| err(line, "rule", m);
    let (left, connective) = text
        .rsplit_once(':')
        .ok_or_else(|| bad("expected ': 1' (and) or ': 2' (or) at the end".into()))?;
    let or = match connective.trim() {
        "1" => false,
        "2" => true,
        c => {
            return Err(bad(format!(
                "connective must be 1 (and) or 2 (or), got '{c}'"
            )));
        }
    };
    let (left, weight) = match left.split_once('(') {
        Some((l, w)) => {
            let w = w
                .trim()
                .strip_suffix(')')
                .ok_or_else(|| bad("unclosed '(' of the weight".into()))?;
            (l, w.trim())
        }
        None => (left, "1"),
    };
    let weight = parse_f64(weight)
        .filter(|w| (0.0..=1.0).contains(w))
        .ok_or_else(|| bad(format!("weight must be a number in [0, 1], got '{weight}'")))?;
    let (ante, cons) = left
        .split_once(',')
        .ok_or_else(|| bad("expected ',' between inputs and outputs".into()))?;
    let index = |w: &str| -> Result<i64, FisError> {
        let v = parse_f64(w).ok_or_else(|| bad(format!("'{w}' is not an index")))?;
        if v.fract() != 0.0 || v.abs() > 1e9 {
            return Err(bad(format!(
                "'{w}' is not a whole index (hedges in .fis rules are not supported)"
            )));
        }
        Ok(v as i64)
    };
    let a: Vec<i64> = ante
        .split_whitespace()
        .map(index)
        .collect::<Result<_, _>>()?;
    let c: Vec<i64> = cons
        .split_whitespace()
        .map(index)
        .collect::<Result<_, _>>()?;
    if a.len() != inputs.len() || c.len() != outputs.len() {
        return Err(bad(format!(
            "expected {} input and {} output indices, got {} and {}",
            inputs.len(),
            outputs.len(),
            a.len(),
            c.len()
        )));
    }
    let mut props = Vec::new();
    for (v, &k) in inputs.iter().zip(&a) {
        if k == 0 {
            continue;
        }
        let t = v
            .terms
            .get(k.unsigned_abs() as usize - 1)
            .ok_or_else(|| bad(format!("input '{}' has no MF{}", v.name, k.abs())))?;
        let not = if k < 0 { "not " } else { "" };
        props.push(format!("{} is {not}{}", v.name, t.name));
    }
    if props.is_empty() {
        return Err(bad("a rule needs at least one input index".into()));
    }
    let mut conclusions = Vec::new();
    for (v, &k) in outputs.iter().zip(&c) {
        if k == 0 {
            continue;
        }
        if k < 0 {
            return Err(bad(format!(
                "'not' in the consequent of '{}' is not supported",
                v.name
            )));
        }
        let t = v
            .terms
            .get(k as usize - 1)
            .ok_or_else(|| bad(format!("output '{}' has no MF{k}", v.name)))?;
        conclusions.push(format!("{} is {}", v.name, t.name));
    }
    if conclusions.is_empty() {
        return Err(bad("a rule needs at least one output index".into()));
    }
    let mut s = format!(
        "if {} then {}",
        props.join(if or { " or " } else { " and " }),
        conclusions.join(" and ")
    );
    if weight != 1.0 {
        let _ = write!(s, " with {}", fmt_num(weight));
    }
    Ok(s)
}
