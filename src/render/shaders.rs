//! Every WGSL source, loaded in one place.

/// The forward lit pass.
pub const LIT: &str = include_str!("../../shaders/lit.wgsl");

/// Compiles a WGSL source.
pub fn module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}
