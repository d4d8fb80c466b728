//! The engine: immutable controller definition, allocation-free evaluation, explanation.

use super::fixed_rule::FixedRule;
use super::integrate::{self, ExactBuf, SampledKind};
use super::maximum::MaxKind;
use super::ops::{SNorm, TNorm};
use super::program::{Literal, Program};
use super::quadrature::{OutputSet, QuadBuf};
use super::rule::{Names, Rule, RuleError, literal_value, parse_rule};
use super::terms::{Segment, Shape, Term, segments};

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

/// The smallest activation fuzzylite 6 fires a rule with: `Op::isGt(a, 0)` is false below
/// `1e-6`.
const FUZZYLITE_FLOOR: f64 = 1e-6;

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

/// Why an engine definition was rejected. Indices point into the definition so the FLL
/// importer can report the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// An invalid variable name, range or property.
    #[error("variable '{name}': {message}")]
    Variable {
        /// Whether it is an output.
        output: bool,
        /// Index in inputs or outputs.
        index: usize,
        /// Variable name.
        name: String,
        /// Reason.
        message: String,
    },
    /// An invalid term.
    #[error("term '{term}' of '{variable}': {message}")]
    Term {
        /// Whether the variable is an output.
        output: bool,
        /// Variable index.
        index: usize,
        /// Term index.
        term_index: usize,
        /// Variable name.
        variable: String,
        /// Term name.
        term: String,
        /// Reason.
        message: String,
    },
    /// A rule that does not parse or cannot be evaluated with the block's operators.
    #[error("rule {index}: {error}")]
    Rule {
        /// Rule index.
        index: usize,
        /// The parse error, pointing at the word.
        error: RuleError,
    },
    /// Missing rule block operator or other whole-engine problem.
    #[error("{0}")]
    Engine(String),
    /// An index passed to an editing method is out of bounds.
    #[error("no such variable or term: {0}")]
    NoSuch(String),
}

/// What an output evaluation produced; `evaluate` stores one per output in the scratch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// At least one rule fired and the set was defuzzified.
    Defuzzified,
    /// No rule with this output in its consequent fired: the output's default was written.
    NoRuleFired,
    /// Rules fired but the aggregated set has zero area / zero weight within the range:
    /// the default was written (fuzzylite would report NaN).
    EmptySet,
}

/// Reusable evaluation buffers sized for one engine, so `evaluate` allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    memb: Vec<f64>,
    nan_input: Vec<bool>,
    act: Vec<f64>,
    node_vals: Vec<f64>,
    term_act: Vec<f64>,
    wa_num: Vec<f64>,
    wa_den: Vec<f64>,
    outcomes: Vec<Outcome>,
    exact: ExactBuf,
    xs: Vec<f64>,
    term_z: Vec<f64>,
    quad: QuadBuf,
}

impl Scratch {
    /// Outcome of each output from the last `evaluate`, in engine output order.
    pub fn outcomes(&self) -> &[Outcome] {
        &self.outcomes
    }
    /// Rule activations (weight included) from the last `evaluate`.
    pub fn activations(&self) -> &[f64] {
        &self.act
    }
}

/// A complete controller. Immutable: editing builds a new engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    pub(crate) name: String,
    pub(crate) description: String,
    pub(crate) inputs: Vec<InputVariable>,
    pub(crate) outputs: Vec<OutputVariable>,
    pub(crate) block: RuleBlock,
    pub(crate) rules: Vec<Rule>,
    pub(crate) integration: Integration,
    in_off: Vec<usize>,
    out_off: Vec<usize>,
    segs: Vec<Option<Vec<Segment>>>,
    out_rules: Vec<Vec<usize>>,
    pieces_cap: usize,
    pl_ok: Vec<bool>,
    has_linear: bool,
    sizes: [usize; 3],
    program: Program,
    /// Per output, the quadrature rule fixed at build time where its set allows one.
    fixed: Vec<Option<FixedRule>>,
}

/// The value of a conjunction chain, folded left as the tree would be, stopping at the first
/// zero: the activation is clamped at zero, so the rest cannot change it.
#[inline]
fn chain_value(
    lits: &[Literal],
    memb: &[f64],
    nan_input: &[bool],
    conj: impl Fn(f64, f64) -> f64,
) -> f64 {
    let mut acc = 0.0;
    for (i, l) in lits.iter().enumerate() {
        let v = if l.hedged {
            literal_value(memb, l.memb, l.hedges, nan_input[l.input])
        } else {
            let m = memb[l.memb];
            if !l.negated {
                m
            } else if nan_input[l.input] {
                0.0
            } else {
                1.0 - m
            }
        };
        acc = if i == 0 { v } else { conj(acc, v) };
        if acc == 0.0 {
            return 0.0;
        }
    }
    acc
}

/// Checks `[A-Za-z_][A-Za-z0-9_]*`.
pub fn valid_name(s: &str) -> bool {
    let mut ch = s.chars();
    matches!(ch.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && ch.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Names, ranges and term shapes of every variable, inputs first: an engine whose variables a
/// rule cannot name unambiguously, or whose terms do not fit their range, is refused here with
/// the variable and term it is about.
fn check_variables(
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<(), EngineError> {
    let mut seen: Vec<&str> = Vec::new();
    let all = inputs
        .iter()
        .map(|v| (false, &v.name, v.range, &v.terms))
        .chain(outputs.iter().map(|v| (true, &v.name, v.range, &v.terms)));
    let mut counts = [0usize; 2];
    for (output, vname, range, terms) in all {
        let index = counts[usize::from(output)];
        counts[usize::from(output)] += 1;
        let verr = |message: String| EngineError::Variable {
            output,
            index,
            name: vname.clone(),
            message,
        };
        if !valid_name(vname) {
            return Err(verr("name must match [A-Za-z_][A-Za-z0-9_]*".into()));
        }
        if seen.contains(&vname.as_str()) {
            return Err(verr("duplicate variable name".into()));
        }
        seen.push(vname);
        if !(range.0.is_finite() && range.1.is_finite() && range.0 < range.1) {
            return Err(verr(format!(
                "range must be finite with minimum < maximum, got {} {}",
                range.0, range.1
            )));
        }
        for (ti, t) in terms.iter().enumerate() {
            let terr = |message: String| EngineError::Term {
                output,
                index,
                term_index: ti,
                variable: vname.clone(),
                term: t.name.clone(),
                message,
            };
            if !valid_name(&t.name) {
                return Err(terr("name must match [A-Za-z_][A-Za-z0-9_]*".into()));
            }
            if terms[..ti].iter().any(|o| o.name == t.name) {
                return Err(terr("duplicate term name".into()));
            }
            t.shape.validate(range).map_err(terr)?;
        }
    }
    Ok(())
}

/// Whether each output's terms and operators suit its defuzzifier: weighted outputs take
/// Constant or Linear terms, integral ones need an aggregation and an implication and take
/// neither.
fn check_outputs(
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
    block: &RuleBlock,
) -> Result<(), EngineError> {
    for (index, o) in outputs.iter().enumerate() {
        let oerr = |message: &str| EngineError::Variable {
            output: true,
            index,
            name: o.name.clone(),
            message: message.into(),
        };
        if o.terms.is_empty() {
            return Err(oerr("an output needs at least one term"));
        }
        match o.defuzzifier {
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
                check_weighted_terms(inputs.len(), index, o)?;
            }
            d => {
                if o.aggregation.is_none() {
                    return Err(oerr("integral defuzzifiers need an aggregation (not none)"));
                }
                if block.implication.is_none() {
                    return Err(oerr(
                        "integral defuzzifiers need the rule block's implication",
                    ));
                }
                if d.resolution().is_some_and(|r| r == 0) {
                    return Err(oerr("defuzzifier resolution must be positive"));
                }
                if o.terms
                    .iter()
                    .any(|t| matches!(t.shape, Shape::Constant { .. } | Shape::Linear { .. }))
                {
                    return Err(oerr(
                        "Constant and Linear terms are only allowed with WeightedAverage or WeightedSum outputs",
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The terms of a Takagi–Sugeno output (the `index`-th): constants, or linear functions with one
/// coefficient per input (`input_count`) and an optional constant.
fn check_weighted_terms(
    input_count: usize,
    index: usize,
    o: &OutputVariable,
) -> Result<(), EngineError> {
    for (ti, t) in o.terms.iter().enumerate() {
        let terr = |message: String| EngineError::Term {
            output: true,
            index,
            term_index: ti,
            variable: o.name.clone(),
            term: t.name.clone(),
            message,
        };
        match &t.shape {
            Shape::Constant { .. } => {}
            Shape::Linear { coefficients } => {
                let n = input_count;
                if coefficients.len() != n && coefficients.len() != n + 1 {
                    return Err(terr(format!(
                        "Linear needs one coefficient per input ({n}) and optionally a constant, got {}",
                        coefficients.len()
                    )));
                }
            }
            _ => {
                return Err(terr(format!(
                    "{} outputs need Constant or Linear terms",
                    o.defuzzifier.name()
                )));
            }
        }
    }
    Ok(())
}

/// Linear terms are functions of the inputs, so no input can have one.
fn check_input_terms(inputs: &[InputVariable]) -> Result<(), EngineError> {
    for (index, v) in inputs.iter().enumerate() {
        if let Some((ti, t)) = v
            .terms
            .iter()
            .enumerate()
            .find(|(_, t)| matches!(t.shape, Shape::Linear { .. }))
        {
            return Err(EngineError::Term {
                output: false,
                index,
                term_index: ti,
                variable: v.name.clone(),
                term: t.name.clone(),
                message: "Linear terms belong to Takagi-Sugeno outputs, not inputs".into(),
            });
        }
    }
    Ok(())
}

/// A rule that says `and` or `or` needs the rule block's norm for it; the error points at the
/// word in the rule's text.
fn check_rule_operators(rules: &[Rule], block: &RuleBlock) -> Result<(), EngineError> {
    for (index, r) in rules.iter().enumerate() {
        let (and, or) = r.uses();
        let bad = if and && block.conjunction.is_none() {
            Some(("and", "conjunction"))
        } else if or && block.disjunction.is_none() {
            Some(("or", "disjunction"))
        } else {
            None
        };
        if let Some((word, op)) = bad {
            let column = r.text.find(&format!(" {word} ")).map_or(1, |b| b + 2);
            return Err(EngineError::Rule {
                index,
                error: RuleError {
                    word: word.into(),
                    column,
                    message: format!("rule uses '{word}' but the rule block's {op} is none"),
                },
            });
        }
    }
    Ok(())
}

/// Where each variable's terms sit in the flat per-term arrays of a [`Scratch`], with the output
/// terms' piecewise-linear segments and the room the exact envelope may need: computed once so
/// that an evaluation allocates nothing.
struct Layout {
    in_off: Vec<usize>,
    out_off: Vec<usize>,
    segs: Vec<Option<Vec<Segment>>>,
    pieces_cap: usize,
}

impl Layout {
    fn new(inputs: &[InputVariable], outputs: &[OutputVariable]) -> Self {
        let mut in_off = Vec::with_capacity(inputs.len());
        let mut n = 0;
        for v in inputs {
            in_off.push(n);
            n += v.terms.len();
        }
        let mut out_off = Vec::with_capacity(outputs.len());
        let mut segs = Vec::new();
        let mut pieces_cap = 0;
        let mut m = 0;
        for v in outputs {
            out_off.push(m);
            m += v.terms.len();
            let mut cap = 0;
            for t in &v.terms {
                let s = segments(&t.shape, v.range.0, v.range.1);
                cap += s.as_ref().map_or(0, Vec::len) * 2 + 2;
                segs.push(s);
            }
            pieces_cap = pieces_cap.max(cap * (v.terms.len() + 1));
        }
        Self {
            in_off,
            out_off,
            segs,
            pieces_cap,
        }
    }
}

/// For each output, the rules that conclude on it (each once, in rule order): what an
/// explanation of one output lists.
fn rules_per_output(rules: &[Rule], output_count: usize) -> Vec<Vec<usize>> {
    let mut out_rules = vec![Vec::new(); output_count];
    for (ri, r) in rules.iter().enumerate() {
        for c in &r.consequents {
            if !out_rules[c.output].contains(&ri) {
                out_rules[c.output].push(ri);
            }
        }
    }
    out_rules
}

/// Which outputs the exact envelope integrates: maximum aggregation of clipped or scaled
/// piecewise-linear terms under an integral defuzzifier.
fn piecewise_linear_outputs(
    outputs: &[OutputVariable],
    block: &RuleBlock,
    layout: &Layout,
) -> Vec<bool> {
    let clip_or_scale = matches!(
        block.implication,
        Some(TNorm::Minimum | TNorm::AlgebraicProduct)
    );
    outputs
        .iter()
        .enumerate()
        .map(|(o, v)| {
            v.aggregation == Some(SNorm::Maximum)
                && clip_or_scale
                && !v.defuzzifier.is_weighted()
                && (0..v.terms.len()).all(|t| layout.segs[layout.out_off[o] + t].is_some())
        })
        .collect()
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

impl Engine {
    /// Validates and builds an engine from parts with textual rules.
    pub fn build(parts: EngineParts) -> Result<Engine, EngineError> {
        let EngineParts {
            name,
            description,
            inputs,
            outputs,
            block,
            rules,
        } = parts;
        let names_in: Vec<(&str, &[Term])> = inputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect();
        let names_out: Vec<(&str, &[Term])> = outputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect();
        let names = Names {
            inputs: &names_in,
            outputs: &names_out,
        };
        let mut parsed = Vec::with_capacity(rules.len());
        for (index, text) in rules.iter().enumerate() {
            let r = parse_rule(text, &names).map_err(|error| EngineError::Rule { index, error })?;
            parsed.push(r);
        }
        drop(names_in);
        drop(names_out);
        Engine::assemble(
            name,
            description,
            inputs,
            outputs,
            block,
            parsed,
            Integration::Exact,
        )
    }

    fn assemble(
        name: String,
        description: String,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        block: RuleBlock,
        rules: Vec<Rule>,
        integration: Integration,
    ) -> Result<Engine, EngineError> {
        check_variables(&inputs, &outputs)?;
        check_outputs(&inputs, &outputs, &block)?;
        check_input_terms(&inputs)?;
        check_rule_operators(&rules, &block)?;
        let layout = Layout::new(&inputs, &outputs);
        let out_rules = rules_per_output(&rules, outputs.len());
        let pl_ok = piecewise_linear_outputs(&outputs, &block, &layout);
        let has_linear = outputs.iter().any(|v| {
            v.terms
                .iter()
                .any(|t| matches!(t.shape, Shape::Linear { .. }))
        });
        let mut e = Engine {
            name,
            description,
            inputs,
            outputs,
            block,
            rules,
            integration,
            in_off: layout.in_off,
            out_off: layout.out_off,
            segs: layout.segs,
            out_rules,
            pieces_cap: layout.pieces_cap,
            pl_ok,
            has_linear,
            sizes: [0; 3],
            program: Program::default(),
            fixed: Vec::new(),
        };
        e.fixed = FixedRule::for_outputs(&e.outputs, e.block.implication);
        e.sizes = [
            e.inputs.iter().map(|v| v.terms.len()).sum(),
            e.outputs.iter().map(|v| v.terms.len()).sum(),
            e.rules.iter().map(|r| r.nodes.len()).max().unwrap_or(0),
        ];
        let outputs: Vec<_> = e
            .outputs
            .iter()
            .map(|v| {
                (
                    v.aggregation,
                    v.terms.iter().map(|t| t.shape.clone()).collect(),
                )
            })
            .collect();
        e.program = Program::compile(&e.rules, &e.in_off, &e.out_off, &outputs, e.sizes[0]);
        e.rerender();
        Ok(e)
    }

    fn rerender(&mut self) {
        let ni: Vec<(&str, &[Term])> = self
            .inputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect();
        let no: Vec<(&str, &[Term])> = self
            .outputs
            .iter()
            .map(|v| (v.name.as_str(), v.terms.as_slice()))
            .collect();
        let texts: Vec<String> = self.rules.iter().map(|r| r.render(&ni, &no)).collect();
        drop(ni);
        drop(no);
        for (r, t) in self.rules.iter_mut().zip(texts) {
            r.text = t;
        }
    }

    /// Engine name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Free-text description (FLL `description:`).
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Index of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }
    /// Index of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }
    /// Inputs in evaluation order.
    pub fn inputs(&self) -> &[InputVariable] {
        &self.inputs
    }
    /// Outputs in evaluation order.
    pub fn outputs(&self) -> &[OutputVariable] {
        &self.outputs
    }
    /// The rules.
    pub fn rules(&self) -> &[Rule] {
        &self.rules
    }
    /// The rule block's operators.
    pub fn rule_block(&self) -> &RuleBlock {
        &self.block
    }
    /// Exact or sampled integration.
    pub fn integration(&self) -> Integration {
        self.integration
    }

    /// A copy of this engine that integrates as `integration` says (FLL does not store this).
    pub fn with_integration(&self, integration: Integration) -> Engine {
        let mut e = self.clone();
        e.integration = integration;
        e
    }

    /// A copy with term `term_idx` of variable `var` (input or output name) replaced.
    /// Validates the new term against the range; rule texts follow a renamed term.
    pub fn with_term(&self, var: &str, term_idx: usize, term: Term) -> Result<Engine, EngineError> {
        let mut inputs = self.inputs.clone();
        let mut outputs = self.outputs.clone();
        let slot = if let Some(i) = self.input_index(var) {
            inputs[i].terms.get_mut(term_idx)
        } else if let Some(o) = self.output_index(var) {
            outputs[o].terms.get_mut(term_idx)
        } else {
            None
        };
        match slot {
            Some(s) => *s = term,
            None => return Err(EngineError::NoSuch(format!("{var} term {term_idx}"))),
        }
        Engine::assemble(
            self.name.clone(),
            self.description.clone(),
            inputs,
            outputs,
            self.block.clone(),
            self.rules.clone(),
            self.integration,
        )
    }

    /// Buffers sized for this engine; reuse one per thread across `evaluate` calls.
    pub fn scratch(&self) -> Scratch {
        let n_memb = self.inputs.iter().map(|v| v.terms.len()).sum();
        let n_out_terms: usize = self.outputs.iter().map(|v| v.terms.len()).sum();
        let max_terms = self
            .outputs
            .iter()
            .map(|v| v.terms.len())
            .max()
            .unwrap_or(0);
        Scratch {
            memb: vec![0.0; n_memb],
            nan_input: vec![false; self.inputs.len()],
            act: vec![0.0; self.rules.len()],
            node_vals: vec![0.0; self.rules.iter().map(|r| r.nodes.len()).max().unwrap_or(0)],
            term_act: vec![0.0; n_out_terms],
            wa_num: vec![0.0; self.outputs.len()],
            wa_den: vec![0.0; self.outputs.len()],
            outcomes: vec![Outcome::NoRuleFired; self.outputs.len()],
            xs: vec![0.0; self.inputs.len()],
            term_z: vec![0.0; n_out_terms],
            quad: self.quad_buf(),
            exact: ExactBuf {
                knots: Vec::with_capacity(self.pieces_cap),
                lines: Vec::with_capacity(max_terms),
                cursors: Vec::with_capacity(max_terms),
                active: Vec::with_capacity(max_terms),
                pieces: Vec::with_capacity(self.pieces_cap),
            },
        }
    }

    /// Quadrature buffers large enough for the biggest output of this engine.
    fn quad_buf(&self) -> QuadBuf {
        let mut contribs = 0;
        let mut knots = 2;
        for (o, v) in self.outputs.iter().enumerate() {
            let per_rule: usize = self.out_rules[o]
                .iter()
                .map(|&r| self.rules[r].consequents.len())
                .sum();
            let c = per_rule.max(v.terms.len());
            let per_term = v
                .terms
                .iter()
                .map(|t| 2 * (t.shape.params().len() + 6) + 34)
                .max()
                .unwrap_or(0);
            contribs = contribs.max(c);
            knots = knots.max(2 + c * per_term);
        }
        let maximum_based = self.outputs.iter().any(|v| {
            matches!(
                v.defuzzifier,
                Defuzzifier::MeanOfMaximum { .. }
                    | Defuzzifier::SmallestOfMaximum { .. }
                    | Defuzzifier::LargestOfMaximum { .. }
            )
        });
        QuadBuf::with_capacity(contribs, knots, maximum_based)
    }

    fn fit(&self, s: &mut Scratch) {
        let [n_memb, n_out_terms, max_nodes] = self.sizes;
        if s.memb.len() != n_memb
            || s.act.len() != self.rules.len()
            || s.term_act.len() != n_out_terms
            || s.outcomes.len() != self.outputs.len()
            || s.wa_num.len() != self.outputs.len()
            || s.wa_den.len() != self.outputs.len()
            || s.nan_input.len() != self.inputs.len()
            || s.xs.len() != self.inputs.len()
            || s.term_z.len() != n_out_terms
            || s.node_vals.len() < max_nodes
        {
            *s = self.scratch();
        }
    }

    /// Fuzzifies and fires the rules into the scratch (memberships, activations, per-term
    /// aggregated activations, per-rule weighted sums).
    fn fire(&self, inputs: &[f64], s: &mut Scratch) {
        for (i, v) in self.inputs.iter().enumerate() {
            let mut x = inputs.get(i).copied().unwrap_or(f64::NAN);
            if v.lock_range && !x.is_nan() {
                x = x.clamp(v.range.0, v.range.1);
            }
            s.nan_input[i] = x.is_nan();
            let off = self.in_off[i];
            for (t, term) in v.terms.iter().enumerate() {
                s.memb[off + t] = term.shape.membership(x);
            }
        }
        let conj = self.block.conjunction.unwrap_or(TNorm::Minimum);
        let disj = self.block.disjunction.unwrap_or(SNorm::Maximum);
        s.term_act.iter_mut().for_each(|v| *v = 0.0);
        s.wa_num.iter_mut().for_each(|v| *v = 0.0);
        s.wa_den.iter_mut().for_each(|v| *v = 0.0);
        if self.has_linear {
            self.linear_values(inputs, s);
        }
        // The conjunction is fixed per engine: the chains get it as a closure, so the hot
        // loop carries no dispatch on the norm (same arithmetic, so the same bits).
        match conj {
            TNorm::Minimum => self.fire_rules(s, conj, disj, f64::min),
            TNorm::AlgebraicProduct => self.fire_rules(s, conj, disj, |a, b| a * b),
            other => self.fire_rules(s, conj, disj, move |a, b| other.compute(a, b)),
        }
    }

    /// The rule loop of [`Engine::fire`], for one conjunction `and`.
    #[inline(always)]
    fn fire_rules(
        &self,
        s: &mut Scratch,
        conj: TNorm,
        disj: SNorm,
        and: impl Fn(f64, f64) -> f64 + Copy,
    ) {
        let p = &self.program;
        // Activations at or below `floor` do not fire: 0 unless fuzzylite's floor is asked for.
        let floor = if self.integration == Integration::Fuzzylite {
            f64::from_bits(FUZZYLITE_FLOOR.to_bits() - 1)
        } else {
            0.0
        };
        for (ri, rp) in p.rules.iter().enumerate() {
            let antecedent = match &rp.chain {
                Some(lits) => chain_value(&p.literals[lits.clone()], &s.memb, &s.nan_input, and),
                None => self.rules[ri].antecedent(
                    &mut s.node_vals,
                    &s.memb,
                    &self.in_off,
                    &s.nan_input,
                    conj,
                    disj,
                ),
            };
            let a = rp.weight * antecedent;
            let a = if a > floor { a } else { 0.0 };
            s.act[ri] = a;
            if a <= 0.0 {
                continue;
            }
            for t in &p.targets[rp.targets.clone()] {
                s.term_act[t.term_act] = t.aggregation.compute(s.term_act[t.term_act], a);
                if let Some(value) = t.constant {
                    s.wa_num[t.output] += a * value;
                    s.wa_den[t.output] += a;
                } else if t.linear {
                    s.wa_num[t.output] += a * s.term_z[t.term_act];
                    s.wa_den[t.output] += a;
                }
            }
        }
    }

    /// Evaluates the controller: `inputs` in engine input order, `outputs` written in engine
    /// output order. Allocates nothing once `scratch` fits this engine (a scratch made for
    /// another engine is resized). Missing inputs count as NaN; extra outputs are untouched.
    /// Per-output outcomes are in `scratch.outcomes()`.
    pub fn evaluate(&self, inputs: &[f64], outputs: &mut [f64], scratch: &mut Scratch) {
        self.fit(scratch);
        self.fire(inputs, scratch);
        for o in 0..self.outputs.len() {
            let (value, outcome) = self.defuzzify(o, scratch);
            scratch.outcomes[o] = outcome;
            if let Some(slot) = outputs.get_mut(o) {
                *slot = value;
            }
        }
    }

    /// Whether output `o` is integrated exactly under the current settings.
    pub fn is_exact(&self, o: usize) -> bool {
        self.integration == Integration::Exact && self.pl_ok.get(o).copied().unwrap_or(false)
    }

    /// Takagi–Sugeno values of the `Linear` output terms for the current inputs (fuzzylite's
    /// order of operations: the products in input order, then the constant).
    fn linear_values(&self, inputs: &[f64], s: &mut Scratch) {
        let n = self.inputs.len();
        for (i, v) in self.inputs.iter().enumerate() {
            let mut x = inputs.get(i).copied().unwrap_or(f64::NAN);
            if v.lock_range && !x.is_nan() {
                x = x.clamp(v.range.0, v.range.1);
            }
            s.xs[i] = x;
        }
        for (o, v) in self.outputs.iter().enumerate() {
            for (t, term) in v.terms.iter().enumerate() {
                if let Shape::Linear { coefficients } = &term.shape {
                    let mut z = 0.0;
                    for (c, x) in coefficients.iter().zip(&s.xs) {
                        z += c * x;
                    }
                    if coefficients.len() > n {
                        z += coefficients[n];
                    }
                    s.term_z[self.out_off[o] + t] = z;
                }
            }
        }
    }

    fn defuzzify(&self, o: usize, s: &mut Scratch) -> (f64, Outcome) {
        let v = &self.outputs[o];
        let off = self.out_off[o];
        let n = v.terms.len();
        let fired = s.term_act[off..off + n].iter().any(|&h| h > 0.0);
        if !fired {
            return (v.default, Outcome::NoRuleFired);
        }
        let (lo, hi) = v.range;
        let implication = self.block.implication.unwrap_or(TNorm::Minimum);
        let result = match v.defuzzifier {
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
                let sum_only = v.defuzzifier == Defuzzifier::WeightedSum;
                let (num, den) = match v.aggregation {
                    None => (s.wa_num[o], s.wa_den[o]),
                    Some(_) => {
                        let (mut num, mut den) = (0.0, 0.0);
                        for (t, term) in v.terms.iter().enumerate() {
                            let h = s.term_act[off + t];
                            if h > 0.0 {
                                let z = match term.shape {
                                    Shape::Constant { value } => value,
                                    Shape::Linear { .. } => s.term_z[off + t],
                                    _ => continue,
                                };
                                num += h * z;
                                den += h;
                            }
                        }
                        (num, den)
                    }
                };
                if sum_only {
                    (den > 0.0).then_some(num)
                } else {
                    (den > 0.0).then(|| num / den)
                }
            }
            d => {
                s.exact.active.clear();
                for t in 0..n {
                    let h = s.term_act[off + t];
                    if h > 0.0 {
                        s.exact.active.push((t, h));
                    }
                }
                let agg = v.aggregation.unwrap_or(SNorm::Maximum);
                if self.is_exact(o) {
                    integrate::envelope(
                        &self.segs[off..off + n],
                        implication,
                        lo,
                        hi,
                        &mut s.exact,
                    );
                    let p = &s.exact.pieces;
                    match d {
                        Defuzzifier::Centroid { .. } => integrate::centroid(p),
                        Defuzzifier::Bisector { .. } => integrate::bisector(p),
                        Defuzzifier::SmallestOfMaximum { .. } => integrate::smallest_of_maximum(p),
                        Defuzzifier::LargestOfMaximum { .. } => integrate::largest_of_maximum(p),
                        _ => integrate::mean_of_maximum(p),
                    }
                } else if self.is_quadrature(o) || self.integration == Integration::Exact {
                    let q = &mut s.quad;
                    q.contribs.clear();
                    if agg == SNorm::Maximum {
                        q.contribs.extend_from_slice(&s.exact.active);
                    } else {
                        for &ri in &self.out_rules[o] {
                            let a = s.act[ri];
                            if a > 0.0 {
                                for c in &self.rules[ri].consequents {
                                    if c.output == o {
                                        q.contribs.push((c.term, a));
                                    }
                                }
                            }
                        }
                    }
                    let set = OutputSet {
                        terms: &v.terms,
                        implication,
                        aggregation: agg,
                        lo,
                        hi,
                    };
                    match d {
                        Defuzzifier::Centroid { .. } => set.centroid(q, self.fixed[o].as_ref()),
                        Defuzzifier::Bisector { .. } => set.bisector(q, self.fixed[o].as_ref()),
                        Defuzzifier::SmallestOfMaximum { .. } => set.maximum(q, MaxKind::Smallest),
                        Defuzzifier::LargestOfMaximum { .. } => set.maximum(q, MaxKind::Largest),
                        _ => set.maximum(q, MaxKind::Mean),
                    }
                } else {
                    let kind = match d {
                        Defuzzifier::Centroid { .. } => SampledKind::Centroid,
                        Defuzzifier::Bisector { .. } => SampledKind::Bisector,
                        Defuzzifier::SmallestOfMaximum { .. } => SampledKind::SmallestOfMaximum,
                        Defuzzifier::LargestOfMaximum { .. } => SampledKind::LargestOfMaximum,
                        _ => SampledKind::MeanOfMaximum,
                    };
                    let res = d.resolution().unwrap_or(1000);
                    let value = if agg == SNorm::Maximum {
                        let active = &s.exact.active;
                        integrate::sampled(kind, lo, hi, res, |x| {
                            let mut mu: f64 = 0.0;
                            for &(t, h) in active {
                                mu = mu.max(implication.compute(v.terms[t].shape.membership(x), h));
                            }
                            mu
                        })
                    } else {
                        let act = &s.act;
                        integrate::sampled(kind, lo, hi, res, |x| {
                            self.per_rule_membership(o, act, x)
                        })
                    };
                    if self.integration == Integration::Fuzzylite {
                        value.or_else(|| Some(integrate::sampled_of_zero(kind, lo, hi, res)))
                    } else {
                        value
                    }
                }
            }
        };
        match result {
            Some(mut value) if value.is_finite() => {
                if v.lock_range {
                    value = value.clamp(lo, hi);
                }
                (value, Outcome::Defuzzified)
            }
            // fuzzylite writes what its defuzzifier gives, NaN included.
            Some(value) if self.integration == Integration::Fuzzylite => (value, Outcome::EmptySet),
            _ => (v.default, Outcome::EmptySet),
        }
    }

    /// Whether output `o` is integrated by the quadrature of `quadrature.rs` (centroid or
    /// bisector of a set that is not piecewise linear under max, in exact mode).
    pub fn is_quadrature(&self, o: usize) -> bool {
        self.integration == Integration::Exact
            && !self.pl_ok.get(o).copied().unwrap_or(true)
            && self.outputs.get(o).is_some_and(|v| {
                matches!(
                    v.defuzzifier,
                    Defuzzifier::Centroid { .. } | Defuzzifier::Bisector { .. }
                )
            })
    }

    /// Aggregated membership of output `o` at `x`, one contribution per fired rule (as
    /// fuzzylite does); needed for non-idempotent aggregation such as AlgebraicSum.
    fn per_rule_membership(&self, o: usize, act: &[f64], x: f64) -> f64 {
        let v = &self.outputs[o];
        let agg = v.aggregation.unwrap_or(SNorm::Maximum);
        let imp = self.block.implication.unwrap_or(TNorm::Minimum);
        let mut mu = 0.0;
        for &ri in &self.out_rules[o] {
            let a = act[ri];
            if a <= 0.0 {
                continue;
            }
            for c in &self.rules[ri].consequents {
                if c.output == o {
                    mu = agg.compute(mu, imp.compute(v.terms[c.term].shape.membership(x), a));
                }
            }
        }
        mu
    }

    /// Evaluates once and records everything a tuning panel plots. Allocates (not for loops).
    pub fn explain(&self, inputs: &[f64]) -> Explanation {
        let mut s = self.scratch();
        self.fire(inputs, &mut s);
        let memberships = self
            .inputs
            .iter()
            .enumerate()
            .map(|(i, v)| s.memb[self.in_off[i]..self.in_off[i] + v.terms.len()].to_vec())
            .collect();
        let activations = s.act.clone();
        let mut outputs = Vec::with_capacity(self.outputs.len());
        for o in 0..self.outputs.len() {
            let (value, outcome) = self.defuzzify(o, &mut s);
            let v = &self.outputs[o];
            let off = self.out_off[o];
            let term_activations = s.term_act[off..off + v.terms.len()].to_vec();
            let implication = self.block.implication.unwrap_or(TNorm::Minimum);
            let wa = v.defuzzifier.is_weighted();
            let mut contributions = Vec::new();
            if v.aggregation == Some(SNorm::Maximum) || wa {
                for (t, &h) in term_activations.iter().enumerate() {
                    if h > 0.0 {
                        contributions.push((v.terms[t].shape.clone(), h));
                    }
                }
            } else {
                for &ri in &self.out_rules[o] {
                    if s.act[ri] > 0.0 {
                        for c in &self.rules[ri].consequents {
                            if c.output == o {
                                contributions.push((v.terms[c.term].shape.clone(), s.act[ri]));
                            }
                        }
                    }
                }
            }
            let mut breakpoints = Vec::new();
            if wa {
                breakpoints = contributions
                    .iter()
                    .filter_map(|(sh, _)| match sh {
                        Shape::Constant { value } => Some(*value),
                        _ => None,
                    })
                    .collect();
                breakpoints.sort_by(f64::total_cmp);
            } else if outcome != Outcome::NoRuleFired {
                let mut buf = ExactBuf::default();
                let all_pl = contributions.iter().all(|(sh, _)| sh.pl_points().is_some());
                if all_pl && v.aggregation == Some(SNorm::Maximum) {
                    for (t, &h) in term_activations.iter().enumerate() {
                        if h > 0.0 {
                            buf.active.push((t, h));
                        }
                    }
                    integrate::envelope(
                        &self.segs[off..off + v.terms.len()],
                        implication,
                        v.range.0,
                        v.range.1,
                        &mut buf,
                    );
                    breakpoints.push(v.range.0);
                    for p in &buf.pieces {
                        for x in [p.x0, p.x1] {
                            if breakpoints.last().is_some_and(|&b| x > b) {
                                breakpoints.push(x);
                            }
                        }
                    }
                    if breakpoints.last().is_some_and(|&b| v.range.1 > b) {
                        breakpoints.push(v.range.1);
                    }
                }
            }
            outputs.push(OutputExplanation {
                value,
                outcome,
                term_activations,
                aggregated: AggregatedSet {
                    range: v.range,
                    implication,
                    aggregation: v.aggregation.unwrap_or(SNorm::Maximum),
                    singletons: wa,
                    contributions,
                    breakpoints,
                },
            });
        }
        Explanation {
            memberships,
            activations,
            outputs,
        }
    }
}

/// Everything about one evaluation that a tuning panel plots.
#[derive(Debug, Clone, PartialEq)]
pub struct Explanation {
    /// `memberships[input][term]`: fuzzified inputs.
    pub memberships: Vec<Vec<f64>>,
    /// Firing strength of each rule (weight included).
    pub activations: Vec<f64>,
    /// Per output: value, outcome, activations and the aggregated set.
    pub outputs: Vec<OutputExplanation>,
}

/// One output of an explanation.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputExplanation {
    /// The value `evaluate` writes.
    pub value: f64,
    /// Whether rules fired.
    pub outcome: Outcome,
    /// Aggregated activation per output term (the `h_j` of the centre average).
    pub term_activations: Vec<f64>,
    /// The aggregated output set.
    pub aggregated: AggregatedSet,
}

/// The aggregated output set as a plottable function.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregatedSet {
    range: (f64, f64),
    implication: TNorm,
    aggregation: SNorm,
    singletons: bool,
    contributions: Vec<(Shape, f64)>,
    breakpoints: Vec<f64>,
}

impl AggregatedSet {
    /// Membership of the aggregated set at `x` (0 outside the output range). For a
    /// weighted-average output the set is the singletons `h_j` at each term's value.
    pub fn membership(&self, x: f64) -> f64 {
        if !(x >= self.range.0 && x <= self.range.1) {
            return 0.0;
        }
        let mut mu = 0.0;
        for (shape, h) in &self.contributions {
            let h = *h;
            let m = if self.singletons {
                match *shape {
                    Shape::Constant { value } if value == x => h,
                    _ => 0.0,
                }
            } else {
                self.implication.compute(shape.membership(x), h)
            };
            mu = self.aggregation.compute(mu, m);
        }
        mu
    }
    /// Sorted x where the set is not linear (exact mode): plotting the membership at these
    /// points (and their neighbourhoods for jumps) draws it exactly. Empty when sampled.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }
    /// The output range.
    pub fn range(&self) -> (f64, f64) {
        self.range
    }
}
