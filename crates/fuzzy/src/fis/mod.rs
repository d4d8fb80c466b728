//! MATLAB Fuzzy Logic Toolbox `.fis` import and export (Mamdani and Sugeno), with the
//! membership-function names MATLAB and fuzzylite use.
//!
//! A `.fis` file has one defuzzifier, aggregation and implication for the whole system, no
//! resolution (imports use fuzzylite's 100, which only matters in sampled mode), no
//! `lock-range` and no default value: what an FLL engine says about those is not written.
//!
//! Split by direction and part: `read.rs` (the file's sections and keys, [`Engine::from_fis`]),
//! `write.rs` ([`Engine::to_fis`]), `membership.rs` (membership-function names and parameter
//! orders, both ways) and `rules.rs` (rule lines, both ways).

mod membership;
mod read;
mod rules;
mod write;

use super::ops::{SNorm, TNorm};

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

pub use rules::FisRuleError;

/// Why an engine cannot be written as `.fis`: what in it the format cannot say.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FisExportError {
    /// `.fis` needs at least one output.
    #[error("cannot write as .fis: the engine has no output")]
    NoOutput,
    /// Two outputs with different defuzzifiers or aggregations.
    #[error(
        "cannot write as .fis: outputs '{first}' and '{other}' differ in defuzzifier or aggregation (.fis has one for the system)"
    )]
    OutputsDiffer {
        /// The first output.
        first: String,
        /// The one that differs from it.
        other: String,
    },
    /// A term kind without a `.fis` membership function.
    #[error("cannot write as .fis: term '{term}' has no .fis form")]
    Term {
        /// The term's name.
        term: String,
    },
    /// A rule that is not a flat `and` or `or` of `x is [not] t`.
    #[error("cannot write as .fis: rule {number} ('{text}'): {problem}")]
    Rule {
        /// 1-based rule number.
        number: usize,
        /// The rule's text.
        text: String,
        /// What has no `.fis` form.
        problem: FisRuleError,
    },
}

/// The resolution given to integral defuzzifiers of imported systems (fuzzylite's default).
pub const FIS_RESOLUTION: u32 = 100;

pub(super) fn err(line: usize, field: &str, message: impl Into<String>) -> FisError {
    FisError {
        line,
        field: field.to_string(),
        message: message.into(),
    }
}

pub(super) const TNORM_NAMES: [(&str, TNorm); 7] = [
    ("min", TNorm::Minimum),
    ("prod", TNorm::AlgebraicProduct),
    ("bounded_difference", TNorm::BoundedDifference),
    ("drastic_product", TNorm::DrasticProduct),
    ("einstein_product", TNorm::EinsteinProduct),
    ("hamacher_product", TNorm::HamacherProduct),
    ("nilpotent_minimum", TNorm::NilpotentMinimum),
];

pub(super) const SNORM_NAMES: [(&str, SNorm); 9] = [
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
pub(super) fn named<T: Copy>(table: &[(&str, T)], name: &str) -> Option<T> {
    table.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

pub(super) fn tnorm_name(t: TNorm) -> &'static str {
    name_of(&TNORM_NAMES, &t)
}

pub(super) fn snorm_name(t: SNorm) -> &'static str {
    name_of(&SNORM_NAMES, &t)
}

#[cfg(test)]
mod tests {
    use super::super::engine::Engine;
    use super::super::terms::Shape;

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
