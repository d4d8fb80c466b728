//! The seam between the simulation and a navigation method: the simulation senses and
//! integrates, the navigator decides. The navigator owns its memory and its vocabulary; what
//! crosses the seam is neutral: wheel speeds, an opaque [`Mode`] label with an optional scalar,
//! and display primitives ([`NavOverlay`]: a point, markers, polylines). The simulation records
//! them without knowing what they mean; `nav/` says what they mean for each method.

use glam::DVec2;

use super::mode::Mode;
use super::robot::{Pose, RobotParams, WheelSpeeds};
use super::sonar::{SonarReadings, SonarRing};

/// What a navigator sees at one step: only what the robot can know (its sensors, its pose, its
/// target, its own constants), never the real world, so a method cannot cheat by looking at
/// the obstacles. Everything is borrowed from the simulation for the duration of `decide`.
#[derive(Debug, Clone, Copy)]
pub struct NavInput<'a> {
    /// Sonar readings of the real world this step (noise included).
    pub readings: &'a SonarReadings,
    /// The robot pose at the start of this step (true pose, no odometry error).
    pub pose: Pose,
    /// The final target T.
    pub target: DVec2,
    /// Simulation time at the start of this step (s).
    pub time: f64,
    /// τ, the fixed step (s).
    pub dt: f64,
    /// The robot constants, for inverse kinematics and speed limits.
    pub robot: &'a RobotParams,
    /// The sonar ring, so a navigator can run a virtual sonar pass over its own shapes.
    pub sonar: &'a SonarRing,
}

/// What a navigator decided at one step: the speeds the simulation acts on, plus a label and a
/// scalar it only records (metrics, trace), so methods can explain themselves without the
/// simulation learning their notions.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Decision {
    /// The wheel speeds to apply; clamped to the motor limit by the simulation.
    pub speeds: WheelSpeeds,
    /// The mode the method was in, one of [`Navigator::modes`], if the method has modes.
    pub mode: Option<Mode>,
    /// A scalar the method reports with its mode (the proposed method's behaviour value B_v),
    /// for the trace and plots; dropped by the simulation if not finite.
    pub mode_value: Option<f64>,
}

/// What a navigator has built so far, as display primitives: the renderer, the figure and the
/// panels draw these without knowing which method made them (the proposed method's
/// intermediate targets are the markers, its virtual obstacles the polylines).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavOverlay {
    /// The point the robot steers to now, if it differs from the final target.
    pub current_target: Option<DVec2>,
    /// Points the method marked so far (world frame, m), oldest first.
    pub markers: Vec<DVec2>,
    /// Open polylines the method built, each active (in use) or pending.
    pub polylines: Vec<OverlayPolyline>,
    /// Squares of the floor the method holds occupied (the proposed method's evidence grid).
    /// A failure is often explained by what the robot believes rather than by what is there,
    /// so the renderer can show this under the robot (`RenderOptions::memory`).
    pub cells: Vec<OverlayCell>,
    /// The way the method plans to go from the robot on, if it follows a planned one (the
    /// proposed method's route through its memory); empty while it steers straight.
    pub route: Vec<DVec2>,
}

/// One square of a method's map of the floor, for display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlayCell {
    /// Its centre in the world frame (m).
    pub center: DVec2,
    /// Its side (m).
    pub size: f64,
    /// Whether the method is sure something is there (the proposed method: echoes from
    /// different directions agree), rather than guessing it from one view.
    pub certain: bool,
}

/// One open polyline of an overlay; drawn solid when active, dashed while pending.
#[derive(Debug, Clone, PartialEq)]
pub struct OverlayPolyline {
    /// The vertices in the world frame (m).
    pub points: Vec<DVec2>,
    /// Whether the method uses it yet (pending ones are shown so the user sees them coming).
    pub active: bool,
}

/// A navigation method. Implementations are deterministic given their construction seed.
pub trait Navigator: Send {
    /// Short machine name, e.g. "proposed", "baseline", "go-to-goal".
    fn name(&self) -> &str;
    /// Decide the wheel speeds for this step. Must return finite speeds.
    fn decide(&mut self, input: &NavInput<'_>) -> Decision;
    /// Every mode [`Decision::mode`] may carry, in index order: the per-mode time of the run
    /// summaries and the legends of the renderer are built from this list, so they show a
    /// method's own modes before any step; the simulation checks in debug builds that reported
    /// modes are declared here. The default, no modes, suits methods that report none.
    fn modes(&self) -> &'static [Mode] {
        &[]
    }
    /// The method's memory for display; cheap to call once per frame.
    fn overlay(&self) -> NavOverlay;
    /// How many times the method has escaped a trap (its own notion of an escape).
    fn escapes(&self) -> u32 {
        0
    }
    /// The target steered to now, for the per-step trace. The default goes through
    /// [`Navigator::overlay`]; override it when the overlay is costly to build.
    fn current_target(&self) -> Option<DVec2> {
        self.overlay().current_target
    }
    /// How many of the overlay's polylines are active, for the per-step trace (the proposed
    /// method's virtual obstacles). The default goes through [`Navigator::overlay`]; override it
    /// when the overlay is costly to build.
    fn active_polyline_count(&self) -> u32 {
        self.overlay().polylines.iter().filter(|p| p.active).count() as u32
    }
}
