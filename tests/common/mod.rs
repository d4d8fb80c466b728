//! What the integration tests share: the image snapshot metric, and (with the window) the
//! kittest setup. Test helpers live here, not in the shipped library.

#![allow(dead_code)]

pub mod snapshot;
#[cfg(feature = "window")]
pub mod window;
