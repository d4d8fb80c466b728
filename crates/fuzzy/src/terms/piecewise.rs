//! The exact piecewise-linear form of the linear terms, for exact integration.

use super::Shape;

/// `(points, left tail value, right tail value)` of a piecewise-linear shape.
pub(crate) type PlPoints = (Vec<(f64, f64)>, f64, f64);

impl Shape {
    /// The piecewise-linear description `(points, left tail, right tail)`, or `None` for a curved
    /// shape. Two points with the same x encode a jump (left value first).
    pub(crate) fn pl_points(&self) -> Option<PlPoints> {
        let mut pts = Vec::new();
        let (lt, rt) = match *self {
            Shape::Triangle { a, b, c } => {
                if a.is_finite() {
                    pts.push((a, 0.0));
                }
                pts.push((b, 1.0));
                if c.is_finite() {
                    pts.push((c, 0.0));
                }
                (
                    if a.is_finite() { 0.0 } else { 1.0 },
                    if c.is_finite() { 0.0 } else { 1.0 },
                )
            }
            Shape::Trapezoid { a, b, c, d } => {
                if a.is_finite() {
                    pts.push((a, 0.0));
                }
                pts.push((b, 1.0));
                pts.push((c, 1.0));
                if d.is_finite() {
                    pts.push((d, 0.0));
                }
                (
                    if a.is_finite() { 0.0 } else { 1.0 },
                    if d.is_finite() { 0.0 } else { 1.0 },
                )
            }
            Shape::Rectangle { start, end } => {
                pts.extend([(start, 0.0), (start, 1.0), (end, 1.0), (end, 0.0)]);
                (0.0, 0.0)
            }
            Shape::Ramp { start, end } => {
                if start < end {
                    pts.extend([(start, 0.0), (end, 1.0)]);
                    (0.0, 1.0)
                } else {
                    pts.extend([(end, 1.0), (start, 0.0)]);
                    (1.0, 0.0)
                }
            }
            Shape::Constant { value } => (value, value),
            Shape::Binary { start, direction } => {
                if direction > start {
                    pts.extend([(start, 0.0), (start, 1.0)]);
                    (0.0, 1.0)
                } else if direction < start {
                    pts.extend([(start, 1.0), (start, 0.0)]);
                    (1.0, 0.0)
                } else {
                    (0.0, 0.0)
                }
            }
            Shape::Discrete { ref points } => {
                pts.extend_from_slice(points);
                (
                    points.first().map_or(0.0, |p| p.1),
                    points.last().map_or(0.0, |p| p.1),
                )
            }
            _ => return None,
        };
        Some((pts, lt, rt))
    }
}

/// One linear piece `y0` at `x0` to `y1` at `x1` of a piecewise-linear function (open interval).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Left end.
    pub x0: f64,
    /// Right end.
    pub x1: f64,
    /// Right limit of the value at `x0`.
    pub y0: f64,
    /// Left limit of the value at `x1`.
    pub y1: f64,
}

impl Segment {
    /// Value of the segment's line at `x`.
    #[inline]
    pub fn at(&self, x: f64) -> f64 {
        if x == self.x0 {
            self.y0
        } else if x == self.x1 {
            self.y1
        } else {
            self.y0 + (self.y1 - self.y0) * ((x - self.x0) / (self.x1 - self.x0))
        }
    }
}

/// Piecewise-linear segments of `shape` covering `[lo, hi]`, or `None` if not piecewise linear.
pub(crate) fn segments(shape: &Shape, lo: f64, hi: f64) -> Option<Vec<Segment>> {
    let (pts, lt, rt) = shape.pl_points()?;
    let right_limit = |x: f64| -> f64 {
        match pts.iter().rposition(|p| p.0 <= x) {
            None => lt,
            Some(i) if i + 1 == pts.len() => rt,
            Some(i) => {
                let (x0, y0) = pts[i];
                let (x1, y1) = pts[i + 1];
                y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
            }
        }
    };
    let left_limit = |x: f64| -> f64 {
        match pts.iter().position(|p| p.0 >= x) {
            None => rt,
            Some(0) => lt,
            Some(j) => {
                let (x0, y0) = pts[j - 1];
                let (x1, y1) = pts[j];
                y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
            }
        }
    };
    let mut knots = vec![lo];
    for &(x, _) in &pts {
        if x > lo && x < hi && knots.last().is_some_and(|&k| k < x) {
            knots.push(x);
        }
    }
    if hi > lo {
        knots.push(hi);
    }
    let mut segs = Vec::with_capacity(knots.len());
    for w in knots.windows(2) {
        segs.push(Segment {
            x0: w[0],
            x1: w[1],
            y0: right_limit(w[0]),
            y1: left_limit(w[1]),
        });
    }
    Some(segs)
}
