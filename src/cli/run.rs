//! `fuzzynav run SCENARIO`: one headless run, its metrics as a table or JSON, and the per-step
//! trace as CSV.

use std::path::{Path, PathBuf};

use anyhow::Context;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::experiment::{RunOutcome, RunSummary, run_scenario_observed};
use crate::nav::Method;
use crate::scenario::Scenario;
use crate::sim::{SONAR_COUNT, Simulation};

/// Arguments of `fuzzynav run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (RON) or a built-in name (`fuzzynav scenarios`).
    pub scenario: PathBuf,
    /// Navigation method; defaults to the scenario's `method`.
    #[arg(long, value_parser = super::values::method())]
    pub method: Option<Method>,
    /// Override the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write the per-step trace to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Never draw the progress bar (it is drawn only when standard error is a terminal).
    #[arg(long)]
    pub(crate) no_progress: bool,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

/// Runs the subcommand.
pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let (scenario, source) = Scenario::open(&args.scenario)?;
    let controllers = args.controllers.for_scenario(&scenario, &source)?;
    let method = args.method.unwrap_or(scenario.method);
    let bar = progress_bar(!args.no_progress, scenario.max_time_s);
    let (summary, sim) =
        run_scenario_observed(&scenario, method, args.seed, &controllers, |sim| {
            bar.set_position(sim.time().round() as u64);
        })?;
    bar.finish_and_clear();
    if let Some(path) = &args.trace {
        write_trace(&sim, path)
            .with_context(|| format!("writing the trace to {}", path.display()))?;
    }
    if args.json {
        super::print_out(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
    } else {
        super::print_out(&summary_table(&summary, &args.scenario))
    }
}

/// Simulated seconds against the time limit, on standard error and only on a terminal; cleared
/// when the run ends, so the table or JSON on standard output is all that stays.
fn progress_bar(wanted: bool, max_time_s: f64) -> ProgressBar {
    use std::io::IsTerminal;
    if !(wanted && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(
        Some(max_time_s.ceil() as u64),
        ProgressDrawTarget::stderr_with_hz(4),
    );
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} s simulated  {elapsed} wall")
    {
        bar.set_style(style);
    }
    bar
}

/// The human-readable metrics table of one run.
pub fn summary_table(summary: &RunSummary, path: &Path) -> String {
    use super::fixed;
    let outcome = match (summary.outcome, &summary.reason) {
        (RunOutcome::Reached, _) => "reached the target".to_string(),
        (RunOutcome::Collided, Some(what)) => format!("collided with {what}"),
        (RunOutcome::TimedOut, Some(reason)) => {
            format!("timed out ({})", reason.replace('_', " "))
        }
        (other, _) => other.to_string(),
    };
    let mut rows: Vec<(String, String, &str)> = vec![
        (
            "scenario".into(),
            format!("{} ({})", summary.scenario, path.display()),
            "",
        ),
        (
            "method".into(),
            format!("{} (seed {})", summary.method, summary.seed),
            "",
        ),
        ("outcome".into(), outcome, ""),
        (
            "Lt".into(),
            format!("{} m", fixed(summary.course_length_m, 3)),
            "course length, sum |v| tau",
        ),
        (
            "path".into(),
            format!("{} m", fixed(summary.path_length_m, 3)),
            "geometric length of the trail",
        ),
        (
            "Dc".into(),
            format!("{} s", fixed(summary.course_duration_s, 2)),
            "course duration, N tau",
        ),
        (
            "Ro".into(),
            format!("{} rad/s", fixed(summary.rate_of_oscillations_rad_s, 4)),
            "rate of oscillations, mean |w|",
        ),
        (
            "turning".into(),
            format!("{} rad", fixed(summary.total_turning_rad, 3)),
            "sum |w| tau",
        ),
        (
            "turning/Lt".into(),
            format!("{} rad/m", fixed(summary.turning_per_metre_rad_m, 4)),
            "",
        ),
        (
            "N".into(),
            summary.steps.to_string(),
            "steps at tau = 0.01 s",
        ),
        (
            "clearance".into(),
            format!("{} m", fixed(summary.min_clearance_m, 3)),
            "smallest gap body to obstacle",
        ),
        (
            "escapes".into(),
            summary.escapes.to_string(),
            "ESP episodes / random VT escapes",
        ),
        (
            "VOs".into(),
            summary.virtual_obstacles.to_string(),
            "virtual obstacles built",
        ),
    ];
    if summary.time_per_mode_s.iter().any(|(_, t)| t > 0.0) {
        for (mode, seconds) in summary.time_per_mode_s.iter() {
            rows.push((
                format!("time {}", mode.abbreviation()),
                format!("{} s", fixed(seconds, 2)),
                "",
            ));
        }
    }
    let width = rows.iter().map(|(k, _, _)| k.len()).max().unwrap_or(0);
    let value_width = rows
        .iter()
        .map(|(_, v, _)| v.len())
        .max()
        .unwrap_or(0)
        .min(40);
    let mut out = String::new();
    for (key, value, note) in rows {
        let line = format!("{key:<width$}  {value:<value_width$}  {note}");
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// Writes the per-step trace: one row per step, SI units with the unit in the column name.
pub(crate) fn write_trace(sim: &Simulation, path: &Path) -> anyhow::Result<()> {
    let mut writer = csv::Writer::from_path(path)?;
    let mut header: Vec<String> = [
        "t_s",
        "x_m",
        "y_m",
        "heading_rad",
        "omega_left_rad_s",
        "omega_right_rad_s",
        "v_m_s",
        "w_rad_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend((1..=SONAR_COUNT).map(|i| format!("d{i}_m")));
    header.extend(
        [
            "behaviour",
            "behaviour_value",
            "target_x_m",
            "target_y_m",
            "virtual_obstacles",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    writer.write_record(&header)?;
    let mut record: Vec<String> = Vec::with_capacity(header.len());
    for row in sim.trace() {
        record.clear();
        for value in [
            row.time,
            row.pose.position.x,
            row.pose.position.y,
            row.pose.heading,
            row.speeds.left,
            row.speeds.right,
            row.linear,
            row.angular,
        ] {
            record.push(value.to_string());
        }
        record.extend(row.ranges.iter().map(|d| d.to_string()));
        record.push(
            row.mode
                .map_or(String::new(), |m| m.abbreviation().to_string()),
        );
        record.push(row.mode_value.map_or(String::new(), |v| v.to_string()));
        record.push(row.current_target.x.to_string());
        record.push(row.current_target.y.to_string());
        record.push(row.active_polylines.to_string());
        writer.write_record(&record)?;
    }
    writer.flush()?;
    Ok(())
}
