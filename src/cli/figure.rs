//! `fuzzynav figure SCENARIO -o fig.svg|fig.png`: the paper's figure layout for a scenario,
//! one run per method.

use std::path::PathBuf;

use anyhow::Context;

use super::{ControllerArgs, ScenarioMethodsArg};
use crate::experiment::run_scenario;
use crate::plot::figure::{FigureFormat, FigureRun, write_figure};
use crate::scenario::Scenario;

/// Arguments of `fuzzynav figure`.
#[derive(Debug, Clone, clap::Args)]
pub struct FigureArgs {
    /// The scenario file (RON) or a built-in name (`fuzzynav scenarios`).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub methods: ScenarioMethodsArg,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Where to write the figure: `.svg` (vector) or `.png`.
    #[arg(short = 'o', long = "output", value_name = "FIG.svg|FIG.png")]
    pub output: PathBuf,
    #[command(flatten)]
    pub controllers: ControllerArgs,
}

/// Runs the subcommand.
pub fn run(args: &FigureArgs) -> anyhow::Result<()> {
    // Refuse a wrong extension before running anything.
    FigureFormat::from_path(&args.output)?;
    let (scenario, source) = Scenario::open(&args.scenario)?;
    let controllers = args.controllers.for_scenario(&scenario, &source)?;
    let methods = args.methods.for_scenario(&scenario);
    let mut sims = Vec::with_capacity(methods.len());
    for &method in &methods {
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
