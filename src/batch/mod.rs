//! Many runs at once: scenarios × methods × seeds in parallel with optional per-run
//! randomisation ([`jitter`]), the random scenario generator ([`generate`]), the shortest-path
//! reference every run is compared with ([`shortest_path`]), and the throughput figures of
//! `fuzzynav bench`. See `docs/batch.md`.

pub mod generate;
pub mod jitter;
pub mod shortest_path;

pub use generate::{GenerateError, GeneratorParams, generate};
pub use jitter::{Jitter, Jittered};
pub use shortest_path::{
    ReferenceOptions, ShortestPath, optimal_length, scenario_shortest_path, shortest_path,
};
