//! The renderer: the only module that uses wgpu. It draws an [`crate::extract::ExtractedFrame`]
//! into any `&wgpu::TextureView`, so the page and the headless tests run the same code.

mod context;
mod error;
mod mesh;
mod renderer;
mod shaders;
mod targets;

pub use context::GpuContext;
pub use error::RenderError;
pub use mesh::{GpuVertex, MeshData};
pub use renderer::{tone_map, Renderer};
pub use targets::{DepthTarget, DEPTH_FORMAT};
