//! The controllers' inputs (paper Eq. 4–5), computed from the sonar readings and the pose with
//! respect to the *current* target: the intermediate target G while the emergency situation
//! preventing behaviour is active, the final target otherwise.

use glam::DVec2;

use crate::sim::{Perception, Pose, SonarReadings};

/// The cap of paper-spec §2: a sensor senses an obstacle when its reading is at most
/// min(d_th, d_it), so obstacles beyond the current target do not count.
pub fn sensing_threshold(detection_threshold: f64, distance_to_target: f64) -> f64 {
    detection_threshold.min(distance_to_target)
}

/// Perception relative to `current_target`, with the d_it cap on the sensing threshold.
pub fn perceive(
    readings: &SonarReadings,
    pose: Pose,
    current_target: DVec2,
    detection_threshold: f64,
) -> Perception {
    let d_it = pose.position.distance(current_target);
    Perception::new(
        readings,
        sensing_threshold(detection_threshold, d_it),
        pose,
        current_target,
    )
}
