//! The exact sonar sector readings and the shape validation (the paper's perception built on
//! them is tested in `nav::perception`).

use std::f64::consts::{FRAC_PI_2, PI};

use fuzzynav_sim::{
    Arena, Cone, DVec2, Neighbourhood, Obstacle, ObstacleShape, Pose, SONAR_COUNT, ShapeError,
    SonarParams, SonarRing, World,
};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

const DEG: f64 = PI / 180.0;

fn big_arena() -> Arena {
    Arena {
        min: DVec2::splat(-50.0),
        max: DVec2::splat(50.0),
        wall_thickness: 0.1,
    }
}

fn ring() -> SonarRing {
    SonarRing::with_body_radius(SonarParams::default(), 0.2)
}

fn world_with(shapes: Vec<ObstacleShape>) -> World {
    World::new(big_arena(), shapes.into_iter().map(Obstacle::new).collect())
}

#[test]
fn each_sonar_reads_a_wall_at_a_known_distance_exactly() {
    let sonar = ring();
    let pose = Pose::new(DVec2::new(0.4, -0.3), 0.37);
    for i in 0..SONAR_COUNT {
        let cone = sonar.cone(i, pose);
        let axis = DVec2::from_angle(cone.direction);
        for distance in [0.05, 0.5, 1.234567, 2.999] {
            let thickness = 0.1;
            let mid = cone.apex_in_world + axis * (distance + thickness / 2.0);
            let wall = ObstacleShape::Wall {
                from: mid - axis.perp() * 5.0,
                to: mid + axis.perp() * 5.0,
                thickness,
            };
            let readings = sonar.read_exact(&world_with(vec![wall]), pose);
            assert!(
                (readings.ranges[i] - distance).abs() < 1e-9,
                "sensor {}: read {} for a wall at {distance}",
                i + 1,
                readings.ranges[i]
            );
        }
    }
}

#[test]
fn nothing_in_range_reads_max_range() {
    let readings = ring().read_exact(&world_with(vec![]), Pose::new(DVec2::ZERO, 0.0));
    assert_eq!(readings.ranges, [3.0; SONAR_COUNT]);
}

/// Stage-style single-ray sonars miss an obstacle that only enters the cone near its edge.
#[test]
fn a_cone_that_only_grazes_a_corner_still_detects_it() {
    let sonar = ring();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let front = 3; // sensor 4, axis along the heading
    let apex = sonar.cone(front, pose).apex_in_world;
    for (angle, seen) in [(15.0 * DEG - 1e-6, true), (15.0 * DEG + 1e-6, false)] {
        let corner = apex + DVec2::from_angle(angle) * 2.0;
        // A square up and to the left of its corner: only the corner can be inside the cone.
        let square = ObstacleShape::Rectangle {
            center: corner + DVec2::new(-0.25, 0.25),
            half_extents: DVec2::splat(0.25),
            angle: 0.0,
        };
        let reading = sonar.read_exact(&world_with(vec![square]), pose).ranges[front];
        if seen {
            // The square's bottom edge leaves the cone where it crosses the 15° edge ray; that
            // crossing, a few µm left of the corner, is the nearest point inside the cone.
            let expected = (corner - apex).y / (15.0 * DEG).sin();
            assert!((2.0 - expected) > 1e-6 && (2.0 - expected) < 1e-5);
            assert!(
                (reading - expected).abs() < 1e-9,
                "grazed corner read {reading}, expected {expected}"
            );
        } else {
            assert_eq!(
                reading, 3.0,
                "a corner just outside the cone must not be seen"
            );
        }
    }
}

#[test]
fn a_disc_half_outside_the_cone_is_read_at_its_entry_on_the_edge_ray() {
    let sonar = ring();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let cone = sonar.cone(3, pose);
    let (center, radius) = (
        cone.apex_in_world + DVec2::from_angle(20.0 * DEG) * 2.0,
        0.3,
    );
    let reading = sonar
        .read_exact(
            &world_with(vec![ObstacleShape::Circle { center, radius }]),
            pose,
        )
        .ranges[3];
    let brute = brute_force_disc(&cone, center, radius, 200_000);
    assert!(
        (reading - brute).abs() < 1e-5,
        "exact {reading}, sampled {brute}"
    );
    // The centre is outside the cone, so the reading exceeds the unconstrained distance.
    assert!(reading > center.distance(cone.apex_in_world) - radius + 1e-3);
}

#[test]
fn a_sensor_inside_an_obstacle_reads_zero() {
    let sonar = ring();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let apex = sonar.cone(0, pose).apex_in_world;
    let polygon = ObstacleShape::Polygon {
        vertices: vec![
            apex + DVec2::new(-0.1, -0.1),
            apex + DVec2::new(0.1, -0.1),
            apex + DVec2::new(0.0, 0.2),
        ],
    };
    assert_eq!(
        sonar.read_exact(&world_with(vec![polygon]), pose).ranges[0],
        0.0
    );
}

#[test]
fn concave_polygon_pocket_is_read_exactly() {
    // A U opening towards −x; the robot looks into it from outside.
    let u = ObstacleShape::Polygon {
        vertices: vec![
            DVec2::new(2.0, -1.0),
            DVec2::new(4.0, -1.0),
            DVec2::new(4.0, 1.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(2.0, 0.8),
            DVec2::new(3.5, 0.8),
            DVec2::new(3.5, -0.8),
            DVec2::new(2.0, -0.8),
        ],
    };
    let sonar = ring();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    // Sensor 4's apex is at (0.2, 0); the pocket bottom is at x = 3.5, the arm ends at x = 2.
    // Within ±15° the arms (|y| ≥ 0.8 at x ≥ 2) are seen first only if 0.8/1.8 < tan 15°: no,
    // so the reading is the pocket bottom, 3.3 m away — beyond max range, hence 3.0.
    assert_eq!(
        sonar.read_exact(&world_with(vec![u.clone()]), pose).ranges[3],
        3.0
    );
    let closer = Pose::new(DVec2::new(1.0, 0.0), 0.0);
    let reading = sonar.read_exact(&world_with(vec![u]), closer).ranges[3];
    assert!((reading - 2.3).abs() < 1e-9, "{reading}");
}

#[test]
fn virtual_segments_are_read_with_the_same_sector_maths() {
    let sonar = ring();
    let pose = Pose::new(DVec2::new(1.0, 1.0), 0.0);
    let segments = [(DVec2::new(2.5, -2.0), DVec2::new(2.5, 4.0))];
    let ranges = sonar.read_segments(&segments, pose);
    assert!((ranges[3] - 1.3).abs() < 1e-12);
    let wall = ObstacleShape::Wall {
        from: DVec2::new(2.55, -2.0),
        to: DVec2::new(2.55, 4.0),
        thickness: 0.1,
    };
    let real = sonar.read_exact(&world_with(vec![wall]), pose);
    for (i, (virtual_range, real_range)) in ranges.iter().zip(real.ranges).enumerate() {
        assert!(
            (virtual_range - real_range).abs() < 1e-9,
            "sensor {}",
            i + 1
        );
    }
    assert_eq!(
        ranges[0], 3.0,
        "the left sensor looks along the segment's side"
    );
}

#[test]
fn noise_is_seeded_and_clamped() {
    let params = SonarParams {
        noise_std: 0.5,
        ..SonarParams::default()
    };
    let sonar = SonarRing::with_body_radius(params, 0.2);
    let world = world_with(vec![ObstacleShape::Circle {
        center: DVec2::new(1.0, 0.0),
        radius: 0.3,
    }]);
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let read = |seed| {
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        (0..50)
            .map(|_| sonar.read(&world, pose, Some(&mut rng)).ranges)
            .collect::<Vec<_>>()
    };
    let (a, b) = (read(7), read(7));
    assert_eq!(a, b);
    assert_ne!(a, read(8));
    assert!(a.iter().flatten().all(|r| (0.0..=3.0).contains(r)));
    assert!(
        a.iter().any(|r| r[3] != 0.5),
        "noise must change the reading"
    );
}

#[test]
fn the_bvh_finds_what_a_scan_of_single_obstacle_worlds_finds() {
    use rand::Rng;
    let mut rng = Pcg64Mcg::seed_from_u64(3);
    let shapes: Vec<ObstacleShape> = (0..60)
        .map(|k| {
            let center = DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0));
            if k % 2 == 0 {
                ObstacleShape::Circle {
                    center,
                    radius: rng.random_range(0.05..0.5),
                }
            } else {
                ObstacleShape::Rectangle {
                    center,
                    half_extents: DVec2::new(
                        rng.random_range(0.05..0.5),
                        rng.random_range(0.05..0.5),
                    ),
                    angle: rng.random_range(-PI..PI),
                }
            }
        })
        .collect();
    let sonar = ring();
    let world = world_with(shapes.clone());
    let singles: Vec<World> = shapes.iter().map(|s| world_with(vec![s.clone()])).collect();
    for _ in 0..200 {
        let pose = Pose::new(
            DVec2::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0)),
            rng.random_range(-PI..PI),
        );
        let all = sonar.read_exact(&world, pose);
        for i in 0..SONAR_COUNT {
            let expected = singles
                .iter()
                .map(|w| sonar.read_exact(w, pose).ranges[i])
                .fold(3.0, f64::min);
            assert_eq!(all.ranges[i], expected);
        }
    }
}

/// The neighbourhood a run keeps must not change a reading, a swept-body hit or a clearance
/// by a bit: along a wandering path
/// through a sparse field (gathered lists reused for tens of steps), through a clump denser
/// than the cache holds (uncached reads), and after jumps farther than the margin.
#[test]
fn a_runs_neighbourhood_changes_no_reading_hit_or_clearance() {
    let mut rng = Uniform(7);
    let mut shapes = Vec::new();
    for _ in 0..300 {
        let center = DVec2::new(rng.range(-40.0..40.0), rng.range(-40.0..40.0));
        shapes.push(if rng.range(0.0..1.0) < 0.5 {
            ObstacleShape::Circle {
                center,
                radius: rng.range(0.05..0.6),
            }
        } else {
            ObstacleShape::Rectangle {
                center,
                half_extents: DVec2::new(rng.range(0.05..0.8), rng.range(0.05..0.8)),
                angle: rng.range(-PI..PI),
            }
        });
    }
    // A clump of 400 small poles around (30, 30): more colliders than the cache keeps.
    for k in 0..400 {
        let center = DVec2::new(30.0 + (k % 20) as f64 * 0.25, 30.0 + (k / 20) as f64 * 0.25);
        shapes.push(ObstacleShape::Circle {
            center,
            radius: 0.05,
        });
    }
    let world = world_with(shapes);
    let sonar = ring();
    let mut cache = Neighbourhood::default();
    let mut pose = Pose::new(DVec2::new(-35.0, -35.0), 0.3);
    let (mut seen, mut hits) = (0, 0);
    for step in 0..20_000 {
        if step % 2_500 == 0 {
            // A jump (teleport) and sometimes into the clump.
            let clump = step % 5_000 == 0;
            pose.position = if clump {
                DVec2::new(32.0, 32.0)
            } else {
                DVec2::new(rng.range(-40.0..40.0), rng.range(-40.0..40.0))
            };
        }
        pose.heading += rng.range(-0.05..0.05);
        pose.position += DVec2::from_angle(pose.heading) * 0.008;
        pose.position = pose.position.clamp(DVec2::splat(-45.0), DVec2::splat(45.0));
        let (cached, cached_hits) =
            sonar.read_near(&world, pose, &mut cache, None::<&mut Pcg64Mcg>);
        let (plain, plain_hits) = sonar.read_with_hits(&world, pose, None::<&mut Pcg64Mcg>);
        for i in 0..SONAR_COUNT {
            assert_eq!(
                cached.ranges[i].to_bits(),
                plain.ranges[i].to_bits(),
                "step {step}, sensor {i}"
            );
            assert_eq!(cached_hits[i], plain_hits[i], "step {step}, sensor {i}");
        }
        seen += cached.ranges.iter().filter(|r| **r < 3.0).count();
        // The step's other two queries, as a run asks them after the read.
        let next = pose.position + DVec2::from_angle(pose.heading) * 0.03;
        let swept = world.cast_body_near(pose.position, next, 0.2, Some(&cache));
        let plain_swept = world.cast_body(pose.position, next, 0.2);
        assert_eq!(
            swept.map(|h| (h.fraction.to_bits(), h.obstacle)),
            plain_swept.map(|h| (h.fraction.to_bits(), h.obstacle)),
            "step {step}: swept body"
        );
        hits += usize::from(swept.is_some());
        let (clearance, nearest) = world.distance_to_obstacles_near(next, Some(&cache));
        let (plain_clearance, plain_nearest) = world.distance_to_obstacles(next);
        assert_eq!(
            (clearance.to_bits(), nearest),
            (plain_clearance.to_bits(), plain_nearest),
            "step {step}: clearance"
        );
    }
    assert!(hits > 100, "the path ran into too few obstacles ({hits})");
    assert!(
        seen > 10_000,
        "the path saw too few echoes ({seen}) to test anything"
    );
}

/// A small deterministic source of uniform numbers (SplitMix64) for the path test.
struct Uniform(u64);

impl Uniform {
    fn range(&mut self, range: std::ops::Range<f64>) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        let unit = (z >> 11) as f64 / (1_u64 << 53) as f64;
        range.start + unit * (range.end - range.start)
    }
}

#[test]
fn shape_validation_rejects_bad_shapes() {
    let ok = ObstacleShape::Polygon {
        vertices: vec![DVec2::ZERO, DVec2::X, DVec2::Y],
    };
    assert_eq!(ok.validate(), Ok(()));
    let bow_tie = ObstacleShape::Polygon {
        vertices: vec![
            DVec2::ZERO,
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ],
    };
    assert!(matches!(
        bow_tie.validate(),
        Err(ShapeError::SelfIntersecting { .. })
    ));
    let line = ObstacleShape::Polygon {
        vertices: vec![DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)],
    };
    assert!(line.validate().is_err());
    assert_eq!(
        ObstacleShape::Polygon {
            vertices: vec![DVec2::ZERO, DVec2::X]
        }
        .validate(),
        Err(ShapeError::TooFewVertices(2))
    );
    assert!(
        ObstacleShape::Circle {
            center: DVec2::ZERO,
            radius: 0.0
        }
        .validate()
        .is_err()
    );
    assert_eq!(
        ObstacleShape::Circle {
            center: DVec2::new(f64::NAN, 0.0),
            radius: 1.0
        }
        .validate(),
        Err(ShapeError::NonFinite)
    );
    assert_eq!(
        ObstacleShape::Wall {
            from: DVec2::X,
            to: DVec2::X,
            thickness: 0.1
        }
        .validate(),
        Err(ShapeError::ZeroLengthWall)
    );
    assert!(
        ObstacleShape::Rectangle {
            center: DVec2::ZERO,
            half_extents: DVec2::new(1.0, -1.0),
            angle: 0.0
        }
        .validate()
        .is_err()
    );
}

#[test]
fn distance_to_obstacles_is_zero_inside_and_exact_outside() {
    let world = world_with(vec![
        ObstacleShape::Circle {
            center: DVec2::new(5.0, 0.0),
            radius: 1.0,
        },
        ObstacleShape::Rectangle {
            center: DVec2::new(-5.0, 0.0),
            half_extents: DVec2::splat(1.0),
            angle: 0.0,
        },
    ]);
    assert_eq!(
        world.distance_to_obstacles(DVec2::new(5.2, 0.1)),
        (0.0, Some(0))
    );
    let (d, which) = world.distance_to_obstacles(DVec2::new(2.0, 0.0));
    assert!((d - 2.0).abs() < 1e-12 && which == Some(0));
    let (d, which) = world.distance_to_obstacles(DVec2::new(-2.0, 0.0));
    assert!((d - 2.0).abs() < 1e-12 && which == Some(1));
    let (d, which) = world.distance_to_obstacles(DVec2::new(0.0, 49.0));
    assert!(
        (d - 0.9).abs() < 1e-12 && which.is_none(),
        "arena wall: {d}"
    );
    assert_eq!(world.shape_count(), 6);
}

/// Whether a point is in a cone's sector, by angles: independent of the wedge maths under test.
fn in_sector(cone: &Cone, p: DVec2) -> bool {
    let q = p - cone.apex_in_world;
    let off_axis = fuzzynav_sim::wrap_angle(q.y.atan2(q.x) - cone.direction).abs();
    q.length() <= cone.max_range && off_axis <= cone.half_angle
}

/// Minimum distance over `samples` points of the circle boundary that lie inside the cone.
fn brute_force_disc(cone: &Cone, center: DVec2, radius: f64, samples: usize) -> f64 {
    (0..samples)
        .map(|k| center + DVec2::from_angle(2.0 * PI * k as f64 / samples as f64) * radius)
        .filter(|p| in_sector(cone, *p))
        .map(|p| p.distance(cone.apex_in_world))
        .fold(f64::INFINITY, f64::min)
}

/// Minimum distance over points of a closed outline (with `per_edge` samples per edge and the
/// corners) that lie inside the cone.
fn brute_force_outline(cone: &Cone, outline: &[DVec2], per_edge: usize) -> f64 {
    let n = outline.len();
    (0..n)
        .flat_map(|i| {
            let (a, b) = (outline[i], outline[(i + 1) % n]);
            (0..=per_edge).map(move |k| a.lerp(b, k as f64 / per_edge as f64))
        })
        .filter(|p| in_sector(cone, *p))
        .map(|p| p.distance(cone.apex_in_world))
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A pole of 2 cm (circle of radius 1 cm) anywhere in a cone, at any range up to max range,
    /// is detected at exactly its distance.
    #[test]
    fn a_thin_round_pole_anywhere_in_a_cone_is_detected_exactly(
        sensor in 0..SONAR_COUNT,
        heading in -PI..PI,
        position in (-2.0..2.0f64, -2.0..2.0f64),
        offset in -1.0..1.0f64,
        range in 0.0..3.0f64,
    ) {
        let sonar = ring();
        let pose = Pose::new(DVec2::new(position.0, position.1), heading);
        let cone = sonar.cone(sensor, pose);
        let radius = 0.01;
        let bearing = cone.direction + offset * cone.half_angle;
        let center = cone.apex_in_world + DVec2::from_angle(bearing) * (range + radius);
        let world = world_with(vec![ObstacleShape::Circle { center, radius }]);
        let reading = sonar.read_exact(&world, pose).ranges[sensor];
        prop_assert!((reading - range).abs() < 1e-9, "read {} for a pole at {}", reading, range);
    }

    /// A 2 cm square pole, at any angle, centred anywhere in a cone up to max range, is detected,
    /// and its reading is the nearest of its points inside the cone (checked by dense sampling).
    #[test]
    fn a_thin_square_pole_anywhere_in_a_cone_is_detected_exactly(
        sensor in 0..SONAR_COUNT,
        heading in -PI..PI,
        offset in -1.0..1.0f64,
        range in 0.02..3.0f64,
        angle in -PI..PI,
    ) {
        let sonar = ring();
        let pose = Pose::new(DVec2::new(0.3, -0.2), heading);
        let cone = sonar.cone(sensor, pose);
        let bearing = cone.direction + offset * cone.half_angle;
        let center = cone.apex_in_world + DVec2::from_angle(bearing) * range;
        let square = ObstacleShape::Rectangle { center, half_extents: DVec2::splat(0.01), angle };
        let outline = square.outline(0);
        let world = world_with(vec![square]);
        let reading = sonar.read_exact(&world, pose).ranges[sensor];
        prop_assert!(reading <= range + 1e-12, "a pole centred at {} read {}", range, reading);
        let sampled = brute_force_outline(&cone, &outline, 4000);
        prop_assert!(reading <= sampled + 1e-12, "exact {} above sampled {}", reading, sampled);
        prop_assert!(reading >= sampled - 1e-5, "exact {} far below sampled {}", reading, sampled);
    }

    /// Any segment: the exact reading agrees with dense sampling of the segment in the sector.
    #[test]
    fn segment_readings_agree_with_dense_sampling(
        a in (-3.0..3.0f64, -3.0..3.0f64),
        b in (-3.0..3.0f64, -3.0..3.0f64),
        heading in -PI..PI,
        half_aperture in 0.02..3.0f64,
    ) {
        // Narrow and wide cones alike (above π/2 the cone is split into two convex halves).
        let sonar = SonarRing::with_body_radius(SonarParams { half_aperture, ..SonarParams::default() }, 0.2);
        let pose = Pose::new(DVec2::ZERO, heading);
        let (a, b) = (DVec2::new(a.0, a.1), DVec2::new(b.0, b.1));
        let ranges = sonar.read_segments(&[(a, b)], pose);
        for (i, reading) in ranges.iter().enumerate() {
            let cone = sonar.cone(i, pose);
            let samples = 20_000;
            let sampled = (0..=samples)
                .map(|k| a.lerp(b, k as f64 / samples as f64))
                .filter(|p| in_sector(&cone, *p))
                .map(|p| p.distance(cone.apex_in_world))
                .fold(3.0, f64::min);
            let step = a.distance(b) / samples as f64;
            prop_assert!(*reading <= sampled + 1e-12);
            // Sampling can only find the nearest point where the sector is several samples
            // wide: a segment that passes micrometres from the apex of a narrow cone crosses
            // it between two samples (the exact reading then sees what the samples miss).
            let width = 2.0 * reading * cone.half_angle.min(FRAC_PI_2).sin();
            if width > 4.0 * step {
                prop_assert!(*reading >= sampled - step - 1e-12, "sensor {}: {} vs {}", i + 1, reading, sampled);
            }
        }
    }

    /// Any disc, any cone width: the exact reading agrees with dense sampling of its boundary.
    #[test]
    fn disc_readings_agree_with_dense_sampling(
        center in (-3.0..3.0f64, -3.0..3.0f64),
        radius in 0.01..1.0f64,
        heading in -PI..PI,
        half_aperture in 0.02..3.0f64,
    ) {
        let sonar = SonarRing::with_body_radius(SonarParams { half_aperture, ..SonarParams::default() }, 0.2);
        let pose = Pose::new(DVec2::ZERO, heading);
        let center = DVec2::new(center.0, center.1);
        let world = world_with(vec![ObstacleShape::Circle { center, radius }]);
        let readings = sonar.read_exact(&world, pose);
        for (i, reading) in readings.ranges.iter().enumerate() {
            let cone = sonar.cone(i, pose);
            if cone.apex_in_world.distance(center) <= radius {
                prop_assert_eq!(*reading, 0.0);
                continue;
            }
            let samples = 50_000;
            let sampled = brute_force_disc(&cone, center, radius, samples).min(3.0);
            let step = 2.0 * PI * radius / samples as f64;
            prop_assert!(*reading <= sampled + 1e-12, "sensor {}: {} vs {}", i + 1, reading, sampled);
            prop_assert!(*reading >= sampled - step - 1e-12, "sensor {}: {} vs {}", i + 1, reading, sampled);
        }
    }
}
