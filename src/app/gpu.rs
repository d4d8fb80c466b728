//! wgpu for the window: instance, adapter, device, the window's surface and the egui
//! painter. Follows the project's feasibility notes (wgpu 30, egui-wgpu 0.37): GL needs the
//! display handle, `render` needs a `'static` pass, texture deltas must be cleared.

use std::sync::Arc;

use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::options::{Present, ScenePath, WindowOptions};
use super::scene_layer::{SceneImage, SceneLayer};
use super::state::App;
use super::window::WindowError;
use crate::render::pipeline::colour_pass;

/// Where one frame's painting spent its time, for the frame statistics.
#[derive(Debug, Clone, Copy, Default)]
pub struct PaintTimes {
    /// Waiting for the next surface texture.
    pub(crate) acquire: std::time::Duration,
    /// egui's tessellation.
    pub tessellate: std::time::Duration,
    /// Recording the scene and egui passes.
    pub encode: std::time::Duration,
    /// Submitting and presenting.
    pub(crate) submit_present: std::time::Duration,
    /// egui's clipped primitives (draw calls) and vertices this frame.
    pub primitives: usize,
    pub vertices: usize,
}

/// The GPU objects of the window.
pub struct Gpu {
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    egui: egui_wgpu::Renderer,
    scene: SceneLayer,
    /// Whether the GPU renderer draws the scene (not with [`ScenePath::Egui`]).
    scene_enabled: bool,
    max_texture_side: usize,
    /// Whether the adapter is a software rasteriser (the window then draws lean plots).
    software: bool,
}

/// MSAA samples of a scene layer drawing in `format`: the options' if set, else 4 on a GPU
/// and 1 on a software rasteriser (lavapipe spends most of a frame resolving 4x at window
/// size).
fn scene_samples(adapter: &wgpu::Adapter, format: wgpu::TextureFormat, msaa: Option<u32>) -> u32 {
    let supported = adapter
        .get_texture_format_features(format)
        .flags
        .sample_count_supported(4);
    let wanted = match msaa {
        Some(samples) => samples,
        None if adapter.get_info().device_type == wgpu::DeviceType::Cpu => 1,
        None => 4,
    };
    if wanted == 4 && supported { 4 } else { 1 }
}

impl Gpu {
    /// Sets up wgpu for `window` (size in physical pixels). A machine with no driver gets a
    /// [`WindowError::NoAdapter`] saying what to install.
    pub(crate) fn for_window(
        event_loop: &ActiveEventLoop,
        window: Arc<Window>,
        size: [u32; 2],
        options: &WindowOptions,
    ) -> Result<Gpu, WindowError> {
        let descriptor = wgpu::InstanceDescriptor::new_with_display_handle(Box::new(
            event_loop.owned_display_handle(),
        ))
        .with_env();
        let instance = wgpu::Instance::new(descriptor);
        let surface = instance
            .create_surface(window)
            .map_err(|e| WindowError::Setup(format!("cannot create the window surface: {e}")))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::default(),
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            apply_limit_buckets: false,
        }))
        .map_err(|e| WindowError::NoAdapter(e.to_string()))?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fuzzynav window"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| WindowError::Setup(format!("cannot open the GPU device: {e}")))?;
        let capabilities = surface.get_capabilities(&adapter);
        // egui blends in gamma space and prefers a plain (non-sRGB) framebuffer; on a
        // software rasteriser that also saves an sRGB decode and encode per blended pixel,
        // which was most of a frame's time on lavapipe.
        let format =
            egui_wgpu::preferred_framebuffer_format(&capabilities.formats).map_err(|_| {
                WindowError::Setup("the window surface offers no pixel format".to_owned())
            })?;
        let wanted = match options.present {
            Present::Immediate => wgpu::PresentMode::Immediate,
            Present::Mailbox => wgpu::PresentMode::Mailbox,
            Present::Fifo => wgpu::PresentMode::Fifo,
        };
        let present_mode = if capabilities.present_modes.contains(&wanted) {
            wanted
        } else {
            wgpu::PresentMode::AutoVsync
        };
        // The scene is copied into the framebuffer where the surface allows it (see
        // `scene_layer`) and its format has an sRGB form for the renderer to draw through;
        // otherwise egui shows it as an image.
        let copy_into_surface = capabilities.usages.contains(wgpu::TextureUsages::COPY_DST)
            && format.add_srgb_suffix().is_srgb()
            && options.scene != ScenePath::Image;
        let config = wgpu::SurfaceConfiguration {
            usage: if copy_into_surface {
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_DST
            } else {
                wgpu::TextureUsages::RENDER_ATTACHMENT
            },
            format,
            width: size[0].max(1),
            height: size[1].max(1),
            present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: capabilities
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: Vec::new(),
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&device, &config);
        let egui = egui_wgpu::Renderer::new(
            &device,
            format,
            egui_wgpu::RendererOptions {
                msaa_samples: 1,
                // Dithering costs a noise computation per pixel, which a software rasteriser
                // feels at window size; banding is not visible in this flat UI.
                dithering: options.dithering,
                ..Default::default()
            },
        );
        let software = adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let max_texture_side = device.limits().max_texture_dimension_2d as usize;
        let scene = if copy_into_surface {
            let samples = scene_samples(&adapter, format.add_srgb_suffix(), options.msaa);
            SceneLayer::composited(&adapter, &device, samples, format)
        } else {
            let samples = scene_samples(&adapter, super::scene_layer::SCENE_FORMAT, options.msaa);
            SceneLayer::new(&adapter, &device, samples)
        };
        Ok(Gpu {
            surface,
            device,
            queue,
            config,
            egui,
            scene,
            scene_enabled: options.scene != ScenePath::Egui,
            max_texture_side,
            software,
        })
    }

    /// Whether the adapter is a software rasteriser.
    pub fn software(&self) -> bool {
        self.software
    }

    /// The largest texture egui may upload.
    pub(crate) fn max_texture_side(&self) -> usize {
        self.max_texture_side
    }

    /// Reconfigures the surface after the window changed size (physical pixels).
    pub fn resize(&mut self, size: [u32; 2]) {
        if size[0] == 0 || size[1] == 0 {
            return;
        }
        self.config.width = size[0];
        self.config.height = size[1];
        self.surface.configure(&self.device, &self.config);
    }

    /// Paints one egui frame (and the scene layer) and presents it, returning where the time
    /// went. A frame the surface cannot take (outdated, lost, occluded) is skipped without a
    /// word: the next frame tries again.
    pub fn paint(
        &mut self,
        context: &egui::Context,
        mut output: egui::FullOutput,
        pixels_per_point: f32,
        app: &mut App,
    ) -> PaintTimes {
        let mut times = PaintTimes::default();
        let started = std::time::Instant::now();
        // Texture uploads first: a skipped frame must not lose the font atlas.
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                self.egui
                    .update_texture(&self.device, &self.queue, *id, delta);
            }
        }
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame)
            | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                free_textures(&mut self.egui, &mut output.textures_delta);
                return times;
            }
            wgpu::CurrentSurfaceTexture::Timeout
            | wgpu::CurrentSurfaceTexture::Occluded
            | wgpu::CurrentSurfaceTexture::Validation => {
                free_textures(&mut self.egui, &mut output.textures_delta);
                return times;
            }
        };
        let acquired = std::time::Instant::now();
        times.acquire = acquired.duration_since(started);
        let primitives = context.tessellate(std::mem::take(&mut output.shapes), pixels_per_point);
        times.primitives = primitives.len();
        times.vertices = primitives
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                _ => 0,
            })
            .sum();
        let tessellated = std::time::Instant::now();
        times.tessellate = tessellated.duration_since(acquired);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point,
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("fuzzynav frame"),
            });
        if self.scene_enabled {
            self.scene
                .render(&self.device, &self.queue, &mut encoder, &mut self.egui, app);
        } else {
            app.view.scene_image = None;
        }
        let mut commands = self.egui.update_buffers(
            &self.device,
            &self.queue,
            &mut encoder,
            &primitives,
            &screen,
        );
        let clear = wgpu::LoadOp::Clear(self.clear_colour(context));
        let egui_load = if app.view.scene_image == Some(SceneImage::Composited) {
            // Clear, put the scene in, then let egui paint over both.
            drop(colour_pass(&mut encoder, "clear", &view, None, clear));
            self.scene.composite(&mut encoder, &frame.texture);
            wgpu::LoadOp::Load
        } else {
            clear
        };
        {
            let mut pass =
                colour_pass(&mut encoder, "egui", &view, None, egui_load).forget_lifetime();
            self.egui.render(&mut pass, &primitives, &screen);
        }
        commands.push(encoder.finish());
        let encoded = std::time::Instant::now();
        times.encode = encoded.duration_since(tessellated);
        self.queue.submit(commands);
        self.queue.present(frame);
        free_textures(&mut self.egui, &mut output.textures_delta);
        times.submit_present = encoded.elapsed();
        times
    }
}

impl Gpu {
    /// The panels' background in the framebuffer's encoding: the panels leave their fill to
    /// this clear (see `View::panels_on_cleared_frame`).
    fn clear_colour(&self, context: &egui::Context) -> wgpu::Color {
        let fill = context.global_style().visuals.panel_fill;
        let [r, g, b, a] = if self.config.format.is_srgb() {
            egui::Rgba::from(fill).to_array()
        } else {
            fill.to_normalized_gamma_f32()
        };
        wgpu::Color {
            r: f64::from(r),
            g: f64::from(g),
            b: f64::from(b),
            a: f64::from(a),
        }
    }
}

fn free_textures(renderer: &mut egui_wgpu::Renderer, delta: &mut egui::TexturesDelta) {
    for id in &delta.free {
        renderer.free_texture(id);
    }
    delta.clear();
}
