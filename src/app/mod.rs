//! The interactive window: winit + egui glue around the library. Its state is three parts
//! ([`state`]): the [`document`] (the scenario being edited, by the plain-Rust [`editor`],
//! and its file), the [`session`] (the runs, stepped by the [`runner`] at their fixed dt
//! decoupled from the frame rate, and the controllers, retuned live through [`live`]) and the
//! [`view`] (camera, panels, dialogs). The panels ([`ui`]) each edit one part and report the
//! rest as a [`change::Change`]; the window ([`window`], [`gpu`], [`scene_layer`]) owns the
//! event loop, the wgpu surface and the clock.

pub mod change;
pub(crate) mod controller_history;
pub mod document;
pub mod editor;
pub mod live;
pub mod options;
pub mod recent;
pub mod recovery;
pub mod runner;
pub mod scene_layer;
pub mod session;
pub mod state;
pub mod ui;
pub mod view;

pub use document::Document;
pub use options::WindowOptions;
pub use session::Session;
pub use state::App;
pub use view::View;
pub mod gpu;
pub mod window;
