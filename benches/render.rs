//! `cargo bench --bench render`: headless frame time (render + readback) at 1280x800 with 200
//! obstacles and a 100 000-point trail, and the bytes uploaded per frame.
//! `FUZZYNAV_SOFTWARE_RENDER=1` pins the software rasterizer. Optional arguments after `--`:
//! `--trail N`, `--obstacles N`, `--frames N`, `--no-msaa`.

use fuzzynav::render::HeadlessOptions;
mod render_bench;

use render_bench::{BenchConfig, run_render_bench};

fn main() {
    let mut config = BenchConfig::default();
    let mut options = HeadlessOptions::from_env();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut number = || args.next().and_then(|v| v.parse::<usize>().ok());
        match arg.as_str() {
            "--trail" => config.trail_points = number().unwrap_or(config.trail_points),
            "--obstacles" => config.obstacles = number().unwrap_or(config.obstacles),
            "--frames" => config.frames = number().unwrap_or(config.frames).max(1),
            "--no-msaa" => options.no_msaa = true,
            _ => {} // `cargo bench` passes `--bench`.
        }
    }
    match run_render_bench(config, options) {
        Ok(report) => print!("{report}"),
        Err(error) => {
            eprintln!("render bench: {error}");
            std::process::exit(1);
        }
    }
}
