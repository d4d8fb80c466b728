//! GPU objects of the scene: the one render pipeline, its uniforms, and growable buffers.

use super::camera::Camera;
use super::geometry::Vertex;

/// The scene shader, loaded at compile time.
pub(crate) const SCENE_SHADER: &str = include_str!("../../../shaders/scene.wgsl");

/// Dash pattern of dashed strokes (virtual obstacles): on-length and period in pixels.
pub(crate) const DASH_ON_PX: f32 = 9.0;
/// Period of the dash pattern in pixels.
pub(crate) const DASH_PERIOD_PX: f32 = 15.0;

/// A render pass on one colour attachment (optionally resolved) that starts with `load` and
/// keeps what it draws: the only kind of pass the scene, the window and its tests record,
/// and wgpu's descriptor is long enough to be worth writing once.
pub fn colour_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    resolve_target: Option<&wgpu::TextureView>,
    load: wgpu::LoadOp<wgpu::Color>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations {
                load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The uniform block of `scene.wgsl` (`Globals`); declared once per side, size asserted.
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub(crate) struct Globals {
    pub center_in_world: [f32; 2],
    pub(crate) clip_from_world_scale: [f32; 2],
    pub pixels_per_metre: f32,
    pub(crate) decode_srgb: u32,
    pub(crate) dash_period_px: f32,
    pub(crate) dash_on_px: f32,
}

const _: () = assert!(std::mem::size_of::<Globals>() == 32);

impl Globals {
    /// The uniforms for one camera on a target of the given format.
    pub fn new(camera: &Camera, format: wgpu::TextureFormat) -> Self {
        let size = camera.viewport_size.max(glam::DVec2::ONE);
        let scale = 2.0 * camera.pixels_per_metre / size;
        Self {
            center_in_world: camera.center_in_world.as_vec2().to_array(),
            clip_from_world_scale: scale.as_vec2().to_array(),
            pixels_per_metre: camera.pixels_per_metre as f32,
            decode_srgb: u32::from(format.is_srgb()),
            dash_period_px: DASH_PERIOD_PX,
            dash_on_px: DASH_ON_PX,
        }
    }
}

/// The scene's render pipeline and uniform binding.
#[derive(Debug)]
pub(crate) struct ScenePipeline {
    pub pipeline: wgpu::RenderPipeline,
    pub(crate) globals_buffer: wgpu::Buffer,
    pub(crate) bind_group: wgpu::BindGroup,
}

impl ScenePipeline {
    /// Builds the pipeline for a colour format and MSAA sample count.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fuzzynav scene shader"),
            source: wgpu::ShaderSource::Wgsl(SCENE_SHADER.into()),
        });
        let globals_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("fuzzynav scene globals"),
            size: std::mem::size_of::<Globals>() as wgpu::BufferAddress,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("fuzzynav scene globals layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fuzzynav scene globals"),
            layout: &bind_group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals_buffer.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("fuzzynav scene pipeline layout"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("fuzzynav scene pipeline"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(Vertex::layout())],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: None,
            multisample: wgpu::MultisampleState {
                count: sample_count,
                mask: !0,
                alpha_to_coverage_enabled: false,
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            pipeline,
            globals_buffer,
            bind_group,
        }
    }
}

/// A GPU buffer that grows by doubling. `append` keeps the old contents with a GPU-side copy,
/// so appending n bytes uploads n bytes, whatever is already there.
#[derive(Debug)]
pub(crate) struct GrowableBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
    capacity: u64,
    /// Bytes in use from the start of the buffer.
    pub len: u64,
}

impl GrowableBuffer {
    /// An empty buffer for `usage` (VERTEX or INDEX); no GPU memory until the first write.
    pub fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage: usage | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
            buffer: None,
            capacity: 0,
            len: 0,
        }
    }

    /// The buffer, if anything was ever written.
    pub fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }

    fn reserve(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, needed: u64) {
        if needed <= self.capacity && self.buffer.is_some() {
            return;
        }
        let capacity = needed.max(self.capacity * 2).max(4096).next_multiple_of(4);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(self.label),
            size: capacity,
            usage: self.usage,
            mapped_at_creation: false,
        });
        if let Some(old) = &self.buffer
            && self.len > 0
        {
            encoder.copy_buffer_to_buffer(old, 0, &buffer, 0, self.len);
        }
        self.buffer = Some(buffer);
        self.capacity = capacity;
    }

    /// Appends bytes after the current contents; returns the bytes uploaded.
    pub(crate) fn append(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        data: &[u8],
    ) -> u64 {
        if data.is_empty() {
            return 0;
        }
        // wgpu writes need 4-byte sizes and offsets; vertices (28 B) and u32 indices keep both.
        let padded_len = (data.len() as u64).next_multiple_of(4);
        self.reserve(device, encoder, self.len + padded_len);
        if let Some(buffer) = &self.buffer {
            if padded_len == data.len() as u64 {
                queue.write_buffer(buffer, self.len, data);
            } else {
                let mut padded = data.to_vec();
                padded.resize(padded_len as usize, 0);
                queue.write_buffer(buffer, self.len, &padded);
            }
        }
        self.len += padded_len;
        padded_len
    }
}
