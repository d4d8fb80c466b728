//! Automatic tuning of a controller: CMA-ES over the terms of chosen variables (and the rule
//! weights) of the behaviour, motion or virtual-targets controller, scored on a training set of
//! runs (scenario files or generated families × seeds), checked on a disjoint validation set,
//! checkpointed every generation and resumable to the same result. `fuzzynav tune` and the
//! window's Tune panel are front ends. See `docs/tuning.md`.
//!
//! Layering: uses `fuzzy`, `nav`, `sim`, `experiment` and `batch`; knows nothing of the window
//! or the renderer. Candidate engines are built only through the fuzzy engine's public API
//! (`Engine::with_term`, `Engine::build`).

pub mod cases;
pub mod report;
pub mod search;
pub mod space;

pub use cases::{
    Case, CaseResult, ScoreWeights, SetScore, cases_from_families, cases_from_scenarios, score_set,
};
pub use report::generations_csv;
pub use search::{
    Checkpoint, GenerationRow, Observer, Pick, Quiet, TuneConfig, TuneProblem, TuneResult, tune,
};
pub use space::SearchSpace;

/// Why a tuning could not run or finish.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// A variable to tune is not in the controller.
    #[error("controller '{engine}' has no variable named '{name}'")]
    UnknownVariable {
        /// The controller's name.
        engine: String,
        /// The name asked for.
        name: String,
    },
    /// No variable and no rule weight was chosen.
    #[error("nothing to tune: name variables (--vars) or add --rule-weights")]
    NothingToTune,
    /// The configuration cannot be used.
    #[error("{0}")]
    Invalid(String),
    /// A run could not be built with a candidate (a controller lacking a variable).
    #[error(transparent)]
    Bind(#[from] fuzzynav_nav::BindError),
    /// The checkpoint cannot be read or belongs to another search.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// The checkpoint could not be written.
    #[error("writing the checkpoint")]
    Write(#[from] fuzzynav_files::WriteError),
    /// The observer asked to stop.
    #[error("cancelled")]
    Cancelled,
    /// A candidate's term did not build; the search space makes this impossible, so it is a
    /// defect worth reporting.
    #[error("internal error (please report): a candidate term does not build")]
    CandidateTerm(#[source] fuzzynav_fuzzy::ShapeError),
    /// A candidate engine did not build; as impossible as [`TuneError::CandidateTerm`].
    #[error("internal error (please report): a candidate engine does not build")]
    CandidateEngine(#[source] fuzzynav_fuzzy::EngineError),
    /// CMA-ES ended a generation without a best candidate.
    #[error("internal error (please report): CMA-ES gave no best candidate")]
    NoBestCandidate,
    /// The search ended before a generation ran.
    #[error("internal error (please report): no generation ran")]
    NoGeneration,
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_files::WriteError;

    /// A wrapped write failure names each step once: the cause is in `source()` only, so the
    /// chain printers (`fuzzynav_files::error_chain`, anyhow's `{:#}`) show it exactly once.
    #[test]
    fn chain_shows_the_cause_once() {
        let error = TuneError::Write(WriteError {
            action: "cannot replace",
            source: std::io::Error::other("disk full"),
        });
        let chain = fuzzynav_files::error_chain(&error);
        assert_eq!(chain, "writing the checkpoint: cannot replace: disk full");
        assert_eq!(chain.matches("disk full").count(), 1);
        let anyhow = format!("{:#}", anyhow::Error::new(error));
        assert_eq!(anyhow.matches("disk full").count(), 1, "{anyhow}");
    }
}
