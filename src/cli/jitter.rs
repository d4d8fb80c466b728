//! The flags that move a run's start and target and add sonar noise, shared by `batch`, `suite`
//! and `tune` so that each flag is declared, and worded, once.

use std::marker::PhantomData;

use super::arg_kinds::ArgKinds;

/// The default of `--start-jitter` and `--target-jitter` on one command.
pub(crate) trait PlacementDefault {
    /// The default distance (m), as `--help` shows it.
    const METRES: &'static str;
}

/// `batch`: the runs keep the start and target their files give, unless asked.
#[derive(Debug, Clone)]
pub(crate) struct AsWritten;

impl PlacementDefault for AsWritten {
    const METRES: &'static str = "0";
}

/// `suite` and `tune`: generated runs move a little, so a controller tuned under the jitter is
/// measured under it.
#[derive(Debug, Clone)]
pub(crate) struct Generated;

impl PlacementDefault for Generated {
    const METRES: &'static str = "0.2";
}

/// `--start-jitter`, `--target-jitter`, with the defaults `D` gives. (The default is text:
/// clap's `default_value_t` keeps one rendered default for every `D`.)
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct PlacementJitterArgs<D: PlacementDefault + Clone + Send + Sync + 'static> {
    /// Move the start by up to this much (m, uniform in a disc), per run.
    #[arg(long, default_value = D::METRES, metres())]
    pub(crate) start_jitter: f64,
    /// Move the target by up to this much (m), per run.
    #[arg(long, default_value = D::METRES, metres())]
    pub(crate) target_jitter: f64,
    #[arg(skip)]
    default: PhantomData<D>,
}

/// The disturbances of generated runs that `suite` and `tune` both take, with the same
/// defaults, so a controller tuned under them is measured under them.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct DisturbanceArgs {
    /// Sonar range noise standard deviation (m).
    #[arg(long, default_value_t = 0.02, metres())]
    pub(crate) sonar_noise: f64,
    #[command(flatten)]
    pub(crate) placement: PlacementJitterArgs<Generated>,
}

impl DisturbanceArgs {
    /// The jitter these flags ask for, obstacles left in place.
    pub fn jitter(&self, max_draws: u32) -> crate::batch::Jitter {
        crate::batch::Jitter {
            start_m: self.placement.start_jitter,
            target_m: self.placement.target_jitter,
            obstacle_m: 0.0,
            sonar_noise_std_m: Some(self.sonar_noise),
            max_draws,
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use crate::cli::{Cli, Command};

    #[test]
    fn each_command_gets_its_own_placement_default() {
        let parse = |args: &[&str]| Cli::try_parse_from(args).expect("parses").command;
        let Some(Command::Batch(batch)) = parse(&["fuzzynav", "batch", "s.ron"]) else {
            panic!("not batch");
        };
        let Some(Command::Suite(suite)) = parse(&["fuzzynav", "suite"]) else {
            panic!("not suite");
        };
        let batch = batch.placement;
        let suite = suite.disturbance.placement;
        assert_eq!((batch.start_jitter, batch.target_jitter), (0.0, 0.0));
        assert_eq!((suite.start_jitter, suite.target_jitter), (0.2, 0.2));
    }
}
