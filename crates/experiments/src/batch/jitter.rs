//! Per-run randomisation of a scenario: start, target and obstacle positions moved by seeded
//! random offsets within stated bounds, and sonar noise set, so one hand-made scenario yields
//! many nearby layouts. Every draw is re-validated; a draw that fails is drawn again a bounded
//! number of times and then skipped (and counted) by the batch.
//!
//! The draw depends only on the run seed and the scenario's name, never on the method, so both
//! methods of a batch drive exactly the same layouts (a paired comparison).

use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use fuzzynav_scenario::Scenario;

/// Default number of draws before a seed's layout is skipped.
pub const DEFAULT_MAX_DRAWS: u32 = 20;

/// The randomisation applied to each run; SI units. All zero = the scenario as written.
/// Serialisable so a shard's manifest can record it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Jitter {
    /// The start position moves by a uniform random offset within a disc of this radius (m).
    pub start_m: f64,
    /// The target moves within a disc of this radius (m).
    pub target_m: f64,
    /// Each obstacle is translated within a disc of this radius (m), independently.
    pub obstacle_m: f64,
    /// Sonar range noise standard deviation (m) written into the run's scenario; `None` keeps
    /// the scenario's own `noise_std`.
    pub sonar_noise_std_m: Option<f64>,
    /// Draws attempted before the layout is skipped (at least 1).
    pub max_draws: u32,
}

impl Default for Jitter {
    /// No randomisation; 20 draws when some is asked for.
    fn default() -> Self {
        Self {
            start_m: 0.0,
            target_m: 0.0,
            obstacle_m: 0.0,
            sonar_noise_std_m: None,
            max_draws: DEFAULT_MAX_DRAWS,
        }
    }
}

/// Why a jitter setting cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("jitter: {0}")]
pub struct JitterError(String);

/// The result of jittering one scenario for one seed.
#[derive(Debug, Clone, PartialEq)]
pub enum Jittered {
    /// A valid layout, after `draws` draws (1 = the first one was valid).
    Layout { scenario: Box<Scenario>, draws: u32 },
    /// Every draw failed the check; the run is skipped.
    Skipped { draws: u32 },
}

impl Jitter {
    /// Whether any position moves (noise alone needs no re-validation).
    pub(crate) fn moves_anything(&self) -> bool {
        self.start_m > 0.0 || self.target_m > 0.0 || self.obstacle_m > 0.0
    }

    /// Checks that every bound is finite and non-negative.
    pub fn validate(&self) -> Result<(), JitterError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(ok(self.start_m) && ok(self.target_m) && ok(self.obstacle_m)) {
            return Err(JitterError(
                "start, target and obstacle jitter must be finite and non-negative (m)".into(),
            ));
        }
        if self.sonar_noise_std_m.is_some_and(|s| !ok(s)) {
            return Err(JitterError(
                "sonar noise std must be finite and non-negative (m)".into(),
            ));
        }
        if self.max_draws == 0 {
            return Err(JitterError("at least one draw is needed".into()));
        }
        Ok(())
    }

    /// One random draw of the scenario (not validated): positions moved, noise set.
    pub fn draw(&self, base: &Scenario, rng: &mut impl Rng) -> Scenario {
        let mut s = base.clone();
        if let Some(noise) = self.sonar_noise_std_m {
            s.sonar.noise_std = noise;
        }
        let start = disc_offset(rng, self.start_m);
        s.start.x += start.x;
        s.start.y += start.y;
        let target = disc_offset(rng, self.target_m);
        s.target.x += target.x;
        s.target.y += target.y;
        for obstacle in &mut s.obstacles {
            obstacle.translate(disc_offset(rng, self.obstacle_m));
        }
        s
    }

    /// The layout of `base` for the run `seed`: drawn with an RNG seeded from the seed and the
    /// scenario's name, accepted when it passes [`Scenario::validate`] and `accept`, drawn again
    /// up to `max_draws` times otherwise. With nothing to move, the scenario (noise set) is
    /// returned after one draw.
    pub fn apply(
        &self,
        base: &Scenario,
        seed: u64,
        mut accept: impl FnMut(&Scenario) -> bool,
    ) -> Jittered {
        let mut rng = Pcg64Mcg::seed_from_u64(layout_seed(&base.name, seed));
        let draws = if self.moves_anything() {
            self.max_draws.max(1)
        } else {
            1
        };
        for draw in 1..=draws {
            let candidate = self.draw(base, &mut rng);
            if candidate.validate().is_ok() && accept(&candidate) {
                return Jittered::Layout {
                    scenario: Box::new(candidate),
                    draws: draw,
                };
            }
        }
        Jittered::Skipped { draws }
    }
}

/// A stable 64-bit seed for (scenario name, run seed): FNV-1a of the name mixed with the seed by
/// SplitMix64, so it does not change between Rust versions or platforms.
pub fn layout_seed(name: &str, seed: u64) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in name.bytes() {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    let mut z = hash ^ seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform random point in the disc of `radius` (zero when the radius is not positive).
fn disc_offset(rng: &mut impl Rng, radius: f64) -> DVec2 {
    if radius <= 0.0 || !radius.is_finite() {
        return DVec2::ZERO;
    }
    let r = radius * rng.random::<f64>().sqrt();
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    DVec2::from_angle(angle) * r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> Scenario {
        Scenario::from_ron_str(
            "Scenario(name: \"j\", arena: (min: (0, 0), max: (10, 8)), start: (x: 1, y: 4), \
             target: (x: 9, y: 4), obstacles: [Circle(center: (5, 4), radius: 0.5), \
             Rectangle(min: (6, 1), max: (7, 2))])",
            "j.ron",
        )
        .unwrap()
    }

    #[test]
    fn offsets_stay_within_bounds_and_are_seeded() {
        let jitter = Jitter {
            start_m: 0.3,
            target_m: 0.2,
            obstacle_m: 0.1,
            sonar_noise_std_m: Some(0.02),
            max_draws: 5,
        };
        let s = base();
        for seed in 0..50 {
            let Jittered::Layout { scenario, .. } = jitter.apply(&s, seed, |_| true) else {
                panic!("seed {seed} skipped");
            };
            assert!(scenario.start.position().distance(s.start.position()) <= 0.3 + 1e-12);
            assert!(scenario.target.to_dvec2().distance(s.target.to_dvec2()) <= 0.2 + 1e-12);
            assert_eq!(scenario.sonar.noise_std, 0.02);
            let again = jitter.apply(&s, seed, |_| true);
            assert_eq!(
                again,
                Jittered::Layout {
                    scenario: scenario.clone(),
                    draws: 1
                }
            );
        }
    }

    #[test]
    fn invalid_draws_are_redrawn_then_skipped() {
        // A start jitter so large that most draws leave the arena or hit the circle.
        let jitter = Jitter {
            start_m: 50.0,
            max_draws: 4,
            ..Jitter::default()
        };
        assert_eq!(
            jitter.apply(&base(), 1, |_| false),
            Jittered::Skipped { draws: 4 }
        );
        let mut any_layout = false;
        for seed in 0..40 {
            if let Jittered::Layout { scenario, .. } = jitter.apply(&base(), seed, |_| true) {
                assert!(scenario.validate().is_ok());
                any_layout = true;
            }
        }
        assert!(any_layout);
    }

    #[test]
    fn bad_bounds_are_refused() {
        let jitter = Jitter {
            obstacle_m: -1.0,
            ..Jitter::default()
        };
        assert!(jitter.validate().is_err());
        assert!(Jitter::default().validate().is_ok());
    }
}
