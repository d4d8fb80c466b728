//! Navigation methods behind the [`fuzzynav_sim::Navigator`] trait: the paper's proposed method
//! (fuzzy behaviour control + virtual obstacle algorithm) and its baseline (fuzzy virtual
//! targets). Both read the world only through the sonar readings.

pub mod baseline;
pub mod controller_files;
pub mod controllers;
pub mod memory;
pub mod perception;
pub mod planner;
pub mod proposed;
pub mod ring;

use serde::{Deserialize, Serialize};

pub use baseline::BaselineNavigator;
pub use controller_files::{ControllerFileError, ControllerFiles};
pub use controllers::{BindError, ControllerKind, Controllers};
pub use perception::Perception;
pub use proposed::{Behaviour, ProposedNavigator};

use fuzzynav_sim::Navigator;

/// Which navigation method drives the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Fuzzy behaviour control with the virtual obstacle algorithm (the paper's method).
    #[default]
    Proposed,
    /// The fuzzy virtual-targets method with random escape (the paper's reference [18]).
    Baseline,
    /// The proposed method as the paper describes it: no memory-guided intermediate targets
    /// and no emergency layer. README's reproduction table is measured with it.
    Paper,
}

impl Method {
    /// The default comparison, in the order tables list them.
    pub const ALL: [Method; 2] = [Method::Proposed, Method::Baseline];

    /// Every method, in the order tables list them.
    pub const EVERY: [Method; 3] = [Method::Proposed, Method::Baseline, Method::Paper];

    /// The lower-case name used in files, tables and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Proposed => "proposed",
            Method::Baseline => "baseline",
            Method::Paper => "paper",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A method's navigator as its concrete type. The one place that decides which navigator a
/// method gets: [`build_navigator`] boxes it for the simulation, and the window wraps it to
/// reach method-specific state (swap a tuned controller in, read what a controller saw)
/// without a downcast. A new method is added here and nowhere else.
#[derive(Debug, Clone)]
pub enum MethodNavigator {
    /// The proposed method, with or without its additions ([`Method::Proposed`],
    /// [`Method::Paper`]).
    Proposed(Box<ProposedNavigator>),
    /// The baseline ([`Method::Baseline`]).
    Baseline(Box<BaselineNavigator>),
}

impl MethodNavigator {
    /// Builds the navigator of a method. `seed` drives the baseline's random escape; the
    /// proposed method is deterministic without it. Fails only when a (tuned) controller lacks
    /// a variable the method feeds.
    pub fn new(
        method: Method,
        controllers: &Controllers,
        seed: u64,
    ) -> Result<MethodNavigator, BindError> {
        Ok(match method {
            Method::Proposed => {
                MethodNavigator::Proposed(Box::new(ProposedNavigator::new(controllers)?))
            }
            Method::Baseline => {
                MethodNavigator::Baseline(Box::new(BaselineNavigator::new(controllers, seed)?))
            }
            Method::Paper => {
                MethodNavigator::Proposed(Box::new(ProposedNavigator::paper(controllers)?))
            }
        })
    }

    /// The navigator behind the trait, for callers that only need what every method offers.
    pub fn navigator(&self) -> &dyn Navigator {
        match self {
            MethodNavigator::Proposed(nav) => nav.as_ref(),
            MethodNavigator::Baseline(nav) => nav.as_ref(),
        }
    }

    /// Mutable access to the navigator behind the trait; see [`MethodNavigator::navigator`].
    pub fn navigator_mut(&mut self) -> &mut dyn Navigator {
        match self {
            MethodNavigator::Proposed(nav) => nav.as_mut(),
            MethodNavigator::Baseline(nav) => nav.as_mut(),
        }
    }

    /// The navigator boxed for the simulation, without a wrapper around it.
    pub(crate) fn into_boxed(self) -> Box<dyn Navigator> {
        match self {
            MethodNavigator::Proposed(nav) => nav,
            MethodNavigator::Baseline(nav) => nav,
        }
    }
}

/// Builds the navigator of a method, boxed for the simulation (see [`MethodNavigator::new`]).
pub fn build_navigator(
    method: Method,
    controllers: &Controllers,
    seed: u64,
) -> Result<Box<dyn Navigator>, BindError> {
    MethodNavigator::new(method, controllers, seed).map(MethodNavigator::into_boxed)
}
