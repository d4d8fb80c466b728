//! Whole-controller edits: the designer panel adds, removes and renames terms, changes a
//! variable's range and rewrites rules, and the tuner rebuilds engines from parameter
//! vectors. Every edit goes through [`Engine::build`], so an edited engine is validated
//! exactly as an imported one is; an engine stays immutable and each edit returns a copy.

use super::engine::{Engine, EngineError, EngineParts};
use super::terms::{Shape, Term};

impl Engine {
    /// The engine as parts with textual rules: what the FLL importer would collect for it,
    /// so any edit can be expressed on the parts and rebuilt with [`Engine::rebuilt`].
    pub fn to_parts(&self) -> EngineParts {
        EngineParts {
            name: self.name.clone(),
            description: self.description.clone(),
            inputs: self.inputs.clone(),
            outputs: self.outputs.clone(),
            block: self.block.clone(),
            rules: self.rules.iter().map(|r| r.to_string()).collect(),
        }
    }

    /// Builds `parts` and keeps this engine's integration mode, which FLL does not store and
    /// an edit must not silently change.
    pub fn rebuilt(&self, parts: EngineParts) -> Result<Engine, EngineError> {
        Ok(Engine::build(parts)?.with_integration(self.integration))
    }

    /// A copy with `rules` (rule texts, in order) instead of the current rules. A rule that
    /// does not parse is refused as [`EngineError::Rule`] with its index and the column of
    /// the word that is wrong.
    pub fn with_rules(&self, rules: Vec<String>) -> Result<Engine, EngineError> {
        let mut parts = self.to_parts();
        parts.rules = rules;
        self.rebuilt(parts)
    }

    /// A copy with `term` appended to variable `var` (input or output).
    pub fn with_term_added(&self, var: &str, term: Term) -> Result<Engine, EngineError> {
        let mut parts = self.to_parts();
        terms_of(&mut parts, var)?.push(term);
        self.rebuilt(parts)
    }

    /// A copy without term `index` of `var`. A term that a rule still names is refused with
    /// the rule's number and text: dropping the rule silently would change the controller
    /// in a way the user did not ask for.
    pub fn with_term_removed(&self, var: &str, index: usize) -> Result<Engine, EngineError> {
        let mut parts = self.to_parts();
        let terms = terms_of(&mut parts, var)?;
        if index >= terms.len() {
            return Err(EngineError::NoSuchTerm {
                variable: var.to_owned(),
                index,
            });
        }
        let removed = terms.remove(index);
        match self.rebuilt(parts.clone()) {
            Err(EngineError::Rule { index: rule, .. }) => Err(EngineError::TermInUse {
                variable: var.to_owned(),
                term: removed.name,
                rule: rule + 1,
                text: parts.rules[rule].clone(),
            }),
            other => other,
        }
    }

    /// A copy with variable `var`'s range set to `range`. Its terms are validated against
    /// the new range as on import (a term may not lie wholly outside it).
    pub fn with_range(&self, var: &str, range: (f64, f64)) -> Result<Engine, EngineError> {
        let mut parts = self.to_parts();
        if let Some(v) = parts.inputs.iter_mut().find(|v| v.name == var) {
            v.range = range;
        } else if let Some(v) = parts.outputs.iter_mut().find(|v| v.name == var) {
            v.range = range;
        } else {
            return Err(EngineError::NoSuchVariable {
                variable: var.to_owned(),
            });
        }
        self.rebuilt(parts)
    }

    /// A name for a new term of `var` that no term of it has yet (`term1`, `term2`, ...).
    pub fn fresh_term_name(&self, var: &str) -> String {
        let taken: Vec<&str> = self
            .inputs
            .iter()
            .filter(|v| v.name == var)
            .flat_map(|v| v.terms.iter())
            .chain(
                self.outputs
                    .iter()
                    .filter(|v| v.name == var)
                    .flat_map(|v| v.terms.iter()),
            )
            .map(|t| t.name.as_str())
            .collect();
        (1..)
            .map(|k| format!("term{k}"))
            .find(|n| !taken.contains(&n.as_str()))
            .unwrap_or_else(|| "term".to_owned())
    }

    /// A term to add to `var`: a triangle over the middle third of its range, or for a
    /// weighted-average output (whose terms are singletons) a constant at its centre.
    pub fn new_term_for(&self, var: &str) -> Option<Term> {
        let name = self.fresh_term_name(var);
        if let Some(v) = self.inputs.iter().find(|v| v.name == var) {
            let (lo, hi) = v.range;
            let w = (hi - lo) / 3.0;
            return Some(Term::new(
                name,
                Shape::Triangle {
                    a: lo + w,
                    b: lo + 1.5 * w,
                    c: hi - w,
                },
            ));
        }
        let v = self.outputs.iter().find(|v| v.name == var)?;
        let (lo, hi) = v.range;
        let shape = if v.defuzzifier.resolution().is_none() {
            Shape::Constant {
                value: 0.5 * (lo + hi),
            }
        } else {
            let w = (hi - lo) / 3.0;
            Shape::Triangle {
                a: lo + w,
                b: lo + 1.5 * w,
                c: hi - w,
            }
        };
        Some(Term::new(name, shape))
    }
}

/// The term list of variable `var` among the parts.
fn terms_of<'a>(parts: &'a mut EngineParts, var: &str) -> Result<&'a mut Vec<Term>, EngineError> {
    if let Some(v) = parts.inputs.iter_mut().find(|v| v.name == var) {
        return Ok(&mut v.terms);
    }
    if let Some(v) = parts.outputs.iter_mut().find(|v| v.name == var) {
        return Ok(&mut v.terms);
    }
    Err(EngineError::NoSuchVariable {
        variable: var.to_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        use crate::test_support::{input, output};
        crate::test_support::engine(
            "e",
            &[
                input(
                    "x",
                    "0 1",
                    &["low Triangle 0 0 0.5", "high Triangle 0.5 1 1"],
                ),
                output(
                    "y",
                    "Centroid 100",
                    &["small Triangle 0 0 0.5", "big Triangle 0.5 1 1"],
                ),
            ],
            &["if x is low then y is small", "if x is high then y is big"],
        )
    }

    #[test]
    fn to_parts_rebuilds_the_same_engine() {
        let e = engine();
        let again = e.rebuilt(e.to_parts()).unwrap();
        assert_eq!(again.to_fll(), e.to_fll());
    }

    #[test]
    fn a_removed_term_that_a_rule_uses_is_refused_naming_the_rule() {
        let e = engine();
        let err = e.with_term_removed("x", 1).unwrap_err().to_string();
        assert!(err.contains("rule 2") && err.contains("'high'"), "{err}");
        let e = e
            .with_rules(vec!["if x is low then y is small".into()])
            .unwrap();
        let fewer = e.with_term_removed("x", 1).unwrap();
        assert_eq!(fewer.inputs()[0].terms().len(), 1);
    }

    #[test]
    fn an_invalid_rule_is_refused_with_its_index_and_column() {
        let e = engine();
        let err = e
            .with_rules(vec![
                "if x is low then y is small".into(),
                "if x is medium then y is big".into(),
            ])
            .unwrap_err();
        match err {
            EngineError::Rule { index, error } => {
                assert_eq!(index, 1);
                assert_eq!(error.word, "medium");
                assert_eq!(error.column, 9);
            }
            other => panic!("expected a rule error, got {other}"),
        }
    }

    #[test]
    fn an_added_term_gets_a_fresh_name_and_fits_the_range() {
        let e = engine();
        let t = e.new_term_for("x").unwrap();
        assert_eq!(t.name, "term1");
        let more = e.with_term_added("x", t).unwrap();
        assert_eq!(more.inputs()[0].terms().len(), 3);
        assert_eq!(more.fresh_term_name("x"), "term2");
    }

    #[test]
    fn a_range_that_leaves_a_term_outside_is_refused() {
        let e = engine();
        assert!(e.with_range("x", (0.0, 2.0)).is_ok());
        assert!(e.with_range("x", (0.6, 1.0)).is_err());
        assert!(e.with_range("nope", (0.0, 1.0)).is_err());
    }
}
