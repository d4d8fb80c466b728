//! `fuzzynav generate`: seeded layouts of a navigation family (random clutter by default,
//! or U traps, spirals, doorways, ...), start and target reachable, written as RON scenario
//! files for `fuzzynav batch`.

use std::path::PathBuf;

use anyhow::Context;
use rayon::prelude::*;

use super::arg_kinds::ArgKinds;
use crate::generate::GeneratorParams;
use crate::generate::families::{Family, generate_family_level};

/// Arguments of `fuzzynav generate`.
#[derive(Debug, Clone, clap::Args)]
pub struct GenerateArgs {
    /// The kind of layout; `clutter` is the original random generator.
    #[arg(long, value_parser = super::values::family(), default_value = "clutter")]
    pub family: Family,
    /// How many scenarios to write.
    #[arg(long, default_value_t = 10)]
    pub count: u64,
    /// Seed of the first scenario; the others take the next seeds.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Difficulty level of every layout (`poles`: 1 sparse ..= 6 densest); by default each
    /// seed's own level (`poles`: seed % 6 + 1).
    #[arg(long, value_name = "N")]
    pub level: Option<u8>,
    /// Rectangles, circles and convex polygons per arena (`clutter` only).
    #[arg(long, default_value_t = 6)]
    pub convex: usize,
    /// U and L shapes per arena (`clutter` only).
    #[arg(long, default_value_t = 2)]
    pub concave: usize,
    /// Arena width (m; `clutter` only, the other families have their own arenas).
    #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
    pub width: f64,
    /// Arena height (m; `clutter` only).
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub height: f64,
    /// Extra clearance (m) beyond the body radius that the reachability check demands.
    #[arg(long, default_value_t = 0.1, metres())]
    pub margin: f64,
    /// Time limit written to each scenario (s).
    #[arg(long, default_value_t = 300.0, allow_negative_numbers = true)]
    pub max_time: f64,
    /// Output folder; files are named `FAMILY_SEED.ron` (`generated_SEED.ron` for clutter).
    #[arg(long, default_value = "out/generated")]
    pub out: PathBuf,
}

/// Runs the subcommand (in parallel over seeds; files are written atomically).
pub fn run(args: &GenerateArgs) -> anyhow::Result<()> {
    let params = GeneratorParams {
        arena_size: glam::DVec2::new(args.width, args.height),
        convex: args.convex,
        concave: args.concave,
        reachability_margin: args.margin,
        max_time_s: args.max_time,
        ..GeneratorParams::default()
    };
    params.validate()?;
    if let Some(level) = args.level {
        let levels = args.family.levels();
        anyhow::ensure!(
            (1..=levels).contains(&level),
            "--level {level}: {} has levels 1..={levels}",
            args.family
        );
    }
    let last = args
        .seed
        .checked_add(args.count)
        .context("the seed range overflows")?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let results: Vec<anyhow::Result<()>> = (args.seed..last)
        .into_par_iter()
        .map(|seed| {
            let scenario = generate_family_level(args.family, &params, seed, args.level)?;
            let prefix = args.family.file_prefix();
            let path = args.out.join(format!("{prefix}_{seed:06}.ron"));
            scenario.save(&path)?;
            Ok(())
        })
        .collect();
    let failures: Vec<String> = results
        .into_iter()
        .filter_map(|r| r.err().map(|e| format!("{e:#}")))
        .collect();
    for failure in &failures {
        eprintln!("error: {failure}");
    }
    super::print_out(&format!(
        "wrote {} scenarios to {}\n",
        args.count - failures.len() as u64,
        args.out.display()
    ))?;
    anyhow::ensure!(failures.is_empty(), "{} seeds failed", failures.len());
    Ok(())
}
