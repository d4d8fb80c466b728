//! fuzzynav: fuzzy behaviour control with a virtual obstacle algorithm for a differential-drive
//! robot, its baseline, and the tools around them (scenario files, headless renderer, window).
//!
//! The layers, each using only the ones listed before it: [`fuzzy`] (generic inference),
//! [`sim`] (world, robot, sonar, metrics), [`nav`] (the navigation methods), [`scenario`]
//! (RON files), [`tune`] (automatic tuning of the controllers), [`render`] (wgpu), `app`
//! (window) and [`cli`]. See ARCHITECTURE.md.

#[cfg(feature = "window")]
pub mod app;
pub mod batch;
pub mod cli;
pub mod experiment;
pub mod figure;
pub mod files;
pub mod fuzzy;
pub mod nav;
pub mod render;
pub mod scenario;
pub mod sim;
pub mod tune;
