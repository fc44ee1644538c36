//! The renderer: the only module that uses wgpu. It draws an [`crate::extract::ExtractedFrame`]
//! into any `&wgpu::TextureView`, so the page and the headless tests run the same code.

mod context;
pub mod culling;
mod deform;
mod error;
mod gpu_mesh;
mod lines;
mod mesh;
pub mod normals;
mod passes;
mod pipelines;
mod renderer;
mod shaders;
pub mod shadow_map;
mod shadow_map_gpu;
pub mod shadow_volume;
#[cfg(not(target_arch = "wasm32"))]
pub mod skin_probe;
pub mod skinned;
mod targets;
mod terrain;
mod timer;

pub use context::GpuContext;
pub use error::RenderError;
pub use mesh::{GpuVertex, MeshData};
pub use passes::{FramePass, PassStats};
pub use renderer::{tone_map, Renderer, MAX_LIGHTS};
pub use shadow_map::ShadowMode;
pub use targets::{DEPTH_FORMAT, HDR_FORMAT, SAMPLES};
pub use timer::PassTimer;
