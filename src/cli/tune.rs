//! `fuzzynav tune`: CMA-ES over a controller's terms (and rule weights) on scenario files or
//! generated families, with a disjoint validation set; writes the tuned FLL, a CSV of the
//! generations, a convergence plot and a checkpoint to resume from. See docs/tuning.md.

use std::ops::Range;
use std::path::PathBuf;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::batch::parse_seeds;
use crate::batch::jitter::DEFAULT_MAX_DRAWS;
use crate::generate::GeneratorParams;
use crate::generate::families::Family;
use crate::nav::{ControllerKind, Controllers, Method};
use crate::plot::convergence::write_convergence_chart;
use crate::scenario::Scenario;
use crate::tune::{
    Case, Checkpoint, GenerationRow, Observer, Pick, ScoreWeights, SetScore, TuneConfig,
    TuneProblem, cases_from_families, cases_from_scenarios, generations_csv, tune,
};

/// Arguments of `fuzzynav tune`.
#[derive(Debug, Clone, clap::Args)]
pub struct TuneArgs {
    /// Training scenario files (or folders of them); without any, `--families` are generated.
    pub scenarios: Vec<PathBuf>,
    /// Validation scenario files; default: the training files with `--validation-seeds`.
    #[arg(long, value_name = "FILES", value_delimiter = ',')]
    pub(crate) validation_scenarios: Vec<PathBuf>,
    /// The controller to tune.
    #[arg(long, value_parser = super::values::controller_kind(), default_value = "virtual-targets")]
    pub controller: ControllerKind,
    /// The method the runs use; default: baseline for virtual-targets, proposed otherwise.
    #[arg(long, value_parser = super::values::method())]
    pub method: Option<Method>,
    /// Variables whose terms are tuned, comma-separated (default: every input variable).
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    pub vars: Vec<String>,
    /// Tune every rule's weight too, in [0, 1].
    #[arg(long)]
    pub rule_weights: bool,
    /// Start from this FLL or .fis file (a tuned controller) instead of the built-in one: the
    /// search goes on from it, and "before" is its score. The same as the tuned controller's
    /// own flag (`--motion FILE` when tuning `motion`).
    #[arg(long, value_name = "FILE")]
    pub initial: Option<PathBuf>,
    /// Families to generate when no scenario file is named (default: u-trap,comb,doorway).
    #[arg(long, value_parser = super::values::family(), value_delimiter = ',')]
    pub families: Vec<Family>,
    /// Training layouts per family.
    #[arg(long, default_value_t = 8)]
    pub layouts: u64,
    /// First training layout seed.
    #[arg(long, default_value_t = 1000, value_name = "BASE")]
    pub layout_seed: u64,
    /// Validation layouts per family.
    #[arg(long, default_value_t = 8)]
    pub(crate) validation_layouts: u64,
    /// First validation layout seed (its range must not meet the training one).
    #[arg(long, default_value_t = 5000, value_name = "BASE")]
    pub(crate) validation_layout_seed: u64,
    /// Run seeds of the training runs: `A..B`, `A..=B` or one seed.
    #[arg(long, value_parser = parse_seeds, default_value = "0..1")]
    pub seeds: Range<u64>,
    /// Run seeds of the validation runs; with the same scenario files they must not meet
    /// `--seeds`.
    #[arg(long, value_parser = parse_seeds, default_value = "1000..1001")]
    pub(crate) validation_seeds: Range<u64>,
    /// Generations of CMA-ES.
    #[arg(long, default_value_t = 10)]
    pub generations: usize,
    /// Candidates per generation (default: CMA-ES's 4 + 3 ln n).
    #[arg(long)]
    pub population: Option<usize>,
    /// Initial step size in the search space's coordinates (a term's mean gap is 1).
    #[arg(long, default_value_t = 0.3, allow_negative_numbers = true)]
    pub sigma: f64,
    /// Seed of CMA-ES's sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The controller written: CMA-ES's final mean, or the best candidate on the training runs.
    #[arg(long, value_enum, default_value = "mean")]
    pub pick: PickArg,
    /// Weight of the failure rate in the score.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) weight_failure: f64,
    /// Weight of the path-efficiency shortfall 1 - Lopt/Lt.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub(crate) weight_efficiency: f64,
    /// Weight of Ro (rad/s).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub(crate) weight_ro: f64,
    #[command(flatten)]
    pub(crate) disturbance: super::DisturbanceArgs,
    /// Time limit of the generated layouts (s).
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    pub max_time: f64,
    #[command(flatten)]
    pub(crate) workers: super::ThreadsArg,
    /// Output folder: tuned.fll, generations.csv, convergence.png, checkpoint.json.
    #[arg(long, default_value = "out/tune", value_name = "DIR")]
    pub out: PathBuf,
    /// Resume from this checkpoint (of the same command line, generations aside).
    #[arg(long, value_name = "CHECKPOINT")]
    pub resume: Option<PathBuf>,
    /// Never draw the progress bar.
    #[arg(long)]
    pub(crate) no_progress: bool,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

/// `--pick`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PickArg {
    /// CMA-ES's final mean (robust when a score is a noisy sample).
    Mean,
    /// The generation best with the lowest training score.
    Best,
}

/// The indicatif bar (hidden unless stderr is a terminal), fed by the search.
struct Bar(ProgressBar);

impl Observer for Bar {
    fn begin(&self, runs: u64) {
        self.0.set_length(runs);
    }
    fn run_done(&self) {
        self.0.inc(1);
    }
    fn generation_done(&self, row: &GenerationRow) {
        self.0.set_message(format!(
            "gen {}: best {:.4}, validation of the mean {:.4}",
            row.generation, row.best_train, row.validation_mean
        ));
    }
}

fn bar(wanted: bool) -> Bar {
    use std::io::IsTerminal;
    if !(wanted && std::io::stderr().is_terminal()) {
        return Bar(ProgressBar::hidden());
    }
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}  {msg}")
    {
        bar.set_style(style);
    }
    Bar(bar)
}

fn load_all(paths: &[PathBuf]) -> anyhow::Result<Vec<Scenario>> {
    Ok(crate::batch::collect_scenarios(paths)?
        .into_iter()
        .map(|s| s.scenario)
        .collect())
}

fn overlap(a: &Range<u64>, b: &Range<u64>) -> bool {
    a.start < b.end && b.start < a.end
}

impl TuneArgs {
    /// The library configuration of these arguments.
    pub fn config(&self, controllers: &Controllers) -> TuneConfig {
        let method = self.method.unwrap_or(match self.controller {
            ControllerKind::VirtualTargets => Method::Baseline,
            _ => Method::Proposed,
        });
        let variables = if self.vars.is_empty() && !self.rule_weights {
            controllers
                .get(self.controller)
                .inputs()
                .iter()
                .map(|v| v.name().to_string())
                .collect()
        } else {
            self.vars.clone()
        };
        TuneConfig {
            controller: self.controller,
            method,
            variables,
            rule_weights: self.rule_weights,
            generations: self.generations,
            population: self.population,
            sigma: self.sigma,
            seed: self.seed,
            weights: ScoreWeights {
                failure: self.weight_failure,
                efficiency: self.weight_efficiency,
                oscillation: self.weight_ro,
            },
            threads: self.workers.threads,
            pick: match self.pick {
                PickArg::Mean => Pick::Mean,
                PickArg::Best => Pick::Best,
            },
        }
    }

    /// The training and validation runs.
    pub fn cases(&self) -> anyhow::Result<(Vec<Case>, Vec<Case>)> {
        let jitter = self.disturbance.jitter(DEFAULT_MAX_DRAWS);
        if self.scenarios.is_empty() {
            anyhow::ensure!(
                self.validation_scenarios.is_empty(),
                "--validation-scenarios needs training scenario files too"
            );
            let families = if self.families.is_empty() {
                vec![Family::UTrap, Family::Comb, Family::Doorway]
            } else {
                self.families.clone()
            };
            let train_seeds = self.layout_seed..self.layout_seed.saturating_add(self.layouts);
            let validation_seeds = self.validation_layout_seed
                ..self
                    .validation_layout_seed
                    .saturating_add(self.validation_layouts);
            anyhow::ensure!(
                !overlap(&train_seeds, &validation_seeds),
                "the validation layout seeds {validation_seeds:?} meet the training ones \
                 {train_seeds:?}"
            );
            let generator = GeneratorParams {
                max_time_s: self.max_time,
                ..GeneratorParams::default()
            };
            let train = cases_from_families(
                &families,
                train_seeds,
                &generator,
                self.seeds.clone(),
                &jitter,
            )?;
            let validation = cases_from_families(
                &families,
                validation_seeds,
                &generator,
                self.validation_seeds.clone(),
                &jitter,
            )?;
            return Ok((train, validation));
        }
        let train_scenarios = load_all(&self.scenarios)?;
        let validation_scenarios = if self.validation_scenarios.is_empty() {
            anyhow::ensure!(
                !overlap(&self.seeds, &self.validation_seeds),
                "with the same scenario files, --validation-seeds {:?} must not meet --seeds {:?}",
                self.validation_seeds,
                self.seeds
            );
            train_scenarios.clone()
        } else {
            load_all(&self.validation_scenarios)?
        };
        let train = cases_from_scenarios(&train_scenarios, self.seeds.clone(), &jitter)?;
        let validation = cases_from_scenarios(
            &validation_scenarios,
            self.validation_seeds.clone(),
            &jitter,
        )?;
        Ok((train, validation))
    }
}

fn score_line(name: &str, before: &SetScore, after: &SetScore) -> String {
    let part = |s: &SetScore| {
        format!(
            "{:.4} (reached {}/{}, Lopt/Lt {:.3}, Ro {:.3})",
            s.score,
            s.reached(),
            s.runs.len(),
            s.path_efficiency,
            s.rate_of_oscillations_rad_s
        )
    };
    format!("{name:<11} {}  ->  {}\n", part(before), part(after))
}

impl TuneArgs {
    /// The controllers the search starts from: the built-in ones with the controller flags'
    /// files in place, and `--initial` as the tuned controller's file. Scenarios' own
    /// `controllers` play no part: one controller set is tuned over all of them.
    fn start_controllers(&self) -> anyhow::Result<Controllers> {
        let mut files = self.controllers.files();
        if let Some(path) = &self.initial {
            let slot = files.get_mut(self.controller);
            if slot.is_some() {
                anyhow::bail!(
                    "--initial and --{} both name the {} controller; give one",
                    self.controller.name().replace('_', "-"),
                    self.controller.name()
                );
            }
            *slot = Some(path.clone());
        }
        Ok(Controllers::resolve(&files, &Default::default())?)
    }
}

/// Runs the subcommand.
pub fn run(args: &TuneArgs) -> anyhow::Result<()> {
    let controllers = args.start_controllers()?;
    let config = args.config(&controllers);
    let (train, validation) = args.cases()?;
    let problem = TuneProblem {
        config,
        controllers,
        train,
        validation,
    };
    let resume = match &args.resume {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            Some(Checkpoint::from_json(&text).with_context(|| path.display().to_string())?)
        }
        None => None,
    };
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let checkpoint = args.out.join("checkpoint.json");
    super::print_out(&format!(
        "tuning {} ({}) for {}: {} training runs, {} validation runs, {} generations\n",
        problem.config.controller.name(),
        if problem.config.variables.is_empty() {
            "rule weights".to_string()
        } else {
            format!(
                "{}{}",
                problem.config.variables.join(", "),
                if problem.config.rule_weights {
                    ", rule weights"
                } else {
                    ""
                }
            )
        },
        problem.config.method,
        problem.train.len(),
        problem.validation.len(),
        problem.config.generations
    ))?;
    let observer = bar(!args.no_progress);
    let result = tune(&problem, resume.as_ref(), Some(&checkpoint), &observer)?;
    observer.0.finish_and_clear();

    let fll_path = args.out.join("tuned.fll");
    crate::files::write_atomically(&fll_path, result.engine.to_fll().as_bytes())?;
    let csv_path = args.out.join("generations.csv");
    crate::files::write_atomically(&csv_path, generations_csv(&result.rows).as_bytes())?;
    let png_path = args.out.join("convergence.png");
    let title = format!(
        "Tuning {} ({}), population {}, seed {}",
        problem.config.controller.name(),
        problem.config.method,
        result.population,
        problem.config.seed
    );
    write_convergence_chart(&result.rows, &title, &png_path)
        .with_context(|| format!("writing {}", png_path.display()))?;

    let mut text = String::new();
    text.push_str(&score_line(
        "training",
        &result.before_train,
        &result.after_train,
    ));
    text.push_str(&score_line(
        "validation",
        &result.before_validation,
        &result.after_validation,
    ));
    let last = result.rows.last().map_or(0, |r| r.generation);
    let which = match problem.config.pick {
        Pick::Mean => "CMA-ES's mean after generation",
        Pick::Best => "the best candidate of generation",
    };
    text.push_str(&format!(
        "tuned controller: {which} {} of {last} (population {}, {} candidates scored){}\n",
        result.best_generation,
        result.population,
        result.rows.last().map_or(0, |r| r.evaluations),
        result
            .stopped
            .as_ref()
            .map(|why| format!("; CMA-ES stopped: {why}"))
            .unwrap_or_default()
    ));
    text.push_str(&format!(
        "wrote {}, {}, {}, {}\n",
        fll_path.display(),
        csv_path.display(),
        png_path.display(),
        checkpoint.display()
    ));
    super::print_out(&text)
}
