//! Render targets the renderer owns (the output target is always the caller's).

/// Depth plus stencil: the stencil counts shadow volumes.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24PlusStencil8;

/// Linear light accumulates here (lights add up past 1) before tone mapping.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Samples per pixel of the scene targets by default. Depth and stencil are per sample too,
/// so shadow volumes stay exact at every sample and only edges are blended. WebGPU guarantees
/// 4x for both formats; 1 is the other choice (software rasterisers pay about 4x for 4x).
pub const SAMPLES: u32 = 4;

/// The depth-stencil and HDR targets of one output size.
pub struct FrameTargets {
    /// Depth-stencil view (multisampled).
    pub depth: wgpu::TextureView,
    /// HDR colour view (multisampled).
    pub hdr: wgpu::TextureView,
    /// `hdr` resolved to one sample per pixel, for tone mapping (`None` with one sample: then
    /// tone mapping reads `hdr`). Resolving, not reading the samples, because WebGL2 cannot
    /// sample a multisampled texture.
    pub resolved: Option<wgpu::TextureView>,
    /// Binds the resolved HDR image for the tone-mapping pass.
    pub tonemap_bind_group: wgpu::BindGroup,
    /// Size in pixels.
    pub size: (u32, u32),
}

fn target(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    samples: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: samples,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
        .create_view(&wgpu::TextureViewDescriptor::default())
}

impl FrameTargets {
    /// Creates targets of `size` (both sides > 0) with `samples` per pixel (1 or 4).
    pub fn new(
        device: &wgpu::Device,
        tonemap_layout: &wgpu::BindGroupLayout,
        size: (u32, u32),
        samples: u32,
    ) -> Self {
        let single = samples == 1;
        let depth = target(
            device,
            "depth-stencil",
            size,
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let hdr = target(
            device,
            "hdr",
            size,
            HDR_FORMAT,
            samples,
            match single {
                true => {
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING
                }
                false => wgpu::TextureUsages::RENDER_ATTACHMENT,
            },
        );
        let resolved = (!single).then(|| {
            target(
                device,
                "hdr resolved",
                size,
                HDR_FORMAT,
                1,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            )
        });
        let tonemap_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("tonemap"),
            layout: tonemap_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(resolved.as_ref().unwrap_or(&hdr)),
            }],
        });
        Self {
            depth,
            hdr,
            resolved,
            tonemap_bind_group,
            size,
        }
    }
}
