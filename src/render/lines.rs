//! Debug overlay lines: two pipelines (hidden parts dimmed, visible parts full) over one
//! vertex buffer that grows only when a frame has more lines than ever before.

use super::pipelines::{overlay_pipeline, OverlayDesc};
use super::shaders;
use crate::extract::LineVertex;

const LINE_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

/// The overlay's pipelines and vertices.
pub struct LineGpu {
    hidden: wgpu::RenderPipeline,
    visible: wgpu::RenderPipeline,
    buffer: Option<wgpu::Buffer>,
    capacity: usize,
    vertices: u32,
}

fn line_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    hidden: bool,
    samples: u32,
) -> wgpu::RenderPipeline {
    overlay_pipeline(
        device,
        &OverlayDesc {
            label: if hidden { "lines hidden" } else { "lines" },
            layout,
            module,
            fragment: if hidden { "fs_hidden" } else { "fs_visible" },
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<LineVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &LINE_ATTRIBUTES,
            })],
            topology: wgpu::PrimitiveTopology::LineList,
            depth_compare: match hidden {
                true => wgpu::CompareFunction::Greater,
                false => wgpu::CompareFunction::LessEqual,
            },
            samples,
        },
    )
}

impl LineGpu {
    /// Builds the pipelines for targets of `samples`; `scene_layout` binds the globals.
    pub fn new(device: &wgpu::Device, scene_layout: &wgpu::BindGroupLayout, samples: u32) -> Self {
        let module = shaders::scene_module(device, "lines.wgsl", shaders::LINES);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lines"),
            bind_group_layouts: &[Some(scene_layout)],
            immediate_size: 0,
        });
        Self {
            hidden: line_pipeline(device, &layout, &module, true, samples),
            visible: line_pipeline(device, &layout, &module, false, samples),
            buffer: None,
            capacity: 0,
            vertices: 0,
        }
    }

    /// Uploads this frame's lines.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, lines: &[LineVertex]) {
        self.vertices = lines.len() as u32 & !1;
        if lines.is_empty() {
            return;
        }
        if lines.len() > self.capacity || self.buffer.is_none() {
            self.capacity = lines.len().next_power_of_two();
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("overlay lines"),
                size: (self.capacity * std::mem::size_of::<LineVertex>()) as u64,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.buffer {
            queue.write_buffer(buffer, 0, bytemuck::cast_slice(lines));
        }
    }

    /// Lines drawn this frame.
    pub fn count(&self) -> u32 {
        self.vertices / 2
    }

    /// Draws them (the scene bind group must be set); nothing when there are none.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let Some(buffer) = self.buffer.as_ref().filter(|_| self.vertices > 0) else {
            return;
        };
        pass.set_vertex_buffer(0, buffer.slice(..));
        for pipeline in [&self.hidden, &self.visible] {
            pass.set_pipeline(pipeline);
            pass.draw(0..self.vertices, 0..1);
        }
    }
}
