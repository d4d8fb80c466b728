//! Text and the legend, painted with egui on top of the scene.
//!
//! [`paint_labels`] only needs an `egui::Painter`: headless rendering calls it from the
//! renderer's own egui context, and the window can call it from its UI pass over the scene area,
//! so both show the same labels.

use egui::{Align2, Color32, FontId, Pos2, Rect, Shape, Stroke, pos2, vec2};
use glam::DVec2;

use super::SceneView;
use super::camera::Camera;
use super::palette::{self, Rgba};

/// Height of the legend strip at the bottom of the viewport (px); the default camera keeps the
/// arena clear of it.
pub(crate) const LEGEND_HEIGHT_PX: f64 = 30.0;
/// Font size of the legend and the grid labels (px).
const FONT_SIZE: f32 = 13.0;
/// Smallest spacing between two grid labels (px).
const MIN_LABEL_SPACING_PX: f64 = 44.0;

fn to_pos(p: DVec2, pixels_per_point: f32) -> Pos2 {
    pos2(p.x as f32, p.y as f32) / pixels_per_point
}

/// The label step (m) for a zoom: the smallest of 1, 2, 5, 10, 20, 50 … m that keeps labels
/// [`MIN_LABEL_SPACING_PX`] apart.
pub(crate) fn label_step(pixels_per_metre: f64) -> f64 {
    let mut step = 1.0;
    for factor in [2.0, 2.5, 2.0].iter().cycle().take(30) {
        if step * pixels_per_metre >= MIN_LABEL_SPACING_PX {
            break;
        }
        step *= factor;
    }
    step
}

/// Paints the grid's metre labels, obstacle names and the legend for one view.
/// `pixels_per_point` is egui's scale (1 in headless rendering).
pub fn paint_labels(
    painter: &egui::Painter,
    view: &SceneView<'_>,
    camera: &Camera,
    pixels_per_point: f32,
) {
    let options = view.options;
    if options.grid {
        paint_grid_labels(painter, view, camera, pixels_per_point);
    }
    if options.obstacle_names {
        let font = FontId::proportional(FONT_SIZE - 1.0);
        for obstacle in view.obstacles {
            if let Some(name) = &obstacle.name {
                let center = super::geometry::shape_center(&obstacle.shape);
                // A name whose centre falls outside the shape (a U) would float on the floor.
                if !obstacle.shape.contains_point(center) {
                    continue;
                }
                // Laid out once with a placeholder colour, painted in white inside the shape
                // or in the floor's label colour above it.
                let galley =
                    painter.layout_no_wrap(name.clone(), font.clone(), Color32::PLACEHOLDER);
                let (low, high) = screen_bounds(&obstacle.shape, camera);
                let room = (high - low) / f64::from(pixels_per_point);
                let size = galley.size();
                if f64::from(size.x) + 4.0 <= room.x && f64::from(size.y) <= room.y {
                    let at = to_pos(camera.screen_from_world(center), pixels_per_point);
                    painter.galley(at - size * 0.5, galley, Color32::WHITE);
                } else {
                    // Too narrow for its name (a thin bar, a small block): the name sits
                    // above it instead of spilling over its edges in white on white.
                    let at = to_pos(
                        DVec2::new((low.x + high.x) * 0.5, low.y - 2.0),
                        pixels_per_point,
                    );
                    painter.galley(
                        at - vec2(size.x * 0.5, size.y),
                        galley,
                        palette::LABEL_TEXT.to_egui(),
                    );
                }
            }
        }
    }
    if options.legend {
        paint_legend(painter, view, camera, pixels_per_point);
    }
}

/// The screen-space (pixel) bounding box of `shape`: top-left and bottom-right corners.
fn screen_bounds(shape: &fuzzynav_sim::ObstacleShape, camera: &Camera) -> (DVec2, DVec2) {
    shape
        .outline(16)
        .into_iter()
        .map(|p| camera.screen_from_world(p))
        .fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(low, high), p| (low.min(p), high.max(p)),
        )
}

fn paint_grid_labels(
    painter: &egui::Painter,
    view: &SceneView<'_>,
    camera: &Camera,
    pixels_per_point: f32,
) {
    let font = FontId::proportional(FONT_SIZE - 1.0);
    let color = palette::LABEL_TEXT.to_egui();
    let step = label_step(camera.pixels_per_metre);
    let (visible_min, visible_max) = camera.visible_world();
    let arena = view.arena;
    let low = arena.min.max(visible_min);
    let high = arena.max.min(visible_max);
    let bottom_limit = camera.viewport_origin.y + camera.viewport_size.y
        - legend_height(view, camera.viewport_size.x)
        - 16.0;
    let left_limit = camera.viewport_origin.x + 4.0;
    // x labels under the bottom wall (or the viewport's bottom when the wall is off screen).
    let y_screen =
        (camera.screen_from_world(DVec2::new(0.0, arena.min.y)).y + 3.0).min(bottom_limit);
    let mut x = (low.x / step).ceil() * step;
    while x <= high.x + 1e-9 {
        let at = DVec2::new(camera.screen_from_world(DVec2::new(x, 0.0)).x, y_screen);
        painter.text(
            to_pos(at, pixels_per_point),
            Align2::CENTER_TOP,
            format_metres(x),
            font.clone(),
            color,
        );
        x += step;
    }
    // y labels left of the left wall.
    let x_screen =
        (camera.screen_from_world(DVec2::new(arena.min.x, 0.0)).x - 5.0).max(left_limit + 14.0);
    let mut y = (low.y / step).ceil() * step;
    while y <= high.y + 1e-9 {
        let at = DVec2::new(x_screen, camera.screen_from_world(DVec2::new(0.0, y)).y);
        painter.text(
            to_pos(at, pixels_per_point),
            Align2::RIGHT_CENTER,
            format_metres(y),
            font.clone(),
            color,
        );
        y += step;
    }
}

fn format_metres(value: f64) -> String {
    let rounded = (value * 100.0).round() / 100.0;
    if rounded.fract() == 0.0 {
        format!("{rounded:.0}")
    } else {
        format!("{rounded}")
    }
}

/// One legend entry: a swatch and its text.
enum Swatch {
    Line(Rgba),
    Dashed(Rgba),
    Diamond(Rgba),
    Target,
    Cone(Rgba),
    /// A thin solid line (the memory layer's route).
    Thin(Rgba),
    /// Two squares, the memory layer's guessed and certain cells.
    Cells(Rgba, Rgba),
}

fn paint_swatch(painter: &egui::Painter, swatch: &Swatch, rect: Rect) {
    let c = rect.center();
    match swatch {
        Swatch::Line(color) => {
            painter.line_segment(
                [rect.left_center(), rect.right_center()],
                Stroke::new(4.0, color.to_egui()),
            );
        }
        Swatch::Dashed(color) => {
            let line = [rect.left_center(), rect.right_center()];
            painter.extend(Shape::dashed_line(
                &line,
                Stroke::new(2.5, color.to_egui()),
                5.0,
                3.0,
            ));
        }
        Swatch::Diamond(color) => {
            let r = 5.5;
            let points = vec![
                c + vec2(0.0, -r),
                c + vec2(r, 0.0),
                c + vec2(0.0, r),
                c + vec2(-r, 0.0),
            ];
            painter.add(Shape::convex_polygon(
                points,
                color.to_egui(),
                Stroke::new(1.0, Color32::WHITE),
            ));
        }
        Swatch::Target => {
            painter.circle(
                c,
                7.0,
                Color32::WHITE,
                Stroke::new(2.0, palette::TARGET.to_egui()),
            );
            painter.circle_filled(c, 3.0, palette::TARGET.to_egui());
        }
        Swatch::Thin(color) => {
            painter.line_segment(
                [rect.left_center(), rect.right_center()],
                Stroke::new(2.0, color.to_egui()),
            );
        }
        Swatch::Cells(guessed, certain) => {
            let side = rect.height().min(rect.width() * 0.5) - 2.0;
            let first = Rect::from_center_size(c - vec2(0.5 * side, 0.0), vec2(side, side));
            // Opaque, as each looks on the floor: the legend's own background is not the floor.
            let on_floor = |color: &Rgba| {
                let alpha = f32::from(color.0[3]) / 255.0;
                palette::FLOOR.mix(color.with_alpha(255), alpha).to_egui()
            };
            painter.rect_filled(first, 0.0, on_floor(guessed));
            painter.rect_filled(first.translate(vec2(side, 0.0)), 0.0, on_floor(certain));
        }
        Swatch::Cone(color) => {
            let apex = rect.left_center() + vec2(2.0, 0.0);
            let points = vec![
                apex,
                rect.right_top() + vec2(0.0, 1.0),
                rect.right_bottom() - vec2(0.0, 1.0),
            ];
            painter.add(Shape::convex_polygon(
                points,
                color.with_alpha(90).to_egui(),
                Stroke::new(1.0, color.with_alpha(palette::CONE_OUTLINE_ALPHA).to_egui()),
            ));
        }
    }
}

/// The legend's entries for a view, in order: the modes the view's navigator declares (then
/// any more the ghost's declares), in the colours the trail draws them in, then the markers.
fn legend_entries(view: &SceneView<'_>) -> Vec<(Swatch, String)> {
    let ghost_modes = view.ghost.map_or(&[][..], |ghost| ghost.modes);
    let extra = ghost_modes.iter().filter(|mode| !view.modes.contains(mode));
    let mut entries: Vec<(Swatch, String)> = view
        .modes
        .iter()
        .chain(extra)
        .map(|mode| {
            (
                Swatch::Line(palette::mode_color(Some(*mode))),
                mode.abbreviation().to_string(),
            )
        })
        .collect();
    entries.push((Swatch::Target, "target".to_string()));
    entries.push((
        Swatch::Diamond(palette::INTERMEDIATE_TARGET),
        "intermediate target".to_string(),
    ));
    entries.push((
        Swatch::Dashed(palette::VIRTUAL_OBSTACLE),
        "virtual obstacle".to_string(),
    ));
    if view.options.memory {
        entries.push((
            Swatch::Cells(palette::MEMORY_GUESSED, palette::MEMORY_CERTAIN),
            "remembered: guessed, sure".to_string(),
        ));
        entries.push((Swatch::Thin(palette::ROUTE), "route".to_string()));
    }
    if view.options.cones {
        entries.push((
            Swatch::Cone(palette::CONE_SENSING),
            "sonar: obstacle".to_string(),
        ));
        entries.push((Swatch::Cone(palette::CONE_CLEAR), "clear".to_string()));
    }
    if let Some(ghost) = &view.ghost {
        entries.push((
            Swatch::Line(palette::ghost_mode_color(None)),
            format!("{} (faded)", ghost.label),
        ));
    }
    entries
}

/// The legend's texts: one per entry, then the simulation time if shown.
fn legend_texts(view: &SceneView<'_>) -> Vec<String> {
    let mut texts: Vec<String> = legend_entries(view).into_iter().map(|(_, t)| t).collect();
    if let Some(t) = view.time_s {
        texts.push(format!("t = {t:.2} s"));
    }
    texts
}

const SWATCH_SIZE: egui::Vec2 = egui::Vec2::new(22.0, 12.0);
const SWATCH_GAP: f32 = 6.0;
const ENTRY_SPACING: f32 = 18.0;
/// A generous width per character of the 13 px legend font, used to break the legend into rows
/// the same way when the camera is fitted (no fonts there) and when it is painted.
const ESTIMATED_CHAR_WIDTH: f32 = 7.2;

fn estimated_entry_width(text: &str) -> f32 {
    SWATCH_SIZE.x + SWATCH_GAP + text.chars().count() as f32 * ESTIMATED_CHAR_WIDTH + ENTRY_SPACING
}

/// Breaks the legend into rows that fit `width_px`; returns the entry index where each row starts.
fn legend_rows(texts: &[&str], width_px: f32) -> Vec<usize> {
    let available = (width_px - 24.0).max(80.0);
    let mut starts = vec![0];
    let mut used = 0.0;
    for (i, text) in texts.iter().enumerate() {
        let w = estimated_entry_width(text);
        if used > 0.0 && used + w > available {
            starts.push(i);
            used = 0.0;
        }
        used += w;
    }
    starts
}

/// Height of the legend for a view on a viewport `width_px` wide (px), so the default camera
/// can keep the arena clear of it.
pub(crate) fn legend_height(view: &SceneView<'_>, width_px: f64) -> f64 {
    if !view.options.legend {
        return 0.0;
    }
    let texts = legend_texts(view);
    let texts: Vec<&str> = texts.iter().map(String::as_str).collect();
    LEGEND_HEIGHT_PX + (legend_rows(&texts, width_px as f32).len() as f64 - 1.0) * LEGEND_ROW_PX
}

/// Height of each extra legend row (px).
const LEGEND_ROW_PX: f64 = 20.0;

fn paint_legend(
    painter: &egui::Painter,
    view: &SceneView<'_>,
    camera: &Camera,
    pixels_per_point: f32,
) {
    let font = FontId::proportional(FONT_SIZE);
    let text_color = palette::LABEL_TEXT.to_egui();
    let entries = legend_entries(view);
    let texts = legend_texts(view);
    let text_refs: Vec<&str> = texts.iter().map(String::as_str).collect();
    let viewport_min = to_pos(camera.viewport_origin, pixels_per_point);
    let viewport_size = to_pos(camera.viewport_size, pixels_per_point).to_vec2();
    let starts = legend_rows(&text_refs, viewport_size.x);
    let galleys: Vec<_> = texts
        .iter()
        .map(|text| painter.layout_no_wrap(text.clone(), font.clone(), text_color))
        .collect();
    let ranges: Vec<std::ops::Range<usize>> = starts
        .iter()
        .enumerate()
        .map(|(k, start)| *start..starts.get(k + 1).copied().unwrap_or(texts.len()))
        .collect();
    let widths: Vec<f32> = ranges
        .iter()
        .map(|range| {
            range
                .clone()
                .map(|i| {
                    let swatch = if i < entries.len() {
                        SWATCH_SIZE.x + SWATCH_GAP
                    } else {
                        0.0
                    };
                    swatch + galleys[i].size().x
                })
                .sum::<f32>()
                + ENTRY_SPACING * range.len().saturating_sub(1) as f32
        })
        .collect();
    let width = widths.iter().copied().fold(0.0, f32::max) + 16.0;
    let row_height = LEGEND_ROW_PX as f32;
    let height = (LEGEND_HEIGHT_PX as f32 - 6.0) + row_height * (ranges.len() as f32 - 1.0);
    let bottom = viewport_min.y + viewport_size.y - 3.0;
    let left = viewport_min.x + ((viewport_size.x - width) * 0.5).max(3.0);
    let frame = Rect::from_min_size(pos2(left, bottom - height), vec2(width, height));
    painter.rect_filled(
        frame,
        5.0,
        Color32::from_rgba_unmultiplied(255, 255, 255, 235),
    );
    painter.rect_stroke(
        frame,
        5.0,
        Stroke::new(1.0, Color32::from_gray(190)),
        egui::StrokeKind::Inside,
    );
    let first_row_y = frame.min.y + (LEGEND_HEIGHT_PX as f32 - 6.0) * 0.5;
    for (row, range) in ranges.iter().enumerate() {
        let y = first_row_y + row as f32 * row_height;
        let mut x = frame.min.x + 8.0 + (width - 16.0 - widths[row]) * 0.5;
        for i in range.clone() {
            if let Some((swatch, _)) = entries.get(i) {
                let swatch_rect =
                    Rect::from_center_size(pos2(x + SWATCH_SIZE.x * 0.5, y), SWATCH_SIZE);
                paint_swatch(painter, swatch, swatch_rect);
                x += SWATCH_SIZE.x + SWATCH_GAP;
            }
            let galley = galleys[i].clone();
            let size = galley.size();
            painter.galley(pos2(x, y - size.y * 0.5), galley, text_color);
            x += size.x + ENTRY_SPACING;
        }
    }
}
