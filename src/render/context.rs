//! Adapter and device: one per running app, on WebGPU in the browser or Vulkan/GL natively.

use super::RenderError;

/// The GPU objects everything else borrows.
pub struct GpuContext {
    /// The instance the adapter came from.
    pub instance: wgpu::Instance,
    /// The chosen adapter.
    pub adapter: wgpu::Adapter,
    /// The logical device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Picks an adapter (able to present to `surface` when given) and opens a device.
    /// Fallback (software) adapters are accepted: they are what headless tests run on.
    pub async fn new(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        hint: &str,
    ) -> Result<Self, RenderError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: surface,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|e| RenderError::NoAdapter {
                hint: format!("{e}; {hint}"),
            })?;
        // Unclipped depth lets shadow volumes reach infinity without a far-plane trick;
        // timestamps let `wobble render-bench` time each pass.
        let optional = wgpu::Features::DEPTH_CLIP_CONTROL | wgpu::Features::TIMESTAMP_QUERY;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("wobble device"),
                required_features: adapter.features() & optional,
                // WebGL2's limits everywhere: what passes natively also fits the page's
                // WebGL2 build (no storage buffers, no compute, 16 KiB uniform bindings).
                required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                    .using_resolution(adapter.limits()),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(RenderError::Device)?;
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// Adapter name, as the stats hook reports it.
    pub fn adapter_name(&self) -> String {
        self.adapter.get_info().name
    }

    /// Backend name (`vulkan`, `gl`, `webgpu`, ...).
    pub fn backend_name(&self) -> String {
        self.adapter.get_info().backend.to_string()
    }
}
