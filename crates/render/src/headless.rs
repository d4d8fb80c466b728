//! Rendering without a window: a device without a surface, an offscreen (multisampled) target,
//! and readback into an `image::RgbaImage`. Snapshot tests, `fuzzynav render` and the bench all
//! go through here, drawing with the same [`SceneRenderer`] the window uses.

use std::path::Path;
use std::sync::{Arc, Mutex};

use super::RenderError;
use super::camera::Camera;
use super::renderer::{FrameStats, RenderTarget, SceneRenderer};
use super::view::SceneView;

/// The offscreen colour format: sRGB bytes, as PNG files want them.
pub(crate) const HEADLESS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Environment variable that asks for the software (CPU) adapter, e.g. for reproducible images
/// on a machine that also has a GPU.
pub(crate) const SOFTWARE_RENDER_ENV: &str = "FUZZYNAV_SOFTWARE_RENDER";

/// How to pick the adapter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HeadlessOptions {
    /// Insist on a CPU adapter (lavapipe or llvmpipe), so images are reproducible. Also set by
    /// `FUZZYNAV_SOFTWARE_RENDER=1`.
    pub software: bool,
    /// Disable MSAA even where the adapter offers 4x.
    pub no_msaa: bool,
}

impl HeadlessOptions {
    /// Options from the environment: `FUZZYNAV_SOFTWARE_RENDER=1` selects the CPU adapter.
    pub fn from_env() -> Self {
        let software = std::env::var(SOFTWARE_RENDER_ENV).is_ok_and(|v| v == "1" || v == "true");
        Self {
            software,
            no_msaa: false,
        }
    }
}

/// What to install when there is no adapter at all.
pub(crate) const INSTALL_HINT: &str = "install the software Vulkan driver: apt-get install mesa-vulkan-drivers libvulkan1 \
     (or for GL: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)";

struct Target {
    size: (u32, u32),
    resolve: wgpu::Texture,
    multisampled: Option<wgpu::Texture>,
    readback: Readback,
}

/// A mappable buffer that brings a 4-byte-per-texel texture of one size back to the CPU: the
/// headless renderer keeps one per target size, and the window's tests read a framebuffer
/// through one.
pub struct Readback {
    buffer: wgpu::Buffer,
    /// Rows are padded to wgpu's copy alignment (256 bytes).
    padded_bytes_per_row: u32,
    size: (u32, u32),
}

impl Readback {
    /// A buffer for textures of `size` (width, height) pixels.
    pub fn new(device: &wgpu::Device, size: (u32, u32)) -> Readback {
        let padded_bytes_per_row =
            (size.0 * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("fuzzynav readback"),
            size: u64::from(padded_bytes_per_row) * u64::from(size.1),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            buffer,
            padded_bytes_per_row,
            size,
        }
    }

    /// Appends a copy of `texture` (of this readback's size) to `encoder`, submits it with the
    /// work already recorded there, waits for the GPU and returns the pixels without the row
    /// padding.
    pub fn read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mut encoder: wgpu::CommandEncoder,
        texture: &wgpu::Texture,
    ) -> Result<image::RgbaImage, RenderError> {
        let (width, height) = self.size;
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_bytes_per_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([encoder.finish()]);
        let slice = self.buffer.slice(..);
        let (sender, receiver) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            let _ = sender.send(result);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|error| RenderError::Gpu(error.to_string()))?;
        receiver
            .recv()
            .map_err(|error| RenderError::Readback(error.to_string()))?
            .map_err(|error| RenderError::Readback(error.to_string()))?;
        let mut pixels = Vec::with_capacity((width * height * 4) as usize);
        {
            let mapped = slice
                .get_mapped_range()
                .map_err(|error| RenderError::Readback(error.to_string()))?;
            let row_bytes = (width * 4) as usize;
            for row in mapped
                .chunks(self.padded_bytes_per_row as usize)
                .take(height as usize)
            {
                pixels.extend_from_slice(&row[..row_bytes]);
            }
        }
        self.buffer.unmap();
        image::RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong size".into()))
    }
}

/// A GPU device with no surface and a [`SceneRenderer`] drawing into an offscreen texture.
pub struct HeadlessRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter_info: wgpu::AdapterInfo,
    sample_count: u32,
    renderer: SceneRenderer,
    target: Option<Target>,
    gpu_error: Arc<Mutex<Option<String>>>,
}

impl std::fmt::Debug for HeadlessRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HeadlessRenderer")
            .field("adapter", &self.adapter_info.name)
            .field("backend", &self.adapter_info.backend)
            .field("sample_count", &self.sample_count)
            .finish_non_exhaustive()
    }
}

impl HeadlessRenderer {
    /// Creates the device. Fails with [`RenderError::NoAdapter`] (naming what to install) when
    /// there is no usable adapter; never panics.
    pub fn new(options: HeadlessOptions) -> Result<Self, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::default(),
            force_fallback_adapter: options.software,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|error| RenderError::NoAdapter {
            details: error.to_string(),
        })?;
        let adapter_info = adapter.get_info();
        if options.software && adapter_info.device_type != wgpu::DeviceType::Cpu {
            return Err(RenderError::NoAdapter {
                details: format!(
                    "a software adapter was asked for, but only {} was found",
                    adapter_info.name
                ),
            });
        }
        let (device, queue) =
            pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("fuzzynav headless"),
                required_limits:
                    wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
                ..Default::default()
            }))?;
        let gpu_error = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&gpu_error);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            if let Ok(mut slot) = sink.lock() {
                slot.get_or_insert_with(|| error.to_string());
            }
        }));
        let sample_count = if options.no_msaa {
            1
        } else {
            super::renderer::supported_sample_count(&adapter, HEADLESS_FORMAT)
        };
        let renderer = SceneRenderer::new(&device, HEADLESS_FORMAT, sample_count);
        Ok(Self {
            device,
            queue,
            adapter_info,
            sample_count,
            renderer,
            target: None,
            gpu_error,
        })
    }

    /// The adapter in use (name, backend, CPU or GPU), for logs and bench reports.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.adapter_info
    }

    /// 4 where the adapter offers 4x MSAA for the target format, else 1.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Makes sure the offscreen textures and the readback buffer match `size`.
    fn ensure_target(&mut self, size: (u32, u32)) {
        if self.target.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        };
        let texture = |sample_count: u32, usage: wgpu::TextureUsages| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("fuzzynav headless target"),
                size: extent,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format: HEADLESS_FORMAT,
                usage,
                view_formats: &[],
            })
        };
        let resolve = texture(
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let multisampled = (self.sample_count > 1)
            .then(|| texture(self.sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT));
        self.target = Some(Target {
            size,
            resolve,
            multisampled,
            readback: Readback::new(&self.device, size),
        });
    }

    /// Renders one frame of `view` through `camera` at `size` and reads it back.
    pub fn render(
        &mut self,
        view: &SceneView<'_>,
        camera: &Camera,
        size: (u32, u32),
    ) -> Result<(image::RgbaImage, FrameStats), RenderError> {
        let max = self.device.limits().max_texture_dimension_2d;
        if size.0 == 0 || size.1 == 0 || size.0 > max || size.1 > max {
            return Err(RenderError::InvalidSize {
                width: size.0,
                height: size.1,
                max,
            });
        }
        self.ensure_target(size);
        let Some(target) = &self.target else {
            return Err(RenderError::Gpu("offscreen target missing".into()));
        };
        let resolve_view = target
            .resolve
            .create_view(&wgpu::TextureViewDescriptor::default());
        let multisampled_view = target
            .multisampled
            .as_ref()
            .map(|t| t.create_view(&wgpu::TextureViewDescriptor::default()));
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("fuzzynav headless frame"),
            });
        let render_target = match &multisampled_view {
            Some(color) => RenderTarget {
                color,
                resolve: Some(&resolve_view),
                size,
                clear: true,
            },
            None => RenderTarget {
                color: &resolve_view,
                resolve: None,
                size,
                clear: true,
            },
        };
        let stats = self.renderer.draw(
            &self.device,
            &self.queue,
            &mut encoder,
            &render_target,
            view,
            camera,
        );
        let image = target
            .readback
            .read(&self.device, &self.queue, encoder, &target.resolve)?;
        if let Some(error) = self.gpu_error.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(RenderError::Gpu(error));
        }
        Ok((image, stats))
    }

    /// Renders with the default camera (the arena fitted, legend strip kept free).
    pub fn render_fitted(
        &mut self,
        view: &SceneView<'_>,
        size: (u32, u32),
    ) -> Result<(image::RgbaImage, FrameStats), RenderError> {
        let camera = super::default_camera(view, size);
        self.render(view, &camera, size)
    }
}

/// Renders `view` with the default camera and writes a PNG.
pub fn save_png(
    renderer: &mut HeadlessRenderer,
    view: &SceneView<'_>,
    size: (u32, u32),
    path: &Path,
) -> Result<(), RenderError> {
    let (image, _) = renderer.render_fitted(view, size)?;
    image.save(path).map_err(|source| RenderError::Image {
        path: path.to_path_buf(),
        source,
    })
}
