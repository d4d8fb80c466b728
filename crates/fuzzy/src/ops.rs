//! Fuzzy operators: every fuzzylite 6 T-norm and S-norm, with fuzzylite's formulas (checked
//! against the fuzzylite 6 command line, `tests/fuzzy_parity.rs`).

/// fuzzylite's tolerance for the comparisons inside the drastic and nilpotent norms.
const MACHEPS: f64 = 1e-6;

#[inline]
fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS
}

/// A T-norm, used for conjunction (`and`) and implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TNorm {
    /// `min(a, b)`.
    Minimum,
    /// `a * b`.
    AlgebraicProduct,
    /// `max(0, a + b - 1)` (Łukasiewicz).
    BoundedDifference,
    /// `min(a, b)` if `max(a, b) = 1`, else 0.
    DrasticProduct,
    /// `a b / (2 - (a + b - a b))`.
    EinsteinProduct,
    /// `a b / (a + b - a b)` (0 when both are 0).
    HamacherProduct,
    /// `min(a, b)` if `a + b > 1`, else 0.
    NilpotentMinimum,
}

/// An S-norm, used for disjunction (`or`) and aggregation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SNorm {
    /// `max(a, b)`.
    Maximum,
    /// `a + b - a * b`.
    AlgebraicSum,
    /// `min(1, a + b)`.
    BoundedSum,
    /// `max(a, b)` if `min(a, b) = 0`, else 1.
    DrasticSum,
    /// `(a + b) / (1 + a b)`.
    EinsteinSum,
    /// `(a + b - 2 a b) / (1 - a b)` (1 when `a b = 1`).
    HamacherSum,
    /// `max(a, b)` if `a + b < 1`, else 1.
    NilpotentMaximum,
    /// `(a + b) / max(1, a + b)`, what fuzzylite 6.0 computes.
    NormalizedSum,
    /// `a + b`.
    UnboundedSum,
}

/// Every T-norm, in FLL spelling order of the docs.
pub const TNORMS: [TNorm; 7] = [
    TNorm::AlgebraicProduct,
    TNorm::BoundedDifference,
    TNorm::DrasticProduct,
    TNorm::EinsteinProduct,
    TNorm::HamacherProduct,
    TNorm::Minimum,
    TNorm::NilpotentMinimum,
];

/// Every S-norm.
pub const SNORMS: [SNorm; 9] = [
    SNorm::AlgebraicSum,
    SNorm::BoundedSum,
    SNorm::DrasticSum,
    SNorm::EinsteinSum,
    SNorm::HamacherSum,
    SNorm::Maximum,
    SNorm::NilpotentMaximum,
    SNorm::NormalizedSum,
    SNorm::UnboundedSum,
];

impl TNorm {
    /// Applies the norm. The two norms of the bundled controllers are inlined; the others
    /// live in a separate function so that the hot loops stay as small as they were.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            other => other.compute_other(a, b),
        }
    }

    #[inline(never)]
    fn compute_other(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::DrasticProduct => {
                if is_eq(a.max(b), 1.0) {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                let d = a + b - a * b;
                if d == 0.0 { 0.0 } else { (a * b) / d }
            }
            TNorm::NilpotentMinimum => {
                let s = a + b;
                if s > 1.0 && !is_eq(s, 1.0) {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }

    /// The FLL class name.
    pub fn name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
            TNorm::BoundedDifference => "BoundedDifference",
            TNorm::DrasticProduct => "DrasticProduct",
            TNorm::EinsteinProduct => "EinsteinProduct",
            TNorm::HamacherProduct => "HamacherProduct",
            TNorm::NilpotentMinimum => "NilpotentMinimum",
        }
    }

    /// Parses an FLL class name (`none` is handled by the caller).
    pub fn from_name(s: &str) -> Option<TNorm> {
        TNORMS.into_iter().find(|n| n.name() == s)
    }
}

impl SNorm {
    /// Applies the norm (the two common ones inlined, as for [`TNorm::compute`]).
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            other => other.compute_other(a, b),
        }
    }

    #[inline(never)]
    fn compute_other(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if is_eq(a.min(b), 0.0) {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                let p = a * b;
                if p == 1.0 {
                    1.0
                } else {
                    (a + b - 2.0 * p) / (1.0 - p)
                }
            }
            SNorm::NilpotentMaximum => {
                let s = a + b;
                if s < 1.0 && !is_eq(s, 1.0) {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / (a + b).max(1.0),
            SNorm::UnboundedSum => a + b,
        }
    }

    /// The FLL class name.
    pub fn name(self) -> &'static str {
        match self {
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
            SNorm::BoundedSum => "BoundedSum",
            SNorm::DrasticSum => "DrasticSum",
            SNorm::EinsteinSum => "EinsteinSum",
            SNorm::HamacherSum => "HamacherSum",
            SNorm::NilpotentMaximum => "NilpotentMaximum",
            SNorm::NormalizedSum => "NormalizedSum",
            SNorm::UnboundedSum => "UnboundedSum",
        }
    }

    /// Parses an FLL class name (`none` is handled by the caller).
    pub fn from_name(s: &str) -> Option<SNorm> {
        SNORMS.into_iter().find(|n| n.name() == s)
    }
}
