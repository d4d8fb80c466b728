//! `fuzzynav suite`: every navigation family × layouts × seeds × methods in parallel, a table
//! per family and method, and on request a CSV, a success-rate chart, the generated layouts and
//! a PNG + RON of every failing run. Writes no file that was not asked for.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::Context;

use super::arg_kinds::ArgKinds;
use super::batch::parse_seeds;
use super::render::parse_size;
use super::{DisturbanceArgs, MethodsArg};
use crate::batch::jitter::{DEFAULT_MAX_DRAWS, Jitter};
use crate::batch::runner::BatchConfig;
use crate::batch::shard::{OutputFormat, Shard, ShardManifest, WorkList, write_manifest};
use crate::batch::suite::{
    SuiteConfig, SuiteLayout, SuiteReport, batch_scenarios, level_table, run_file_stem,
    run_scenario_file, run_suite, suite_table, summarize_levels, summarize_suite, write_suite_csv,
};
use crate::experiment::{RunSummary, build_simulation};
use crate::generate::GeneratorParams;
use crate::generate::families::Family;
use crate::nav::Controllers;
use crate::plot::suite_chart::write_success_chart;

/// Arguments of `fuzzynav suite`.
#[derive(Debug, Clone, clap::Args)]
pub struct SuiteArgs {
    /// Families to run, comma-separated (default: all).
    #[arg(long, value_parser = super::values::family(), value_delimiter = ',')]
    pub families: Vec<Family>,
    /// Layouts per family.
    #[arg(long, default_value_t = 200)]
    pub layouts: u64,
    /// First layout seed: the layouts of every family use seeds BASE..BASE+layouts.
    #[arg(long, default_value_t = 1000, value_name = "BASE")]
    pub layout_seed: u64,
    /// Run seeds per layout: `A..B` (B excluded), `A..=B`, or one seed.
    #[arg(long, value_parser = parse_seeds, default_value = "0..2")]
    pub seeds: Range<u64>,
    #[command(flatten)]
    pub methods: MethodsArg,
    #[command(flatten)]
    pub(crate) disturbance: DisturbanceArgs,
    /// Translate each obstacle by up to this much (m), per run.
    #[arg(long, default_value_t = 0.0, metres())]
    pub(crate) obstacle_jitter: f64,
    /// Draws of a jittered layout before it is skipped.
    #[arg(long, default_value_t = DEFAULT_MAX_DRAWS)]
    pub max_draws: u32,
    /// Time limit of every run (s).
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    pub max_time: f64,
    #[command(flatten)]
    pub(crate) workers: super::ThreadsArg,
    /// CSV output, one row per run (the batch columns with `family` in front).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Bar chart (PNG) of the success rate per family, one bar per method.
    #[arg(long, value_name = "FILE.png")]
    pub chart: Option<PathBuf>,
    /// For every run that failed: `FAMILY_LAYOUTSEED_METHOD_SEED.png` (its final state, with
    /// what the robot remembered and the route it followed, as `render --memory` draws them)
    /// and `.ron` (its jittered scenario, method and seed, for `fuzzynav run`) in this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) render_failures: Option<PathBuf>,
    /// Size of the failure renders, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x800", value_parser = parse_size)]
    pub(crate) render_size: (u32, u32),
    /// Render the failures with the software rasterizer (as `fuzzynav render --software`).
    #[arg(long)]
    pub software: bool,
    /// Write the generated layouts (before jitter) as `FAMILY_SEED.ron` to this folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) save_layouts: Option<PathBuf>,
    /// Never draw the progress bar.
    #[arg(long)]
    pub(crate) no_progress: bool,
    /// Run only shard K of N (0 <= K < N) of the runs (every shard draws all the layouts) and
    /// write `FILE.shard.json` beside `--csv` for `fuzzynav merge`; the tables and the chart
    /// then cover this shard only.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

impl SuiteArgs {
    /// The library configuration of these arguments.
    pub fn config(&self) -> SuiteConfig {
        let families = if self.families.is_empty() {
            Family::ALL.to_vec()
        } else {
            self.families.clone()
        };
        SuiteConfig {
            families,
            layouts: self.layouts,
            layout_seed: self.layout_seed,
            generator: GeneratorParams {
                max_time_s: self.max_time,
                ..GeneratorParams::default()
            },
            batch: BatchConfig {
                methods: self.methods.list.clone(),
                seeds: self.seeds.clone(),
                jitter: Jitter {
                    obstacle_m: self.obstacle_jitter,
                    ..self.disturbance.jitter(self.max_draws)
                },
                threads: self.workers.threads,
                progress: !self.no_progress,
                reference: true,
                shard: self.shard.unwrap_or_default(),
            },
        }
    }
}

/// Runs the subcommand.
pub fn run(args: &SuiteArgs) -> anyhow::Result<()> {
    let config = args.config();
    let controllers = args.controllers.controllers()?;
    let report = run_suite(&config, &controllers)?;
    let summary = summarize_suite(&report.runs, &config.families, &config.batch.methods);
    super::print_out(&suite_table(&summary))?;
    let levels = summarize_levels(&report.runs, &config.families, &config.batch.methods);
    if !levels.is_empty() {
        super::print_out(&format!("\n{}\n", level_table(&levels)))?;
    }
    super::print_out(&format!(
        "{} runs ({} families x {} layouts x {} seeds x {} methods) in {:.1} s on {} threads \
         ({:.1} runs/s); layouts generated in {:.2} s\n",
        report.runs.len(),
        config.families.len(),
        config.layouts,
        config.batch.seeds.end - config.batch.seeds.start,
        config.batch.methods.len(),
        report.batch.wall_time_s,
        report.batch.threads,
        report.runs.len() as f64 / report.batch.wall_time_s.max(1e-9),
        report.generation_s,
    ))?;
    for (family, seed, error) in &report.generation_failures {
        eprintln!("warning: {family} layout {seed} not generated: {error}");
    }
    if !report.batch.skipped.is_empty() {
        super::print_out(&format!(
            "skipped {} (layout, seed) pairs whose jitter failed validation or closed the way {} \
             times in a row\n",
            report.batch.skipped.len(),
            config.batch.jitter.max_draws
        ))?;
    }
    if let Some(path) = &args.csv {
        let mut csv = Vec::new();
        write_suite_csv(&report.runs, &mut csv).context("encoding the CSV rows")?;
        super::batch::save(path, &csv)?;
        if let Some(shard) = args.shard {
            let work = WorkList::of(&batch_scenarios(&report.layouts), &config.batch);
            let manifest =
                ShardManifest::new("suite", OutputFormat::Csv, shard, report.runs.len(), work);
            write_manifest(path, &manifest)?;
        }
        super::print_out(&format!("rows in {}\n", path.display()))?;
    }
    if let Some(shard) = args.shard {
        super::print_out(&format!(
            "shard {shard}: the table covers this shard's runs only; `fuzzynav merge` joins the \
             CSVs\n"
        ))?;
    }
    if let Some(path) = &args.chart {
        super::create_parent(path)?;
        write_success_chart(&summary, &config.families, &config.batch.methods, path)
            .with_context(|| format!("writing {}", path.display()))?;
        super::print_out(&format!("chart in {}\n", path.display()))?;
    }
    if let Some(dir) = &args.save_layouts {
        save_layouts(&report.layouts, dir)?;
        super::print_out(&format!(
            "{} layouts in {}\n",
            report.layouts.len(),
            dir.display()
        ))?;
    }
    if let Some(dir) = &args.render_failures {
        let count = render_failures(&report, &config, &controllers, dir, args)?;
        super::print_out(&format!(
            "{count} failing runs rendered to {}\n",
            dir.display()
        ))?;
    }
    for error in &report.batch.errors {
        eprintln!("error: {error}");
    }
    anyhow::ensure!(
        report.batch.errors.is_empty(),
        "{} runs could not be built",
        report.batch.errors.len()
    );
    Ok(())
}

/// Writes every generated layout as `FAMILY_SEED.ron`.
fn save_layouts(layouts: &[SuiteLayout], dir: &Path) -> anyhow::Result<()> {
    super::create_dir(dir)?;
    for layout in layouts {
        let name = format!("{}_{:06}.ron", layout.family.file_prefix(), layout.seed);
        layout.scenario.save(&dir.join(name))?;
    }
    Ok(())
}

/// Reruns every failing run with its trace on (the same layout, method and seed, so the same
/// course), saves its scenario and renders its final state; one renderer for all of them.
fn render_failures(
    report: &SuiteReport,
    config: &SuiteConfig,
    controllers: &Controllers,
    dir: &Path,
    args: &SuiteArgs,
) -> anyhow::Result<usize> {
    super::create_dir(dir)?;
    let layouts: HashMap<(Family, u64), &SuiteLayout> = report
        .layouts
        .iter()
        .map(|layout| ((layout.family, layout.seed), layout))
        .collect();
    let mut renderer = None;
    let mut count = 0;
    for run in report.runs.iter().filter(|r| !r.summary.reached()) {
        let Some(layout) = layouts.get(&(run.family, run.layout_seed)) else {
            continue;
        };
        let (method, seed) = (run.summary.method, run.summary.seed);
        let Some(scenario) = run_scenario_file(layout, method, seed, &config.batch) else {
            continue;
        };
        let stem = run_file_stem(run);
        // The file names the command line's controllers, so rerunning it reruns this run.
        let scenario = crate::scenario::Scenario {
            controllers: args.controllers.spec()?,
            ..scenario
        };
        scenario.save(&dir.join(format!("{stem}.ron")))?;
        let mut sim = build_simulation(&scenario, method, None, controllers)?;
        sim.run_to_end();
        let again = RunSummary::from_simulation(&run.summary.scenario, method, seed, &sim, 0.0);
        if again.outcome != run.summary.outcome {
            eprintln!(
                "warning: {stem}: the rerun ended {} where the suite's run ended {}",
                again.outcome, run.summary.outcome
            );
        }
        if renderer.is_none() {
            let mut options = crate::render::HeadlessOptions::from_env();
            options.software |= args.software;
            renderer = Some(
                crate::render::HeadlessRenderer::new(options)
                    .context("starting the headless renderer")?,
            );
        }
        if let Some(renderer) = renderer.as_mut() {
            let overlay = sim.navigator_overlay();
            // What the robot believed is what explains a failure: show its memory and route.
            let options = crate::render::RenderOptions {
                memory: true,
                ..crate::render::RenderOptions::default()
            };
            let view = crate::render::SceneView::from_simulation(&sim, &overlay, &options);
            let path = dir.join(format!("{stem}.png"));
            crate::render::save_png(renderer, &view, args.render_size, &path)
                .with_context(|| format!("rendering {}", path.display()))?;
        }
        count += 1;
    }
    Ok(count)
}
