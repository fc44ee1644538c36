//! Every WGSL source, loaded in one place. Scene pipelines share `common.wgsl` (structs that
//! mirror the Rust GPU layouts, the vertex transform), prepended here since WGSL has no include.

const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// Depth + ambient pass.
pub const AMBIENT: &str = include_str!("../../shaders/ambient.wgsl");
/// One light's additive pass.
pub const LIGHT: &str = include_str!("../../shaders/light.wgsl");
/// Stencil shadow volumes.
pub const SHADOW_VOLUME: &str = include_str!("../../shaders/shadow_volume.wgsl");
/// Shadow-map depth from a light.
pub const SHADOW_MAP: &str = include_str!("../../shaders/shadow_map.wgsl");
/// The sky behind every surface.
pub const SKY: &str = include_str!("../../shaders/sky.wgsl");
/// Debug overlay lines.
pub const LINES: &str = include_str!("../../shaders/lines.wgsl");
/// The skinning readback of the tests (native only).
#[cfg(not(target_arch = "wasm32"))]
pub const SKIN_PROBE: &str = include_str!("../../shaders/skin_probe.wgsl");
/// HDR to output.
pub const TONEMAP: &str = include_str!("../../shaders/tonemap.wgsl");

/// Compiles a scene pipeline's source with the shared definitions in front.
pub fn scene_module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    let full = format!("{COMMON}\n{source}");
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(full.into()),
    })
}

/// Compiles a standalone source.
pub fn module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}
