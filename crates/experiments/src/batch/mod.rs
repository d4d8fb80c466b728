//! Many runs at once: scenarios × methods × seeds in parallel ([`runner`]) with optional per-run
//! randomisation ([`jitter`](mod@jitter)), what they write ([`output`]) and how a group of runs
//! is summarised ([`summary`]), the navigation suite over the generated families ([`suite`]),
//! and splitting a batch into shards for a cluster's job array and merging their files
//! ([`shard`]). The layouts come from [`crate::generate`], the shortest-path reference every
//! run is compared with from [`crate::shortest_path`]. See `docs/batch.md`.

pub mod jitter;
pub mod output;
pub mod runner;
pub mod shard;
pub mod suite;
pub mod summary;
mod table;

pub use jitter::{Jitter, Jittered};
pub use output::{CSV_COLUMNS, SummaryRow, summarize, summary_table, write_csv, write_json_lines};
pub use runner::{
    BatchConfig, BatchError, BatchReport, BatchScenario, collect_scenarios, run_batch,
};
pub use shard::{Shard, ShardManifest, WorkList, merge_shards};
pub use suite::{SuiteConfig, SuiteReport, SuiteRun, run_suite, suite_table, summarize_suite};
pub use summary::{RunStats, Statistic};
