//! Automatic tuning (`fuzzynav::tune`): every vector the optimiser can propose maps to a valid
//! controller, the defaults are the search's starting point, and a search interrupted and
//! resumed from its checkpoint ends exactly where an uninterrupted one does, on any number of
//! threads.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fuzzynav::batch::jitter::Jitter;
use fuzzynav::fuzzy::{Engine, Shape, Term};
use fuzzynav::nav::{ControllerKind, Controllers, Method};
use fuzzynav::scenario::Scenario;
use fuzzynav::tune::{
    Checkpoint, GenerationRow, Observer, Quiet, SearchSpace, TuneConfig, TuneError, TuneProblem,
    TuneResult, cases_from_scenarios, tune,
};
use proptest::prelude::*;

fn every_variable(engine: &Engine) -> Vec<String> {
    engine
        .inputs()
        .iter()
        .map(|v| v.name().to_string())
        .chain(engine.outputs().iter().map(|v| v.name().to_string()))
        .collect()
}

fn all_terms(engine: &Engine) -> Vec<((f64, f64), Vec<Term>)> {
    engine
        .inputs()
        .iter()
        .map(|v| (v.range(), v.terms().to_vec()))
        .chain(
            engine
                .outputs()
                .iter()
                .map(|v| (v.range(), v.terms().to_vec())),
        )
        .collect()
}

/// The finite parameters of a shape, in the order that must hold (a Ramp in either direction).
fn ordered(shape: &Shape) -> Vec<f64> {
    match shape.clone() {
        Shape::Ramp { start, end } => vec![start.min(end), start.max(end)],
        Shape::Gaussian { mean, .. } => vec![mean],
        other => other
            .params()
            .into_iter()
            .filter(|v| v.is_finite())
            .collect(),
    }
}

/// Checks what "valid" means for a tuned engine, beyond the engine accepting it.
fn assert_valid(tuned: &Engine, base: &Engine) {
    for ((range, terms), (_, base_terms)) in all_terms(tuned).iter().zip(all_terms(base)) {
        for (term, base_term) in terms.iter().zip(&base_terms) {
            term.shape
                .validate(*range)
                .unwrap_or_else(|e| panic!("{}: {e}", term.name));
            assert_eq!(term.name, base_term.name);
            assert_eq!(term.shape.kind(), base_term.shape.kind());
            let p = ordered(&term.shape);
            assert!(p.windows(2).all(|w| w[0] <= w[1]), "{}: {p:?}", term.name);
            if !matches!(term.shape, Shape::Constant { .. }) {
                assert!(
                    p.iter().all(|v| *v >= range.0 && *v <= range.1),
                    "{} {p:?} outside {range:?}",
                    term.name
                );
            }
            // Shoulders and infinite vertices keep their form.
            let ties = |ps: &[f64]| -> Vec<bool> { ps.windows(2).map(|w| w[0] == w[1]).collect() };
            assert_eq!(
                ties(&term.shape.params()),
                ties(&base_term.shape.params()),
                "{}",
                term.name
            );
        }
    }
    for rule in tuned.rules() {
        assert!((0.0..=1.0).contains(&rule.weight()));
    }
    // And what it writes, fuzzylite's format, reads back.
    let again = Engine::from_fll(&tuned.to_fll()).expect("the tuned FLL imports");
    assert_eq!(again.rules().len(), base.rules().len());
}

fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -8.0..8.0f64,
        2 => -60.0..60.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e308),
        1 => Just(-1e308),
        1 => Just(0.0),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn every_vector_gives_a_valid_controller(
        which in 0usize..3,
        z in prop::collection::vec(coordinate(), 0..160),
    ) {
        let controllers = Controllers::defaults().expect("the defaults load");
        let base = controllers.get(ControllerKind::ALL[which]).as_ref().clone();
        let space = SearchSpace::new(&base, &every_variable(&base), true)
            .expect("every variable can be tuned");
        let mut vector = z.clone();
        vector.resize(space.dimensions(), z.first().copied().unwrap_or(0.0));
        let tuned = space.decode(&vector).expect("every vector decodes");
        assert_valid(&tuned, &base);
    }
}

#[test]
fn the_search_starts_at_the_default_controller() {
    let controllers = Controllers::defaults().expect("the defaults load");
    for kind in ControllerKind::ALL {
        let base = controllers.get(kind).as_ref().clone();
        let space = SearchSpace::new(&base, &every_variable(&base), true).expect("space");
        let start = space.decode(&space.encode()).expect("decodes");
        for ((range, terms), (_, base_terms)) in all_terms(&start).iter().zip(all_terms(&base)) {
            for (term, base_term) in terms.iter().zip(&base_terms) {
                for (a, b) in term.shape.params().iter().zip(base_term.shape.params()) {
                    let close = a == &b || (a - b).abs() <= 1e-9 * (range.1 - range.0);
                    assert!(close, "{kind:?} {}: {a} vs {b}", term.name);
                }
            }
        }
        let weights: Vec<f64> = start.rules().iter().map(|r| r.weight()).collect();
        assert!(weights.iter().all(|w| *w == 1.0), "{weights:?}");
    }
}

#[test]
fn terms_whose_parameters_are_not_places_stay_as_they_are() {
    // A Bell's width and slope, a Sigmoid's slope: not places on the axis, so not tuned.
    let base = Engine::from_fll(
        "Engine: curved
InputVariable: x
  enabled: true
  range: 0 10
  term: mid Bell 5 2 3
  term: up Sigmoid 7 1.5
  term: low Triangle 0 2 4
OutputVariable: y
  enabled: true
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 200
  default: nan
  term: a Triangle 0 0.2 0.5
  term: b Triangle 0.5 0.8 1
RuleBlock:
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if x is mid then y is a
  rule: if x is up then y is b
  rule: if x is low then y is a
",
    )
    .expect("the engine loads");
    let space = SearchSpace::new(&base, &["x".to_string()], false).expect("the triangle is tuned");
    let tuned = space
        .decode(&vec![0.7; space.dimensions()])
        .expect("decodes");
    let terms = tuned.inputs()[0].terms();
    assert_eq!(terms[0].shape, base.inputs()[0].terms()[0].shape);
    assert_eq!(terms[1].shape, base.inputs()[0].terms()[1].shape);
    assert_ne!(
        terms[2].shape,
        base.inputs()[0].terms()[2].shape,
        "the triangle moves"
    );
}

#[test]
fn unknown_variables_and_empty_spaces_are_refused() {
    let controllers = Controllers::defaults().expect("the defaults load");
    let base = controllers.get(ControllerKind::VirtualTargets);
    assert!(matches!(
        SearchSpace::new(base, &["d_up".to_string()], false),
        Err(TuneError::UnknownVariable { .. })
    ));
    assert!(matches!(
        SearchSpace::new(base, &[], false),
        Err(TuneError::NothingToTune)
    ));
    let wrong_method = TuneConfig::new(
        ControllerKind::VirtualTargets,
        Method::Proposed,
        vec!["d_front".into()],
    );
    assert!(matches!(
        wrong_method.validate(),
        Err(TuneError::Invalid(_))
    ));
}

/// A search small enough for the dev profile: the baseline's front distance terms on the
/// simple field, two jittered training runs and one validation run.
fn small_problem(threads: usize) -> TuneProblem {
    let scenario =
        Scenario::load(Path::new("scenarios/simple_field.ron")).expect("the scenario loads");
    let jitter = Jitter {
        start_m: 0.3,
        target_m: 0.3,
        sonar_noise_std_m: Some(0.02),
        ..Jitter::default()
    };
    let train = cases_from_scenarios(std::slice::from_ref(&scenario), 0..2, &jitter)
        .expect("training runs");
    let validation = cases_from_scenarios(&[scenario], 100..101, &jitter).expect("validation");
    let mut config = TuneConfig::new(
        ControllerKind::VirtualTargets,
        Method::Baseline,
        vec!["d_front".into()],
    );
    config.rule_weights = true;
    config.generations = 3;
    config.population = Some(4);
    config.sigma = 0.5;
    config.seed = 7;
    config.threads = Some(threads);
    TuneProblem {
        config,
        controllers: Controllers::defaults().expect("the defaults load"),
        train,
        validation,
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("fuzzynav-tune-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Everything but the wall time.
fn same_result(a: &TuneResult, b: &TuneResult) {
    assert_eq!(a.engine.to_fll(), b.engine.to_fll());
    assert_eq!(a.best_generation, b.best_generation);
    assert_eq!(a.after_validation, b.after_validation);
    assert_eq!(a.before_validation, b.before_validation);
    let strip = |rows: &[GenerationRow]| -> Vec<GenerationRow> {
        rows.iter()
            .map(|r| GenerationRow {
                wall_time_s: 0.0,
                ..r.clone()
            })
            .collect()
    };
    assert_eq!(strip(&a.rows), strip(&b.rows));
}

/// Cancels the search once it has seen `after` generations (row 0 included) and `runs` more
/// runs: an interruption in the middle of a generation.
struct StopMidway {
    after: usize,
    runs: usize,
    seen: AtomicUsize,
    runs_since: AtomicUsize,
}

impl Observer for StopMidway {
    fn run_done(&self) {
        if self.seen.load(Ordering::SeqCst) >= self.after {
            self.runs_since.fetch_add(1, Ordering::SeqCst);
        }
    }
    fn generation_done(&self, _row: &GenerationRow) {
        self.seen.fetch_add(1, Ordering::SeqCst);
    }
    fn cancelled(&self) -> bool {
        self.runs_since.load(Ordering::SeqCst) >= self.runs
    }
}

/// Counts the runs a search makes.
struct CountRuns(AtomicUsize);

impl Observer for CountRuns {
    fn run_done(&self) {
        self.0.fetch_add(1, Ordering::SeqCst);
    }
}

#[test]
fn a_resumed_search_ends_where_an_uninterrupted_one_does() {
    let dir = scratch("resume");
    let problem = small_problem(2);
    let whole_runs = CountRuns(AtomicUsize::new(0));
    let whole = tune(&problem, None, Some(&dir.join("whole.json")), &whole_runs).expect("tunes");
    assert_eq!(whole_runs.0.load(Ordering::SeqCst), 36);
    assert_eq!(whole.rows.len(), 4, "row 0 and three generations");
    assert!(whole.rows.iter().all(|r| r.best_train.is_finite()));

    // On one thread, interrupted in generation 2 after three of its runs.
    let mut one_thread = small_problem(1);
    one_thread.config.threads = Some(1);
    let checkpoint = dir.join("interrupted.json");
    let stop = StopMidway {
        after: 2,
        runs: 3,
        seen: AtomicUsize::new(0),
        runs_since: AtomicUsize::new(0),
    };
    let interrupted = tune(&one_thread, None, Some(&checkpoint), &stop);
    assert!(matches!(interrupted, Err(TuneError::Cancelled)));
    let text = std::fs::read_to_string(&checkpoint).expect("the checkpoint was written");
    let saved = Checkpoint::from_json(&text).expect("the checkpoint reads");
    assert_eq!(saved.generations.len(), 1, "generation 1 was complete");

    let counted = CountRuns(AtomicUsize::new(0));
    let resumed = tune(&one_thread, Some(&saved), Some(&checkpoint), &counted).expect("resumes");
    same_result(&whole, &resumed);
    // The replayed generation ran nothing: every run but its 4 × 2 training and 2 × 1
    // validation runs (its best and its mean) of an uninterrupted search's
    // 3 + 3 × 10 + 3.
    assert_eq!(counted.0.load(Ordering::SeqCst), 36 - 10);
    // The finished checkpoint equals the uninterrupted one but for the wall times.
    let finished = Checkpoint::from_json(&std::fs::read_to_string(&checkpoint).expect("reads"))
        .expect("parses");
    let whole_checkpoint =
        Checkpoint::from_json(&std::fs::read_to_string(dir.join("whole.json")).expect("reads"))
            .expect("parses");
    let candidates = |c: &Checkpoint| -> Vec<_> {
        c.generations
            .iter()
            .map(|g| (g.candidates.clone(), g.best.clone(), g.validation))
            .collect()
    };
    assert_eq!(candidates(&finished), candidates(&whole_checkpoint));

    // Another seed is another search: its checkpoint is refused.
    let mut other = small_problem(1);
    other.config.seed = 8;
    assert!(matches!(
        tune(&other, Some(&saved), None, &Quiet),
        Err(TuneError::Checkpoint(_))
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_command_writes_the_fll_the_csv_the_plot_and_the_checkpoint() {
    let dir = scratch("cli");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args([
            "tune",
            "scenarios/simple_field.ron",
            "--vars",
            "d_front",
            "--generations",
            "2",
            "--population",
            "3",
            "--validation-seeds",
            "1000..1001",
            "--out",
        ])
        .arg(&dir)
        .output()
        .expect("fuzzynav runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("validation"), "{stdout}");
    let fll = std::fs::read_to_string(dir.join("tuned.fll")).expect("tuned.fll");
    Engine::from_fll(&fll).expect("the tuned FLL imports");
    let csv = std::fs::read_to_string(dir.join("generations.csv")).expect("generations.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "generation,best_train,mean_train,validation,validation_mean,evaluations,wall_time_s"
    );
    assert_eq!(lines.len(), 4, "header, the start and two generations");
    assert!(lines[3].starts_with("2,"), "{csv}");
    let png = std::fs::read(dir.join("convergence.png")).expect("convergence.png");
    assert_eq!(&png[1..4], b"PNG");
    let checkpoint = std::fs::read_to_string(dir.join("checkpoint.json")).expect("checkpoint");
    assert_eq!(
        Checkpoint::from_json(&checkpoint)
            .expect("reads")
            .generations
            .len(),
        2
    );
    // Training and validation on the same file with meeting seeds are refused.
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .args([
            "tune",
            "scenarios/simple_field.ron",
            "--seeds",
            "0..3",
            "--validation-seeds",
            "2..4",
            "--out",
        ])
        .arg(&dir)
        .output()
        .expect("fuzzynav runs");
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("must not meet"));
    let _ = std::fs::remove_dir_all(&dir);
}
