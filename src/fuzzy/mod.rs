//! Generic fuzzy inference. Knows nothing of robots.
//!
//! An [`Engine`] is an immutable controller definition (variables, terms, rules, operators),
//! usually imported from FLL ([`Engine::from_fll`]). [`Engine::evaluate`] runs it with a
//! reusable [`Scratch`] and allocates nothing; [`Engine::explain`] exposes memberships, rule
//! activations and the aggregated output set for plotting. Centroid, bisector and mean of
//! maximum are integrated exactly for piecewise-linear terms. See `docs/fuzzy-engine.md`.

mod edit;
mod engine;
mod fll;
mod integrate;
mod ops;
mod program;
mod rule;
mod shim_tmp;
mod term;

pub use engine::{
    AggregatedSet, Defuzzifier, Engine, EngineError, EngineParts, Explanation, InputVariable,
    Integration, Outcome, OutputExplanation, OutputVariable, RuleBlock, Scratch, valid_name,
};
pub use fll::FllError;
pub use ops::{SNorm, TNorm};
pub use rule::{Consequent, Node, Rule, RuleError};
pub use term::{Segment, Shape, Term, fmt_num};
