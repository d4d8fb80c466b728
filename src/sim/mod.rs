//! The world and the body: obstacles as parry2d shapes, the differential-drive robot, the sonar
//! ring, collisions, the fixed-step clock and the metrics. Knows nothing of fuzzy logic; the
//! navigation method plugs in through [`Navigator`].

pub mod metrics;
pub mod navigator;
pub mod robot;
pub mod simulation;
pub mod sonar;
pub mod world;

pub use glam::DVec2;
pub use metrics::{Metrics, Outcome, TimeoutReason};
pub use navigator::{Behaviour, Decision, NavInput, NavOverlay, Navigator, VirtualObstacle};
pub use robot::{BodyVelocity, Pose, Robot, RobotParams, WheelSpeeds};
pub use simulation::{Simulation, SimulationConfig, StepStatus, TraceRow};
pub use sonar::{Perception, SonarParams, SonarReadings, SonarRing, SONAR_COUNT};
pub use world::{Arena, Obstacle, ObstacleShape, World};
