//! The checks an engine definition passes before it is built: names, ranges, term shapes,
//! output kinds and rule operators, each refusing with the part it is about.

use super::super::rule::{Rule, RuleError};
use super::super::terms::Shape;
use super::{Defuzzifier, EngineError, InputVariable, OutputVariable, RuleBlock};

/// Checks `[A-Za-z_][A-Za-z0-9_]*`.
pub fn valid_name(s: &str) -> bool {
    let mut ch = s.chars();
    matches!(ch.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Names, ranges and term shapes of every variable, inputs first: an engine whose variables a
/// rule cannot name unambiguously, or whose terms do not fit their range, is refused here with
/// the variable and term it is about.
pub(super) fn check_variables(
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<(), EngineError> {
    let mut seen: Vec<&str> = Vec::new();
    let all = inputs
        .iter()
        .map(|v| (false, &v.name, v.range, &v.terms))
        .chain(outputs.iter().map(|v| (true, &v.name, v.range, &v.terms)));
    let mut counts = [0usize; 2];
    for (output, vname, range, terms) in all {
        let index = counts[usize::from(output)];
        counts[usize::from(output)] += 1;
        let verr = |message: String| EngineError::Variable {
            output,
            index,
            name: vname.clone(),
            message,
        };
        if !valid_name(vname) {
            return Err(verr("name must match [A-Za-z_][A-Za-z0-9_]*".into()));
        }
        if seen.contains(&vname.as_str()) {
            return Err(verr("duplicate variable name".into()));
        }
        seen.push(vname);
        if !(range.0.is_finite() && range.1.is_finite() && range.0 < range.1) {
            return Err(verr(format!(
                "range must be finite with minimum < maximum, got {} {}",
                range.0, range.1
            )));
        }
        for (ti, t) in terms.iter().enumerate() {
            let terr = |message: String| EngineError::Term {
                output,
                index,
                term_index: ti,
                variable: vname.clone(),
                term: t.name.clone(),
                message,
            };
            if !valid_name(&t.name) {
                return Err(terr("name must match [A-Za-z_][A-Za-z0-9_]*".into()));
            }
            if terms[..ti].iter().any(|o| o.name == t.name) {
                return Err(terr("duplicate term name".into()));
            }
            t.shape.validate(range).map_err(|e| terr(e.to_string()))?;
        }
    }
    Ok(())
}

/// Whether each output's terms and operators suit its defuzzifier: weighted outputs take
/// Constant or Linear terms, integral ones need an aggregation and an implication and take
/// neither.
pub(super) fn check_outputs(
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
    block: &RuleBlock,
) -> Result<(), EngineError> {
    for (index, o) in outputs.iter().enumerate() {
        let oerr = |message: &str| EngineError::Variable {
            output: true,
            index,
            name: o.name.clone(),
            message: message.into(),
        };
        if o.terms.is_empty() {
            return Err(oerr("an output needs at least one term"));
        }
        match o.defuzzifier {
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
                check_weighted_terms(inputs.len(), index, o)?;
            }
            d => {
                if o.aggregation.is_none() {
                    return Err(oerr("integral defuzzifiers need an aggregation (not none)"));
                }
                if block.implication.is_none() {
                    return Err(oerr(
                        "integral defuzzifiers need the rule block's implication",
                    ));
                }
                if d.resolution().is_some_and(|r| r == 0) {
                    return Err(oerr("defuzzifier resolution must be positive"));
                }
                if o.terms
                    .iter()
                    .any(|t| matches!(t.shape, Shape::Constant { .. } | Shape::Linear { .. }))
                {
                    return Err(oerr(
                        "Constant and Linear terms are only allowed with WeightedAverage or WeightedSum outputs",
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The terms of a Takagi–Sugeno output (the `index`-th): constants, or linear functions with one
/// coefficient per input (`input_count`) and an optional constant.
fn check_weighted_terms(
    input_count: usize,
    index: usize,
    o: &OutputVariable,
) -> Result<(), EngineError> {
    for (ti, t) in o.terms.iter().enumerate() {
        let terr = |message: String| EngineError::Term {
            output: true,
            index,
            term_index: ti,
            variable: o.name.clone(),
            term: t.name.clone(),
            message,
        };
        match &t.shape {
            Shape::Constant { .. } => {}
            Shape::Linear { coefficients } => {
                let n = input_count;
                if coefficients.len() != n && coefficients.len() != n + 1 {
                    return Err(terr(format!(
                        "Linear needs one coefficient per input ({n}) and optionally a constant, got {}",
                        coefficients.len()
                    )));
                }
            }
            _ => {
                return Err(terr(format!(
                    "{} outputs need Constant or Linear terms",
                    o.defuzzifier.name()
                )));
            }
        }
    }
    Ok(())
}

/// Linear terms are functions of the inputs, so no input can have one.
pub(super) fn check_input_terms(inputs: &[InputVariable]) -> Result<(), EngineError> {
    for (index, v) in inputs.iter().enumerate() {
        if let Some((ti, t)) = v
            .terms
            .iter()
            .enumerate()
            .find(|(_, t)| matches!(t.shape, Shape::Linear { .. }))
        {
            return Err(EngineError::Term {
                output: false,
                index,
                term_index: ti,
                variable: v.name.clone(),
                term: t.name.clone(),
                message: "Linear terms belong to Takagi-Sugeno outputs, not inputs".into(),
            });
        }
    }
    Ok(())
}

/// A rule that says `and` or `or` needs the rule block's norm for it; the error points at the
/// word in the rule's text.
pub(super) fn check_rule_operators(rules: &[Rule], block: &RuleBlock) -> Result<(), EngineError> {
    for (index, r) in rules.iter().enumerate() {
        let (and, or) = r.uses();
        let bad = if and && block.conjunction.is_none() {
            Some(("and", "conjunction"))
        } else if or && block.disjunction.is_none() {
            Some(("or", "disjunction"))
        } else {
            None
        };
        if let Some((word, op)) = bad {
            let column = r.text.find(&format!(" {word} ")).map_or(1, |b| b + 2);
            return Err(EngineError::Rule {
                index,
                error: RuleError {
                    word: word.into(),
                    column,
                    message: format!("rule uses '{word}' but the rule block's {op} is none"),
                },
            });
        }
    }
    Ok(())
}
