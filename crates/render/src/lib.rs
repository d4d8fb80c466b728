//! wgpu scene renderer: camera, tessellation of a read-only [`SceneView`] into a few vertex
//! batches, one pipeline, the offscreen (headless) target and pixel readback.
//!
//! The same [`SceneRenderer::draw`] draws into the window's surface texture and into the
//! headless texture, so a PNG from `fuzzynav render` is what the window shows in its scene area.
//!
//! Layers, in draw order (one draw call each, whatever the obstacle count): the static world
//! (floor, grid, obstacles, arena walls; re-uploaded only when its content key changes), the
//! compare-mode ghost trail and the trail (append-only GPU buffers), the sonar cones, the
//! navigator overlay (its polylines and markers: virtual obstacles, intermediate targets; keyed
//! by content), the robot and targets, then text with egui.
//!
//! In a window (the surface is just another target):
//! ```ignore
//! let samples = render::supported_sample_count(&adapter, surface_format);
//! let mut scene = render::SceneRenderer::new(&device, surface_format, samples);
//! let msaa = render::create_msaa_texture(&device, surface_format, size, samples); // on resize
//! // each frame:
//! let surface_view = frame.texture.create_view(&Default::default());
//! let msaa_view = msaa.as_ref().map(|t| t.create_view(&Default::default()));
//! let target = match &msaa_view {
//!     Some(color) => RenderTarget { color, resolve: Some(&surface_view), size, clear: true },
//!     None => RenderTarget { color: &surface_view, resolve: None, size, clear: true },
//! };
//! let stats = scene.draw(&device, &queue, &mut encoder, &target, &view, &camera);
//! ```
//! Set `camera.viewport_origin`/`viewport_size` to draw into the scene area only; set
//! `RenderOptions::builtin_labels = false` and call [`labels::paint_labels`] from the window's
//! own egui pass to share its context.

pub mod animation;
pub mod camera;
pub mod egui_paint;
pub mod geometry;
pub mod headless;
pub mod labels;
pub mod palette;
pub mod pipeline;
pub mod renderer;
pub mod scene;
pub mod trail;
pub mod view;

use std::path::{Path, PathBuf};

use glam::DVec2;

pub use camera::Camera;
pub use headless::{HeadlessOptions, HeadlessRenderer, save_png};
pub use renderer::{
    FrameStats, RenderTarget, SceneRenderer, create_msaa_texture, supported_sample_count,
};
pub use view::{GhostView, RenderOptions, SceneView, trail_from_points};

use fuzzynav_sim::{NavOverlay, Simulation};

/// Why rendering failed. None of these is a panic: a machine without a GPU driver gets a
/// message naming the package to install.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter (not even a software one) could be created.
    #[error("no graphics adapter found ({details}); {hint}", hint = headless::INSTALL_HINT)]
    NoAdapter { details: String },
    #[error("could not create the GPU device")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
    #[error("image size {width}x{height} is not drawable (each side must be 1..={max} px)")]
    InvalidSize { width: u32, height: u32, max: u32 },
    #[error("GPU error: {0}")]
    Gpu(String),
    #[error("reading the rendered pixels back failed: {0}")]
    Readback(String),
    #[error("writing {path}")]
    Image {
        path: PathBuf,
        #[source]
        source: image::ImageError,
    },
}

/// Free margin around the fitted arena (px), room for the grid labels.
pub(crate) const FIT_MARGIN_PX: f64 = 28.0;

/// The start view: the whole arena, as large as fits, clear of the legend strip.
pub fn default_camera(view: &SceneView<'_>, size: (u32, u32)) -> Camera {
    let viewport = DVec2::new(f64::from(size.0), f64::from(size.1));
    let legend = labels::legend_height(view, viewport.x);
    Camera::fit_with_insets(
        view.arena.min,
        view.arena.max,
        viewport,
        [
            FIT_MARGIN_PX,
            FIT_MARGIN_PX,
            FIT_MARGIN_PX,
            FIT_MARGIN_PX + legend,
        ],
    )
}

impl<'a> SceneView<'a> {
    /// The view of a running simulation; `overlay` is `sim.navigator_overlay()`, kept by the
    /// caller because the view borrows it.
    pub fn from_simulation(
        sim: &'a Simulation,
        overlay: &'a NavOverlay,
        options: &'a RenderOptions,
    ) -> Self {
        let world = sim.world();
        let has_readings = !sim.trace().is_empty() || sim.steps() > 0;
        SceneView {
            arena: *world.arena(),
            obstacles: world.obstacles(),
            robot: sim.robot().params,
            pose: sim.robot().pose,
            sonar: *sim.sonar().params(),
            ranges: has_readings.then(|| sim.readings().ranges),
            trail: sim.trace(),
            target: sim.target(),
            overlay,
            modes: sim.navigator().modes(),
            ghost: None,
            options,
            edit_generation: 0,
            time_s: Some(sim.time()),
        }
    }
}

/// Renders the current state of a simulation to a PNG with the default camera and options, on
/// the adapter chosen by [`HeadlessOptions::from_env`].
pub fn render_simulation_png(
    sim: &Simulation,
    size: (u32, u32),
    path: &Path,
) -> Result<(), RenderError> {
    render_simulation_png_with(
        sim,
        size,
        path,
        HeadlessOptions::from_env(),
        &RenderOptions::default(),
    )
}

/// [`render_simulation_png`] on an explicitly chosen adapter (e.g. `--software`) with the
/// given display options (e.g. `--memory`).
pub fn render_simulation_png_with(
    sim: &Simulation,
    size: (u32, u32),
    path: &Path,
    adapter: HeadlessOptions,
    options: &RenderOptions,
) -> Result<(), RenderError> {
    let overlay = sim.navigator_overlay();
    let view = SceneView::from_simulation(sim, &overlay, options);
    let mut renderer = HeadlessRenderer::new(adapter)?;
    save_png(&mut renderer, &view, size, path)
}
