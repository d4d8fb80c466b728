//! The serde types that mirror the RON text one to one, and their conversion into the SI sim
//! types. Angles are degrees here (the field names say so); everything else is SI already.

use std::path::{Path, PathBuf};

use glam::DVec2;
use serde::{Deserialize, Serialize};

use fuzzynav_nav::{ControllerFiles, ControllerKind};

use fuzzynav_sim::{Arena, Obstacle, ObstacleShape, Pose, RobotParams, SONAR_COUNT, SonarParams};

/// A 2-D point or vector written `(x, y)` in metres; a named type so the file stays terse and
/// conversion to [`DVec2`] is one call.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Coord(pub f64, pub f64);

impl Coord {
    /// The same point as a glam vector, the type the simulation computes with.
    pub fn to_dvec2(self) -> DVec2 {
        DVec2::new(self.0, self.1)
    }
}

impl From<DVec2> for Coord {
    /// Lets the editor write back positions it computed with glam.
    fn from(v: DVec2) -> Self {
        Coord(v.x, v.y)
    }
}

/// The arena rectangle `[min, max]`; its walls lie inside it, so the free interior is
/// `[min + wall_thickness, max - wall_thickness]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArenaSpec {
    /// Lower-left corner (m).
    pub min: Coord,
    /// Upper-right corner (m).
    pub max: Coord,
    /// Thickness of the four boundary walls (m); defaults to 0.1.
    #[serde(default = "default_wall_thickness")]
    pub wall_thickness: f64,
}

fn default_wall_thickness() -> f64 {
    0.1
}

impl ArenaSpec {
    /// The sim's arena; no unit conversion is needed.
    pub(crate) fn to_arena(self) -> Arena {
        Arena {
            min: self.min.to_dvec2(),
            max: self.max.to_dvec2(),
            wall_thickness: self.wall_thickness,
        }
    }
}

/// The robot's start pose: axle centre in metres, heading in degrees CCW from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    /// x of the axle centre P (m).
    pub x: f64,
    /// y of the axle centre P (m).
    pub y: f64,
    /// θ₀ in degrees, CCW from +x; defaults to 0.
    #[serde(default)]
    pub heading_deg: f64,
}

impl StartSpec {
    /// The start position as a vector.
    pub fn position(&self) -> DVec2 {
        DVec2::new(self.x, self.y)
    }

    /// The sim's pose: heading converted to radians and wrapped to (−π, π].
    pub(crate) fn to_pose(self) -> Pose {
        Pose {
            position: self.position(),
            heading: wrap_angle(self.heading_deg.to_radians()),
        }
    }
}

/// Wraps an angle to (−π, π], the range the sim keeps headings in.
fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU); // [0, 2π)
    if r > PI { r - TAU } else { r }
}

/// A named point `(x: .., y: ..)` in metres, used for the target.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
}

impl PointSpec {
    /// The point as a vector.
    pub fn to_dvec2(self) -> DVec2 {
        DVec2::new(self.x, self.y)
    }
}

/// One real obstacle as written in the file. Every kind takes an optional `name` (shown in the
/// UI, e.g. "OBS1"); an empty name means unnamed and is not written back.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ObstacleSpec {
    /// An axis-aligned box `[min, max]`, then rotated by `angle_deg` about its centre.
    Rectangle {
        /// Label shown in the UI; empty = none.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        name: String,
        /// Lower-left corner before rotation (m).
        min: Coord,
        /// Upper-right corner before rotation (m).
        max: Coord,
        /// Rotation about the centre, degrees CCW; defaults to 0.
        #[serde(default)]
        angle_deg: f64,
    },
    /// A disc.
    Circle {
        /// Label shown in the UI; empty = none.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        name: String,
        /// Centre (m).
        center: Coord,
        /// Radius (m).
        radius: f64,
    },
    /// A simple polygon, convex or concave, either winding; not closed explicitly.
    Polygon {
        /// Label shown in the UI; empty = none.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        name: String,
        /// The corners in order (m); at least three.
        vertices: Vec<Coord>,
    },
    /// A straight wall of the given thickness centred on the segment `from`–`to`.
    Wall {
        /// Label shown in the UI; empty = none.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        name: String,
        /// One end of the centre line (m).
        from: Coord,
        /// The other end of the centre line (m).
        to: Coord,
        /// Full thickness across the centre line (m).
        thickness: f64,
    },
}

impl ObstacleSpec {
    /// The obstacle's label; empty when it has none.
    pub fn name(&self) -> &str {
        match self {
            ObstacleSpec::Rectangle { name, .. }
            | ObstacleSpec::Circle { name, .. }
            | ObstacleSpec::Polygon { name, .. }
            | ObstacleSpec::Wall { name, .. } => name,
        }
    }

    /// The variant's name as written in the file, for messages and the editor's lists.
    pub fn kind(&self) -> &'static str {
        match self {
            ObstacleSpec::Rectangle { .. } => "Rectangle",
            ObstacleSpec::Circle { .. } => "Circle",
            ObstacleSpec::Polygon { .. } => "Polygon",
            ObstacleSpec::Wall { .. } => "Wall",
        }
    }

    /// Moves the obstacle rigidly by `by` (m): what the editor's drag and the batch's obstacle
    /// jitter both do. A zero move leaves the numbers exactly as they are (even a −0).
    pub fn translate(&mut self, by: DVec2) {
        if by == DVec2::ZERO {
            return;
        }
        let shift = |c: &mut Coord| *c = Coord::from(c.to_dvec2() + by);
        match self {
            ObstacleSpec::Rectangle { min, max, .. } => {
                shift(min);
                shift(max);
            }
            ObstacleSpec::Circle { center, .. } => shift(center),
            ObstacleSpec::Polygon { vertices, .. } => vertices.iter_mut().for_each(shift),
            ObstacleSpec::Wall { from, to, .. } => {
                shift(from);
                shift(to);
            }
        }
    }

    /// The sim's shape, in SI units (degrees converted to radians).
    pub fn to_shape(&self) -> ObstacleShape {
        match self {
            ObstacleSpec::Rectangle {
                min,
                max,
                angle_deg,
                ..
            } => {
                let (min, max) = (min.to_dvec2(), max.to_dvec2());
                ObstacleShape::Rectangle {
                    center: (min + max) * 0.5,
                    half_extents: (max - min) * 0.5,
                    angle: angle_deg.to_radians(),
                }
            }
            ObstacleSpec::Circle { center, radius, .. } => ObstacleShape::Circle {
                center: center.to_dvec2(),
                radius: *radius,
            },
            ObstacleSpec::Polygon { vertices, .. } => ObstacleShape::Polygon {
                vertices: vertices.iter().map(|v| v.to_dvec2()).collect(),
            },
            ObstacleSpec::Wall {
                from,
                to,
                thickness,
                ..
            } => ObstacleShape::Wall {
                from: from.to_dvec2(),
                to: to.to_dvec2(),
                thickness: *thickness,
            },
        }
    }

    /// The file form of a simulation shape: the inverse of [`ObstacleSpec::to_shape`]
    /// (radians become `angle_deg`; a rectangle's centre and half extents become its unturned
    /// `min` and `max`). What writes SI geometry, such as a generator's, into a scenario file.
    pub fn from_shape(shape: &ObstacleShape, name: impl Into<String>) -> ObstacleSpec {
        let name = name.into();
        match shape {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => ObstacleSpec::Rectangle {
                name,
                min: Coord::from(*center - *half_extents),
                max: Coord::from(*center + *half_extents),
                angle_deg: angle.to_degrees(),
            },
            ObstacleShape::Circle { center, radius } => ObstacleSpec::Circle {
                name,
                center: Coord::from(*center),
                radius: *radius,
            },
            ObstacleShape::Polygon { vertices } => ObstacleSpec::Polygon {
                name,
                vertices: vertices.iter().map(|v| Coord::from(*v)).collect(),
            },
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => ObstacleSpec::Wall {
                name,
                from: Coord::from(*from),
                to: Coord::from(*to),
                thickness: *thickness,
            },
        }
    }

    /// The sim's obstacle: shape plus the name (`None` when empty).
    pub(crate) fn to_obstacle(&self) -> Obstacle {
        let name = self.name();
        Obstacle {
            name: if name.is_empty() {
                None
            } else {
                Some(name.to_owned())
            },
            shape: self.to_shape(),
        }
    }
}

/// The robot's physical constants; every field may be omitted (defaults = the paper-spec
/// proposal, the same as [`RobotParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotSpec {
    /// R, wheel radius (m); default 0.05.
    pub wheel_radius: f64,
    /// L, half the distance between the wheels (m); default 0.15.
    pub half_track: f64,
    /// r_b, collision/drawing disc radius (m); default 0.2.
    pub body_radius: f64,
    /// Wheel speed limit (rad/s); default 10.
    pub max_wheel_speed_rad_s: f64,
}

impl Default for RobotSpec {
    /// Mirrors [`RobotParams::default`] so a file without `robot` gets the sim's robot.
    fn default() -> Self {
        let p = RobotParams::default();
        RobotSpec {
            wheel_radius: p.wheel_radius,
            half_track: p.half_track,
            body_radius: p.body_radius,
            max_wheel_speed_rad_s: p.max_wheel_speed,
        }
    }
}

impl RobotSpec {
    /// The sim's parameters; already SI.
    pub(crate) fn to_params(self) -> RobotParams {
        RobotParams {
            wheel_radius: self.wheel_radius,
            half_track: self.half_track,
            body_radius: self.body_radius,
            max_wheel_speed: self.max_wheel_speed_rad_s,
        }
    }
}

/// The controller files a scenario runs with, each relative to the scenario file; an empty
/// (or absent) entry keeps the built-in controller. A scene tuned with its own controller
/// carries it, so whoever opens the scene runs what it was tuned with.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllersSpec {
    /// The behaviour controller (FLL or `.fis`).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub behaviour: String,
    /// The motion controller (FLL or `.fis`).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub motion: String,
    /// The baseline's virtual-target controller (FLL or `.fis`).
    #[serde(skip_serializing_if = "String::is_empty")]
    pub virtual_targets: String,
}

impl ControllersSpec {
    /// Whether every controller is the built-in one (the field is then not written).
    pub fn is_empty(&self) -> bool {
        self.behaviour.is_empty() && self.motion.is_empty() && self.virtual_targets.is_empty()
    }

    /// The files as paths, relative ones taken from the folder of `scenario_file` (from the
    /// working folder for a scenario without a file).
    pub fn files(&self, scenario_file: Option<&Path>) -> ControllerFiles {
        let dir = scenario_file.and_then(Path::parent);
        let resolve = |name: &str| {
            (!name.is_empty()).then(|| match dir {
                Some(dir) if Path::new(name).is_relative() => dir.join(name),
                _ => PathBuf::from(name),
            })
        };
        ControllerFiles {
            behaviour: resolve(&self.behaviour),
            motion: resolve(&self.motion),
            virtual_targets: resolve(&self.virtual_targets),
        }
    }

    /// The entry of one controller (empty for the built-in one).
    pub fn get_mut(&mut self, kind: ControllerKind) -> &mut String {
        match kind {
            ControllerKind::Behaviour => &mut self.behaviour,
            ControllerKind::Motion => &mut self.motion,
            ControllerKind::VirtualTargets => &mut self.virtual_targets,
        }
    }
}

/// The sonar ring in file units (degrees, metres); every field may be omitted (defaults = the
/// paper-spec ring, the same as [`SonarParams::default`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SonarSpec {
    /// Mounting angles of sensors 1..7, left to right, degrees relative to the heading (CCW
    /// positive); exactly seven. A list rather than a fixed array so a wrong count is a
    /// readable validation error; default `[90, 60, 30, 0, -30, -60, -90]`.
    pub mounting_angles_deg: Vec<f64>,
    /// Half of each cone's aperture (degrees); default 15.
    pub(crate) half_aperture_deg: f64,
    /// d_max (m): a reading with nothing in range; default 3.
    pub max_range: f64,
    /// d_th (m): a sensor "senses an obstacle" at or below this; default 1.1 (see
    /// docs/method.md for why not the spec's 1.2).
    pub detection_threshold: f64,
    /// Std-dev of additive Gaussian range noise (m); 0 = none (default).
    pub noise_std: f64,
}

impl Default for SonarSpec {
    /// The paper-spec ring (see [`SonarParams::default`]), expressed in degrees.
    fn default() -> Self {
        SonarSpec {
            mounting_angles_deg: vec![90.0, 60.0, 30.0, 0.0, -30.0, -60.0, -90.0],
            half_aperture_deg: 15.0,
            max_range: 3.0,
            detection_threshold: 1.1,
            noise_std: 0.0,
        }
    }
}

impl SonarSpec {
    /// The sim's parameters in radians. Only meaningful after validation (seven angles); extra
    /// angles are ignored and missing ones read as 0 so that this never panics.
    pub(crate) fn to_params(&self) -> SonarParams {
        let mut mounting_angles = [0.0; SONAR_COUNT];
        for (dst, src) in mounting_angles.iter_mut().zip(&self.mounting_angles_deg) {
            *dst = src.to_radians();
        }
        SonarParams {
            mounting_angles,
            half_aperture: self.half_aperture_deg.to_radians(),
            max_range: self.max_range,
            detection_threshold: self.detection_threshold,
            noise_std: self.noise_std,
        }
    }
}

/// Serde helpers for `loop_timeout_s`: written as a plain number (or omitted) so users never
/// have to type `Some(..)`; `Some(x)` and `None` are still accepted on input.
pub(crate) mod plain_option {
    use serde::de::{self, Deserializer, Visitor};
    use serde::ser::Serializer;
    use std::fmt;

    /// Writes `Some(x)` as `x`; `None` is skipped by the field's `skip_serializing_if`.
    pub fn serialize<S: Serializer>(value: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match value {
            Some(x) => s.serialize_f64(*x),
            None => s.serialize_none(),
        }
    }

    struct PlainOptionVisitor;

    impl<'de> Visitor<'de> for PlainOptionVisitor {
        type Value = Option<f64>;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str("a number of seconds (or None)")
        }

        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Ok(Some(v))
        }

        fn visit_f32<E: de::Error>(self, v: f32) -> Result<Self::Value, E> {
            Ok(Some(f64::from(v)))
        }

        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_i128<E: de::Error>(self, v: i128) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_u128<E: de::Error>(self, v: u128) -> Result<Self::Value, E> {
            Ok(Some(v as f64))
        }

        fn visit_none<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }

        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
            <f64 as serde::Deserialize>::deserialize(d).map(Some)
        }
    }

    /// Reads `x`, `Some(x)` or `None`.
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        d.deserialize_any(PlainOptionVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind goes to the simulation's shape and back to the same file numbers (up to
    /// the rounding of the degree conversion), and a shape comes back from its file form.
    #[test]
    fn obstacles_convert_to_shapes_and_back() {
        let specs = [
            ObstacleSpec::Rectangle {
                name: "box".into(),
                min: Coord(1.0, 2.0),
                max: Coord(3.5, 2.5),
                angle_deg: 30.0,
            },
            ObstacleSpec::Circle {
                name: String::new(),
                center: Coord(-1.0, 4.0),
                radius: 0.3,
            },
            ObstacleSpec::Polygon {
                name: String::new(),
                vertices: vec![Coord(0.0, 0.0), Coord(1.0, 0.0), Coord(0.5, 1.0)],
            },
            ObstacleSpec::Wall {
                name: "w".into(),
                from: Coord(0.0, 0.0),
                to: Coord(0.0, 5.0),
                thickness: 0.1,
            },
        ];
        for spec in specs {
            let shape = spec.to_shape();
            let back = ObstacleSpec::from_shape(&shape, spec.name());
            assert_eq!(back.kind(), spec.kind());
            assert_eq!(back.name(), spec.name());
            let again = back.to_shape();
            let (a, b) = (
                shape.corners().unwrap_or_default(),
                again.corners().unwrap_or_default(),
            );
            assert_eq!(a.len(), b.len());
            for (p, q) in a.iter().zip(&b) {
                assert!(p.distance(*q) < 1e-12, "{spec:?}: {p} vs {q}");
            }
            if let (
                ObstacleSpec::Rectangle { angle_deg: x, .. },
                ObstacleSpec::Rectangle { angle_deg: y, .. },
            ) = (&spec, &back)
            {
                assert!((x - y).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn defaults_match_the_sim_defaults() {
        assert_eq!(RobotSpec::default().to_params(), RobotParams::default());
        let ours = SonarSpec::default().to_params();
        let sim = SonarParams::default();
        for (a, b) in ours.mounting_angles.iter().zip(sim.mounting_angles) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!((ours.half_aperture - sim.half_aperture).abs() < 1e-12);
        assert_eq!(ours.max_range, sim.max_range);
        assert_eq!(ours.detection_threshold, sim.detection_threshold);
        assert_eq!(ours.noise_std, sim.noise_std);
    }

    #[test]
    fn rectangle_converts_to_centre_and_half_extents() {
        let r = ObstacleSpec::Rectangle {
            name: "OBS1".into(),
            min: Coord(1.0, 2.0),
            max: Coord(3.0, 6.0),
            angle_deg: 90.0,
        };
        let o = r.to_obstacle();
        assert_eq!(o.name.as_deref(), Some("OBS1"));
        match o.shape {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => {
                assert_eq!(center, DVec2::new(2.0, 4.0));
                assert_eq!(half_extents, DVec2::new(1.0, 2.0));
                assert!((angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
            }
            other => panic!("wrong shape {other:?}"),
        }
    }

    #[test]
    fn heading_is_wrapped_to_minus_pi_pi() {
        let s = StartSpec {
            x: 0.0,
            y: 0.0,
            heading_deg: 270.0,
        };
        assert!((s.to_pose().heading + std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let s = StartSpec {
            x: 0.0,
            y: 0.0,
            heading_deg: 180.0,
        };
        assert!((s.to_pose().heading - std::f64::consts::PI).abs() < 1e-12);
        let s = StartSpec {
            x: 0.0,
            y: 0.0,
            heading_deg: -180.0,
        };
        assert!((s.to_pose().heading - std::f64::consts::PI).abs() < 1e-12);
    }
}
