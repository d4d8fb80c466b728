//! `fuzzynav render SCENARIO -o out.png`: run a scenario headless and save the final frame;
//! `--animate out.gif|out.apng` saves the whole run as an animation.

use std::ops::RangeInclusive;
use std::path::PathBuf;
use std::str::FromStr;

use anyhow::Context;

use crate::nav::Method;
use crate::sim::{Simulation, StepStatus};

/// Arguments of `fuzzynav render`.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderArgs {
    /// The scenario file (RON) or a built-in name (`fuzzynav scenarios`).
    pub scenario: PathBuf,
    /// Where to write the PNG of the final state (default scene.png, unless --animate is
    /// given alone).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Write the whole run as an animation: `.gif` or `.apng`.
    #[arg(long, value_name = "OUT.gif|OUT.apng")]
    pub animate: Option<PathBuf>,
    /// Frames per second of the animation.
    #[arg(long, default_value_t = 20)]
    pub fps: u32,
    /// Simulation steps per animation frame (10 steps of 0.01 s at 20 fps: twice real time).
    #[arg(long, default_value_t = 10, value_name = "K")]
    pub every: u64,
    /// Image size as WIDTHxHEIGHT (default 1280x800, and 640x400 for --animate).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Never draw the animation's progress bar (drawn only when standard error is a terminal).
    #[arg(long)]
    pub(crate) no_progress: bool,
    /// Navigation method that drives the robot; defaults to the scenario's `method` (so a
    /// failure written by `suite --render-failures` renders the method that failed).
    #[arg(long, value_parser = super::values::method())]
    pub method: Option<Method>,
    /// Render the state at this simulated time (s).
    #[arg(
        long = "time-s",
        value_name = "T",
        conflicts_with = "until_end",
        allow_negative_numbers = true
    )]
    pub time_s: Option<f64>,
    /// Run until the simulation ends (the default when --time-s is not given).
    #[arg(long)]
    pub(crate) until_end: bool,
    /// Use the software rasterizer (lavapipe/llvmpipe) for a reproducible image; the same as
    /// FUZZYNAV_SOFTWARE_RENDER=1.
    #[arg(long)]
    pub software: bool,
    /// Also draw what the robot remembers (occupied cells of its evidence grid, darker where
    /// echoes from different directions agree) and the route it follows, as a thin line: what
    /// explains a detour or a time-out.
    #[arg(long)]
    pub memory: bool,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

/// Which part of a `WxH` argument was refused, so that each option words it its own way.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum SizeError {
    /// There is no `x` (or `X`) between two sides.
    NotWxH,
    /// A side, as written, that is no whole number in the allowed range.
    Side(String),
}

/// Parses "1280x800" (also "1280X800") into (width, height), each side in `sides`: the one
/// `WxH` parser of the image sizes (`u32`) and the surface's sample counts (`usize`).
pub(crate) fn parse_wxh<T: FromStr + PartialOrd>(
    text: &str,
    sides: RangeInclusive<T>,
) -> Result<(T, T), SizeError> {
    let (w, h) = text.split_once(['x', 'X']).ok_or(SizeError::NotWxH)?;
    let parse = |s: &str| {
        s.trim()
            .parse::<T>()
            .ok()
            .filter(|v| sides.contains(v))
            .ok_or_else(|| SizeError::Side(s.to_owned()))
    };
    Ok((parse(w)?, parse(h)?))
}

/// The image size of `render` and `suite --render-failures`, 1 to 16384 px a side.
pub(crate) fn parse_size(text: &str) -> Result<(u32, u32), String> {
    parse_wxh(text, 1..=16384).map_err(|e| match e {
        SizeError::NotWxH => format!("expected WIDTHxHEIGHT, e.g. 1280x800, got {text:?}"),
        SizeError::Side(s) => format!("{s:?} is not a size between 1 and 16384 px"),
    })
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

/// The default PNG when neither -o nor --animate is given.
pub(crate) const DEFAULT_OUTPUT: &str = "scene.png";

/// Loads the scenario, runs it headless and renders the final state to the PNG and/or the
/// whole run to the animation asked for; nothing else is written.
pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let mut adapter = crate::render::HeadlessOptions::from_env();
    adapter.software |= args.software;
    if let Some(path) = &args.animate {
        animate(args, path, adapter)?;
    }
    let output = match (&args.output, &args.animate) {
        (Some(path), _) => Some(path.clone()),
        (None, None) => Some(PathBuf::from(DEFAULT_OUTPUT)),
        (None, Some(_)) => None,
    };
    if let Some(output) = output {
        let mut sim = build_simulation(args)?;
        advance(&mut sim, args.time_s);
        let size = args.size.unwrap_or((1280, 800));
        let options = crate::render::RenderOptions {
            memory: args.memory,
            ..crate::render::RenderOptions::default()
        };
        crate::render::render_simulation_png_with(&sim, size, &output, adapter, &options)
            .with_context(|| format!("rendering {}", output.display()))?;
    }
    Ok(())
}

/// Writes the run (to the end, or to --time-s) as an animation, with a progress bar on a
/// terminal.
fn animate(
    args: &RenderArgs,
    path: &std::path::Path,
    adapter: crate::render::HeadlessOptions,
) -> anyhow::Result<()> {
    use crate::render::animation::{AnimationFormat, AnimationOptions, record_animation};
    AnimationFormat::from_path(path)?;
    let (scenario, controllers) = load(args)?;
    let method = args.method.unwrap_or(scenario.method);
    // Fail on a bad controller binding here, not inside the recording's closure.
    crate::experiment::build_simulation(&scenario, method, None, &controllers)?;
    let make = || {
        let mut config = scenario.simulation_config();
        if let Some(t) = args.time_s {
            config.max_time = config.max_time.min(t);
        }
        let navigator = crate::nav::build_navigator(method, &controllers, config.seed)
            .expect("the binding succeeded a moment ago with the same controllers");
        Simulation::new(config, navigator)
    };
    let options = AnimationOptions {
        size: args.size.unwrap_or((640, 400)),
        fps: args.fps,
        every_steps: args.every,
        adapter,
        memory: args.memory,
    };
    let bar = progress_bar(!args.no_progress);
    let stats = record_animation(make, path, options, |done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })
    .with_context(|| format!("writing {}", path.display()))?;
    bar.finish_and_clear();
    super::print_out(&format!(
        "{}: {} frames of {} steps, {:.1} s at {} fps, {} KiB\n",
        path.display(),
        stats.frames,
        stats.steps,
        stats.frames as f64 / f64::from(args.fps),
        args.fps,
        stats.bytes.div_ceil(1024)
    ))
}

/// Frames drawn against frames to draw, on standard error and only on a terminal.
fn progress_bar(wanted: bool) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !(wanted && std::io::stderr().is_terminal()) {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        None,
        indicatif::ProgressDrawTarget::stderr_with_hz(4),
    );
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames  {per_sec}  eta {eta}")
    {
        bar.set_style(style);
    }
    bar
}

/// The scenario and the controllers it runs with.
fn load(args: &RenderArgs) -> anyhow::Result<(crate::scenario::Scenario, crate::nav::Controllers)> {
    let (scenario, source) = crate::scenario::Scenario::open(&args.scenario)?;
    let controllers = args.controllers.for_scenario(&scenario, &source)?;
    Ok((scenario, controllers))
}

/// Loads the scenario and builds its simulation with the requested method.
fn build_simulation(args: &RenderArgs) -> anyhow::Result<Simulation> {
    let (scenario, controllers) = load(args)?;
    let method = args.method.unwrap_or(scenario.method);
    Ok(crate::experiment::build_simulation(
        &scenario,
        method,
        None,
        &controllers,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scenarios_method_drives_unless_one_is_named() {
        use clap::Parser;
        let dir = std::env::temp_dir().join(format!("fuzzynav-render-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("baseline.ron");
        let text = std::fs::read_to_string("scenarios/u_trap.ron").unwrap();
        let with_method = text.replacen("seed:", "method: baseline,\n    seed:", 1);
        std::fs::write(&path, with_method).unwrap();
        let args = |extra: &[&str]| {
            let mut argv = vec!["fuzzynav", "render", path.to_str().unwrap()];
            argv.extend_from_slice(extra);
            match crate::cli::Cli::try_parse_from(argv).unwrap_or_else(|e| panic!("{e}")) {
                crate::cli::Cli {
                    command: Some(crate::cli::Command::Render(args)),
                } => args,
                other => panic!("{other:?}"),
            }
        };
        let sim = build_simulation(&args(&[])).unwrap();
        assert_eq!(sim.navigator().name(), "baseline");
        let sim = build_simulation(&args(&["--method", "proposed"])).unwrap();
        assert_eq!(sim.navigator().name(), "proposed");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1280x800"), Ok((1280, 800)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        assert!(parse_size("1280").is_err());
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("ax10").is_err());
    }
}
