//! How the library's enums are spelled on the command line. clap stays in `cli/`: the
//! navigation and batch layers name their values (`name()`), and this file tells clap, as one
//! value parser per enum (the enums live in other crates, so they cannot implement clap's
//! `ValueEnum` here).

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

use crate::generate::families::Family;
use crate::nav::controller_files::ControllerFormat;
use crate::nav::{ControllerKind, Method};

/// A parser that accepts exactly the spellings `possible` gives `variants` (aliases included)
/// and lists them, with their help, in `--help` and in the error for a wrong value.
fn enum_parser<T>(
    variants: &'static [T],
    possible: fn(&T) -> PossibleValue,
) -> impl TypedValueParser<Value = T>
where
    T: Copy + Send + Sync + 'static,
{
    PossibleValuesParser::new(variants.iter().map(possible)).try_map(move |name: String| {
        variants
            .iter()
            .find(|variant| possible(variant).matches(&name, false))
            .copied()
            .ok_or_else(|| format!("`{name}` is not one of the listed values"))
    })
}

/// `--method`, `--methods`.
pub fn method() -> impl TypedValueParser<Value = Method> {
    enum_parser(&Method::EVERY, |method| {
        let help = match method {
            Method::Proposed => {
                "fuzzy behaviour control with the virtual obstacle algorithm, plus an evidence \
                 grid of the readings that intermediate targets are planned over (the default)"
            }
            Method::Baseline => "the fuzzy virtual-targets method with random escape",
            Method::Paper => {
                "the proposed method as the paper describes it: no memory, no emergency layer"
            }
        };
        PossibleValue::new(method.name()).help(help)
    })
}

/// `--controller`: kebab case on the command line; the file names keep the snake case of
/// `name()`, accepted as an alias.
pub(crate) fn controller_kind() -> impl TypedValueParser<Value = ControllerKind> {
    enum_parser(&ControllerKind::ALL, |kind| match kind {
        ControllerKind::Behaviour => PossibleValue::new("behaviour"),
        ControllerKind::Motion => PossibleValue::new("motion"),
        ControllerKind::VirtualTargets => {
            PossibleValue::new("virtual-targets").alias("virtual_targets")
        }
    })
}

/// `--family`, `--families`.
pub fn family() -> impl TypedValueParser<Value = Family> {
    enum_parser(&Family::ALL, |family| {
        PossibleValue::new(family.name()).help(family.description())
    })
}

/// `--format` of `fis export`.
pub(crate) fn controller_format() -> impl TypedValueParser<Value = ControllerFormat> {
    enum_parser(
        &[ControllerFormat::Fll, ControllerFormat::Fis],
        |format| match format {
            ControllerFormat::Fll => PossibleValue::new("fll").help("fuzzylite language"),
            ControllerFormat::Fis => PossibleValue::new("fis").help("MATLAB Fuzzy Logic Toolbox"),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse<P: TypedValueParser>(parser: P, text: &str) -> Result<P::Value, clap::Error> {
        let command = clap::Command::new("fuzzynav");
        parser.parse_ref(&command, None, std::ffi::OsStr::new(text))
    }

    #[test]
    fn every_value_parses_back_from_its_name() {
        for method in Method::EVERY {
            assert_eq!(parse(self::method(), method.name()).unwrap(), method);
        }
        for family in Family::ALL {
            assert_eq!(parse(self::family(), family.name()).unwrap(), family);
        }
        for kind in ControllerKind::ALL {
            assert_eq!(parse(controller_kind(), kind.name()).unwrap(), kind);
        }
        assert_eq!(
            parse(controller_kind(), "virtual-targets").unwrap(),
            ControllerKind::VirtualTargets
        );
        assert_eq!(
            parse(controller_format(), "fis").unwrap(),
            ControllerFormat::Fis
        );
    }

    #[test]
    fn a_wrong_value_is_refused_with_the_possible_ones() {
        let error = parse(self::method(), "propsed").unwrap_err().to_string();
        assert!(
            error.contains("propsed") && error.contains("proposed"),
            "{error}"
        );
    }
}
