//! Fuzzy operators: the T-norms and S-norms this engine supports.

/// A T-norm, used for conjunction (`and`) and implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TNorm {
    /// `min(a, b)`.
    Minimum,
    /// `a * b`.
    AlgebraicProduct,
}

/// An S-norm, used for disjunction (`or`) and aggregation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SNorm {
    /// `max(a, b)`.
    Maximum,
    /// `a + b - a * b`.
    AlgebraicSum,
}

impl TNorm {
    /// Applies the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::AlgebraicProduct => a * b,
        }
    }

    /// The FLL class name.
    pub fn name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
        }
    }

    /// Parses an FLL class name (`none` is handled by the caller).
    pub fn from_name(s: &str) -> Option<TNorm> {
        match s {
            "Minimum" => Some(TNorm::Minimum),
            "AlgebraicProduct" => Some(TNorm::AlgebraicProduct),
            _ => None,
        }
    }
}

impl SNorm {
    /// Applies the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::AlgebraicSum => a + b - a * b,
        }
    }

    /// The FLL class name.
    pub fn name(self) -> &'static str {
        match self {
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
        }
    }

    /// Parses an FLL class name (`none` is handled by the caller).
    pub fn from_name(s: &str) -> Option<SNorm> {
        match s {
            "Maximum" => Some(SNorm::Maximum),
            "AlgebraicSum" => Some(SNorm::AlgebraicSum),
            _ => None,
        }
    }
}
