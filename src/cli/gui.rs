//! `fuzzynav gui [SCENARIO]` (and `fuzzynav` with no arguments): the window on a scenario,
//! with the robot driving from the first frame.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::app::App;
use crate::app::runner::Speed;
use crate::scenario::Scenario;

/// Arguments of the window.
#[derive(Debug, Clone, clap::Args)]
pub struct GuiArgs {
    /// The scenario to open; the default scenario when omitted.
    pub scenario: Option<PathBuf>,
    /// Simulated seconds per real second at start (e.g. 0.5, 10); 0 means as fast as possible.
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Open paused instead of driving at once.
    #[arg(long)]
    pub paused: bool,
}

impl Default for GuiArgs {
    /// The default scenario at 1x, driving.
    fn default() -> Self {
        GuiArgs {
            scenario: None,
            speed: 1.0,
            paused: false,
        }
    }
}

/// Opens the window; returns when it is closed.
pub fn run(args: GuiArgs) -> anyhow::Result<()> {
    let path = args
        .scenario
        .unwrap_or_else(|| PathBuf::from(super::DEFAULT_SCENARIO));
    let scenario = Scenario::load(&path).context("cannot open the window")?;
    let mut app = App::new(scenario, Some(path)).context("cannot start the simulation")?;
    app.runner.speed = if args.speed > 0.0 && args.speed.is_finite() {
        Speed::Factor(args.speed)
    } else {
        Speed::Fastest
    };
    app.runner.playing = !args.paused;
    crate::app::window::run(app)?;
    Ok(())
}
