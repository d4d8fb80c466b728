//! The interactive window: winit + egui glue around the library. The editor's logic
//! ([`editor`]) is plain Rust on the scenario; the panels ([`ui`]) are egui functions on
//! [`App`]; the runner ([`runner`]) steps the simulation at its fixed dt, decoupled from the
//! frame rate; the window ([`window`]) owns the event loop, the wgpu surface and the clock.

pub mod editor;
pub mod live;
pub mod options;
pub mod runner;
pub mod scene_layer;
pub mod state;
pub mod ui;

pub use options::WindowOptions;
pub use state::App;
pub mod gpu;
pub mod window;
