//! Command line.

pub mod render;
