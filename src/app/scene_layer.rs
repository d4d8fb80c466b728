//! The scene in the central area, drawn by the project's wgpu [`SceneRenderer`] into an
//! offscreen texture. The same renderer draws `fuzzynav render`'s PNGs, so the window shows
//! what the headless renderer writes. The editor's handles and the start pose are painted over
//! it by egui (see `ui::scene`).
//!
//! Each frame: the egui pass lays out the panels and records the scene rectangle; then
//! [`SceneLayer::render`] redraws the texture at that size from the simulation. The texture
//! reaches the screen one of two ways:
//! - *as an egui image* ([`SceneLayer::new`], used by the UI tests' renderer): egui samples
//!   it like any texture;
//! - *copied into the framebuffer* ([`SceneLayer::composited`], used by the window): a texture
//!   copy puts it under egui's pass, and egui leaves that rectangle unpainted. On a software
//!   rasteriser egui's fragment shader is most of a frame's cost and the scene is the
//!   largest thing it would shade (about 45 % of the window's egui pixels); a copy is a
//!   memcpy.

use crate::render::{Camera, GhostView, RenderOptions, SceneRenderer, SceneView};

use super::runner::Runner;
use super::state::App;

/// The format the scene renderer draws in for the egui-image mode: sRGB, so it blends in
/// linear light exactly as `fuzzynav render` does for its PNGs.
pub(crate) const SCENE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// The storage format of the scene image egui samples. egui expects texels that are already
/// gamma-encoded (its own textures are plain `Rgba8Unorm`): sampling the sRGB view would
/// decode them once more and darken the scene against the headless PNGs.
const SCENE_STORAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// How the last rendered scene reaches the screen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SceneImage {
    /// egui shows this texture (its egui id) as an image.
    Texture(egui::TextureId),
    /// The frame copies the scene into the framebuffer before egui paints; egui must leave
    /// the scene rectangle unpainted (apart from its overlays).
    Composited,
}

struct Targets {
    size: [u32; 2],
    /// The texture egui samples or the frame copies from, in the storage format.
    image: wgpu::Texture,
    multisampled: Option<wgpu::TextureView>,
    /// The sRGB view the renderer draws (or resolves) into: a view of `image`, or of
    /// `drawn` where the device cannot reinterpret `image` as sRGB.
    resolved: wgpu::TextureView,
    /// A separate sRGB texture, copied byte for byte into `image` after each render, on
    /// devices without sRGB view formats (GL).
    drawn: Option<wgpu::Texture>,
}

/// The renderer, its offscreen texture and the egui registration of that texture.
pub struct SceneLayer {
    renderer: SceneRenderer,
    sample_count: u32,
    /// The texture's storage format; the renderer draws through its sRGB variant.
    storage_format: wgpu::TextureFormat,
    /// The device can view a texture of `storage_format` as sRGB.
    srgb_views: bool,
    /// Copied into the framebuffer rather than shown by egui.
    composited: bool,
    targets: Option<Targets>,
    texture: Option<egui::TextureId>,
    /// Where the last render goes in the framebuffer (pixels), in the composited mode.
    origin_px: [u32; 2],
    options: RenderOptions,
}

impl SceneLayer {
    /// A layer that egui shows as an image, drawing with `sample_count` MSAA samples (1
    /// turns MSAA off).
    pub fn new(adapter: &wgpu::Adapter, device: &wgpu::Device, sample_count: u32) -> SceneLayer {
        SceneLayer::with_mode(adapter, device, sample_count, SCENE_STORAGE_FORMAT, false)
    }

    /// A layer copied into a framebuffer of `framebuffer_format` (which must allow
    /// `COPY_DST`) by [`SceneLayer::composite`].
    pub fn composited(
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        sample_count: u32,
        framebuffer_format: wgpu::TextureFormat,
    ) -> SceneLayer {
        SceneLayer::with_mode(adapter, device, sample_count, framebuffer_format, true)
    }

    fn with_mode(
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        sample_count: u32,
        storage_format: wgpu::TextureFormat,
        composited: bool,
    ) -> SceneLayer {
        let sample_count = sample_count.max(1);
        SceneLayer {
            renderer: SceneRenderer::new(device, storage_format.add_srgb_suffix(), sample_count),
            sample_count,
            storage_format,
            srgb_views: adapter
                .get_downlevel_capabilities()
                .flags
                .contains(wgpu::DownlevelFlags::VIEW_FORMATS),
            composited,
            targets: None,
            texture: None,
            origin_px: [0, 0],
            options: window_render_options(false),
        }
    }

    /// Whether [`SceneLayer::composite`] puts the scene on screen (rather than egui).
    pub fn is_composited(&self) -> bool {
        self.composited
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
        let srgb = self.storage_format.add_srgb_suffix();
        let texture = |label, format, sample_count, usage, view_formats| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats,
            })
        };
        let srgb_view: &[wgpu::TextureFormat] = if self.srgb_views { &[srgb] } else { &[] };
        let image = texture(
            "fuzzynav scene image",
            self.storage_format,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
            srgb_view,
        );
        let drawn = (!self.srgb_views).then(|| {
            texture(
                "fuzzynav scene drawn",
                srgb,
                1,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                &[],
            )
        });
        let resolved = drawn
            .as_ref()
            .unwrap_or(&image)
            .create_view(&wgpu::TextureViewDescriptor {
                format: Some(srgb),
                ..Default::default()
            });
        let multisampled = (self.sample_count > 1).then(|| {
            texture(
                "fuzzynav scene msaa",
                srgb,
                self.sample_count,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
                &[],
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        if !self.composited {
            let sampled = image.create_view(&wgpu::TextureViewDescriptor::default());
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
        }
        self.targets = Some(Targets {
            size,
            image,
            multisampled,
            resolved,
            drawn,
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
        let Some(request) = app.view.scene_request else {
            return;
        };
        let limit = device.limits().max_texture_dimension_2d;
        let size = [
            request.size_px[0].clamp(1, limit),
            request.size_px[1].clamp(1, limit),
        ];
        self.ensure_targets(device, egui_renderer, size);
        let Some(targets) = &self.targets else {
            return;
        };
        let image = match self.texture {
            _ if self.composited => SceneImage::Composited,
            Some(texture) => SceneImage::Texture(texture),
            None => return,
        };
        self.origin_px = request.origin_px;
        let runner = &app.session.runner;
        self.options.memory = app.view.show_memory;
        let overlay = runner.primary.sim.navigator_overlay();
        let revision = app.document.editor.revision();
        let view = scene_view(runner, revision, &overlay, &self.options);
        let camera = render_camera(&app.view.camera, request.pixels_per_point, size);
        let target = crate::render::RenderTarget {
            color: targets.multisampled.as_ref().unwrap_or(&targets.resolved),
            resolve: targets.multisampled.as_ref().map(|_| &targets.resolved),
            size: (size[0], size[1]),
            clear: true,
        };
        self.renderer
            .draw(device, queue, encoder, &target, &view, &camera);
        if let Some(drawn) = &targets.drawn {
            // Formats that differ only in sRGB-ness copy their bytes unchanged.
            encoder.copy_texture_to_texture(
                drawn.as_image_copy(),
                targets.image.as_image_copy(),
                targets.image.size(),
            );
        }
        app.view.scene_image = Some(image);
    }

    /// Copies the last render into `framebuffer` (a texture of the storage format with
    /// `COPY_DST`) at the scene rectangle, cut to the framebuffer's edges. Call it after the
    /// framebuffer is cleared and before egui paints over it. Does nothing in the egui-image
    /// mode.
    pub fn composite(&self, encoder: &mut wgpu::CommandEncoder, framebuffer: &wgpu::Texture) {
        let Some(targets) = self.targets.as_ref().filter(|_| self.composited) else {
            return;
        };
        let [x, y] = self.origin_px;
        let width = targets.size[0].min(framebuffer.width().saturating_sub(x));
        let height = targets.size[1].min(framebuffer.height().saturating_sub(y));
        if width == 0 || height == 0 {
            return;
        }
        encoder.copy_texture_to_texture(
            targets.image.as_image_copy(),
            wgpu::TexelCopyTextureInfo {
                texture: framebuffer,
                mip_level: 0,
                origin: wgpu::Origin3d { x, y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
}

/// The options the window draws its scene with: what `fuzzynav render` draws, except that
/// the labels and the legend are painted by the window's own egui pass over the image (crisper
/// text, one egui context) with the renderer's [`crate::render::labels::paint_labels`].
/// `memory` is the View's memory toggle ([`crate::app::View::show_memory`]).
pub(crate) fn window_render_options(memory: bool) -> RenderOptions {
    RenderOptions {
        builtin_labels: false,
        memory,
        ..RenderOptions::default()
    }
}

/// What the window's scene shows this frame: the primary run, its navigator's `overlay`, the
/// ghost run if any, and the editor's `revision` (so edited geometry is rebuilt at once).
pub(crate) fn scene_view<'a>(
    runner: &'a Runner,
    revision: u64,
    overlay: &'a crate::sim::NavOverlay,
    options: &'a RenderOptions,
) -> SceneView<'a> {
    let primary = &runner.primary.sim;
    let mut view = SceneView::from_simulation(primary, overlay, options);
    view.edit_generation = revision;
    if let Some(ghost) = &runner.ghost {
        view.ghost = Some(GhostView {
            pose: ghost.sim.robot().pose,
            trail: ghost.sim.trace(),
            label: ghost.method.name(),
            modes: ghost.sim.navigator().modes(),
        });
    }
    view
}

/// The renderer's pixel camera for the window's point `camera`, drawing into a texture of
/// `size` pixels (the scene rectangle's size rounded to whole pixels, its origin at 0).
pub(crate) fn render_camera(camera: &Camera, pixels_per_point: f32, size: [u32; 2]) -> Camera {
    let mut camera = camera.scaled(f64::from(pixels_per_point));
    camera.set_viewport(
        glam::DVec2::ZERO,
        glam::DVec2::new(f64::from(size[0]), f64::from(size[1])),
    );
    camera
}

/// What the egui pass asks the scene layer to draw next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneRequest {
    /// Top-left corner of the scene rectangle in framebuffer pixels.
    pub origin_px: [u32; 2],
    /// Size of the scene rectangle in pixels.
    pub size_px: [u32; 2],
    /// Pixels per egui point.
    pub pixels_per_point: f32,
}
