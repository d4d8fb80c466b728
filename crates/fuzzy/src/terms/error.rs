//! Why a term cannot be built, converted or placed in a range: one variant per rule a kind's
//! parameters break, carrying the kind and the offending values so a caller (the FLL and
//! `.fis` importers, the designer, the tuner) can say where without parsing a message.

use super::{KINDS, fmt_params};

/// Why [`Shape::from_kind`](super::Shape::from_kind), [`Shape::validate`](super::Shape::validate)
/// or [`Shape::with_kind`](super::Shape::with_kind) refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A kind name the engine does not know.
    #[error("unsupported term type '{kind}' (supported: {})", KINDS.join(", "))]
    UnknownKind {
        /// The name as given.
        kind: String,
    },
    /// fuzzylite's `Function`, which needs a formula parser.
    #[error(
        "term type 'Function' is not supported (no formula parser); use a Linear or Constant term, or a membership function"
    )]
    Function,
    /// The wrong number of parameters for the kind.
    #[error("{kind} takes {expected} parameters, got {actual}{}", trailing_height(*.expected, *.actual))]
    Arity {
        /// The kind's FLL name.
        kind: String,
        /// How many it takes.
        expected: usize,
        /// How many were given.
        actual: usize,
    },
    /// Discrete parameters that are not `x y` pairs.
    #[error(
        "Discrete takes pairs 'x y', got {actual} numbers (a trailing height parameter is not supported)"
    )]
    DiscreteNotPairs {
        /// How many numbers were given.
        actual: usize,
    },
    /// A NaN parameter.
    #[error("{kind} parameters must not be NaN")]
    NotANumber {
        /// The kind's FLL name.
        kind: &'static str,
    },
    /// A parameter that must be finite is not.
    #[error("{kind} {what} must be finite")]
    NotFinite {
        /// The kind's FLL name.
        kind: &'static str,
        /// Which parameter(s).
        what: &'static str,
    },
    /// A width or slope that must be positive and finite is not.
    #[error("{kind} {what} must be positive and finite, got {value}")]
    NotPositive {
        /// The kind's FLL name.
        kind: &'static str,
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A Gaussian's sigma is zero, negative or not finite.
    #[error("Gaussian sigma must be positive, got {sigma}")]
    GaussianSigma {
        /// The sigma given.
        sigma: f64,
    },
    /// A Bell's width is zero.
    #[error("Bell width must not be zero")]
    BellWidthZero,
    /// A triangle with `a = inf` or `c = -inf`.
    #[error("Triangle vertices out of order")]
    TriangleInfinite,
    /// Vertices not in non-decreasing order.
    #[error("{kind} vertices must be ordered{}, got {}", order_of(.kind), fmt_params(.params))]
    Unordered {
        /// The kind's FLL name.
        kind: &'static str,
        /// Its parameters.
        params: Vec<f64>,
    },
    /// Ordered vertices whose outer two coincide.
    #[error("{kind} has zero width ({})", fmt_params(.params))]
    ZeroWidth {
        /// The kind's FLL name.
        kind: &'static str,
        /// Its parameters.
        params: Vec<f64>,
    },
    /// A rectangle or S/Z shape whose start is not before its end.
    #[error("{kind} needs start < end, got {start} {end}")]
    StartNotBeforeEnd {
        /// The kind's FLL name.
        kind: &'static str,
        /// The start.
        start: f64,
        /// The end.
        end: f64,
    },
    /// Two parameters that must differ are equal (a ramp's start and end, a concave's
    /// inflection and end).
    #[error("{kind} needs {first} != {second}, got {a} {b}")]
    Coincide {
        /// The kind's FLL name.
        kind: &'static str,
        /// The first parameter's name.
        first: &'static str,
        /// The second parameter's name.
        second: &'static str,
        /// The first parameter's value.
        a: f64,
        /// The second's (equal to it).
        b: f64,
    },
    /// A binary whose direction is its start.
    #[error("Binary direction must differ from start (use inf or -inf), got {direction}")]
    BinaryDirection {
        /// The direction given.
        direction: f64,
    },
    /// A Discrete term without points.
    #[error("Discrete needs at least one point")]
    DiscreteEmpty,
    /// Discrete x values that do not increase.
    #[error("Discrete x values must be strictly increasing")]
    DiscreteUnsorted,
    /// Discrete y values outside `[0, 1]`.
    #[error("Discrete y values must lie in [0, 1]")]
    DiscreteHeight,
    /// A Discrete term that is zero at every point.
    #[error("Discrete term is zero everywhere")]
    DiscreteZero,
    /// A valid term that does not reach the variable's range.
    #[error("{kind} {} lies outside the range [{}, {}]", fmt_params(.params), .range.0, .range.1)]
    OutsideRange {
        /// The kind's FLL name.
        kind: &'static str,
        /// Its parameters.
        params: Vec<f64>,
        /// The variable's range.
        range: (f64, f64),
    },
    /// A range a term cannot be converted in.
    #[error("range must be finite with minimum < maximum, got {} {}", .range.0, .range.1)]
    BadRange {
        /// The range given.
        range: (f64, f64),
    },
    /// Conversion to `Linear`, which is a function of the inputs.
    #[error(
        "a Linear term depends on the engine's inputs; it cannot be made from a membership function"
    )]
    LinearFromMembership,
    /// Conversion to a kind that builds without parameters but has no conversion.
    #[error("cannot convert a term to '{kind}'")]
    CannotConvert {
        /// The kind asked for.
        kind: String,
    },
}

/// The hint for one parameter too many: fuzzylite's optional trailing height.
fn trailing_height(expected: usize, actual: usize) -> &'static str {
    if actual == expected + 1 {
        " (a trailing height parameter is not supported)"
    } else {
        ""
    }
}

/// The order rule spelled out for the kinds whose vertices have letters.
fn order_of(kind: &str) -> &'static str {
    match kind {
        "Triangle" => " a <= b <= c",
        "Trapezoid" => " a <= b <= c <= d",
        _ => "",
    }
}
