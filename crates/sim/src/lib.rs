//! The world and the body: obstacles as parry2d shapes, the differential-drive robot, the sonar
//! ring, collisions, the fixed-step clock and the metrics. Knows nothing of fuzzy logic nor of
//! any method's notions; the navigation method plugs in through [`Navigator`] and reports an
//! opaque [`Mode`] and neutral display primitives ([`NavOverlay`]).
//!
//! ```
//! use fuzzynav_sim::{Outcome, Simulation, SimulationConfig};
//! use fuzzynav_sim::reference::GoToGoal;
//!
//! // The paper's empty 12×8 m arena, from (1, 4) to (10.5, 4).
//! let config = SimulationConfig::default();
//! config.validate().expect("the default config is valid");
//! let mut sim = Simulation::new(config, Box::new(GoToGoal::default()));
//! assert_eq!(sim.run_to_end(), Outcome::ReachedTarget);
//! assert!(sim.metrics().course_length > 9.0);
//! assert_eq!(sim.trace().len() as u64, sim.steps());
//! ```

pub mod geometry;
pub mod metrics;
pub mod mode;
pub mod navigator;
pub mod reference;
pub mod robot;
pub mod simulation;
pub mod sonar;
pub mod world;

pub use glam::DVec2;
pub use metrics::{Metrics, Outcome, StepSample, TimeoutReason};
pub use mode::{MAX_MODES, Mode};
pub use navigator::{Decision, NavInput, NavOverlay, Navigator, OverlayCell, OverlayPolyline};
pub use robot::{BodyVelocity, Pose, Robot, RobotParams, WheelSpeeds, integrate_pose, wrap_angle};
pub use simulation::{
    ConfigError, LOOP_MIN_PROGRESS, Simulation, SimulationConfig, StepStatus, TraceRow,
};
pub use sonar::{Cone, ConeHit, SONAR_COUNT, SonarParams, SonarReadings, SonarRing};
pub use world::{Arena, BodyHit, Neighbourhood, Obstacle, ObstacleShape, ShapeError, World};
