//! Plane geometry on points in metres: the few exact predicates and distances that the world,
//! the scenario validator, the editor's picking and the trail simplifier all need, written
//! once here so they cannot disagree.

use glam::DVec2;

/// Twice the signed area of a closed polygon (positive when counter-clockwise).
pub fn doubled_signed_area(vertices: &[DVec2]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| vertices[i].perp_dot(vertices[(i + 1) % n]))
        .sum()
}

/// Whether two closed segments share a point (touching counts).
pub fn segments_intersect(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> bool {
    let d1 = (a1 - a0).perp_dot(b0 - a0);
    let d2 = (a1 - a0).perp_dot(b1 - a0);
    let d3 = (b1 - b0).perp_dot(a0 - b0);
    let d4 = (b1 - b0).perp_dot(a1 - b0);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |p: DVec2, q0: DVec2, q1: DVec2, d: f64| {
        d == 0.0
            && p.x >= q0.x.min(q1.x)
            && p.x <= q0.x.max(q1.x)
            && p.y >= q0.y.min(q1.y)
            && p.y <= q0.y.max(q1.y)
    };
    on(b0, a0, a1, d1) || on(b1, a0, a1, d2) || on(a0, b0, b1, d3) || on(a1, b0, b1, d4)
}

/// Even-odd point-in-polygon test (a point exactly on the boundary may go either way).
pub fn polygon_contains(vertices: &[DVec2], point: DVec2) -> bool {
    let n = vertices.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[j]);
        if (a.y > point.y) != (b.y > point.y) {
            let x = a.x + (point.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if point.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from a point to a segment.
pub fn point_segment_distance(point: DVec2, a: DVec2, b: DVec2) -> f64 {
    let d = b - a;
    let len2 = d.length_squared();
    let t = if len2 > 0.0 {
        ((point - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t).distance(point)
}

/// The corners of the box of half size `half` about `center`, turned by `angle` (rad, CCW),
/// counter-clockwise from the (-x, -y) corner of the unturned box.
pub fn box_corners(center: DVec2, half: DVec2, angle: f64) -> [DVec2; 4] {
    let rotation = DVec2::from_angle(angle);
    let (hx, hy) = (half.x, half.y);
    [
        DVec2::new(-hx, -hy),
        DVec2::new(hx, -hy),
        DVec2::new(hx, hy),
        DVec2::new(-hx, hy),
    ]
    .map(|corner_in_shape| center + rotation.rotate(corner_in_shape))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_and_crossing_segments_intersect_parallel_ones_do_not() {
        let (a, b) = (DVec2::ZERO, DVec2::new(2.0, 0.0));
        assert!(segments_intersect(
            a,
            b,
            DVec2::new(1.0, -1.0),
            DVec2::new(1.0, 1.0)
        ));
        assert!(segments_intersect(
            a,
            b,
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0)
        ));
        assert!(!segments_intersect(
            a,
            b,
            DVec2::new(0.0, 1.0),
            DVec2::new(2.0, 1.0)
        ));
        assert!(!segments_intersect(
            a,
            b,
            DVec2::new(3.0, 0.0),
            DVec2::new(4.0, 0.0)
        ));
        assert!(segments_intersect(
            a,
            b,
            DVec2::new(1.5, 0.0),
            DVec2::new(4.0, 0.0)
        ));
    }

    #[test]
    fn concave_polygons_contain_their_inside_but_not_their_pocket() {
        let u = [
            DVec2::new(0.0, 0.0),
            DVec2::new(3.0, 0.0),
            DVec2::new(3.0, 3.0),
            DVec2::new(0.0, 3.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        assert!(polygon_contains(&u, DVec2::new(2.5, 1.5)));
        assert!(polygon_contains(&u, DVec2::new(0.5, 0.5)));
        assert!(
            !polygon_contains(&u, DVec2::new(1.0, 1.5)),
            "the pocket is outside"
        );
    }

    #[test]
    fn distance_to_a_segment_is_to_its_nearest_point_and_ends() {
        let (a, b) = (DVec2::ZERO, DVec2::new(2.0, 0.0));
        assert_eq!(point_segment_distance(DVec2::new(1.0, 3.0), a, b), 3.0);
        assert_eq!(point_segment_distance(DVec2::new(5.0, 4.0), a, b), 5.0);
        assert_eq!(
            point_segment_distance(DVec2::new(1.0, 1.0), a, a),
            2f64.sqrt()
        );
    }
}
