//! Generic fuzzy inference. Knows nothing of robots.
//!
//! An [`Engine`] is an immutable controller definition (variables, terms, rules, operators),
//! usually imported from FLL ([`Engine::from_fll`]). [`Engine::evaluate`] runs it with a
//! reusable [`Scratch`] and allocates nothing; [`Engine::explain`] exposes memberships, rule
//! activations and the aggregated output set for plotting. Centroid, bisector and mean of
//! maximum are integrated exactly for piecewise-linear terms; centroid and bisector of curved
//! sets by closed forms and adaptive Gauss–Kronrod quadrature (`quadrature.rs`); smallest,
//! mean and largest of maximum of any set by a derivative search (`maximum.rs`).
//! `Integration::Fuzzylite` reproduces fuzzylite 6's arithmetic instead. See
//! `docs/fuzzy-engine.md`.

mod edit;
mod engine;
mod fis;
mod fixed_rule;
mod fll;
mod hedge;
mod integrate;
mod maximum;
mod ops;
mod program;
mod quadrature;
mod rule;
mod terms;

pub use engine::{
    AggregatedSet, Defuzzifier, Engine, EngineError, EngineParts, Explanation, InputVariable,
    Integration, Outcome, OutputExplanation, OutputVariable, RuleBlock, Scratch, valid_name,
};
pub use fis::{FIS_RESOLUTION, FisError, FisExportError, FisRuleError};
pub use fll::FllError;
pub use hedge::{HEDGES, Hedge, Hedges, MAX_HEDGES};
pub use ops::{SNORMS, SNorm, TNORMS, TNorm};
pub use rule::{Consequent, Node, Proposition, Rule, RuleError};
pub use terms::{
    AxisPlaces, PiCorners, Segment, Shape, ShapeError, TAIL_LEVEL, Term, TwoGaussians,
    TwoLogistics, fmt_num,
};
pub mod surface;

/// Helpers shared by the unit tests of several modules.
#[cfg(test)]
pub(crate) mod test_support {
    use crate::Engine;

    /// Builds a test engine called `name` from its variables (FLL blocks, see [`input`] and
    /// [`output`]) and rule texts under the one rule block the unit tests use (minimum /
    /// maximum / minimum, general activation), so that block is spelt in one place rather
    /// than in every fixture.
    pub(crate) fn engine(name: &str, variables: &[String], rules: &[&str]) -> Engine {
        let mut fll = format!(
            "Engine: {name}\n{}RuleBlock:\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n  implication: Minimum\n  activation: General\n",
            variables.concat()
        );
        for rule in rules {
            fll.push_str("  rule: ");
            fll.push_str(rule);
            fll.push('\n');
        }
        Engine::from_fll(&fll).expect("test engine")
    }

    /// An enabled input variable's FLL block: its range (`"0 1"`) and one `term:` line per
    /// term (`"low Ramp 1 0"`).
    pub(crate) fn input(name: &str, range: &str, terms: &[&str]) -> String {
        format!(
            "InputVariable: {name}\n  enabled: true\n  range: {range}\n{}",
            term_lines(terms)
        )
    }

    /// An enabled output variable's FLL block on `0 1`, aggregated by maximum, with no
    /// default (`nan`): every output of the unit tests but for its defuzzifier and terms.
    pub(crate) fn output(name: &str, defuzzifier: &str, terms: &[&str]) -> String {
        format!(
            "OutputVariable: {name}\n  enabled: true\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: {defuzzifier}\n  default: nan\n{}",
            term_lines(terms)
        )
    }

    fn term_lines(terms: &[&str]) -> String {
        terms.iter().map(|t| format!("  term: {t}\n")).collect()
    }
}
