//! Every integration test of the application, as modules of one test binary. Each file
//! under `tests/` would otherwise be a binary of its own, linked against the whole application
//! (wgpu, egui, winit) and run one after another: as one binary they build once and run in
//! parallel. Run one file's tests with `cargo test --test integration FILE::`, one test with
//! `cargo test --test integration NAME`.

mod common;

mod app_controllers;
mod app_designer;
mod app_outline_edit;
mod app_recovery;
mod app_ui;
mod baseline_loops_in_deep_traps;
mod batch_generate;
mod batch_reference;
mod batch_run;
mod batch_shards;
mod cli_manners;
mod controllers_from_files;
mod controllers_pinned;
mod figure_svg;
mod fis_surface;
mod fuzzy_fis_roundtrip;
mod map_import;
mod method_reaches_target;
mod paper_claims;
mod readme_commands;
mod render_animation;
mod render_paper_scenarios;
mod render_snapshots;
mod suite_families;
mod trajectory_goldens;
mod tune;
