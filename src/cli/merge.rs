//! `fuzzynav merge SHARDS... -o FILE`: joins the CSV or JSON Lines files of every shard of one
//! `batch --shard K/N` (or `suite --shard K/N`) into the rows, in the order, of the unsharded
//! run; refuses incomplete, repeated or mixed shard sets.

use std::path::PathBuf;

use anyhow::Context;

use crate::batch::shard::merge_shards;

/// Arguments of `fuzzynav merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// Every shard's output file (all CSV or all JSON Lines), each with its `FILE.shard.json`
    /// manifest beside it, in any order.
    #[arg(required = true, value_name = "SHARD_FILE")]
    pub shards: Vec<PathBuf>,
    /// The merged file (written atomically).
    #[arg(short, long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &MergeArgs) -> anyhow::Result<()> {
    if let Some(same) = args.shards.iter().find(|p| **p == args.out) {
        anyhow::bail!(
            "the output {} is one of the shards; write the merged file elsewhere",
            same.display()
        );
    }
    let merged = merge_shards(&args.shards)?;
    super::batch::save(&args.out, &merged.bytes).context("writing the merged rows")?;
    let skipped = merged.work_runs.saturating_sub(merged.rows);
    super::print_out(&format!(
        "{} shards of a {} run merged: {} rows ({}) in {}{}\n",
        merged.shards,
        merged.command,
        merged.rows,
        merged.output,
        args.out.display(),
        if skipped > 0 {
            format!("; {skipped} runs of the work list skipped for their layout")
        } else {
            String::new()
        }
    ))?;
    Ok(())
}
