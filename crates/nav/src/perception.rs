//! The controllers' inputs (paper Eq. 4–5), computed from the sonar readings and the pose with
//! respect to the *current* target: the intermediate target G while the emergency situation
//! preventing behaviour is active, the final target otherwise. The readings are the
//! simulation's; the sensing counts and group minima are the paper's, so they live here.

use glam::DVec2;

use fuzzynav_sim::robot::wrap_angle;
use fuzzynav_sim::{Pose, SONAR_COUNT, SonarReadings};

/// The paper's perception (Eq. 4–5) computed from one set of readings: which sensors sense an
/// obstacle, the group counts and minima, and the target's bearing and distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perception {
    /// d_1..d_7 behind the counts and minima: which side is open is something only the
    /// individual readings tell.
    pub ranges: [f64; SONAR_COUNT],
    /// Sensor i senses an obstacle: d_i ≤ threshold.
    pub senses: [bool; SONAR_COUNT],
    /// n_L: sensing sensors among 1–3 (indices 0..=2).
    pub n_left: usize,
    /// n_F: sensing sensors among 3–5 (indices 2..=4).
    pub n_front: usize,
    /// n_R: sensing sensors among 5–7 (indices 4..=6).
    pub n_right: usize,
    /// d_L: minimum reading of sensors 1–3 (m).
    pub d_left: f64,
    /// d_F: minimum reading of sensors 3–5 (m).
    pub d_front: f64,
    /// d_R: minimum reading of sensors 5–7 (m).
    pub d_right: f64,
    /// φ_t = α − θ, the target's bearing relative to the heading, wrapped to (−π, π] (rad).
    pub phi_target: f64,
    /// d_T, distance from P to the target (m).
    pub(crate) d_target: f64,
}

impl Perception {
    /// The same perception with `senses` replaced (e.g. held by a hysteresis band) and the
    /// counts n_L, n_F, n_R recomputed from them.
    pub(crate) fn with_senses(mut self, senses: [bool; SONAR_COUNT]) -> Self {
        let count = |first: usize, last: usize| senses[first..=last].iter().filter(|s| **s).count();
        self.senses = senses;
        self.n_left = count(0, 2);
        self.n_front = count(2, 4);
        self.n_right = count(4, 6);
        self
    }

    /// Computes Eq. (4)–(5); `threshold` is d_th or whatever cap the method applies
    /// (e.g. min(d_th, d_it)).
    pub fn new(readings: &SonarReadings, threshold: f64, pose: Pose, target: DVec2) -> Self {
        let to_target = target - pose.position;
        let bearing = to_target.y.atan2(to_target.x);
        Self {
            ranges: readings.ranges,
            senses: [false; SONAR_COUNT],
            n_left: 0,
            n_front: 0,
            n_right: 0,
            d_left: readings.min_of(0, 2),
            d_front: readings.min_of(2, 4),
            d_right: readings.min_of(4, 6),
            phi_target: wrap_angle(bearing - pose.heading),
            d_target: to_target.length(),
        }
        .with_senses(readings.ranges.map(|d| d <= threshold))
    }
}

/// The cap of paper-spec §2: a sensor senses an obstacle when its reading is at most
/// min(d_th, d_it), so obstacles beyond the current target do not count.
pub(crate) fn sensing_threshold(detection_threshold: f64, distance_to_target: f64) -> f64 {
    detection_threshold.min(distance_to_target)
}

/// Perception relative to `current_target`, with the d_it cap on the sensing threshold.
pub(crate) fn perceive(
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
pub(crate) fn perceive_with_hysteresis(
    readings: &SonarReadings,
    pose: Pose,
    current_target: DVec2,
    detection_threshold: f64,
    previous_senses: &[bool; fuzzynav_sim::SONAR_COUNT],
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

/// How far along the way to the current target the corridor must be clear (m); nearer
/// targets need only be clear up to them.
pub(crate) const OPEN_WAY_LENGTH: f64 = 0.8;
/// Clearance the corridor keeps beyond the body radius (m).
pub(crate) const OPEN_WAY_MARGIN: f64 = 0.05;

/// [`way_open_toward_target`], with the arcs of the cones that do not face the target
/// replaced by what memory knows, when there is a memory. A sonar cannot tell where on its
/// 30° arc an echo came from, so the arc test alone calls a doorway closed whenever a door post
/// sits at the edge of a neighbouring cone; memory, built from many poses, knows where the
/// post is. The cone facing the target must still read past the corridor.
pub(crate) fn way_open_with_memory(
    perception: &Perception,
    sonar: &fuzzynav_sim::SonarRing,
    body_radius: f64,
    memory: Option<(&crate::memory::OccupancyMemory, Pose)>,
) -> bool {
    let params = sonar.params();
    let field = params
        .mounting_angles
        .iter()
        .map(|a| a.abs())
        .fold(0.0, f64::max)
        + params.half_aperture;
    if perception.phi_target.abs() > field {
        return false;
    }
    let direction = DVec2::from_angle(perception.phi_target);
    let length = perception.d_target.min(OPEN_WAY_LENGTH);
    if let Some((memory, pose)) = memory {
        let facing_clear = (0..perception.ranges.len()).all(|i| {
            let off =
                fuzzynav_sim::robot::wrap_angle(params.mounting_angles[i] - perception.phi_target);
            off.abs() > params.half_aperture || perception.ranges[i] >= length
        });
        let end = pose.world_from_robot(direction * length);
        return facing_clear && memory.segment_clear(pose.position, end);
    }
    let clearance = body_radius + OPEN_WAY_MARGIN;
    let origin = Pose::new(DVec2::ZERO, 0.0);
    perception.ranges.iter().enumerate().all(|(i, &range)| {
        if range >= params.max_range {
            return true;
        }
        let cone = sonar.cone(i, origin);
        [-1.0, -0.5, 0.0, 0.5, 1.0].iter().all(|k| {
            let point = cone.apex_in_world
                + range * DVec2::from_angle(cone.direction + k * params.half_aperture);
            let along = point.dot(direction).clamp(0.0, length);
            point.distance(direction * along) >= clearance
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_origin(ranges: [f64; fuzzynav_sim::SONAR_COUNT], held: &[bool; 7]) -> Perception {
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

    #[test]
    fn perception_groups_share_sensors_3_and_5() {
        let readings = SonarReadings::new([0.5, 0.9, 2.0, 3.0, 1.1, 3.0, 0.4]);
        let pose = Pose::new(DVec2::new(1.0, 1.0), 0.5 * std::f64::consts::PI);
        let p = Perception::new(&readings, 1.2, pose, DVec2::new(2.0, 1.0));
        assert_eq!(p.senses, [true, true, false, false, true, false, true]);
        assert_eq!((p.n_left, p.n_front, p.n_right), (2, 1, 2));
        assert_eq!((p.d_left, p.d_front, p.d_right), (0.5, 1.1, 0.4));
        assert!(
            (p.phi_target + 0.5 * std::f64::consts::PI).abs() < 1e-12,
            "target to the right: {}",
            p.phi_target
        );
        assert!((p.d_target - 1.0).abs() < 1e-12);
        let behind = Perception::new(
            &readings,
            1.2,
            Pose::new(DVec2::ZERO, 0.0),
            DVec2::new(-1.0, 0.0),
        );
        assert_eq!(behind.phi_target, std::f64::consts::PI);
    }
}
