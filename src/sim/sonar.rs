//! The ring of seven ultrasonic sonars. Each is a cone; its reading is the distance to the
//! nearest obstacle point inside the cone's sector (exact, not a few rays).

use glam::DVec2;

/// The paper's robot carries seven sonars, numbered 1..7 from left to right.
pub const SONAR_COUNT: usize = 7;

/// Sonar configuration; SI units (angles in rad, relative to the heading, CCW positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarParams {
    /// Mounting angle of sensors 1..7 (index 0..6) relative to the heading.
    pub mounting_angles: [f64; SONAR_COUNT],
    /// Half of each cone's aperture.
    pub half_aperture: f64,
    /// d_max: a reading with nothing in range equals this.
    pub max_range: f64,
    /// d_th: a sensor "senses an obstacle" when its reading is at or below this.
    pub detection_threshold: f64,
    /// Standard deviation of additive Gaussian range noise (m); 0 disables noise.
    pub noise_std: f64,
}

impl Default for SonarParams {
    /// paper-spec §2: +90, +60, +30, 0, −30, −60, −90°, half-angle 15°, 3 m, d_th = 1.2 m.
    fn default() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            mounting_angles: [90.0, 60.0, 30.0, 0.0, -30.0, -60.0, -90.0].map(|a| a * deg),
            half_aperture: 15.0 * deg,
            max_range: 3.0,
            detection_threshold: 1.2,
            noise_std: 0.0,
        }
    }
}

/// One step's readings of the whole ring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarReadings {
    /// d_1..d_7 (m), each in [0, max_range].
    pub ranges: [f64; SONAR_COUNT],
}
