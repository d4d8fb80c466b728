//! The membership formulas, following fuzzylite 6 (`fl/term/*.cpp`) but with exact comparisons
//! where fuzzylite compares within 1e-6 (which only matters within 1e-6 of a vertex).

use super::Shape;

/// The logistic `1 / (1 + exp(-slope (x - inflection)))` shared by the sigmoid terms.
#[inline]
fn logistic(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

/// `exp(-(x - mean)^2 / (2 sigma^2))`: one home for the Gaussian formula, which the Gaussian,
/// both halves of the GaussianProduct and their slopes (`slope.rs`) must round alike.
#[inline]
pub(super) fn gaussian(x: f64, mean: f64, sigma: f64) -> f64 {
    let z = x - mean;
    (-(z * z) / (2.0 * sigma * sigma)).exp()
}

/// One flank of the GaussianProduct: the Gaussian `beyond` its mean, 1 on the plateau side.
/// Why: both flanks (and `slope.rs`) share the one branch rule.
#[inline]
fn gaussian_flank(beyond: bool, x: f64, mean: f64, sigma: f64) -> f64 {
    if beyond {
        gaussian(x, mean, sigma)
    } else {
        1.0
    }
}

impl Shape {
    /// Membership degree of `x`, following fuzzylite 6 formulas but with exact comparisons.
    /// A NaN `x` gives 0 so that a missing input fires no rule. `Linear` has no membership
    /// function of its own (its value depends on all inputs): it gives 0 here.
    pub fn membership(&self, x: f64) -> f64 {
        if x.is_nan() {
            return 0.0;
        }
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        ((x - a) / (b - a)).min(1.0)
                    }
                } else if x <= c || d == f64::INFINITY {
                    1.0
                } else if x < d {
                    (d - x) / (d - c)
                } else {
                    0.0
                }
            }
            Shape::Rectangle { start, end } => {
                if x >= start && x <= end {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Gaussian { mean, sigma } => gaussian(x, mean, sigma),
            Shape::Constant { value } => value,
            Shape::Ramp { start, end } => {
                if start == end {
                    0.0
                } else if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            _ => self.membership_curved(x),
        }
    }

    /// The kinds the bundled controllers do not use, out of line so that
    /// [`Shape::membership`] stays as small (and fast) as it was for the six first kinds.
    #[inline(never)]
    fn membership_curved(&self, x: f64) -> f64 {
        match *self {
            Shape::Triangle { .. }
            | Shape::Trapezoid { .. }
            | Shape::Rectangle { .. }
            | Shape::Gaussian { .. }
            | Shape::Constant { .. }
            | Shape::Ramp { .. } => self.membership(x),
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                let u = ((x - center) / width).abs();
                let e = 2.0 * slope;
                // Integer exponents (the usual slopes) by multiplication: within an ulp or two
                // of `powf`, several times cheaper.
                let n = e as i32;
                let p = if (1..=16).contains(&n) && f64::from(n) == e {
                    u.powi(n)
                } else {
                    u.powf(e)
                };
                1.0 / (1.0 + p)
            }
            Shape::Binary { start, direction } => {
                if (direction > start && x >= start) || (direction < start && x <= start) {
                    1.0
                } else {
                    0.0
                }
            }
            Shape::Concave { inflection, end } => {
                if inflection <= end {
                    if x < end {
                        return (end - inflection) / (2.0 * end - inflection - x);
                    }
                } else if x > end {
                    return (inflection - end) / (inflection - 2.0 * end + x);
                }
                1.0
            }
            Shape::Cosine { center, width } => {
                if x < center - 0.5 * width || x > center + 0.5 * width {
                    0.0
                } else {
                    0.5 * (1.0 + (2.0 / width * std::f64::consts::PI * (x - center)).cos())
                }
            }
            Shape::Discrete { ref points } => discrete(points, x),
            Shape::GaussianProduct(g) => {
                gaussian_flank(x <= g.mean_a, x, g.mean_a, g.sigma_a)
                    * gaussian_flank(x >= g.mean_b, x, g.mean_b, g.sigma_b)
            }
            Shape::Linear { .. } => 0.0,
            Shape::PiShape(pi) => {
                s_shape(x, pi.bottom_left, pi.top_left) * z_shape(x, pi.top_right, pi.bottom_right)
            }
            Shape::Sigmoid { inflection, slope } => logistic(x, inflection, slope),
            Shape::SigmoidDifference(s) => {
                (logistic(x, s.left, s.rising) - logistic(x, s.right, s.falling)).abs()
            }
            Shape::SigmoidProduct(s) => {
                logistic(x, s.left, s.rising) * logistic(x, s.right, s.falling)
            }
            Shape::Spike { center, width } => (-(10.0 / width * (x - center)).abs()).exp(),
            Shape::SShape { start, end } => s_shape(x, start, end),
            Shape::ZShape { start, end } => z_shape(x, start, end),
        }
    }
}

/// fuzzylite's SShape: 0 up to `start`, `2 t^2` to the middle, `1 - 2 (1 - t)^2` to `end`.
#[inline]
fn s_shape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

/// fuzzylite's ZShape, the mirror of [`s_shape`] with its own formulas (not `1 - s`, so that
/// the rounding matches fuzzylite).
#[inline]
fn z_shape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        1.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        1.0 - 2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        2.0 * t * t
    } else {
        0.0
    }
}

/// Linear interpolation between sorted points, the end values continued outside.
fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
        return 0.0;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // First point strictly right of x (exists: x < last.0).
    let upper = points.partition_point(|p| p.0 <= x);
    let (x0, y0) = points[upper - 1];
    let (x1, y1) = points[upper];
    if x == x0 {
        return y0;
    }
    y0 + (y1 - y0) * ((x - x0) / (x1 - x0))
}
