//! The derivative of every membership function, for the exact maximum-based defuzzifiers:
//! the maximum of a smooth piece of an aggregated set is where its derivative changes sign,
//! which locates it to a few ulps where comparing values locates it only to about
//! `sqrt(eps)` of the range.

use super::Shape;
use super::membership::gaussian;

/// The logistic and its derivative `slope * s * (1 - s)`.
#[inline]
fn logistic(x: f64, inflection: f64, slope: f64) -> (f64, f64) {
    let s = 1.0 / (1.0 + (-slope * (x - inflection)).exp());
    (s, slope * s * (1.0 - s))
}

/// fuzzylite's SShape and its derivative.
fn s_shape(x: f64, start: f64, end: f64) -> (f64, f64) {
    let w = end - start;
    if x <= start {
        (0.0, 0.0)
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / w;
        (2.0 * t * t, 4.0 * t / w)
    } else if x < end {
        let t = (x - end) / w;
        (1.0 - 2.0 * t * t, -4.0 * t / w)
    } else {
        (1.0, 0.0)
    }
}

/// fuzzylite's ZShape and its derivative.
fn z_shape(x: f64, start: f64, end: f64) -> (f64, f64) {
    let (s, d) = s_shape(x, start, end);
    (1.0 - s, -d)
}

impl Shape {
    /// The derivative of [`Shape::membership`] at `x` (one side's where the membership has a
    /// kink, 0 across a jump and for NaN); piecewise-linear shapes give their segment's slope.
    pub(crate) fn slope(&self, x: f64) -> f64 {
        if x.is_nan() {
            return 0.0;
        }
        let d = match *self {
            // A triangle is a trapezoid whose top is one point (slope 0 there, the kink).
            Shape::Triangle { a, b, c } => trapezoid_slope(x, a, b, b, c),
            Shape::Trapezoid { a, b, c, d } => trapezoid_slope(x, a, b, c, d),
            Shape::Ramp { start, end } => {
                if x > start.min(end) && x < start.max(end) {
                    1.0 / (end - start)
                } else {
                    0.0
                }
            }
            Shape::Discrete { ref points } => {
                let upper = points.partition_point(|p| p.0 <= x);
                if upper == 0 || upper >= points.len() {
                    0.0
                } else {
                    let (x0, y0) = points[upper - 1];
                    let (x1, y1) = points[upper];
                    (y1 - y0) / (x1 - x0)
                }
            }
            Shape::Rectangle { .. }
            | Shape::Binary { .. }
            | Shape::Constant { .. }
            | Shape::Linear { .. } => 0.0,
            Shape::Gaussian { mean, sigma } => gaussian_slope(x, mean, sigma),
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                let u = (x - center) / width;
                let p = u.abs().powf(2.0 * slope);
                if u == 0.0 {
                    0.0
                } else {
                    let dp = 2.0 * slope * p / u / width;
                    -dp / ((1.0 + p) * (1.0 + p))
                }
            }
            Shape::Concave { inflection, end } => {
                if inflection <= end {
                    if x < end {
                        let q = 2.0 * end - inflection - x;
                        (end - inflection) / (q * q)
                    } else {
                        0.0
                    }
                } else if x > end {
                    let q = inflection - 2.0 * end + x;
                    -(inflection - end) / (q * q)
                } else {
                    0.0
                }
            }
            Shape::Cosine { center, width } => {
                if x < center - 0.5 * width || x > center + 0.5 * width {
                    0.0
                } else {
                    let k = 2.0 / width * std::f64::consts::PI;
                    -0.5 * k * (k * (x - center)).sin()
                }
            }
            Shape::GaussianProduct(g) => product_slope(
                gaussian_flank(x <= g.mean_a, x, g.mean_a, g.sigma_a),
                gaussian_flank(x >= g.mean_b, x, g.mean_b, g.sigma_b),
            ),
            Shape::PiShape(pi) => product_slope(
                s_shape(x, pi.bottom_left, pi.top_left),
                z_shape(x, pi.top_right, pi.bottom_right),
            ),
            Shape::Sigmoid { inflection, slope } => logistic(x, inflection, slope).1,
            Shape::SigmoidDifference(s) => {
                let (a, da) = logistic(x, s.left, s.rising);
                let (b, db) = logistic(x, s.right, s.falling);
                if a >= b { da - db } else { db - da }
            }
            Shape::SigmoidProduct(s) => product_slope(
                logistic(x, s.left, s.rising),
                logistic(x, s.right, s.falling),
            ),
            Shape::Spike { center, width } => {
                let k = 10.0 / width;
                let m = (-(k * (x - center)).abs()).exp();
                if x > center {
                    -k * m
                } else if x < center {
                    k * m
                } else {
                    0.0
                }
            }
            Shape::SShape { start, end } => s_shape(x, start, end).1,
            Shape::ZShape { start, end } => z_shape(x, start, end).1,
        };
        if d.is_finite() { d } else { 0.0 }
    }
}

/// The product rule `(a b)' = a' b + a b'` on `(value, derivative)` pairs: one home for the
/// slope of the three product terms (GaussianProduct, PiShape, SigmoidProduct).
#[inline]
fn product_slope((a, da): (f64, f64), (b, db): (f64, f64)) -> f64 {
    da * b + a * db
}

/// One flank of the GaussianProduct with its derivative: the Gaussian `beyond` its mean,
/// flat 1 on the plateau side (the same branch as the membership's flank).
#[inline]
fn gaussian_flank(beyond: bool, x: f64, mean: f64, sigma: f64) -> (f64, f64) {
    if beyond {
        (gaussian(x, mean, sigma), gaussian_slope(x, mean, sigma))
    } else {
        (1.0, 0.0)
    }
}

/// The derivative of `exp(-(x - mean)^2 / (2 sigma^2))`.
fn gaussian_slope(x: f64, mean: f64, sigma: f64) -> f64 {
    let z = x - mean;
    let v = sigma * sigma;
    -z / v * (-(z * z) / (2.0 * v)).exp()
}

/// The slope of the trapezoid `a <= b <= c <= d` at `x`: zero outside it and on its top,
/// and zero on a flank that starts at infinity.
fn trapezoid_slope(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    if x < a || x > d || (x >= b && x <= c) {
        0.0
    } else if x < b {
        if a == f64::NEG_INFINITY {
            0.0
        } else {
            1.0 / (b - a)
        }
    } else if d == f64::INFINITY {
        0.0
    } else {
        -1.0 / (d - c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every kind's derivative agrees with a central difference of its membership away from
    /// its knots (where both are smooth).
    #[test]
    fn slopes_match_central_differences() {
        let range = (0.0, 10.0);
        let base = Shape::Triangle {
            a: 2.0,
            b: 4.0,
            c: 7.0,
        };
        for kind in Shape::kinds() {
            if matches!(*kind, "Linear" | "Constant") {
                continue;
            }
            let s = base.with_kind(kind, range).unwrap();
            let mut knots = Vec::new();
            s.knots(range.0, range.1, &mut knots);
            for i in 1..200 {
                let x = 0.05 * f64::from(i) + 0.0123;
                if knots.iter().any(|k| (k - x).abs() < 1e-3) {
                    continue;
                }
                let h = 1e-6;
                let numeric = (s.membership(x + h) - s.membership(x - h)) / (2.0 * h);
                let d = s.slope(x);
                assert!(
                    (numeric - d).abs() <= 1e-5 * (1.0 + d.abs()),
                    "{s:?} at {x}: slope {d}, central difference {numeric}"
                );
            }
        }
    }
}
