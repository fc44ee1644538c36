//! The frame renderer: one lit forward pass over the built-in meshes.

use super::mesh::{GpuVertex, MeshData};
use super::shaders;
use super::targets::{DepthTarget, DEPTH_FORMAT};
use crate::extract::{ExtractedFrame, GpuGlobals, GpuInstance, MeshKind};
use glam::Vec3;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// Exposure curve shared with `tone_map` in `shaders/lit.wgsl`.
pub fn tone_map(c: Vec3) -> Vec3 {
    Vec3::ONE - Vec3::new((-c.x).exp(), (-c.y).exp(), (-c.z).exp())
}

const SPHERE_SEGMENTS: u32 = 48;
const SPHERE_RINGS: u32 = 24;

/// Owns pipelines and buffers; draws frames into a caller's colour view.
pub struct Renderer {
    color_format: wgpu::TextureFormat,
    pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_bind_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    mesh_ranges: [Range<u32>; 3],
    instances: wgpu::Buffer,
    instance_capacity: usize,
    // Reused every frame: instances sorted by mesh, and each mesh's slice of them.
    instance_scratch: Vec<GpuInstance>,
    instance_ranges: [Range<u32>; 3],
    depth: Option<DepthTarget>,
}

fn mesh_slot(kind: MeshKind) -> usize {
    match kind {
        MeshKind::Plane => 0,
        MeshKind::Cube => 1,
        MeshKind::Sphere => 2,
    }
}

impl Renderer {
    /// Builds pipelines for colour targets of `color_format` (an sRGB format gives correct output).
    pub fn new(device: &wgpu::Device, color_format: wgpu::TextureFormat) -> Self {
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<GpuGlobals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let globals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let pipeline = lit_pipeline(device, &layout, color_format);

        let mut all = MeshData::default();
        let mut mesh_ranges = [0..0, 0..0, 0..0];
        let meshes = [
            (MeshKind::Plane, MeshData::plane()),
            (MeshKind::Cube, MeshData::cube()),
            (
                MeshKind::Sphere,
                MeshData::sphere(SPHERE_SEGMENTS, SPHERE_RINGS),
            ),
        ];
        for (kind, mesh) in meshes {
            let base = all.vertices.len() as u32;
            let start = all.indices.len() as u32;
            all.indices.extend(mesh.indices.iter().map(|i| i + base));
            all.vertices.extend(mesh.vertices);
            mesh_ranges[mesh_slot(kind)] = start..all.indices.len() as u32;
        }
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh vertices"),
            contents: bytemuck::cast_slice(&all.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("mesh indices"),
            contents: bytemuck::cast_slice(&all.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let instance_capacity = 64;
        Self {
            color_format,
            pipeline,
            globals,
            globals_bind_group,
            vertices,
            indices,
            mesh_ranges,
            instances: instance_buffer(device, instance_capacity),
            instance_capacity,
            instance_scratch: Vec::with_capacity(instance_capacity),
            instance_ranges: [0..0, 0..0, 0..0],
            depth: None,
        }
    }

    /// The colour format the pipelines were built for.
    pub fn color_format(&self) -> wgpu::TextureFormat {
        self.color_format
    }

    /// Draws `frame` into `target` (of `width` x `height` pixels). A zero-sized target draws
    /// nothing: a collapsed canvas is not an error.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &ExtractedFrame,
        target: &wgpu::TextureView,
        (width, height): (u32, u32),
    ) {
        if width == 0 || height == 0 {
            return;
        }
        if self.depth.as_ref().map(|d| d.size) != Some((width, height)) {
            self.depth = Some(DepthTarget::new(device, width, height));
        }
        self.upload(device, queue, frame);
        let Some(depth) = &self.depth else { return };

        let sky = tone_map(frame.lights.sky);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("lit"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: f64::from(sky.x),
                            g: f64::from(sky.y),
                            b: f64::from(sky.z),
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth.view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0),
                        store: wgpu::StoreOp::Store,
                    }),
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.globals_bind_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_vertex_buffer(1, self.instances.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            for slot in 0..3 {
                let instances = self.instance_ranges[slot].clone();
                if !instances.is_empty() {
                    pass.draw_indexed(self.mesh_ranges[slot].clone(), 0, instances);
                }
            }
        }
        queue.submit([encoder.finish()]);
    }

    /// Writes globals and instances (grouped by mesh) to the GPU, growing the buffer only when
    /// a frame has more instances than ever before.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &ExtractedFrame) {
        queue.write_buffer(
            &self.globals,
            0,
            bytemuck::bytes_of(&frame.globals_to_gpu()),
        );
        self.instance_scratch.clear();
        for slot in 0..3 {
            let start = self.instance_scratch.len() as u32;
            let of_slot = frame.instances.iter().filter(|i| mesh_slot(i.mesh) == slot);
            self.instance_scratch.extend(of_slot.map(|i| i.to_gpu()));
            self.instance_ranges[slot] = start..self.instance_scratch.len() as u32;
        }
        if self.instance_scratch.len() > self.instance_capacity {
            self.instance_capacity = self.instance_scratch.len().next_power_of_two();
            self.instances = instance_buffer(device, self.instance_capacity);
        }
        queue.write_buffer(
            &self.instances,
            0,
            bytemuck::cast_slice(&self.instance_scratch),
        );
    }
}

fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("instances"),
        size: (capacity * std::mem::size_of::<GpuInstance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn lit_pipeline(
    device: &wgpu::Device,
    globals_layout: &wgpu::BindGroupLayout,
    color_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let module = shaders::module(device, "lit.wgsl", shaders::LIT);
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("lit"),
        bind_group_layouts: &[Some(globals_layout)],
        immediate_size: 0,
    });
    let vertex_attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    let instance_attributes = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
        6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("lit"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<GpuVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &vertex_attributes,
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<GpuInstance>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &instance_attributes,
                }),
            ],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: color_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
