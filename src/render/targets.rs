//! Render targets the renderer owns (the colour target is always the caller's).

/// Depth plus stencil: the stencil is for shadow volumes.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;

/// A depth-stencil texture sized to the colour target.
pub struct DepthTarget {
    /// Its view, for render pass attachments.
    pub view: wgpu::TextureView,
    /// Size in pixels.
    pub size: (u32, u32),
}

impl DepthTarget {
    /// Creates one of `width` x `height` (both > 0).
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("depth-stencil"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Self {
            view,
            size: (width, height),
        }
    }
}
