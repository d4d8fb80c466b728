//! The interactive window: winit + egui glue around the library. The editor's logic
//! ([`editor`]) is plain Rust on the scenario; the panels are egui functions on [`AppState`];
//! the window ([`window`]) owns the event loop, the wgpu surface and the frame clock.

pub mod editor;
