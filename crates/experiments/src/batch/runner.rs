//! Running scenarios × methods × seeds in parallel: one rayon task per layout (scenario and
//! seed, shared by every method) draws it and then runs its methods, each run a task of its
//! own, and the rows come back in a fixed order (scenario, method, seed) whatever the thread
//! count. A [`Shard`] keeps a slice of that work list (see [`shard`](super::shard)).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::jitter::{Jitter, JitterError, Jittered};
use super::shard::{Shard, ShardError};
use crate::experiment::{RunSummary, build_simulation};
use crate::shortest_path::optimal_length;
use fuzzynav_nav::{BindError, ControllerFileError, ControllerFiles, Controllers, Method};
use fuzzynav_scenario::{Scenario, ScenarioError};

/// Why a batch could not start. Problems of single runs do not stop a batch; they are
/// reported in its rows.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// A folder of scenarios could not be listed.
    #[error("listing {}", path.display())]
    List {
        /// The folder.
        path: PathBuf,
        /// What the file system said.
        #[source]
        source: std::io::Error,
    },
    /// A folder holds no scenario file.
    #[error("no .ron files under {}", .0.display())]
    NoScenarios(PathBuf),
    /// A scenario file did not load (the error names the file, line and field).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The jitter settings are unusable.
    #[error(transparent)]
    Jitter(#[from] JitterError),
    /// The shard is unusable.
    #[error(transparent)]
    Shard(#[from] ShardError),
    /// The configuration asks for nothing, or for more than one process can hold.
    #[error("{0}")]
    Config(String),
    /// The worker threads could not be started.
    #[error("starting the worker threads")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

/// The most runs one batch, or one shard of a batch, accepts (its rows are kept in memory:
/// about 0.5 KB each).
pub(crate) const MAX_RUNS: u64 = 10_000_000;

/// One scenario of a batch: its label in the tables and files, and the loaded definition.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchScenario {
    /// The `scenario` column: the scenario's name, made unique within the batch.
    pub label: String,
    /// Where it was read from, if from a file.
    pub source: Option<PathBuf>,
    pub scenario: Scenario,
    /// The controllers its runs use, when not the batch's own: set by
    /// [`attach_controllers`] for a scenario that names controller files, or for every
    /// scenario when the command line gives some.
    pub controllers: Option<Controllers>,
}

/// What to run; see `docs/batch.md`.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchConfig {
    /// Methods, in the order the rows list them.
    pub methods: Vec<Method>,
    /// Run seeds (half-open range): each seeds the simulation (sonar noise), the navigator and
    /// the layout's jitter.
    pub seeds: std::ops::Range<u64>,
    /// Per-run randomisation.
    pub jitter: Jitter,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Draw a progress bar on stderr (only when stderr is a terminal).
    pub progress: bool,
    /// Compute the shortest-path reference (L_optimal and path efficiency) for every layout.
    pub reference: bool,
    /// The slice of the work list to run ([`Shard::WHOLE`] = all of it); see
    /// [`shard`](super::shard).
    pub shard: Shard,
}

impl Default for BatchConfig {
    /// Both methods, seeds 0..10, no jitter, all cores, progress bar, reference on, the
    /// whole work list.
    fn default() -> Self {
        Self {
            methods: Method::ALL.to_vec(),
            seeds: 0..10,
            jitter: Jitter::default(),
            threads: None,
            progress: true,
            reference: true,
            shard: Shard::WHOLE,
        }
    }
}

/// A (scenario, seed) whose jittered layout never passed the checks, so its runs were skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedLayout {
    pub scenario: String,
    pub seed: u64,
    /// Draws tried.
    pub draws: u32,
}

/// Everything a batch produced.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchReport {
    /// One row per run, ordered by scenario, method, seed.
    pub rows: Vec<RunSummary>,
    /// Layouts skipped after `max_draws` failed draws.
    pub skipped: Vec<SkippedLayout>,
    /// Runs that could not be built (a controller lacking a variable), with the reason.
    pub errors: Vec<String>,
    /// Worker threads used.
    pub threads: usize,
    /// Wall-clock time of the whole batch (s), layouts and reference included.
    pub wall_time_s: f64,
}

impl BatchReport {
    /// Runs finished per wall-clock second.
    pub fn runs_per_second(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.rows.len() as f64 / self.wall_time_s
        } else {
            0.0
        }
    }

    /// Simulation steps taken over all runs.
    pub fn total_steps(&self) -> u64 {
        self.rows.iter().map(|r| r.steps).sum()
    }

    /// Steps per wall-clock second over the whole batch (all threads together).
    pub fn steps_per_second(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.total_steps() as f64 / self.wall_time_s
        } else {
            0.0
        }
    }
}

/// Loads scenario files (or built-in scenarios by name) and every `*.ron` file under the
/// given folders (recursively, sorted by path), in the order given. Labels are the scenario names; a repeated name gets its file stem
/// appended so every label is unique.
pub fn collect_scenarios(paths: &[PathBuf]) -> Result<Vec<BatchScenario>, BatchError> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found = Vec::new();
            find_ron_files(path, &mut found).map_err(|source| BatchError::List {
                path: path.clone(),
                source,
            })?;
            found.sort();
            if found.is_empty() {
                return Err(BatchError::NoScenarios(path.clone()));
            }
            files.extend(found);
        } else {
            files.push(path.clone());
        }
    }
    let mut scenarios = Vec::with_capacity(files.len());
    for file in files {
        let (scenario, source) = Scenario::open(&file)?;
        scenarios.push(BatchScenario {
            label: scenario.name.clone(),
            source: source.path().map(Path::to_path_buf),
            scenario,
            controllers: None,
        });
    }
    make_labels_unique(&mut scenarios);
    Ok(scenarios)
}

/// Gives each scenario the controllers its runs use: `overrides` (the command line's files),
/// else the files the scenario names (relative to its file), else none, so the batch's own
/// apply. Each set of files is read once however many scenarios share it.
pub fn attach_controllers(
    scenarios: &mut [BatchScenario],
    overrides: &ControllerFiles,
) -> Result<(), ControllerFileError> {
    let mut loaded: HashMap<ControllerFiles, Controllers> = HashMap::new();
    for s in scenarios {
        let files = overrides.or(&s.scenario.controllers.files(s.source.as_deref()));
        if files.is_empty() {
            continue;
        }
        let controllers = match loaded.get(&files) {
            Some(c) => c.clone(),
            None => {
                let c = Controllers::resolve(&files, &ControllerFiles::default())?;
                loaded.insert(files, c.clone());
                c
            }
        };
        s.controllers = Some(controllers);
    }
    Ok(())
}

fn find_ron_files(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            find_ron_files(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "ron") {
            out.push(path);
        }
    }
    Ok(())
}

/// Appends the file stem (or a counter) to labels that occur more than once.
pub(crate) fn make_labels_unique(scenarios: &mut [BatchScenario]) {
    for i in 0..scenarios.len() {
        let repeated = scenarios
            .iter()
            .enumerate()
            .any(|(j, other)| j != i && other.scenario.name == scenarios[i].scenario.name);
        if repeated {
            let suffix = scenarios[i]
                .source
                .as_deref()
                .and_then(Path::file_stem)
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| i.to_string());
            scenarios[i].label = format!("{} ({suffix})", scenarios[i].scenario.name);
        }
    }
}

/// Why one run of a batch could not be built: which run, and the controller problem as the
/// source (the report lists it through [`crate::error_chain`]).
#[derive(Debug, thiserror::Error)]
#[error("{label} / {method} / seed {seed}")]
struct RunError {
    label: String,
    method: Method,
    seed: u64,
    #[source]
    cause: BindError,
}

/// One run's summary, or why it could not be built.
type RunResult = Result<RunSummary, RunError>;

/// What one layout task gives: its runs by method index, or the layout skipped.
type LayoutRuns = Result<Vec<(usize, RunResult)>, SkippedLayout>;

/// One layout to run: a seed, the (possibly jittered) scenario and its reference length.
struct Layout {
    seed: u64,
    definition: Scenario,
    optimal: Option<f64>,
}

/// Runs every combination of `scenarios` × `config.methods` × `config.seeds` on a rayon pool
/// of `config.threads` threads. Fails only on an unusable configuration (bad jitter, no
/// threads); per-run problems are reported in the [`BatchReport`].
pub fn run_batch(
    scenarios: &[BatchScenario],
    config: &BatchConfig,
    controllers: &Controllers,
) -> Result<BatchReport, BatchError> {
    config.jitter.validate()?;
    let refuse = |why: String| Err(BatchError::Config(why));
    if config.methods.is_empty() {
        return refuse("no methods to run".into());
    }
    if config.threads == Some(0) {
        return refuse("--threads must be at least 1".into());
    }
    let runs = (config.seeds.end.saturating_sub(config.seeds.start) as u128)
        * scenarios.len() as u128
        * config.methods.len() as u128;
    let shard = config.shard;
    // Checked here too: the fields are public, and a count of 0 would divide by zero.
    Shard::new(shard.index, shard.count)?;
    if runs > u128::from(u64::MAX) {
        return refuse(format!(
            "{runs} runs asked for: the work list cannot be numbered"
        ));
    }
    // The limit is on what one process keeps in memory: a shard's runs.
    let shard_runs = runs.div_ceil(u128::from(shard.count));
    if shard_runs > MAX_RUNS as u128 {
        return refuse(format!(
            "{shard_runs} runs asked for; at most {MAX_RUNS} in one batch (or one --shard of it)"
        ));
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = config.threads {
        builder = builder.num_threads(threads);
    }
    let pool = builder.build()?;
    let started = Instant::now();
    let report = pool.install(|| run_in_pool(scenarios, config, controllers));
    Ok(BatchReport {
        threads: pool.current_num_threads(),
        wall_time_s: started.elapsed().as_secs_f64(),
        ..report
    })
}

fn run_in_pool(
    scenarios: &[BatchScenario],
    config: &BatchConfig,
    controllers: &Controllers,
) -> BatchReport {
    // The reference of each scenario as written: whether it is reachable decides whether a
    // jittered layout must be (a jitter that closes the only passage is drawn again).
    let base_optimal: Vec<Option<f64>> = scenarios
        .par_iter()
        .map(|s| {
            config
                .reference
                .then(|| optimal_length(&s.scenario))
                .flatten()
        })
        .collect();
    // The work list (scenario, method, seed) in row order, kept to this shard's positions.
    let methods = config.methods.len() as u64;
    let seed_count = config.seeds.end - config.seeds.start;
    let in_shard = |scenario: usize, method: usize, seed: u64| {
        let position =
            (scenario as u64 * methods + method as u64) * seed_count + (seed - config.seeds.start);
        config.shard.contains(position)
    };
    // Only the layouts some run of this shard drives, in (scenario, seed) order.
    let pairs: Vec<(usize, u64)> = (0..scenarios.len())
        .flat_map(|i| config.seeds.clone().map(move |seed| (i, seed)))
        .filter(|&(i, seed)| (0..config.methods.len()).any(|m| in_shard(i, m, seed)))
        .collect();
    let total_runs = pairs
        .iter()
        .map(|&(i, seed)| {
            (0..config.methods.len())
                .filter(|&m| in_shard(i, m, seed))
                .count() as u64
        })
        .sum();
    let progress = progress_bar(config.progress, total_runs);
    // One pass: each task draws a layout and at once runs its methods, each run a task of its
    // own. No barrier between drawing and running, and single tasks to steal, so no thread
    // waits while another still has work (see docs/batch.md, "Scaling").
    let drawn: Vec<LayoutRuns> = pairs
        .par_iter()
        .with_max_len(1)
        .map(|&(index, seed)| {
            let base = &scenarios[index];
            let wanted: Vec<(usize, Method)> = config
                .methods
                .iter()
                .copied()
                .enumerate()
                .filter(|&(m, _)| in_shard(index, m, seed))
                .collect();
            match run_layout(&base.scenario, base_optimal[index], seed, config) {
                Ok((definition, optimal)) => {
                    let layout = Layout {
                        seed,
                        definition,
                        optimal,
                    };
                    Ok(wanted
                        .par_iter()
                        .with_max_len(1)
                        .map(|&(m, method)| {
                            let controllers = base.controllers.as_ref().unwrap_or(controllers);
                            let row = run_one(&base.label, &layout, method, controllers);
                            progress.inc(1);
                            (m, row)
                        })
                        .collect())
                }
                Err(draws) => {
                    progress.inc(wanted.len() as u64);
                    Err(SkippedLayout {
                        scenario: base.label.clone(),
                        seed,
                        draws,
                    })
                }
            }
        })
        .collect();
    progress.finish_and_clear();

    // Rows in the order of the work list: scenario, then method, then seed.
    let mut rows = Vec::with_capacity(total_runs as usize);
    let mut errors = Vec::new();
    let mut skipped = Vec::new();
    let mut drawn: Vec<(usize, LayoutRuns)> =
        pairs.iter().map(|&(index, _)| index).zip(drawn).collect();
    for group in drawn.chunk_by_mut(|a, b| a.0 == b.0) {
        for m in 0..config.methods.len() {
            for (_, layout) in group.iter_mut() {
                let Ok(runs) = layout else { continue };
                if let Some(at) = runs.iter().position(|(method, _)| *method == m) {
                    match runs.swap_remove(at).1 {
                        Ok(row) => rows.push(row),
                        Err(error) => errors.push(fuzzynav_files::error_chain(&error)),
                    }
                }
            }
        }
        for (_, layout) in group.iter_mut() {
            if let Err(skip) = layout {
                skipped.push(skip.clone());
            }
        }
    }
    BatchReport {
        rows,
        skipped,
        errors,
        threads: 0,
        wall_time_s: 0.0,
    }
}

/// The layout every method of `config` drives for (`base`, `seed`), and its reference length:
/// `base` jittered for the seed (drawn again while it fails validation, or while it closes the
/// way when `base` as written has one, i.e. `base_optimal` is `Some`). `Err(draws)` when every
/// draw failed. Public so that a caller (the suite's failure renders) can rebuild the exact
/// layout of a run from its seed.
pub(crate) fn run_layout(
    base: &Scenario,
    base_optimal: Option<f64>,
    seed: u64,
    config: &BatchConfig,
) -> Result<(Scenario, Option<f64>), u32> {
    let jitter = &config.jitter;
    let must_reach = config.reference && base_optimal.is_some();
    let mut optimal = base_optimal;
    let result = jitter.apply(base, seed, |candidate| {
        if !(config.reference && jitter.moves_anything()) {
            return true;
        }
        optimal = optimal_length(candidate);
        optimal.is_some() || !must_reach
    });
    match result {
        Jittered::Layout { scenario, .. } => Ok((*scenario, optimal)),
        Jittered::Skipped { draws } => Err(draws),
    }
}

/// One run with the trace off (a batch only keeps the summary).
fn run_one(label: &str, layout: &Layout, method: Method, controllers: &Controllers) -> RunResult {
    let started = Instant::now();
    let mut sim = build_simulation(&layout.definition, method, Some(layout.seed), controllers)
        .map_err(|cause| RunError {
            label: label.to_owned(),
            method,
            seed: layout.seed,
            cause,
        })?;
    sim.set_record_trace(false);
    sim.run_to_end();
    let wall = started.elapsed().as_secs_f64();
    let mut row = RunSummary::from_simulation(label, method, layout.seed, &sim, wall);
    row.set_optimal_length(layout.optimal);
    Ok(row)
}

/// A bar on stderr when asked for and stderr is a terminal; a hidden one otherwise.
fn progress_bar(wanted: bool, total: u64) -> ProgressBar {
    use std::io::IsTerminal;
    if !(wanted && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}")
    {
        bar.set_style(style);
    }
    bar
}
