//! Every colour the scene uses, in one place, so the scene, the legend and the window panels
//! agree. Colours are sRGB bytes with straight (not premultiplied) alpha; the shader converts
//! them to linear light before blending.

use fuzzynav_sim::{MAX_MODES, Mode};

/// An sRGB colour with straight alpha, as stored in vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Rgba(pub [u8; 4]);

impl Rgba {
    /// An opaque colour from a 0xRRGGBB literal.
    pub const fn hex(rgb: u32) -> Self {
        Self([(rgb >> 16) as u8, (rgb >> 8) as u8, rgb as u8, 255])
    }

    /// The same colour with another alpha (0..=255).
    pub(crate) const fn with_alpha(self, alpha: u8) -> Self {
        Self([self.0[0], self.0[1], self.0[2], alpha])
    }

    /// Mixes towards `other` by `t` in sRGB bytes; used to fade the compare-mode ghost while
    /// keeping it opaque (overlapping translucent trail segments would darken unevenly).
    pub fn mix(self, other: Rgba, t: f32) -> Self {
        let t = t.clamp(0.0, 1.0);
        let channel =
            |a: u8, b: u8| (f32::from(a) + (f32::from(b) - f32::from(a)) * t).round() as u8;
        Self([
            channel(self.0[0], other.0[0]),
            channel(self.0[1], other.0[1]),
            channel(self.0[2], other.0[2]),
            channel(self.0[3], other.0[3]),
        ])
    }

    /// As an egui colour, for the legend and labels.
    pub fn to_egui(self) -> egui::Color32 {
        egui::Color32::from_rgba_unmultiplied(self.0[0], self.0[1], self.0[2], self.0[3])
    }

    /// As a wgpu clear colour (linear light, as wgpu expects for sRGB targets).
    pub(crate) fn to_wgpu_linear(self) -> wgpu::Color {
        let linear = |c: u8| {
            let c = f64::from(c) / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        wgpu::Color {
            r: linear(self.0[0]),
            g: linear(self.0[1]),
            b: linear(self.0[2]),
            a: f64::from(self.0[3]) / 255.0,
        }
    }
}

/// Outside the arena.
pub const BACKGROUND: Rgba = Rgba::hex(0xdfe3e8);
/// The arena floor.
pub(crate) const FLOOR: Rgba = Rgba::hex(0xfbfaf6);
/// Metre grid lines on the floor.
pub(crate) const GRID: Rgba = Rgba::hex(0xe4e4de);
/// Grid lines every 5 m.
pub(crate) const GRID_MAJOR: Rgba = Rgba::hex(0xcfcfc6);
/// The arena's boundary walls.
pub(crate) const ARENA_WALL: Rgba = Rgba::hex(0x3d434c);
/// Real obstacles: fill and outline.
pub(crate) const OBSTACLE_FILL: Rgba = Rgba::hex(0x9aa3b0);
/// Outline of real obstacles.
pub(crate) const OBSTACLE_OUTLINE: Rgba = Rgba::hex(0x414954);
/// Virtual obstacles once active (sensed by the virtual sonar).
pub(crate) const VIRTUAL_OBSTACLE: Rgba = Rgba::hex(0x8e3fd1);
/// Virtual obstacles still pending (built but not yet sensed).
pub(crate) const VIRTUAL_OBSTACLE_PENDING: Rgba = Rgba::hex(0x8e3fd1).with_alpha(150);
/// A cell the method remembers occupied but guesses from one view (memory layer).
pub(crate) const MEMORY_GUESSED: Rgba = Rgba::hex(0xe0a030).with_alpha(90);
/// A cell the method is sure of (memory layer).
pub(crate) const MEMORY_CERTAIN: Rgba = Rgba::hex(0xc0561c).with_alpha(120);
/// The route the method follows (memory layer).
pub(crate) const ROUTE: Rgba = Rgba::hex(0x8e3fd1).with_alpha(170);
/// Intermediate targets (G) and the current target ring.
pub(crate) const INTERMEDIATE_TARGET: Rgba = Rgba::hex(0x8e3fd1);
/// The final target T.
pub const TARGET: Rgba = Rgba::hex(0xd81b60);
/// A sonar cone that senses an obstacle (reading ≤ d_th).
pub(crate) const CONE_SENSING: Rgba = Rgba::hex(0xff5722);
/// A sonar cone that senses nothing within d_th.
pub(crate) const CONE_CLEAR: Rgba = Rgba::hex(0x29a3d6);
/// Alpha of the cone fans that sense an obstacle.
pub(crate) const CONE_FILL_ALPHA: u8 = 80;
/// Alpha of the clear cone fans: lighter, so long clear cones do not dominate the scene.
pub(crate) const CONE_CLEAR_FILL_ALPHA: u8 = 40;
/// Alpha of the cone outlines.
pub(crate) const CONE_OUTLINE_ALPHA: u8 = 170;
/// The robot body.
pub const ROBOT_FILL: Rgba = Rgba::hex(0xffffff);
/// Robot outline, heading mark and wheels.
pub(crate) const ROBOT_INK: Rgba = Rgba::hex(0x1d2127);
/// Trail points recorded without a behaviour (methods without behaviours).
pub(crate) const TRAIL_NO_MODE: Rgba = Rgba::hex(0x5b6570);
/// How far the compare-mode ghost is faded towards the floor colour.
pub(crate) const GHOST_FADE: f32 = 0.6;
/// Text on the floor (grid labels, names).
pub(crate) const LABEL_TEXT: Rgba = Rgba::hex(0x30353c);

/// The colour of a navigator's mode by its position in [`fuzzynav_sim::Navigator::modes`], so a
/// navigator chooses its colours by the order it declares its modes in, and the trail, the
/// robot's heading mark and the legend all read this one table. The proposed method declares
/// TR, WF, OA, ESP first to fourth: blue, green, orange, red.
pub const MODE_COLORS: [Rgba; MAX_MODES] = [
    Rgba::hex(0x1f6fd1),
    Rgba::hex(0x23a34a),
    Rgba::hex(0xf08c00),
    Rgba::hex(0xe0242b),
    Rgba::hex(0x8c564b),
    Rgba::hex(0x17becf),
    Rgba::hex(0xbcbd22),
    Rgba::hex(0xe377c2),
];

/// The trail colour of one recorded mode ([`MODE_COLORS`] by its index); no mode grey.
pub(crate) fn mode_color(mode: Option<Mode>) -> Rgba {
    mode.map_or(TRAIL_NO_MODE, |mode| MODE_COLORS[mode.index()])
}

/// The colour of a trail point of the compare-mode ghost (the baseline run drawn faded).
pub fn ghost_mode_color(mode: Option<Mode>) -> Rgba {
    mode_color(mode).mix(FLOOR, GHOST_FADE)
}
