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
pub mod bench;
pub mod cli;
pub mod experiment;
pub mod files;
pub mod fuzzy;
pub mod generate;
pub mod nav;
pub mod plot;
pub mod render;
pub mod scenario;
pub mod shortest_path;
pub mod sim;
pub mod surface;
pub mod tune;

/// An error and its sources as one line (`a: b: c`), for the places that show an error to a
/// person without `anyhow` (the window's status line).
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut source = error.source();
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}
