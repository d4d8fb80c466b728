//! The scene in the central area, drawn by the project's wgpu [`SceneRenderer`] into an
//! offscreen texture that egui shows as an image. The same renderer draws `fuzzynav render`'s
//! PNGs, so the window shows what the headless renderer writes. The editor's handles and the
//! start pose are painted over it by egui (see `ui::scene`).
//!
//! Each frame: the egui pass shows the texture and records the scene rectangle; then
//! [`SceneLayer::render`] redraws the texture at that size from the simulation, before egui's
//! own render pass samples it.

use crate::render::{Camera as RenderCamera, GhostView, RenderOptions, SceneRenderer, SceneView};

use super::state::App;

/// The format the scene renderer draws in: sRGB, so it blends in linear light exactly as
/// `fuzzynav render` does for its PNGs.
pub const SCENE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The storage format of the scene image, which egui samples. egui expects texels that are
/// already gamma-encoded (its own textures are plain `Rgba8Unorm`): sampling the sRGB view
/// would decode them once more and darken the scene against the headless PNGs.
const SCENE_STORAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The scene image egui shows, as last rendered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneImage {
    /// The egui id of the texture.
    pub texture: egui::TextureId,
    /// Its size in pixels.
    pub size_px: [u32; 2],
}

struct Targets {
    size: [u32; 2],
    multisampled: Option<wgpu::TextureView>,
    /// The sRGB view the renderer draws (or resolves) into.
    resolved: wgpu::TextureView,
}

/// The renderer, its offscreen texture and the egui registration of that texture.
pub struct SceneLayer {
    renderer: SceneRenderer,
    sample_count: u32,
    targets: Option<Targets>,
    texture: Option<egui::TextureId>,
    options: RenderOptions,
}

impl SceneLayer {
    /// A layer drawing with `sample_count` MSAA samples (1 turns MSAA off).
    pub fn new(device: &wgpu::Device, sample_count: u32) -> SceneLayer {
        let sample_count = sample_count.max(1);
        SceneLayer {
            renderer: SceneRenderer::new(device, SCENE_FORMAT, sample_count),
            sample_count,
            targets: None,
            texture: None,
            options: RenderOptions {
                // The legend and labels are painted by egui over the image (crisper text,
                // and the window's own legend shows the methods).
                builtin_labels: false,
                legend: false,
                ..RenderOptions::default()
            },
        }
    }

    /// The display options (grid, cones, names) the scene is drawn with.
    pub fn options(&self) -> &RenderOptions {
        &self.options
    }

    fn ensure_targets(
        &mut self,
        device: &wgpu::Device,
        egui_renderer: &mut egui_wgpu::Renderer,
        size: [u32; 2],
    ) {
        if self.targets.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let image = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("fuzzynav scene image"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SCENE_STORAGE_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[SCENE_FORMAT],
        });
        let resolved = image.create_view(&wgpu::TextureViewDescriptor {
            format: Some(SCENE_FORMAT),
            ..Default::default()
        });
        let sampled = image.create_view(&wgpu::TextureViewDescriptor::default());
        let multisampled = (self.sample_count > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("fuzzynav scene msaa"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format: SCENE_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        match self.texture {
            Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                device,
                &sampled,
                wgpu::FilterMode::Nearest,
                id,
            ),
            None => {
                self.texture = Some(egui_renderer.register_native_texture(
                    device,
                    &sampled,
                    wgpu::FilterMode::Nearest,
                ));
            }
        }
        self.targets = Some(Targets {
            size,
            multisampled,
            resolved,
        });
    }

    /// Redraws the scene image for the rectangle the last egui pass gave the scene, and tells
    /// `app` which texture to show. Does nothing while the scene has no area.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        egui_renderer: &mut egui_wgpu::Renderer,
        app: &mut App,
    ) {
        let Some(request) = app.scene_request else {
            return;
        };
        let limit = device.limits().max_texture_dimension_2d;
        let size = [
            request.size_px[0].clamp(1, limit),
            request.size_px[1].clamp(1, limit),
        ];
        self.ensure_targets(device, egui_renderer, size);
        let (Some(targets), Some(texture)) = (&self.targets, self.texture) else {
            return;
        };
        let primary = &app.runner.primary.sim;
        let overlay = primary.navigator_overlay();
        let mut view = SceneView::from_simulation(primary, &overlay, &self.options);
        view.edit_generation = app.editor.revision();
        if let Some(ghost) = &app.runner.ghost {
            view.ghost = Some(GhostView {
                pose: ghost.sim.robot().pose,
                trail: ghost.sim.trace(),
            });
        }
        let camera = render_camera(app, request.pixels_per_point, size);
        let target = crate::render::RenderTarget {
            color: targets.multisampled.as_ref().unwrap_or(&targets.resolved),
            resolve: targets.multisampled.as_ref().map(|_| &targets.resolved),
            size: (size[0], size[1]),
            clear: true,
        };
        self.renderer
            .draw(device, queue, encoder, &target, &view, &camera);
        app.scene_image = Some(SceneImage {
            texture,
            size_px: size,
        });
    }
}

/// The renderer's pixel camera for the app's point camera.
pub fn render_camera(app: &App, pixels_per_point: f32, size: [u32; 2]) -> RenderCamera {
    RenderCamera {
        center_in_world: app.camera.centre,
        pixels_per_metre: app.camera.points_per_metre * f64::from(pixels_per_point),
        viewport_origin: glam::DVec2::ZERO,
        viewport_size: glam::DVec2::new(f64::from(size[0]), f64::from(size[1])),
    }
}

/// What the egui pass asks the scene layer to draw next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneRequest {
    /// Size of the scene rectangle in pixels.
    pub size_px: [u32; 2],
    /// Pixels per egui point.
    pub pixels_per_point: f32,
}
