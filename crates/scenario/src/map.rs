//! Real maps as scenarios: a ROS `map_server` map (an occupancy image, PGM or PNG, and a YAML
//! file with `image`, `resolution`, `origin`, `occupied_thresh`, `free_thresh`, `negate`) read
//! into an [`OccupancyMap`], whose occupied regions are traced into outlines (polygons,
//! rectangles, circles for specks; [`super::outline`]) so that a wall is one shape an editor
//! can select and the world's BVH holds tens of shapes instead of thousands of cells.
//!
//! Conventions of `map_server`, kept here: the image's top row is the map's highest y; `origin`
//! is the world pose of the lower-left pixel's lower-left corner; a pixel's occupancy is
//! `(255 − value) / 255` (or `value / 255` with `negate: 1`), the channels of a colour image
//! averaged first; a cell is occupied above `occupied_thresh`, free below `free_thresh`, and
//! unknown in between or where the pixel is fully transparent. Unknown cells are free unless
//! asked otherwise ([`MapOptions::unknown_occupied`]).

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use glam::DVec2;
use serde::Deserialize;

use super::error::{Diagnostic, IoFailure};
use super::locate::LineCol;
use super::outline::{Outline, TraceOptions, trace};
use super::spec::{ArenaSpec, Coord, ObstacleSpec, PointSpec, StartSpec};
use super::{RobotSpec, Scenario, ScenarioError};

/// `map_server`'s default `occupied_thresh`, used for a bare image.
pub(crate) const DEFAULT_OCCUPIED_THRESH: f64 = 0.65;
/// `map_server`'s default `free_thresh`, used for a bare image.
pub(crate) const DEFAULT_FREE_THRESH: f64 = 0.196;
/// The largest image imported (cells); a 4000 × 4000 map is a 200 m square at 5 cm.
pub(crate) const MAX_CELLS: usize = 16_000_000;

/// Why a map could not be imported. Each message names the file, and where it can, the line,
/// column and field.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A file could not be read.
    #[error(transparent)]
    Io(IoFailure),
    /// The YAML is malformed, misses a field or has a wrong type.
    #[error("{0}")]
    Yaml(Diagnostic),
    /// A value breaks a rule (zero resolution, thresholds outside [0, 1], …).
    #[error("{0}")]
    Invalid(Diagnostic),
    /// The image could not be decoded.
    #[error("{origin}: cannot decode the image")]
    Image {
        origin: String,
        #[source]
        source: image::ImageError,
    },
    /// The scenario made from the map is not valid (a start inside a wall, …).
    #[error("{0}")]
    Scenario(ScenarioError),
}

fn invalid(origin: &str, field: &str, message: impl Into<String>) -> MapError {
    MapError::Invalid(Diagnostic {
        origin: origin.to_owned(),
        position: None,
        field: field.to_owned(),
        message: message.into(),
    })
}

/// `negate` is 0 or 1 in `map_server`'s files; `true`/`false` are accepted as well.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
enum Flag {
    Number(i64),
    Bool(bool),
}

/// The YAML side of a map, as `map_server` reads it. Unknown keys (`mode`, …) are ignored.
#[derive(Debug, Clone, Deserialize)]
struct MapYaml {
    image: PathBuf,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default = "default_occupied")]
    occupied_thresh: f64,
    #[serde(default = "default_free")]
    free_thresh: f64,
    #[serde(default)]
    negate: Option<Flag>,
}

fn default_occupied() -> f64 {
    DEFAULT_OCCUPIED_THRESH
}
fn default_free() -> f64 {
    DEFAULT_FREE_THRESH
}

/// What the command line or the window may set beyond the map files.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapOptions {
    /// Metres per cell: required for a bare image, overrides the YAML's `resolution`.
    pub resolution_m: Option<f64>,
    /// Count unknown cells as obstacles (by default they are free).
    pub unknown_occupied: bool,
    /// Leave out specks (regions that fit in a [`super::outline::SPECK_M`] square) instead of
    /// keeping them as small circles.
    pub drop_specks: bool,
}

/// An occupancy grid in world units, row 0 at the bottom (lowest y).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyMap {
    /// Cells per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Metres per cell.
    pub resolution_m: f64,
    /// World position of the lower-left corner of cell (0, 0) (m).
    pub origin: DVec2,
    /// `width × height` flags, row-major from the bottom row.
    pub occupied: Vec<bool>,
}

/// Rounds to micrometres, so that `0.05 × 3` is written as `0.15` in the scenario file.
fn micro(value: f64) -> f64 {
    (value * 1e6).round() / 1e6
}

impl OccupancyMap {
    /// Reads a map: a `.yaml`/`.yml` file and the image it names (relative to the YAML's
    /// folder), or a bare PGM/PNG image with `options.resolution_m` and the origin at (0, 0).
    pub fn load(path: &Path, options: MapOptions) -> Result<OccupancyMap, MapError> {
        let origin_name = path.display().to_string();
        let is_yaml = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"));
        if !is_yaml {
            let Some(resolution) = options.resolution_m else {
                return Err(invalid(
                    &origin_name,
                    "--resolution",
                    "a bare image needs --resolution M (metres per pixel), or a map_server \
                     YAML file that names it",
                ));
            };
            check_resolution(&origin_name, "--resolution", resolution)?;
            let image = read_image(path)?;
            return Ok(Self::from_image(
                &image,
                resolution,
                DVec2::ZERO,
                Thresholds::default(),
                options.unknown_occupied,
            ));
        }
        let text = std::fs::read_to_string(path).map_err(|cause| {
            MapError::Io(IoFailure {
                origin: origin_name.clone(),
                action: "cannot read",
                cause,
            })
        })?;
        let yaml: MapYaml = serde_yaml_ng::from_str(&text).map_err(|error| {
            MapError::Yaml(Diagnostic {
                origin: origin_name.clone(),
                position: error.location().map(|l| LineCol {
                    line: l.line(),
                    column: l.column(),
                }),
                field: String::new(),
                message: error.to_string(),
            })
        })?;
        let (resolution, field) = match options.resolution_m {
            Some(r) => (r, "--resolution"),
            None => (yaml.resolution, "resolution"),
        };
        check_resolution(&origin_name, field, resolution)?;
        if yaml.origin.len() != 3 || yaml.origin.iter().any(|v| !v.is_finite()) {
            return Err(invalid(
                &origin_name,
                "origin",
                format!(
                    "must be three finite numbers [x, y, yaw], got {:?}",
                    yaml.origin
                ),
            ));
        }
        if yaml.origin[2].abs() > 1e-9 {
            return Err(invalid(
                &origin_name,
                "origin",
                format!(
                    "a rotated map (yaw {} rad) is not supported; the arena is axis-aligned",
                    yaml.origin[2]
                ),
            ));
        }
        for (field, value) in [
            ("occupied_thresh", yaml.occupied_thresh),
            ("free_thresh", yaml.free_thresh),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(invalid(
                    &origin_name,
                    field,
                    format!("must be within [0, 1], got {value}"),
                ));
            }
        }
        if yaml.free_thresh > yaml.occupied_thresh {
            return Err(invalid(
                &origin_name,
                "free_thresh",
                format!(
                    "must not exceed occupied_thresh ({}), got {}",
                    yaml.occupied_thresh, yaml.free_thresh
                ),
            ));
        }
        let negate = match yaml.negate {
            None | Some(Flag::Number(0)) | Some(Flag::Bool(false)) => false,
            Some(Flag::Number(1)) | Some(Flag::Bool(true)) => true,
            Some(Flag::Number(other)) => {
                return Err(invalid(
                    &origin_name,
                    "negate",
                    format!("must be 0 or 1, got {other}"),
                ));
            }
        };
        let image_path = if yaml.image.is_absolute() {
            yaml.image.clone()
        } else {
            path.parent()
                .unwrap_or_else(|| Path::new(""))
                .join(&yaml.image)
        };
        let image = read_image(&image_path)?;
        Ok(Self::from_image(
            &image,
            resolution,
            DVec2::new(yaml.origin[0], yaml.origin[1]),
            Thresholds {
                occupied: yaml.occupied_thresh,
                free: yaml.free_thresh,
                negate,
            },
            options.unknown_occupied,
        ))
    }

    fn from_image(
        image: &image::RgbaImage,
        resolution_m: f64,
        origin: DVec2,
        thresholds: Thresholds,
        unknown_occupied: bool,
    ) -> OccupancyMap {
        let (width, height) = (image.width() as usize, image.height() as usize);
        let mut occupied = vec![false; width * height];
        for (x, y, pixel) in image.enumerate_pixels() {
            let [r, g, b, a] = pixel.0;
            let row = height - 1 - y as usize;
            let cell = match thresholds.classify([r, g, b], a) {
                Cell::Occupied => true,
                Cell::Free => false,
                Cell::Unknown => unknown_occupied,
            };
            occupied[row * width + x as usize] = cell;
        }
        OccupancyMap {
            width,
            height,
            resolution_m,
            origin,
            occupied,
        }
    }

    /// Whether cell (`column`, `row`) is occupied; cells outside the map are not.
    pub fn is_occupied(&self, column: usize, row: usize) -> bool {
        column < self.width && row < self.height && self.occupied[row * self.width + column]
    }

    /// The world position of the lower-left corner of cell (`column`, `row`).
    pub fn corner(&self, column: usize, row: usize) -> DVec2 {
        self.origin + DVec2::new(column as f64, row as f64) * self.resolution_m
    }

    /// The arena of the map: its bounding rectangle, walls one cell thick.
    pub fn arena(&self) -> ArenaSpec {
        let min = self.origin;
        let max = self.corner(self.width, self.height);
        ArenaSpec {
            min: Coord(micro(min.x), micro(min.y)),
            max: Coord(micro(max.x), micro(max.y)),
            wall_thickness: micro(self.resolution_m),
        }
    }

    /// The occupied cells traced into outlines ([`super::outline`]) as scenario obstacles
    /// (world metres, rounded to micrometres): polygons, rectangles, and circles for specks
    /// unless `drop_specks`.
    pub fn obstacles(&self, drop_specks: bool) -> Vec<ObstacleSpec> {
        let options = TraceOptions {
            resolution_m: self.resolution_m,
            origin: self.origin,
            drop_specks,
        };
        trace(self.width, self.height, &self.occupied, options)
            .into_iter()
            .map(|outline| match outline {
                Outline::Rectangle { min, max } => ObstacleSpec::Rectangle {
                    name: String::new(),
                    min: Coord(min.x, min.y),
                    max: Coord(max.x, max.y),
                    angle_deg: 0.0,
                },
                Outline::Circle { center, radius } => ObstacleSpec::Circle {
                    name: String::new(),
                    center: Coord(center.x, center.y),
                    radius,
                },
                Outline::Polygon { vertices } => ObstacleSpec::Polygon {
                    name: String::new(),
                    vertices: vertices.iter().map(|v| Coord(v.x, v.y)).collect(),
                },
            })
            .collect()
    }

    /// A scenario of this map (not yet validated): the arena, the rectangles, the given start
    /// and target, the default robot and sonar, and a time limit for the map's size.
    pub fn to_scenario(
        &self,
        name: &str,
        start: StartSpec,
        target: PointSpec,
        drop_specks: bool,
    ) -> Scenario {
        let size = self.corner(self.width, self.height) - self.origin;
        // As the generator does for large arenas: the paper's 120 s for its 12 × 8 m arena,
        // scaled by the diagonal, never above the format's bound.
        let max_time_s = (120.0 * (size.length() / DVec2::new(12.0, 8.0).length()).max(1.0))
            .round()
            .min(super::MAX_TIME_S);
        Scenario {
            name: name.to_owned(),
            description: format!(
                "imported from a ROS map ({} x {} cells at {} m)",
                self.width, self.height, self.resolution_m
            ),
            arena: self.arena(),
            start,
            target,
            obstacles: self.obstacles(drop_specks),
            robot: RobotSpec::default(),
            sonar: super::SonarSpec::default(),
            method: fuzzynav_nav::Method::default(),
            controllers: Default::default(),
            seed: 0,
            max_time_s,
            dt_s: super::DEFAULT_DT_S,
            arrival_radius: super::DEFAULT_ARRIVAL_RADIUS,
            loop_timeout_s: None,
        }
    }

    /// A start and a target for a map opened without them (the window's Open): the free cell
    /// nearest the lower-left corner with room for a body of `clearance_m`, heading 0, and the
    /// cell reachable from it through such cells that is farthest away. `None` when no cell
    /// has that much room.
    pub fn suggest_start_target(&self, clearance_m: f64) -> Option<(StartSpec, PointSpec)> {
        let room = self.room_map(clearance_m);
        let index = |c: usize, r: usize| r * self.width + c;
        let start = (0..self.height)
            .flat_map(|r| (0..self.width).map(move |c| (c, r)))
            .filter(|&(c, r)| room[index(c, r)])
            .min_by_key(|&(c, r)| c * c + r * r)?;
        let mut steps = vec![usize::MAX; self.occupied.len()];
        steps[index(start.0, start.1)] = 0;
        let mut queue = VecDeque::from([start]);
        let mut farthest = start;
        while let Some((c, r)) = queue.pop_front() {
            let here = steps[index(c, r)];
            if here > steps[index(farthest.0, farthest.1)] {
                farthest = (c, r);
            }
            let neighbours = [
                (c.wrapping_sub(1), r),
                (c + 1, r),
                (c, r.wrapping_sub(1)),
                (c, r + 1),
            ];
            for (nc, nr) in neighbours {
                if nc < self.width && nr < self.height {
                    let i = index(nc, nr);
                    if room[i] && steps[i] == usize::MAX {
                        steps[i] = here + 1;
                        queue.push_back((nc, nr));
                    }
                }
            }
        }
        let centre =
            |(c, r): (usize, usize)| self.corner(c, r) + DVec2::splat(0.5 * self.resolution_m);
        let (s, t) = (centre(start), centre(farthest));
        Some((
            StartSpec {
                x: micro(s.x),
                y: micro(s.y),
                heading_deg: 0.0,
            },
            PointSpec {
                x: micro(t.x),
                y: micro(t.y),
            },
        ))
    }

    /// Cells whose centre is farther than `clearance_m` from every occupied cell and from the
    /// map's edge (where the arena walls stand). The distance is the 8-neighbour (Chebyshev)
    /// cell distance from a multi-source search out of every occupied cell, which never exceeds
    /// the Euclidean one, so a cell said to have room has it; linear in the cells, as a
    /// 4000 × 4000 map needs.
    fn room_map(&self, clearance_m: f64) -> Vec<bool> {
        let (w, h) = (self.width, self.height);
        let mut distance = vec![usize::MAX; w * h];
        let mut queue = VecDeque::new();
        for (i, &occupied) in self.occupied.iter().enumerate() {
            if occupied {
                distance[i] = 0;
                queue.push_back(i);
            }
        }
        while let Some(i) = queue.pop_front() {
            let (c, r) = (i % w, i / w);
            for dr in [-1isize, 0, 1] {
                for dc in [-1isize, 0, 1] {
                    let (nc, nr) = (c as isize + dc, r as isize + dr);
                    if nc < 0 || nr < 0 || nc >= w as isize || nr >= h as isize {
                        continue;
                    }
                    let n = nr as usize * w + nc as usize;
                    if distance[n] == usize::MAX {
                        distance[n] = distance[i] + 1;
                        queue.push_back(n);
                    }
                }
            }
        }
        (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                // Beyond the map's edge counts as occupied (the arena wall is there).
                let edge = (c + 1).min(r + 1).min(w - c).min(h - r);
                let cells = distance[i].min(edge);
                // From the centre to the nearest occupied cell's near side.
                (cells as f64 - 0.5) * self.resolution_m > clearance_m
            })
            .collect()
    }
}

fn check_resolution(origin: &str, field: &str, resolution: f64) -> Result<(), MapError> {
    if resolution.is_finite() && resolution > 0.0 && resolution <= 10.0 {
        Ok(())
    } else {
        Err(invalid(
            origin,
            field,
            format!("must be a positive number of metres per cell, at most 10, got {resolution}"),
        ))
    }
}

/// The failure to open `origin` for reading, as both opens of an image word it.
fn cannot_read(origin: &str, cause: std::io::Error) -> MapError {
    MapError::Io(IoFailure {
        origin: origin.to_owned(),
        action: "cannot read",
        cause,
    })
}

fn read_image(path: &Path) -> Result<image::RgbaImage, MapError> {
    let origin = path.display().to_string();
    let reader = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|cause| cannot_read(&origin, cause))?;
    let (width, height) = reader.into_dimensions().map_err(|source| MapError::Image {
        origin: origin.clone(),
        source,
    })?;
    if width as usize * height as usize > MAX_CELLS {
        return Err(invalid(
            &origin,
            "",
            format!("{width} x {height} pixels is more than the {MAX_CELLS} cells imported"),
        ));
    }
    let image = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|cause| cannot_read(&origin, cause))?
        .decode()
        .map_err(|source| MapError::Image { origin, source })?;
    Ok(image.to_rgba8())
}

/// `map_server`'s reading of one pixel.
#[derive(Debug, Clone, Copy)]
struct Thresholds {
    occupied: f64,
    free: f64,
    negate: bool,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            occupied: DEFAULT_OCCUPIED_THRESH,
            free: DEFAULT_FREE_THRESH,
            negate: false,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cell {
    Occupied,
    Free,
    Unknown,
}

impl Thresholds {
    fn classify(self, rgb: [u8; 3], alpha: u8) -> Cell {
        if alpha == 0 {
            return Cell::Unknown;
        }
        let mean = rgb.iter().map(|&v| f64::from(v)).sum::<f64>() / 3.0;
        let occupancy = if self.negate {
            mean / 255.0
        } else {
            (255.0 - mean) / 255.0
        };
        if occupancy > self.occupied {
            Cell::Occupied
        } else if occupancy < self.free {
            Cell::Free
        } else {
            Cell::Unknown
        }
    }
}

/// Reads a map and builds its scenario with the given start and target, validated: a start
/// inside a wall is an error naming the map file and the field.
pub fn import_map(
    path: &Path,
    options: MapOptions,
    start: StartSpec,
    target: PointSpec,
) -> Result<Scenario, MapError> {
    let map = OccupancyMap::load(path, options)?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "imported map".to_owned());
    let scenario = map.to_scenario(&name, start, target, options.drop_specks);
    scenario.validate().map_err(|error| match error {
        ScenarioError::Invalid(mut diagnostic) => {
            diagnostic.origin = format!("{} (imported)", path.display());
            MapError::Scenario(ScenarioError::Invalid(diagnostic))
        }
        other => MapError::Scenario(other),
    })?;
    Ok(scenario)
}

/// Whether `path` names something [`OccupancyMap::load`] reads (by extension): the window's
/// Open imports these instead of parsing them as RON.
pub fn is_map_file(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| {
        ["yaml", "yml", "pgm", "png"]
            .iter()
            .any(|m| e.eq_ignore_ascii_case(m))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outline::test_grid::{cells, walled_room};

    fn map(rows_top_first: &[&str]) -> OccupancyMap {
        let (width, height, occupied) = cells(rows_top_first);
        OccupancyMap {
            width,
            height,
            resolution_m: 0.5,
            origin: DVec2::new(-1.0, 2.0),
            occupied,
        }
    }

    #[test]
    fn a_filled_block_is_one_rectangle_in_world_units() {
        let m = map(&["....", ".##.", ".##.", "...."]);
        let obstacles = m.obstacles(false);
        assert_eq!(
            obstacles,
            vec![ObstacleSpec::Rectangle {
                name: String::new(),
                min: Coord(-0.5, 2.5),
                max: Coord(0.5, 3.5),
                angle_deg: 0.0,
            }]
        );
    }

    #[test]
    fn pixels_follow_map_server() {
        let t = Thresholds::default();
        assert_eq!(t.classify([0, 0, 0], 255), Cell::Occupied);
        assert_eq!(t.classify([254, 254, 254], 255), Cell::Free);
        assert_eq!(t.classify([205, 205, 205], 255), Cell::Unknown);
        assert_eq!(t.classify([0, 0, 0], 0), Cell::Unknown);
        let negated = Thresholds { negate: true, ..t };
        assert_eq!(negated.classify([255, 255, 255], 255), Cell::Occupied);
        assert_eq!(negated.classify([0, 0, 0], 255), Cell::Free);
    }

    #[test]
    fn suggested_start_and_target_have_room_and_are_far_apart() {
        let rows = walled_room(20, 8, 1);
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let m = map(&rows);
        let (start, target) = m
            .suggest_start_target(0.6)
            .expect("the room is large enough");
        assert!(start.x < target.x, "{start:?} {target:?}");
        assert!(DVec2::new(target.x - start.x, target.y - start.y).length() > 4.0);
        assert!(m.suggest_start_target(3.0).is_none());
    }
}
