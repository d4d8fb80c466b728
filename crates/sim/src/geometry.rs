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
pub(crate) fn segments_intersect(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> bool {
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

/// What keeps a list of vertices from being a simple polygon with an inside. The world refuses
/// such an obstacle and the scenario validator names the field; both ask [`polygon_fault`], so
/// a scenario that validates builds exactly the polygons the world accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolygonFault {
    /// Fewer than 3 vertices.
    TooFewVertices(usize),
    /// Vertex `i` coincides with the next one (vertex 0 after the last).
    RepeatedVertex(usize),
    /// Every vertex lies on one line.
    Collinear,
    /// Edge `first` meets edge `second` (`first < second`) other than at a shared vertex, or
    /// adjacent edges fold back onto each other; edge `i` runs from vertex `i` to `i + 1`.
    SelfIntersecting { first: usize, second: usize },
    /// The area is zero (to the rounding of the coordinates' size).
    ZeroArea,
}

/// The first fault of `vertices` as a simple polygon, in the order listed by [`PolygonFault`]
/// (too few, a repeat, all on one line, the first crossing by edge index, zero area); `None`
/// for a usable polygon. Areas compare against 1e-12 of the squared coordinate size (at least
/// 1 m²), so the test means the same in any units' magnitude. The vertices must be finite.
pub fn polygon_fault(vertices: &[DVec2]) -> Option<PolygonFault> {
    let n = vertices.len();
    if n < 3 {
        return Some(PolygonFault::TooFewVertices(n));
    }
    if let Some(i) = (0..n).find(|&i| vertices[i] == vertices[(i + 1) % n]) {
        return Some(PolygonFault::RepeatedVertex(i));
    }
    let scale = vertices
        .iter()
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
        .max(1.0);
    let tiny = 1e-12 * scale * scale;
    let orient = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);
    // All on one line: say so, rather than the fold-backs that follow from it.
    let first = vertices[0];
    let far = vertices.iter().copied().fold(first, |best, p| {
        if (p - first).length_squared() > (best - first).length_squared() {
            p
        } else {
            best
        }
    });
    if vertices
        .iter()
        .all(|&p| orient(first, far, p).abs() <= tiny)
    {
        return Some(PolygonFault::Collinear);
    }
    let edge = |i: usize| (vertices[i], vertices[(i + 1) % n]);
    for i in 0..n {
        let (a, b) = edge(i);
        // Adjacent edge i+1 shares vertex b: they overlap only if it folds straight back.
        let c = vertices[(i + 2) % n];
        if orient(a, b, c) == 0.0 && (b - a).dot(c - b) < 0.0 {
            let j = (i + 1) % n;
            return Some(PolygonFault::SelfIntersecting {
                first: i.min(j),
                second: i.max(j),
            });
        }
        for j in (i + 2)..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            let (c, d) = edge(j);
            if segments_intersect(a, b, c, d) {
                return Some(PolygonFault::SelfIntersecting {
                    first: i,
                    second: j,
                });
            }
        }
    }
    if (doubled_signed_area(vertices) * 0.5).abs() <= tiny {
        return Some(PolygonFault::ZeroArea);
    }
    None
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

    fn poly(pts: &[(f64, f64)]) -> Vec<DVec2> {
        pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect()
    }

    #[test]
    fn bow_tie_is_self_intersecting() {
        let p = poly(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(
            polygon_fault(&p),
            Some(PolygonFault::SelfIntersecting {
                first: 0,
                second: 2
            })
        );
    }

    #[test]
    fn simple_polygons_pass() {
        let tri = poly(&[(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]);
        assert_eq!(polygon_fault(&tri), None);
        let concave_u = poly(&[
            (0.0, 0.0),
            (3.0, 0.0),
            (3.0, 3.0),
            (2.0, 3.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ]);
        assert_eq!(polygon_fault(&concave_u), None);
        let mut cw = concave_u.clone();
        cw.reverse();
        assert_eq!(polygon_fault(&cw), None);
        // A collinear middle vertex is harmless.
        let sq = poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
        assert_eq!(polygon_fault(&sq), None);
    }

    #[test]
    fn spikes_and_touching_edges_are_self_intersecting() {
        let spike = poly(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)]);
        assert!(matches!(
            polygon_fault(&spike),
            Some(PolygonFault::SelfIntersecting { .. })
        ));
        // Vertex 4 touches edge 0 at its middle.
        let touch = poly(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 2.0),
            (1.5, 2.0),
            (1.0, 0.0),
            (0.0, 2.0),
        ]);
        assert!(matches!(
            polygon_fault(&touch),
            Some(PolygonFault::SelfIntersecting { .. })
        ));
    }
}
