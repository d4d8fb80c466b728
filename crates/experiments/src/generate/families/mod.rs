//! Navigation families: seeded layouts built around one kind of difficulty (a U trap, nested
//! traps, spirals, combs, dead-end corridors, doorways, corners, pole fields, a mix) or like
//! the places robots are tested in (a floor plan as a scan maps it, a warehouse, ground strewn
//! with specks), so a suite can tell *which* situations a method fails in rather than one
//! success rate over random clutter. `clutter` is today's random generator
//! ([`super::generate`]) unchanged.
//!
//! Every layout is a pure function of the family, the parameters and the seed (PCG64 seeded
//! from both), rounded to the millimetre before it is checked, valid by
//! [`Scenario::validate`], and reachable for the body disc plus the reachability margin by the
//! shortest-path reference; a failed draw is drawn again up to `max_attempts` times. Ranges
//! are in `docs/batch.md`.

mod comb;
mod corner;
mod dead_end;
mod doorway;
mod floorplan;
mod geometry;
mod mixed;
mod nested_u;
mod poles;
mod specks;
mod spiral;
mod u_trap;
mod warehouse;

use glam::DVec2;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use self::geometry::{Piece, mm};
use super::{GenerateError, GeneratorParams, generate, layout_scenario};
use crate::shortest_path::{ReferenceOptions, scenario_shortest_path};
use fuzzynav_scenario::{Scenario, signed_distance};

/// The kinds of layout `fuzzynav generate --family` and `fuzzynav suite` draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Family {
    /// Random convex and concave obstacles (the original generator).
    Clutter,
    /// One U trap between the start and the target.
    UTrap,
    /// A U inside a wider U.
    NestedU,
    /// Spirals and hooked U shapes (J / G).
    Spiral,
    /// A long wall with pockets facing the start.
    Comb,
    /// Closed corridors pointing at the target, possibly branching.
    DeadEnd,
    /// A wall across the arena with doorways.
    Doorway,
    /// L and V corners with the apex towards the target.
    Corner,
    /// A corridor filled with a dense field of small round poles, at six levels.
    Poles,
    /// Two or three of the above in one larger arena.
    Mixed,
    /// Rooms, corridors and doors of a building, drawn as an occupancy map.
    Floorplan,
    /// Aisles of shelving with cross aisles, pillars and pallets.
    Warehouse,
    /// Open ground strewn with obstacles of 2–6 cm.
    Specks,
}

impl Family {
    /// Every family, in the order tables and charts list them.
    /// New families are appended: a family's random stream is salted with its index here, so
    /// the others keep their layouts.
    pub const ALL: [Family; 13] = [
        Family::Clutter,
        Family::UTrap,
        Family::NestedU,
        Family::Spiral,
        Family::Comb,
        Family::DeadEnd,
        Family::Doorway,
        Family::Corner,
        Family::Poles,
        Family::Mixed,
        Family::Floorplan,
        Family::Warehouse,
        Family::Specks,
    ];

    /// One line on what the family draws, for help texts and tables.
    pub fn description(self) -> &'static str {
        match self {
            Family::Clutter => "random convex and concave obstacles",
            Family::UTrap => "one U trap between the start and the target",
            Family::NestedU => "a U inside a wider U",
            Family::Spiral => "spirals and hooked U shapes (J / G)",
            Family::Comb => "a long wall with pockets facing the start",
            Family::DeadEnd => "closed corridors pointing at the target, possibly branching",
            Family::Doorway => "a wall across the arena with doorways",
            Family::Corner => "L and V corners with the apex towards the target",
            Family::Poles => "a corridor filled with a dense field of small poles (levels 1-6)",
            Family::Mixed => "two or three of the above in one larger arena",
            Family::Floorplan => {
                "rooms, corridors and doors of a scanned building (an occupancy map)"
            }
            Family::Warehouse => "aisles of shelving with cross aisles, pillars and pallets",
            Family::Specks => "open ground strewn with obstacles of 2-6 cm",
        }
    }

    /// The kebab-case name used on the command line, in file names and in tables.
    pub fn name(self) -> &'static str {
        match self {
            Family::Clutter => "clutter",
            Family::UTrap => "u-trap",
            Family::NestedU => "nested-u",
            Family::Spiral => "spiral",
            Family::Comb => "comb",
            Family::DeadEnd => "dead-end",
            Family::Doorway => "doorway",
            Family::Corner => "corner",
            Family::Poles => "poles",
            Family::Mixed => "mixed",
            Family::Floorplan => "floorplan",
            Family::Warehouse => "warehouse",
            Family::Specks => "specks",
        }
    }

    /// The file-name prefix of `generate`: `clutter` keeps the original `generated`.
    pub fn file_prefix(self) -> &'static str {
        match self {
            Family::Clutter => "generated",
            other => other.name(),
        }
    }

    /// The scenario name of the layout drawn for `seed`; unique per family and seed, so batch
    /// labels (and the jitter seeded from them) tell layouts apart.
    pub(crate) fn scenario_name(self, seed: u64) -> String {
        format!("{} {seed}", self.file_prefix())
    }

    /// Mixed into the seed so that two families never share a random stream.
    fn salt(self) -> u64 {
        let index = Family::ALL.iter().position(|f| *f == self).unwrap_or(0) as u64;
        0x6661_6d69_6c79_0000 ^ (index.wrapping_mul(0x9e37_79b9_7f4a_7c15))
    }

    /// How many difficulty levels the family has: 6 for `poles`, 1 for the others.
    pub fn levels(self) -> u8 {
        match self {
            Family::Poles => poles::LEVEL_COUNT,
            _ => 1,
        }
    }

    /// The difficulty level of the layout drawn for `seed` (1 ..= [`Family::levels`]), `None`
    /// for a family without levels. A function of the seed, so any `levels()` consecutive
    /// seeds hold every level once and a suite can report success per level.
    pub fn level_of(self, seed: u64) -> Option<u8> {
        match self {
            Family::Poles => Some(poles::level_of_seed(seed)),
            _ => None,
        }
    }

    /// The extra clearance (m, beyond the body radius) with which the generator checks that a
    /// layout of this family at `level` is reachable: the parameters' margin, except for the
    /// densest pole fields, whose way may be only [`DENSE_POLES_MARGIN`] wider than the disc.
    pub fn reachability_margin(self, params: &GeneratorParams, level: Option<u8>) -> f64 {
        match (self, level) {
            (Family::Poles, Some(level)) if level >= poles::LEVEL_COUNT => {
                params.reachability_margin.min(DENSE_POLES_MARGIN)
            }
            _ => params.reachability_margin,
        }
    }

    /// One attempt of this family (not clutter), in arena coordinates.
    fn draw(self, rng: &mut Pcg64Mcg, body_radius: f64, level: u8) -> Option<Layout> {
        match self {
            Family::Clutter | Family::Floorplan => None,
            Family::UTrap => u_trap::draw(rng, body_radius),
            Family::NestedU => nested_u::draw(rng, body_radius),
            Family::Spiral => spiral::draw(rng, body_radius),
            Family::Comb => comb::draw(rng, body_radius),
            Family::DeadEnd => dead_end::draw(rng, body_radius),
            Family::Doorway => doorway::draw(rng, body_radius),
            Family::Corner => corner::draw(rng, body_radius),
            Family::Poles => poles::draw(rng, body_radius, level),
            Family::Mixed => mixed::draw(rng, body_radius),
            Family::Warehouse => warehouse::draw(rng, body_radius),
            Family::Specks => specks::draw(rng, body_radius),
        }
    }
}

/// Reachability margin (m) of the densest pole level: the way through may be just the body
/// disc plus 3 cm wide on each side.
pub(crate) const DENSE_POLES_MARGIN: f64 = 0.03;

impl std::fmt::Display for Family {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A drawn layout before it becomes a scenario: the arena's size (its lower-left corner is the
/// origin) and everything in it.
#[derive(Debug, Clone, PartialEq)]
struct Layout {
    arena: DVec2,
    piece: Piece,
    /// Obstacles already in file form (the clutter of `mixed`).
    extra: Vec<fuzzynav_scenario::ObstacleSpec>,
}

/// Arena walls of every family (m).
const WALL_THICKNESS: f64 = 0.1;

/// No obstacle starts closer than this to the start beyond the body radius (m), so the robot
/// is never born touching a wall.
const START_CLEARANCE: f64 = 0.2;

/// The free interior of an arena of `size`.
fn interior(size: DVec2) -> (DVec2, DVec2) {
    (
        DVec2::splat(WALL_THICKNESS),
        size - DVec2::splat(WALL_THICKNESS),
    )
}

/// Rotates a piece by a random angle and moves it to a random place in an arena of `size`
/// with `margin` (m) between its obstacles and the arena walls, so there is always a way
/// around it; `None` when it does not fit.
fn place_in_arena(
    mut piece: Piece,
    size: DVec2,
    margin: f64,
    body_radius: f64,
    rng: &mut Pcg64Mcg,
) -> Option<Layout> {
    piece.rotate(geometry::uniform(rng, 0.0, std::f64::consts::TAU));
    let (lo, hi) = interior(size);
    piece
        .fit_into(lo, hi, margin, body_radius + 0.4, rng)
        .then_some(Layout {
            arena: size,
            piece,
            extra: Vec::new(),
        })
}

/// Draws the layout of `family` for `seed`; deterministic. `params` supplies the robot, the
/// sonar, the reachability margin, the attempts and the timing; its arena size and obstacle
/// counts are used by `clutter` only (each other family has its own arena).
pub fn generate_family(
    family: Family,
    params: &GeneratorParams,
    seed: u64,
) -> Result<Scenario, GenerateError> {
    generate_family_level(family, params, seed, None)
}

/// [`generate_family`] at a chosen difficulty level instead of the seed's own
/// ([`Family::level_of`]); the same random stream, so `Some(family.level_of(seed))` draws the
/// very layout `generate_family` does. A level outside `1..=family.levels()` is refused.
pub fn generate_family_level(
    family: Family,
    params: &GeneratorParams,
    seed: u64,
    level: Option<u8>,
) -> Result<Scenario, GenerateError> {
    if let Some(level) = level
        && !(1..=family.levels()).contains(&level)
    {
        return Err(GenerateError::InvalidParams(format!(
            "{family} has levels 1..={}, not {level}",
            family.levels()
        )));
    }
    if family == Family::Clutter {
        return generate(params, seed);
    }
    params.validate()?;
    let level = level.or(family.level_of(seed));
    let mut rng = Pcg64Mcg::seed_from_u64(seed ^ family.salt());
    let r = params.robot.body_radius;
    let reference = ReferenceOptions {
        margin: family.reachability_margin(params, level),
        ..ReferenceOptions::default()
    };
    for _ in 0..params.max_attempts {
        let drawn = if family == Family::Floorplan {
            floorplan::draw(&mut rng, r).map(|plan| map_scenario(family, params, seed, plan))
        } else {
            family
                .draw(&mut rng, r, level.unwrap_or(1))
                .map(|layout| to_scenario(family, params, seed, level, layout))
        };
        let Some(mut scenario) = drawn else {
            continue;
        };
        let start = scenario.start.position();
        let start_clear = scenario
            .obstacles
            .iter()
            .all(|o| signed_distance(o, start) >= r + START_CLEARANCE);
        if !(start_clear && scenario.validate().is_ok()) {
            continue;
        }
        if let Some(path) = scenario_shortest_path(&scenario, &reference) {
            fit_time_limits(&mut scenario, path.length);
            return Ok(scenario);
        }
    }
    Err(GenerateError::Exhausted {
        seed,
        attempts: params.max_attempts,
    })
}

/// The scenario of a layout: millimetre-rounded, heading towards the target.
fn to_scenario(
    family: Family,
    params: &GeneratorParams,
    seed: u64,
    level: Option<u8>,
    layout: Layout,
) -> Scenario {
    let Layout {
        arena,
        piece,
        extra,
    } = layout;
    let start = DVec2::new(mm(piece.start.x), mm(piece.start.y));
    let target = DVec2::new(mm(piece.target.x), mm(piece.target.y));
    let obstacles = piece
        .shapes
        .iter()
        .map(geometry::to_spec)
        .chain(extra)
        .collect();
    let scenario = layout_scenario(
        params,
        seed,
        (arena, WALL_THICKNESS),
        start,
        target,
        obstacles,
    );
    Scenario {
        name: family.scenario_name(seed),
        description: match level {
            Some(level) => format!(
                "fuzzynav generate --family {family}: seed {seed}, level {level} of {}",
                family.levels()
            ),
            None => format!("fuzzynav generate --family {family}: seed {seed}"),
        },
        max_time_s: scenario.max_time_s * time_scale(arena),
        loop_timeout_s: scenario.loop_timeout_s.map(|t| t * time_scale(arena)),
        ..scenario
    }
}

/// The scenario of a drawn floor plan, made as `fuzzynav import-map` makes one
/// ([`fuzzynav_scenario::map::OccupancyMap::to_scenario`]: the map's arena and its occupied regions traced into outlines), with
/// the generator's robot, sonar, seed and time limits written in.
fn map_scenario(
    family: Family,
    params: &GeneratorParams,
    seed: u64,
    plan: floorplan::FloorPlan,
) -> Scenario {
    let floorplan::FloorPlan { map, start, target } = plan;
    let (start, target) = (
        DVec2::new(mm(start.x), mm(start.y)),
        DVec2::new(mm(target.x), mm(target.y)),
    );
    let imported = map.to_scenario(
        &family.scenario_name(seed),
        fuzzynav_scenario::StartSpec {
            x: start.x,
            y: start.y,
            heading_deg: mm((target - start).to_angle().to_degrees()),
        },
        fuzzynav_scenario::PointSpec {
            x: target.x,
            y: target.y,
        },
        false,
    );
    let size = map.corner(map.width, map.height) - map.origin;
    Scenario {
        description: format!(
            "fuzzynav generate --family {family}: seed {seed}, an occupancy map of {} x {} cells \
             at {} m",
            map.width, map.height, map.resolution_m
        ),
        robot: params.robot,
        sonar: params.sonar.clone(),
        seed,
        max_time_s: (params.max_time_s * time_scale(size)).min(fuzzynav_scenario::MAX_TIME_S),
        loop_timeout_s: params.loop_timeout_s.map(|t| t * time_scale(size)),
        ..imported
    }
}

/// A robot driving the shortest path at this speed (m/s) is taken as making steady progress;
/// about the fuzzy controllers' wall-following speed.
const NOMINAL_SPEED: f64 = 0.35;

/// Raises the time limits of a layout whose shortest path is long: on a way out of a spiral
/// the robot gets no closer to the target for most of the way, so a loop window shorter than
/// 1.5 × L*/v would call even the shortest course a loop (the time limit gets 4 × L*/v).
fn fit_time_limits(scenario: &mut Scenario, shortest: f64) {
    let course = shortest / NOMINAL_SPEED;
    scenario.loop_timeout_s = scenario.loop_timeout_s.map(|t| mm(t.max(1.5 * course)));
    scenario.max_time_s =
        mm(scenario.max_time_s.max(4.0 * course)).min(fuzzynav_scenario::MAX_TIME_S);
}

/// The generator's time limits are made for the paper's 12 × 8 m arena; a family's larger
/// arena gets them scaled by its diagonal, so that the loop window still catches a robot
/// going round in circles but not one exploring an 8 m dead end and coming back out.
fn time_scale(arena: DVec2) -> f64 {
    let paper = DVec2::new(12.0, 8.0).length();
    (arena.length() / paper).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    use fuzzynav_scenario::ObstacleSpec;

    /// The families added after the first ten, for the checks below.
    const PLACES: [Family; 4] = [
        Family::Poles,
        Family::Floorplan,
        Family::Warehouse,
        Family::Specks,
    ];

    #[test]
    fn new_families_are_deterministic_valid_reachable_and_distinct() {
        let params = GeneratorParams::default();
        for family in PLACES {
            for seed in 1000..1006 {
                let a = generate_family(family, &params, seed).unwrap();
                assert_eq!(a, generate_family(family, &params, seed).unwrap());
                assert!(a.validate().is_ok(), "{family} {seed}: {:?}", a.issues());
                let reference = ReferenceOptions {
                    margin: family.reachability_margin(&params, family.level_of(seed)),
                    ..ReferenceOptions::default()
                };
                let path = scenario_shortest_path(&a, &reference)
                    .unwrap_or_else(|| panic!("{family} {seed} unreachable"));
                let config = a.simulation_config();
                let world = fuzzynav_sim::World::new(config.arena, config.obstacles.clone());
                for pair in path.waypoints.windows(2) {
                    assert!(world.cast_body(pair[0], pair[1], 0.2).is_none());
                }
                let b = generate_family(family, &params, seed + 1).unwrap();
                assert_ne!(a.obstacles, b.obstacles, "{family} {seed}");
            }
        }
    }

    #[test]
    fn poles_get_denser_with_the_level_and_level_six_stays_reachable() {
        let params = GeneratorParams::default();
        let mut densities = Vec::new();
        for level in 1..=Family::Poles.levels() {
            let mut poles = 0;
            for seed in 0..12 {
                let s = generate_family_level(Family::Poles, &params, seed, Some(level)).unwrap();
                assert!(s.description.contains(&format!("level {level} of 6")));
                poles += s
                    .obstacles
                    .iter()
                    .filter(
                        |o| matches!(o, ObstacleSpec::Circle { radius, .. } if *radius == 0.075),
                    )
                    .count();
                if level == 6 {
                    // The body disc itself (no margin) has a way, and so has the disc plus
                    // the level's margin.
                    for margin in [0.0, DENSE_POLES_MARGIN] {
                        let reference = ReferenceOptions {
                            margin,
                            ..ReferenceOptions::default()
                        };
                        assert!(scenario_shortest_path(&s, &reference).is_some());
                    }
                }
            }
            let field = 7.0 * (poles::LEVELS[usize::from(level) - 1].corridor - 0.4);
            densities.push(poles as f64 / 12.0 / field);
        }
        assert!(
            densities.windows(2).all(|w| w[0] < w[1]),
            "poles per m² by level: {densities:?}"
        );
        // The seed's own level is the one drawn without --level.
        let s = generate_family(Family::Poles, &params, 1005).unwrap();
        let level = Family::Poles.level_of(1005);
        assert_eq!(
            s,
            generate_family_level(Family::Poles, &params, 1005, level).unwrap()
        );
        assert!(generate_family_level(Family::Poles, &params, 1, Some(7)).is_err());
        assert!(generate_family_level(Family::Comb, &params, 1, Some(2)).is_err());
        assert_eq!((Family::Comb.levels(), Family::Comb.level_of(3)), (1, None));
    }

    #[test]
    fn floorplan_is_an_occupancy_map_with_specks() {
        let params = GeneratorParams::default();
        let mut rng = Pcg64Mcg::seed_from_u64(3);
        let plan = std::iter::repeat_with(|| floorplan::draw(&mut rng, 0.2))
            .flatten()
            .next()
            .unwrap();
        // Specks: 8-connected groups of one to three occupied cells.
        let map = &plan.map;
        let mut seen = vec![false; map.occupied.len()];
        let mut specks = 0;
        for start in 0..map.occupied.len() {
            if !map.occupied[start] || seen[start] {
                continue;
            }
            seen[start] = true;
            let (mut stack, mut size) = (vec![start], 0);
            while let Some(i) = stack.pop() {
                size += 1;
                let (c, r) = ((i % map.width) as isize, (i / map.width) as isize);
                for (dc, dr) in (-1..=1).flat_map(|a| (-1..=1).map(move |b| (a, b))) {
                    let (nc, nr) = (c + dc, r + dr);
                    if nc >= 0 && nr >= 0 && map.is_occupied(nc as usize, nr as usize) {
                        let n = nr as usize * map.width + nc as usize;
                        if !seen[n] {
                            seen[n] = true;
                            stack.push(n);
                        }
                    }
                }
            }
            specks += usize::from(size <= 3);
        }
        assert!(specks >= 10, "{specks} specks");
        let obstacles = map.obstacles(false);
        let arena = map.arena();
        let s = map_scenario(Family::Floorplan, &params, 3, plan);
        assert_eq!((s.obstacles, s.arena), (obstacles, arena));
        let g = generate_family(Family::Floorplan, &params, 1000).unwrap();
        // The walls traced into a few outlines, each speck a small circle.
        let circles = g
            .obstacles
            .iter()
            .filter(|o| matches!(o, ObstacleSpec::Circle { radius, .. } if *radius < 0.11))
            .count();
        assert!(circles >= 10, "{circles} of {}", g.obstacles.len());
        assert!(g.obstacles.len() - circles < 60, "{}", g.obstacles.len());
    }

    #[test]
    fn specks_are_two_to_six_centimetres() {
        let params = GeneratorParams::default();
        for seed in 1000..1010 {
            let s = generate_family(Family::Specks, &params, seed).unwrap();
            let sizes: Vec<f64> = s
                .obstacles
                .iter()
                .filter_map(|o| match o {
                    ObstacleSpec::Circle { radius, .. } => Some(2.0 * radius),
                    ObstacleSpec::Rectangle { min, max, .. } => Some(max.0 - min.0),
                    _ => None,
                })
                .filter(|size| *size < 0.1)
                .collect();
            assert!((20..=120).contains(&sizes.len()), "{seed}: {}", sizes.len());
            assert!(
                sizes.iter().all(|d| (0.0199..=0.0601).contains(d)),
                "{sizes:?}"
            );
        }
    }

    /// FNV-1a of the RON text of seeds 1000..1005 of each family drawn before the pole
    /// levels and the three appended families, the same as of the files main's
    /// `generate --seed 1000` wrote then (compared file by file for 40 seeds): appending a
    /// family must leave the others' layouts byte for byte.
    const OLD_FAMILY_DIGESTS: [(Family, u64); 9] = [
        (Family::Clutter, 0xeff7_33b8_87e8_9fde),
        (Family::UTrap, 0xe91b_e52b_8a2b_e935),
        (Family::NestedU, 0xc2c4_c8cd_31c3_3ef8),
        (Family::Spiral, 0x948e_12ac_f15a_a6fe),
        (Family::Comb, 0x7442_5ad0_a464_d391),
        (Family::DeadEnd, 0xdc96_a31b_c765_d12b),
        (Family::Doorway, 0xac32_ca90_884c_882a),
        (Family::Corner, 0xd21b_11df_6523_237f),
        (Family::Mixed, 0x6f93_5bd0_e1b5_654c),
    ];

    #[test]
    fn families_drawn_before_stay_byte_identical() {
        let params = GeneratorParams::default();
        let mut actual = Vec::new();
        for (family, _) in OLD_FAMILY_DIGESTS {
            let mut hash = 0xcbf2_9ce4_8422_2325u64;
            for seed in 1000..1005 {
                let text = generate_family(family, &params, seed)
                    .unwrap()
                    .to_ron_string();
                for byte in text.bytes() {
                    hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
                }
            }
            actual.push((family, hash));
        }
        assert_eq!(actual, OLD_FAMILY_DIGESTS.to_vec());
    }

    #[test]
    fn clutter_is_the_original_generator() {
        let params = GeneratorParams::default();
        assert_eq!(
            generate_family(Family::Clutter, &params, 5),
            generate(&params, 5)
        );
    }
}
