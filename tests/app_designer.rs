//! The fuzzy designer panel driven through egui_kittest as a user would: a term's type
//! changed from its menu, a rule typed in and seen firing, a wrong rule refused, an edit
//! undone with Ctrl+Z, the control surface following a term edit; plus a reviewed snapshot of
//! the window with the surface view open.

#![cfg(feature = "window")]

use crate::common::window::{app, drag_along, gpu_harness, harness, render_settled, type_into};
use egui::{Key, Modifiers, Vec2};
use egui_kittest::kittest::Queryable;
use fuzzynav::app::App;
use fuzzynav::fuzzy::{Engine, Shape};
use fuzzynav::nav::ControllerKind;

fn behaviour(app: &App) -> &Engine {
    app.session.controllers.get(ControllerKind::Behaviour)
}

/// Term `index` of input `var` of the behaviour controller.
fn behaviour_term(app: &App, var: &str, index: usize) -> Shape {
    let engine = behaviour(app);
    let v = engine.input_index(var).expect("the input exists");
    engine.inputs()[v].terms()[index].shape.clone()
}

#[test]
fn changing_a_terms_type_keeps_its_place_and_support() {
    let mut harness = harness(app());
    harness.run_steps(3);
    // n_left's S term is Triangle 0 1 3.
    harness.get_by_label("n_left term 1 type").click();
    harness.run_steps(2);
    harness.get_by_label("Trapezoid").click();
    harness.run_steps(3);
    let shape = behaviour_term(harness.state(), "n_left", 1);
    assert_eq!(shape.kind(), "Trapezoid", "got {shape:?}");
    let p = shape.params();
    assert_eq!((p[0], p[3]), (0.0, 3.0), "the support is kept: {p:?}");
    assert!(shape.membership(1.0) > 0.99, "the peak stays where it was");
    assert!(harness.state().view.designer.error.is_none());
}

#[test]
fn a_rule_added_in_the_editor_fires_on_the_live_inputs() {
    let mut app = app();
    app.session.runner.playing = false;
    for _ in 0..50 {
        app.session.runner.step_once();
    }
    let mut harness = harness(app);
    harness.run_steps(3);
    let rules_before = behaviour(harness.state()).rules().len();
    // The term of n_front that the robot's reading belongs to most now: a rule on it fires.
    let engine = behaviour(harness.state()).clone();
    let live = harness
        .state()
        .session
        .runner
        .runs()
        .find_map(|r| r.link.inputs(ControllerKind::Behaviour))
        .expect("the run fed the behaviour controller")
        .for_engine(&engine);
    let why = engine.explain(&live);
    let front = engine.input_index("n_front").unwrap();
    let (best, _) = why.memberships[front]
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let term = &engine.inputs()[front].terms()[best].name;
    let rule = format!("if n_front is {term} then behaviour is ESP with 0.5");
    type_into(&mut harness, "new rule", &rule);
    let engine = behaviour(harness.state()).clone();
    assert_eq!(engine.rules().len(), rules_before + 1, "the rule was added");
    assert!(harness.state().view.designer.rule_error.is_none());
    // It fires, and the row says so: its weight times n_front's membership.
    let strength = engine.explain(&live).activations[rules_before];
    assert!(strength > 0.0, "the new rule must fire, got {strength}");
    harness.get_by_label(&format!("rule {} fires {strength:.2}", rules_before + 1));
    // The table shows it in its own row.
    harness.get_by_label(&format!("rule {} n_front", rules_before + 1));
}

#[test]
fn an_invalid_rule_is_refused_saying_where() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let before = behaviour(harness.state()).to_fll();
    type_into(
        &mut harness,
        "new rule",
        "if n_front is Z and n_left is lots then behaviour is TR",
    );
    assert_eq!(
        behaviour(harness.state()).to_fll(),
        before,
        "a refused rule changes nothing"
    );
    let n = behaviour(harness.state()).rules().len();
    let error = harness
        .state()
        .view
        .designer
        .rule_error
        .clone()
        .expect("refused");
    assert!(
        error.contains(&format!("rule {}", n + 1))
            && error.contains("'lots'")
            && error.contains("column 31"),
        "the message names the rule, the word and its column: {error}"
    );
    harness.get_by_label_contains("'lots' (column 31)");
    // The typed text stays for the user to correct.
    assert!(harness.state().view.designer.new_rule.contains("lots"));
}

#[test]
fn ctrl_z_in_the_panel_undoes_a_controller_edit_and_redo_makes_it_again() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let original = behaviour_term(harness.state(), "n_left", 1);
    let peak = harness
        .state()
        .view
        .designer
        .vertex_position("n_left", 1, 1)
        .expect("the S peak of n_left is drawn");
    drag_along(&mut harness, peak, Vec2::new(60.0, 0.0), 6);
    let dragged = behaviour_term(harness.state(), "n_left", 1);
    assert_ne!(dragged, original);
    assert!(
        harness.state().view.designer.focused,
        "the drag was in the panel"
    );
    let scene_before = harness.state().document.scenario().clone();
    harness.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(
        behaviour_term(harness.state(), "n_left", 1),
        original,
        "the whole drag is one undo step"
    );
    assert_eq!(
        harness.state().document.scenario(),
        &scene_before,
        "the scene is untouched"
    );
    harness.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    harness.run_steps(2);
    assert_eq!(behaviour_term(harness.state(), "n_left", 1), dragged);
    // The buttons do the same.
    harness.get_by_label("undo controller edit").click();
    harness.run_steps(2);
    assert_eq!(behaviour_term(harness.state(), "n_left", 1), original);
}

#[test]
fn the_surface_follows_a_term_edit() {
    let mut harness = harness(app());
    harness.run_steps(3);
    harness.get_by_label("Control surface").click();
    harness.run_steps(3);
    let first = harness
        .state()
        .view
        .designer
        .surface
        .surface()
        .expect("the surface is drawn")
        .clone();
    let computed = harness.state().view.designer.surface.computed;
    // Surface of behaviour over n_left × n_front; move the left foot of n_left's S term
    // (typing after its "0" makes "0.5").
    type_into(&mut harness, "n_left S p0", ".5");
    assert_eq!(
        behaviour_term(harness.state(), "n_left", 1),
        Shape::Triangle {
            a: 0.5,
            b: 1.0,
            c: 3.0
        }
    );
    let tuning = &harness.state().view.designer;
    let second = tuning.surface.surface().expect("still drawn");
    assert!(
        tuning.surface.computed > computed,
        "the surface was recomputed"
    );
    assert_ne!(first.values, second.values, "and it changed");
}

/// Reviewed golden: the window with the designer's surface open, the motion controller's
/// left wheel over the heading error and the front clearance, after 8 simulated seconds
/// (`UPDATE_SNAPSHOTS=1` re-blesses).
#[test]
fn snapshot_of_the_designer_with_the_surface_view() {
    let mut app = app();
    for _ in 0..800 {
        app.session.runner.step_once();
    }
    app.view.designer.kind = ControllerKind::Motion;
    let motion = app.session.controllers.get(ControllerKind::Motion).clone();
    app.view.designer.surface.reset_for(&motion);
    app.view.designer.surface.open = true;
    app.view.designer.surface.x = motion.input_index("phi_it_deg").unwrap();
    app.view.designer.surface.y = motion.input_index("d_front").unwrap();
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    render_settled(&mut harness, &mut gpu);
    harness.snapshot("app_designer_surface");
}
