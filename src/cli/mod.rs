//! The command line (clap derive). Each subcommand is a few lines that call the library.

mod arg_kinds;
pub mod batch;
pub mod bench;
pub mod compare;
pub mod figure;
pub mod fis;
pub mod generate;
#[cfg(feature = "window")]
pub(crate) mod gui;
pub mod import_map;
mod jitter;
pub mod merge;
pub mod render;
pub mod run;
pub mod scenarios;
pub mod suite;
pub mod tune;
mod values;

use clap::{Parser, Subcommand};

pub(crate) use jitter::DisturbanceArgs;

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
    /// Render a scenario's final state to a PNG, or the whole run as a GIF/APNG, headless.
    Render(render::RenderArgs),
    /// The paper's figure: trajectories over the arena, and ωl, ωr over time; SVG or PNG.
    Figure(figure::FigureArgs),
    /// A ROS map_server map (YAML + PGM/PNG) as a scenario file.
    ImportMap(import_map::ImportMapArgs),
    /// The fuzzy engine on its own: export, evaluate and benchmark FLL files.
    Fis(fis::FisArgs),
    /// Many scenarios x methods x seeds in parallel, with optional randomisation; CSV/JSON out.
    Batch(batch::BatchArgs),
    /// Join the CSV or JSON Lines files of every shard of a batch (`--shard K/N`) into the
    /// rows of the unsharded run.
    Merge(merge::MergeArgs),
    /// Write random, reachable scenarios (of a navigation family) for batch runs.
    Generate(generate::GenerateArgs),
    /// Every navigation family x layouts x seeds x methods: a table per family, CSV, chart.
    Suite(suite::SuiteArgs),
    /// Measure sonar reads, steps and whole scenarios per second.
    Bench(bench::BenchArgs),
    /// List the scenarios built into the binary (every command takes their names in place of
    /// a file), or write them out with --write DIR.
    Scenarios(scenarios::ScenariosArgs),
    /// Tune a controller's terms (and rule weights) with CMA-ES on training runs, checked on
    /// validation runs; writes the tuned FLL, a CSV, a convergence plot and a checkpoint.
    Tune(tune::TuneArgs),
}

/// The scenario opened when none is named.
pub(crate) const DEFAULT_SCENARIO: &str = "complex_field_deep_trap";

/// Runs the parsed command line.
pub fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Run(args)) => run::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Figure(args)) => figure::run(&args),
        Some(Command::ImportMap(args)) => import_map::run(&args),
        Some(Command::Fis(args)) => fis::run(&args),
        Some(Command::Batch(args)) => batch::run(&args),
        Some(Command::Merge(args)) => merge::run(&args),
        Some(Command::Generate(args)) => generate::run(&args),
        Some(Command::Suite(args)) => suite::run(&args),
        Some(Command::Bench(args)) => bench::run(&args),
        Some(Command::Tune(args)) => tune::run(&args),
        Some(Command::Scenarios(args)) => scenarios::run(&args),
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

/// `--behaviour`, `--motion`, `--virtual-targets`: a user's controller files in place of the
/// built-in ones, on every command that runs the robot. A file given here wins over one the
/// scenario names, which wins over the built-in controller.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ControllerArgs {
    /// Behaviour controller (FLL or .fis) for `proposed` and `paper`; see docs/controllers.md.
    #[arg(long, value_name = "FILE", help_heading = "Controllers")]
    pub behaviour: Option<std::path::PathBuf>,
    /// Motion controller (FLL or .fis) for `proposed` and `paper`.
    #[arg(long, value_name = "FILE", help_heading = "Controllers")]
    pub motion: Option<std::path::PathBuf>,
    /// Virtual-target controller (FLL or .fis) for `baseline`.
    #[arg(long, value_name = "FILE", help_heading = "Controllers")]
    pub virtual_targets: Option<std::path::PathBuf>,
}

impl ControllerArgs {
    /// The files these flags name.
    pub fn files(&self) -> crate::nav::ControllerFiles {
        crate::nav::ControllerFiles {
            behaviour: self.behaviour.clone(),
            motion: self.motion.clone(),
            virtual_targets: self.virtual_targets.clone(),
        }
    }

    /// These files as a scenario's `controllers` field, as absolute paths, so a scenario
    /// written for a run (`suite --render-failures`) reruns with them from anywhere.
    pub fn spec(&self) -> anyhow::Result<crate::scenario::ControllersSpec> {
        let absolute = |path: &Option<std::path::PathBuf>| -> anyhow::Result<String> {
            Ok(match path {
                Some(path) => std::path::absolute(path)
                    .map_err(|e| anyhow::Error::new(e).context(format!("{}", path.display())))?
                    .display()
                    .to_string(),
                None => String::new(),
            })
        };
        Ok(crate::scenario::ControllersSpec {
            behaviour: absolute(&self.behaviour)?,
            motion: absolute(&self.motion)?,
            virtual_targets: absolute(&self.virtual_targets)?,
        })
    }

    /// The built-in controllers with these flags' files in place (scenarios' own ignored).
    pub fn controllers(&self) -> anyhow::Result<crate::nav::Controllers> {
        Ok(crate::nav::Controllers::resolve(
            &self.files(),
            &crate::nav::ControllerFiles::default(),
        )?)
    }

    /// The controllers a run of `scenario` (read from `source`) uses: these flags' files,
    /// else the scenario's, else the built-in ones.
    pub(crate) fn for_scenario(
        &self,
        scenario: &crate::scenario::Scenario,
        source: &crate::scenario::ScenarioSource,
    ) -> anyhow::Result<crate::nav::Controllers> {
        let named = scenario.controllers.files(source.path());
        crate::nav::Controllers::resolve(&self.files(), &named).map_err(|e| {
            let e = anyhow::Error::new(e);
            if named.is_empty() {
                e
            } else {
                e.context(format!("the controllers {source} names"))
            }
        })
    }
}

/// `--threads`, shared by `batch`, `suite` and `tune`, so the three word it alike.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct ThreadsArg {
    /// Worker threads (default: one per core).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// `--methods`, shared by `compare`, `batch` and `suite`.
#[derive(Debug, Clone, clap::Args)]
pub struct MethodsArg {
    /// Methods to run, comma-separated (`paper` is the paper's variant of `proposed`;
    /// `compare --methods paper,baseline` reproduces README's table).
    #[arg(
        long = "methods",
        value_name = "METHODS",
        value_parser = values::method(),
        value_delimiter = ',',
        default_value = "proposed,baseline"
    )]
    pub list: Vec<crate::nav::Method>,
}

/// `--methods` of the commands that take one scenario's view (`compare`, `figure`): by
/// default the scenario's own `method` beside the baseline.
#[derive(Debug, Clone, clap::Args)]
pub struct ScenarioMethodsArg {
    /// Methods to run, comma-separated; by default the scenario's `method` and the baseline
    /// (`compare --methods paper,baseline` reproduces README's table).
    #[arg(
        long = "methods",
        value_name = "METHODS",
        value_parser = values::method(),
        value_delimiter = ','
    )]
    pub list: Option<Vec<crate::nav::Method>>,
}

impl ScenarioMethodsArg {
    /// The methods `scenario` is run with.
    pub(crate) fn for_scenario(
        &self,
        scenario: &crate::scenario::Scenario,
    ) -> Vec<crate::nav::Method> {
        use crate::nav::Method;
        match &self.list {
            Some(list) => list.clone(),
            None if scenario.method == Method::Baseline => vec![Method::Proposed, Method::Baseline],
            None => vec![scenario.method, Method::Baseline],
        }
    }
}

/// Standard output was closed before everything was written (`fuzzynav run X --json | head -1`).
/// Not a failure of the command: whoever reads stopped reading, so `main` ends quietly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("standard output was closed")]
pub(crate) struct StdoutClosed;

/// Writes `text` to standard output and flushes it, so that a closed pipe comes back as
/// [`StdoutClosed`] instead of the panic `print!` gives.
pub(crate) fn print_out(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(error) => Err(anyhow::Error::new(error).context("writing to standard output")),
    }
}

/// Whether `error` is (or wraps) [`StdoutClosed`]: `main` exits with success and no message.
/// Also true for a broken pipe inside another error (a CSV writer on standard output).
pub fn is_stdout_closed(error: &anyhow::Error) -> bool {
    error.downcast_ref::<StdoutClosed>().is_some()
        || error.chain().any(|cause| {
            cause
                .downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
        })
}

/// Creates a folder and its parents, naming it in the error: the one wording of every command
/// that writes into a folder.
pub(crate) fn create_dir(dir: &std::path::Path) -> anyhow::Result<()> {
    use anyhow::Context;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))
}

/// Creates the parent folder of an output file (none for a bare file name).
pub(crate) fn create_parent(path: &std::path::Path) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        create_dir(dir)?;
    }
    Ok(())
}

/// Formats a float for a table: fixed decimals, or "-" when it is not finite.
pub(crate) fn fixed(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        format!("{value:.decimals$}")
    } else {
        "-".to_string()
    }
}
