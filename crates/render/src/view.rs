//! What the renderer draws: a read-only view borrowed from the simulation (or made by hand in
//! tests), plus the user's display options. The renderer owns none of this state.

use glam::DVec2;

use fuzzynav_sim::{
    Arena, Mode, NavOverlay, Obstacle, Pose, RobotParams, SONAR_COUNT, SonarParams, TraceRow,
    WheelSpeeds,
};

/// Display switches of the scene; the window's View menu edits one of these.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// Metre grid on the floor, with labels.
    pub grid: bool,
    /// The seven sonar cones.
    pub cones: bool,
    /// The legend strip at the bottom.
    pub legend: bool,
    /// Obstacle names ("OBS1") at their centres.
    pub obstacle_names: bool,
    /// Paint text (grid labels, names, legend) with the renderer's own egui pass. The window
    /// turns this off and calls [`crate::labels::paint_labels`] from its own egui pass.
    pub builtin_labels: bool,
    /// Trail line width (px).
    pub trail_width_px: f32,
    /// What the method remembers ([`NavOverlay::cells`]) and the route it follows
    /// ([`NavOverlay::route`]), under the robot: off by default, since it hides the floor; on
    /// in failure renders, where what the robot believed explains what it did.
    pub memory: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            grid: true,
            cones: true,
            legend: true,
            obstacle_names: true,
            builtin_labels: true,
            trail_width_px: 2.5,
            memory: false,
        }
    }
}

/// Compare mode: another run (the baseline) drawn faded under the main one.
#[derive(Debug, Clone, Copy)]
pub struct GhostView<'a> {
    pub pose: Pose,
    pub trail: &'a [TraceRow],
    /// The ghost run's name in the legend ("baseline" shows as "baseline (faded)").
    pub label: &'a str,
    /// The modes the ghost's navigator declares, so the legend keys a ghost whose modes the
    /// main run lacks (the window can run the baseline with the proposed method as its ghost).
    pub modes: &'a [Mode],
}

/// Everything one frame of the scene shows, borrowed for the duration of one draw.
#[derive(Debug, Clone, Copy)]
pub struct SceneView<'a> {
    pub arena: Arena,
    /// The real obstacles, the same shapes the sim collides with and the sonar senses.
    pub obstacles: &'a [Obstacle],
    pub robot: RobotParams,
    pub pose: Pose,
    pub sonar: SonarParams,
    /// The current sonar readings d_1..d_7 (m); `None` draws no cones (e.g. before the first step).
    pub ranges: Option<[f64; SONAR_COUNT]>,
    /// The trail: one row per step; position and mode are used.
    pub trail: &'a [TraceRow],
    /// The final target T.
    pub target: DVec2,
    /// The navigator's memory as display primitives (markers, polylines).
    pub overlay: &'a NavOverlay,
    /// The modes the navigator declares ([`fuzzynav_sim::Navigator::modes`]): the legend lists
    /// them, coloured as the trail colours them, so it keys this method and no other.
    pub modes: &'a [Mode],
    pub ghost: Option<GhostView<'a>>,
    pub options: &'a RenderOptions,
    /// Bumped by the editor whenever obstacles or the arena change. The renderer also hashes
    /// the obstacles, so a forgotten bump cannot show stale geometry.
    pub edit_generation: u64,
    /// Simulation time shown in the legend, if any.
    pub time_s: Option<f64>,
}

impl<'a> SceneView<'a> {
    /// A hand-made scene for the unit tests: `obstacles` in `arena`, the default robot and
    /// sonar at the arena's lower-left quarter heading +x, no readings, no trail, no modes, the
    /// target near the right wall. Override fields with struct update syntax.
    #[cfg(test)]
    pub(crate) fn hand_made(
        arena: Arena,
        obstacles: &'a [Obstacle],
        overlay: &'a NavOverlay,
        options: &'a RenderOptions,
    ) -> SceneView<'a> {
        let size = arena.max - arena.min;
        SceneView {
            arena,
            obstacles,
            robot: RobotParams::default(),
            pose: Pose::new(arena.min + size * DVec2::new(0.1, 0.5), 0.0),
            sonar: SonarParams::default(),
            ranges: None,
            trail: &[],
            target: arena.min + size * DVec2::new(0.9, 0.5),
            overlay,
            modes: &[],
            ghost: None,
            options,
            edit_generation: 0,
            time_s: None,
        }
    }

    /// The mode at the end of the trail, used to colour the robot's heading mark.
    pub(crate) fn current_mode(&self) -> Option<Mode> {
        self.trail.last().and_then(|row| row.mode)
    }
}

/// Trace rows with only a position and a mode set, for hand-made scenes (tests, benches,
/// previews). Headings follow the direction of travel.
pub fn trail_from_points(points: &[(DVec2, Option<Mode>)]) -> Vec<TraceRow> {
    let mut heading = 0.0;
    points
        .iter()
        .enumerate()
        .map(|(i, (position, mode))| {
            if let Some((next, _)) = points.get(i + 1) {
                let along = *next - *position;
                if along.length_squared() > 0.0 {
                    heading = along.y.atan2(along.x);
                }
            }
            TraceRow {
                time: i as f64 * 0.01,
                pose: Pose {
                    position: *position,
                    heading,
                },
                speeds: WheelSpeeds::default(),
                linear: 0.0,
                angular: 0.0,
                ranges: [0.0; SONAR_COUNT],
                mode: *mode,
                mode_value: None,
                current_target: DVec2::ZERO,
                active_polylines: 0,
            }
        })
        .collect()
}
