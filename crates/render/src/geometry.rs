//! Tessellation of scene shapes into one vertex format, on the CPU, with lyon.
//!
//! Every vertex carries a world position plus an *extrusion*: an offset that the vertex shader
//! scales by `extrude_px / pixels_per_metre`. Fills have no extrusion (they scale with the world);
//! strokes are tessellated along the path with lyon's per-vertex normals and get a width in
//! pixels; markers (targets) are tessellated in pixel space around an anchor. Zooming therefore
//! never re-tessellates anything: it only changes one uniform.

use glam::DVec2;
use lyon_tessellation::math::{Point, point};
use lyon_tessellation::path::Path;
use lyon_tessellation::{
    BuffersBuilder, FillOptions, FillRule, FillTessellator, FillVertex, LineCap, LineJoin,
    StrokeOptions, StrokeTessellator, StrokeVertex, VertexBuffers,
};

use super::palette::Rgba;
use fuzzynav_sim::ObstacleShape;

/// The one vertex layout of the scene pipeline (`shaders/scene.wgsl`, `VertexInput`).
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub(crate) struct Vertex {
    /// Anchor in world coordinates (m).
    pub position: [f32; 2],
    /// Extrusion direction; multiplied by `extrude_px` pixels.
    pub offset: [f32; 2],
    /// How many pixels one unit of `offset` spans (0 for world-sized fills).
    pub(crate) extrude_px: f32,
    /// Distance along a dashed path (m); negative for solid geometry.
    pub(crate) dash: f32,
    /// sRGB colour with straight alpha.
    pub color: Rgba,
}

const _: () = assert!(std::mem::size_of::<Vertex>() == 28);

impl Vertex {
    /// The wgpu description of [`Vertex`], matching `VertexInput` in `scene.wgsl`.
    pub(crate) const ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
        0 => Float32x2,
        1 => Float32x2,
        2 => Float32,
        3 => Float32,
        4 => Unorm8x4,
    ];

    /// The vertex buffer layout for the pipeline.
    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as wgpu::BufferAddress,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &Self::ATTRIBUTES,
        }
    }
}

/// Curve flattening tolerance for world-sized circles (m): under a pixel up to 500 px/m.
const WORLD_TOLERANCE: f32 = 0.002;
/// Curve flattening tolerance for pixel-sized markers (px).
const MARKER_TOLERANCE: f32 = 0.1;
/// The nominal world width lyon strokes with; the real width is applied by the shader. Small
/// enough that lyon's inner-join handling never kicks in on short segments.
const NOMINAL_STROKE_WIDTH: f32 = 0.001;

/// A stroke's look: width in pixels and whether it is dashed (the dash pattern is in the
/// shader uniforms, in pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Line width in pixels, whatever the zoom.
    pub(crate) width_px: f32,
    pub color: Rgba,
    pub dashed: bool,
}

impl Stroke {
    /// A solid stroke.
    pub const fn solid(width_px: f32, color: Rgba) -> Self {
        Self {
            width_px,
            color,
            dashed: false,
        }
    }

    /// A dashed stroke.
    pub const fn dashed(width_px: f32, color: Rgba) -> Self {
        Self {
            width_px,
            color,
            dashed: true,
        }
    }
}

/// Triangles in the scene vertex format, built up shape by shape and uploaded as one batch
/// (one draw call however many shapes it holds).
pub struct Mesh {
    pub(crate) buffers: VertexBuffers<Vertex, u32>,
    fill: FillTessellator,
    stroke: StrokeTessellator,
}

impl Default for Mesh {
    fn default() -> Self {
        Self {
            buffers: VertexBuffers::new(),
            fill: FillTessellator::new(),
            stroke: StrokeTessellator::new(),
        }
    }
}

impl std::fmt::Debug for Mesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mesh")
            .field("vertices", &self.buffers.vertices.len())
            .field("indices", &self.buffers.indices.len())
            .finish()
    }
}

fn to_point(p: DVec2) -> Point {
    point(p.x as f32, p.y as f32)
}

fn polygon_path(points: &[DVec2], closed: bool) -> Option<Path> {
    let (first, rest) = points.split_first()?;
    let mut builder = Path::builder();
    builder.begin(to_point(*first));
    for p in rest {
        builder.line_to(to_point(*p));
    }
    builder.end(closed);
    Some(builder.build())
}

fn circle_path(center: Point, radius: f32) -> Path {
    let mut builder = Path::builder();
    builder.add_circle(center, radius, lyon_tessellation::path::Winding::Positive);
    builder.build()
}

impl Mesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Drops all triangles but keeps the allocations, for per-frame rebuilding.
    pub fn clear(&mut self) {
        self.buffers.vertices.clear();
        self.buffers.indices.clear();
    }

    /// Appends one trail segment (see [`trail_segment`]); a zero-length one adds nothing.
    pub(crate) fn push_trail_segment(
        &mut self,
        from: DVec2,
        to: DVec2,
        width_px: f32,
        color: Rgba,
    ) {
        let base = self.buffers.vertices.len() as u32;
        if let Some((v, i)) = trail_segment(from, to, width_px, color, base) {
            self.buffers.vertices.extend_from_slice(&v);
            self.buffers.indices.extend_from_slice(&i);
        }
    }

    /// Whether nothing has been added.
    pub fn is_empty(&self) -> bool {
        self.buffers.indices.is_empty()
    }

    fn fill_path(&mut self, path: &Path, tolerance: f32, make: impl Fn(Point) -> Vertex) {
        let options = FillOptions::tolerance(tolerance).with_fill_rule(FillRule::NonZero);
        let mut builder =
            BuffersBuilder::new(&mut self.buffers, |v: FillVertex| make(v.position()));
        // A degenerate polygon (fewer than 3 distinct points) just yields no triangles.
        let _ = self.fill.tessellate_path(path, &options, &mut builder);
    }

    fn stroke_path(
        &mut self,
        path: &Path,
        tolerance: f32,
        make: impl Fn(Point, lyon_tessellation::math::Vector, f32) -> Vertex,
    ) {
        let options = StrokeOptions::tolerance(tolerance)
            .with_line_width(NOMINAL_STROKE_WIDTH)
            .with_line_join(LineJoin::MiterClip)
            .with_miter_limit(3.0)
            .with_line_cap(LineCap::Butt);
        let mut builder = BuffersBuilder::new(&mut self.buffers, |v: StrokeVertex| {
            make(v.position_on_path(), v.normal(), v.advancement())
        });
        // Strokes of degenerate paths yield no triangles; nothing to report.
        let _ = self.stroke.tessellate_path(path, &options, &mut builder);
    }

    fn world_fill(color: Rgba) -> impl Fn(Point) -> Vertex {
        move |p| Vertex {
            position: [p.x, p.y],
            offset: [0.0, 0.0],
            extrude_px: 0.0,
            dash: -1.0,
            color,
        }
    }

    fn world_stroke(
        stroke: Stroke,
    ) -> impl Fn(Point, lyon_tessellation::math::Vector, f32) -> Vertex {
        move |p, normal, advancement| Vertex {
            position: [p.x, p.y],
            offset: [normal.x, normal.y],
            extrude_px: stroke.width_px * 0.5,
            dash: if stroke.dashed { advancement } else { -1.0 },
            color: stroke.color,
        }
    }

    /// Fills a simple polygon (convex or concave, either winding) given in world coordinates.
    pub(crate) fn fill_polygon(&mut self, points: &[DVec2], color: Rgba) {
        if let Some(path) = polygon_path(points, true) {
            self.fill_path(&path, WORLD_TOLERANCE, Self::world_fill(color));
        }
    }

    /// Strokes a polyline (closed or open) in world coordinates with a width in pixels.
    pub(crate) fn stroke_polyline(&mut self, points: &[DVec2], closed: bool, stroke: Stroke) {
        if let Some(path) = polygon_path(points, closed) {
            self.stroke_path(&path, WORLD_TOLERANCE, Self::world_stroke(stroke));
        }
    }

    /// Fills an axis-aligned square (world coordinates) as two triangles: the memory layer
    /// draws thousands of them, which the tessellator would take path by path.
    pub(crate) fn fill_square(&mut self, center: DVec2, side: f64, color: Rgba) {
        let base = self.buffers.vertices.len() as u32;
        let half = 0.5 * side;
        let fill = Self::world_fill(color);
        for (dx, dy) in [(-half, -half), (half, -half), (half, half), (-half, half)] {
            let corner = center + DVec2::new(dx, dy);
            self.buffers.vertices.push(fill(to_point(corner)));
        }
        self.buffers.indices.extend_from_slice(&[
            base,
            base + 1,
            base + 2,
            base,
            base + 2,
            base + 3,
        ]);
    }

    /// Fills a world-sized disc.
    pub(crate) fn fill_circle(&mut self, center: DVec2, radius: f64, color: Rgba) {
        let path = circle_path(to_point(center), radius as f32);
        self.fill_path(&path, WORLD_TOLERANCE, Self::world_fill(color));
    }

    /// Strokes a world-sized circle with a width in pixels.
    pub(crate) fn stroke_circle(&mut self, center: DVec2, radius: f64, stroke: Stroke) {
        let path = circle_path(to_point(center), radius as f32);
        self.stroke_path(&path, WORLD_TOLERANCE, Self::world_stroke(stroke));
    }

    /// Fills a shape given in pixels around a world anchor (y up), e.g. a target marker that
    /// keeps its on-screen size at any zoom.
    pub(crate) fn marker_fill(&mut self, anchor: DVec2, points_px: &[DVec2], color: Rgba) {
        if let Some(path) = polygon_path(points_px, true) {
            self.fill_marker_path(&path, anchor, color);
        }
    }

    /// Fills a disc of a radius in pixels around a world anchor.
    pub(crate) fn marker_disc(&mut self, anchor: DVec2, radius_px: f32, color: Rgba) {
        let path = circle_path(point(0.0, 0.0), radius_px);
        self.fill_marker_path(&path, anchor, color);
    }

    /// Fills a path given in pixels about a world anchor: each vertex sits at the anchor and is
    /// offset on screen, so the marker keeps its size at any zoom.
    fn fill_marker_path(&mut self, path: &Path, anchor: DVec2, color: Rgba) {
        let anchor = [anchor.x as f32, anchor.y as f32];
        self.fill_path(path, MARKER_TOLERANCE, move |p| Vertex {
            position: anchor,
            offset: [p.x, p.y],
            extrude_px: 1.0,
            dash: -1.0,
            color,
        });
    }

    /// Strokes a circle of a radius in pixels around a world anchor.
    pub(crate) fn marker_ring(
        &mut self,
        anchor: DVec2,
        radius_px: f32,
        width_px: f32,
        color: Rgba,
    ) {
        let path = circle_path(point(0.0, 0.0), radius_px);
        self.stroke_marker_path(&path, anchor, width_px, color);
    }

    /// Strokes a path given in pixels about a world anchor, `width_px` wide: the stroke is
    /// extruded on screen, so it keeps its width and size at any zoom.
    fn stroke_marker_path(&mut self, path: &Path, anchor: DVec2, width_px: f32, color: Rgba) {
        let anchor = [anchor.x as f32, anchor.y as f32];
        let half = width_px * 0.5;
        self.stroke_path(path, MARKER_TOLERANCE, move |p, normal, _| Vertex {
            position: anchor,
            offset: [p.x + normal.x * half, p.y + normal.y * half],
            extrude_px: 1.0,
            dash: -1.0,
            color,
        });
    }

    /// Fills a rectangle band between an outer and an inner axis-aligned box (the arena walls).
    pub(crate) fn fill_frame(&mut self, outer: (DVec2, DVec2), inner: (DVec2, DVec2), color: Rgba) {
        let mut builder = Path::builder();
        for ((min, max), reversed) in [(outer, false), (inner, true)] {
            let mut corners =
                [min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)].map(to_point);
            if reversed {
                corners.reverse();
            }
            builder.begin(corners[0]);
            for c in &corners[1..] {
                builder.line_to(*c);
            }
            builder.end(true);
        }
        let path = builder.build();
        self.fill_path(&path, WORLD_TOLERANCE, Self::world_fill(color));
    }
}

/// A representative centre of an obstacle (for its name label): the shape's centre, or the
/// mean of its vertices.
pub(crate) fn shape_center(shape: &ObstacleShape) -> DVec2 {
    match shape {
        ObstacleShape::Rectangle { center, .. } | ObstacleShape::Circle { center, .. } => *center,
        ObstacleShape::Polygon { vertices } => {
            if vertices.is_empty() {
                DVec2::ZERO
            } else {
                vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64
            }
        }
        ObstacleShape::Wall { from, to, .. } => (*from + *to) * 0.5,
    }
}

/// Fills and outlines one obstacle.
pub(crate) fn add_obstacle(mesh: &mut Mesh, shape: &ObstacleShape, fill: Rgba, outline: Stroke) {
    match shape {
        ObstacleShape::Circle { center, radius } => {
            mesh.fill_circle(*center, *radius, fill);
            mesh.stroke_circle(*center, *radius, outline);
        }
        other => {
            // The sim's own corners: the drawn outline is the collided and sensed shape.
            if let Some(points) = other.corners() {
                mesh.fill_polygon(&points, fill);
                mesh.stroke_polyline(&points, true, outline);
            }
        }
    }
}

/// The four vertices and six indices of one trail segment: a quad along `from → to`, extruded in
/// the shader by `width_px / 2` and extended by half the width at both ends so consecutive
/// segments overlap at turns without gaps. `None` for a zero-length segment.
pub(crate) fn trail_segment(
    from: DVec2,
    to: DVec2,
    width_px: f32,
    color: Rgba,
    base_index: u32,
) -> Option<([Vertex; 4], [u32; 6])> {
    let along = to - from;
    let length = along.length();
    if length.is_nan() || length <= 1e-9 {
        return None;
    }
    let d = (along / length).as_vec2();
    let n = d.perp();
    let half = width_px * 0.5;
    let make = |p: DVec2, offset: glam::Vec2| Vertex {
        position: [p.x as f32, p.y as f32],
        offset: [offset.x, offset.y],
        extrude_px: half,
        dash: -1.0,
        color,
    };
    let vertices = [
        make(from, -d + n),
        make(from, -d - n),
        make(to, d + n),
        make(to, d - n),
    ];
    let b = base_index;
    Some((vertices, [b, b + 1, b + 2, b + 2, b + 1, b + 3]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_corners_are_rotated_about_the_centre() {
        let shape = ObstacleShape::Rectangle {
            center: DVec2::new(1.0, 2.0),
            half_extents: DVec2::new(0.5, 0.25),
            angle: std::f64::consts::FRAC_PI_2,
        };
        let points = shape.corners().unwrap_or_default();
        assert_eq!(points.len(), 4);
        assert!((points[0] - DVec2::new(1.25, 1.5)).length() < 1e-12);
    }

    #[test]
    fn a_concave_polygon_tessellates_and_its_stroke_carries_normals() {
        let mut mesh = Mesh::new();
        let u = [
            DVec2::new(0.0, 0.0),
            DVec2::new(3.0, 0.0),
            DVec2::new(3.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        mesh.fill_polygon(&u, Rgba::hex(0));
        let fill_triangles = mesh.buffers.indices.len() / 3;
        assert_eq!(fill_triangles, 6);
        mesh.stroke_polyline(&u, true, Stroke::solid(2.0, Rgba::hex(0)));
        let stroke = &mesh.buffers.vertices[8..];
        assert!(stroke.iter().all(|v| v.extrude_px == 1.0));
        assert!(
            stroke
                .iter()
                .all(|v| (0.99..=3.0).contains(&v.offset[0].hypot(v.offset[1])))
        );
    }

    #[test]
    fn zero_length_trail_segments_are_skipped() {
        assert!(trail_segment(DVec2::ONE, DVec2::ONE, 2.0, Rgba::hex(0), 0).is_none());
        assert!(trail_segment(DVec2::ZERO, DVec2::X, 2.0, Rgba::hex(0), 4).is_some());
    }
}
