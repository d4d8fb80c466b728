//! Reading a `.fis` file: its sections and keys, each error placed on its line.

use super::super::engine::{
    Defuzzifier, Engine, EngineError, EngineParts, InputVariable, OutputVariable, RuleBlock,
};
use super::super::ops::{SNorm, TNorm};
use super::super::terms::Term;
use super::membership::{parse_mf, valid};
use super::rules::rule_text;
use super::{FIS_RESOLUTION, FisError, SNORM_NAMES, TNORM_NAMES, err, named};

fn unquote(v: &str, line: usize, key: &str) -> Result<String, FisError> {
    let v = v.trim();
    match v.strip_prefix('\'').and_then(|r| r.strip_suffix('\'')) {
        Some(inner) => Ok(inner.to_string()),
        None => Err(err(line, key, format!("expected a quoted string, got {v}"))),
    }
}

pub(super) fn numbers(v: &str, line: usize, key: &str) -> Result<Vec<f64>, FisError> {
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

pub(super) fn parse_f64(w: &str) -> Option<f64> {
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
}

fn sorted_lines(mfs: &[(usize, usize, Term)]) -> Vec<usize> {
    let mut v: Vec<(usize, usize)> = mfs.iter().map(|m| (m.0, m.1)).collect();
    v.sort_unstable();
    v.into_iter().map(|m| m.1).collect()
}
