//! The seam between the simulation and a navigation method: the simulation senses and
//! integrates, the navigator decides. The navigator owns its memory (virtual obstacles,
//! intermediate targets); the simulation only records what it reports.

use glam::DVec2;

use super::robot::{Pose, RobotParams, WheelSpeeds};
use super::sonar::{SonarReadings, SonarRing};
use super::world::World;

/// The four reactive behaviours of the paper, as a label the trace and the renderer can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Behaviour {
    /// TR: head for the current target.
    TargetReaching,
    /// WF: keep a wall on one side.
    WallFollowing,
    /// OA: turn away from what is in front.
    ObstacleAvoiding,
    /// ESP: the robot is in a concave trap; the virtual obstacle algorithm is in charge.
    EmergencyPreventing,
}

impl Behaviour {
    /// All behaviours in severity order (the order of the B_v universe).
    pub const ALL: [Behaviour; 4] = [
        Behaviour::TargetReaching,
        Behaviour::WallFollowing,
        Behaviour::ObstacleAvoiding,
        Behaviour::EmergencyPreventing,
    ];

    /// The paper's abbreviation (TR, WF, OA, ESP), used in tables, traces and legends.
    pub fn abbreviation(self) -> &'static str {
        match self {
            Behaviour::TargetReaching => "TR",
            Behaviour::WallFollowing => "WF",
            Behaviour::ObstacleAvoiding => "OA",
            Behaviour::EmergencyPreventing => "ESP",
        }
    }

    /// Index into [`Behaviour::ALL`], for per-behaviour arrays.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// What a navigator sees at one step. Everything is borrowed from the simulation for the
/// duration of `decide`.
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
    /// The real world. A navigator must sense it only through `readings` (it is "unknown" to
    /// the method); it is here for reference navigators and debugging overlays.
    pub world: &'a World,
}

/// What a navigator decided at one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Decision {
    /// The wheel speeds to apply; clamped to the motor limit by the simulation.
    pub speeds: WheelSpeeds,
    /// The dominant behaviour, if the method has behaviours.
    pub behaviour: Option<Behaviour>,
    /// The crisp behaviour value B_v on [0, 1], if the method has one.
    pub behaviour_value: Option<f64>,
}

/// What a navigator has built so far, for the trace, the renderer and the panels.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavOverlay {
    /// The target the robot steers to now, if it differs from the final target (G or a VT).
    pub current_target: Option<DVec2>,
    /// Every intermediate target computed so far, oldest first.
    pub intermediate_targets: Vec<DVec2>,
    /// Virtual obstacles as open polylines, with whether each is active (sensed) yet.
    pub virtual_obstacles: Vec<VirtualObstacle>,
}

/// One virtual obstacle: a polyline the virtual sonar senses like a wall (never collided with).
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualObstacle {
    /// The polyline's vertices in the world frame (m).
    pub points: Vec<DVec2>,
    /// Whether the virtual sonar senses it yet (it is pending until the robot leaves the pocket).
    pub active: bool,
}

/// A navigation method. Implementations are deterministic given their construction seed.
pub trait Navigator: Send + std::any::Any {
    /// Short machine name, e.g. "proposed", "baseline", "go-to-goal".
    fn name(&self) -> &str;
    /// Decide the wheel speeds for this step. Must return finite speeds.
    fn decide(&mut self, input: &NavInput<'_>) -> Decision;
    /// The method's memory for display; cheap to call once per frame.
    fn overlay(&self) -> NavOverlay;
    /// How many times the method has escaped a trap (ESP episodes, random VT perturbations).
    fn escapes(&self) -> u32 {
        0
    }
    /// The target steered to now, for the per-step trace. The default goes through
    /// [`Navigator::overlay`]; override it when the overlay is costly to build.
    fn current_target(&self) -> Option<DVec2> {
        self.overlay().current_target
    }
    /// The concrete navigator, so the window can reach method-specific state (swap a tuned
    /// controller in, read the virtual obstacle memory) without the simulation knowing it.
    fn as_any(&self) -> &dyn std::any::Any;
    /// Mutable access to the concrete navigator; see [`Navigator::as_any`].
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any;
    /// How many virtual obstacles the method has built, for the per-step trace. The default goes
    /// through [`Navigator::overlay`]; override it when the overlay is costly to build.
    fn virtual_obstacle_count(&self) -> u32 {
        self.overlay().virtual_obstacles.len() as u32
    }
}
