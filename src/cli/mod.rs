//! The command line (clap derive). Each subcommand is a few lines that call the library.

pub mod batch;
pub mod bench;
pub mod compare;
pub mod fis;
pub mod generate;
#[cfg(feature = "window")]
pub mod gui;
pub mod render;
pub mod run;
pub mod suite;

use clap::{Parser, Subcommand};

/// fuzzynav: fuzzy behaviour control + virtual obstacle navigation for a differential-drive
/// robot, with its baseline, a scenario editor and a GPU visualizer.
#[derive(Debug, Parser)]
#[command(name = "fuzzynav", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands; with none, the window opens on the default scenario.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the window on a scenario (the default one when none is named).
    #[cfg(feature = "window")]
    Gui(gui::GuiArgs),
    /// Run one scenario headless and print its outcome and metrics.
    Run(run::RunArgs),
    /// Run both methods on scenarios and print a table like the paper's Table 3.
    Compare(compare::CompareArgs),
    /// Render a scenario's final state to a PNG, headless.
    Render(render::RenderArgs),
    /// The fuzzy engine on its own: export, evaluate and benchmark FLL files.
    Fis(fis::FisArgs),
    /// Many scenarios x methods x seeds in parallel, with optional randomisation; CSV/JSON out.
    Batch(batch::BatchArgs),
    /// Write random, reachable scenarios (of a navigation family) for batch runs.
    Generate(generate::GenerateArgs),
    /// Every navigation family x layouts x seeds x methods: a table per family, CSV, chart.
    Suite(suite::SuiteArgs),
    /// Measure sonar reads, steps and whole scenarios per second.
    Bench(bench::BenchArgs),
}

/// The scenario opened when none is named.
pub const DEFAULT_SCENARIO: &str = "scenarios/complex_field_deep_trap.ron";

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Fis(args)) => fis::run(&args),
        Some(Command::Batch(args)) => batch::run(&args),
        Some(Command::Generate(args)) => generate::run(&args),
        Some(Command::Suite(args)) => suite::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        #[cfg(feature = "window")]
        Some(Command::Gui(args)) => gui::run(args),
        #[cfg(feature = "window")]
        None => gui::run(gui::GuiArgs::default()),
        #[cfg(not(feature = "window"))]
        None => anyhow::bail!(
            "this build has no window (built without the `window` feature); try `fuzzynav run {DEFAULT_SCENARIO}`"
        ),
    }
}

/// `--methods`, shared by `compare`, `batch` and `suite`.
#[derive(Debug, Clone, clap::Args)]
pub struct MethodsArg {
    /// Methods to run, comma-separated (`paper` is the paper's variant of `proposed`;
    /// `compare --methods paper,baseline` reproduces README's table).
    #[arg(
        long = "methods",
        value_name = "METHODS",
        value_enum,
        value_delimiter = ',',
        default_value = "proposed,baseline"
    )]
    pub list: Vec<crate::nav::Method>,
}

/// Formats a float for a table: fixed decimals, or "-" when it is not finite.
pub(crate) fn fixed(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        format!("{value:.decimals$}")
    } else {
        "-".to_string()
    }
}
