//! The scene painted by egui instead of the wgpu pipeline, from the very same tessellated
//! geometry: where the window has no scene layer (`fuzzynav gui --scene egui`, or a test
//! harness without a GPU) it still shows what the renderer would. Each vertex is placed on
//! the CPU exactly as `shaders/scene.wgsl` places it (world anchor plus the extrusion in
//! pixels), so there is one scene painter and one set of colours; only dashes are drawn
//! solid, since an egui mesh cannot drop fragments.

use glam::DVec2;

use super::camera::Camera;
use super::geometry::{Mesh, Vertex};
use super::palette::{self, Rgba};
use super::scene;
use super::trail::TrailSimplifier;
use super::view::SceneView;
use fuzzynav_sim::{Mode, TraceRow};

/// Paints `view` through `camera` (in the painter's screen units, egui points) in the
/// renderer's layer order: world, trails, cones, overlay, robot and targets. The caller
/// clears the background and adds the text labels.
pub fn paint_scene(painter: &egui::Painter, view: &SceneView<'_>, camera: &Camera) {
    let mut mesh = Mesh::new();
    scene::build_world(&mut mesh, view);
    let width = view.options.trail_width_px;
    if let Some(ghost) = view.ghost {
        add_trail(
            &mut mesh,
            ghost.trail,
            (width * 0.8).max(1.0),
            palette::ghost_mode_color,
        );
    }
    add_trail(&mut mesh, view.trail, width, palette::mode_color);
    scene::build_cones(&mut mesh, view);
    scene::build_overlay(&mut mesh, view);
    scene::build_top(&mut mesh, view);
    painter.add(egui::Shape::mesh(to_egui(&mesh, camera)));
}

/// The trail as the renderer draws it: simplified into segments, each a quad.
fn add_trail(mesh: &mut Mesh, trail: &[TraceRow], width_px: f32, color: fn(Option<Mode>) -> Rgba) {
    let mut simplifier = TrailSimplifier::new();
    let mut segments = Vec::new();
    for row in trail {
        simplifier.push(row.pose.position, row.mode, &mut segments);
    }
    segments.extend(simplifier.tail());
    for segment in segments {
        mesh.push_trail_segment(segment.from, segment.to, width_px, color(segment.mode));
    }
}

/// The mesh with every vertex where the vertex shader puts it, in screen units.
fn to_egui(mesh: &Mesh, camera: &Camera) -> egui::Mesh {
    let metres_per_unit = 1.0 / camera.pixels_per_metre;
    let vertices = mesh
        .buffers
        .vertices
        .iter()
        .map(|v: &Vertex| {
            let anchor = DVec2::new(f64::from(v.position[0]), f64::from(v.position[1]));
            let offset = DVec2::new(f64::from(v.offset[0]), f64::from(v.offset[1]));
            let world = anchor + offset * (f64::from(v.extrude_px) * metres_per_unit);
            let s = camera.screen_from_world(world);
            let [r, g, b, a] = v.color.0;
            egui::epaint::Vertex {
                pos: egui::pos2(s.x as f32, s.y as f32),
                uv: egui::epaint::WHITE_UV,
                color: egui::Color32::from_rgba_unmultiplied(r, g, b, a),
            }
        })
        .collect();
    egui::Mesh {
        indices: mesh.buffers.indices.clone(),
        vertices,
        texture_id: egui::TextureId::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fuzzynav_sim::{Arena, Obstacle, ObstacleShape};

    #[test]
    fn an_extruded_vertex_lands_its_pixel_width_from_its_anchor() {
        let camera = Camera::centered(DVec2::new(5.0, 5.0), 40.0, DVec2::new(400.0, 400.0));
        let mut mesh = Mesh::new();
        mesh.push_trail_segment(
            DVec2::new(4.0, 5.0),
            DVec2::new(6.0, 5.0),
            10.0,
            Rgba::hex(0x336699),
        );
        let egui_mesh = to_egui(&mesh, &camera);
        assert_eq!(egui_mesh.indices.len(), 6);
        // The quad is 10 px wide: 5 px either side of the line through the centre (y = 200).
        let ys: Vec<f32> = egui_mesh.vertices.iter().map(|v| v.pos.y).collect();
        for y in ys {
            assert!(((y - 200.0).abs() - 5.0).abs() < 1e-3, "{y}");
        }
        assert_eq!(
            egui_mesh.vertices[0].color,
            egui::Color32::from_rgb(0x33, 0x66, 0x99)
        );
    }

    #[test]
    fn a_scene_paints_one_mesh_with_the_obstacles_in_it() {
        let obstacles = vec![Obstacle::new(ObstacleShape::Circle {
            center: DVec2::new(3.0, 3.0),
            radius: 0.5,
        })];
        let options = crate::RenderOptions::default();
        let overlay = fuzzynav_sim::NavOverlay::default();
        let arena = Arena {
            min: DVec2::ZERO,
            max: DVec2::new(12.0, 8.0),
            wall_thickness: 0.1,
        };
        let view = SceneView::hand_made(arena, &obstacles, &overlay, &options);
        let camera = Camera::centered(DVec2::new(6.0, 4.0), 50.0, DVec2::new(640.0, 400.0));
        let mut mesh = Mesh::new();
        scene::build_world(&mut mesh, &view);
        let egui_mesh = to_egui(&mesh, &camera);
        assert!(!egui_mesh.indices.is_empty());
        assert!(egui_mesh.vertices.iter().all(|v| v.pos.x.is_finite()));
    }
}
