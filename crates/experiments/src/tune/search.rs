//! The search: CMA-ES (the `cmaes` crate) over a [`SearchSpace`], each candidate scored on the
//! training runs in parallel (rayon: candidates and their runs are tasks of one pool), the best
//! of each generation scored on the validation runs, and a checkpoint after every generation.
//!
//! ## Same seed, same result
//! A candidate's score is a pure function of its vector (its runs are fixed, each run is
//! deterministic, and the score sums the runs in their fixed order), and CMA-ES draws its
//! candidates from a ChaCha RNG seeded with `seed`; so the search is the same for any thread
//! count. The one field that differs is the wall time.
//!
//! ## Checkpoints
//! The crate cannot serialise its state (covariance, paths, RNG). It need not: its state after
//! generation g is a deterministic function of the seed and of the scores it was told. So the
//! checkpoint stores every candidate of every generation and its score as bit patterns (exact,
//! whatever the JSON float parser does), and `--resume` rebuilds the optimiser from the seed
//! and replays those generations, answering each candidate from the stored scores instead of
//! running it: the same candidates come out (checked bit for bit against the checkpoint's
//! best of each generation), the same state follows, and the search goes on exactly as an
//! uninterrupted one would.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use cmaes::{CMAESOptions, DVector};

use super::TuneError;
use super::cases::{Case, ScoreWeights, SetScore, score_set};
use super::space::SearchSpace;
use fuzzynav_fuzzy::Engine;
use fuzzynav_nav::{ControllerKind, Controllers, Method};

/// The checkpoint's `format` field.
pub(crate) const CHECKPOINT_FORMAT: &str = "fuzzynav-tune-checkpoint";
/// The checkpoint's `version` field.
pub(crate) const CHECKPOINT_VERSION: u32 = 1;

/// Which controller a search hands back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Pick {
    /// CMA-ES's final mean, the centre of its search distribution: each candidate's score is
    /// one noisy sample (a run's outcome jumps with small changes), so the best candidate is
    /// partly the luckiest, while the mean averages over the whole population's history.
    #[default]
    Mean,
    /// The generation best with the lowest training score (the first one on ties).
    Best,
}

/// What to tune and how hard; see `docs/tuning.md`.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneConfig {
    /// The controller whose terms (and rule weights) change.
    pub controller: ControllerKind,
    /// The method the runs use (it must use that controller).
    pub method: Method,
    /// Variables (input or output names) whose terms are tuned.
    pub variables: Vec<String>,
    /// Also tune every rule's weight.
    pub rule_weights: bool,
    /// Generations of CMA-ES.
    pub generations: usize,
    /// Candidates per generation; `None` = CMA-ES's default `4 + ⌊3 ln n⌋`.
    pub population: Option<usize>,
    /// The initial step size in the search space's coordinates (a mean gap is 1).
    pub sigma: f64,
    /// Seeds CMA-ES's sampling.
    pub seed: u64,
    /// The score's weights.
    pub weights: ScoreWeights,
    /// Worker threads; `None` = one per core.
    pub threads: Option<usize>,
    /// Which controller is the result.
    pub pick: Pick,
}

impl TuneConfig {
    /// A small search of `controller`'s `variables` with the defaults of `fuzzynav tune`:
    /// 10 generations, CMA-ES's population, sigma 0.3, seed 0, the default weights.
    pub fn new(controller: ControllerKind, method: Method, variables: Vec<String>) -> Self {
        TuneConfig {
            controller,
            method,
            variables,
            rule_weights: false,
            generations: 10,
            population: None,
            sigma: 0.3,
            seed: 0,
            weights: ScoreWeights::default(),
            threads: None,
            pick: Pick::Mean,
        }
    }

    /// Checks the budget, the step size, the weights and that the method uses the controller.
    pub fn validate(&self) -> Result<(), TuneError> {
        self.weights.validate()?;
        if self.generations == 0 {
            return Err(TuneError::Invalid("at least one generation".into()));
        }
        if self.population.is_some_and(|p| p < 2) {
            return Err(TuneError::Invalid("a population of at least 2".into()));
        }
        if !(self.sigma.is_finite() && self.sigma > 0.0) {
            return Err(TuneError::Invalid("sigma must be positive".into()));
        }
        if self.threads == Some(0) {
            return Err(TuneError::Invalid("--threads must be at least 1".into()));
        }
        let uses = match self.controller {
            ControllerKind::VirtualTargets => self.method == Method::Baseline,
            ControllerKind::Behaviour | ControllerKind::Motion => self.method != Method::Baseline,
        };
        if !uses {
            return Err(TuneError::Invalid(format!(
                "the {} method does not use the {} controller",
                self.method,
                self.controller.name()
            )));
        }
        Ok(())
    }
}

/// Everything a search needs: the configuration, the controllers it starts from, and the
/// training and validation runs (disjoint, by the caller's construction).
#[derive(Debug, Clone)]
pub struct TuneProblem {
    /// What to tune.
    pub config: TuneConfig,
    /// The starting controllers; only `config.controller` changes.
    pub controllers: Controllers,
    /// Runs the candidates are scored on.
    pub train: Vec<Case>,
    /// Runs each generation's best is scored on, never seen by the optimiser.
    pub validation: Vec<Case>,
}

/// One row of the generations CSV. Row 0 is the starting controller.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GenerationRow {
    /// 0 for the starting controller, then 1, 2, …
    pub generation: usize,
    /// The lowest training score of the generation.
    pub best_train: f64,
    /// The mean training score of the generation's candidates.
    pub mean_train: f64,
    /// The validation score of the generation's best.
    pub validation: f64,
    /// The validation score of CMA-ES's mean after the generation (row 0: the start).
    pub validation_mean: f64,
    /// Candidates scored so far.
    pub evaluations: u64,
    /// Wall-clock time since the search began (s), resumed runs included; not deterministic.
    pub wall_time_s: f64,
}

/// What a search found.
#[derive(Debug, Clone)]
pub struct TuneResult {
    /// The tuned controller, as `config.pick` says.
    pub engine: Engine,
    /// The generation it came from (for [`Pick::Mean`], the last one).
    pub best_generation: usize,
    /// The starting controller on the training runs.
    pub before_train: SetScore,
    /// The starting controller on the validation runs.
    pub before_validation: SetScore,
    /// The tuned controller on the training runs.
    pub after_train: SetScore,
    /// The tuned controller on the validation runs.
    pub after_validation: SetScore,
    /// Row 0 (the start) and one per generation.
    pub rows: Vec<GenerationRow>,
    /// Why CMA-ES stopped before the last generation, if it did.
    pub stopped: Option<String>,
    /// Candidates per generation.
    pub population: usize,
}

/// One generation as the checkpoint keeps it: bit patterns (`f64::to_bits`), exact.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CheckpointGeneration {
    /// Every candidate scored, sorted by its bits, and its training score.
    pub candidates: Vec<(Vec<u64>, u64)>,
    /// The generation's best vector.
    pub best: Vec<u64>,
    /// Its validation score.
    pub validation: u64,
    /// CMA-ES's mean after the generation.
    pub mean: Vec<u64>,
    /// The mean's validation score.
    pub validation_mean: u64,
    /// Wall time at the end of the generation (s).
    pub wall_time_s: f64,
}

/// The state a search resumes from; see the module documentation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// A digest of everything the search depends on but the generation count: a checkpoint is
    /// refused by another search.
    pub(crate) fingerprint: String,
    /// The CMA-ES seed.
    pub seed: u64,
    /// The generations done, in order.
    pub generations: Vec<CheckpointGeneration>,
    /// Readable copies of the rows (row 0 first), for people; resume uses `generations`.
    pub rows: Vec<GenerationRow>,
}

impl Checkpoint {
    /// Parses a checkpoint file's text and checks its format and version.
    pub fn from_json(text: &str) -> Result<Checkpoint, TuneError> {
        let checkpoint: Checkpoint =
            serde_json::from_str(text).map_err(|e| TuneError::Checkpoint(e.to_string()))?;
        if checkpoint.format != CHECKPOINT_FORMAT || checkpoint.version != CHECKPOINT_VERSION {
            return Err(TuneError::Checkpoint(format!(
                "not a version {CHECKPOINT_VERSION} {CHECKPOINT_FORMAT} file"
            )));
        }
        Ok(checkpoint)
    }
}

/// What a search reports while it runs, and how it is told to stop. Every method has a
/// default that does nothing, so a caller implements only what it shows.
pub trait Observer: Sync {
    /// The runs the search will make from now on (a progress bar's length).
    fn begin(&self, _runs: u64) {}
    /// One simulation run finished.
    fn run_done(&self) {}
    /// A generation finished (replayed ones too).
    fn generation_done(&self, _row: &GenerationRow) {}
    /// Polled between runs: true stops the search with [`TuneError::Cancelled`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// An observer that shows nothing and never cancels.
pub struct Quiet;
impl Observer for Quiet {}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn from_bits(values: &[u64]) -> Vec<f64> {
    values.iter().map(|&b| f64::from_bits(b)).collect()
}

/// FNV-1a, 64 bits: stable across Rust versions and platforms.
fn fnv1a(text: &str) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in text.bytes() {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// The digest of everything the search depends on except the generation count and threads.
fn fingerprint(problem: &TuneProblem) -> String {
    let c = &problem.config;
    let mut text = format!(
        "{:?}|{}|{:?}|{}|{:?}|{}|{}|{:?}\n",
        c.controller,
        c.method,
        c.variables,
        c.rule_weights,
        c.population,
        c.sigma.to_bits(),
        c.seed,
        bits(&[
            c.weights.failure,
            c.weights.efficiency,
            c.weights.oscillation
        ]),
    );
    text.push_str(&problem.controllers.get(c.controller).to_fll());
    for (set, cases) in [
        ("train", &problem.train),
        ("validation", &problem.validation),
    ] {
        for case in cases.iter() {
            text.push_str(&format!(
                "{set}|{}|{}|{:?}|{:?}\n",
                case.label,
                case.seed,
                case.optimal_length_m.map(f64::to_bits),
                case.scenario
            ));
        }
    }
    format!("{:016x}", fnv1a(&text))
}

/// Counts runs for the observer and polls its cancel flag into an `AtomicBool`.
struct Relay<'a> {
    observer: &'a dyn Observer,
    cancel: AtomicBool,
    runs: AtomicU64,
}

impl Relay<'_> {
    fn cancelled(&self) -> bool {
        if self.observer.cancelled() {
            self.cancel.store(true, Ordering::Relaxed);
        }
        self.cancel.load(Ordering::Relaxed)
    }

    fn run_done(&self) {
        self.runs.fetch_add(1, Ordering::Relaxed);
        self.observer.run_done();
        self.cancelled();
    }
}

/// Scores `engine` (as `problem.config.controller`) on `cases`.
fn score_engine(
    problem: &TuneProblem,
    engine: &Engine,
    cases: &[Case],
    relay: &Relay<'_>,
) -> Result<Option<SetScore>, TuneError> {
    let mut controllers = problem.controllers.clone();
    controllers.set(
        problem.config.controller,
        std::sync::Arc::new(engine.clone()),
    );
    score_set(
        cases,
        problem.config.method,
        &controllers,
        &problem.config.weights,
        &relay.cancel,
        &|| relay.run_done(),
    )
}

/// Runs the search (or resumes it from `resume`), writing `checkpoint` (atomically) after
/// every generation when a path is given.
pub fn tune(
    problem: &TuneProblem,
    resume: Option<&Checkpoint>,
    checkpoint: Option<&Path>,
    observer: &dyn Observer,
) -> Result<TuneResult, TuneError> {
    problem.config.validate()?;
    if problem.train.is_empty() || problem.validation.is_empty() {
        return Err(TuneError::Invalid(
            "both the training and the validation set need runs".into(),
        ));
    }
    let base = problem.controllers.get(problem.config.controller).as_ref();
    let space = SearchSpace::new(base, &problem.config.variables, problem.config.rule_weights)?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = problem.config.threads {
        builder = builder.num_threads(threads);
    }
    let pool = builder
        .build()
        .map_err(|e| TuneError::Invalid(format!("starting the worker threads: {e}")))?;
    pool.install(|| search(problem, &space, resume, checkpoint, observer))
}

fn search(
    problem: &TuneProblem,
    space: &SearchSpace,
    resume: Option<&Checkpoint>,
    checkpoint_path: Option<&Path>,
    observer: &dyn Observer,
) -> Result<TuneResult, TuneError> {
    let started = Instant::now();
    let config = &problem.config;
    let fingerprint = fingerprint(problem);
    let replayed = replayed_generations(resume, &fingerprint, config.seed)?;
    let wall_offset = replayed.last().map_or(0.0, |g| g.wall_time_s);
    let options = cma_options(space, config);
    let population = options.population_size;
    let relay = Relay {
        observer,
        cancel: AtomicBool::new(false),
        runs: AtomicU64::new(0),
    };
    relay
        .observer
        .begin(expected_runs(problem, population, replayed.len()));

    let base = space.base().clone();
    let cancelled = || TuneError::Cancelled;
    let before_train =
        score_engine(problem, &base, &problem.train, &relay)?.ok_or_else(cancelled)?;
    let before_validation =
        score_engine(problem, &base, &problem.validation, &relay)?.ok_or_else(cancelled)?;
    let elapsed = |started: &Instant| wall_offset + started.elapsed().as_secs_f64();
    let mut rows = vec![GenerationRow {
        generation: 0,
        best_train: before_train.score,
        mean_train: before_train.score,
        validation: before_validation.score,
        validation_mean: before_validation.score,
        evaluations: 0,
        wall_time_s: if resume.is_some() {
            resume
                .and_then(|c| c.rows.first())
                .map_or(0.0, |r| r.wall_time_s)
        } else {
            elapsed(&started)
        },
    }];
    observer.generation_done(&rows[0]);

    // Scores the checkpoint already knows, by the candidate's bits.
    let known: HashMap<Vec<u64>, u64> = replayed
        .iter()
        .flat_map(|g| g.candidates.iter().cloned())
        .collect();
    let scored: Mutex<Vec<(Vec<u64>, u64)>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<TuneError>> = Mutex::new(None);
    let objective = |x: &DVector<f64>| -> f64 {
        let key = bits(x.as_slice());
        let score = match known.get(&key) {
            Some(&score) => f64::from_bits(score),
            None => {
                if relay.cancelled() {
                    return f64::NAN;
                }
                let scored = space
                    .decode(x.as_slice())
                    .and_then(|engine| score_engine(problem, &engine, &problem.train, &relay));
                match scored {
                    Ok(Some(set)) => set.score,
                    Ok(None) => return f64::NAN,
                    Err(error) => {
                        if let Ok(mut slot) = failure.lock() {
                            slot.get_or_insert(error);
                        }
                        relay.cancel.store(true, Ordering::Relaxed);
                        return f64::NAN;
                    }
                }
            }
        };
        if let Ok(mut list) = scored.lock() {
            list.push((key, score.to_bits()));
        }
        score
    };
    let mut cmaes = options
        .build(&objective)
        .map_err(|e| TuneError::Invalid(format!("CMA-ES options: {e:?}")))?;

    let mut generations: Vec<CheckpointGeneration> = Vec::new();
    let mut stopped = None;
    for generation in 1..=config.generations {
        if let Ok(mut list) = scored.lock() {
            list.clear();
        }
        let termination = cmaes.next_parallel();
        if let Some(error) = failure.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(error);
        }
        if relay.cancelled() {
            return Err(TuneError::Cancelled);
        }
        let mut candidates = scored
            .lock()
            .map(|mut list| std::mem::take(&mut *list))
            .unwrap_or_default();
        candidates.sort();
        let best = cmaes
            .current_best_individual()
            .map(|individual| (individual.point.as_slice().to_vec(), individual.value))
            .ok_or(TuneError::NoBestCandidate)?;
        let best_bits = bits(&best.0);
        let mean = cmaes.mean().as_slice().to_vec();
        let mean_bits = bits(&mean);
        let (validation, validation_mean, wall_time_s) = match replayed.get(generation - 1) {
            Some(done) => {
                if done.best != best_bits || done.mean != mean_bits {
                    return Err(TuneError::Checkpoint(format!(
                        "replaying generation {generation} gave another best candidate or mean \
                         than the checkpoint recorded"
                    )));
                }
                (
                    f64::from_bits(done.validation),
                    f64::from_bits(done.validation_mean),
                    done.wall_time_s,
                )
            }
            None => {
                let validate = |point: &[f64]| -> Result<f64, TuneError> {
                    let engine = space.decode(point)?;
                    Ok(score_engine(problem, &engine, &problem.validation, &relay)?
                        .ok_or(TuneError::Cancelled)?
                        .score)
                };
                let of_best = validate(&best.0)?;
                let of_mean = validate(&mean)?;
                (of_best, of_mean, elapsed(&started))
            }
        };
        let mean_train = candidates
            .iter()
            .map(|(_, s)| f64::from_bits(*s))
            .sum::<f64>()
            / candidates.len().max(1) as f64;
        let row = GenerationRow {
            generation,
            best_train: best.1,
            mean_train,
            validation,
            validation_mean,
            evaluations: cmaes.function_evals() as u64,
            wall_time_s,
        };
        generations.push(CheckpointGeneration {
            candidates,
            best: best_bits,
            validation: validation.to_bits(),
            mean: mean_bits,
            validation_mean: validation_mean.to_bits(),
            wall_time_s,
        });
        rows.push(row);
        if let Some(path) = checkpoint_path {
            write_checkpoint(path, &fingerprint, config.seed, &generations, &rows)?;
        }
        observer.generation_done(rows.last().unwrap_or(&rows[0]));
        if let Some(data) = termination {
            stopped = Some(
                data.reasons
                    .iter()
                    .map(|r| r.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            );
            break;
        }
    }

    let (chosen, point) = chosen_generation(config.pick, &generations, &rows)?;
    let engine = space.decode(&from_bits(&point))?;
    let after_train =
        score_engine(problem, &engine, &problem.train, &relay)?.ok_or(TuneError::Cancelled)?;
    let after_validation =
        score_engine(problem, &engine, &problem.validation, &relay)?.ok_or(TuneError::Cancelled)?;
    Ok(TuneResult {
        engine,
        best_generation: chosen + 1,
        before_train,
        before_validation,
        after_train,
        after_validation,
        rows,
        stopped,
        population,
    })
}

/// The generations a resumed search replays, after checking that the checkpoint was written
/// by this very search: replaying another one's scores would give a silently wrong result.
fn replayed_generations<'a>(
    resume: Option<&'a Checkpoint>,
    fingerprint: &str,
    seed: u64,
) -> Result<&'a [CheckpointGeneration], TuneError> {
    let Some(checkpoint) = resume else {
        return Ok(&[]);
    };
    if checkpoint.fingerprint != fingerprint || checkpoint.seed != seed {
        return Err(TuneError::Checkpoint(
            "the checkpoint belongs to another search (controller, variables, runs, \
             population, sigma, weights or seed differ)"
                .into(),
        ));
    }
    Ok(&checkpoint.generations)
}

/// CMA-ES set up to run for exactly the generations asked for: the library's own
/// convergence tests are off, so a search's length does not depend on noise in the scores.
fn cma_options(space: &SearchSpace, config: &TuneConfig) -> CMAESOptions {
    let options = CMAESOptions::new(space.encode(), config.sigma)
        .seed(config.seed)
        .tol_fun(0.0)
        .tol_fun_hist(0.0)
        .tol_stagnation(usize::MAX / 2);
    match config.population {
        Some(population) => options.population_size(population),
        None => options,
    }
}

/// How many simulation runs the observer's progress bar should expect: every live
/// generation scores its population on the training set and two points on the validation
/// set, and the base and the chosen controller are scored once on both sets.
fn expected_runs(problem: &TuneProblem, population: usize, replayed: usize) -> u64 {
    let live_generations = problem.config.generations.saturating_sub(replayed) as u64;
    let train = problem.train.len() as u64;
    let validation = problem.validation.len() as u64;
    live_generations * (population as u64 * train + 2 * validation) + 2 * (train + validation)
}

/// Writes the search so far where `tune --resume` can pick it up; atomically, so a search
/// killed mid-write leaves the previous checkpoint intact.
fn write_checkpoint(
    path: &Path,
    fingerprint: &str,
    seed: u64,
    generations: &[CheckpointGeneration],
    rows: &[GenerationRow],
) -> Result<(), TuneError> {
    let state = Checkpoint {
        format: CHECKPOINT_FORMAT.into(),
        version: CHECKPOINT_VERSION,
        fingerprint: fingerprint.to_owned(),
        seed,
        generations: generations.to_vec(),
        rows: rows.to_vec(),
    };
    let text =
        serde_json::to_string_pretty(&state).map_err(|e| TuneError::Checkpoint(e.to_string()))?;
    fuzzynav_files::write_atomically(path, text.as_bytes())?;
    Ok(())
}

/// The generation whose point the search returns, and that point's bits: with `Pick::Best`
/// the first generation best with the lowest training score, with `Pick::Mean` the last mean.
fn chosen_generation(
    pick: Pick,
    generations: &[CheckpointGeneration],
    rows: &[GenerationRow],
) -> Result<(usize, Vec<u64>), TuneError> {
    let (best_index, _) = generations
        .iter()
        .zip(&rows[1..])
        .enumerate()
        .fold(None, |acc: Option<(usize, f64)>, (i, (_, row))| match acc {
            Some((_, score)) if score <= row.best_train => acc,
            _ => Some((i, row.best_train)),
        })
        .ok_or(TuneError::NoGeneration)?;
    Ok(match pick {
        Pick::Best => (best_index, generations[best_index].best.clone()),
        Pick::Mean => {
            let last = generations.len() - 1;
            (last, generations[last].mean.clone())
        }
    })
}
