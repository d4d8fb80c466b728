//! The window's panels driven through egui_kittest, as a user would: buttons clicked, term
//! vertices dragged, values typed, files opened. Plus headless snapshots of the whole window
//! (panels + GPU scene) rendered on the software rasteriser.

#![cfg(feature = "window")]

use crate::common::window::{
    SCENARIO, app, drag_along, gpu_harness, harness, render_scene, render_settled, type_into,
};

use std::path::{Path, PathBuf};

use egui::{Key, Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fuzzynav::app::App;
use fuzzynav::app::editor::Selection;
use fuzzynav::app::scene_layer::SceneLayer;
use fuzzynav::app::ui::file_dialog::{FileBrowser, Purpose};
use fuzzynav::fuzzy::Shape;
use fuzzynav::nav::{ControllerKind, Method};
use fuzzynav::render::Camera;
use fuzzynav::scenario::Scenario;
use fuzzynav::sim::DVec2;

/// The S term of n_left (Triangle 0 1 3) in the default behaviour controller.
fn n_left_s(app: &App) -> Shape {
    let engine = app.session.controllers.get(ControllerKind::Behaviour);
    let index = engine.input_index("n_left").expect("n_left exists");
    engine.inputs()[index].terms()[1].shape.clone()
}

#[test]
fn pressing_play_advances_the_simulation() {
    let mut harness = harness(app());
    harness.run_steps(2);
    assert_eq!(harness.state().session.runner.primary.sim.time(), 0.0);
    harness.get_by_label("Play").click();
    harness.run_steps(30);
    let time = harness.state().session.runner.primary.sim.time();
    assert!(harness.state().session.runner.playing);
    // 29 frames of 1/60 s at 1x: about half a simulated second.
    assert!(time > 0.3 && time < 0.7, "simulated time {time}");
    harness.get_by_label("Pause").click();
    harness.run_steps(2);
    let paused_at = harness.state().session.runner.primary.sim.time();
    harness.run_steps(10);
    assert_eq!(harness.state().session.runner.primary.sim.time(), paused_at);
}

#[test]
fn switching_the_method_resets_it_with_the_other_navigator() {
    let mut harness = harness(app());
    harness.get_by_label("Step").click();
    harness.run_steps(2);
    harness.get_by_label("Step").click();
    harness.run_steps(2);
    assert!(harness.state().session.runner.primary.sim.steps() >= 2);
    assert_eq!(
        harness
            .state()
            .session
            .runner
            .primary
            .sim
            .navigator()
            .name(),
        "proposed"
    );

    harness.get_by_label("baseline").click();
    harness.run_steps(2);
    let app = harness.state();
    assert_eq!(app.session.method, Method::Baseline);
    assert_eq!(
        app.session.runner.primary.sim.navigator().name(),
        "baseline"
    );
    assert_eq!(
        app.session.runner.primary.sim.steps(),
        0,
        "the run restarts from the start"
    );

    harness.get_by_label("compare").click();
    harness.run_steps(2);
    let ghost = harness
        .state()
        .session
        .runner
        .ghost
        .as_ref()
        .expect("compare adds a ghost");
    assert_eq!(ghost.sim.navigator().name(), "proposed");
}

#[test]
fn dragging_a_term_vertex_changes_the_controller_definition() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let before = n_left_s(harness.state());
    assert_eq!(
        before,
        Shape::Triangle {
            a: 0.0,
            b: 1.0,
            c: 3.0
        }
    );
    let peak = harness
        .state()
        .view
        .designer
        .vertex_position("n_left", 1, 1)
        .expect("the S peak of n_left is drawn");
    drag_along(&mut harness, peak, Vec2::new(60.0, 0.0), 6);
    let after = n_left_s(harness.state());
    let Shape::Triangle { a, b, c } = after else {
        panic!("the term changed kind: {after:?}");
    };
    assert_eq!((a, c), (0.0, 3.0), "only the dragged vertex moves");
    assert!(b > 1.2 && b < 3.0, "the peak follows the pointer, got {b}");
    assert!(harness.state().view.designer.error.is_none());
}

#[test]
fn an_invalid_typed_value_is_refused_with_a_message() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let before = n_left_s(harness.state());
    // Typing after the "1" that is there makes "1x": not a number.
    type_into(&mut harness, "n_left S p1", "x");
    assert_eq!(
        n_left_s(harness.state()),
        before,
        "a refused value changes nothing"
    );
    let error = harness
        .state()
        .view
        .designer
        .error
        .clone()
        .expect("the refusal is kept");
    assert!(error.contains("not a number"), "message: {error}");
    harness.get_by_label_contains("refused: '1x' is not a number");

    // "10" is a number but puts the peak beyond the right foot (3): the engine refuses it.
    type_into(&mut harness, "n_left S p1", "0");
    assert_eq!(n_left_s(harness.state()), before);
    let error = harness
        .state()
        .view
        .designer
        .error
        .clone()
        .expect("the refusal is kept");
    assert!(error.contains("ordered"), "message: {error}");
}

#[test]
fn a_failed_file_load_leaves_the_scenario_intact() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-app-ui-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let broken = dir.join("broken.ron");
    std::fs::write(
        &broken,
        "Scenario(\n    name: \"broken\",\n    arena: (min: (0.0, 0.0), max: (12.0, 8.0)),\n    start: (x: 1.0, y: oops),\n)\n",
    )
    .expect("write the broken file");
    let mut harness = harness(app());
    harness.run_steps(2);
    let before = harness.state().document.scenario().clone();
    harness.state_mut().view.files.path_field = broken.display().to_string();
    harness.run_steps(1);
    // Typed into the path field and confirmed with Enter.
    harness.get_by_label("path").click();
    harness.run_steps(1);
    harness.key_press(Key::Enter);
    harness.run_steps(3);
    let app = harness.state();
    assert_eq!(
        app.document.scenario(),
        &before,
        "the current scenario stays"
    );
    assert_eq!(app.document.path.as_deref(), Some(Path::new(SCENARIO)));
    let notice = app.view.notice.clone().expect("the error is shown");
    assert!(notice.is_error);
    assert!(
        notice.text.contains("broken.ron:4:"),
        "names the file and line: {}",
        notice.text
    );
    harness.get_by_label_contains("broken.ron:4:");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_o_browses_the_bundled_scenarios_and_opens_one() {
    let mut harness = harness(app());
    harness.run_steps(2);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, Key::O);
    harness.run_steps(2);
    let browser = harness
        .state()
        .view
        .dialogs
        .file_browser
        .as_ref()
        .expect("Ctrl+O opens the browser");
    assert_eq!(browser.purpose(), Purpose::Open);
    // It starts in the current file's folder, which lists the bundled scenarios.
    harness.get_by_label("🗋 u_trap.ron").click();
    harness.run_steps(1);
    harness.get_by_label("Open").click();
    harness.run_steps(3);
    let app = harness.state();
    assert!(
        app.view.dialogs.file_browser.is_none(),
        "the browser closes"
    );
    assert_eq!(
        app.document.path.as_deref(),
        Some(Path::new("scenarios/u_trap.ron"))
    );
    assert_eq!(
        app.document.scenario(),
        &Scenario::load(Path::new("scenarios/u_trap.ron")).expect("loads")
    );
}

#[test]
fn the_open_dialog_lists_a_ros_map_and_imports_it_into_the_editor() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-open-map-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    // A 6 m x 4 m room at 0.1 m per pixel with one pillar, as map_server writes it.
    let (width, height) = (60usize, 40usize);
    let mut pgm = format!("P5\n{width} {height}\n255\n").into_bytes();
    for y in 0..height {
        for x in 0..width {
            let wall = x == 0 || y == 0 || x == width - 1 || y == height - 1;
            let pillar = (28..32).contains(&x) && (18..22).contains(&y);
            pgm.push(if wall || pillar { 0 } else { 254 });
        }
    }
    std::fs::write(dir.join("room.pgm"), pgm).expect("write PGM");
    std::fs::write(
        dir.join("room.yaml"),
        "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n",
    )
    .expect("write YAML");

    let mut harness = harness(app());
    harness.run_steps(2);
    harness.state_mut().view.dialogs.file_browser = Some(FileBrowser::new(Purpose::Open, &dir, ""));
    harness.run_steps(2);
    harness.get_by_label("🗋 room.yaml").click();
    harness.run_steps(1);
    harness.get_by_label("Open").click();
    harness.run_steps(3);
    let app = harness.state();
    assert!(
        app.view.dialogs.file_browser.is_none(),
        "the browser closes"
    );
    let scenario = app.document.scenario();
    assert_eq!(scenario.name, "room");
    // The walls (one region around the room, traced and cut in two across it) and the pillar.
    assert_eq!(scenario.obstacles.len(), 3, "{:?}", scenario.obstacles);
    assert!(
        scenario
            .obstacles
            .contains(&fuzzynav::scenario::ObstacleSpec::Rectangle {
                name: String::new(),
                min: fuzzynav::scenario::Coord(2.8, 1.8),
                max: fuzzynav::scenario::Coord(3.2, 2.2),
                angle_deg: 0.0,
            })
    );
    assert_eq!(app.document.path, None, "an import has no file until saved");
    assert!(
        app.document.is_dirty(),
        "closing asks before the import is lost"
    );
    assert!(
        app.view.files.path_field.ends_with("room.ron"),
        "{}",
        app.view.files.path_field
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Confirms a Save As browser's proposed file name with Enter in its file field.
fn save_as_in(harness: &mut Harness<'static, App>, dir: &Path, file_name: &str) {
    save_in(harness, Purpose::SaveAs, dir, file_name);
}

/// Confirms a save dialog for `purpose`, started in `dir`, with `file_name` in its file field.
fn save_in(harness: &mut Harness<'static, App>, purpose: Purpose, dir: &Path, file_name: &str) {
    harness.state_mut().view.dialogs.file_browser = Some(FileBrowser::new(purpose, dir, file_name));
    harness.run_steps(2);
    // egui reports a text field's value on the field and on its text run.
    harness
        .get_all_by_value(file_name)
        .next()
        .expect("the file field holds the proposed name")
        .click();
    harness.run_steps(1);
    harness.key_press(Key::Enter);
    harness.run_steps(3);
}

#[test]
fn save_as_adds_the_extension_and_asks_before_replacing_another_file() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-save-as-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut harness = harness(app());
    harness.run_steps(2);

    // The button opens a Save As browser proposing the current file's name.
    harness.get_by_label("Save As…").click();
    harness.run_steps(2);
    let browser = harness
        .state()
        .view
        .dialogs
        .file_browser
        .as_ref()
        .expect("the browser opens");
    assert_eq!(browser.purpose(), Purpose::SaveAs);
    assert!(
        harness
            .query_all_by_value("complex_field_deep_trap.ron")
            .next()
            .is_some(),
        "the current file's name is proposed"
    );

    // A name without an extension is saved as .ron, and becomes the document's file.
    save_as_in(&mut harness, &dir, "copy");
    let copy = dir.join("copy.ron");
    assert_eq!(
        harness.state().document.path.as_deref(),
        Some(copy.as_path())
    );
    assert_eq!(
        &Scenario::load(&copy).expect("the copy loads"),
        harness.state().document.scenario()
    );

    // Another existing file is only replaced after asking; Cancel keeps it as it was.
    let other = dir.join("other.ron");
    std::fs::write(&other, "not a scenario").expect("write");
    save_as_in(&mut harness, &dir, "other.ron");
    assert_eq!(
        harness.state().view.dialogs.replace_prompt,
        Some((Purpose::SaveAs, other.clone()))
    );
    harness.get_by_label_contains("already exists");
    harness.get_by_label("Cancel").click();
    harness.run_steps(2);
    assert_eq!(
        std::fs::read_to_string(&other).expect("read"),
        "not a scenario"
    );
    assert_eq!(
        harness.state().document.path.as_deref(),
        Some(copy.as_path())
    );

    save_as_in(&mut harness, &dir, "other.ron");
    harness.get_by_label("Replace").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().document.path.as_deref(),
        Some(other.as_path())
    );
    assert_eq!(
        &Scenario::load(&other).expect("replaced by the scenario"),
        harness.state().document.scenario()
    );

    // Saving over the document's own file needs no question.
    save_as_in(&mut harness, &dir, "other.ron");
    assert!(harness.state().view.dialogs.replace_prompt.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_controller_exports_and_imports_as_fll_through_the_dialogs() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-fll-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut harness = harness(app());
    harness.run_steps(2);

    // The button opens an export dialog proposing the controller's name.
    harness.get_by_label("Export FLL…").click();
    harness.run_steps(2);
    let browser = harness
        .state()
        .view
        .dialogs
        .file_browser
        .as_ref()
        .expect("the dialog opens");
    assert_eq!(
        browser.purpose(),
        Purpose::ExportFll(ControllerKind::Behaviour)
    );
    harness.state_mut().view.dialogs.file_browser = None;

    // Export (".fll" added), then edit the file outside and import it back.
    save_in(
        &mut harness,
        Purpose::ExportFll(ControllerKind::Behaviour),
        &dir,
        "tuned",
    );
    let file = dir.join("tuned.fll");
    let exported = std::fs::read_to_string(&file).expect("exported");
    assert_eq!(
        exported,
        harness
            .state()
            .session
            .controllers
            .get(ControllerKind::Behaviour)
            .to_fll()
    );
    let edited = exported.replacen("term: S Triangle 0 1 3", "term: S Triangle 0 1.5 3", 1);
    assert_ne!(edited, exported, "the n_left S term is in the export");
    std::fs::write(&file, edited).expect("edit");

    harness.get_by_label("Import FLL…").click();
    harness.run_steps(2);
    assert_eq!(
        harness
            .state()
            .view
            .dialogs
            .file_browser
            .as_ref()
            .map(FileBrowser::purpose),
        Some(Purpose::ImportFll(ControllerKind::Behaviour))
    );
    // It starts where the last FLL file went, and lists it.
    harness.get_by_label("🗋 tuned.fll").click();
    harness.run_steps(1);
    harness.get_by_label("Open").click();
    harness.run_steps(3);
    assert_eq!(
        n_left_s(harness.state()),
        Shape::Triangle {
            a: 0.0,
            b: 1.5,
            c: 3.0
        }
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn saving_a_scenario_without_a_file_asks_where() {
    let scenario = Scenario::load(Path::new(SCENARIO)).expect("loads");
    let mut harness = harness(App::new(scenario, None).expect("the app starts"));
    harness.run_steps(2);
    harness.get_by_label("Save").click();
    harness.run_steps(2);
    assert_eq!(
        harness
            .state()
            .view
            .dialogs
            .file_browser
            .as_ref()
            .map(FileBrowser::purpose),
        Some(Purpose::SaveAs)
    );
    harness.get_by_label_contains("Save scenario as");
}

#[test]
fn ctrl_z_undoes_a_scene_edit_and_the_title_marks_unsaved_changes() {
    let mut harness = harness(app());
    harness.run_steps(2);
    assert!(!harness.state().document.is_dirty());
    harness
        .state_mut()
        .document
        .editor
        .apply(|s| s.target.y = 3.0)
        .expect("a valid edit");
    harness.run_steps(2);
    assert!(harness.state().document.title().contains('*'));
    harness.key_press_modifiers(egui::Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(harness.state().document.scenario().target.y, 4.0);
    assert!(!harness.state().document.is_dirty());
}

/// A file as the window integration hands it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

fn drop_file(harness: &mut Harness<'static, App>, path: &Path) {
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(path.to_path_buf())));
    harness.run_steps(3);
}

#[test]
fn dropping_a_ron_file_opens_it_and_anything_else_is_refused() {
    let mut harness = harness(app());
    harness.run_steps(2);
    drop_file(&mut harness, Path::new("scenarios/u_trap.ron"));
    assert_eq!(
        harness.state().document.path.as_deref(),
        Some(Path::new("scenarios/u_trap.ron"))
    );
    assert_eq!(harness.state().document.scenario().name, "U trap");
    let before = harness.state().document.scenario().clone();
    drop_file(&mut harness, Path::new("README.md"));
    assert_eq!(
        harness.state().document.scenario(),
        &before,
        "the scenario stays"
    );
    let notice = harness
        .state()
        .view
        .notice
        .clone()
        .expect("the refusal is shown");
    assert!(notice.is_error && notice.text.contains("README.md is not a .ron scenario"));
    // With unsaved changes, a drop asks first instead of discarding them.
    harness
        .state_mut()
        .document
        .editor
        .apply(|s| s.target.y = 3.0)
        .expect("a valid edit");
    harness.run_steps(2);
    drop_file(&mut harness, Path::new("scenarios/simple_field.ron"));
    assert_eq!(
        harness.state().document.scenario().target.y,
        3.0,
        "nothing lost yet"
    );
    assert!(
        harness.state().view.dialogs.pending.is_some(),
        "the prompt is up"
    );
}

#[test]
fn dragging_an_inspector_value_is_one_undo_step() {
    let mut harness = harness(app());
    harness
        .state_mut()
        .document
        .editor
        .select(Some(Selection::Target));
    harness.run_steps(3);
    let before = harness.state().document.scenario().target.x;
    let field = harness.get_by_label("x (m)").rect().center();
    drag_along(&mut harness, field, Vec2::new(32.0, 0.0), 8);
    let after = harness.state().document.scenario().target.x;
    assert!(
        after > before,
        "the drag moved the target: {before} -> {after}"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, Key::Z);
    harness.run_steps(2);
    assert_eq!(
        harness.state().document.scenario().target.x,
        before,
        "one Ctrl+Z undoes the whole drag"
    );
    assert!(!harness.state().document.editor.can_undo());
}

// ---------------------------------------------------------------------------------------------
// Snapshots of the whole window, scene included, on the software rasteriser.

#[test]
fn snapshot_of_the_window_driving_in_compare_mode() {
    let mut app = app();
    app.session.set_compare(true, &app.document.editor);
    // 25 simulated seconds, stepped directly so the picture does not depend on timing.
    for _ in 0..2500 {
        app.session.runner.step_once();
    }
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    render_settled(&mut harness, &mut gpu);
    harness.snapshot("app_window_compare");
}

/// The window's legend beside a trail through all four behaviours of the deep trap (target
/// reaching, wall following, the emergency layer, obstacle avoiding), zoomed in: the legend is
/// the renderer's, in the renderer's palette, so each swatch is the colour of its stretch of
/// trail.
#[test]
fn snapshot_of_the_window_legend_beside_a_trail_of_every_behaviour() {
    let mut app = app();
    app.view.show_tuning = false;
    app.view.show_telemetry = false;
    app.view.fit_requested = false;
    app.view.camera = Camera::centered(DVec2::new(5.7, 4.1), 160.0, DVec2::ZERO);
    // 36 simulated seconds: into the trap (OA and ESP between 14 and 17 s), back out towards
    // the start (TR) and along the trap's arm near its mouth (WF, at about 30 s), so the robot
    // has left the picture.
    for _ in 0..3600 {
        app.session.runner.step_once();
    }
    let mut modes: Vec<_> = (app.session.runner.primary.sim.trace().iter())
        .filter_map(|row| row.mode)
        .collect();
    modes.sort_by_key(|mode| mode.index());
    modes.dedup();
    assert_eq!(modes.len(), 4, "the trail shows every behaviour: {modes:?}");
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    render_settled(&mut harness, &mut gpu);
    harness.snapshot("app_window_legend_trail");
}

#[test]
fn snapshot_of_the_window_after_an_edit() {
    let mut app = app();
    app.document
        .editor
        .apply(|s| {
            if let Some(fuzzynav::scenario::ObstacleSpec::Rectangle { angle_deg, .. }) =
                s.obstacles.get_mut(4)
            {
                *angle_deg = 30.0;
            }
        })
        .expect("rotating a small box is valid");
    app.document.editor.select(Some(Selection::Obstacle(4)));
    app.sync_simulation();
    for _ in 0..800 {
        app.session.runner.step_once();
    }
    app.view.designer.kind = ControllerKind::Motion;
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    render_settled(&mut harness, &mut gpu);
    harness.hover_at(Pos2::new(600.0, 300.0));
    harness.step();
    harness.snapshot("app_window_edit");
}

/// The window's path: the scene is copied into the framebuffer, and egui paints the labels
/// and handles over it where the egui pass put the scene. The copy must land exactly there,
/// leave the rest of the frame alone, and keep the renderer's colours.
#[test]
fn the_composited_scene_lands_where_egui_laid_it_out() {
    let (mut harness, gpu) = gpu_harness(app());
    harness.run_steps(3);
    let rs = &gpu.render_state;
    let mut layer =
        SceneLayer::composited(&rs.adapter, &rs.device, 1, wgpu::TextureFormat::Rgba8Unorm);
    assert!(layer.is_composited());
    let framebuffer = rs.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test framebuffer"),
        size: wgpu::Extent3d {
            width: 1280,
            height: 800,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let mut encoder = rs
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    {
        // A sentinel colour where the panels would be.
        let view = framebuffer.create_view(&wgpu::TextureViewDescriptor::default());
        let _ = fuzzynav::render::pipeline::colour_pass(
            &mut encoder,
            "sentinel",
            &view,
            None,
            wgpu::LoadOp::Clear(wgpu::Color::BLACK),
        );
    }
    layer.render(
        &rs.device,
        &rs.queue,
        &mut encoder,
        &mut rs.renderer.write(),
        harness.state_mut(),
    );
    layer.composite(&mut encoder, &framebuffer);
    let frame = fuzzynav::render::headless::Readback::new(&rs.device, (1280, 800))
        .read(&rs.device, &rs.queue, encoder, &framebuffer)
        .expect("the frame reads back");

    let app = harness.state();
    assert_eq!(
        app.view.scene_image,
        Some(fuzzynav::app::scene_layer::SceneImage::Composited),
        "the scene panel is told to leave its rectangle to the copy"
    );
    let request = app.view.scene_request.expect("the scene was laid out");
    let [x0, y0] = request.origin_px;
    let [w, h] = request.size_px;
    assert!(
        x0 > 0 && y0 > 0 && x0 + w < 1280 && y0 + h < 800,
        "the scene sits among panels"
    );
    let sentinel = image::Rgba([0, 0, 0, 255]);
    for (x, y) in [
        (x0 - 1, y0 + h / 2),
        (x0 + w / 2, y0 - 1),
        (x0 + w, y0 + h / 2),
        (x0 + w / 2, y0 + h),
    ] {
        assert_eq!(
            *frame.get_pixel(x, y),
            sentinel,
            "({x}, {y}) outside the scene is left alone"
        );
    }
    for (x, y) in [
        (x0, y0),
        (x0 + w - 1, y0),
        (x0, y0 + h - 1),
        (x0 + w - 1, y0 + h - 1),
    ] {
        assert_ne!(
            *frame.get_pixel(x, y),
            sentinel,
            "({x}, {y}) inside the scene is drawn"
        );
    }

    // The target's bullseye, where egui's own mapping puts it: a TARGET-coloured centre
    // with white 6 px either side, so the copy is aligned to a pixel or two.
    let view = fuzzynav::app::ui::scene::SceneFrame::new(
        app.view.camera,
        app.view.scene_rect.expect("laid out"),
    );
    let ppp = request.pixels_per_point;
    let at = view.screen(app.document.scenario().target.to_dvec2());
    let (tx, ty) = ((at.x * ppp).round() as u32, (at.y * ppp).round() as u32);
    let close = |p: &image::Rgba<u8>, rgb: [u8; 3]| {
        p.0[..3].iter().zip(rgb).all(|(a, b)| a.abs_diff(b) <= 3)
    };
    assert!(
        close(frame.get_pixel(tx, ty), [0xd8, 0x1b, 0x60]),
        "target centre: {:?}",
        frame.get_pixel(tx, ty)
    );
    for dx in [-6i32, 6] {
        let p = frame.get_pixel((tx as i32 + dx) as u32, ty);
        assert!(
            close(p, [0xff, 0xff, 0xff]),
            "{dx} px beside the target: {p:?}"
        );
    }
}

/// Not a check: prints what one whole-window frame costs on the software rasteriser without
/// the X11 present path (`cargo test --test app_ui -- --ignored --nocapture offscreen`).
#[test]
#[ignore]
fn offscreen_frame_cost() {
    let mut app = app();
    app.session.runner.playing = false;
    for _ in 0..2000 {
        app.session.runner.step_once();
    }
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    render_scene(&mut harness, &mut gpu);
    let mut times = Vec::new();
    for _ in 0..12 {
        let started = std::time::Instant::now();
        harness.step();
        render_scene(&mut harness, &mut gpu);
        let _ = harness.render();
        times.push(started.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "offscreen 1280x800 frame (egui pass + scene + egui paint + readback): median {:.1} ms, max {:.1} ms",
        times[6], times[11]
    );
}

#[test]
fn dragging_the_target_in_the_scene_moves_it_in_metres() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let app = harness.state();
    let rect = app.view.scene_rect.expect("the scene was laid out");
    let view = fuzzynav::app::ui::scene::SceneFrame::new(app.view.camera, rect);
    let from = view.screen(app.document.scenario().target.to_dvec2());
    let to = view.screen(fuzzynav::sim::DVec2::new(10.4, 3.2));
    drag_along(&mut harness, from, to - from, 5);
    // The panels may settle by a few points while dragging; the target must end under the
    // pointer as the final frame maps it.
    let app = harness.state();
    let view = fuzzynav::app::ui::scene::SceneFrame::new(
        app.view.camera,
        app.view.scene_rect.expect("the scene was laid out"),
    );
    let under_pointer = view.world(to);
    let target = app.document.scenario().target.to_dvec2();
    assert!(
        target.distance(under_pointer) < 0.03,
        "target at {target}, pointer over {under_pointer}"
    );
    assert!(
        target.distance(fuzzynav::sim::DVec2::new(10.4, 3.2)) < 0.5,
        "target at {target}"
    );
    assert!(harness.state().document.is_dirty());
    assert_eq!(
        harness.state().document.editor.selection(),
        Some(Selection::Target)
    );
}

#[test]
fn opening_with_unsaved_changes_asks_first_and_save_as_writes_the_file() {
    let dir = std::env::temp_dir().join(format!("fuzzynav-app-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let copy = dir.join("edited.ron");
    let mut harness = harness(app());
    harness.run_steps(2);
    harness
        .state_mut()
        .document
        .editor
        .apply(|s| s.target.y = 3.0)
        .expect("a valid edit");
    harness.run_steps(1);

    // Another bundled scenario: the prompt appears and nothing is lost yet.
    harness.get_by_label("u_trap").click();
    harness.run_steps(2);
    assert!(harness.state().view.dialogs.pending.is_some());
    assert_eq!(harness.state().document.scenario().target.y, 3.0);
    harness.get_by_label("Cancel").click();
    harness.run_steps(2);
    assert!(harness.state().view.dialogs.pending.is_none());
    assert_eq!(harness.state().document.scenario().target.y, 3.0);

    // Save As to a new file: written atomically, loads back equal, no longer dirty.
    let name = copy
        .file_name()
        .and_then(|n| n.to_str())
        .expect("a file name");
    save_as_in(&mut harness, &dir, name);
    let saved = Scenario::load(&copy).expect("the saved file loads");
    assert_eq!(&saved, harness.state().document.scenario());
    assert!(!harness.state().document.is_dirty());

    // Clean now: opening another file needs no prompt.
    harness.get_by_label("u_trap").click();
    harness.run_steps(2);
    assert!(harness.state().view.dialogs.pending.is_none());
    assert!(
        harness
            .state()
            .document
            .scenario()
            .name
            .to_lowercase()
            .contains("u")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: the telemetry plots were sized from the panel's available height, so the panel
/// shrank a little every frame and the scene (and the world under the pointer) drifted.
#[test]
fn the_layout_is_stable_from_frame_to_frame() {
    let mut harness = harness(app());
    harness.run_steps(4);
    let first = harness.state().view.scene_rect;
    harness.run_steps(10);
    assert_eq!(harness.state().view.scene_rect, first);
}

// ---------------------------------------------------------------------------------------------
// The Tune… window (automatic tuning in the background).

/// Steps the window until the background tuning has ended (at most `limit`).
fn until_tuning_ends(harness: &mut Harness<'static, App>, limit: std::time::Duration) {
    let started = std::time::Instant::now();
    while harness.state().view.tuner.running() && started.elapsed() < limit {
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    harness.run_steps(2);
}

#[test]
fn cancelling_a_tuning_leaves_the_controller_unchanged() {
    let mut harness = harness(app());
    harness.run_steps(2);
    let before = harness
        .state()
        .session
        .controllers
        .get(ControllerKind::VirtualTargets)
        .clone();
    harness.get_by_label("Tune…").click();
    harness.run_steps(2);
    // A budget that cannot finish before Cancel.
    harness.state_mut().view.tuner.generations = 50;
    harness.state_mut().view.tuner.population = 20;
    harness.get_by_label("Start tuning").click();
    harness.run_steps(3);
    assert!(
        harness.state().view.tuner.running(),
        "the tuning runs in the background"
    );
    harness.get_by_label("Cancel").click();
    until_tuning_ends(&mut harness, std::time::Duration::from_secs(60));
    let app = harness.state();
    assert!(!app.view.tuner.running(), "the thread stopped");
    assert!(app.view.tuner.finished.is_none());
    assert!(
        app.view
            .tuner
            .status
            .as_deref()
            .is_some_and(|s| s.contains("cancelled")),
        "{:?}",
        app.view.tuner.status
    );
    let after = app.session.controllers.get(ControllerKind::VirtualTargets);
    assert!(std::sync::Arc::ptr_eq(&before, after), "the same engine");
    assert!(harness.query_by_label("Apply").is_none());
}

#[test]
fn a_finished_tuning_compares_and_applies_to_the_controller() {
    let path = PathBuf::from("scenarios/simple_field.ron");
    let scenario = Scenario::load(&path).expect("the scenario loads");
    let mut app = App::new(scenario, Some(path)).expect("the app starts");
    app.view.lean_plots = true;
    app.view.tuner.open = true;
    app.view.tuner.variables = vec!["d_front".into()];
    app.view.tuner.generations = 1;
    app.view.tuner.population = 2;
    app.view.tuner.copies = 1;
    app.view.tuner.validation_copies = 1;
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(2);
    harness.get_by_label("Start tuning").click();
    harness.run_steps(2);
    // This budget (one generation of two) can finish within those two frames when a core is
    // free: it has started, and may already be done. That it runs in the background is the
    // cancel test's business, with a budget that cannot finish.
    let tuner = &harness.state().view.tuner;
    assert!(
        tuner.running() || tuner.finished.is_some(),
        "{:?}",
        tuner.status
    );
    until_tuning_ends(&mut harness, std::time::Duration::from_secs(120));
    let status = harness.state().view.tuner.status.clone();
    let finished = harness
        .state()
        .view
        .tuner
        .finished
        .clone()
        .unwrap_or_else(|| panic!("the tuning finished: {status:?}"));
    assert_eq!(
        finished.rows.len(),
        2,
        "one training and one validation run"
    );
    assert!(finished.rows[1].validation);
    // The window with its comparison, over the scene (the tuning is deterministic).
    render_settled(&mut harness, &mut gpu);
    harness.snapshot("app_tune_window");
    harness.get_by_label("Apply").click();
    harness.run_steps(2);
    let app = harness.state();
    assert_eq!(
        app.session
            .controllers
            .get(ControllerKind::VirtualTargets)
            .to_fll(),
        finished.engine.to_fll()
    );
    assert_eq!(app.view.tuner.status.as_deref(), Some("applied"));
}

#[test]
fn f_makes_the_camera_follow_the_robot_and_a_pan_stops_it() {
    let mut harness = harness(app());
    harness.run_steps(3);
    let fitted = harness.state().view.camera;
    harness.key_press(egui::Key::F);
    harness.get_by_label("Play").click();
    harness.run_steps(40);
    let state = harness.state();
    assert!(state.view.follow_robot);
    let robot = state.session.runner.primary.sim.robot().pose.position;
    let camera = state.view.camera;
    assert!(
        camera.center_in_world.distance(robot) < 1e-9,
        "{camera:?} {robot}"
    );
    assert!(
        robot.distance(fitted.center_in_world) > 0.05,
        "the robot moved"
    );
    // At least as close as before, and never wider than the follow span.
    assert!(camera.pixels_per_metre >= fitted.pixels_per_metre);
    assert!(
        camera.viewport_size.x / camera.pixels_per_metre
            <= fuzzynav::app::view::FOLLOW_SPAN_M + 1e-9
    );
    harness.key_press(egui::Key::F);
    harness.run_steps(2);
    assert!(!harness.state().view.follow_robot);
}

/// M, or the memory switch at the scene's corner, shows what the robot remembers: the scene
/// layer draws the navigator's cells and route (the GPU path the window takes), and the legend
/// keys them; M again, or the switch, hides them.
#[test]
fn m_shows_what_the_robot_remembers_and_the_switch_hides_it() {
    let mut app = app();
    for _ in 0..1500 {
        app.session.runner.step_once();
    }
    assert!(
        !app.session
            .runner
            .primary
            .sim
            .navigator_overlay()
            .cells
            .is_empty(),
        "after 15 s the default method remembers walls"
    );
    let (mut harness, mut gpu) = gpu_harness(app);
    harness.run_steps(3);
    assert!(!harness.state().view.show_memory, "off at first");
    harness.key_press(egui::Key::M);
    harness.run_steps(2);
    assert!(harness.state().view.show_memory);
    render_settled(&mut harness, &mut gpu);
    harness.snapshot("app_window_memory");
    harness.get_by_label("memory").click();
    harness.run_steps(2);
    assert!(!harness.state().view.show_memory);
}
