//! wgpu scene renderer.
