//! The native window: a winit event loop, a wgpu surface, egui-winit for input and
//! egui-wgpu for painting. Each frame runs [`App::ui`] once (which advances the simulation by
//! the real time elapsed), renders the scene layer, paints egui and presents.
//!
//! [`WindowOptions::frame_stats`] prints the mean and 95th-percentile frame interval and frame
//! work time every few seconds, to check the window holds 60 fps.

use std::sync::Arc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use super::gpu::{self, Gpu, PaintTimes};
use super::options::WindowOptions;
use super::state::App;

/// What to do when the window cannot start: the message names the packages to install.
#[derive(Debug, thiserror::Error)]
pub enum WindowError {
    /// No wgpu adapter (no Vulkan or GL driver).
    #[error(
        "no graphics adapter found ({0}). Install a Vulkan or OpenGL driver, e.g. on Debian/Ubuntu: \
         `apt-get install mesa-vulkan-drivers libvulkan1` (software Vulkan, lavapipe) or \
         `libgl1-mesa-dri libegl-mesa0` (software OpenGL)"
    )]
    NoAdapter(String),
    /// The GPU device, the surface or the event loop failed.
    #[error("{0}")]
    Setup(String),
}

/// Frame timing collected for [`WindowOptions::frame_stats`].
struct FrameStats {
    enabled: bool,
    /// Sums (ms) of: egui pass (UI + stepping), acquire, tessellate, encode, submit + present.
    phase_sums: [f64; 5],
    /// egui draw calls and vertices of the last frame.
    last_counts: (usize, usize),
    intervals_ms: Vec<f64>,
    work_ms: Vec<f64>,
    last_frame: Option<Instant>,
    last_report: Instant,
}

impl FrameStats {
    fn new(enabled: bool) -> FrameStats {
        FrameStats {
            enabled,
            phase_sums: [0.0; 5],
            last_counts: (0, 0),
            intervals_ms: Vec::new(),
            work_ms: Vec::new(),
            last_frame: None,
            last_report: Instant::now(),
        }
    }

    fn phases(&mut self, ui: Duration, times: PaintTimes) {
        self.last_counts = (times.primitives, times.vertices);
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        for (sum, d) in self.phase_sums.iter_mut().zip([
            ui,
            times.acquire,
            times.tessellate,
            times.encode,
            times.submit_present,
        ]) {
            *sum += ms(d);
        }
    }

    fn record(&mut self, started: Instant, app: &App) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        self.work_ms
            .push(now.duration_since(started).as_secs_f64() * 1e3);
        if let Some(previous) = self.last_frame {
            self.intervals_ms
                .push(started.duration_since(previous).as_secs_f64() * 1e3);
        }
        self.last_frame = Some(started);
        if now.duration_since(self.last_report) >= Duration::from_secs(3) {
            let (interval_mean, interval_p95) = mean_p95(&mut self.intervals_ms);
            let (work_mean, work_p95) = mean_p95(&mut self.work_ms);
            let fps = if interval_mean > 0.0 {
                1e3 / interval_mean
            } else {
                0.0
            };
            eprintln!(
                "frame stats: {} frames, interval mean {interval_mean:.2} ms p95 {interval_p95:.2} ms \
                 ({fps:.1} fps), work mean {work_mean:.2} ms p95 {work_p95:.2} ms, sim t = {:.2} s, \
                 {:.0} steps/s, speed {}",
                self.work_ms.len(),
                app.session.runner.primary.sim.time(),
                app.session.runner.steps_per_second(),
                app.session.runner.speed.label(),
            );
            let n = self.work_ms.len().max(1) as f64;
            let [ui, acquire, tessellate, encode, present] = self.phase_sums.map(|v| v / n);
            eprintln!(
                "  per frame: ui+sim {ui:.2} ms, acquire {acquire:.2} ms, tessellate {tessellate:.2} ms, \
                 encode {encode:.2} ms, submit+present {present:.2} ms; egui draw calls {}, vertices {}",
                self.last_counts.0, self.last_counts.1,
            );
            self.phase_sums = [0.0; 5];
            self.intervals_ms.clear();
            self.work_ms.clear();
            self.last_report = now;
        }
    }
}

/// Mean and 95th percentile of `values` (sorts them).
fn mean_p95(values: &mut [f64]) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    values.sort_by(f64::total_cmp);
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let index = ((values.len() as f64 * 0.95).ceil() as usize).clamp(1, values.len()) - 1;
    (mean, values[index])
}

struct Running {
    window: Arc<Window>,
    gpu: Gpu,
    egui_state: egui_winit::State,
    title: String,
}

struct Shell {
    app: App,
    context: egui::Context,
    running: Option<Running>,
    error: Option<WindowError>,
    stats: FrameStats,
    options: WindowOptions,
}

/// Opens the window on `app`, drawn as `options` say, and runs until it is closed.
pub fn run(mut app: App, options: WindowOptions) -> Result<(), WindowError> {
    app.view.panels_on_cleared_frame = true;
    let event_loop = EventLoop::new().map_err(|e| {
        WindowError::Setup(format!(
            "cannot open a window ({e}); is DISPLAY set? Headless machines can use \
             `xvfb-run -a fuzzynav` (apt-get install xvfb)"
        ))
    })?;
    event_loop.set_control_flow(ControlFlow::Wait);
    let context = egui::Context::default();
    if !options.feathering {
        context.tessellation_options_mut(|o| o.feathering = false);
    }
    let mut shell = Shell {
        app,
        context,
        running: None,
        error: None,
        stats: FrameStats::new(options.frame_stats),
        options,
    };
    event_loop
        .run_app(&mut shell)
        .map_err(|e| WindowError::Setup(format!("the event loop failed: {e}")))?;
    match shell.error {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

impl Shell {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<Running, WindowError> {
        let attributes = Window::default_attributes()
            .with_title(self.app.document.title())
            .with_inner_size(winit::dpi::LogicalSize::new(1280.0, 800.0));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| WindowError::Setup(format!("cannot create the window: {e}")))?,
        );
        let size = window.inner_size();
        let gpu = gpu::Gpu::for_window(
            event_loop,
            window.clone(),
            [size.width, size.height],
            &self.options,
        )?;
        // Lean plots on a software rasteriser unless the options say otherwise.
        self.app.view.lean_plots = self.options.lean_plots.unwrap_or(gpu.software());
        let egui_state = egui_winit::State::new(
            self.context.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.max_texture_side()),
        );
        Ok(Running {
            title: self.app.document.title(),
            window,
            gpu,
            egui_state,
        })
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) {
        let started = Instant::now();
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let input = running.egui_state.take_egui_input(&running.window);
        let app = &mut self.app;
        let output = self.context.run_ui(input, |ui| app.ui(ui));
        let ui_done = Instant::now();
        running
            .egui_state
            .handle_platform_output(&running.window, output.platform_output.clone());
        let pixels_per_point = output.pixels_per_point;
        let times = running
            .gpu
            .paint(&self.context, output, pixels_per_point, app);
        self.stats.phases(ui_done.duration_since(started), times);
        let title = app.document.title();
        if title != running.title {
            running.window.set_title(&title);
            running.title = title;
        }
        if app.view.quit_confirmed {
            event_loop.exit();
            return;
        }
        if app.session.runner.playing || self.context.has_requested_repaint() {
            running.window.request_redraw();
        }
        self.stats.record(started, app);
    }
}

impl ApplicationHandler for Shell {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.start(event_loop) {
            Ok(running) => {
                running.window.request_redraw();
                self.running = Some(running);
            }
            Err(error) => {
                self.error = Some(error);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(running) = self.running.as_mut() else {
            return;
        };
        let response = running.egui_state.on_window_event(&running.window, &event);
        match event {
            WindowEvent::CloseRequested => {
                self.app.request_quit();
                if self.app.view.quit_confirmed {
                    event_loop.exit();
                } else {
                    running.window.request_redraw();
                }
            }
            WindowEvent::Resized(size) => {
                running.gpu.resize([size.width, size.height]);
                running.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.frame(event_loop),
            _ => {
                if response.repaint {
                    running.window.request_redraw();
                }
            }
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(running) = &self.running
            && self.app.session.runner.playing
        {
            running.window.request_redraw();
        }
    }
}
