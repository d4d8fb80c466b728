//! MATLAB Fuzzy Logic Toolbox `.fis` import and export (Mamdani and Sugeno), with the
//! membership-function names MATLAB and fuzzylite use.
//!
//! A `.fis` file has one defuzzifier, aggregation and implication for the whole system, no
//! resolution (imports use fuzzylite's 100, which only matters in sampled mode), no
//! `lock-range` and no default value: what an FLL engine says about those is not written.

use std::fmt::Write as _;

use super::engine::{
    Defuzzifier, Engine, EngineError, EngineParts, InputVariable, OutputVariable, RuleBlock,
};
use super::ops::{SNorm, TNorm};
use super::rule::Node;
use super::terms::{Shape, Term, fmt_num};

/// A `.fis` import error: the 1-based line, the field (section key, or `rule`) and what is
/// wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {field}: {message}")]
pub struct FisError {
    /// 1-based line number.
    pub line: usize,
    /// The key (`Range`, `MF2`, `AndMethod`, ...) or `rule`.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// Why an engine cannot be written as `.fis`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot write as .fis: {0}")]
pub struct FisExportError(pub String);

/// The resolution given to integral defuzzifiers of imported systems (fuzzylite's default).
pub const FIS_RESOLUTION: u32 = 100;

fn err(line: usize, field: &str, message: impl Into<String>) -> FisError {
    FisError {
        line,
        field: field.to_string(),
        message: message.into(),
    }
}

const TNORM_NAMES: [(&str, TNorm); 7] = [
    ("min", TNorm::Minimum),
    ("prod", TNorm::AlgebraicProduct),
    ("bounded_difference", TNorm::BoundedDifference),
    ("drastic_product", TNorm::DrasticProduct),
    ("einstein_product", TNorm::EinsteinProduct),
    ("hamacher_product", TNorm::HamacherProduct),
    ("nilpotent_minimum", TNorm::NilpotentMinimum),
];

const SNORM_NAMES: [(&str, SNorm); 9] = [
    ("max", SNorm::Maximum),
    ("probor", SNorm::AlgebraicSum),
    ("sum", SNorm::UnboundedSum),
    ("bounded_sum", SNorm::BoundedSum),
    ("drastic_sum", SNorm::DrasticSum),
    ("einstein_sum", SNorm::EinsteinSum),
    ("hamacher_sum", SNorm::HamacherSum),
    ("nilpotent_maximum", SNorm::NilpotentMaximum),
    ("normalized_sum", SNorm::NormalizedSum),
];

/// The `.fis` name of a norm in one of the tables above (the table's first entry if absent).
fn name_of<T: PartialEq>(table: &[(&'static str, T)], norm: &T) -> &'static str {
    table
        .iter()
        .find(|(_, n)| n == norm)
        .map_or(table[0].0, |(s, _)| s)
}

/// The norm a `.fis` name stands for in one of the tables above.
fn named<T: Copy>(table: &[(&str, T)], name: &str) -> Option<T> {
    table.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

fn tnorm_name(t: TNorm) -> &'static str {
    name_of(&TNORM_NAMES, &t)
}

fn snorm_name(t: SNorm) -> &'static str {
    name_of(&SNORM_NAMES, &t)
}

/// The `.fis` membership-function name and parameter order of a shape (MATLAB's for the
/// kinds MATLAB has, fuzzylite's `rampmf` etc. for the others).
fn mf_of(shape: &Shape) -> Option<(&'static str, Vec<f64>)> {
    Some(match *shape {
        Shape::Triangle { a, b, c } => ("trimf", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("trapmf", vec![a, b, c, d]),
        Shape::Gaussian { mean, sigma } => ("gaussmf", vec![sigma, mean]),
        Shape::GaussianProduct {
            mean_a,
            sigma_a,
            mean_b,
            sigma_b,
        } => ("gauss2mf", vec![sigma_a, mean_a, sigma_b, mean_b]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![width, slope, center]),
        Shape::Sigmoid { inflection, slope } => ("sigmf", vec![slope, inflection]),
        Shape::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        } => ("dsigmf", vec![rising, left, falling, right]),
        Shape::SigmoidProduct {
            left,
            rising,
            falling,
            right,
        } => ("psigmf", vec![rising, left, falling, right]),
        Shape::SShape { start, end } => ("smf", vec![start, end]),
        Shape::ZShape { start, end } => ("zmf", vec![start, end]),
        Shape::PiShape {
            bottom_left,
            top_left,
            top_right,
            bottom_right,
        } => ("pimf", vec![bottom_left, top_left, top_right, bottom_right]),
        Shape::Constant { value } => ("constant", vec![value]),
        Shape::Linear { ref coefficients } => ("linear", coefficients.clone()),
        Shape::Ramp { start, end } => ("rampmf", vec![start, end]),
        Shape::Rectangle { start, end } => ("rectmf", vec![start, end]),
        Shape::Spike { center, width } => ("spikemf", vec![center, width]),
        Shape::Binary { start, direction } => ("binarymf", vec![start, direction]),
        Shape::Concave { inflection, end } => ("concavemf", vec![inflection, end]),
        Shape::Cosine { center, width } => ("cosinemf", vec![center, width]),
        Shape::Discrete { ref points } => (
            "discretemf",
            points.iter().flat_map(|&(x, y)| [x, y]).collect(),
        ),
    })
}

/// The shape of a `.fis` membership function, or a message naming what is wrong.
fn shape_of(mf: &str, p: &[f64]) -> Result<Shape, String> {
    let (kind, params): (&str, Vec<f64>) = match mf {
        "trimf" => ("Triangle", p.to_vec()),
        "trapmf" => ("Trapezoid", p.to_vec()),
        "gaussmf" => ("Gaussian", swap2(p, 2, mf)?),
        "gauss2mf" => {
            need(p, 4, mf)?;
            ("GaussianProduct", vec![p[1], p[0], p[3], p[2]])
        }
        "gbellmf" => {
            need(p, 3, mf)?;
            ("Bell", vec![p[2], p[0], p[1]])
        }
        "sigmf" => ("Sigmoid", swap2(p, 2, mf)?),
        "dsigmf" | "psigmf" => {
            need(p, 4, mf)?;
            let kind = if mf == "dsigmf" {
                "SigmoidDifference"
            } else {
                "SigmoidProduct"
            };
            (kind, vec![p[1], p[0], p[2], p[3]])
        }
        "smf" => ("SShape", p.to_vec()),
        "zmf" => ("ZShape", p.to_vec()),
        "pimf" => ("PiShape", p.to_vec()),
        "constant" => ("Constant", p.to_vec()),
        "linear" => ("Linear", p.to_vec()),
        "rampmf" => ("Ramp", p.to_vec()),
        "rectmf" => ("Rectangle", p.to_vec()),
        "spikemf" => ("Spike", p.to_vec()),
        "binarymf" => ("Binary", p.to_vec()),
        "concavemf" => ("Concave", p.to_vec()),
        "cosinemf" => ("Cosine", p.to_vec()),
        "discretemf" => ("Discrete", p.to_vec()),
        other => {
            return Err(format!(
                "unsupported membership function '{other}' (supported: trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf, constant, linear, rampmf, rectmf, spikemf, binarymf, concavemf, cosinemf, discretemf)"
            ));
        }
    };
    Shape::from_kind(kind, &params).map_err(|e| format!("{mf}: {e}"))
}

fn need(p: &[f64], n: usize, mf: &str) -> Result<(), String> {
    if p.len() == n {
        Ok(())
    } else {
        Err(format!("{mf} takes {n} parameters, got {}", p.len()))
    }
}

fn swap2(p: &[f64], n: usize, mf: &str) -> Result<Vec<f64>, String> {
    need(p, n, mf)?;
    Ok(vec![p[1], p[0]])
}

/// A variable name made valid (`[A-Za-z_][A-Za-z0-9_]*`): other characters become `_`, as
/// a name must survive in rule text.
fn valid(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        s.insert(0, '_');
    }
    s
}

fn unquote(v: &str, line: usize, key: &str) -> Result<String, FisError> {
    let v = v.trim();
    match v.strip_prefix('\'').and_then(|r| r.strip_suffix('\'')) {
        Some(inner) => Ok(inner.to_string()),
        None => Err(err(line, key, format!("expected a quoted string, got {v}"))),
    }
}

fn numbers(v: &str, line: usize, key: &str) -> Result<Vec<f64>, FisError> {
    let v = v.trim();
    let inner = v
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .ok_or_else(|| err(line, key, format!("expected [numbers], got {v}")))?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|w| !w.is_empty())
        .map(|w| parse_f64(w).ok_or_else(|| err(line, key, format!("'{w}' is not a number"))))
        .collect()
}

fn parse_f64(w: &str) -> Option<f64> {
    match w {
        "Inf" | "inf" => Some(f64::INFINITY),
        "-Inf" | "-inf" => Some(f64::NEG_INFINITY),
        _ => w.parse::<f64>().ok(),
    }
}

fn integer(v: &str, line: usize, key: &str) -> Result<usize, FisError> {
    v.trim()
        .parse::<usize>()
        .map_err(|_| err(line, key, format!("expected a count, got '{}'", v.trim())))
}

/// A variable's name, range and terms once its section is read.
type Finished = (String, (f64, f64), Vec<Term>);

#[derive(Default)]
struct VarDraft {
    line: usize,
    name: Option<String>,
    range: Option<(f64, f64)>,
    num_mfs: Option<(usize, usize)>,
    mfs: Vec<(usize, usize, Term)>,
}

#[derive(Clone, Copy, PartialEq)]
enum Section {
    None,
    System,
    Input(usize),
    Output(usize),
    Rules,
}

/// A `.fis` file cut into its sections, each line kept with its number; what the keys mean is
/// checked afterwards, so every error can name the line it is about.
#[derive(Default)]
struct FisFile {
    /// `[System]` keys: key, value, line.
    system: Vec<(String, String, usize)>,
    inputs: Vec<VarDraft>,
    outputs: Vec<VarDraft>,
    /// `[Rules]` lines with their numbers.
    rule_lines: Vec<(usize, String)>,
}

impl FisFile {
    fn read(text: &str) -> Result<FisFile, FisError> {
        let mut file = FisFile::default();
        let mut section = Section::None;
        for (i, raw) in text.lines().enumerate() {
            let ln = i + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with('%') {
                continue;
            }
            if let Some(name) = line.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
                section = file.open_section(name, ln)?;
                continue;
            }
            if section == Section::Rules {
                file.rule_lines.push((ln, line.to_string()));
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                return Err(err(
                    ln,
                    "line",
                    format!("expected 'Key=value', got '{line}'"),
                ));
            };
            let (key, value) = (key.trim(), value.trim());
            match section {
                Section::None => {
                    return Err(err(ln, key, "before any section (expected [System])"));
                }
                Section::System => file.system.push((key.to_string(), value.to_string(), ln)),
                Section::Input(_) | Section::Output(_) => {
                    let list = if matches!(section, Section::Input(_)) {
                        &mut file.inputs
                    } else {
                        &mut file.outputs
                    };
                    let Some(v) = list.last_mut() else {
                        return Err(err(ln, key, "outside a variable section"));
                    };
                    v.set(key, value, ln)?;
                }
                Section::Rules => {}
            }
        }
        Ok(file)
    }

    /// The section a `[name]` header opens; variable sections must come numbered in order.
    fn open_section(&mut self, name: &str, ln: usize) -> Result<Section, FisError> {
        let index =
            |prefix: &str| -> Option<usize> { name.strip_prefix(prefix)?.parse::<usize>().ok() };
        let section = if name == "System" {
            Section::System
        } else if name == "Rules" {
            Section::Rules
        } else if let Some(k) = index("Input") {
            Section::Input(k)
        } else if let Some(k) = index("Output") {
            Section::Output(k)
        } else {
            return Err(err(ln, "section", format!("unknown section [{name}]")));
        };
        let (list, k) = match section {
            Section::Input(k) => (&mut self.inputs, k),
            Section::Output(k) => (&mut self.outputs, k),
            _ => return Ok(section),
        };
        if k != list.len() + 1 {
            return Err(err(
                ln,
                "section",
                format!("[{name}] out of order (expected number {})", list.len() + 1),
            ));
        }
        list.push(VarDraft {
            line: ln,
            ..VarDraft::default()
        });
        Ok(section)
    }

    fn get(&self, key: &str) -> Option<&(String, String, usize)> {
        self.system.iter().find(|(k, _, _)| k == key)
    }

    /// A `[System]` text value without its quotes, with its line.
    fn text_of(&self, key: &str) -> Result<Option<(String, usize)>, FisError> {
        match self.get(key) {
            Some((k, v, ln)) => Ok(Some((unquote(v, *ln, k)?, *ln))),
            None => Ok(None),
        }
    }

    /// `Type`: whether the system is Sugeno (else Mamdani), and the type as written.
    fn kind(&self) -> Result<(bool, String), FisError> {
        let Some((kind, kind_line)) = self.text_of("Type")? else {
            return Err(err(
                1,
                "Type",
                "missing [System] Type='mamdani' or 'sugeno'",
            ));
        };
        match kind.to_ascii_lowercase().as_str() {
            "mamdani" => Ok((false, kind)),
            "sugeno" => Ok((true, kind)),
            other => Err(err(
                kind_line,
                "Type",
                format!("unsupported type '{other}' (mamdani or sugeno)"),
            )),
        }
    }

    /// `NumInputs`, `NumOutputs` and `NumRules` agree with the sections read.
    fn check_counts(&self) -> Result<(), FisError> {
        for (key, count) in [
            ("NumInputs", self.inputs.len()),
            ("NumOutputs", self.outputs.len()),
        ] {
            if let Some((_, v, ln)) = self.get(key)
                && integer(v, *ln, key)? != count
            {
                return Err(err(*ln, key, format!("says {v} but the file has {count}")));
            }
        }
        if let Some((_, v, ln)) = self.get("NumRules")
            && integer(v, *ln, "NumRules")? != self.rule_lines.len()
        {
            return Err(err(
                *ln,
                "NumRules",
                format!("says {v} but [Rules] has {}", self.rule_lines.len()),
            ));
        }
        Ok(())
    }

    /// A norm key's table entry (MATLAB's default when absent); an empty value means "none".
    fn norm<T: Copy>(
        &self,
        key: &str,
        default: &str,
        table: &[(&str, T)],
        (what, examples): (&str, &str),
    ) -> Result<Option<T>, FisError> {
        let (v, ln) = self.text_of(key)?.unwrap_or((default.to_string(), 1));
        if v.is_empty() {
            return Ok(None);
        }
        named(table, &v).map(Some).ok_or_else(|| {
            err(
                ln,
                key,
                format!("unsupported {what} '{v}' ({examples}, ...)"),
            )
        })
    }

    /// The rule block's operators and the outputs' aggregation, with MATLAB's defaults for
    /// the system's type.
    fn block(&self, sugeno: bool) -> Result<(RuleBlock, Option<SNorm>), FisError> {
        let tnorms = ("T-norm", "min, prod");
        let snorms = ("S-norm", "max, probor, sum");
        let conjunction = self.norm("AndMethod", "min", &TNORM_NAMES, tnorms)?;
        let disjunction = self.norm("OrMethod", "max", &SNORM_NAMES, snorms)?;
        let implication = self.norm(
            "ImpMethod",
            if sugeno { "prod" } else { "min" },
            &TNORM_NAMES,
            tnorms,
        )?;
        let aggregation = self.norm(
            "AggMethod",
            if sugeno { "sum" } else { "max" },
            &SNORM_NAMES,
            snorms,
        )?;
        let block = RuleBlock {
            name: String::new(),
            conjunction,
            disjunction,
            implication: if sugeno {
                implication.or(Some(TNorm::AlgebraicProduct))
            } else {
                implication
            },
        };
        Ok((block, if sugeno { None } else { aggregation }))
    }

    /// `DefuzzMethod`, which must suit the type (weighted for Sugeno, integral for Mamdani).
    fn defuzzifier(&self, sugeno: bool, kind: &str) -> Result<Defuzzifier, FisError> {
        let (defuzz, defuzz_line) = self
            .text_of("DefuzzMethod")?
            .unwrap_or((if sugeno { "wtaver" } else { "centroid" }.into(), 1));
        let resolution = FIS_RESOLUTION;
        let defuzzifier = match defuzz.as_str() {
            "centroid" => Defuzzifier::Centroid { resolution },
            "bisector" => Defuzzifier::Bisector { resolution },
            "mom" => Defuzzifier::MeanOfMaximum { resolution },
            "som" => Defuzzifier::SmallestOfMaximum { resolution },
            "lom" => Defuzzifier::LargestOfMaximum { resolution },
            "wtaver" => Defuzzifier::WeightedAverage,
            "wtsum" => Defuzzifier::WeightedSum,
            other => {
                return Err(err(
                    defuzz_line,
                    "DefuzzMethod",
                    format!(
                        "unsupported '{other}' (centroid, bisector, mom, som, lom, wtaver, wtsum)"
                    ),
                ));
            }
        };
        if sugeno != defuzzifier.is_weighted() {
            return Err(err(
                defuzz_line,
                "DefuzzMethod",
                format!("'{defuzz}' does not go with Type='{kind}'"),
            ));
        }
        Ok(defuzzifier)
    }
}

impl VarDraft {
    /// One `Key=value` line of an `[InputN]` or `[OutputN]` section.
    fn set(&mut self, key: &str, value: &str, ln: usize) -> Result<(), FisError> {
        match key {
            "Name" => self.name = Some(unquote(value, ln, key)?),
            "Range" => {
                let r = numbers(value, ln, key)?;
                if r.len() != 2 {
                    return Err(err(ln, key, "expected [min max]"));
                }
                self.range = Some((r[0], r[1]));
            }
            "NumMFs" => self.num_mfs = Some((integer(value, ln, key)?, ln)),
            k if k.starts_with("MF") => {
                let index = k[2..]
                    .parse::<usize>()
                    .map_err(|_| err(ln, k, "expected MF followed by a number"))?;
                self.mfs.push((index, ln, parse_mf(value, ln, k)?));
            }
            k => return Err(err(ln, k, "unknown key")),
        }
        Ok(())
    }

    /// The variable's name, range and terms, once its MF numbers and count are checked.
    fn finish(self, what: &str) -> Result<Finished, FisError> {
        let name = self
            .name
            .ok_or_else(|| err(self.line, "Name", format!("{what} has no Name")))?;
        let range = self
            .range
            .ok_or_else(|| err(self.line, "Range", format!("{what} '{name}' has no Range")))?;
        let mut mfs = self.mfs;
        mfs.sort_by_key(|m| m.0);
        for (k, m) in mfs.iter().enumerate() {
            if m.0 != k + 1 {
                return Err(err(
                    m.1,
                    &format!("MF{}", m.0),
                    "MF numbers must be 1, 2, 3, ...",
                ));
            }
        }
        if let Some((n, ln)) = self.num_mfs
            && n != mfs.len()
        {
            return Err(err(
                ln,
                "NumMFs",
                format!("says {n} but there are {}", mfs.len()),
            ));
        }
        Ok((valid(&name), range, mfs.into_iter().map(|m| m.2).collect()))
    }
}

/// Where an engine error points in the file: a variable's section line, a term's `MFk` line or
/// a rule's line, from the lines each part was read on.
fn placed(
    error: EngineError,
    in_lines: &[(usize, Vec<usize>)],
    out_lines: &[(usize, Vec<usize>)],
    rule_lines: &[(usize, String)],
) -> FisError {
    match error {
        EngineError::Variable {
            output,
            index,
            ref message,
            ..
        } => {
            let l = if output { out_lines } else { in_lines };
            err(l.get(index).map_or(1, |x| x.0), "Range", message.clone())
        }
        EngineError::Term {
            output,
            index,
            term_index,
            ref message,
            ..
        } => {
            let l = if output { out_lines } else { in_lines };
            let line = l
                .get(index)
                .and_then(|x| x.1.get(term_index).copied())
                .unwrap_or(1);
            err(line, &format!("MF{}", term_index + 1), message.clone())
        }
        EngineError::Rule { index, error } => err(
            rule_lines.get(index).map_or(1, |r| r.0),
            "rule",
            error.message,
        ),
        other => err(1, "System", other.to_string()),
    }
}

impl Engine {
    /// Imports a MATLAB `.fis` file (Mamdani or Sugeno). Sugeno outputs weigh each rule
    /// separately (aggregation `none`), as MATLAB and fuzzylite 6 do.
    pub fn from_fis(text: &str) -> Result<Engine, FisError> {
        let file = FisFile::read(text)?;
        let (sugeno, kind) = file.kind()?;
        let name = file.text_of("Name")?.map_or_else(String::new, |(n, _)| n);
        file.check_counts()?;
        let (block, aggregation) = file.block(sugeno)?;
        let defuzzifier = file.defuzzifier(sugeno, &kind)?;
        let FisFile {
            inputs,
            outputs,
            rule_lines,
            ..
        } = file;
        let lines = |drafts: &[VarDraft]| -> Vec<(usize, Vec<usize>)> {
            drafts
                .iter()
                .map(|d| (d.line, sorted_lines(&d.mfs)))
                .collect()
        };
        let (in_lines, out_lines) = (lines(&inputs), lines(&outputs));
        let mut in_vars = Vec::new();
        for d in inputs {
            let (n, r, t) = d.finish("input")?;
            in_vars.push(InputVariable::new(n, r, t));
        }
        let mut out_vars = Vec::new();
        for d in outputs {
            let (n, r, t) = d.finish("output")?;
            out_vars.push(OutputVariable::new(n, r, t, aggregation, defuzzifier));
        }
        let mut rules = Vec::new();
        for (ln, text) in &rule_lines {
            rules.push(rule_text(text, *ln, &in_vars, &out_vars)?);
        }
        let parts = EngineParts {
            name,
            description: String::new(),
            inputs: in_vars,
            outputs: out_vars,
            block,
            rules,
        };
        Engine::build(parts).map_err(|e| placed(e, &in_lines, &out_lines, &rule_lines))
    }

    /// Exports to MATLAB `.fis`. Fails when the engine does not fit the format: outputs with
    /// different defuzzifiers or aggregations, rules that are not a flat `and` or `or` of
    /// `x is [not] t` propositions (one per input), hedges other than `not`.
    pub fn to_fis(&self) -> Result<String, FisExportError> {
        let fail = |m: String| Err(FisExportError(m));
        let Some(first) = self.outputs.first() else {
            return fail("the engine has no output".into());
        };
        for o in &self.outputs {
            if o.defuzzifier.name() != first.defuzzifier.name()
                || o.aggregation != first.aggregation
            {
                return fail(format!(
                    "outputs '{}' and '{}' differ in defuzzifier or aggregation (.fis has one for the system)",
                    first.name, o.name
                ));
            }
        }
        let sugeno = first.defuzzifier.is_weighted();
        let defuzz = match first.defuzzifier {
            Defuzzifier::Centroid { .. } => "centroid",
            Defuzzifier::Bisector { .. } => "bisector",
            Defuzzifier::MeanOfMaximum { .. } => "mom",
            Defuzzifier::SmallestOfMaximum { .. } => "som",
            Defuzzifier::LargestOfMaximum { .. } => "lom",
            Defuzzifier::WeightedAverage => "wtaver",
            Defuzzifier::WeightedSum => "wtsum",
        };
        let b = &self.block;
        let mut s = String::new();
        let _ = writeln!(s, "[System]");
        let _ = writeln!(s, "Name='{}'", self.name.replace('\'', ""));
        let _ = writeln!(s, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
        let _ = writeln!(s, "Version=2.0");
        let _ = writeln!(s, "NumInputs={}", self.inputs.len());
        let _ = writeln!(s, "NumOutputs={}", self.outputs.len());
        let _ = writeln!(s, "NumRules={}", self.rules.len());
        let _ = writeln!(s, "AndMethod='{}'", b.conjunction.map_or("min", tnorm_name));
        let _ = writeln!(s, "OrMethod='{}'", b.disjunction.map_or("max", snorm_name));
        let _ = writeln!(
            s,
            "ImpMethod='{}'",
            b.implication.map_or("prod", tnorm_name)
        );
        let agg = match first.aggregation {
            Some(a) => snorm_name(a),
            None => "sum",
        };
        let _ = writeln!(s, "AggMethod='{agg}'");
        let _ = writeln!(s, "DefuzzMethod='{defuzz}'");
        let vars = self
            .inputs
            .iter()
            .map(|v| ("Input", &v.name, v.range, &v.terms))
            .chain(
                self.outputs
                    .iter()
                    .map(|v| ("Output", &v.name, v.range, &v.terms)),
            );
        let mut counts = [0usize; 2];
        for (section, name, range, terms) in vars {
            let c = &mut counts[usize::from(section == "Output")];
            *c += 1;
            let _ = writeln!(s, "\n[{section}{c}]");
            let _ = writeln!(s, "Name='{name}'");
            let _ = writeln!(s, "Range=[{} {}]", fmt_num(range.0), fmt_num(range.1));
            let _ = writeln!(s, "NumMFs={}", terms.len());
            for (k, t) in terms.iter().enumerate() {
                let Some((mf, p)) = mf_of(&t.shape) else {
                    return fail(format!("term '{}' has no .fis form", t.name));
                };
                let p: Vec<String> = p.iter().map(|v| fmt_num(*v)).collect();
                let _ = writeln!(s, "MF{}='{}':'{mf}',[{}]", k + 1, t.name, p.join(" "));
            }
        }
        let _ = writeln!(s, "\n[Rules]");
        for (ri, r) in self.rules.iter().enumerate() {
            let mut ante = vec![0i64; self.inputs.len()];
            let mut or = None;
            if let Some(root) = r.nodes.len().checked_sub(1) {
                flat(&r.nodes, root, &mut or, &mut ante)
                    .map_err(|m| FisExportError(format!("rule {} ('{}'): {m}", ri + 1, r.text)))?;
            }
            let mut cons = vec![0i64; self.outputs.len()];
            for c in &r.consequents {
                cons[c.output] = c.term as i64 + 1;
            }
            let a: Vec<String> = ante.iter().map(i64::to_string).collect();
            let c: Vec<String> = cons.iter().map(i64::to_string).collect();
            let _ = writeln!(
                s,
                "{}, {} ({}) : {}",
                a.join(" "),
                c.join(" "),
                fmt_num(r.weight),
                if or == Some(true) { 2 } else { 1 }
            );
        }
        Ok(s)
    }
}

fn sorted_lines(mfs: &[(usize, usize, Term)]) -> Vec<usize> {
    let mut v: Vec<(usize, usize)> = mfs.iter().map(|m| (m.0, m.1)).collect();
    v.sort_unstable();
    v.into_iter().map(|m| m.1).collect()
}

/// Collects a flat `and` / `or` tree into `.fis` antecedent indices (negative for `not`).
fn flat(nodes: &[Node], idx: usize, or: &mut Option<bool>, ante: &mut [i64]) -> Result<(), String> {
    match nodes[idx] {
        Node::Is {
            input,
            term,
            hedges,
        } => {
            let negated = match hedges.as_slice() {
                [] => false,
                [super::hedge::Hedge::Not] => true,
                _ => return Err("hedges other than 'not' have no .fis form".into()),
            };
            if ante[input] != 0 {
                return Err("an input appears twice".into());
            }
            let k = term as i64 + 1;
            ante[input] = if negated { -k } else { k };
            Ok(())
        }
        Node::And(l, r) | Node::Or(l, r) => {
            let this = matches!(nodes[idx], Node::Or(..));
            if or.is_some_and(|o| o != this) {
                return Err("mixes 'and' and 'or' (.fis rules use one connective)".into());
            }
            *or = Some(this);
            flat(nodes, l, or, ante)?;
            flat(nodes, r, or, ante)
        }
    }
}

/// `'name':'type',[params]`.
fn parse_mf(value: &str, line: usize, key: &str) -> Result<Term, FisError> {
    let bad = |m: &str| err(line, key, m.to_string());
    let rest = value
        .strip_prefix('\'')
        .ok_or_else(|| bad("expected 'name':'type',[parameters]"))?;
    let (name, rest) = rest
        .split_once('\'')
        .ok_or_else(|| bad("unterminated name"))?;
    let rest = rest
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(|| bad("expected ':' after the name"))?
        .trim_start();
    let rest = rest
        .strip_prefix('\'')
        .ok_or_else(|| bad("expected a quoted type"))?;
    let (mf, rest) = rest
        .split_once('\'')
        .ok_or_else(|| bad("unterminated type"))?;
    let rest = rest
        .trim_start()
        .strip_prefix(',')
        .ok_or_else(|| bad("expected ',' after the type"))?;
    let params = numbers(rest, line, key)?;
    let shape = shape_of(mf, &params).map_err(|m| err(line, key, m))?;
    Ok(Term::new(valid(name), shape))
}

/// `1 -2 0, 1 (0.5) : 1` into FLL rule text.
fn rule_text(
    text: &str,
    line: usize,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<String, FisError> {
    let bad = |m: String| err(line, "rule", m);
    let (left, connective) = text
        .rsplit_once(':')
        .ok_or_else(|| bad("expected ': 1' (and) or ': 2' (or) at the end".into()))?;
    let or = match connective.trim() {
        "1" => false,
        "2" => true,
        c => {
            return Err(bad(format!(
                "connective must be 1 (and) or 2 (or), got '{c}'"
            )));
        }
    };
    let (left, weight) = match left.split_once('(') {
        Some((l, w)) => {
            let w = w
                .trim()
                .strip_suffix(')')
                .ok_or_else(|| bad("unclosed '(' of the weight".into()))?;
            (l, w.trim())
        }
        None => (left, "1"),
    };
    let weight = parse_f64(weight)
        .filter(|w| (0.0..=1.0).contains(w))
        .ok_or_else(|| bad(format!("weight must be a number in [0, 1], got '{weight}'")))?;
    let (ante, cons) = left
        .split_once(',')
        .ok_or_else(|| bad("expected ',' between inputs and outputs".into()))?;
    let index = |w: &str| -> Result<i64, FisError> {
        let v = parse_f64(w).ok_or_else(|| bad(format!("'{w}' is not an index")))?;
        if v.fract() != 0.0 || v.abs() > 1e9 {
            return Err(bad(format!(
                "'{w}' is not a whole index (hedges in .fis rules are not supported)"
            )));
        }
        Ok(v as i64)
    };
    let a: Vec<i64> = ante
        .split_whitespace()
        .map(index)
        .collect::<Result<_, _>>()?;
    let c: Vec<i64> = cons
        .split_whitespace()
        .map(index)
        .collect::<Result<_, _>>()?;
    if a.len() != inputs.len() || c.len() != outputs.len() {
        return Err(bad(format!(
            "expected {} input and {} output indices, got {} and {}",
            inputs.len(),
            outputs.len(),
            a.len(),
            c.len()
        )));
    }
    let mut props = Vec::new();
    for (v, &k) in inputs.iter().zip(&a) {
        if k == 0 {
            continue;
        }
        let t = v
            .terms
            .get(k.unsigned_abs() as usize - 1)
            .ok_or_else(|| bad(format!("input '{}' has no MF{}", v.name, k.abs())))?;
        let not = if k < 0 { "not " } else { "" };
        props.push(format!("{} is {not}{}", v.name, t.name));
    }
    if props.is_empty() {
        return Err(bad("a rule needs at least one input index".into()));
    }
    let mut conclusions = Vec::new();
    for (v, &k) in outputs.iter().zip(&c) {
        if k == 0 {
            continue;
        }
        if k < 0 {
            return Err(bad(format!(
                "'not' in the consequent of '{}' is not supported",
                v.name
            )));
        }
        let t = v
            .terms
            .get(k as usize - 1)
            .ok_or_else(|| bad(format!("output '{}' has no MF{k}", v.name)))?;
        conclusions.push(format!("{} is {}", v.name, t.name));
    }
    if conclusions.is_empty() {
        return Err(bad("a rule needs at least one output index".into()));
    }
    let mut s = format!(
        "if {} then {}",
        props.join(if or { " or " } else { " and " }),
        conclusions.join(" and ")
    );
    if weight != 1.0 {
        let _ = write!(s, " with {}", fmt_num(weight));
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIPPER: &str = "[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 -1, 3 (0.5) : 2
";

    #[test]
    fn imports_tipper_and_round_trips() {
        let e = Engine::from_fis(TIPPER).unwrap();
        assert_eq!(e.inputs().len(), 2);
        assert_eq!(
            e.rules()[2].to_string(),
            "if service is excellent or food is not rancid then tip is generous with 0.5"
        );
        assert_eq!(
            e.inputs()[0].terms()[1].shape,
            Shape::Gaussian {
                mean: 5.0,
                sigma: 1.5
            }
        );
        let again = Engine::from_fis(&e.to_fis().unwrap()).unwrap();
        assert_eq!(again, e);
    }

    #[test]
    fn errors_name_line_and_field() {
        let e = Engine::from_fis(&TIPPER.replace("[1.5 5]", "[1.5 x]")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (19, "MF2"));
        let e = Engine::from_fis(&TIPPER.replace("2 0, 2 (1) : 1", "2 0, 4 (1) : 1")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (39, "rule"));
        assert!(e.message.contains("no MF4"), "{e}");
        let e =
            Engine::from_fis(&TIPPER.replace("'trimf',[0 5 10]", "'trimf',[10 5 0]")).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (33, "MF1"), "{e}");
        let e = Engine::from_fis(&TIPPER.replace("NumRules=3", "NumRules=4")).unwrap_err();
        assert_eq!(e.field, "NumRules");
        assert!(Engine::from_fis("garbage").is_err());
        assert!(Engine::from_fis("").is_err());
    }
}
