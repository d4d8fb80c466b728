//! The "Tune…" window: a small automatic tuning (`crate::tune`) of one controller on the
//! current scenario and a few jittered copies of it, in a background thread, with a progress
//! bar and Cancel; then a before/after comparison per run and Apply, which swaps the tuned
//! engine into the running navigators (as the tuning panel's edits do). Until Apply the
//! controllers are not touched, so Cancel, or closing the window, leaves them as they were.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::thread::JoinHandle;

use egui::{Color32, Ui};

use crate::app::change::Change;
use crate::app::session::Session;
use crate::app::view::Notice;
use crate::batch::jitter::Jitter;
use crate::fuzzy::Engine;
use crate::nav::{ControllerKind, Method};
use crate::scenario::Scenario;
use crate::tune::{
    Case, GenerationRow, Observer, SetScore, TuneConfig, TuneError, TuneProblem, TuneResult,
    cases_from_scenarios, tune,
};

/// What the background thread shares with the window.
#[derive(Debug, Default)]
struct Shared {
    cancel: AtomicBool,
    runs_done: AtomicU64,
    runs_total: AtomicU64,
    generation: AtomicUsize,
}

/// The observer the search thread reports to.
struct Relay(Arc<Shared>);

impl Observer for Relay {
    fn begin(&self, runs: u64) {
        self.0.runs_total.store(runs, Ordering::Relaxed);
    }
    fn run_done(&self) {
        self.0.runs_done.fetch_add(1, Ordering::Relaxed);
    }
    fn generation_done(&self, row: &GenerationRow) {
        self.0.generation.store(row.generation, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.0.cancel.load(Ordering::Relaxed)
    }
}

/// A tuning in progress.
struct Job {
    shared: Arc<Shared>,
    handle: JoinHandle<Result<TuneResult, TuneError>>,
    kind: ControllerKind,
    generations: usize,
    train: Vec<Case>,
    validation: Vec<Case>,
}

/// One row of the before/after comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// `NAME #SEED`, and whether it was a training or a validation run.
    pub label: String,
    /// Training or validation.
    pub validation: bool,
    /// The run's own score before and after.
    pub score: (f64, f64),
    /// Whether it reached the target before and after.
    pub reached: (bool, bool),
    /// Lt (m) before and after.
    pub course_length_m: (f64, f64),
}

/// A finished tuning, waiting for Apply.
#[derive(Debug, Clone)]
pub struct Finished {
    /// The controller it tuned.
    pub kind: ControllerKind,
    /// The tuned engine.
    pub engine: Engine,
    /// Training and validation scores, before and after.
    pub train: (f64, f64),
    /// Validation score before and after.
    pub validation: (f64, f64),
    /// Per run.
    pub rows: Vec<Comparison>,
}

/// The window's state between frames.
pub struct TunePanel {
    /// Whether the window is shown.
    pub open: bool,
    /// The controller to tune.
    pub kind: ControllerKind,
    /// The variables whose terms are tuned (by name).
    pub variables: Vec<String>,
    /// Also tune rule weights.
    pub rule_weights: bool,
    /// Generations of CMA-ES.
    pub generations: usize,
    /// Candidates per generation.
    pub population: usize,
    /// Jittered training copies of the scenario (run seeds 0..n).
    pub copies: u64,
    /// Jittered validation copies (run seeds 1000..1000+n).
    pub validation_copies: u64,
    job: Option<Job>,
    /// The last finished tuning, until applied or replaced.
    pub finished: Option<Finished>,
    /// What happened last (cancelled, failed, applied).
    pub status: Option<String>,
}

impl Default for TunePanel {
    /// The baseline's virtual-targets distances, 4 generations of 6, 3 + 2 copies: a few
    /// seconds on a laptop.
    fn default() -> Self {
        TunePanel {
            open: false,
            kind: ControllerKind::VirtualTargets,
            variables: vec!["d_left".into(), "d_front".into(), "d_right".into()],
            rule_weights: false,
            generations: 4,
            population: 6,
            copies: 3,
            validation_copies: 2,
            job: None,
            finished: None,
            status: None,
        }
    }
}

impl TunePanel {
    /// Whether a tuning runs in the background.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// Raises the cancel flag of the running tuning; the thread stops at its next run.
    pub fn cancel(&mut self) {
        if let Some(job) = &self.job {
            job.shared.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// The share of the runs done, for the progress bar.
    pub fn progress(&self) -> Option<f32> {
        self.job.as_ref().map(|job| {
            let total = job.shared.runs_total.load(Ordering::Relaxed).max(1);
            job.shared.runs_done.load(Ordering::Relaxed) as f32 / total as f32
        })
    }
}

/// The method that runs `kind`: the window's if it uses it, else the one that does.
fn method_for(kind: ControllerKind, current: Method) -> Method {
    match kind {
        ControllerKind::VirtualTargets => Method::Baseline,
        _ if current == Method::Baseline => Method::Proposed,
        _ => current,
    }
}

/// Starts the tuning the panel describes on `scenario`, from the session's controllers and
/// with its method.
pub fn start(tuner: &mut TunePanel, session: &Session, scenario: &Scenario) {
    let panel = &*tuner;
    let jitter = Jitter {
        start_m: 0.2,
        target_m: 0.2,
        sonar_noise_std_m: Some(0.02),
        ..Jitter::default()
    };
    let scenarios = std::slice::from_ref(scenario);
    let cases = cases_from_scenarios(scenarios, 0..panel.copies, &jitter).and_then(|train| {
        cases_from_scenarios(scenarios, 1000..1000 + panel.validation_copies, &jitter)
            .map(|validation| (train, validation))
    });
    let (train, validation) = match cases {
        Ok(cases) => cases,
        Err(error) => {
            tuner.status = Some(format!("cannot tune: {}", crate::error_chain(&error)));
            return;
        }
    };
    let mut config = TuneConfig::new(
        panel.kind,
        method_for(panel.kind, session.method),
        panel.variables.clone(),
    );
    config.rule_weights = panel.rule_weights;
    config.generations = panel.generations;
    config.population = Some(panel.population);
    let problem = TuneProblem {
        config,
        controllers: session.controllers.clone(),
        train: train.clone(),
        validation: validation.clone(),
    };
    let shared = Arc::new(Shared::default());
    let relay = Relay(shared.clone());
    let (kind, generations) = (panel.kind, panel.generations);
    let handle = std::thread::spawn(move || tune(&problem, None, None, &relay));
    tuner.finished = None;
    tuner.status = None;
    tuner.job = Some(Job {
        shared,
        handle,
        kind,
        generations,
        train,
        validation,
    });
}

/// The comparison rows of a finished search.
fn comparison(
    train: &[Case],
    validation: &[Case],
    result: &TuneResult,
    weights: &crate::tune::ScoreWeights,
) -> Vec<Comparison> {
    let rows = |cases: &[Case], before: &SetScore, after: &SetScore, validation: bool| {
        cases
            .iter()
            .zip(before.runs.iter().zip(&after.runs))
            .map(|(case, (b, a))| Comparison {
                label: case.label.clone(),
                validation,
                score: (
                    SetScore::from_runs(vec![*b], weights).score,
                    SetScore::from_runs(vec![*a], weights).score,
                ),
                reached: (b.reached, a.reached),
                course_length_m: (b.course_length_m, a.course_length_m),
            })
            .collect::<Vec<_>>()
    };
    let mut all = rows(train, &result.before_train, &result.after_train, false);
    all.extend(rows(
        validation,
        &result.before_validation,
        &result.after_validation,
        true,
    ));
    all
}

/// Collects a finished background job (called every frame).
pub(crate) fn poll(tuner: &mut TunePanel) {
    let done = tuner
        .job
        .as_ref()
        .is_some_and(|job| job.handle.is_finished());
    if !done {
        return;
    }
    let Some(job) = tuner.job.take() else {
        return;
    };
    match job.handle.join() {
        Ok(Ok(result)) => {
            let weights = crate::tune::ScoreWeights::default();
            tuner.finished = Some(Finished {
                kind: job.kind,
                train: (result.before_train.score, result.after_train.score),
                validation: (
                    result.before_validation.score,
                    result.after_validation.score,
                ),
                rows: comparison(&job.train, &job.validation, &result, &weights),
                engine: result.engine,
            });
            tuner.status = Some(format!(
                "done: {} generation{} of {}; Apply to use it",
                job.generations,
                if job.generations == 1 { "" } else { "s" },
                job.kind.name()
            ));
        }
        Ok(Err(TuneError::Cancelled)) => {
            tuner.status = Some("cancelled: the controller is unchanged".into());
        }
        Ok(Err(error)) => {
            tuner.status = Some(format!("tuning failed: {}", crate::error_chain(&error)));
        }
        Err(_) => tuner.status = Some("the tuning thread failed".into()),
    }
}

/// Hands the finished engine over to be swapped into the controllers and the running
/// navigators (the tuner holds neither), with the message that says so.
pub fn apply(tuner: &mut TunePanel) -> Vec<Change> {
    let Some(finished) = tuner.finished.take() else {
        return Vec::new();
    };
    let message = Notice::info(format!(
        "{} controller tuned (validation score {:.4} -> {:.4})",
        finished.kind.name(),
        finished.validation.0,
        finished.validation.1
    ));
    tuner.status = Some("applied".into());
    vec![
        Change::ControllerTuned(finished.kind, Box::new(finished.engine)),
        message.into(),
    ]
}

/// The Tune window, when open. Closing it cancels a running tuning.
/// Returns what Apply hands over.
pub(crate) fn tune_window_ui(
    ctx: &egui::Context,
    tuner: &mut TunePanel,
    session: &Session,
    scenario: &Scenario,
) -> Vec<Change> {
    poll(tuner);
    if !tuner.open {
        return Vec::new();
    }
    let mut open = true;
    let changes = egui::Window::new("Tune")
        .open(&mut open)
        .default_width(460.0)
        .show(ctx, |ui| tune_ui(ui, tuner, session, scenario))
        .and_then(|response| response.inner)
        .unwrap_or_default();
    if !open {
        tuner.cancel();
        tuner.open = false;
    }
    if tuner.running() {
        ctx.request_repaint();
    }
    changes
}

/// The window's contents: what to tune, the budget, Tune/Cancel, progress, the comparison
/// and Apply. Returns what Apply hands over (see [`apply`]).
pub(crate) fn tune_ui(
    ui: &mut Ui,
    tuner: &mut TunePanel,
    session: &Session,
    scenario: &Scenario,
) -> Vec<Change> {
    let running = tuner.running();
    ui.add_enabled_ui(!running, |ui| {
        ui.horizontal(|ui| {
            for kind in ControllerKind::ALL {
                if ui
                    .selectable_label(tuner.kind == kind, super::tuning::kind_label(kind))
                    .clicked()
                    && tuner.kind != kind
                {
                    tuner.kind = kind;
                    tuner.variables.clear();
                }
            }
        });
        let engine = session.controllers.get(tuner.kind).clone();
        ui.horizontal_wrapped(|ui| {
            ui.label("terms of:");
            let names = engine
                .inputs()
                .iter()
                .map(|v| v.name())
                .chain(engine.outputs().iter().map(|v| v.name()));
            for name in names {
                let mut on = tuner.variables.iter().any(|v| v == name);
                if ui.checkbox(&mut on, name).changed() {
                    if on {
                        tuner.variables.push(name.to_string());
                    } else {
                        tuner.variables.retain(|v| v != name);
                    }
                }
            }
            ui.checkbox(&mut tuner.rule_weights, "rule weights");
        });
        ui.horizontal(|ui| {
            // Each value labelled, so a screen reader (and the UI tests) can name it.
            let label = ui.label("generations");
            ui.add(egui::DragValue::new(&mut tuner.generations).range(1..=50))
                .labelled_by(label.id);
            let label = ui.label("population");
            ui.add(egui::DragValue::new(&mut tuner.population).range(2..=40))
                .labelled_by(label.id);
            let label = ui.label("copies");
            ui.add(egui::DragValue::new(&mut tuner.copies).range(1..=20))
                .labelled_by(label.id);
            let label = ui.label("validation");
            ui.add(egui::DragValue::new(&mut tuner.validation_copies).range(1..=20))
                .labelled_by(label.id);
        });
        ui.weak(format!(
            "runs with {}: the scenario jittered by 0.2 m, sonar noise 0.02 m",
            method_for(tuner.kind, session.method)
        ));
    });
    ui.horizontal(|ui| {
        if running {
            if ui.button("Cancel").clicked() {
                tuner.cancel();
            }
        } else if ui.button("Start tuning").clicked() {
            start(tuner, session, scenario);
        }
        if let Some(fraction) = tuner.progress() {
            let generation = tuner
                .job
                .as_ref()
                .map_or(0, |j| j.shared.generation.load(Ordering::Relaxed));
            ui.add(
                egui::ProgressBar::new(fraction)
                    .show_percentage()
                    .text(format!(
                        "generation {generation}, {:.0} %",
                        fraction * 100.0
                    )),
            );
        }
    });
    if let Some(status) = &tuner.status {
        ui.label(status.as_str());
    }
    let mut applied = false;
    if let Some(finished) = &tuner.finished {
        ui.separator();
        ui.label(format!(
            "score (lower is better): training {:.4} -> {:.4}, validation {:.4} -> {:.4}",
            finished.train.0, finished.train.1, finished.validation.0, finished.validation.1
        ));
        egui::Grid::new("tune comparison")
            .striped(true)
            .show(ui, |ui| {
                for header in ["run", "set", "score", "reached", "Lt (m)"] {
                    ui.strong(header);
                }
                ui.end_row();
                let yes = |r: bool| if r { "yes" } else { "no" };
                for row in &finished.rows {
                    ui.label(&row.label);
                    ui.label(if row.validation {
                        "validation"
                    } else {
                        "training"
                    });
                    let better = row.score.1 < row.score.0;
                    let colour = if better {
                        Color32::from_rgb(120, 220, 120)
                    } else if row.score.1 > row.score.0 {
                        Color32::from_rgb(255, 150, 110)
                    } else {
                        ui.visuals().text_color()
                    };
                    ui.colored_label(colour, format!("{:.3} -> {:.3}", row.score.0, row.score.1));
                    ui.label(format!("{} -> {}", yes(row.reached.0), yes(row.reached.1)));
                    ui.label(format!(
                        "{:.2} -> {:.2}",
                        row.course_length_m.0, row.course_length_m.1
                    ));
                    ui.end_row();
                }
            });
        if ui.button("Apply").clicked() {
            applied = true;
        }
    }
    if applied { apply(tuner) } else { Vec::new() }
}
