//! The sonar ring's geometry in the robot frame, computed once per run: the per-step code of
//! the memory and the emergency layer rotates these vectors by the heading instead of calling
//! sine and cosine for every cone, ray and arc sample (which had made `sincos` a sixth of the
//! default method's step).

use glam::DVec2;

use fuzzynav_sim::{Pose, SONAR_COUNT, SonarRing};

/// Angular samples of each cone's arc, as fractions of the half aperture.
pub(crate) const ARC_FRACTIONS: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];
/// Rays per cone when carving free space.
pub(crate) const RAYS_PER_CONE: usize = 5;

/// An echo stands out when a neighbouring cone reads at least this much farther (m).
pub(crate) const STAND_OUT: f64 = 0.3;

/// Whether cone `i`'s echo stands out from a neighbouring cone's reading: a small obstacle,
/// an end or a corner, something whose echo fills only a part of the cone's arc. An echo its
/// neighbours read alike is a surface they all see (a wall, a shelf's side).
pub(crate) fn stands_out(ranges: &[f64], i: usize) -> bool {
    let range = ranges[i];
    (i > 0 && ranges[i - 1] >= range + STAND_OUT)
        || (i + 1 < ranges.len() && ranges[i + 1] >= range + STAND_OUT)
}

/// Unit vectors and apexes of the ring, robot frame (x ahead, y left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RingFrame {
    /// Each cone's apex (on the body's edge).
    pub apex: [DVec2; SONAR_COUNT],
    /// Each cone's right edge (mounting angle minus the half aperture).
    pub edge: [DVec2; SONAR_COUNT],
    /// The arc samples' directions ([`ARC_FRACTIONS`]).
    pub arc: [[DVec2; ARC_FRACTIONS.len()]; SONAR_COUNT],
    /// The carving rays' directions, evenly across the cone.
    pub rays: [[DVec2; RAYS_PER_CONE]; SONAR_COUNT],
    /// The unseen strip between cones `i` and `i + 1`: where it starts (midway between their
    /// apexes) and its direction (the cones' shared edge direction).
    pub strip: [(DVec2, DVec2); SONAR_COUNT - 1],
    pub half_aperture: f64,
    /// The cosine of the half aperture, for [`RingFrame::holds`].
    pub cos_half: f64,
    pub max_range: f64,
    pub body_radius: f64,
}

impl RingFrame {
    /// The frame of a ring.
    pub fn new(sonar: &SonarRing) -> Self {
        let params = sonar.params();
        let origin = Pose::new(DVec2::ZERO, 0.0);
        let half = params.half_aperture;
        let cones = sonar.cones(origin);
        Self {
            apex: cones.map(|c| c.apex_in_world),
            edge: cones.map(|c| DVec2::from_angle(c.direction - half)),
            arc: cones.map(|c| ARC_FRACTIONS.map(|k| DVec2::from_angle(c.direction + k * half))),
            rays: cones.map(|c| {
                std::array::from_fn(|k| {
                    let t = k as f64 / (RAYS_PER_CONE - 1) as f64;
                    DVec2::from_angle(c.direction - half + 2.0 * half * t)
                })
            }),
            strip: std::array::from_fn(|i| {
                let (a, b) = (cones[i], cones[i + 1]);
                let start = 0.5 * (a.apex_in_world + b.apex_in_world);
                let direction = DVec2::from_angle(0.5 * (a.direction + b.direction));
                (start, direction)
            }),
            half_aperture: half,
            cos_half: half.cos(),
            max_range: params.max_range,
            body_radius: sonar.body_radius(),
        }
    }

    /// The distance from cone `i`'s apex to a point in the robot frame, when the cone's wedge
    /// holds it: a reading past that distance shows the point free.
    pub fn holds(&self, i: usize, local: DVec2) -> Option<f64> {
        let offset = local - self.apex[i];
        let along = offset.dot(self.arc[i][ARC_FRACTIONS.len() / 2]);
        if along <= 0.0 {
            return None;
        }
        let distance = offset.length();
        (along >= distance * self.cos_half).then_some(distance)
    }
}

#[cfg(test)]
impl RingFrame {
    /// The default ring on the default body (0.2 m), which the unit tests of the layers that
    /// use the frame share.
    pub(crate) fn for_tests() -> Self {
        Self::new(&fuzzynav_sim::SonarRing::with_body_radius(
            fuzzynav_sim::SonarParams::default(),
            0.2,
        ))
    }
}
