//! Many runs at once: scenarios × methods × seeds in parallel with optional per-run
//! randomisation ([`jitter`](mod@jitter)), the random scenario generator
//! ([`generate`](mod@generate)) and its navigation families ([`families`]), the shortest-path reference every run is compared with
//! ([`shortest_path`](mod@shortest_path)), splitting a batch into shards for a cluster's job
//! array and merging their files ([`shard`]), and the throughput figures of `fuzzynav bench`
//! ([`throughput`], [`bench_scene`]).
//! See `docs/batch.md`.

pub mod bench_scene;
pub mod families;
pub mod generate;
pub mod jitter;
pub mod output;
pub mod runner;
pub mod shard;
pub mod shortest_path;
pub mod suite;
pub mod summary;
pub mod throughput;

pub use families::{Family, generate_family, generate_family_level};
pub use generate::{GenerateError, GeneratorParams, generate};
pub use jitter::{Jitter, Jittered};
pub use output::{CSV_COLUMNS, SummaryRow, summarize, summary_table, write_csv, write_json_lines};
pub use runner::{
    BatchConfig, BatchError, BatchReport, BatchScenario, collect_scenarios, run_batch,
};
pub use shard::{Shard, ShardManifest, WorkList, merge_shards};
pub use shortest_path::{
    ReferenceOptions, ShortestPath, optimal_length, scenario_shortest_path, shortest_path,
};
pub use suite::{SuiteConfig, SuiteReport, SuiteRun, run_suite, suite_table, summarize_suite};
pub use summary::{RunStats, Statistic};
pub use throughput::{Throughput, ThroughputError, scenario_throughput, throughput_table};
