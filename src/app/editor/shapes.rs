//! Geometry of obstacles as the editor handles them: where their handles are, and what moving
//! the body or a handle does to the file's fields. Everything is in metres and radians except
//! the file's own `angle_deg`.

use crate::scenario::{Coord, ObstacleSpec};
use crate::sim::DVec2;
use crate::sim::geometry::box_corners;

/// How far (m) the rotation handle sits beyond the top edge of a shape.
pub(crate) const ROTATE_HANDLE_OFFSET: f64 = 0.35;
/// Smallest width/height/radius/length (m) a drag may make; a smaller drag creates a default.
pub(crate) const MIN_SIZE: f64 = 0.05;

/// A handle of one obstacle that changes its shape rather than moving it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Handle {
    /// A rectangle corner, 0..4 counter-clockwise from (−x, −y) in the rectangle's frame;
    /// dragging resizes with the opposite corner fixed.
    Corner(usize),
    /// Rotates a rectangle or polygon about its centre.
    Rotate,
    /// A circle's rim point; dragging sets the radius.
    Radius,
    /// A polygon vertex.
    Vertex(usize),
    /// A wall end, 0 = `from`, 1 = `to`.
    End(usize),
}

/// The centre the editor moves and rotates a shape about: the box or disc centre, the vertex
/// mean of a polygon, the midpoint of a wall.
pub fn centre(o: &ObstacleSpec) -> DVec2 {
    match o {
        ObstacleSpec::Rectangle { min, max, .. } => (min.to_dvec2() + max.to_dvec2()) * 0.5,
        ObstacleSpec::Circle { center, .. } => center.to_dvec2(),
        ObstacleSpec::Polygon { vertices, .. } => {
            if vertices.is_empty() {
                DVec2::ZERO
            } else {
                vertices.iter().map(|v| v.to_dvec2()).sum::<DVec2>() / vertices.len() as f64
            }
        }
        ObstacleSpec::Wall { from, to, .. } => (from.to_dvec2() + to.to_dvec2()) * 0.5,
    }
}

/// The four corners of a (rotated) rectangle in world coordinates, in [`Handle::Corner`] order
/// (the simulation's own corners of the same box).
pub(crate) fn rectangle_corners(min: Coord, max: Coord, angle_deg: f64) -> [DVec2; 4] {
    let (min, max) = (min.to_dvec2(), max.to_dvec2());
    box_corners((min + max) * 0.5, (max - min) * 0.5, angle_deg.to_radians())
}

/// Every handle of `o` with its position in the world.
pub fn handles(o: &ObstacleSpec) -> Vec<(Handle, DVec2)> {
    match o {
        ObstacleSpec::Rectangle {
            min,
            max,
            angle_deg,
            ..
        } => {
            let corners = rectangle_corners(*min, *max, *angle_deg);
            let mut list: Vec<(Handle, DVec2)> = corners
                .iter()
                .enumerate()
                .map(|(k, &p)| (Handle::Corner(k), p))
                .collect();
            let half_height = (max.1 - min.1).abs() * 0.5;
            let up = DVec2::from_angle(angle_deg.to_radians()).rotate(DVec2::Y);
            list.push((
                Handle::Rotate,
                centre(o) + up * (half_height + ROTATE_HANDLE_OFFSET),
            ));
            list
        }
        ObstacleSpec::Circle { center, radius, .. } => {
            vec![(Handle::Radius, center.to_dvec2() + DVec2::X * *radius)]
        }
        ObstacleSpec::Polygon { vertices, .. } => {
            let mut list: Vec<(Handle, DVec2)> = vertices
                .iter()
                .enumerate()
                .map(|(k, v)| (Handle::Vertex(k), v.to_dvec2()))
                .collect();
            let top = vertices
                .iter()
                .map(|v| v.1)
                .fold(f64::NEG_INFINITY, f64::max);
            if top.is_finite() {
                let c = centre(o);
                list.push((Handle::Rotate, DVec2::new(c.x, top + ROTATE_HANDLE_OFFSET)));
            }
            list
        }
        ObstacleSpec::Wall { from, to, .. } => vec![
            (Handle::End(0), from.to_dvec2()),
            (Handle::End(1), to.to_dvec2()),
        ],
    }
}

/// Rotates the shape by `angle` (rad, CCW) about its [`centre`]. Rectangles keep their box
/// and change `angle_deg`; polygons and walls move their points; circles do not change.
pub(crate) fn rotate(o: &mut ObstacleSpec, angle: f64) {
    let c = centre(o);
    let rotation = DVec2::from_angle(angle);
    let turn = |p: &mut Coord| *p = Coord::from(c + rotation.rotate(p.to_dvec2() - c));
    match o {
        ObstacleSpec::Rectangle { angle_deg, .. } => {
            *angle_deg = normalise_degrees(*angle_deg + angle.to_degrees());
        }
        ObstacleSpec::Circle { .. } => {}
        ObstacleSpec::Polygon { vertices, .. } => vertices.iter_mut().for_each(turn),
        ObstacleSpec::Wall { from, to, .. } => {
            turn(from);
            turn(to);
        }
    }
}

/// Wraps degrees to (−180, 180] and rounds off float noise below 1e-9°, so rotated files
/// stay readable.
pub(crate) fn normalise_degrees(degrees: f64) -> f64 {
    let mut wrapped = degrees.rem_euclid(360.0);
    if wrapped > 180.0 {
        wrapped -= 360.0;
    }
    let rounded = (wrapped * 1e9).round() / 1e9;
    if rounded == -0.0 { 0.0 } else { rounded }
}

/// The shape after dragging `handle` of `original` (the shape when the drag began) from
/// `grab` to `point`. `snap_angle` rounds rotations (rad) when set.
pub(crate) fn drag_handle(
    original: &ObstacleSpec,
    handle: Handle,
    grab: DVec2,
    point: DVec2,
    snap_angle: Option<f64>,
) -> ObstacleSpec {
    let mut edited = original.clone();
    match (&mut edited, handle) {
        (
            ObstacleSpec::Rectangle {
                min,
                max,
                angle_deg,
                ..
            },
            Handle::Corner(k),
        ) => {
            let corners = rectangle_corners(*min, *max, *angle_deg);
            let fixed = corners[(k + 2) % 4];
            let rotation = DVec2::from_angle(angle_deg.to_radians());
            let unrotation = DVec2::new(rotation.x, -rotation.y);
            let diagonal_in_box = unrotation.rotate(point - fixed);
            let half = (diagonal_in_box.abs() * 0.5).max(DVec2::splat(MIN_SIZE * 0.5));
            let centre_in_box = diagonal_in_box.signum() * half;
            let centre = fixed + rotation.rotate(centre_in_box);
            *min = Coord::from(centre - half);
            *max = Coord::from(centre + half);
        }
        (ObstacleSpec::Rectangle { .. } | ObstacleSpec::Polygon { .. }, Handle::Rotate) => {
            let c = centre(original);
            let turn = (point - c).to_angle() - (grab - c).to_angle();
            let turn = match (snap_angle, &edited) {
                (
                    Some(step),
                    ObstacleSpec::Rectangle {
                        angle_deg: before, ..
                    },
                ) => {
                    let target = before.to_radians() + turn;
                    (target / step).round() * step - before.to_radians()
                }
                (Some(step), _) => (turn / step).round() * step,
                (None, _) => turn,
            };
            rotate(&mut edited, turn);
        }
        (ObstacleSpec::Circle { center, radius, .. }, Handle::Radius) => {
            *radius = (point - center.to_dvec2()).length().max(MIN_SIZE);
        }
        (ObstacleSpec::Polygon { vertices, .. }, Handle::Vertex(k)) => {
            if let Some(vertex) = vertices.get_mut(k) {
                *vertex = Coord::from(point);
            }
        }
        (ObstacleSpec::Wall { from, .. }, Handle::End(0)) => *from = Coord::from(point),
        (ObstacleSpec::Wall { to, .. }, Handle::End(_)) => *to = Coord::from(point),
        // A handle that does not belong to this kind of shape changes nothing.
        _ => {}
    }
    edited
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rectangle(angle_deg: f64) -> ObstacleSpec {
        ObstacleSpec::Rectangle {
            name: String::new(),
            min: Coord(1.0, 1.0),
            max: Coord(3.0, 2.0),
            angle_deg,
        }
    }

    #[test]
    fn corner_drag_keeps_the_opposite_corner_of_a_rotated_rectangle() {
        let original = rectangle(30.0);
        let corners = match &original {
            ObstacleSpec::Rectangle {
                min,
                max,
                angle_deg,
                ..
            } => rectangle_corners(*min, *max, *angle_deg),
            _ => unreachable!(),
        };
        let moved = corners[2] + DVec2::new(0.4, 0.3);
        let edited = drag_handle(&original, Handle::Corner(2), corners[2], moved, None);
        let ObstacleSpec::Rectangle {
            min,
            max,
            angle_deg,
            ..
        } = edited
        else {
            panic!("kind changed");
        };
        let after = rectangle_corners(min, max, angle_deg);
        assert!(after[0].distance(corners[0]) < 1e-9, "fixed corner moved");
        assert!(
            after[2].distance(moved) < 1e-9,
            "dragged corner is not under the pointer"
        );
        assert_eq!(angle_deg, 30.0);
    }

    #[test]
    fn rotate_handle_turns_a_rectangle_by_the_pointer_angle() {
        let original = rectangle(0.0);
        let c = centre(&original);
        let grab = c + DVec2::Y;
        let point = c - DVec2::X;
        let edited = drag_handle(&original, Handle::Rotate, grab, point, None);
        let ObstacleSpec::Rectangle { angle_deg, .. } = edited else {
            panic!("kind changed");
        };
        assert!((angle_deg - 90.0).abs() < 1e-9);
    }

    #[test]
    fn snapped_rotation_lands_on_multiples_of_the_step() {
        let original = rectangle(0.0);
        let c = centre(&original);
        let grab = c + DVec2::Y;
        let point = c + DVec2::from_angle(100f64.to_radians());
        let step = 15f64.to_radians();
        let edited = drag_handle(&original, Handle::Rotate, grab, point, Some(step));
        let ObstacleSpec::Rectangle { angle_deg, .. } = edited else {
            panic!("kind changed");
        };
        assert!((angle_deg - 15.0).abs() < 1e-9, "got {angle_deg}");
    }

    #[test]
    fn degrees_are_wrapped_and_cleaned() {
        assert_eq!(normalise_degrees(360.0), 0.0);
        assert_eq!(normalise_degrees(190.0), -170.0);
        assert_eq!(normalise_degrees(180.0), 180.0);
        assert_eq!(normalise_degrees(45.000_000_000_01), 45.0);
    }
}
