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
pub use rule::{Consequent, Node, Rule, RuleError};
pub use terms::{AxisPlaces, Segment, Shape, ShapeError, TAIL_LEVEL, Term, fmt_num};
pub mod surface;
