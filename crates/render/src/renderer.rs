//! [`SceneRenderer`]: turns a [`SceneView`] into draw calls on any colour target (the window's
//! surface texture or the headless offscreen texture), uploading only what changed.

use glam::DVec2;

use super::camera::Camera;
use super::geometry::{Mesh, Vertex, trail_segment};
use super::labels::paint_labels;
use super::palette::{self, Rgba};
use super::pipeline::{Globals, GrowableBuffer, ScenePipeline};
use super::scene;
use super::trail::{TrailSegment, TrailSimplifier};
use super::view::SceneView;
use fuzzynav_sim::{Mode, TraceRow};

/// What one frame cost, so "upload proportional to what changed" can be checked and shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameStats {
    /// Bytes written to GPU buffers by the scene this frame (vertices, indices, uniforms).
    pub bytes_uploaded: u64,
    /// Bytes of the egui label pass (egui re-uploads its small mesh every frame).
    pub label_bytes_uploaded: u64,
    /// Scene draw calls (at most 6, whatever the obstacle count).
    pub draw_calls: u32,
    /// Draw calls of the egui label pass.
    pub label_draw_calls: u32,
    /// Whether the static world layer was re-tessellated this frame.
    pub world_rebuilt: bool,
    /// Whether the navigator overlay layer was re-tessellated this frame.
    pub overlay_rebuilt: bool,
    /// Trail segments on the GPU, and how many were appended this frame (main run).
    pub trail_segments: u64,
    pub trail_segments_added: u64,
}

/// Where one draw goes. `color` is the attachment drawn into (multisampled when the renderer
/// was made with a sample count above 1); `resolve` is the single-sample texture it resolves to.
pub struct RenderTarget<'a> {
    pub color: &'a wgpu::TextureView,
    pub resolve: Option<&'a wgpu::TextureView>,
    /// Size of the whole attachment (px).
    pub size: (u32, u32),
    /// Clear the attachment first (with the background colour); false draws over what is there.
    pub clear: bool,
}

/// The multisampled colour texture a window needs to draw with a renderer made with
/// `sample_count > 1`: draw into its view and resolve into the surface texture. Recreate it when
/// the surface is resized. `None` when `sample_count` is 1 (draw straight into the surface).
pub fn create_msaa_texture(
    device: &wgpu::Device,
    format: wgpu::TextureFormat,
    size: (u32, u32),
    sample_count: u32,
) -> Option<wgpu::Texture> {
    (sample_count > 1).then(|| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some("fuzzynav msaa target"),
            size: wgpu::Extent3d {
                width: size.0.max(1),
                height: size.1.max(1),
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
    })
}

/// The largest MSAA sample count up to 4 that `adapter` supports for `format`: 4 or 1.
pub fn supported_sample_count(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    if adapter
        .get_texture_format_features(format)
        .flags
        .sample_count_supported(4)
    {
        4
    } else {
        1
    }
}

/// A layer uploaded once and again only when its content key changes.
struct CachedLayer {
    vertices: GrowableBuffer,
    indices: GrowableBuffer,
    index_count: u32,
    key: Option<u64>,
}

impl CachedLayer {
    fn new(name: &'static str) -> Self {
        Self {
            vertices: GrowableBuffer::new(name, wgpu::BufferUsages::VERTEX),
            indices: GrowableBuffer::new(name, wgpu::BufferUsages::INDEX),
            index_count: 0,
            key: None,
        }
    }

    fn upload(&mut self, gpu: &mut Upload<'_>, mesh: &Mesh) -> u64 {
        self.index_count = mesh.buffers.indices.len() as u32;
        self.vertices.len = 0;
        self.indices.len = 0;
        self.append(gpu, &mesh.buffers.vertices, &mesh.buffers.indices)
    }

    /// Appends vertices and indices after the contents; returns the bytes uploaded. The one
    /// upload of both buffers, for the whole-layer rebuild and the trails' appends alike.
    fn append(&mut self, gpu: &mut Upload<'_>, vertices: &[Vertex], indices: &[u32]) -> u64 {
        let vertices = bytemuck::cast_slice(vertices);
        let indices = bytemuck::cast_slice(indices);
        self.vertices
            .append(gpu.device, gpu.queue, gpu.encoder, vertices)
            + self
                .indices
                .append(gpu.device, gpu.queue, gpu.encoder, indices)
    }

    /// Tessellates (`build`, into `scratch`) and uploads the layer when `key` differs from the
    /// content it holds; the bytes uploaded, or `None` when it was current.
    fn refresh(
        &mut self,
        gpu: &mut Upload<'_>,
        scratch: &mut Mesh,
        key: u64,
        build: impl FnOnce(&mut Mesh),
    ) -> Option<u64> {
        if self.key == Some(key) {
            return None;
        }
        scratch.clear();
        build(scratch);
        self.key = Some(key);
        Some(self.upload(gpu, scratch))
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, range: std::ops::Range<u32>) -> u32 {
        match (self.vertices.buffer(), self.indices.buffer()) {
            (Some(vertices), Some(indices)) if !range.is_empty() => {
                pass.set_vertex_buffer(0, vertices.slice(..));
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(range, 0, 0..1);
                1
            }
            _ => 0,
        }
    }
}

/// An append-only trail on the GPU: new rows go through the simplifier, and only the segments
/// it finishes are uploaded. The open tail is drawn with the dynamic layer.
struct TrailLayer {
    layer: CachedLayer,
    vertex_count: u32,
    rows_done: usize,
    first_row: Option<DVec2>,
    last_row: Option<DVec2>,
    simplifier: TrailSimplifier,
    segments: u64,
    finished: Vec<TrailSegment>,
    new_vertices: Vec<Vertex>,
    new_indices: Vec<u32>,
}

impl TrailLayer {
    fn new(name: &'static str) -> Self {
        Self {
            layer: CachedLayer::new(name),
            vertex_count: 0,
            rows_done: 0,
            first_row: None,
            last_row: None,
            simplifier: TrailSimplifier::new(),
            segments: 0,
            finished: Vec::new(),
            new_vertices: Vec::new(),
            new_indices: Vec::new(),
        }
    }

    fn reset(&mut self) {
        self.layer.vertices.len = 0;
        self.layer.indices.len = 0;
        self.layer.index_count = 0;
        self.vertex_count = 0;
        self.rows_done = 0;
        self.first_row = None;
        self.last_row = None;
        self.simplifier = TrailSimplifier::new();
        self.segments = 0;
    }

    /// Whether `trail` continues what is on the GPU (same first row, same last uploaded row).
    fn continues(&self, trail: &[TraceRow]) -> bool {
        if self.rows_done == 0 {
            return true;
        }
        self.rows_done <= trail.len()
            && self.first_row == trail.first().map(|r| r.pose.position)
            && self.last_row == trail.get(self.rows_done - 1).map(|r| r.pose.position)
    }

    /// Appends the rows not yet seen; returns (bytes uploaded, segments added).
    fn update(
        &mut self,
        gpu: &mut Upload<'_>,
        trail: &[TraceRow],
        width_px: f32,
        color: fn(Option<Mode>) -> Rgba,
    ) -> (u64, u64) {
        if !self.continues(trail) {
            self.reset();
        }
        self.finished.clear();
        for row in &trail[self.rows_done..] {
            self.simplifier
                .push(row.pose.position, row.mode, &mut self.finished);
        }
        self.rows_done = trail.len();
        self.first_row = trail.first().map(|r| r.pose.position);
        self.last_row = trail.last().map(|r| r.pose.position);
        self.new_vertices.clear();
        self.new_indices.clear();
        for segment in &self.finished {
            let base = self.vertex_count + self.new_vertices.len() as u32;
            if let Some((v, i)) = trail_segment(
                segment.from,
                segment.to,
                width_px,
                color(segment.mode),
                base,
            ) {
                self.new_vertices.extend_from_slice(&v);
                self.new_indices.extend_from_slice(&i);
                self.segments += 1;
            }
        }
        let bytes = self
            .layer
            .append(gpu, &self.new_vertices, &self.new_indices);
        self.vertex_count += self.new_vertices.len() as u32;
        self.layer.index_count += self.new_indices.len() as u32;
        (bytes, self.finished.len() as u64)
    }

    /// Adds the open tail (last finished point to the newest point) to a per-frame mesh.
    fn add_tail(&self, mesh: &mut Mesh, width_px: f32, color: fn(Option<Mode>) -> Rgba) {
        if let Some(tail) = self.simplifier.tail() {
            mesh.push_trail_segment(tail.from, tail.to, width_px, color(tail.mode));
        }
    }
}

/// The renderer's own egui pass for text (grid labels, names, legend).
struct LabelLayer {
    context: egui::Context,
    renderer: egui_wgpu::Renderer,
    /// Textures egui asked to free; freed at the next frame, after the previous one was
    /// submitted (egui-wgpu destroys them immediately).
    pending_free: Vec<egui::TextureId>,
}

struct PreparedLabels {
    primitives: Vec<egui::ClippedPrimitive>,
    screen: egui_wgpu::ScreenDescriptor,
}

impl LabelLayer {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let context = egui::Context::default();
        // Stable snapshots: no animation, every glyph present (feasibility §7.1, §7.3).
        context.all_styles_mut(|style| style.animation_time = 0.0);
        let renderer = egui_wgpu::Renderer::new(
            device,
            format,
            egui_wgpu::RendererOptions {
                msaa_samples: sample_count,
                ..egui_wgpu::RendererOptions::PREDICTABLE
            },
        );
        Self {
            context,
            renderer,
            pending_free: Vec::new(),
        }
    }

    fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        view: &SceneView<'_>,
        camera: &Camera,
        size: (u32, u32),
    ) -> (PreparedLabels, u64) {
        for id in self.pending_free.drain(..) {
            self.renderer.free_texture(&id);
        }
        let screen_rect =
            egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size.0 as f32, size.1 as f32));
        let input = egui::RawInput {
            screen_rect: Some(screen_rect),
            time: Some(0.0),
            predicted_dt: 1.0 / 60.0,
            ..Default::default()
        };
        let mut output = self.context.run_pass(input, |ctx| {
            let painter = ctx.layer_painter(egui::LayerId::background());
            paint_labels(&painter, view, camera, 1.0);
        });
        let primitives = self
            .context
            .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
        let mut bytes = 0;
        for (id, deltas) in &output.textures_delta.set {
            for delta in deltas {
                self.renderer.update_texture(device, queue, *id, delta);
                bytes += (delta.image.width() * delta.image.height() * 4) as u64;
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: 1.0,
        };
        // We register no paint callbacks, so egui returns no command buffers of its own.
        let _ = self
            .renderer
            .update_buffers(device, queue, encoder, &primitives, &screen);
        for primitive in &primitives {
            if let egui::epaint::Primitive::Mesh(mesh) = &primitive.primitive {
                bytes += (mesh.vertices.len() * std::mem::size_of::<egui::epaint::Vertex>()
                    + mesh.indices.len() * 4) as u64;
            }
        }
        self.pending_free.extend(output.textures_delta.free.drain());
        output.textures_delta.clear();
        (PreparedLabels { primitives, screen }, bytes)
    }
}

/// Draws a [`SceneView`] with a small constant number of draw calls. Independent of where it
/// draws: give it the device, the target's format and sample count, then call [`Self::draw`]
/// once per frame with any matching target.
pub struct SceneRenderer {
    format: wgpu::TextureFormat,
    sample_count: u32,
    pipeline: ScenePipeline,
    world: CachedLayer,
    overlay: CachedLayer,
    trail: TrailLayer,
    ghost_trail: TrailLayer,
    dynamic: CachedLayer,
    /// Index ranges of the dynamic layer: cones (under the overlay) and the robot and targets.
    cones_range: std::ops::Range<u32>,
    top_range: std::ops::Range<u32>,
    scratch: Mesh,
    top_scratch: Mesh,
    labels: Option<LabelLayer>,
}

impl std::fmt::Debug for SceneRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneRenderer")
            .field("format", &self.format)
            .field("sample_count", &self.sample_count)
            .finish_non_exhaustive()
    }
}

impl SceneRenderer {
    /// A renderer for targets of `format` with `sample_count` samples (1 or 4, say).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        Self {
            format,
            sample_count,
            pipeline: ScenePipeline::new(device, format, sample_count),
            world: CachedLayer::new("fuzzynav world layer"),
            overlay: CachedLayer::new("fuzzynav overlay layer"),
            trail: TrailLayer::new("fuzzynav trail"),
            ghost_trail: TrailLayer::new("fuzzynav ghost trail"),
            dynamic: CachedLayer::new("fuzzynav dynamic layer"),
            cones_range: 0..0,
            top_range: 0..0,
            scratch: Mesh::new(),
            top_scratch: Mesh::new(),
            labels: None,
        }
    }

    /// The colour format this renderer was built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// The MSAA sample count this renderer was built for.
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Records one frame into `encoder`: uploads what changed, then one render pass that draws
    /// the world, the ghost trail, the trail, the sonar cones, the navigator overlay, the robot
    /// and targets, and (if enabled) the labels. Submit the encoder afterwards.
    pub fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget<'_>,
        view: &SceneView<'_>,
        camera: &Camera,
    ) -> FrameStats {
        let mut stats = FrameStats::default();
        let globals = Globals::new(camera, self.format);
        queue.write_buffer(
            &self.pipeline.globals_buffer,
            0,
            bytemuck::bytes_of(&globals),
        );
        stats.bytes_uploaded += std::mem::size_of::<Globals>() as u64;
        let mut gpu = Upload {
            device,
            queue,
            encoder,
            stats: &mut stats,
        };
        self.upload_static(&mut gpu, view);
        self.upload_trails(&mut gpu, view);
        self.upload_dynamic(&mut gpu, view);
        let labels = if view.options.builtin_labels {
            let layer = self
                .labels
                .get_or_insert_with(|| LabelLayer::new(device, self.format, self.sample_count));
            let (prepared, bytes) =
                layer.prepare(device, queue, encoder, view, camera, target.size);
            stats.label_bytes_uploaded = bytes;
            Some(prepared)
        } else {
            None
        };
        self.record_pass(encoder, target, camera, labels.as_ref(), &mut stats);
        stats
    }

    /// Rebuilds the world and overlay layers when their content changed (by content hash).
    fn upload_static(&mut self, gpu: &mut Upload<'_>, view: &SceneView<'_>) {
        let key = scene::world_key(view);
        if let Some(bytes) = self.world.refresh(gpu, &mut self.scratch, key, |mesh| {
            scene::build_world(mesh, view);
        }) {
            gpu.stats.bytes_uploaded += bytes;
            gpu.stats.world_rebuilt = true;
        }
        let key = scene::overlay_key(view);
        if let Some(bytes) = self.overlay.refresh(gpu, &mut self.scratch, key, |mesh| {
            scene::build_overlay(mesh, view);
        }) {
            gpu.stats.bytes_uploaded += bytes;
            gpu.stats.overlay_rebuilt = true;
        }
    }

    /// Appends the new finished segments of the robot's and the ghost's trails.
    fn upload_trails(&mut self, gpu: &mut Upload<'_>, view: &SceneView<'_>) {
        let width = view.options.trail_width_px;
        let (bytes, added) = self
            .trail
            .update(gpu, view.trail, width, palette::mode_color);
        gpu.stats.bytes_uploaded += bytes;
        gpu.stats.trail_segments = self.trail.segments;
        gpu.stats.trail_segments_added = added;
        let ghost_trail: &[TraceRow] = view.ghost.map(|g| g.trail).unwrap_or(&[]);
        let (bytes, _) = self.ghost_trail.update(
            gpu,
            ghost_trail,
            ghost_width(width),
            palette::ghost_mode_color,
        );
        gpu.stats.bytes_uploaded += bytes;
    }

    /// The dynamic layer, rebuilt every frame: trail tails and cones first, then robot and
    /// targets, in one buffer pair.
    fn upload_dynamic(&mut self, gpu: &mut Upload<'_>, view: &SceneView<'_>) {
        let width = view.options.trail_width_px;
        self.scratch.clear();
        self.ghost_trail.add_tail(
            &mut self.scratch,
            ghost_width(width),
            palette::ghost_mode_color,
        );
        self.trail
            .add_tail(&mut self.scratch, width, palette::mode_color);
        scene::build_cones(&mut self.scratch, view);
        self.top_scratch.clear();
        scene::build_top(&mut self.top_scratch, view);
        let cone_indices = self.scratch.buffers.indices.len() as u32;
        let cone_vertices = self.scratch.buffers.vertices.len() as u32;
        self.scratch
            .buffers
            .vertices
            .extend_from_slice(&self.top_scratch.buffers.vertices);
        let offset_indices = self
            .top_scratch
            .buffers
            .indices
            .iter()
            .map(|i| i + cone_vertices);
        self.scratch.buffers.indices.extend(offset_indices);
        gpu.stats.bytes_uploaded += self.dynamic.upload(gpu, &self.scratch);
        self.cones_range = 0..cone_indices;
        self.top_range = cone_indices..self.dynamic.index_count;
    }

    /// The render pass: the layers in drawing order inside the camera's viewport, then the
    /// labels over the whole target.
    fn record_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget<'_>,
        camera: &Camera,
        labels: Option<&PreparedLabels>,
        stats: &mut FrameStats,
    ) {
        let load = if target.clear {
            wgpu::LoadOp::Clear(palette::BACKGROUND.to_wgpu_linear())
        } else {
            wgpu::LoadOp::Load
        };
        let mut pass = super::pipeline::colour_pass(
            encoder,
            "fuzzynav scene",
            target.color,
            target.resolve,
            load,
        )
        .forget_lifetime();
        let (w, h) = (target.size.0.max(1) as f32, target.size.1.max(1) as f32);
        let origin = camera
            .viewport_origin
            .as_vec2()
            .clamp(glam::Vec2::ZERO, glam::Vec2::new(w - 1.0, h - 1.0));
        let extent = camera
            .viewport_size
            .as_vec2()
            .min(glam::Vec2::new(w, h) - origin)
            .max(glam::Vec2::ONE);
        pass.set_viewport(origin.x, origin.y, extent.x, extent.y, 0.0, 1.0);
        pass.set_scissor_rect(
            origin.x as u32,
            origin.y as u32,
            extent.x as u32,
            extent.y as u32,
        );
        pass.set_pipeline(&self.pipeline.pipeline);
        pass.set_bind_group(0, &self.pipeline.bind_group, &[]);
        stats.draw_calls += self.world.draw(&mut pass, 0..self.world.index_count);
        stats.draw_calls += self
            .ghost_trail
            .layer
            .draw(&mut pass, 0..self.ghost_trail.layer.index_count);
        stats.draw_calls += self
            .trail
            .layer
            .draw(&mut pass, 0..self.trail.layer.index_count);
        stats.draw_calls += self.dynamic.draw(&mut pass, self.cones_range.clone());
        stats.draw_calls += self.overlay.draw(&mut pass, 0..self.overlay.index_count);
        stats.draw_calls += self.dynamic.draw(&mut pass, self.top_range.clone());
        if let (Some(layer), Some(prepared)) = (&self.labels, labels) {
            pass.set_viewport(0.0, 0.0, w, h, 0.0, 1.0);
            layer
                .renderer
                .render(&mut pass, &prepared.primitives, &prepared.screen);
            stats.label_draw_calls = prepared.primitives.len() as u32;
        }
        drop(pass);
    }
}

/// What an upload needs of the GPU, borrowed for one frame, and the frame's statistics that
/// the uploads add to: one value to pass down instead of four.
struct Upload<'a> {
    device: &'a wgpu::Device,
    queue: &'a wgpu::Queue,
    encoder: &'a mut wgpu::CommandEncoder,
    stats: &'a mut FrameStats,
}

/// The ghost's trail is drawn a little thinner than the robot's.
fn ghost_width(width: f32) -> f32 {
    (width * 0.8).max(1.0)
}
