//! What a controller is made of: variables, defuzzifiers, the rule block's operators and the
//! parts the FLL and `.fis` importers collect, kept apart from how an engine runs them.

use super::super::ops::{SNorm, TNorm};
use super::super::terms::Term;

/// How an output's aggregated set is turned into a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Defuzzifier {
    /// Centre of area. `resolution` is only used when sampling (sampled or fuzzylite mode).
    Centroid {
        /// Number of midpoint samples in sampled mode.
        resolution: u32,
    },
    /// The x that splits the area in two halves.
    Bisector {
        /// Number of samples in sampled mode.
        resolution: u32,
    },
    /// Middle of the first plateau of maximum membership.
    MeanOfMaximum {
        /// Number of samples in sampled mode.
        resolution: u32,
    },
    /// The smallest x where the membership is maximal.
    SmallestOfMaximum {
        /// Number of samples in sampled mode.
        resolution: u32,
    },
    /// The largest x where the membership is maximal.
    LargestOfMaximum {
        /// Number of samples in sampled mode.
        resolution: u32,
    },
    /// Weighted average of `Constant` term values. With aggregation `Maximum` (or
    /// `AlgebraicSum`) the weights are the per-term aggregated activations (Wang's centre
    /// average, fuzzylite 8); with aggregation `none` they are the per-rule activations
    /// (fuzzylite 6). Terms are `Constant` or (Takagi–Sugeno) `Linear`.
    WeightedAverage,
    /// Weighted sum `sum w z` of `Constant` / `Linear` term values, weights as for
    /// [`Defuzzifier::WeightedAverage`].
    WeightedSum,
}

impl Defuzzifier {
    /// Sampling resolution, if this is an integral defuzzifier.
    pub fn resolution(&self) -> Option<u32> {
        match *self {
            Defuzzifier::Centroid { resolution }
            | Defuzzifier::Bisector { resolution }
            | Defuzzifier::MeanOfMaximum { resolution }
            | Defuzzifier::SmallestOfMaximum { resolution }
            | Defuzzifier::LargestOfMaximum { resolution } => Some(resolution),
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
        }
    }

    /// Whether this defuzzifier weighs term values (`Constant`, `Linear`) instead of
    /// integrating a fuzzy set.
    pub fn is_weighted(&self) -> bool {
        matches!(
            self,
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
        )
    }

    /// The FLL class name.
    pub fn name(&self) -> &'static str {
        match self {
            Defuzzifier::Centroid { .. } => "Centroid",
            Defuzzifier::Bisector { .. } => "Bisector",
            Defuzzifier::MeanOfMaximum { .. } => "MeanOfMaximum",
            Defuzzifier::SmallestOfMaximum { .. } => "SmallestOfMaximum",
            Defuzzifier::LargestOfMaximum { .. } => "LargestOfMaximum",
            Defuzzifier::WeightedAverage => "WeightedAverage",
            Defuzzifier::WeightedSum => "WeightedSum",
        }
    }
}

/// Whether integral defuzzifiers integrate exactly or sample like fuzzylite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integration {
    /// Exact integration (default): closed form for piecewise-linear terms under max
    /// aggregation, closed forms and adaptive Gauss–Kronrod quadrature (error below 1e-11 of
    /// the range) for centroid and bisector of every other output; the maximum-based
    /// defuzzifiers of every other output by the derivative search of `maximum.rs`.
    #[default]
    Exact,
    /// Always sample at the defuzzifier's resolution, midpoint rule, as fuzzylite 6 does.
    Sampled,
    /// fuzzylite 6 compatibility: sampled as [`Integration::Sampled`], and a rule fires only
    /// when its activation is at least fuzzylite's `1e-6` (below it fuzzylite counts it as
    /// zero); an output whose rules fired but whose set is zero gives what fuzzylite's
    /// defuzzifier gives (NaN for Centroid and Bisector) instead of the default. For
    /// checking a controller moved over from fuzzylite row for row against its outputs.
    Fuzzylite,
}

/// The read accessors both kinds of variable share (the fields they have in common), written
/// once; `$lock` documents what the range lock means for the kind.
macro_rules! variable_accessors {
    ($lock:literal) => {
        /// Name as used in rules.
        pub fn name(&self) -> &str {
            &self.name
        }
        /// `(minimum, maximum)`.
        pub fn range(&self) -> (f64, f64) {
            self.range
        }
        #[doc = $lock]
        pub fn lock_range(&self) -> bool {
            self.lock_range
        }
        /// The terms in declaration order.
        pub fn terms(&self) -> &[Term] {
            &self.terms
        }
    };
}

/// An input variable: a named range with terms.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    pub(crate) name: String,
    pub(crate) range: (f64, f64),
    pub(crate) lock_range: bool,
    pub(crate) terms: Vec<Term>,
}

impl InputVariable {
    /// Creates an input variable; validated when the engine is built.
    pub fn new(name: impl Into<String>, range: (f64, f64), terms: Vec<Term>) -> Self {
        InputVariable {
            name: name.into(),
            range,
            lock_range: false,
            terms,
        }
    }
    /// Sets `lock-range` (clamp inputs into the range before fuzzification).
    pub fn with_lock_range(mut self, lock: bool) -> Self {
        self.lock_range = lock;
        self
    }
    variable_accessors!("Whether inputs are clamped into the range.");
}

/// An output variable: range, terms, aggregation, defuzzifier and the no-rule-fired default.
#[derive(Debug, Clone)]
pub struct OutputVariable {
    pub(crate) name: String,
    pub(crate) range: (f64, f64),
    pub(crate) lock_range: bool,
    pub(crate) terms: Vec<Term>,
    pub(crate) aggregation: Option<SNorm>,
    pub(crate) defuzzifier: Defuzzifier,
    pub(crate) default: f64,
}

/// Equality treats two NaN defaults as equal (NaN is the usual "no default").
impl PartialEq for OutputVariable {
    fn eq(&self, o: &Self) -> bool {
        self.name == o.name
            && self.range == o.range
            && self.lock_range == o.lock_range
            && self.terms == o.terms
            && self.aggregation == o.aggregation
            && self.defuzzifier == o.defuzzifier
            && (self.default == o.default || (self.default.is_nan() && o.default.is_nan()))
    }
}

impl OutputVariable {
    /// Creates an output variable with default NaN and no range lock.
    pub fn new(
        name: impl Into<String>,
        range: (f64, f64),
        terms: Vec<Term>,
        aggregation: Option<SNorm>,
        defuzzifier: Defuzzifier,
    ) -> Self {
        OutputVariable {
            name: name.into(),
            range,
            lock_range: false,
            terms,
            aggregation,
            defuzzifier,
            default: f64::NAN,
        }
    }
    /// Sets the value written when no rule fires.
    pub fn with_default(mut self, default: f64) -> Self {
        self.default = default;
        self
    }
    /// Sets `lock-range` (clamp the defuzzified value into the range).
    pub fn with_lock_range(mut self, lock: bool) -> Self {
        self.lock_range = lock;
        self
    }
    variable_accessors!("Whether the value is clamped into the range.");
    /// Aggregation operator (`None` = FLL `none`).
    pub fn aggregation(&self) -> Option<SNorm> {
        self.aggregation
    }
    /// The defuzzifier.
    pub fn defuzzifier(&self) -> Defuzzifier {
        self.defuzzifier
    }
    /// Value reported when no rule fired (NaN unless declared).
    pub fn default_value(&self) -> f64 {
        self.default
    }
}

/// The rule block's operators.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Rule block name (may be empty).
    pub name: String,
    /// Operator for `and` (`None` = FLL `none`: rules may not use `and`).
    pub conjunction: Option<TNorm>,
    /// Operator for `or`.
    pub disjunction: Option<SNorm>,
    /// Implication for integral-defuzzified outputs.
    pub implication: Option<TNorm>,
}

/// Textual rules plus the other parts of an engine, as the FLL importer collects them.
#[derive(Debug, Clone)]
pub struct EngineParts {
    /// Engine name.
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// Input variables.
    pub inputs: Vec<InputVariable>,
    /// Output variables.
    pub outputs: Vec<OutputVariable>,
    /// Rule block operators.
    pub block: RuleBlock,
    /// Rule texts.
    pub rules: Vec<String>,
}
