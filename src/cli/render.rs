//! `fuzzynav render SCENARIO -o out.png`: run a scenario headless and save the final frame.

use std::path::PathBuf;

use anyhow::Context;

use crate::nav::Method;
use crate::sim::{Simulation, StepStatus};

/// Arguments of `fuzzynav render`.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    /// Where to write the PNG.
    #[arg(short = 'o', long = "output", default_value = "scene.png")]
    pub output: PathBuf,
    /// Image size as WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x800", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Navigation method that drives the robot.
    #[arg(long, value_enum, default_value_t = Method::Proposed)]
    pub method: Method,
    /// Render the state at this simulated time (s).
    #[arg(long = "time-s", value_name = "T", conflicts_with = "until_end")]
    pub time_s: Option<f64>,
    /// Run until the simulation ends (the default when --time-s is not given).
    #[arg(long)]
    pub until_end: bool,
    /// Use the software rasterizer (lavapipe/llvmpipe) for a reproducible image; the same as
    /// FUZZYNAV_SOFTWARE_RENDER=1.
    #[arg(long)]
    pub software: bool,
}

/// Parses "1280x800" (also "1280X800") into (width, height).
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, e.g. 1280x800, got {text:?}"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (1..=16384).contains(v))
            .ok_or_else(|| format!("{s:?} is not a size between 1 and 16384 px"))
    };
    Ok((parse(w)?, parse(h)?))
}

/// Steps `sim` to the requested time, or to its end.
pub fn advance(sim: &mut Simulation, time_s: Option<f64>) {
    match time_s {
        Some(t) => {
            // Compare with half a step of slack so T = 12.0 stops after the step ending at 12.0.
            let half_step = sim.config().dt * 0.5;
            while sim.time() + half_step < t {
                if let StepStatus::Finished(_) = sim.step() {
                    break;
                }
            }
        }
        None => {
            sim.run_to_end();
        }
    }
}

/// Loads the scenario, runs it headless and renders the final state to `args.output`.
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let mut sim = build_simulation(args)?;
    advance(&mut sim, args.time_s);
    let mut options = crate::render::HeadlessOptions::from_env();
    options.software |= args.software;
    crate::render::render_simulation_png_with(&sim, args.size, &args.output, options)
        .with_context(|| format!("rendering {}", args.output.display()))?;
    Ok(())
}

/// Loads the scenario and builds its simulation with the requested method.
fn build_simulation(args: &RenderArgs) -> anyhow::Result<Simulation> {
    let scenario = crate::scenario::Scenario::load(&args.scenario)?;
    let controllers = crate::nav::Controllers::defaults().context("the embedded controllers")?;
    Ok(crate::experiment::build_simulation(
        &scenario,
        args.method,
        None,
        &controllers,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1280x800"), Ok((1280, 800)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        assert!(parse_size("1280").is_err());
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("ax10").is_err());
    }
}
