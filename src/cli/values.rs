//! How the library's enums are spelled on the command line. clap stays in `cli/`: the
//! navigation and batch layers name their values (`name()`), and this file tells clap.

use clap::ValueEnum;
use clap::builder::PossibleValue;

use crate::generate::families::Family;
use crate::nav::controller_files::ControllerFormat;
use crate::nav::{ControllerKind, Method};

impl ValueEnum for Method {
    fn value_variants<'a>() -> &'a [Self] {
        &Method::EVERY
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        let help = match self {
            Method::Proposed => {
                "fuzzy behaviour control with the virtual obstacle algorithm, plus an evidence \
                 grid of the readings that intermediate targets are planned over (the default)"
            }
            Method::Baseline => "the fuzzy virtual-targets method with random escape",
            Method::Paper => {
                "the proposed method as the paper describes it: no memory, no emergency layer"
            }
        };
        Some(PossibleValue::new(self.name()).help(help))
    }
}

impl ValueEnum for ControllerKind {
    fn value_variants<'a>() -> &'a [Self] {
        &ControllerKind::ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        // Kebab case on the command line; the file names keep the snake case of `name()`.
        let value = match self {
            ControllerKind::Behaviour => PossibleValue::new("behaviour"),
            ControllerKind::Motion => PossibleValue::new("motion"),
            ControllerKind::VirtualTargets => {
                PossibleValue::new("virtual-targets").alias("virtual_targets")
            }
        };
        Some(value)
    }
}

impl ValueEnum for Family {
    fn value_variants<'a>() -> &'a [Self] {
        &Family::ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.name()).help(self.description()))
    }
}

impl ValueEnum for ControllerFormat {
    fn value_variants<'a>() -> &'a [Self] {
        &[ControllerFormat::Fll, ControllerFormat::Fis]
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(match self {
            ControllerFormat::Fll => PossibleValue::new("fll").help("fuzzylite language"),
            ControllerFormat::Fis => PossibleValue::new("fis").help("MATLAB Fuzzy Logic Toolbox"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_parses_back_from_its_name() {
        for method in Method::EVERY {
            assert_eq!(Method::from_str(method.name(), false), Ok(method));
        }
        for family in Family::ALL {
            assert_eq!(Family::from_str(family.name(), false), Ok(family));
        }
        for kind in ControllerKind::ALL {
            assert_eq!(ControllerKind::from_str(kind.name(), false), Ok(kind));
        }
        assert_eq!(
            ControllerKind::from_str("virtual-targets", false),
            Ok(ControllerKind::VirtualTargets)
        );
    }
}
