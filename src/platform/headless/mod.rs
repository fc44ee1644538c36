//! Native offscreen rendering: the page's exact renderer, read back into an image.

mod bench;
mod compare;

pub use bench::{render_bench, BenchOptions, BENCH_SCENES};
pub use compare::{flip_compare, FlipReport};

use crate::app::{App, LoopConfig};
use crate::extract::{ExtractedFrame, Overlays};
use crate::render::{GpuContext, RenderError, Renderer};
use crate::scene::SceneDesc;

/// Colour format of captures: sRGB, like the page's canvas view.
pub const CAPTURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

const NO_ADAPTER_HINT: &str = "native runs need Vulkan or GL: install Debian's \
    mesa-vulkan-drivers (lavapipe) and libegl1, or set WGPU_BACKEND=vulkan|gl";

/// A native instance: Vulkan and GL unless `WGPU_BACKEND` says otherwise.
pub fn native_instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
    wgpu::Instance::new(desc.with_env())
}

/// A device and renderer for offscreen captures.
pub struct Headless {
    /// The device.
    pub ctx: GpuContext,
    renderer: Renderer,
    frame: ExtractedFrame,
    overlays: Overlays,
}

/// An RGBA8 image, sRGB-encoded, rows top to bottom.
pub type Rgba = image::RgbaImage;

impl Headless {
    /// Opens the first adapter; no adapter is an error (tests must fail, not skip).
    pub fn new() -> Result<Self, RenderError> {
        Self::with_samples(crate::render::SAMPLES)
    }

    /// The same with `samples` per pixel (1 or 4), as the page's `?msaa=`.
    pub fn with_samples(samples: u32) -> Result<Self, RenderError> {
        let ctx = pollster::block_on(GpuContext::new(native_instance(), None, NO_ADAPTER_HINT))?;
        let renderer = Renderer::with_samples(&ctx.device, CAPTURE_FORMAT, samples);
        Ok(Self {
            ctx,
            renderer,
            frame: ExtractedFrame::default(),
            overlays: Overlays::default(),
        })
    }

    /// The renderer, for settings such as the shadow mode.
    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    /// Debug overlays for the scenes `render_scene` runs.
    pub fn set_overlays(&mut self, overlays: Overlays) {
        self.overlays = overlays;
    }

    /// Renders what `app` shows now at `width` x `height` and reads it back.
    pub fn capture(&mut self, app: &App, width: u32, height: u32) -> Result<Rgba, RenderError> {
        if width == 0 || height == 0 {
            return Err(RenderError::Readback(format!(
                "size {width}x{height} is empty"
            )));
        }
        let device = &self.ctx.device;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("capture"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: CAPTURE_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        app.extract(width as f32 / height as f32, &mut self.frame);
        self.renderer
            .render(device, &self.ctx.queue, &self.frame, &view, (width, height));
        read_texture(&self.ctx, &texture, width, height)
    }

    /// Runs `scene` for `steps` fixed steps and captures it: what the page shows at that step.
    pub fn render_scene(
        &mut self,
        scene: SceneDesc,
        steps: u32,
        width: u32,
        height: u32,
    ) -> Result<Rgba, RenderError> {
        let mut app = App::new(scene, LoopConfig::default())
            .map_err(|e| RenderError::Scene(e.to_string()))?;
        app.set_overlays(self.overlays);
        app.step(steps);
        self.capture(&app, width, height)
    }
}

fn read_texture(
    ctx: &GpuContext,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
) -> Result<Rgba, RenderError> {
    let unpadded = width * 4;
    let padded =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(padded) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    ctx.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        // The receiver outlives the poll below; a failed send only means it gave up.
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let mut pixels = Vec::with_capacity((unpadded * height) as usize);
    {
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        for row in mapped.chunks(padded as usize) {
            pixels.extend_from_slice(&row[..unpadded as usize]);
        }
    }
    buffer.unmap();
    Rgba::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("pixel count does not match the size".into()))
}
