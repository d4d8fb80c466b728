// The scene pipeline: world-space triangles whose vertices may be extruded by a number of
// pixels (strokes, markers), so line widths stay fixed on screen at any zoom.
// `Globals` mirrors `render::pipeline::Globals` (32 bytes, asserted on the Rust side).

struct Globals {
    // World point at the viewport centre (m).
    center_in_world: vec2<f32>,
    // Metres to clip space: 2 * pixels_per_metre / viewport size, per axis.
    clip_from_world_scale: vec2<f32>,
    pixels_per_metre: f32,
    // 1 when the target format is sRGB (the GPU encodes, so vertex colours are decoded here).
    decode_srgb: u32,
    // Dash pattern of dashed strokes, in pixels: `dash_on_px` drawn out of every `dash_period_px`.
    dash_period_px: f32,
    dash_on_px: f32,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexInput {
    @location(0) position: vec2<f32>,
    @location(1) offset: vec2<f32>,
    @location(2) extrude_px: f32,
    @location(3) dash: f32,
    @location(4) color: vec4<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) dash_px: f32,
};

fn linear_from_srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

@vertex
fn vs_main(in: VertexInput) -> VertexOutput {
    var out: VertexOutput;
    let metres_per_pixel = 1.0 / globals.pixels_per_metre;
    let position_in_world = in.position + in.offset * (in.extrude_px * metres_per_pixel);
    let clip = (position_in_world - globals.center_in_world) * globals.clip_from_world_scale;
    out.clip_position = vec4<f32>(clip, 0.0, 1.0);
    var rgb = in.color.rgb;
    if (globals.decode_srgb != 0u) {
        rgb = linear_from_srgb(rgb);
    }
    out.color = vec4<f32>(rgb, in.color.a);
    out.dash_px = select(-1.0, in.dash * globals.pixels_per_metre, in.dash >= 0.0);
    return out;
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4<f32> {
    if (in.dash_px >= 0.0 && (in.dash_px % globals.dash_period_px) > globals.dash_on_px) {
        discard;
    }
    return in.color;
}
