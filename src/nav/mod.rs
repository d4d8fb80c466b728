//! Navigation methods behind the [`crate::sim::Navigator`] trait: the paper's proposed method
//! (fuzzy behaviour control + virtual obstacle algorithm) and its baseline (fuzzy virtual
//! targets).

use serde::{Deserialize, Serialize};

/// Which navigation method drives the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Fuzzy behaviour control with the virtual obstacle algorithm (the paper's method).
    #[default]
    Proposed,
    /// The fuzzy virtual-targets method with random escape (the paper's reference [18]).
    Baseline,
}
