//! The control-surface view of the shown controller: any output over any two inputs as a heat
//! map with contours, the other inputs held at their live values or set with sliders, and the
//! robot's operating point with its recent trail on top. The surface is recomputed only when
//! the engine or what it is drawn at changes.

use std::collections::VecDeque;
use std::sync::Arc;

use egui::{Color32, Pos2, Rect, Stroke, Ui, Vec2};

use crate::fuzzy::Engine;
use fuzzynav_fuzzy::surface::{Surface, SurfaceSpec};

/// Samples along each axis in the window (the texture is stretched, linearly filtered).
const SAMPLES: usize = 48;
/// Operating points kept in the trail.
const TRAIL: usize = 240;
/// A held live input moves the surface only by this fraction of its range or more, so a
/// driving robot does not recompute it every frame for invisible changes.
const HELD_QUANTUM: f64 = 1.0 / 100.0;

/// The view's choices and its cached picture.
#[derive(Default)]
pub struct SurfaceState {
    /// Whether the view is shown.
    pub open: bool,
    /// Output drawn, inputs on x and y (indices into the engine).
    pub output: usize,
    /// Input on the horizontal axis.
    pub x: usize,
    /// Input on the vertical axis.
    pub y: usize,
    /// Per input: `None` follows the live value, `Some(v)` holds it at `v`.
    pub held: Vec<Option<f64>>,
    /// The robot's recent operating points in (x, y).
    trail: VecDeque<[f64; 2]>,
    /// The surface drawn, with what it was computed from.
    cache: Option<Cached>,
    /// How many times the surface was computed (tests read it to see an update).
    pub computed: u64,
}

struct Cached {
    engine: Arc<Engine>,
    spec: SurfaceSpec,
    surface: Surface,
    texture: egui::TextureHandle,
}

impl std::fmt::Debug for SurfaceState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SurfaceState")
            .field("open", &self.open)
            .field("output", &self.output)
            .field("x", &self.x)
            .field("y", &self.y)
            .field("held", &self.held)
            .field("computed", &self.computed)
            .finish_non_exhaustive()
    }
}

impl Clone for SurfaceState {
    /// The choices only: a clone recomputes its picture.
    fn clone(&self) -> Self {
        SurfaceState {
            open: self.open,
            output: self.output,
            x: self.x,
            y: self.y,
            held: self.held.clone(),
            trail: self.trail.clone(),
            cache: None,
            computed: 0,
        }
    }
}

impl SurfaceState {
    /// The surface shown now, if one was drawn.
    pub fn surface(&self) -> Option<&Surface> {
        self.cache.as_ref().map(|c| &c.surface)
    }

    /// Forgets the choices that belong to another controller.
    pub fn reset_for(&mut self, engine: &Engine) {
        let n = engine.inputs().len();
        self.output = 0;
        self.x = 0;
        self.y = usize::from(n > 1);
        self.held = vec![None; n];
        self.trail.clear();
        self.cache = None;
    }

    /// Keeps the choices valid for `engine` (a controller may be swapped for another).
    fn fit(&mut self, engine: &Engine) {
        let n = engine.inputs().len();
        if self.held.len() != n
            || self.x >= n
            || self.y >= n
            || self.output >= engine.outputs().len()
        {
            self.reset_for(engine);
        }
    }
}

/// Draws the view; `live` is the controller's inputs at the last step, in engine order.
pub(super) fn surface_ui(
    ui: &mut Ui,
    state: &mut SurfaceState,
    engine: &Arc<Engine>,
    live: Option<&[f64]>,
) {
    state.fit(engine);
    if engine.inputs().len() < 2 || engine.outputs().is_empty() {
        ui.weak("a surface needs two inputs and an output");
        return;
    }
    choices_ui(ui, state, engine, live);
    let spec = spec_of(state, engine, live);
    let stale = state
        .cache
        .as_ref()
        .is_none_or(|c| !Arc::ptr_eq(&c.engine, engine) || c.spec != spec);
    if stale {
        match Surface::compute(engine, &spec) {
            Ok(surface) => {
                let image = egui::ColorImage::from_rgba_unmultiplied(
                    [surface.samples.0, surface.samples.1],
                    &surface.rgba(),
                );
                let texture = match state.cache.take() {
                    Some(mut c) => {
                        c.texture.set(image, egui::TextureOptions::LINEAR);
                        c.texture
                    }
                    None => ui.ctx().load_texture(
                        "control surface",
                        image,
                        egui::TextureOptions::LINEAR,
                    ),
                };
                state.computed += 1;
                state.cache = Some(Cached {
                    engine: engine.clone(),
                    spec,
                    surface,
                    texture,
                });
            }
            Err(problem) => {
                ui.colored_label(Color32::from_rgb(255, 110, 110), problem.to_string());
                return;
            }
        }
    }
    if let Some(values) = live {
        let point = [values[state.x], values[state.y]];
        if point.iter().all(|v| v.is_finite()) && state.trail.back() != Some(&point) {
            state.trail.push_back(point);
            if state.trail.len() > TRAIL {
                state.trail.pop_front();
            }
        }
    }
    picture_ui(ui, state);
}

/// The output and axis pickers and the held inputs' sliders.
fn choices_ui(ui: &mut Ui, state: &mut SurfaceState, engine: &Engine, live: Option<&[f64]>) {
    let before = (state.x, state.y);
    ui.horizontal(|ui| {
        pick(
            ui,
            "surface output",
            &mut state.output,
            engine.outputs().iter().map(|v| v.name()),
        );
        ui.label("over");
        pick(
            ui,
            "surface x",
            &mut state.x,
            engine.inputs().iter().map(|v| v.name()),
        );
        ui.label("by");
        pick(
            ui,
            "surface y",
            &mut state.y,
            engine.inputs().iter().map(|v| v.name()),
        );
    });
    if state.x == state.y {
        // Picking the other axis's input swaps the two.
        if state.x != before.0 {
            state.y = before.0;
        } else {
            state.x = before.1;
        }
    }
    if (state.x, state.y) != before {
        state.trail.clear();
    }
    for (k, v) in engine.inputs().iter().enumerate() {
        if k == state.x || k == state.y {
            continue;
        }
        ui.horizontal(|ui| {
            let live_value = live.and_then(|l| l.get(k).copied());
            let mut follow = state.held[k].is_none();
            let label = format!("{} live", v.name());
            if ui
                .checkbox(&mut follow, "live")
                .on_hover_text(label)
                .changed()
            {
                let (lo, hi) = v.range();
                state.held[k] = (!follow).then(|| {
                    live_value
                        .filter(|x| x.is_finite())
                        .unwrap_or(0.5 * (lo + hi))
                });
            }
            match &mut state.held[k] {
                Some(value) => {
                    let (lo, hi) = v.range();
                    ui.add(egui::Slider::new(value, lo..=hi).text(v.name()));
                }
                None => {
                    let shown = live_value.map_or("no run".to_owned(), |x| format!("{x:.3}"));
                    ui.weak(format!("{} = {shown}", v.name()));
                }
            }
        });
    }
}

fn pick<'a>(ui: &mut Ui, id: &str, index: &mut usize, names: impl Iterator<Item = &'a str>) {
    let names: Vec<&str> = names.collect();
    let _ = egui::ComboBox::from_id_salt(id)
        .selected_text(names.get(*index).copied().unwrap_or("?"))
        .width(80.0)
        .show_ui(ui, |ui| {
            for (k, name) in names.iter().enumerate() {
                ui.selectable_value(index, k, *name);
            }
        })
        .response
        .accessible_name(id);
}

/// What the surface is computed at: held inputs as set, live ones rounded to a step of their
/// range (an input with no live value sits in the middle of its range).
fn spec_of(state: &SurfaceState, engine: &Engine, live: Option<&[f64]>) -> SurfaceSpec {
    let held = engine
        .inputs()
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let (lo, hi) = v.range();
            match state.held[k] {
                Some(value) => value,
                None => match live.and_then(|l| l.get(k)).filter(|x| x.is_finite()) {
                    Some(x) => {
                        let step = (hi - lo) * HELD_QUANTUM;
                        lo + ((x - lo) / step).round() * step
                    }
                    None => 0.5 * (lo + hi),
                },
            }
        })
        .collect();
    SurfaceSpec {
        output: state.output,
        x: state.x,
        y: state.y,
        held,
        samples: (SAMPLES, SAMPLES),
    }
}

/// The heat map, its contours, the axes' ends and the operating point with its trail.
fn picture_ui(ui: &mut Ui, state: &SurfaceState) {
    let Some(cached) = &state.cache else {
        return;
    };
    let s = &cached.surface;
    let width = ui.available_width().clamp(120.0, 320.0);
    let size = Vec2::new(width, width * 0.75);
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let painter = ui.painter_at(rect.expand(2.0));
    painter.image(
        cached.texture.id(),
        rect,
        Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
        Color32::WHITE,
    );
    let (x0, x1) = s.x_range;
    let (y0, y1) = s.y_range;
    let to_screen = |p: [f64; 2]| {
        Pos2::new(
            rect.left() + ((p[0] - x0) / (x1 - x0)) as f32 * rect.width(),
            rect.bottom() - ((p[1] - y0) / (y1 - y0)) as f32 * rect.height(),
        )
    };
    let contour = Stroke::new(1.0, Color32::from_white_alpha(150));
    for c in s.contours(&s.levels(7)) {
        for [a, b] in c.segments {
            painter.line_segment([to_screen(a), to_screen(b)], contour);
        }
    }
    let trail: Vec<Pos2> = state.trail.iter().map(|&p| to_screen(p)).collect();
    if trail.len() > 1 {
        painter.add(egui::Shape::line(
            trail.clone(),
            Stroke::new(1.5, Color32::from_rgb(255, 120, 120)),
        ));
    }
    if let Some(&last) = trail.last() {
        painter.circle(
            last,
            4.5,
            Color32::from_rgb(255, 80, 80),
            Stroke::new(1.0, Color32::BLACK),
        );
    }
    painter.rect_stroke(
        rect,
        0.0,
        Stroke::new(1.0, Color32::from_gray(90)),
        egui::StrokeKind::Outside,
    );
    let [xn, yn, zn] = &s.names;
    let (z0, z1) = s.z_range;
    let caption = format!(
        "x {xn} {}…{}, y {yn} {}…{}\ncolour {zn}: {} dark … {} bright",
        short(x0),
        short(x1),
        short(y0),
        short(y1),
        short(z0),
        short(z1)
    );
    ui.add(egui::Label::new(egui::RichText::new(caption).weak()).wrap());
}

fn short(v: f64) -> String {
    format!("{v:.3}")
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_owned()
}
