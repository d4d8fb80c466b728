//! Parameter validation against a variable's range.

use super::{Shape, ShapeError};

impl Shape {
    /// Checks the parameters (ordered vertices, positive widths, no NaN) and that the term
    /// lies inside or touches `range`; the error names the rule broken and the values.
    pub fn validate(&self, range: (f64, f64)) -> Result<(), ShapeError> {
        let (lo, hi) = range;
        let p = self.params();
        let kind = self.kind();
        if p.iter().any(|v| v.is_nan()) {
            return Err(ShapeError::NotANumber { kind });
        }
        let Some((s_lo, s_hi)) = self.checked_support()? else {
            return Ok(());
        };
        if s_hi < lo || s_lo > hi {
            return Err(ShapeError::OutsideRange {
                kind,
                params: p,
                range,
            });
        }
        Ok(())
    }

    /// Checks each kind's own parameter rules (ordered vertices, positive widths, finite
    /// centres) and returns the interval where the term can be non-zero, which `validate`
    /// compares with the variable's range; `None` for Sugeno outputs (constant, linear), which
    /// have no range to lie in. One arm per kind: the rules differ per kind.
    fn checked_support(&self) -> Result<Option<(f64, f64)>, ShapeError> {
        let p = self.params();
        let kind = self.kind();
        let finite = |v: f64, what: &'static str| -> Result<(), ShapeError> {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ShapeError::NotFinite { kind, what })
            }
        };
        let positive = |v: f64, what: &'static str| -> Result<(), ShapeError> {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(ShapeError::NotPositive {
                    kind,
                    what,
                    value: v,
                })
            }
        };
        let everywhere = (f64::NEG_INFINITY, f64::INFINITY);
        Ok(Some(match *self {
            Shape::Triangle { a, b, c } => {
                finite(b, "vertex b")?;
                if a == f64::INFINITY || c == f64::NEG_INFINITY {
                    return Err(ShapeError::TriangleInfinite);
                }
                if !(a <= b && b <= c) {
                    return Err(ShapeError::Unordered { kind, params: p });
                }
                if a >= c {
                    return Err(ShapeError::ZeroWidth { kind, params: p });
                }
                (a, c)
            }
            Shape::Trapezoid { a, b, c, d } => {
                finite(b, "vertex b")?;
                finite(c, "vertex c")?;
                if !(a <= b && b <= c && c <= d) {
                    return Err(ShapeError::Unordered { kind, params: p });
                }
                if a >= d {
                    return Err(ShapeError::ZeroWidth { kind, params: p });
                }
                (a, d)
            }
            Shape::Rectangle { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start >= end {
                    return Err(ShapeError::StartNotBeforeEnd { kind, start, end });
                }
                (start, end)
            }
            Shape::Gaussian { mean, sigma } => {
                finite(mean, "mean")?;
                if !(sigma > 0.0 && sigma.is_finite()) {
                    return Err(ShapeError::GaussianSigma { sigma });
                }
                (mean, mean)
            }
            Shape::Constant { value } => {
                finite(value, "value")?;
                return Ok(None);
            }
            Shape::Linear { ref coefficients } => {
                if coefficients.iter().any(|c| !c.is_finite()) {
                    return Err(ShapeError::NotFinite {
                        kind,
                        what: "coefficients",
                    });
                }
                return Ok(None);
            }
            Shape::Ramp { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start == end {
                    return Err(ShapeError::Coincide {
                        kind,
                        first: "start",
                        second: "end",
                        a: start,
                        b: end,
                    });
                }
                if start < end {
                    (start, f64::INFINITY)
                } else {
                    (f64::NEG_INFINITY, start)
                }
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => {
                finite(center, "center")?;
                finite(width, "width")?;
                if width == 0.0 {
                    return Err(ShapeError::BellWidthZero);
                }
                positive(slope, "slope")?;
                everywhere
            }
            Shape::Binary { start, direction } => {
                finite(start, "start")?;
                if direction == start {
                    return Err(ShapeError::BinaryDirection { direction });
                }
                if direction > start {
                    (start, f64::INFINITY)
                } else {
                    (f64::NEG_INFINITY, start)
                }
            }
            Shape::Concave { inflection, end } => {
                finite(inflection, "inflection")?;
                finite(end, "end")?;
                if inflection == end {
                    return Err(ShapeError::Coincide {
                        kind,
                        first: "inflection",
                        second: "end",
                        a: inflection,
                        b: end,
                    });
                }
                everywhere
            }
            Shape::Cosine { center, width } => {
                finite(center, "center")?;
                positive(width, "width")?;
                (center - 0.5 * width, center + 0.5 * width)
            }
            Shape::Discrete { ref points } => {
                if points.is_empty() {
                    return Err(ShapeError::DiscreteEmpty);
                }
                if points
                    .iter()
                    .any(|&(x, y)| !(x.is_finite() && y.is_finite()))
                {
                    return Err(ShapeError::NotFinite {
                        kind,
                        what: "points",
                    });
                }
                if points.windows(2).any(|w| w[0].0 >= w[1].0) {
                    return Err(ShapeError::DiscreteUnsorted);
                }
                if points.iter().any(|&(_, y)| !(0.0..=1.0).contains(&y)) {
                    return Err(ShapeError::DiscreteHeight);
                }
                let first_pos = points.iter().position(|p| p.1 > 0.0);
                let last_pos = points.iter().rposition(|p| p.1 > 0.0);
                match (first_pos, last_pos) {
                    (Some(i), Some(j)) => (
                        if i == 0 {
                            f64::NEG_INFINITY
                        } else {
                            points[i - 1].0
                        },
                        if j + 1 == points.len() {
                            f64::INFINITY
                        } else {
                            points[j + 1].0
                        },
                    ),
                    _ => return Err(ShapeError::DiscreteZero),
                }
            }
            Shape::GaussianProduct(g) => {
                finite(g.mean_a, "mean a")?;
                finite(g.mean_b, "mean b")?;
                positive(g.sigma_a, "sigma a")?;
                positive(g.sigma_b, "sigma b")?;
                everywhere
            }
            Shape::PiShape(pi) => {
                for v in &p {
                    finite(*v, "vertices")?;
                }
                if !(pi.bottom_left <= pi.top_left
                    && pi.top_left <= pi.top_right
                    && pi.top_right <= pi.bottom_right)
                {
                    return Err(ShapeError::Unordered { kind, params: p });
                }
                if pi.bottom_left >= pi.bottom_right {
                    return Err(ShapeError::ZeroWidth { kind, params: p });
                }
                (pi.bottom_left, pi.bottom_right)
            }
            Shape::Sigmoid { inflection, slope } => {
                finite(inflection, "inflection")?;
                finite(slope, "slope")?;
                everywhere
            }
            Shape::SigmoidDifference(_) | Shape::SigmoidProduct(_) => {
                for v in &p {
                    finite(*v, "parameters")?;
                }
                everywhere
            }
            Shape::Spike { center, width } => {
                finite(center, "center")?;
                positive(width, "width")?;
                everywhere
            }
            Shape::SShape { start, end } | Shape::ZShape { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start >= end {
                    return Err(ShapeError::StartNotBeforeEnd { kind, start, end });
                }
                if matches!(self, Shape::SShape { .. }) {
                    (start, f64::INFINITY)
                } else {
                    (f64::NEG_INFINITY, end)
                }
            }
        }))
    }
}
