//! `fuzzynav import-map MAP --start x,y,θ --target x,y -o scenario.ron`: a ROS `map_server`
//! map (YAML + PGM/PNG, or a bare image with `--resolution`) as a scenario file.

use std::path::PathBuf;

use anyhow::Context;

use super::arg_kinds::ArgKinds;
use crate::scenario::map::{MapOptions, OccupancyMap, import_map};
use crate::scenario::{PointSpec, StartSpec};

/// Arguments of `fuzzynav import-map`.
#[derive(Debug, Clone, clap::Args)]
pub struct ImportMapArgs {
    /// The map: a map_server YAML file (naming its image), or a PGM/PNG image.
    pub map: PathBuf,
    /// Metres per pixel: required for a bare image, overrides the YAML's `resolution`.
    #[arg(long, metres())]
    pub resolution: Option<f64>,
    /// The start pose as X,Y,HEADING_DEG (m, m, degrees counter-clockwise from +x). A value
    /// may start with a minus (`--start -12,-20,90`): real maps usually have a negative origin.
    #[arg(long, value_parser = parse_start, coordinates("X,Y,HEADING_DEG"))]
    pub start: Option<StartSpec>,
    /// The target as X,Y (m); may start with a minus (`--target -3,4`).
    #[arg(long, value_parser = parse_target, coordinates("X,Y"))]
    pub target: Option<PointSpec>,
    /// Count unknown cells (between free_thresh and occupied_thresh, or transparent) as
    /// obstacles; by default they are free.
    #[arg(long)]
    pub unknown_occupied: bool,
    /// Leave out specks (occupied regions that fit in a 0.15 m square) instead of keeping
    /// them as small circles: only for maps whose specks are known to be scan noise.
    #[arg(long)]
    pub drop_specks: bool,
    /// Where to write the scenario (RON).
    #[arg(short = 'o', long = "output", value_name = "FILE.ron")]
    pub output: PathBuf,
}

fn numbers(text: &str, count: usize, what: &str) -> Result<Vec<f64>, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("{what}: {e} in {text:?}"))?;
    if values.len() != count || values.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "{what}: expected {count} finite comma-separated numbers, got {text:?}"
        ));
    }
    Ok(values)
}

/// Parses `X,Y,HEADING_DEG`.
pub(crate) fn parse_start(text: &str) -> Result<StartSpec, String> {
    let v = numbers(text, 3, "X,Y,HEADING_DEG")?;
    Ok(StartSpec {
        x: v[0],
        y: v[1],
        heading_deg: v[2],
    })
}

/// Parses `X,Y`.
pub(crate) fn parse_target(text: &str) -> Result<PointSpec, String> {
    let v = numbers(text, 2, "X,Y")?;
    Ok(PointSpec { x: v[0], y: v[1] })
}

/// Runs the subcommand: without --start or --target, suggests both (as the window does).
pub fn run(args: &ImportMapArgs) -> anyhow::Result<()> {
    let options = MapOptions {
        resolution_m: args.resolution,
        unknown_occupied: args.unknown_occupied,
        drop_specks: args.drop_specks,
    };
    let (start, target) = match (args.start, args.target) {
        (Some(start), Some(target)) => (start, target),
        (start, target) => {
            let map = OccupancyMap::load(&args.map, options)?;
            let clearance = crate::scenario::RobotSpec::default().body_radius * 2.0;
            let (suggested_start, suggested_target) =
                map.suggest_start_target(clearance).with_context(|| {
                    format!(
                        "{}: no free cell with room for the robot; give --start and --target",
                        args.map.display()
                    )
                })?;
            (
                start.unwrap_or(suggested_start),
                target.unwrap_or(suggested_target),
            )
        }
    };
    let scenario = import_map(&args.map, options, start, target)?;
    scenario.save(&args.output)?;
    super::print_out(&format!(
        "{}: {} obstacles in a {} x {} m arena, start ({}, {}, {} deg), target ({}, {}); \
         wrote {}\n",
        args.map.display(),
        scenario.obstacles.len(),
        scenario.arena.max.0 - scenario.arena.min.0,
        scenario.arena.max.1 - scenario.arena.min.1,
        start.x,
        start.y,
        start.heading_deg,
        target.x,
        target.y,
        args.output.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_parse() {
        let s = parse_start("1.5, 2,90").unwrap();
        assert_eq!((s.x, s.y, s.heading_deg), (1.5, 2.0, 90.0));
        assert!(parse_start("1,2").is_err());
        assert!(parse_start("1,2,nan").is_err());
        let t = parse_target("3,-4").unwrap();
        assert_eq!((t.x, t.y), (3.0, -4.0));
        assert!(parse_target("3").is_err());
    }

    #[test]
    fn coordinates_may_start_with_a_minus() {
        use clap::Parser;
        let cli = crate::cli::Cli::try_parse_from([
            "fuzzynav",
            "import-map",
            "warehouse.yaml",
            "--start",
            "-12,-20,90",
            "--target",
            "-3,4",
            "-o",
            "w.ron",
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        let Some(crate::cli::Command::ImportMap(args)) = cli.command else {
            panic!("not import-map");
        };
        let (start, target) = (args.start.unwrap(), args.target.unwrap());
        assert_eq!((start.x, start.y, start.heading_deg), (-12.0, -20.0, 90.0));
        assert_eq!((target.x, target.y), (-3.0, 4.0));
        // A flag after it is still a flag.
        let cli = crate::cli::Cli::try_parse_from([
            "fuzzynav",
            "import-map",
            "m.png",
            "--target",
            "1,2",
            "--unknown-occupied",
            "-o",
            "m.ron",
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        let Some(crate::cli::Command::ImportMap(args)) = cli.command else {
            panic!("not import-map");
        };
        assert!(args.unknown_occupied);
    }

    #[test]
    fn every_number_flag_takes_a_leading_minus_for_its_own_check_to_refuse() {
        use clap::Parser;
        let parse = |args: &[&str]| {
            let mut all = vec!["fuzzynav"];
            all.extend_from_slice(args);
            crate::cli::Cli::try_parse_from(all).unwrap_or_else(|e| panic!("{args:?}: {e}"))
        };
        let Some(crate::cli::Command::Batch(batch)) = parse(&[
            "batch",
            "s.ron",
            "--start-jitter",
            "-0.1",
            "--seeds",
            "0..1",
        ])
        .command
        else {
            panic!("not batch");
        };
        assert_eq!(batch.placement.start_jitter, -0.1);
        let Some(crate::cli::Command::Generate(generate)) =
            parse(&["generate", "--width", "-3", "--margin", "-0.5"]).command
        else {
            panic!("not generate");
        };
        assert_eq!((generate.width, generate.margin), (-3.0, -0.5));
        let Some(crate::cli::Command::Render(render)) =
            parse(&["render", "s.ron", "--time-s", "-1"]).command
        else {
            panic!("not render");
        };
        assert_eq!(render.time_s, Some(-1.0));
        let Some(crate::cli::Command::ImportMap(import)) = parse(&[
            "import-map",
            "m.png",
            "--resolution",
            "-0.05",
            "--drop-specks",
            "-o",
            "m.ron",
        ])
        .command
        else {
            panic!("not import-map");
        };
        assert_eq!(import.resolution, Some(-0.05));
        assert!(import.drop_specks);
        // A flag name is still not a value.
        assert!(
            crate::cli::Cli::try_parse_from([
                "fuzzynav",
                "batch",
                "s.ron",
                "--start-jitter",
                "--seeds"
            ])
            .is_err()
        );
    }
}
