//! What the window's kittest tests share: the app on the default scenario, a harness the
//! window's size, a mouse drag, and a harness that renders the GPU scene as the window does.

use std::path::PathBuf;

use egui::{Pos2, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fuzzynav::app::App;
use fuzzynav::app::scene_layer::SceneLayer;
use fuzzynav::scenario::Scenario;

pub const SCENARIO: &str = "scenarios/complex_field_deep_trap.ron";

pub fn app() -> App {
    let path = PathBuf::from(SCENARIO);
    let scenario = Scenario::load(&path).expect("the default scenario loads");
    let mut app = App::new(scenario, Some(path)).expect("the app starts");
    // As the window on a software rasteriser (which the snapshots are rendered on): no plot
    // grids.
    app.view.lean_plots = true;
    app
}

pub fn harness(app: App) -> Harness<'static, App> {
    Harness::builder()
        .with_size(Vec2::new(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app)
}

/// Presses at `from`, moves by `by` in `steps` frames, releases: a mouse drag as egui sees it.
pub fn drag_along(harness: &mut Harness<'static, App>, from: Pos2, by: Vec2, steps: u32) {
    harness.hover_at(from);
    harness.step();
    harness.drag_at(from);
    harness.step();
    for k in 1..=steps {
        harness.hover_at(from + by * (k as f32 / steps as f32));
        harness.step();
    }
    harness.drop_at(from + by);
    harness.run_steps(2);
}

/// Types `text` into the field labelled `label` (after what it holds: the click puts the
/// cursor at the end) and presses Enter, scrolling the field into view first.
pub fn type_into(harness: &mut Harness<'static, App>, label: &str, text: &str) {
    harness.get_by_label(label).scroll_to_me();
    // Scrolling is animated: let it settle before clicking where the field ends up.
    harness.run_steps(30);
    harness.get_by_label(label).click();
    harness.run_steps(2);
    harness.get_by_label(label).type_text(text);
    harness.run_steps(1);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
}

pub struct Gpu {
    pub render_state: egui_wgpu::RenderState,
    pub layer: SceneLayer,
}

pub fn gpu_harness(app: App) -> (Harness<'static, App>, Gpu) {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let layer = SceneLayer::new(&render_state.adapter, &render_state.device, 4);
    let harness = Harness::builder()
        .with_size(Vec2::new(1280.0, 800.0))
        .with_step_dt(1.0 / 60.0)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state.clone(),
        ))
        .build_ui_state(|ui, app: &mut App| app.ui(ui), app);
    (
        harness,
        Gpu {
            render_state,
            layer,
        },
    )
}

/// Draws the scene layer the way the window does between the egui pass and egui's paint:
/// twice, with a frame between (the first pass gives the image its size and texture, the
/// frame lays it out, the second draws it as the snapshot will show it).
pub fn render_scene(harness: &mut Harness<'static, App>, gpu: &mut Gpu) {
    render_layer(harness, gpu);
    harness.step();
    render_layer(harness, gpu);
}

/// [`render_scene`], then again once egui's own passes (labels, legend, panels) have run two
/// more frames over the image: the state every window golden is taken in.
pub fn render_settled(harness: &mut Harness<'static, App>, gpu: &mut Gpu) {
    render_scene(harness, gpu);
    harness.run_steps(2);
    render_scene(harness, gpu);
}

pub fn render_layer(harness: &mut Harness<'static, App>, gpu: &mut Gpu) {
    let rs = &gpu.render_state;
    let mut encoder = rs
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
    gpu.layer.render(
        &rs.device,
        &rs.queue,
        &mut encoder,
        &mut rs.renderer.write(),
        harness.state_mut(),
    );
    rs.queue.submit([encoder.finish()]);
}
