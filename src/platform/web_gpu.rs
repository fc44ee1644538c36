//! One canvas's GPU side in the browser: device, surface and renderer. The simulation never
//! lives here, so a lost device is replaced by a fresh `Gpu` and the game goes on where it was.

use crate::render::{GpuContext, Renderer};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

#[cfg(not(feature = "webgl"))]
const BACKEND: wgpu::Backends = wgpu::Backends::BROWSER_WEBGPU;
#[cfg(not(feature = "webgl"))]
const API: &str = "WebGPU";
#[cfg(not(feature = "webgl"))]
const NO_ADAPTER_HINT: &str = "this browser offers no WebGPU adapter \
    (try a current Chrome, Edge or Firefox, or enable WebGPU in its settings)";
#[cfg(feature = "webgl")]
const BACKEND: wgpu::Backends = wgpu::Backends::GL;
#[cfg(feature = "webgl")]
const API: &str = "WebGL2";
#[cfg(feature = "webgl")]
const NO_ADAPTER_HINT: &str = "this browser offers neither WebGPU nor WebGL2 \
    (try a current Chrome, Edge, Firefox or Safari, or turn on hardware acceleration)";

/// Device, surface and renderer for one canvas (made by `createGpu`, handed to a `Wobble`).
#[wasm_bindgen]
pub struct Gpu {
    pub(super) ctx: GpuContext,
    pub(super) surface: wgpu::Surface<'static>,
    pub(super) config: wgpu::SurfaceConfiguration,
    pub(super) view_format: wgpu::TextureFormat,
    pub(super) renderer: Renderer,
    /// Set by the device's lost callback (a driver reset, a test's `device.destroy()`).
    lost: Arc<AtomicBool>,
}

/// Opens a device for `canvas` and builds the renderer at `samples` per pixel (1 or 4).
#[wasm_bindgen(js_name = createGpu)]
pub async fn create_gpu(
    canvas: web_sys::HtmlCanvasElement,
    samples: Option<u32>,
) -> Result<Gpu, JsError> {
    super::web::install_panic_hook();
    let (width, height) = (canvas.width(), canvas.height());
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: BACKEND,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
        .map_err(|e| JsError::new(&format!("cannot use the canvas for {API}: {e}")))?;
    let ctx = GpuContext::new(instance, Some(&surface), NO_ADAPTER_HINT)
        .await
        .map_err(|e| JsError::new(&e.to_string()))?;
    #[cfg(feature = "webgl")]
    {
        // wgpu-core's default treats every validation error as fatal (a panic); log it to the
        // console instead, as the browser's WebGPU does.
        ctx.device.on_uncaptured_error(Arc::new(|e: wgpu::Error| {
            web_sys::console::error_1(&format!("wgpu error: {e}").into());
        }));
    }
    let lost = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&lost);
    ctx.device
        .set_device_lost_callback(move |_, _| flag.store(true, Ordering::Relaxed));
    let caps = surface.get_capabilities(&ctx.adapter);
    // Draw into sRGB, as the native capture does, so both encode colour identically. WebGPU
    // canvases offer non-sRGB formats: draw through an sRGB view of one. WebGL2 has no
    // reinterpreting views, but its canvas offers an sRGB format itself.
    let views = ctx
        .adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::SURFACE_VIEW_FORMATS);
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| f.is_srgb() != views)
        .or_else(|| caps.formats.first().copied())
        .ok_or_else(|| JsError::new("the canvas offers no texture format"))?;
    let view_format = match views {
        true => format.add_srgb_suffix(),
        false => format,
    };
    let config = wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: Default::default(),
        width,
        height,
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode: wgpu::CompositeAlphaMode::Opaque,
        view_formats: if views { vec![view_format] } else { vec![] },
    };
    if width > 0 && height > 0 {
        surface.configure(&ctx.device, &config);
    }
    let mut renderer = Renderer::with_samples(
        &ctx.device,
        view_format,
        samples.unwrap_or(crate::render::SAMPLES),
    );
    // The HUD's render ms: GPU timestamps where the adapter has them, else CPU time.
    renderer.enable_gpu_ms(&ctx.device, &ctx.queue);
    Ok(Gpu {
        ctx,
        surface,
        config,
        view_format,
        renderer,
        lost,
    })
}

impl Gpu {
    /// Whether the device is gone (lost or destroyed): nothing more can be drawn with it.
    pub(super) fn is_lost(&self) -> bool {
        self.lost.load(Ordering::Relaxed)
    }

    /// Destroys the device now (frees its memory at once, not at the next collection).
    pub(super) fn destroy(&self) {
        self.lost.store(true, Ordering::Relaxed);
        self.ctx.device.destroy();
    }

    /// The drawing buffer's new size; zero sizes are remembered and configure nothing.
    pub(super) fn resize(&mut self, width: u32, height: u32) {
        self.config.width = width;
        self.config.height = height;
        if width > 0 && height > 0 && !self.is_lost() {
            self.surface.configure(&self.ctx.device, &self.config);
        }
    }
}
