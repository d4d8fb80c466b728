//! fuzzynav: fuzzy behaviour control with a virtual obstacle algorithm for a differential-drive
//! robot, its baseline, and the tools around them (scenario files, headless renderer, window).
//!
//! This crate is the application: the window (`app`) and the command line ([`cli`]). The layers
//! it is built on are crates of their own, each using only the ones listed before it, and are
//! re-exported here under their short names: [`fuzzy`] (generic inference), [`files`] (atomic
//! writes), [`sim`] (world, robot, sonar, metrics), [`nav`] (the navigation methods),
//! [`scenario`] (RON files), [`render`] (wgpu), and the experiments ([`experiment`], [`batch`],
//! [`generate`], [`shortest_path`], [`bench`], [`tune`], [`plot`]). See ARCHITECTURE.md.

#[cfg(feature = "window")]
pub mod app;
pub mod cli;

pub use fuzzynav_experiments::{batch, bench, experiment, generate, plot, shortest_path, tune};
pub use fuzzynav_files as files;
pub use fuzzynav_files::error_chain;
pub use fuzzynav_fuzzy as fuzzy;
pub use fuzzynav_fuzzy::surface;
pub use fuzzynav_nav as nav;
pub use fuzzynav_render as render;
pub use fuzzynav_scenario as scenario;
pub use fuzzynav_sim as sim;
