//! Parameter validation against a variable's range.

use super::{Shape, fmt_params};

impl Shape {
    /// Checks the parameters (ordered vertices, positive widths, no NaN) and that the term
    /// lies inside or touches `range`. Returns a human-readable reason on failure.
    pub fn validate(&self, range: (f64, f64)) -> Result<(), String> {
        let (lo, hi) = range;
        let p = self.params();
        let kind = self.kind();
        if p.iter().any(|v| v.is_nan()) {
            return Err(format!("{kind} parameters must not be NaN"));
        }
        let Some((s_lo, s_hi)) = self.checked_support()? else {
            return Ok(());
        };
        if s_hi < lo || s_lo > hi {
            return Err(format!(
                "{} {} lies outside the range [{lo}, {hi}]",
                kind,
                fmt_params(&p)
            ));
        }
        Ok(())
    }

    /// Checks each kind's own parameter rules (ordered vertices, positive widths, finite
    /// centres) and returns the interval where the term can be non-zero, which `validate`
    /// compares with the variable's range; `None` for Sugeno outputs (constant, linear), which
    /// have no range to lie in. One arm per kind: the rules differ per kind.
    fn checked_support(&self) -> Result<Option<(f64, f64)>, String> {
        let p = self.params();
        let kind = self.kind();
        let finite = |v: f64, what: &str| -> Result<(), String> {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{kind} {what} must be finite"))
            }
        };
        let positive = |v: f64, what: &str| -> Result<(), String> {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(format!(
                    "{kind} {what} must be positive and finite, got {v}"
                ))
            }
        };
        let everywhere = (f64::NEG_INFINITY, f64::INFINITY);
        Ok(Some(match *self {
            Shape::Triangle { a, b, c } => {
                finite(b, "vertex b")?;
                if a == f64::INFINITY || c == f64::NEG_INFINITY {
                    return Err("Triangle vertices out of order".into());
                }
                if !(a <= b && b <= c) {
                    return Err(format!(
                        "Triangle vertices must be ordered a <= b <= c, got {a} {b} {c}"
                    ));
                }
                if a >= c {
                    return Err(format!("Triangle has zero width ({a} {b} {c})"));
                }
                (a, c)
            }
            Shape::Trapezoid { a, b, c, d } => {
                finite(b, "vertex b")?;
                finite(c, "vertex c")?;
                if !(a <= b && b <= c && c <= d) {
                    return Err(format!(
                        "Trapezoid vertices must be ordered a <= b <= c <= d, got {a} {b} {c} {d}"
                    ));
                }
                if a >= d {
                    return Err(format!("Trapezoid has zero width ({a} {b} {c} {d})"));
                }
                (a, d)
            }
            Shape::Rectangle { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start >= end {
                    return Err(format!("Rectangle needs start < end, got {start} {end}"));
                }
                (start, end)
            }
            Shape::Gaussian { mean, sigma } => {
                finite(mean, "mean")?;
                if !(sigma > 0.0 && sigma.is_finite()) {
                    return Err(format!("Gaussian sigma must be positive, got {sigma}"));
                }
                (mean, mean)
            }
            Shape::Constant { value } => {
                finite(value, "value")?;
                return Ok(None);
            }
            Shape::Linear { ref coefficients } => {
                if coefficients.iter().any(|c| !c.is_finite()) {
                    return Err("Linear coefficients must be finite".into());
                }
                return Ok(None);
            }
            Shape::Ramp { start, end } => {
                finite(start, "start")?;
                finite(end, "end")?;
                if start == end {
                    return Err(format!("Ramp needs start != end, got {start} {end}"));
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
                    return Err("Bell width must not be zero".into());
                }
                positive(slope, "slope")?;
                everywhere
            }
            Shape::Binary { start, direction } => {
                finite(start, "start")?;
                if direction == start {
                    return Err(format!(
                        "Binary direction must differ from start (use inf or -inf), got {direction}"
                    ));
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
                    return Err(format!(
                        "Concave needs inflection != end, got {inflection} {end}"
                    ));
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
                    return Err("Discrete needs at least one point".into());
                }
                if points
                    .iter()
                    .any(|&(x, y)| !(x.is_finite() && y.is_finite()))
                {
                    return Err("Discrete points must be finite".into());
                }
                if points.windows(2).any(|w| w[0].0 >= w[1].0) {
                    return Err("Discrete x values must be strictly increasing".into());
                }
                if points.iter().any(|&(_, y)| !(0.0..=1.0).contains(&y)) {
                    return Err("Discrete y values must lie in [0, 1]".into());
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
                    _ => return Err("Discrete term is zero everywhere".into()),
                }
            }
            Shape::GaussianProduct {
                mean_a,
                sigma_a,
                mean_b,
                sigma_b,
            } => {
                finite(mean_a, "mean a")?;
                finite(mean_b, "mean b")?;
                positive(sigma_a, "sigma a")?;
                positive(sigma_b, "sigma b")?;
                everywhere
            }
            Shape::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => {
                for v in &p {
                    finite(*v, "vertices")?;
                }
                if !(bottom_left <= top_left && top_left <= top_right && top_right <= bottom_right)
                {
                    return Err(format!(
                        "PiShape vertices must be ordered, got {}",
                        fmt_params(&p)
                    ));
                }
                if bottom_left >= bottom_right {
                    return Err(format!("PiShape has zero width ({})", fmt_params(&p)));
                }
                (bottom_left, bottom_right)
            }
            Shape::Sigmoid { inflection, slope } => {
                finite(inflection, "inflection")?;
                finite(slope, "slope")?;
                everywhere
            }
            Shape::SigmoidDifference { .. } | Shape::SigmoidProduct { .. } => {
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
                    return Err(format!("{kind} needs start < end, got {start} {end}"));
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
