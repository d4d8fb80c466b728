//! `fuzzynav gui [SCENARIO]` (and `fuzzynav` with no arguments): the window on a scenario,
//! with the robot driving from the first frame.

use std::path::PathBuf;

use anyhow::Context as _;

use crate::app::App;
use crate::app::options::{Present, ScenePath, WindowOptions};
use crate::app::runner::Speed;
use crate::scenario::Scenario;

/// Arguments of the window.
#[derive(Debug, Clone, clap::Args)]
pub struct GuiArgs {
    /// The scenario file, built-in name (`fuzzynav scenarios`) or ROS map (`.yaml`, `.pgm`,
    /// `.png`, imported as Open does) to open; the default scenario when omitted.
    pub scenario: Option<PathBuf>,
    /// Simulated seconds per real second at start (e.g. 0.5, 10); 0 means as fast as possible.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Open paused instead of driving at once.
    #[arg(long)]
    pub(crate) paused: bool,
    /// Follow the robot with the camera from the first frame (as the key F does).
    #[arg(long)]
    pub follow: bool,
    /// Show what the robot remembers and the route it follows from the first frame (as the
    /// key M does).
    #[arg(long)]
    pub memory: bool,
    /// How the scene is drawn (default composited, or FUZZYNAV_SCENE): the wgpu image
    /// composited into the frame, always as an egui image, or painted with egui shapes.
    #[arg(long, value_parser = ["composited", "image", "egui"])]
    pub scene: Option<String>,
    /// Plots without grid and background (default: on a software rasteriser only, or
    /// FUZZYNAV_LEAN_PLOTS=1|0).
    #[arg(long, value_parser = ["on", "off"])]
    pub lean_plots: Option<String>,
    /// MSAA samples of the scene (default: 4 on a GPU, 1 on a software rasteriser, or
    /// FUZZYNAV_MSAA).
    #[arg(long, value_parser = ["1", "4"])]
    pub msaa: Option<String>,
    /// Present mode (default fifo, or FUZZYNAV_PRESENT).
    #[arg(long, value_parser = ["fifo", "immediate", "mailbox"])]
    pub present: Option<String>,
    /// Turn off egui's anti-aliasing feathering (or FUZZYNAV_FEATHERING=0).
    #[arg(long)]
    pub(crate) no_feathering: bool,
    /// Turn on egui's dithering (or FUZZYNAV_DITHERING=1).
    #[arg(long)]
    pub(crate) dithering: bool,
    /// Print frame-time statistics every few seconds (or FUZZYNAV_FRAME_STATS=1).
    #[arg(long)]
    pub(crate) frame_stats: bool,
    #[command(flatten)]
    pub controllers: super::ControllerArgs,
}

impl GuiArgs {
    /// The window's options: the environment's switches, then the flags over them.
    pub(crate) fn window_options(&self) -> WindowOptions {
        let mut options = WindowOptions::from_env();
        match self.scene.as_deref() {
            Some("image") => options.scene = ScenePath::Image,
            Some("egui") => options.scene = ScenePath::Egui,
            Some(_) => options.scene = ScenePath::Composited,
            None => {}
        }
        if let Some(lean) = self.lean_plots.as_deref() {
            options.lean_plots = Some(lean == "on");
        }
        if let Some(samples) = self.msaa.as_deref() {
            options.msaa = samples.parse().ok();
        }
        match self.present.as_deref() {
            Some("immediate") => options.present = Present::Immediate,
            Some("mailbox") => options.present = Present::Mailbox,
            Some(_) => options.present = Present::Fifo,
            None => {}
        }
        options.feathering &= !self.no_feathering;
        options.dithering |= self.dithering;
        options.frame_stats |= self.frame_stats;
        options
    }
}

impl Default for GuiArgs {
    /// The default scenario at 1x, driving.
    fn default() -> Self {
        GuiArgs {
            scenario: None,
            speed: 1.0,
            paused: false,
            follow: false,
            memory: false,
            scene: None,
            lean_plots: None,
            msaa: None,
            present: None,
            no_feathering: false,
            dithering: false,
            frame_stats: false,
            controllers: super::ControllerArgs::default(),
        }
    }
}

/// Opens the window; returns when it is closed.
pub fn run(args: GuiArgs) -> anyhow::Result<()> {
    let options = args.window_options();
    let path = args
        .scenario
        .unwrap_or_else(|| PathBuf::from(super::DEFAULT_SCENARIO));
    // A ROS map opens as the window's Open imports it: over the default scene, unsaved.
    let map = crate::scenario::map::is_map_file(&path).then(|| path.clone());
    let first = if map.is_some() {
        PathBuf::from(super::DEFAULT_SCENARIO)
    } else {
        path
    };
    let (scenario, source) = Scenario::open(&first).context("cannot open the window")?;
    let mut app = App::with_controller_files(
        scenario,
        source.path().map(PathBuf::from),
        args.controllers.files(),
    )
    .context("cannot start the simulation")?;
    if let Some(map) = map
        && !app.open_now(&map)
    {
        let why = app.view.notice.as_ref().map(|n| n.text.clone());
        anyhow::bail!("cannot open the window: {}", why.unwrap_or_default());
    }
    app.session.runner.speed = if args.speed > 0.0 && args.speed.is_finite() {
        Speed::Factor(args.speed)
    } else {
        Speed::Fastest
    };
    app.session.runner.playing = !args.paused;
    if args.follow {
        app.view.toggle_follow();
    }
    app.view.show_memory = args.memory;
    app.set_recovery(crate::app::recovery::Recovery::from_env());
    crate::app::window::run(app, options)?;
    Ok(())
}
