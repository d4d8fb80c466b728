//! `fuzzynav batch PATHS...`: every scenario × method × seed in parallel, with optional
//! randomisation; one CSV row and one JSON Lines object per run, and a summary table.

use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::Context;

use super::MethodsArg;
use super::arg_kinds::ArgKinds;
use super::jitter::{AsWritten, PlacementJitterArgs};
use crate::batch::jitter::{DEFAULT_MAX_DRAWS, Jitter};
use crate::batch::output::{summarize, summary_table, write_csv, write_json_lines};
use crate::batch::runner::{BatchConfig, attach_controllers, collect_scenarios, run_batch};
use crate::batch::shard::{OutputFormat, Shard, ShardManifest, WorkList, write_manifest};
use crate::nav::Controllers;

/// Arguments of `fuzzynav batch`.
#[derive(Debug, Clone, clap::Args)]
pub struct BatchArgs {
    /// Scenario files, built-in names (`fuzzynav scenarios`) and/or folders (every `*.ron`
    /// below a folder, recursively).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    #[command(flatten)]
    pub methods: MethodsArg,
    /// Run seeds: `A..B` (B excluded), `A..=B`, or one seed.
    #[arg(long, value_parser = parse_seeds, default_value = "0..10")]
    pub seeds: Range<u64>,
    #[command(flatten)]
    pub(crate) placement: PlacementJitterArgs<AsWritten>,
    /// Translate each obstacle by up to this much (m), per run.
    #[arg(long, default_value_t = 0.0, metres())]
    pub(crate) obstacle_jitter: f64,
    /// Sonar range noise standard deviation (m); overrides the scenarios' own.
    #[arg(long, metres())]
    pub(crate) sonar_noise: Option<f64>,
    /// Draws of a jittered layout before it is skipped.
    #[arg(long, default_value_t = DEFAULT_MAX_DRAWS)]
    pub max_draws: u32,
    #[command(flatten)]
    pub(crate) workers: super::ThreadsArg,
    /// CSV output, one row per run. With neither --csv nor --json, both go to their defaults
    /// (out/batch.csv, out/batch.jsonl); naming one writes only that one.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// JSON Lines output, one object per run (see --csv).
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Skip the shortest-path reference (no L_optimal / path efficiency).
    #[arg(long)]
    pub(crate) no_reference: bool,
    /// Never draw the progress bar.
    #[arg(long)]
    pub(crate) no_progress: bool,
    /// Run only shard K of N (0 <= K < N) of the work list, e.g. `--shard
    /// "$SLURM_ARRAY_TASK_ID/8"`, and write a `FILE.shard.json` manifest beside each output for
    /// `fuzzynav merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

/// Parses `A..B`, `A..=B` or `N` into a half-open range of seeds.
pub(crate) fn parse_seeds(text: &str) -> Result<Range<u64>, String> {
    let number = |s: &str| {
        s.trim()
            .parse::<u64>()
            .map_err(|e| format!("'{s}' is not a seed: {e}"))
    };
    let range = if let Some((a, b)) = text.split_once("..=") {
        let end = number(b)?
            .checked_add(1)
            .ok_or_else(|| "the last seed is too large".to_string())?;
        number(a)?..end
    } else if let Some((a, b)) = text.split_once("..") {
        number(a)?..number(b)?
    } else {
        let seed = number(text)?;
        seed..seed.saturating_add(1)
    };
    if range.is_empty() {
        return Err(format!("the seed range '{text}' is empty"));
    }
    Ok(range)
}

/// Where the rows go: the files named, or with none named both defaults, so that no file is
/// written that was not asked for.
pub(crate) fn output_files(args: &BatchArgs) -> (Option<PathBuf>, Option<PathBuf>) {
    match (&args.csv, &args.json) {
        (None, None) => (
            Some(PathBuf::from("out/batch.csv")),
            Some(PathBuf::from("out/batch.jsonl")),
        ),
        (csv, json) => (csv.clone(), json.clone()),
    }
}

/// Creates the parent folder of `path` and writes `bytes` to it atomically.
pub(crate) fn save(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    super::create_parent(path)?;
    crate::files::write_atomically(path, bytes)
        .with_context(|| format!("writing {}", path.display()))
}

/// Runs the subcommand.
pub fn run(args: &BatchArgs) -> anyhow::Result<()> {
    let mut scenarios = collect_scenarios(&args.paths)?;
    attach_controllers(&mut scenarios, &args.controllers.files())?;
    let controllers = Controllers::defaults().context("the built-in controllers")?;
    let config = BatchConfig {
        methods: args.methods.list.clone(),
        seeds: args.seeds.clone(),
        jitter: Jitter {
            start_m: args.placement.start_jitter,
            target_m: args.placement.target_jitter,
            obstacle_m: args.obstacle_jitter,
            sonar_noise_std_m: args.sonar_noise,
            max_draws: args.max_draws,
        },
        threads: args.workers.threads,
        progress: !args.no_progress,
        reference: !args.no_reference,
        shard: args.shard.unwrap_or_default(),
    };
    let report = run_batch(&scenarios, &config, &controllers)?;

    let (csv_path, json_path) = output_files(args);
    if let Some(path) = &csv_path {
        let mut csv = Vec::new();
        write_csv(&report.rows, &mut csv).context("encoding the CSV rows")?;
        save(path, &csv)?;
    }
    if let Some(path) = &json_path {
        let mut json = Vec::new();
        write_json_lines(&report.rows, &mut json).context("encoding the JSON rows")?;
        save(path, &json)?;
    }
    let work = args.shard.map(|_| WorkList::of(&scenarios, &config));
    if let (Some(shard), Some(work)) = (args.shard, &work) {
        let outputs = [
            (&csv_path, OutputFormat::Csv),
            (&json_path, OutputFormat::JsonLines),
        ];
        for (path, format) in outputs {
            if let Some(path) = path {
                let manifest =
                    ShardManifest::new("batch", format, shard, report.rows.len(), work.clone());
                write_manifest(path, &manifest)?;
            }
        }
    }
    let written: Vec<String> = [&csv_path, &json_path]
        .into_iter()
        .flatten()
        .map(|p| p.display().to_string())
        .collect();

    super::print_out(&summary_table(&summarize(&report.rows)))?;
    super::print_out(&format!(
        "{} runs in {:.2} s on {} threads: {:.1} runs/s, {:.0} steps/s; rows in {}\n",
        report.rows.len(),
        report.wall_time_s,
        report.threads,
        report.runs_per_second(),
        report.steps_per_second(),
        written.join(" and ")
    ))?;
    if let (Some(shard), Some(work)) = (args.shard, &work) {
        super::print_out(&format!(
            "shard {shard}: {} of the batch's {} runs\n",
            report.rows.len(),
            work.len()
        ))?;
    }
    if !report.skipped.is_empty() {
        super::print_out(&format!(
            "skipped {} layouts (scenario, seed) whose jitter failed validation or closed the \
             way {} times in a row\n",
            report.skipped.len(),
            args.max_draws
        ))?;
    }
    for error in &report.errors {
        eprintln!("error: {error}");
    }
    anyhow::ensure!(
        report.errors.is_empty(),
        "{} runs could not be built",
        report.errors.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_ranges() {
        assert_eq!(parse_seeds("0..100"), Ok(0..100));
        assert_eq!(parse_seeds("3..=5"), Ok(3..6));
        assert_eq!(parse_seeds("7"), Ok(7..8));
        assert!(parse_seeds("5..5").is_err());
        assert!(parse_seeds("a..3").is_err());
        assert!(parse_seeds("0..=18446744073709551615").is_err());
    }
}
