//! What each layer of the scene contains, as meshes built from a [`SceneView`]. The GPU side
//! (buffers, draw calls) is in `renderer.rs`; this file only decides shapes, sizes and colours.

use std::hash::{Hash, Hasher};

use glam::DVec2;

use super::geometry::{Mesh, Stroke, add_obstacle};
use super::palette::{self, Rgba};
use super::view::SceneView;
use fuzzynav_sim::{ObstacleShape, Pose, RobotParams, SonarRing};

/// Obstacle outline width (px).
const OBSTACLE_OUTLINE_PX: f32 = 1.5;
/// Virtual obstacle widths (px): active and pending.
const VIRTUAL_OBSTACLE_PX: (f32, f32) = (3.0, 2.0);
/// Width of the memory layer's route line (px).
const ROUTE_PX: f32 = 2.0;
/// Segments per sonar cone arc.
const CONE_ARC_SEGMENTS: usize = 12;

fn hash_vec(hasher: &mut impl Hasher, v: DVec2) {
    v.x.to_bits().hash(hasher);
    v.y.to_bits().hash(hasher);
}

/// A content key of the static world layer: when it changes, the layer is re-tessellated and
/// re-uploaded. Hashing 200 obstacles takes microseconds, far less than re-uploading them.
pub(crate) fn world_key(view: &SceneView<'_>) -> u64 {
    let mut hasher = std::hash::DefaultHasher::new();
    view.edit_generation.hash(&mut hasher);
    view.options.grid.hash(&mut hasher);
    hash_vec(&mut hasher, view.arena.min);
    hash_vec(&mut hasher, view.arena.max);
    view.arena.wall_thickness.to_bits().hash(&mut hasher);
    view.obstacles.len().hash(&mut hasher);
    for obstacle in view.obstacles {
        match &obstacle.shape {
            ObstacleShape::Rectangle {
                center,
                half_extents,
                angle,
            } => {
                0u8.hash(&mut hasher);
                hash_vec(&mut hasher, *center);
                hash_vec(&mut hasher, *half_extents);
                angle.to_bits().hash(&mut hasher);
            }
            ObstacleShape::Circle { center, radius } => {
                1u8.hash(&mut hasher);
                hash_vec(&mut hasher, *center);
                radius.to_bits().hash(&mut hasher);
            }
            ObstacleShape::Polygon { vertices } => {
                2u8.hash(&mut hasher);
                vertices.len().hash(&mut hasher);
                for v in vertices {
                    hash_vec(&mut hasher, *v);
                }
            }
            ObstacleShape::Wall {
                from,
                to,
                thickness,
            } => {
                3u8.hash(&mut hasher);
                hash_vec(&mut hasher, *from);
                hash_vec(&mut hasher, *to);
                thickness.to_bits().hash(&mut hasher);
            }
        }
    }
    hasher.finish()
}

/// The floor, the grid, the obstacles and the arena walls.
pub(crate) fn build_world(mesh: &mut Mesh, view: &SceneView<'_>) {
    let arena = view.arena;
    let inner = (
        arena.min + DVec2::splat(arena.wall_thickness),
        arena.max - DVec2::splat(arena.wall_thickness),
    );
    let corners =
        |min: DVec2, max: DVec2| [min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)];
    mesh.fill_polygon(&corners(arena.min, arena.max), palette::FLOOR);
    if view.options.grid {
        let first = arena.min.ceil();
        let mut x = first.x;
        while x <= arena.max.x {
            let color = if (x.rem_euclid(5.0)).abs() < 1e-9 {
                palette::GRID_MAJOR
            } else {
                palette::GRID
            };
            mesh.stroke_polyline(
                &[DVec2::new(x, arena.min.y), DVec2::new(x, arena.max.y)],
                false,
                Stroke::solid(1.0, color),
            );
            x += 1.0;
        }
        let mut y = first.y;
        while y <= arena.max.y {
            let color = if (y.rem_euclid(5.0)).abs() < 1e-9 {
                palette::GRID_MAJOR
            } else {
                palette::GRID
            };
            mesh.stroke_polyline(
                &[DVec2::new(arena.min.x, y), DVec2::new(arena.max.x, y)],
                false,
                Stroke::solid(1.0, color),
            );
            y += 1.0;
        }
    }
    for obstacle in view.obstacles {
        add_obstacle(
            mesh,
            &obstacle.shape,
            palette::OBSTACLE_FILL,
            Stroke::solid(OBSTACLE_OUTLINE_PX, palette::OBSTACLE_OUTLINE),
        );
    }
    if arena.wall_thickness > 0.0 {
        mesh.fill_frame((arena.min, arena.max), inner, palette::ARENA_WALL);
    } else {
        mesh.stroke_polyline(
            &corners(arena.min, arena.max),
            true,
            Stroke::solid(2.0, palette::ARENA_WALL),
        );
    }
}

/// A content key of the navigator overlay (polylines, markers).
pub(crate) fn overlay_key(view: &SceneView<'_>) -> u64 {
    let mut hasher = std::hash::DefaultHasher::new();
    let overlay = view.overlay;
    view.options.memory.hash(&mut hasher);
    if view.options.memory {
        overlay.cells.len().hash(&mut hasher);
        for cell in &overlay.cells {
            hash_vec(&mut hasher, cell.center);
            cell.size.to_bits().hash(&mut hasher);
            cell.certain.hash(&mut hasher);
        }
        overlay.route.len().hash(&mut hasher);
        for p in &overlay.route {
            hash_vec(&mut hasher, *p);
        }
    }
    overlay.markers.len().hash(&mut hasher);
    for g in &overlay.markers {
        hash_vec(&mut hasher, *g);
    }
    overlay.polylines.len().hash(&mut hasher);
    for vo in &overlay.polylines {
        vo.active.hash(&mut hasher);
        vo.points.len().hash(&mut hasher);
        for p in &vo.points {
            hash_vec(&mut hasher, *p);
        }
    }
    hasher.finish()
}

fn diamond_px(radius: f64) -> [DVec2; 4] {
    [
        DVec2::new(0.0, radius),
        DVec2::new(radius, 0.0),
        DVec2::new(0.0, -radius),
        DVec2::new(-radius, 0.0),
    ]
}

/// The overlay's polylines, the proposed method's virtual obstacles (dashed purple, thinner and
/// faded while pending), and its markers, the intermediate targets (purple diamonds): clearly
/// not real obstacles.
pub(crate) fn build_overlay(mesh: &mut Mesh, view: &SceneView<'_>) {
    if view.options.memory {
        build_memory(mesh, view);
    }
    for vo in &view.overlay.polylines {
        let (stroke, end_color) = if vo.active {
            (
                Stroke::dashed(VIRTUAL_OBSTACLE_PX.0, palette::VIRTUAL_OBSTACLE),
                palette::VIRTUAL_OBSTACLE,
            )
        } else {
            (
                Stroke::dashed(VIRTUAL_OBSTACLE_PX.1, palette::VIRTUAL_OBSTACLE_PENDING),
                palette::VIRTUAL_OBSTACLE_PENDING,
            )
        };
        mesh.stroke_polyline(&vo.points, false, stroke);
        for p in &vo.points {
            mesh.marker_disc(*p, stroke.width_px * 0.9, end_color);
        }
    }
    for g in &view.overlay.markers {
        mesh.marker_fill(*g, &diamond_px(8.0), Rgba::hex(0xffffff));
        mesh.marker_fill(*g, &diamond_px(6.5), palette::INTERMEDIATE_TARGET);
    }
}

/// What the method remembers, as translucent squares (darker where it is sure), and the
/// route it follows as a thin solid line (virtual obstacles are the dashed ones): drawn over
/// the real obstacles, so a cell that holds nothing real, or a real thing no cell holds, shows
/// at a glance.
fn build_memory(mesh: &mut Mesh, view: &SceneView<'_>) {
    for cell in &view.overlay.cells {
        let color = if cell.certain {
            palette::MEMORY_CERTAIN
        } else {
            palette::MEMORY_GUESSED
        };
        mesh.fill_square(cell.center, cell.size, color);
    }
    if view.overlay.route.len() >= 2 {
        mesh.stroke_polyline(
            &view.overlay.route,
            false,
            Stroke::solid(ROUTE_PX, palette::ROUTE),
        );
    }
}

/// The seven sonar fans, each as long as its reading, coloured by whether it senses an obstacle.
pub(crate) fn build_cones(mesh: &mut Mesh, view: &SceneView<'_>) {
    let Some(ranges) = view.ranges else { return };
    if !view.options.cones {
        return;
    }
    let sonar = &view.sonar;
    // The sim's own cones: what is drawn is the sector the reading is taken over.
    let ring = SonarRing::with_body_radius(*sonar, view.robot.body_radius);
    for (cone, range) in ring.cones(view.pose).iter().zip(ranges) {
        let range = range.clamp(0.0, cone.max_range);
        if range.is_nan() || range <= 0.0 {
            continue;
        }
        let (apex, direction) = (cone.apex_in_world, cone.direction);
        let sensing = range <= sonar.detection_threshold;
        let color = if sensing {
            palette::CONE_SENSING
        } else {
            palette::CONE_CLEAR
        };
        let mut fan = Vec::with_capacity(CONE_ARC_SEGMENTS + 2);
        fan.push(apex);
        for k in 0..=CONE_ARC_SEGMENTS {
            let t = k as f64 / CONE_ARC_SEGMENTS as f64;
            let a = direction - cone.half_angle + 2.0 * cone.half_angle * t;
            fan.push(apex + DVec2::from_angle(a) * range);
        }
        let fill_alpha = if sensing {
            palette::CONE_FILL_ALPHA
        } else {
            palette::CONE_CLEAR_FILL_ALPHA
        };
        mesh.fill_polygon(&fan, color.with_alpha(fill_alpha));
        mesh.stroke_polyline(
            &fan,
            true,
            Stroke::solid(1.0, color.with_alpha(palette::CONE_OUTLINE_ALPHA)),
        );
        // The reading itself: a stronger arc at the measured distance.
        mesh.stroke_polyline(&fan[1..], false, Stroke::solid(2.0, color.with_alpha(230)));
    }
}

fn robot_shapes(
    mesh: &mut Mesh,
    pose: &Pose,
    robot: &RobotParams,
    ink: Rgba,
    fill: Rgba,
    heading: Rgba,
) {
    let forward = DVec2::from_angle(pose.heading);
    let left = forward.perp();
    let p = pose.position;
    let r = robot.body_radius;
    mesh.fill_circle(p, r, fill);
    // Wheels: dark rectangles at ±L across the axle, 2R long.
    let wheel_half_width = (r * 0.09).max(0.01);
    for side in [-1.0, 1.0] {
        let c = p + left * robot.half_track * side;
        let half_length = robot.wheel_radius;
        let outline = [
            c - forward * half_length - left * wheel_half_width,
            c + forward * half_length - left * wheel_half_width,
            c + forward * half_length + left * wheel_half_width,
            c - forward * half_length + left * wheel_half_width,
        ];
        mesh.fill_polygon(&outline, ink);
    }
    // Heading: an arrow head from the axle to the front edge.
    let arrow = [
        p + forward * (r * 0.92),
        p - forward * (r * 0.35) + left * (r * 0.42),
        p - forward * (r * 0.12),
        p - forward * (r * 0.35) - left * (r * 0.42),
    ];
    mesh.fill_polygon(&arrow, heading);
    mesh.stroke_circle(p, r, Stroke::solid(2.0, ink));
}

/// The robot (and the ghost's robot), the final target and the current target's ring.
pub(crate) fn build_top(mesh: &mut Mesh, view: &SceneView<'_>) {
    // Final target T: a bullseye that stays 20 px wide at any zoom.
    mesh.marker_disc(view.target, 10.0, Rgba::hex(0xffffff));
    mesh.marker_ring(view.target, 9.0, 2.5, palette::TARGET);
    mesh.marker_disc(view.target, 4.0, palette::TARGET);
    if let Some(current) = view.overlay.current_target
        && (current - view.target).length() > 1e-9
    {
        mesh.marker_ring(current, 12.0, 2.0, palette::INTERMEDIATE_TARGET);
    }
    if let Some(ghost) = &view.ghost {
        let ink = palette::ROBOT_INK.mix(palette::FLOOR, palette::GHOST_FADE);
        let heading = palette::ghost_mode_color(ghost.trail.last().and_then(|r| r.mode));
        robot_shapes(
            mesh,
            &ghost.pose,
            &view.robot,
            ink,
            palette::ROBOT_FILL,
            heading,
        );
    }
    let heading = palette::mode_color(view.current_mode());
    robot_shapes(
        mesh,
        &view.pose,
        &view.robot,
        palette::ROBOT_INK,
        palette::ROBOT_FILL,
        heading,
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::RenderOptions;
    use fuzzynav_sim::{Arena, NavOverlay, SonarParams};

    #[test]
    fn sensor_one_is_drawn_on_the_robots_left() {
        let options = RenderOptions::default();
        let overlay = NavOverlay::default();
        let pose = Pose::new(DVec2::new(5.0, 4.0), 0.0); // heading +x: left is +y
        let sonar = SonarParams::default();
        let mut ranges = [sonar.max_range; 7];
        ranges[0] = 0.5; // only sensor 1 senses something
        let arena = Arena {
            min: DVec2::ZERO,
            max: DVec2::new(12.0, 8.0),
            wall_thickness: 0.1,
        };
        let view = SceneView {
            pose,
            sonar,
            ranges: Some(ranges),
            ..SceneView::hand_made(arena, &[], &overlay, &options)
        };
        let mut mesh = Mesh::new();
        build_cones(&mut mesh, &view);
        let sensing = palette::CONE_SENSING.0;
        let sensing_vertices: Vec<_> = mesh
            .buffers
            .vertices
            .iter()
            .filter(|v| v.color.0[..3] == sensing[..3])
            .collect();
        assert!(!sensing_vertices.is_empty());
        assert!(sensing_vertices.iter().all(|v| v.position[1] > 4.0 + 0.19));
        // The sensing fan is 0.5 m long, from the body edge.
        assert!(
            sensing_vertices
                .iter()
                .all(|v| v.position[1] < 4.0 + 0.2 + 0.5 + 1e-3)
        );
    }
}
