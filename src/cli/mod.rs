//! Command line.
//!
//! TEMPORARY wiring from the sim worktree so that `fuzzynav bench` runs here; the lead's
//! top-level CLI (with `Cli`, `Command` and `dispatch` of the same names) replaces it.

pub mod bench;
pub mod render;

use clap::{Parser, Subcommand};

/// fuzzynav (sim worktree: only `bench`).
#[derive(Debug, Parser)]
#[command(name = "fuzzynav", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands available in this worktree.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Measure sonar reads and steps per second.
    Bench(bench::BenchArgs),
}

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Bench(args)) => bench::run(&args),
        None => anyhow::bail!("only `fuzzynav bench` is wired in the sim worktree"),
    }
}
