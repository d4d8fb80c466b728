//! The arena and its obstacles, kept as parry2d shapes so that collision, sonar and drawing all
//! use one geometry.

use glam::DVec2;

/// The rectangular arena; its walls lie inside [min, max] with the given thickness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arena {
    pub min: DVec2,
    pub max: DVec2,
    pub wall_thickness: f64,
}

/// The shape of one real obstacle, in world coordinates (m, rad).
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A rectangle rotated by `angle` about its centre.
    Rectangle { center: DVec2, half_extents: DVec2, angle: f64 },
    Circle { center: DVec2, radius: f64 },
    /// A simple polygon, convex or concave, either winding.
    Polygon { vertices: Vec<DVec2> },
    /// A straight wall of the given thickness between two points (a capsule-free box).
    Wall { from: DVec2, to: DVec2, thickness: f64 },
}

/// One obstacle of the scenario; the optional name (e.g. "OBS1") is shown in the UI.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub name: Option<String>,
    pub shape: ObstacleShape,
}
