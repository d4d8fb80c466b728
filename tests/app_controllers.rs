//! A scene that names its own controller, in the window: opening it (through the path field,
//! as a user would) puts the controller in use, the run matches `fuzzynav run` on the same
//! file, and Save As writes a tuned controller beside the scene and names it.

#![cfg(feature = "window")]

use crate::common::temp_dir;

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::window::{app, harness, type_into};
use fuzzynav::app::App;
use fuzzynav::nav::{ControllerKind, Controllers};
use fuzzynav::scenario::Scenario;

/// `u_trap.ron` naming `motion.fll` beside it: the built-in motion controller with the left
/// wheel's PB term peaking at 7 rad/s instead of 7.5 (the term every run drives on in open
/// space).
fn scene_with_motion(dir: &Path) -> PathBuf {
    let fll = fuzzynav::nav::controllers::MOTION_FLL;
    let edited = fll.replacen(
        "term: PB Triangle 5.000 7.500 10.000",
        "term: PB Triangle 5.000 7.000 10.000",
        1,
    );
    assert_ne!(
        edited, fll,
        "the term to edit is in the built-in motion controller"
    );
    std::fs::write(dir.join("motion.fll"), edited).expect("written");
    let plain = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/u_trap.ron");
    let text = std::fs::read_to_string(plain).expect("u_trap");
    let scene = dir.join("tuned.ron");
    let named = text.replacen(
        "seed:",
        "controllers: (motion: \"motion.fll\"),\n    seed:",
        1,
    );
    std::fs::write(&scene, named).expect("written");
    scene
}

/// Steps the window's primary run to its end; its course length and step count.
fn run_to_end(app: &mut App) -> (f64, u64) {
    while app.session.runner.primary.finished().is_none() {
        app.session.runner.step_once();
    }
    let metrics = app.session.runner.primary.sim.metrics();
    (
        metrics.course_length,
        app.session.runner.primary.sim.steps(),
    )
}

#[test]
fn opening_a_scene_with_its_controller_runs_as_the_command_line_does() {
    let dir = temp_dir("app-scene-controller");
    let scene = scene_with_motion(&dir);
    let mut harness = harness(app());
    harness.run_steps(2);
    harness.state_mut().view.files.path_field.clear();
    type_into(&mut harness, "path", &scene.display().to_string());
    let notice = harness.state().view.notice.clone().expect("a notice");
    assert!(
        !notice.is_error && notice.text.contains("motion controller"),
        "{}",
        notice.text
    );
    let in_use = harness
        .state()
        .session
        .controllers
        .get(ControllerKind::Motion)
        .clone();
    let defaults = Controllers::defaults().expect("defaults");
    assert_ne!(&in_use, defaults.get(ControllerKind::Motion));

    let (window_length, window_steps) = run_to_end(harness.state_mut());
    let output = Command::new(env!("CARGO_BIN_EXE_fuzzynav"))
        .arg("run")
        .arg(&scene)
        .args(["--json", "--no-progress"])
        .output()
        .expect("runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let cli: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    assert_eq!(cli["steps"].as_u64(), Some(window_steps));
    let cli_length = cli["course_length_m"].as_f64().expect("Lt");
    assert!(
        (cli_length - window_length).abs() < 1e-9,
        "{cli_length} vs {window_length}"
    );

    // The built-in run differs: the scene's controller is what made the difference.
    let plain = Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/u_trap.ron"))
        .expect("u_trap");
    let mut stock = App::new(plain, None).expect("starts");
    assert_ne!(run_to_end(&mut stock).1, window_steps);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn save_as_writes_a_tuned_controller_beside_the_scene_and_names_it() {
    let dir = temp_dir("app-save-controllers");
    let mut app = app();
    // Tune: the imported edited motion controller stands for an edit in the designer.
    let scene = scene_with_motion(&dir);
    let edited =
        fuzzynav::nav::controller_files::read_engine(&dir.join("motion.fll")).expect("reads");
    app.session
        .set_controller(ControllerKind::Motion, edited.clone());
    let target = dir.join("saved").join("mine.ron");
    std::fs::create_dir_all(target.parent().expect("parent")).expect("folder");
    assert!(app.save_as(&target), "{:?}", app.view.notice);
    let written = target.with_file_name("mine.motion.fll");
    let back = fuzzynav::nav::controller_files::read_engine(&written).expect("written beside");
    assert_eq!(back, edited);
    let saved = Scenario::load(&target).expect("saved scene loads");
    assert_eq!(saved.controllers.motion, "mine.motion.fll");
    assert!(saved.controllers.behaviour.is_empty() && saved.controllers.virtual_targets.is_empty());
    // Opened again (a new window), the scene runs with that controller.
    let reopened = App::new(saved, Some(target.clone())).expect("starts");
    assert_eq!(
        reopened
            .session
            .controllers
            .get(ControllerKind::Motion)
            .as_ref(),
        &edited
    );

    // With the option off, the scene keeps the entries it has and nothing is written.
    let mut off =
        App::new(Scenario::load(&scene).expect("loads"), Some(scene.clone())).expect("starts");
    off.view.files.save_controllers = false;
    let plain_target = dir.join("plain.ron");
    assert!(off.save_as(&plain_target));
    assert!(!dir.join("plain.motion.fll").exists());
    assert_eq!(
        Scenario::load(&plain_target)
            .expect("loads")
            .controllers
            .motion,
        "motion.fll"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_controller_edit_the_running_navigator_refuses_is_reported() {
    let mut app = app();
    // A motion controller whose front-clearance input has another name, in its rules too: it
    // parses, but the default method cannot feed it, so the running navigator keeps the
    // controller it has.
    let renamed = fuzzynav::nav::controllers::MOTION_FLL.replace("d_front", "d_ahead");
    let engine = fuzzynav::fuzzy::Engine::from_fll(&renamed).expect("parses");
    app.view.notice = None;
    app.session.set_controller(ControllerKind::Motion, engine);
    app.sync_simulation();
    assert!(
        app.view.notice.is_none(),
        "the swap is tried at the next step, not before"
    );
    app.session.runner.step_once();
    app.sync_simulation();
    let notice = app.view.notice.clone().expect("the refusal is shown");
    assert!(notice.is_error, "{notice:?}");
    assert!(
        notice.text.contains("keeps its previous controller") && notice.text.contains("d_front"),
        "{notice:?}"
    );
    // Shown once: the next frame has nothing new to say.
    app.view.notice = None;
    app.session.runner.step_once();
    app.sync_simulation();
    assert!(app.view.notice.is_none(), "{:?}", app.view.notice);
}
