//! `fuzzynav compare [SCENARIO...]`: both methods on each scenario, as a table like the
//! paper's Table 3 (Lt, Dc, Ro, N and the outcome), or JSON / CSV.

use std::path::PathBuf;

use anyhow::Context;
use rayon::prelude::*;

use super::{ControllerArgs, ScenarioMethodsArg};
use crate::experiment::{RunOutcome, RunSummary, run_scenario};
use crate::nav::{Controllers, Method};
use crate::scenario::Scenario;

/// The paper's four experiments (Fig. 7a, 7b, 9a, 9b), built in, compared when no scenario is
/// named.
pub const PAPER_SCENARIOS: [&str; 4] = [
    "simple_field",
    "deep_u_trap",
    "complex_field",
    "complex_field_deep_trap",
];

/// Arguments of `fuzzynav compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Scenario files or built-in names (`fuzzynav scenarios`); the paper's four when none
    /// are given.
    pub scenarios: Vec<PathBuf>,
    /// Override every scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print a JSON array of runs.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV rows.
    #[arg(long)]
    pub csv: bool,
    #[command(flatten)]
    pub methods: ScenarioMethodsArg,
    #[command(flatten)]
    pub controllers: ControllerArgs,
}

/// Runs the subcommand.
pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    let paths: Vec<PathBuf> = if args.scenarios.is_empty() {
        PAPER_SCENARIOS.iter().map(PathBuf::from).collect()
    } else {
        args.scenarios.clone()
    };
    let items = paths
        .iter()
        .map(|path| {
            let (scenario, source) = Scenario::open(path)?;
            Ok(Compared {
                methods: args.methods.for_scenario(&scenario),
                controllers: args.controllers.for_scenario(&scenario, &source)?,
                scenario,
            })
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let started = std::time::Instant::now();
    let summaries = compare(&items, args.seed)?;
    let elapsed = started.elapsed().as_secs_f64();
    if args.json {
        super::print_out(&format!("{}\n", serde_json::to_string_pretty(&summaries)?))?;
    } else if args.csv {
        let mut writer = csv::Writer::from_writer(std::io::stdout());
        writer.write_record([
            "scenario",
            "method",
            "seed",
            "outcome",
            "reason",
            "Lt_m",
            "Dc_s",
            "Ro_rad_s",
            "N",
            "escapes",
            "virtual_obstacles",
        ])?;
        for s in &summaries {
            writer.write_record([
                s.scenario.clone(),
                s.method.to_string(),
                s.seed.to_string(),
                s.outcome.to_string(),
                s.reason.clone().unwrap_or_default(),
                s.course_length_m.to_string(),
                s.course_duration_s.to_string(),
                s.rate_of_oscillations_rad_s.to_string(),
                s.steps.to_string(),
                s.escapes.to_string(),
                s.virtual_obstacles.to_string(),
            ])?;
        }
        writer.flush()?;
    } else {
        super::print_out(&format!(
            "{}{} runs in {:.3} s\n",
            comparison_table(&summaries),
            summaries.len(),
            elapsed
        ))?;
    }
    Ok(())
}

/// One scenario of a comparison, with the methods it is run with and their controllers.
#[derive(Debug, Clone)]
pub struct Compared {
    pub scenario: Scenario,
    pub methods: Vec<Method>,
    pub controllers: Controllers,
}

/// Runs every scenario with each of its methods (in parallel), in scenario then method order.
pub fn compare(items: &[Compared], seed: Option<u64>) -> anyhow::Result<Vec<RunSummary>> {
    let jobs: Vec<(&Compared, Method)> = items
        .iter()
        .flat_map(|item| item.methods.iter().map(move |&m| (item, m)))
        .collect();
    jobs.par_iter()
        .map(|(item, method)| {
            let scenario = &item.scenario;
            run_scenario(scenario, *method, seed, &item.controllers)
                .map(|(summary, _)| summary)
                .with_context(|| format!("running {} with {}", scenario.name, method))
        })
        .collect()
}

/// The Table 3 layout: one row per scenario and method.
pub(crate) fn comparison_table(summaries: &[RunSummary]) -> String {
    use super::fixed;
    let name_width = summaries
        .iter()
        .map(|s| s.scenario.len())
        .max()
        .unwrap_or(8)
        .max(8);
    let mut out = format!(
        "{:<name_width$}  {:<8}  {:<18}  {:>8}  {:>8}  {:>10}  {:>6}  {:>7}\n",
        "scenario", "method", "outcome", "Lt (m)", "Dc (s)", "Ro (rad/s)", "N", "escapes"
    );
    for s in summaries {
        let outcome = match (s.outcome, &s.reason) {
            (RunOutcome::TimedOut, Some(reason)) => {
                format!("timed out ({})", reason.replace('_', " "))
            }
            (RunOutcome::Reached, _) => "reached".to_string(),
            (other, _) => other.to_string(),
        };
        out.push_str(&format!(
            "{:<name_width$}  {:<8}  {:<18}  {:>8}  {:>8}  {:>10}  {:>6}  {:>7}\n",
            s.scenario,
            s.method.to_string(),
            outcome,
            fixed(s.course_length_m, 2),
            fixed(s.course_duration_s, 2),
            fixed(s.rate_of_oscillations_rad_s, 3),
            s.steps,
            s.escapes,
        ));
    }
    out
}
