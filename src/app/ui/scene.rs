//! The central area: the arena, obstacles, robot(s), trails and sonar drawn through the
//! camera, the editor's handles on top, and the pointer turned into editor calls (in metres)
//! and camera moves.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, StrokeKind, Ui, Vec2};

use crate::app::change::Change;
use crate::app::editor::{self, Editor, Handle, Selection, Tool, shapes};
use crate::app::runner::Runner;
use crate::app::scene_layer::{SceneImage, SceneRequest, scene_view, window_render_options};
use crate::app::view::{Notice, View};
use crate::render::{Camera, palette};
use crate::scenario::{ObstacleSpec, Scenario};
use crate::sim::DVec2;

/// Pick tolerance in screen points.
const PICK_POINTS: f64 = 8.0;

const BACKGROUND: Color32 = Color32::from_rgb(24, 26, 30);
const OBSTACLE: Color32 = Color32::from_rgb(96, 106, 124);
const SELECTED: Color32 = Color32::from_rgb(255, 210, 60);

/// The camera placed on the scene's rectangle for one frame, in egui's screen points.
#[derive(Clone, Copy)]
pub struct SceneFrame {
    /// The camera, its viewport the scene rectangle.
    pub camera: Camera,
}

impl SceneFrame {
    /// A view of `rect` through `camera`.
    pub fn new(mut camera: Camera, rect: Rect) -> SceneFrame {
        camera.set_viewport(
            DVec2::new(f64::from(rect.min.x), f64::from(rect.min.y)),
            DVec2::new(f64::from(rect.width()), f64::from(rect.height())),
        );
        SceneFrame { camera }
    }

    /// Screen position of a world point.
    pub fn screen(&self, point_in_world: DVec2) -> Pos2 {
        let s = self.camera.screen_from_world(point_in_world);
        Pos2::new(s.x as f32, s.y as f32)
    }

    /// World point under a screen position.
    pub fn world(&self, point_on_screen: Pos2) -> DVec2 {
        self.camera.world_from_screen(DVec2::new(
            f64::from(point_on_screen.x),
            f64::from(point_on_screen.y),
        ))
    }

    /// A length in metres as screen points.
    pub fn points(&self, metres: f64) -> f32 {
        (metres * self.camera.pixels_per_metre) as f32
    }
}

/// Draws the scene into the rest of `ui` and turns the pointer into camera moves (`view`)
/// and edits (`editor`; the runs follow them by the editor's revision). Returns the refusal
/// of an edit, to show.
pub(crate) fn scene_ui(
    ui: &mut Ui,
    view: &mut View,
    editor: &mut Editor,
    runner: &Runner,
) -> Vec<Change> {
    let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    if view.fit_requested && rect.width() > 10.0 && rect.height() > 10.0 {
        let arena = editor.scenario().arena;
        view.camera = SceneFrame::new(view.camera, rect).camera;
        view.camera
            .frame(arena.min.to_dvec2(), arena.max.to_dvec2());
    }
    if view.follow_robot {
        view.camera = SceneFrame::new(view.camera, rect).camera;
        view.follow(runner.primary.sim.robot().pose.position);
    }
    view.scene_rect = Some(rect);
    let pixels_per_point = ui.ctx().pixels_per_point();
    view.scene_request = Some(SceneRequest {
        origin_px: [
            (rect.min.x * pixels_per_point).round().max(0.0) as u32,
            (rect.min.y * pixels_per_point).round().max(0.0) as u32,
        ],
        size_px: [
            (rect.width() * pixels_per_point).round().max(1.0) as u32,
            (rect.height() * pixels_per_point).round().max(1.0) as u32,
        ],
        pixels_per_point,
    });

    let changes = handle_pointer(ui, &response, rect, view, editor);
    let frame = SceneFrame::new(view.camera, rect);

    let painter = ui.painter_at(rect);
    let pointer_in_world = response.hover_pos().map(|p| frame.world(p));
    match view.scene_image {
        Some(image) => {
            if let SceneImage::Texture(texture) = image {
                painter.image(
                    texture,
                    rect,
                    Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0)),
                    Color32::WHITE,
                );
            }
        }
        None => {
            // No scene layer (no GPU, or `--scene egui`): the renderer's own geometry,
            // painted by egui.
            let [r, g, b, _] = crate::render::palette::BACKGROUND.0;
            painter.rect_filled(rect, 0.0, Color32::from_rgb(r, g, b));
            let options = window_render_options(view.show_memory);
            let overlay = runner.primary.sim.navigator_overlay();
            let scene = scene_view(runner, editor.revision(), &overlay, &options);
            crate::render::egui_paint::paint_scene(&painter, &scene, &frame.camera);
        }
    }
    // Labels and edit markers go over the scene, whichever way it was painted.
    paint_gpu_labels(
        &painter,
        rect,
        pixels_per_point,
        runner,
        editor,
        &view.camera,
        view.show_memory,
    );
    draw_edit_markers(&painter, &frame, editor.scenario(), editor.selection());
    draw_editor_overlay(&painter, &frame, editor, pointer_in_world);
    draw_run_names(&painter, rect, runner);
    layer_toggles(ui, rect, view);
    changes
}

/// The scene's layer switch, at its top-right corner as on a map: what the robot remembers
/// and the route it follows (key M). The toolbar is full at 1280 px.
fn layer_toggles(ui: &Ui, rect: Rect, view: &mut View) {
    egui::Area::new(egui::Id::unique("scene layers"))
        .fixed_pos(rect.right_top() + Vec2::new(-6.0, 6.0))
        .pivot(egui::Align2::RIGHT_TOP)
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.checkbox(&mut view.show_memory, "memory").on_hover_text(
                    "what the robot remembers (cells it holds occupied, darker where echoes \
                     from different directions agree) and the route it follows; key M",
                );
            });
        });
}

/// Pans and zooms the camera and hands presses, drags and releases to the editor (in
/// metres). Returns the refusal of a polygon that could not be finished.
fn handle_pointer(
    ui: &Ui,
    response: &egui::Response,
    rect: Rect,
    view: &mut View,
    editor: &mut Editor,
) -> Vec<Change> {
    view.camera = SceneFrame::new(view.camera, rect).camera;
    let frame = SceneFrame::new(view.camera, rect);
    let (space, pressed, down, released, scroll, zoom) = ui.input(|i| {
        (
            i.key_down(egui::Key::Space),
            i.pointer.primary_pressed(),
            i.pointer.primary_down(),
            i.pointer.primary_released(),
            i.smooth_scroll_delta.y,
            i.zoom_delta(),
        )
    });
    let panning = response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (space && response.dragged_by(egui::PointerButton::Primary));
    if panning {
        let delta = response.drag_delta();
        view.camera
            .pan(DVec2::new(f64::from(delta.x), f64::from(delta.y)));
        if space {
            view.space_pan_used = true;
        }
        view.fit_requested = false;
        view.follow_robot = false;
    }
    if response.hovered() {
        let factor = f64::from(zoom) * (f64::from(scroll) * 0.0025).exp();
        if (factor - 1.0).abs() > 1e-6
            && let Some(at) = response.hover_pos()
        {
            view.camera
                .zoom_at(DVec2::new(f64::from(at.x), f64::from(at.y)), factor);
            view.fit_requested = false;
        }
    }
    let tolerance = PICK_POINTS / view.camera.pixels_per_metre;
    let pointer = response.interact_pointer_pos().or(response.hover_pos());
    let Some(pointer) = pointer else {
        return Vec::new();
    };
    let world = frame.world(pointer);
    if !space {
        if pressed && response.hovered() {
            editor.pointer_down(world, tolerance);
        } else if down && editor.is_dragging() {
            editor.pointer_drag(world);
        }
        if released {
            editor.pointer_up(world);
        }
    }
    if response.double_clicked()
        && editor.tool == Tool::Polygon
        && let Err(problem) = editor.finish_polygon()
    {
        return vec![Notice::error(problem.to_string()).into()];
    }
    Vec::new()
}

fn to_screen_points(frame: &SceneFrame, points: &[DVec2]) -> Vec<Pos2> {
    points.iter().map(|p| frame.screen(*p)).collect()
}

/// Outline of an obstacle in world coordinates (a polygon), or `None` for circles: the
/// simulation's corners of the same shape.
fn outline(obstacle: &ObstacleSpec) -> Option<Vec<DVec2>> {
    obstacle.to_shape().corners()
}

fn is_convex(points: &[DVec2]) -> bool {
    let n = points.len();
    if n < 3 {
        return false;
    }
    let mut sign = 0.0;
    for i in 0..n {
        let a = points[i];
        let b = points[(i + 1) % n];
        let c = points[(i + 2) % n];
        let cross = (b - a).perp_dot(c - b);
        if cross.abs() < 1e-12 {
            continue;
        }
        if sign == 0.0 {
            sign = cross.signum();
        } else if cross.signum() != sign {
            return false;
        }
    }
    true
}

fn draw_obstacle(
    painter: &egui::Painter,
    frame: &SceneFrame,
    obstacle: &ObstacleSpec,
    fill: Color32,
    edge: Stroke,
) {
    match obstacle {
        ObstacleSpec::Circle { center, radius, .. } => {
            painter.circle(
                frame.screen(center.to_dvec2()),
                frame.points(*radius),
                fill,
                edge,
            );
        }
        other => {
            if let Some(points) = outline(other) {
                let on_screen = to_screen_points(frame, &points);
                if is_convex(&points) {
                    painter.add(Shape::convex_polygon(on_screen, fill, edge));
                } else {
                    painter.add(Shape::closed_line(on_screen, Stroke::new(3.0, fill)));
                    let outline_points = to_screen_points(frame, &points);
                    painter.add(Shape::closed_line(outline_points, edge));
                }
            }
        }
    }
}

/// Grid labels, obstacle names and the legend over the GPU image (the renderer leaves text to
/// egui): the renderer's own label code and palette, so the window shows what `fuzzynav
/// render` writes.
fn paint_gpu_labels(
    painter: &egui::Painter,
    rect: Rect,
    pixels_per_point: f32,
    runner: &Runner,
    editor: &Editor,
    camera: &Camera,
    memory: bool,
) {
    let options = window_render_options(memory);
    // Labels draw no overlay; an empty one spares building the navigator's.
    let overlay = crate::sim::NavOverlay::default();
    let view = scene_view(runner, editor.revision(), &overlay, &options);
    let mut camera = crate::app::scene_layer::render_camera(
        camera,
        pixels_per_point,
        [
            (rect.width() * pixels_per_point) as u32,
            (rect.height() * pixels_per_point) as u32,
        ],
    );
    camera.viewport_origin = DVec2::new(
        f64::from(rect.min.x * pixels_per_point),
        f64::from(rect.min.y * pixels_per_point),
    );
    crate::render::labels::paint_labels(painter, &view, &camera, pixels_per_point);
}

/// The start pose: a hollow disc with the heading arrow whose tip is the heading handle,
/// drawn in `colour` unless selected (dark over the GPU image, light on egui's own floor).
fn draw_start_pose(
    painter: &egui::Painter,
    frame: &SceneFrame,
    scenario: &Scenario,
    selection: Option<Selection>,
    colour: Color32,
) {
    let start = frame.screen(scenario.start.position());
    let stroke = if selection == Some(Selection::Start) {
        Stroke::new(2.5, SELECTED)
    } else {
        Stroke::new(1.5, colour)
    };
    painter.circle_stroke(start, frame.points(scenario.robot.body_radius), stroke);
    let tip = frame.screen(editor::heading_handle(scenario));
    painter.arrow(start, tip - start, stroke);
    painter.circle_filled(tip, 4.0, stroke.color);
}

/// What the editor needs on top of the GPU image: the start pose with its heading handle and
/// the selection outline.
fn draw_edit_markers(
    painter: &egui::Painter,
    frame: &SceneFrame,
    scenario: &Scenario,
    selection: Option<Selection>,
) {
    draw_start_pose(painter, frame, scenario, selection, Color32::from_gray(90));
    match selection {
        Some(Selection::Obstacle(i)) => {
            if let Some(obstacle) = scenario.obstacles.get(i) {
                draw_obstacle(
                    painter,
                    frame,
                    obstacle,
                    Color32::TRANSPARENT,
                    Stroke::new(2.5, SELECTED),
                );
            }
        }
        Some(Selection::Target) => {
            painter.circle_stroke(
                frame.screen(scenario.target.to_dvec2()),
                frame.points(scenario.arrival_radius).max(6.0),
                Stroke::new(2.5, SELECTED),
            );
        }
        _ => {}
    }
}

fn draw_editor_overlay(
    painter: &egui::Painter,
    frame: &SceneFrame,
    editor: &Editor,
    pointer: Option<DVec2>,
) {
    if let Some(Selection::Obstacle(i)) = editor.selection()
        && let Some(obstacle) = editor.scenario().obstacles.get(i)
    {
        for (handle, at) in shapes::handles(obstacle) {
            let p = frame.screen(at);
            match handle {
                Handle::Rotate => {
                    painter.line_segment(
                        [frame.screen(shapes::centre(obstacle)), p],
                        Stroke::new(1.0, SELECTED.gamma_multiply(0.6)),
                    );
                    painter.circle(p, 5.0, BACKGROUND, Stroke::new(2.0, SELECTED));
                }
                _ => {
                    painter.rect(
                        Rect::from_center_size(p, Vec2::splat(8.0)),
                        0.0,
                        SELECTED,
                        Stroke::new(1.0, Color32::BLACK),
                        StrokeKind::Middle,
                    );
                }
            }
        }
    }
    if let Some(point) = pointer {
        if let Some(preview) = editor.creation_preview(point) {
            draw_obstacle(
                painter,
                frame,
                &preview,
                OBSTACLE.gamma_multiply(0.5),
                Stroke::new(1.5, SELECTED),
            );
        }
        let draft = editor.polygon_draft();
        if !draft.is_empty() {
            let mut points = to_screen_points(frame, draft);
            points.push(frame.screen(editor.snap.point(point)));
            painter.add(Shape::line(points, Stroke::new(1.5, SELECTED)));
            for corner in draft {
                painter.circle_filled(frame.screen(*corner), 3.5, SELECTED);
            }
        }
    }
}

/// Which run is the robot and which the ghost, at the scene's top-left corner, in the
/// renderer's colours: the robot's white body and the ghost's faded trail.
fn draw_run_names(painter: &egui::Painter, rect: Rect, runner: &Runner) {
    let rows = if runner.ghost.is_some() { 2.0 } else { 1.0 };
    painter.rect_filled(
        Rect::from_min_size(
            rect.min + Vec2::new(4.0, 4.0),
            Vec2::new(150.0, 16.0 * rows + 6.0),
        ),
        4.0,
        Color32::from_black_alpha(215),
    );
    let y = rect.min.y + 8.0;
    let x = rect.min.x + 10.0;
    let font = egui::FontId::proportional(12.0);
    painter.text(
        Pos2::new(x, y),
        egui::Align2::LEFT_TOP,
        format!("{} (robot)", runner.primary.method),
        font.clone(),
        palette::ROBOT_FILL.to_egui(),
    );
    if let Some(ghost) = &runner.ghost {
        painter.text(
            Pos2::new(x, y + 16.0),
            egui::Align2::LEFT_TOP,
            format!("{} (ghost)", ghost.method),
            font,
            palette::ghost_mode_color(None).to_egui(),
        );
    }
}
