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

/// Perception as [`perceive`], with a hysteresis band on sensing: a sensor that sensed an
/// obstacle last step keeps sensing it until its reading exceeds the threshold by `band`.
/// Without it a reading hovering at d_th toggles the counts every step, and the behaviour
/// controller alternates between target reaching (spin toward the target) and wall following
/// (drive straight) at 100 Hz, which crawls and inflates Ro (a proposal beyond paper-spec §2).
pub fn perceive_with_hysteresis(
    readings: &SonarReadings,
    pose: Pose,
    current_target: DVec2,
    detection_threshold: f64,
    previous_senses: &[bool; crate::sim::SONAR_COUNT],
    band: f64,
) -> Perception {
    let perception = perceive(readings, pose, current_target, detection_threshold);
    let threshold = sensing_threshold(detection_threshold, perception.d_target);
    let mut senses = perception.senses;
    for ((sense, &held), &range) in senses.iter_mut().zip(previous_senses).zip(&readings.ranges) {
        *sense = *sense || (held && range <= threshold + band);
    }
    perception.with_senses(senses)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_origin(ranges: [f64; crate::sim::SONAR_COUNT], held: &[bool; 7]) -> Perception {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let target = DVec2::new(10.0, 0.0);
        perceive_with_hysteresis(&SonarReadings::new(ranges), pose, target, 1.1, held, 0.1)
    }

    #[test]
    fn a_held_sense_lasts_through_the_band_and_no_further() {
        let held = [false, false, false, false, false, false, true];
        // Sensor 7 at 1.15 m: beyond d_th = 1.1 but within the band, so still sensing.
        let inside = at_origin([3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 1.15], &held);
        assert!(inside.senses[6]);
        assert_eq!((inside.n_left, inside.n_front, inside.n_right), (0, 0, 1));
        // At 1.25 m it lets go.
        let beyond = at_origin([3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 1.25], &held);
        assert!(!beyond.senses[6]);
        assert_eq!(beyond.n_right, 0);
    }

    #[test]
    fn the_band_never_starts_a_sense() {
        let none = [false; 7];
        let p = at_origin([1.15, 1.15, 1.15, 1.15, 1.15, 1.15, 1.15], &none);
        assert_eq!((p.n_left, p.n_front, p.n_right), (0, 0, 0));
        // Shared sensors 3 and 5 count in both their groups, as in Perception::new.
        let p = at_origin([3.0, 3.0, 1.0, 3.0, 1.0, 3.0, 3.0], &none);
        assert_eq!((p.n_left, p.n_front, p.n_right), (1, 2, 1));
    }

    #[test]
    fn the_band_respects_the_d_it_cap() {
        // The current target 0.8 m away caps the threshold at 0.8 m: a held sense at 0.95 m
        // is beyond cap + band and lets go.
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let held = [true; 7];
        let readings = SonarReadings::new([0.95; 7]);
        let p = perceive_with_hysteresis(&readings, pose, DVec2::new(0.8, 0.0), 1.1, &held, 0.1);
        assert_eq!((p.n_left, p.n_front, p.n_right), (0, 0, 0));
    }
}
