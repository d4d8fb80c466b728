//! The generated scenes that `fuzzynav bench` and `cargo bench` measure step and sonar costs
//! in: seeded random obstacles at a fixed density, so the 50-, 500- and 5,000-obstacle scenes
//! differ only in size and what grows with the obstacle count is the cost of finding the near
//! ones, not how many are near.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

use fuzzynav_sim::{Arena, DVec2, Obstacle, ObstacleShape, Pose, SimulationConfig, World};

/// The obstacle counts of the bench scenes the issue-15 figures name.
pub const BENCH_SCENE_SIZES: [usize; 3] = [50, 500, 5000];

/// Obstacles in the reference scene: 50 in 20 × 20 m. Other counts keep this density.
const REFERENCE_COUNT: f64 = 50.0;
/// Side of the reference scene's arena (m).
const REFERENCE_SIDE: f64 = 20.0;

/// Side of the square arena of a bench scene with `count` obstacles: 20 m for 50, growing with
/// the square root of the count so the density stays one obstacle per 8 m².
pub(crate) fn bench_scene_side(count: usize) -> f64 {
    REFERENCE_SIDE * (count.max(1) as f64 / REFERENCE_COUNT).sqrt().max(1.0)
}

/// A square arena with `count` seeded random rectangles, circles and star-shaped (concave)
/// polygons of 0.2–0.8 m, kept off the corners (1.5, 1.5) and (side − 1.5, side − 1.5) where the
/// default run starts and ends. 50 obstacles give the 20 × 20 m scene `fuzzynav bench` has
/// always measured.
pub(crate) fn bench_scene(count: usize, seed: u64) -> SimulationConfig {
    let side = bench_scene_side(count);
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let arena = Arena {
        min: DVec2::ZERO,
        max: DVec2::splat(side),
        wall_thickness: 0.1,
    };
    let keep_clear = [DVec2::splat(1.5), DVec2::splat(side - 1.5)];
    let mut obstacles = Vec::with_capacity(count);
    while obstacles.len() < count {
        let center = DVec2::new(
            rng.random_range(1.0..side - 1.0),
            rng.random_range(1.0..side - 1.0),
        );
        let size = rng.random_range(0.2..0.8);
        if keep_clear.iter().any(|p| p.distance(center) < size + 1.0) {
            continue;
        }
        let shape = match obstacles.len() % 3 {
            0 => ObstacleShape::Rectangle {
                center,
                half_extents: DVec2::new(size, rng.random_range(0.1..size)),
                angle: rng.random_range(-3.1..3.1),
            },
            1 => ObstacleShape::Circle {
                center,
                radius: size,
            },
            _ => {
                let n = rng.random_range(5..9);
                let vertices = (0..n)
                    .map(|k| {
                        let angle = std::f64::consts::TAU * k as f64 / n as f64;
                        let radius = if k % 2 == 0 {
                            size
                        } else {
                            size * rng.random_range(0.3..0.7)
                        };
                        center + DVec2::from_angle(angle) * radius
                    })
                    .collect();
                ObstacleShape::Polygon { vertices }
            }
        };
        obstacles.push(Obstacle::new(shape));
    }
    SimulationConfig {
        arena,
        obstacles,
        start: Pose::new(keep_clear[0], 0.0),
        target: keep_clear[1],
        ..SimulationConfig::default()
    }
}

/// A bench scene with what a measurement cycles through: poses whose body disc is clear of
/// every obstacle (for ring reads) and start/target pairs (for runs).
#[derive(Debug, Clone)]
pub struct BenchScene {
    /// The scene (trace on, no loop detection: as [`bench_scene`] returns it).
    pub config: SimulationConfig,
    /// Its world, built once.
    pub world: World,
    /// 1,024 seeded free poses, in pairs within one 20 × 20 m tile.
    pub poses: Vec<Pose>,
    /// 512 start/target pairs: the pairs of poses.
    pub(crate) endpoints: Vec<(Pose, DVec2)>,
}

impl BenchScene {
    /// The scene of `count` obstacles drawn from `seed`, its poses drawn from `seed` too.
    /// The poses come in pairs within one 20 × 20 m tile of the arena (the whole arena of the
    /// 50-obstacle scene, a random tile of the larger ones), so a run from one to the other is
    /// as long in every scene and only the world around it grows.
    pub fn new(count: usize, seed: u64) -> Self {
        let config = bench_scene(count, seed);
        let world = World::new(config.arena, config.obstacles.clone());
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let tiles = (bench_scene_side(count) / REFERENCE_SIDE).floor().max(1.0) as u32;
        let radius = config.robot.body_radius;
        let mut poses = Vec::with_capacity(1024);
        while poses.len() < 1024 {
            // No tile is drawn when there is one, so the 50-obstacle scene's poses stay the
            // ones `fuzzynav bench` has always used.
            let tile = if tiles > 1 {
                DVec2::new(
                    f64::from(rng.random_range(0..tiles)),
                    f64::from(rng.random_range(0..tiles)),
                ) * REFERENCE_SIDE
            } else {
                DVec2::ZERO
            };
            for _ in 0..2 {
                let pose = loop {
                    let position = tile
                        + DVec2::new(
                            rng.random_range(0.5..REFERENCE_SIDE - 0.5),
                            rng.random_range(0.5..REFERENCE_SIDE - 0.5),
                        );
                    if world.distance_to_obstacles(position).0 > radius + 0.05 {
                        break Pose::new(position, rng.random_range(-3.1..3.1));
                    }
                };
                poses.push(pose);
            }
        }
        let endpoints = poses
            .chunks_exact(2)
            .map(|pair| (pair[0], pair[1].position))
            .collect();
        Self {
            config,
            world,
            poses,
            endpoints,
        }
    }

    /// The configuration of the `k`-th run of a step measurement: the next start/target pair,
    /// trace off, loop detection after 20 s (so a trapped run ends and the next begins).
    pub fn run_config(&self, k: usize) -> SimulationConfig {
        let mut run = self.config.clone();
        if let Some((start, target)) = self.endpoints.get(k % self.endpoints.len().max(1)) {
            run.start = *start;
            run.target = *target;
        }
        run.record_trace = false;
        run.loop_timeout = Some(20.0);
        run
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_keep_the_density_and_the_fifty_obstacle_scene() {
        assert_eq!(bench_scene_side(50), 20.0);
        assert!((bench_scene_side(5000) - 200.0).abs() < 1e-9);
        let small = bench_scene(50, 1);
        assert_eq!(small.obstacles.len(), 50);
        assert_eq!(small.arena.max, DVec2::splat(20.0));
        let large = BenchScene::new(500, 1);
        assert_eq!(large.config.obstacles.len(), 500);
        assert_eq!(large.endpoints.len(), 512);
        assert!(
            large
                .poses
                .iter()
                .all(|p| large.world.distance_to_obstacles(p.position).0 > 0.2)
        );
        // Runs are as long as in the 50-obstacle scene: start and target share a tile.
        for (start, target) in &large.endpoints {
            let tile = |p: DVec2| (p / 20.0).floor();
            assert_eq!(tile(start.position), tile(*target));
        }
    }
}
