//! FLL (fuzzylite language) import and export.

use std::fmt::Write as _;

use super::engine::{
    Defuzzifier, Engine, EngineError, EngineParts, InputVariable, OutputVariable, RuleBlock,
};
use super::ops::{SNorm, TNorm};
use super::terms::{Shape, Term, fmt_num, fmt_params};

/// An FLL import error with the 1-based line it refers to. For rule errors `word` is the
/// offending word of the rule.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct FllError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong (for rules it includes the word and its column).
    pub message: String,
    /// The offending word of a rule, when the error is in a rule.
    pub word: Option<String>,
}

fn err(line: usize, message: impl Into<String>) -> FllError {
    FllError {
        line,
        message: message.into(),
        word: None,
    }
}

/// Where a variable was declared and what of it the file set, for the errors that name a line.
struct Declared {
    line: usize,
    term_lines: Vec<usize>,
    has_range: bool,
    has_defuzzifier: bool,
}

impl Declared {
    fn at(line: usize) -> Declared {
        Declared {
            line,
            term_lines: Vec::new(),
            has_range: false,
            has_defuzzifier: false,
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    Engine,
    Input,
    Output,
    Block,
}

/// What inputs and outputs both have, borrowed from the variable being read, so their common
/// keys are read by one function.
struct Common<'a> {
    range: &'a mut (f64, f64),
    lock_range: &'a mut bool,
    terms: &'a mut Vec<Term>,
    declared: &'a mut Declared,
}

impl Common<'_> {
    /// Reads one of the keys every variable has; returns whether `key` was one of them.
    fn key(self, ln: usize, key: &str, value: &str) -> Result<bool, FllError> {
        match key {
            "enabled" => {
                if !parse_bool(value, ln, key)? {
                    return Err(err(ln, "disabled variables are not supported"));
                }
            }
            "description" => {}
            "range" => {
                *self.range = parse_range(value, ln)?;
                self.declared.has_range = true;
            }
            "lock-range" => *self.lock_range = parse_bool(value, ln, key)?,
            "term" => {
                self.terms.push(parse_term(value, ln)?);
                self.declared.term_lines.push(ln);
            }
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// The importer's state while it reads an FLL text line by line: the parts collected so far
/// and where each came from.
struct Reader {
    name: String,
    description: String,
    inputs: Vec<InputVariable>,
    outputs: Vec<OutputVariable>,
    input_lines: Vec<Declared>,
    output_lines: Vec<Declared>,
    block: Option<RuleBlock>,
    block_line: usize,
    rules: Vec<String>,
    rule_lines: Vec<usize>,
    section: Section,
    saw_engine: bool,
}

impl Reader {
    fn new() -> Reader {
        Reader {
            name: String::new(),
            description: String::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            input_lines: Vec::new(),
            output_lines: Vec::new(),
            block: None,
            block_line: 0,
            rules: Vec::new(),
            rule_lines: Vec::new(),
            section: Section::None,
            saw_engine: false,
        }
    }

    /// One `key: value` line.
    fn line(&mut self, ln: usize, key: &str, value: &str) -> Result<(), FllError> {
        if self.section_header(ln, key, value)? {
            return Ok(());
        }
        match self.section {
            Section::None => Err(err(
                ln,
                format!("'{key}' before any section (expected 'Engine:')"),
            )),
            Section::Engine => match key {
                "description" => {
                    self.description = value.to_string();
                    Ok(())
                }
                k => Err(err(ln, format!("unknown key '{k}' in Engine"))),
            },
            Section::Input => self.input_key(ln, key, value),
            Section::Output => self.output_key(ln, key, value),
            Section::Block => self.block_key(ln, key, value),
        }
    }

    /// A section keyword starts a new part; returns whether `key` was one.
    fn section_header(&mut self, ln: usize, key: &str, value: &str) -> Result<bool, FllError> {
        match key {
            "Engine" => {
                if self.saw_engine {
                    return Err(err(ln, "a second Engine is not supported"));
                }
                self.saw_engine = true;
                self.name = value.to_string();
                self.section = Section::Engine;
            }
            "InputVariable" => {
                self.inputs
                    .push(InputVariable::new(value, (f64::NAN, f64::NAN), Vec::new()));
                self.input_lines.push(Declared::at(ln));
                self.section = Section::Input;
            }
            "OutputVariable" => {
                self.outputs.push(OutputVariable::new(
                    value,
                    (f64::NAN, f64::NAN),
                    Vec::new(),
                    None,
                    Defuzzifier::WeightedAverage,
                ));
                self.output_lines.push(Declared::at(ln));
                self.section = Section::Output;
            }
            "RuleBlock" => {
                if self.block.is_some() {
                    return Err(err(ln, "only one RuleBlock is supported"));
                }
                self.block = Some(RuleBlock {
                    name: value.to_string(),
                    conjunction: None,
                    disjunction: None,
                    implication: None,
                });
                self.block_line = ln;
                self.section = Section::Block;
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    fn input_key(&mut self, ln: usize, key: &str, value: &str) -> Result<(), FllError> {
        let (Some(v), Some(declared)) = (self.inputs.last_mut(), self.input_lines.last_mut())
        else {
            return Err(err(ln, "internal: input variable missing"));
        };
        let common = Common {
            range: &mut v.range,
            lock_range: &mut v.lock_range,
            terms: &mut v.terms,
            declared,
        };
        if common.key(ln, key, value)? {
            Ok(())
        } else {
            Err(err(ln, format!("unknown key '{key}' in InputVariable")))
        }
    }

    fn output_key(&mut self, ln: usize, key: &str, value: &str) -> Result<(), FllError> {
        let (Some(v), Some(declared)) = (self.outputs.last_mut(), self.output_lines.last_mut())
        else {
            return Err(err(ln, "internal: output variable missing"));
        };
        match key {
            "aggregation" => v.aggregation = parse_snorm(value, ln, key)?,
            "defuzzifier" => {
                v.defuzzifier = parse_defuzzifier(value, ln)?;
                declared.has_defuzzifier = true;
            }
            "default" => v.default = parse_num(value, ln, "default")?,
            "lock-previous" => {
                if parse_bool(value, ln, key)? {
                    return Err(err(ln, "lock-previous: true is not supported"));
                }
            }
            _ => {
                let common = Common {
                    range: &mut v.range,
                    lock_range: &mut v.lock_range,
                    terms: &mut v.terms,
                    declared,
                };
                if !common.key(ln, key, value)? {
                    return Err(err(ln, format!("unknown key '{key}' in OutputVariable")));
                }
            }
        }
        Ok(())
    }

    fn block_key(&mut self, ln: usize, key: &str, value: &str) -> Result<(), FllError> {
        let Some(b) = self.block.as_mut() else {
            return Err(err(ln, "internal: rule block missing"));
        };
        match key {
            "enabled" => {
                if !parse_bool(value, ln, key)? {
                    return Err(err(ln, "a disabled RuleBlock is not supported"));
                }
            }
            "description" => {}
            "conjunction" => b.conjunction = parse_tnorm(value, ln, key)?,
            "disjunction" => b.disjunction = parse_snorm(value, ln, key)?,
            "implication" => b.implication = parse_tnorm(value, ln, key)?,
            "activation" => {
                if !matches!(value, "General" | "none" | "") {
                    return Err(err(
                        ln,
                        format!("activation: '{value}' is not supported (only General)"),
                    ));
                }
            }
            "rule" => {
                // The rule text is the part after the first ':' of the raw line (comments
                // removed); columns refer to that text.
                self.rules.push(value.to_string());
                self.rule_lines.push(ln);
            }
            k => return Err(err(ln, format!("unknown key '{k}' in RuleBlock"))),
        }
        Ok(())
    }

    /// Checks what only the whole file can tell, builds the engine, and turns the engine's
    /// complaints into errors at the line they are about.
    fn finish(self, line_count: usize) -> Result<Engine, FllError> {
        if !self.saw_engine {
            return Err(err(1, "missing 'Engine:' line"));
        }
        for (v, declared) in self.outputs.iter().zip(&self.output_lines) {
            if !declared.has_range {
                return Err(err(
                    declared.line,
                    format!("output '{}' has no range", v.name),
                ));
            }
            if !declared.has_defuzzifier {
                return Err(err(
                    declared.line,
                    format!("output '{}' has no defuzzifier", v.name),
                ));
            }
        }
        for (v, declared) in self.inputs.iter().zip(&self.input_lines) {
            if !declared.has_range {
                return Err(err(
                    declared.line,
                    format!("input '{}' has no range", v.name),
                ));
            }
        }
        if self.outputs.is_empty() {
            return Err(err(line_count.max(1), "the engine has no output variable"));
        }
        let block = self.block.unwrap_or(RuleBlock {
            name: String::new(),
            conjunction: None,
            disjunction: None,
            implication: None,
        });
        let parts = EngineParts {
            name: self.name,
            description: self.description,
            inputs: self.inputs,
            outputs: self.outputs,
            block,
            rules: self.rules,
        };
        let (inputs, outputs) = (&self.input_lines, &self.output_lines);
        let (rule_lines, block_line) = (&self.rule_lines, self.block_line);
        Engine::build(parts).map_err(|e| match e {
            EngineError::Variable {
                output,
                index,
                ref name,
                ref message,
            } => {
                let l = if output { outputs } else { inputs };
                err(
                    l.get(index).map_or(1, |d| d.line),
                    format!("variable '{name}': {message}"),
                )
            }
            EngineError::Term {
                output,
                index,
                term_index,
                ref variable,
                ref term,
                ref message,
            } => {
                let l = if output { outputs } else { inputs };
                let line = l
                    .get(index)
                    .and_then(|d| d.term_lines.get(term_index).copied())
                    .unwrap_or(1);
                err(line, format!("term '{term}' of '{variable}': {message}"))
            }
            EngineError::Rule { index, error } => FllError {
                line: rule_lines.get(index).copied().unwrap_or(block_line),
                message: format!("rule: {error}"),
                word: Some(error.word),
            },
            other => err(block_line.max(1), other.to_string()),
        })
    }
}

fn parse_num(s: &str, line: usize, what: &str) -> Result<f64, FllError> {
    s.parse::<f64>()
        .map_err(|_| err(line, format!("{what}: '{s}' is not a number")))
}

fn parse_bool(s: &str, line: usize, key: &str) -> Result<bool, FllError> {
    match s {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(err(
            line,
            format!("{key}: expected true or false, got '{s}'"),
        )),
    }
}

fn parse_tnorm(s: &str, line: usize, key: &str) -> Result<Option<TNorm>, FllError> {
    if s == "none" || s.is_empty() {
        return Ok(None);
    }
    TNorm::from_name(s).map(Some).ok_or_else(|| {
        err(
            line,
            format!(
                "{key}: unsupported T-norm '{s}' (supported: {}, none)",
                super::ops::TNORMS.map(TNorm::name).join(", ")
            ),
        )
    })
}

fn parse_snorm(s: &str, line: usize, key: &str) -> Result<Option<SNorm>, FllError> {
    if s == "none" || s.is_empty() {
        return Ok(None);
    }
    SNorm::from_name(s).map(Some).ok_or_else(|| {
        err(
            line,
            format!(
                "{key}: unsupported S-norm '{s}' (supported: {}, none)",
                super::ops::SNORMS.map(SNorm::name).join(", ")
            ),
        )
    })
}

fn parse_defuzzifier(s: &str, line: usize) -> Result<Defuzzifier, FllError> {
    let mut it = s.split_whitespace();
    let kind = it.next().unwrap_or("");
    let arg = it.next();
    if let Some(extra) = it.next() {
        return Err(err(line, format!("defuzzifier: unexpected '{extra}'")));
    }
    let res = |arg: Option<&str>| -> Result<u32, FllError> {
        match arg {
            None => Ok(100),
            Some(a) => a.parse::<u32>().ok().filter(|&r| r > 0).ok_or_else(|| {
                err(
                    line,
                    format!("defuzzifier: resolution '{a}' must be a positive integer"),
                )
            }),
        }
    };
    match kind {
        "Centroid" => Ok(Defuzzifier::Centroid {
            resolution: res(arg)?,
        }),
        "Bisector" => Ok(Defuzzifier::Bisector {
            resolution: res(arg)?,
        }),
        "MeanOfMaximum" => Ok(Defuzzifier::MeanOfMaximum {
            resolution: res(arg)?,
        }),
        "SmallestOfMaximum" => Ok(Defuzzifier::SmallestOfMaximum {
            resolution: res(arg)?,
        }),
        "LargestOfMaximum" => Ok(Defuzzifier::LargestOfMaximum {
            resolution: res(arg)?,
        }),
        "WeightedAverage" | "WeightedSum" => match arg {
            None | Some("Automatic") | Some("TakagiSugeno") => Ok(if kind == "WeightedSum" {
                Defuzzifier::WeightedSum
            } else {
                Defuzzifier::WeightedAverage
            }),
            Some(t) => Err(err(
                line,
                format!(
                    "defuzzifier: {kind} type '{t}' is not supported (Takagi-Sugeno: Constant and Linear terms)"
                ),
            )),
        },
        "" | "none" => Err(err(line, "defuzzifier: an output needs a defuzzifier")),
        k => Err(err(
            line,
            format!(
                "defuzzifier: unsupported '{k}' (supported: Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum, WeightedAverage, WeightedSum)"
            ),
        )),
    }
}

fn parse_term(v: &str, line: usize) -> Result<Term, FllError> {
    let mut it = v.split_whitespace();
    let name = it.next().ok_or_else(|| err(line, "term: missing name"))?;
    let kind = it
        .next()
        .ok_or_else(|| err(line, format!("term '{name}': missing type")))?;
    let mut p = Vec::new();
    for w in it {
        p.push(parse_num(w, line, &format!("term '{name}'"))?);
    }
    let shape = Shape::from_kind(kind, &p).map_err(|m| err(line, format!("term '{name}': {m}")))?;
    Ok(Term::new(name, shape))
}

fn parse_range(v: &str, line: usize) -> Result<(f64, f64), FllError> {
    let w: Vec<&str> = v.split_whitespace().collect();
    if w.len() != 2 {
        return Err(err(line, format!("range: expected two numbers, got '{v}'")));
    }
    Ok((
        parse_num(w[0], line, "range")?,
        parse_num(w[1], line, "range")?,
    ))
}

impl Engine {
    /// Imports an engine from FLL text. Integral defuzzifiers integrate exactly for
    /// piecewise-linear terms; the written resolution is kept for sampled mode.
    pub fn from_fll(text: &str) -> Result<Engine, FllError> {
        let mut reader = Reader::new();
        for (i, raw) in text.lines().enumerate() {
            let ln = i + 1;
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let Some((key, value)) = line.split_once(':') else {
                return Err(err(ln, format!("expected 'key: value', got '{line}'")));
            };
            reader.line(ln, key.trim(), value.trim())?;
        }
        reader.finish(text.lines().count())
    }

    /// Output indices whose weighted average fuzzylite 6 computes differently: per-term
    /// aggregation here, but some consequent term is reached by several rules, and
    /// fuzzylite 6 sums every rule separately.
    pub fn fuzzylite6_divergent_outputs(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for (o, v) in self.outputs.iter().enumerate() {
            if v.defuzzifier != Defuzzifier::WeightedAverage || v.aggregation.is_none() {
                continue;
            }
            let mut counts = vec![0usize; v.terms.len()];
            for r in &self.rules {
                for c in &r.consequents {
                    if c.output == o {
                        counts[c.term] += 1;
                    }
                }
            }
            if counts.iter().any(|&c| c > 1) {
                out.push(o);
            }
        }
        out
    }

    /// Exports to FLL that fuzzylite 6 reads as is. Floats use shortest round-trip form,
    /// so import(export(e)) == e.
    pub fn to_fll(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "Engine: {}", self.name);
        if !self.description.is_empty() {
            let _ = writeln!(s, "  description: {}", self.description);
        }
        for v in &self.inputs {
            let _ = writeln!(s, "InputVariable: {}", v.name);
            let _ = writeln!(s, "  enabled: true");
            let _ = writeln!(s, "  range: {} {}", fmt_num(v.range.0), fmt_num(v.range.1));
            let _ = writeln!(s, "  lock-range: {}", v.lock_range);
            for t in &v.terms {
                let _ = writeln!(s, "  term: {t}");
            }
        }
        let divergent = self.fuzzylite6_divergent_outputs();
        for (o, v) in self.outputs.iter().enumerate() {
            if divergent.contains(&o) {
                let _ = writeln!(
                    s,
                    "# fuzzynav: '{}' is a per-term weighted average (centre average): each term's\n\
                     # weight is its aggregated activation. fuzzylite 6 ignores the aggregation and\n\
                     # weighs every rule separately, so it gives different values for this output.",
                    v.name
                );
            }
            let _ = writeln!(s, "OutputVariable: {}", v.name);
            let _ = writeln!(s, "  enabled: true");
            let _ = writeln!(s, "  range: {} {}", fmt_num(v.range.0), fmt_num(v.range.1));
            let _ = writeln!(s, "  lock-range: {}", v.lock_range);
            let _ = writeln!(
                s,
                "  aggregation: {}",
                v.aggregation.map_or("none", SNorm::name)
            );
            let d = match v.defuzzifier.resolution() {
                Some(resolution) => format!("{} {resolution}", v.defuzzifier.name()),
                None => format!("{} TakagiSugeno", v.defuzzifier.name()),
            };
            let _ = writeln!(s, "  defuzzifier: {d}");
            let _ = writeln!(s, "  default: {}", fmt_num(v.default));
            let _ = writeln!(s, "  lock-previous: false");
            for t in &v.terms {
                let _ = writeln!(
                    s,
                    "  term: {} {} {}",
                    t.name,
                    t.shape.kind(),
                    fmt_params(&t.shape.params())
                );
            }
        }
        let b = &self.block;
        let _ = writeln!(s, "RuleBlock: {}", b.name);
        let _ = writeln!(s, "  enabled: true");
        let _ = writeln!(
            s,
            "  conjunction: {}",
            b.conjunction.map_or("none", TNorm::name)
        );
        let _ = writeln!(
            s,
            "  disjunction: {}",
            b.disjunction.map_or("none", SNorm::name)
        );
        let _ = writeln!(
            s,
            "  implication: {}",
            b.implication.map_or("none", TNorm::name)
        );
        let _ = writeln!(s, "  activation: General");
        for r in &self.rules {
            let _ = writeln!(s, "  rule: {r}");
        }
        s
    }
}
