//! The world and the body: obstacles as parry2d shapes, the differential-drive robot, the sonar
//! ring, collisions, the fixed-step clock and the metrics. Knows nothing of fuzzy logic; the
//! navigation method plugs in through [`Navigator`].

pub mod metrics;
pub mod navigator;
pub mod reference;
pub mod robot;
pub mod simulation;
pub mod sonar;
pub mod world;

pub use glam::DVec2;
pub use metrics::{Metrics, Outcome, StepSample, TimeoutReason};
pub use navigator::{Behaviour, Decision, NavInput, NavOverlay, Navigator, VirtualObstacle};
pub use robot::{BodyVelocity, Pose, Robot, RobotParams, WheelSpeeds, integrate_pose, wrap_angle};
pub use simulation::{
    ConfigError, LOOP_MIN_PROGRESS, Simulation, SimulationConfig, StepStatus, TraceRow,
};
pub use sonar::{Cone, ConeHit, Perception, SONAR_COUNT, SonarParams, SonarReadings, SonarRing};
pub use world::{Arena, BodyHit, Obstacle, ObstacleShape, ShapeError, World};
