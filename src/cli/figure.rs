//! `fuzzynav figure SCENARIO -o fig.svg|fig.png`: the paper's figure layout for a scenario,
//! one run per method.

use std::path::PathBuf;

use anyhow::Context;

use super::MethodsArg;
use crate::experiment::run_scenario;
use crate::figure::{FigureFormat, FigureRun, write_figure};
use crate::nav::Controllers;
use crate::scenario::Scenario;

/// Arguments of `fuzzynav figure`.
#[derive(Debug, Clone, clap::Args)]
pub struct FigureArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub methods: MethodsArg,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where to write the figure: `.svg` (vector) or `.png`.
    #[arg(short = 'o', long = "output", value_name = "FIG.svg|FIG.png")]
    pub output: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &FigureArgs) -> anyhow::Result<()> {
    // Refuse a wrong extension before running anything.
    FigureFormat::from_path(&args.output)?;
    let scenario = Scenario::load(&args.scenario)?;
    let controllers = Controllers::defaults().context("the embedded controllers")?;
    let mut sims = Vec::with_capacity(args.methods.list.len());
    for &method in &args.methods.list {
        let (_, sim) = run_scenario(&scenario, method, args.seed, &controllers)?;
        sims.push((method, sim));
    }
    let runs: Vec<FigureRun<'_>> = sims
        .iter()
        .map(|(method, sim)| FigureRun {
            method: *method,
            sim,
        })
        .collect();
    let figure = write_figure(&runs, &scenario.name, &args.output)
        .with_context(|| format!("writing {}", args.output.display()))?;
    super::print_out(&format!(
        "{} ({} x {} px, {} methods)\n",
        args.output.display(),
        figure.size.0,
        figure.size.1,
        runs.len()
    ))
}
