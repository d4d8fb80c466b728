//! Terms (membership functions): every fuzzylite 6 term type, its parameters in FLL order,
//! validation, support and core, conversion between types, and the exact piecewise-linear form
//! of the linear ones.
//!
//! Split by concern: `membership.rs` (the formulas), `validate.rs`, `geometry.rs` (support,
//! core, [`Shape::with_kind`]), `piecewise.rs` (segments for exact integration), `knots.rs`
//! (breakpoints and level crossings for the quadrature of curved terms), `places.rs` (which
//! parameters are places on the axis).

use std::fmt;

mod compound;
mod error;
mod geometry;
mod knots;
pub(crate) use knots::root;
mod membership;
mod piecewise;
mod places;
mod slope;
mod validate;

pub use compound::{PiCorners, TwoGaussians, TwoLogistics};
pub use error::ShapeError;
pub use geometry::TAIL_LEVEL;
pub use piecewise::Segment;
pub(crate) use piecewise::segments;
pub use places::AxisPlaces;

/// The shape of a membership function. Kept as plain data so a controller definition is
/// immutable and comparable; [`Shape::membership`] is the single source of truth for its value.
/// Parameter names and order follow fuzzylite 6.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Rises from `a` to 1 at `b`, falls to 0 at `c`. `a = b` or `b = c` makes a shoulder;
    /// `a = -inf` / `c = inf` keep the value 1 towards that side (as fuzzylite does).
    Triangle { a: f64, b: f64, c: f64 },
    /// Rises from `a` to 1 at `b`, flat to `c`, falls to 0 at `d`. `a = b` or `c = d` (or an
    /// infinite outer vertex) make a shoulder.
    Trapezoid { a: f64, b: f64, c: f64, d: f64 },
    /// 1 on `[start, end]`, 0 elsewhere.
    Rectangle { start: f64, end: f64 },
    /// `exp(-(x - mean)^2 / (2 sigma^2))`.
    Gaussian { mean: f64, sigma: f64 },
    /// fuzzylite's `Constant`: the value `value` everywhere. As an output term of a
    /// weighted-average output it is the singleton (centre) `value`.
    Constant { value: f64 },
    /// 0 at `start`, 1 at `end` (either direction), saturating beyond.
    Ramp { start: f64, end: f64 },
    /// Generalised bell `1 / (1 + |(x - center) / width|^(2 slope))` (MATLAB's gbellmf).
    Bell { center: f64, width: f64, slope: f64 },
    /// A step: 1 from `start` towards `direction` (`inf` or `-inf` usually), 0 elsewhere.
    Binary { start: f64, direction: f64 },
    /// fuzzylite's Concave: 0.5 at `inflection`, 1 from `end` on (increasing when
    /// `inflection <= end`, decreasing otherwise); a hyperbola in between.
    Concave { inflection: f64, end: f64 },
    /// Raised cosine `0.5 (1 + cos(2 pi (x - center) / width))` on `center ± width / 2`.
    Cosine { center: f64, width: f64 },
    /// Linear interpolation between `(x, y)` points with strictly increasing x; the first and
    /// last y continue beyond the ends.
    Discrete { points: Vec<(f64, f64)> },
    /// Left half of one Gaussian up to `mean_a`, 1 between the means, right half of another
    /// from `mean_b` (MATLAB's gauss2mf).
    GaussianProduct(TwoGaussians),
    /// Takagi–Sugeno output term `c_1 x_1 + ... + c_n x_n (+ c_{n+1})` over the engine's
    /// inputs in order; only valid in weighted-average / weighted-sum outputs.
    Linear { coefficients: Vec<f64> },
    /// S-shape up to a plateau, Z-shape after it (MATLAB's pimf).
    PiShape(PiCorners),
    /// Logistic `1 / (1 + exp(-slope (x - inflection)))`.
    Sigmoid { inflection: f64, slope: f64 },
    /// `|s(rising, left) - s(falling, right)|` of two logistics (MATLAB's dsigmf).
    SigmoidDifference(TwoLogistics),
    /// `s(rising, left) * s(falling, right)` of two logistics (MATLAB's psigmf).
    SigmoidProduct(TwoLogistics),
    /// `exp(-|10 (x - center) / width|)`.
    Spike { center: f64, width: f64 },
    /// Smooth (quadratic spline) rise from 0 at `start` to 1 at `end` (MATLAB's smf).
    SShape { start: f64, end: f64 },
    /// Smooth fall from 1 at `start` to 0 at `end` (MATLAB's zmf).
    ZShape { start: f64, end: f64 },
}

/// Every term kind the engine accepts, FLL spelling, in the order a shape picker lists them:
/// the piecewise-linear ones first, then the curved ones, then the special ones.
const KINDS: [&str; 20] = [
    "Triangle",
    "Trapezoid",
    "Rectangle",
    "Ramp",
    "Discrete",
    "Binary",
    "Gaussian",
    "GaussianProduct",
    "Bell",
    "PiShape",
    "SShape",
    "ZShape",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "Cosine",
    "Spike",
    "Concave",
    "Constant",
    "Linear",
];

/// A named membership function; the name is what rules refer to.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Name used in rules; matches `[A-Za-z_][A-Za-z0-9_]*`.
    pub name: String,
    /// The membership function.
    pub shape: Shape,
}

impl Term {
    /// Builds a term; validation happens when it is put into an engine (it needs the range).
    pub fn new(name: impl Into<String>, shape: Shape) -> Term {
        Term {
            name: name.into(),
            shape,
        }
    }

    /// Membership degree of `x` (see [`Shape::membership`]).
    pub fn membership(&self, x: f64) -> f64 {
        self.shape.membership(x)
    }
}

impl Shape {
    /// Every term kind [`Shape::from_kind`] accepts (FLL class names), in a sensible order
    /// for a picker: piecewise linear, curved, then `Constant` and `Linear` (output only).
    pub fn kinds() -> &'static [&'static str] {
        &KINDS
    }

    /// The FLL class name of this shape.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
            Shape::Rectangle { .. } => "Rectangle",
            Shape::Gaussian { .. } => "Gaussian",
            Shape::Constant { .. } => "Constant",
            Shape::Ramp { .. } => "Ramp",
            Shape::Bell { .. } => "Bell",
            Shape::Binary { .. } => "Binary",
            Shape::Concave { .. } => "Concave",
            Shape::Cosine { .. } => "Cosine",
            Shape::Discrete { .. } => "Discrete",
            Shape::GaussianProduct(_) => "GaussianProduct",
            Shape::Linear { .. } => "Linear",
            Shape::PiShape(_) => "PiShape",
            Shape::Sigmoid { .. } => "Sigmoid",
            Shape::SigmoidDifference(_) => "SigmoidDifference",
            Shape::SigmoidProduct(_) => "SigmoidProduct",
            Shape::Spike { .. } => "Spike",
            Shape::SShape { .. } => "SShape",
            Shape::ZShape { .. } => "ZShape",
        }
    }

    /// The parameters in FLL order (`Discrete`: `x1 y1 x2 y2 ...`).
    pub fn params(&self) -> Vec<f64> {
        match self {
            &Shape::Triangle { a, b, c } => vec![a, b, c],
            &Shape::Trapezoid { a, b, c, d } => vec![a, b, c, d],
            &Shape::Rectangle { start, end }
            | &Shape::Ramp { start, end }
            | &Shape::SShape { start, end }
            | &Shape::ZShape { start, end } => vec![start, end],
            &Shape::Gaussian { mean, sigma } => vec![mean, sigma],
            &Shape::Constant { value } => vec![value],
            &Shape::Bell {
                center,
                width,
                slope,
            } => vec![center, width, slope],
            &Shape::Binary { start, direction } => vec![start, direction],
            &Shape::Concave { inflection, end } => vec![inflection, end],
            &Shape::Cosine { center, width } | &Shape::Spike { center, width } => {
                vec![center, width]
            }
            Shape::Discrete { points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            Shape::GaussianProduct(g) => vec![g.mean_a, g.sigma_a, g.mean_b, g.sigma_b],
            Shape::Linear { coefficients } => coefficients.clone(),
            Shape::PiShape(pi) => vec![pi.bottom_left, pi.top_left, pi.top_right, pi.bottom_right],
            &Shape::Sigmoid { inflection, slope } => vec![inflection, slope],
            Shape::SigmoidDifference(s) | Shape::SigmoidProduct(s) => {
                vec![s.left, s.rising, s.falling, s.right]
            }
        }
    }

    /// Builds a shape from its FLL class name and parameters; why: one place knows the arity.
    /// `Function` is refused (it needs an expression parser this engine does not have).
    pub fn from_kind(kind: &str, p: &[f64]) -> Result<Shape, ShapeError> {
        let want = match kind {
            "Triangle" | "Bell" => 3,
            "Trapezoid" | "GaussianProduct" | "PiShape" | "SigmoidDifference"
            | "SigmoidProduct" => 4,
            "Rectangle" | "Gaussian" | "Ramp" | "Binary" | "Concave" | "Cosine" | "Sigmoid"
            | "Spike" | "SShape" | "ZShape" => 2,
            "Constant" => 1,
            "Discrete" => {
                if p.is_empty() || !p.len().is_multiple_of(2) {
                    return Err(ShapeError::DiscreteNotPairs { actual: p.len() });
                }
                return Ok(Shape::Discrete {
                    points: p.chunks_exact(2).map(|c| (c[0], c[1])).collect(),
                });
            }
            "Linear" => {
                return Ok(Shape::Linear {
                    coefficients: p.to_vec(),
                });
            }
            "Function" => {
                return Err(ShapeError::Function);
            }
            _ => {
                return Err(ShapeError::UnknownKind { kind: kind.into() });
            }
        };
        // Each kind's pattern names its parameters in FLL order; a wrong count falls through.
        Ok(match (kind, p) {
            ("Triangle", &[a, b, c]) => Shape::Triangle { a, b, c },
            ("Trapezoid", &[a, b, c, d]) => Shape::Trapezoid { a, b, c, d },
            ("Rectangle", &[start, end]) => Shape::Rectangle { start, end },
            ("Gaussian", &[mean, sigma]) => Shape::Gaussian { mean, sigma },
            ("Constant", &[value]) => Shape::Constant { value },
            ("Ramp", &[start, end]) => Shape::Ramp { start, end },
            ("Bell", &[center, width, slope]) => Shape::Bell {
                center,
                width,
                slope,
            },
            ("Binary", &[start, direction]) => Shape::Binary { start, direction },
            ("Concave", &[inflection, end]) => Shape::Concave { inflection, end },
            ("Cosine", &[center, width]) => Shape::Cosine { center, width },
            ("GaussianProduct", &[mean_a, sigma_a, mean_b, sigma_b]) => {
                Shape::GaussianProduct(TwoGaussians {
                    mean_a,
                    sigma_a,
                    mean_b,
                    sigma_b,
                })
            }
            ("PiShape", &[bottom_left, top_left, top_right, bottom_right]) => {
                Shape::PiShape(PiCorners {
                    bottom_left,
                    top_left,
                    top_right,
                    bottom_right,
                })
            }
            ("Sigmoid", &[inflection, slope]) => Shape::Sigmoid { inflection, slope },
            (kind @ ("SigmoidDifference" | "SigmoidProduct"), &[left, rising, falling, right]) => {
                let logistics = TwoLogistics {
                    left,
                    rising,
                    falling,
                    right,
                };
                if kind == "SigmoidDifference" {
                    Shape::SigmoidDifference(logistics)
                } else {
                    Shape::SigmoidProduct(logistics)
                }
            }
            ("Spike", &[center, width]) => Shape::Spike { center, width },
            ("SShape", &[start, end]) => Shape::SShape { start, end },
            ("ZShape", &[start, end]) => Shape::ZShape { start, end },
            _ => {
                return Err(ShapeError::Arity {
                    kind: kind.into(),
                    expected: want,
                    actual: p.len(),
                });
            }
        })
    }

    /// Whether the membership is piecewise linear (so integrals of it are exact sums).
    pub fn is_piecewise_linear(&self) -> bool {
        self.pl_points().is_some()
    }
}

/// Writes parameters separated by spaces with shortest round-trip formatting.
pub(crate) fn fmt_params(p: &[f64]) -> String {
    p.iter().map(|v| fmt_num(*v)).collect::<Vec<_>>().join(" ")
}

/// Shortest round-trip float formatting with fuzzylite's spelling of NaN and infinities.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v == f64::INFINITY {
        "inf".into()
    } else if v == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        format!("{v}")
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} {}",
            self.name,
            self.shape.kind(),
            fmt_params(&self.shape.params())
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples() -> Vec<Shape> {
        let range = (0.0, 10.0);
        let base = Shape::Triangle {
            a: 2.0,
            b: 4.0,
            c: 7.0,
        };
        Shape::kinds()
            .iter()
            .filter(|k| **k != "Linear")
            .map(|k| {
                base.with_kind(k, range)
                    .unwrap_or_else(|e| panic!("{k}: {e}"))
            })
            .collect()
    }

    #[test]
    fn every_kind_round_trips_through_params() {
        for s in samples() {
            let back = Shape::from_kind(s.kind(), &s.params()).unwrap();
            assert_eq!(back, s);
            assert!(s.validate((0.0, 10.0)).is_ok(), "{s:?}");
        }
        assert_eq!(Shape::kinds().len(), 20);
        assert!(
            Shape::from_kind("Function", &[])
                .unwrap_err()
                .to_string()
                .contains("Function")
        );
    }

    #[test]
    fn with_kind_keeps_place_and_support() {
        let range = (0.0, 10.0);
        for s in samples() {
            if matches!(s, Shape::Constant { .. }) {
                continue;
            }
            let (a, b) = s.support(range);
            // Two-sided kinds keep both edges; one-sided kinds (ramps, sigmoids) keep one, and
            // symmetric kinds (Gaussian, Bell, ...) the one farther from the peak.
            let left = (a - 2.0).abs() < 1e-2;
            let right = (b - 7.0).abs() < 1e-2;
            assert!(left || right, "{s:?}: support {a} {b}");
            let one_sided = [
                "Ramp", "Binary", "SShape", "ZShape", "Sigmoid", "Concave", "Gaussian", "Bell",
                "Cosine", "Spike",
            ];
            assert!(
                (left && right) || one_sided.contains(&s.kind()),
                "{s:?}: support {a} {b}"
            );
            assert!(b <= 10.0 && a >= 0.0);
            let (p, q) = s.core(range);
            let mid = 0.5 * (p + q);
            assert!(s.membership(mid) > 0.9, "{s:?} at {mid}");
            // Converting back to a triangle lands near the original.
            let t = s.with_kind("Triangle", range).unwrap();
            let Shape::Triangle { a, c, .. } = t else {
                unreachable!()
            };
            assert!(a >= 0.0 && c <= 10.0 && a < c, "{s:?} -> {t:?}");
        }
    }
}
