//! GPU side of the shadow-map mode: the maps, the matrices, the depth-only caster pipelines and
//! the bind group the light pass samples through. Small placeholders until the mode is first used,
//! so the volume mode pays no memory for it.

use super::pipelines::{vertex_buffers, VertexKind};
use super::shaders;
use super::shadow_map::{
    FACE_MAP_SIZE, MATRIX_STRIDE, MAX_SHADOW_MATRICES, SHADOW_MAP_FORMAT, SUN_MAP_SIZE,
};
use glam::Mat4;

/// Maps, matrices, pipelines and bind groups of the shadow-map mode.
pub struct ShadowMapGpu {
    /// Layout of group 1 of the light pass.
    pub lookup_layout: wgpu::BindGroupLayout,
    /// Group 1 of the light pass: maps, comparison sampler, matrices.
    pub lookup: wgpu::BindGroup,
    /// Group 1 of the caster passes: one matrix at a dynamic offset.
    pub caster_bind_group: wgpu::BindGroup,
    /// Depth-only pipeline for static casters.
    pub static_pipeline: wgpu::RenderPipeline,
    /// Depth-only pipeline for deforming casters.
    pub deform_pipeline: wgpu::RenderPipeline,
    /// Depth-only pipeline for skinned characters.
    pub skinned_pipeline: wgpu::RenderPipeline,
    caster_matrices: wgpu::Buffer,
    lookup_matrices: wgpu::Buffer,
    sampler: wgpu::Sampler,
    sun: wgpu::TextureView,
    faces: wgpu::TextureView,
    face_layers: Vec<wgpu::TextureView>,
    full_size: bool,
    /// Scratch for the caster buffer's 256-byte stride.
    staging: Vec<[f32; 64]>,
}

fn depth_texture(device: &wgpu::Device, label: &str, size: u32, layers: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: SHADOW_MAP_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    })
}

/// Layers to allocate for `faces` face maps. wgpu's GL backend guesses a texture's kind from its
/// shape: one layer is a plain 2D texture and a square one with a multiple of six layers a cube
/// map, and neither can then be viewed as the 2D array the lookup binds (two point lights, 12
/// faces, drew every light as shadowed on native GL; WebGL2 is the same backend). A spare layer
/// avoids both.
fn array_layers(faces: u32) -> u32 {
    if faces <= 1 || faces.is_multiple_of(6) {
        faces.max(1) + 1
    } else {
        faces
    }
}

fn layer_view(texture: &wgpu::Texture, layer: u32) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2),
        base_array_layer: layer,
        array_layer_count: Some(1),
        ..Default::default()
    })
}

fn texture_entry(binding: u32, dim: wgpu::TextureViewDimension) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: dim,
            multisampled: false,
        },
        count: None,
    }
}

impl ShadowMapGpu {
    /// Placeholders (1 x 1 maps) and the pipelines; `scene_layout` is group 0 of every pass.
    pub fn new(
        device: &wgpu::Device,
        scene_layout: &wgpu::BindGroupLayout,
        skin_layout: &wgpu::BindGroupLayout,
    ) -> Self {
        let lookup_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow map lookup"),
            entries: &[
                texture_entry(0, wgpu::TextureViewDimension::D2),
                texture_entry(1, wgpu::TextureViewDimension::D2Array),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(64 * MAX_SHADOW_MATRICES as u64),
                    },
                    count: None,
                },
            ],
        });
        let caster_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow caster"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(64),
                },
                count: None,
            }],
        });
        let buffer = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let caster_matrices = buffer(
            "caster matrices",
            MATRIX_STRIDE * MAX_SHADOW_MATRICES as u64,
        );
        let lookup_matrices = buffer("shadow matrices", 64 * MAX_SHADOW_MATRICES as u64);
        let caster_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow caster"),
            layout: &caster_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &caster_matrices,
                    offset: 0,
                    size: wgpu::BufferSize::new(64),
                }),
            }],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let [static_pipeline, deform_pipeline, skinned_pipeline] =
            caster_pipelines(device, scene_layout, &caster_layout, skin_layout);
        let sun = layer_view(&depth_texture(device, "sun map", 1, 1), 0);
        let faces =
            depth_texture(device, "face maps", 1, array_layers(1)).create_view(&array_view());
        let lookup = lookup_group(
            device,
            &lookup_layout,
            [&sun, &faces],
            &sampler,
            &lookup_matrices,
        );
        Self {
            lookup_layout,
            lookup,
            caster_bind_group,
            static_pipeline,
            deform_pipeline,
            skinned_pipeline,
            caster_matrices,
            lookup_matrices,
            sampler,
            sun,
            faces,
            face_layers: Vec::new(),
            full_size: false,
            staging: Vec::with_capacity(MAX_SHADOW_MATRICES),
        }
    }

    /// Allocates full-size maps for the sun and `point_lights` point lights (once, or when
    /// a scene has more point lights than before).
    pub fn ensure(&mut self, device: &wgpu::Device, point_lights: usize) {
        let layers = (6 * point_lights).max(1);
        if self.full_size && self.face_layers.len() >= layers {
            return;
        }
        self.sun = layer_view(&depth_texture(device, "sun map", SUN_MAP_SIZE, 1), 0);
        let faces = depth_texture(
            device,
            "face maps",
            FACE_MAP_SIZE,
            array_layers(layers as u32),
        );
        self.faces = faces.create_view(&array_view());
        self.face_layers = (0..layers as u32).map(|l| layer_view(&faces, l)).collect();
        self.lookup = lookup_group(
            device,
            &self.lookup_layout,
            [&self.sun, &self.faces],
            &self.sampler,
            &self.lookup_matrices,
        );
        self.full_size = true;
    }

    /// Uploads this frame's light matrices (the sun's first, then six per point light).
    pub fn write_matrices(&mut self, queue: &wgpu::Queue, matrices: &[Mat4]) {
        let matrices = &matrices[..matrices.len().min(MAX_SHADOW_MATRICES)];
        self.staging.clear();
        for m in matrices {
            let mut slot = [0.0; 64];
            slot[..16].copy_from_slice(&m.to_cols_array());
            self.staging.push(slot);
        }
        queue.write_buffer(
            &self.caster_matrices,
            0,
            bytemuck::cast_slice(&self.staging),
        );
        queue.write_buffer(&self.lookup_matrices, 0, bytemuck::cast_slice(matrices));
    }

    /// The depth target of matrix `index`: the sun's map for 0, then one face per matrix.
    pub fn target(&self, index: usize) -> Option<&wgpu::TextureView> {
        match index {
            0 => self.full_size.then_some(&self.sun),
            i => self.face_layers.get(i - 1),
        }
    }
}

fn array_view() -> wgpu::TextureViewDescriptor<'static> {
    wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    }
}

fn lookup_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    [sun, faces]: [&wgpu::TextureView; 2],
    sampler: &wgpu::Sampler,
    matrices: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("shadow map lookup"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(sun),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(faces),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(sampler),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: matrices.as_entire_binding(),
            },
        ],
    })
}

fn caster_pipelines(
    device: &wgpu::Device,
    scene_layout: &wgpu::BindGroupLayout,
    caster_layout: &wgpu::BindGroupLayout,
    skin_layout: &wgpu::BindGroupLayout,
) -> [wgpu::RenderPipeline; 3] {
    let module = shaders::scene_module(device, "shadow_map.wgsl", shaders::SHADOW_MAP);
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("shadow caster"),
        bind_group_layouts: &[Some(scene_layout), Some(caster_layout)],
        immediate_size: 0,
    });
    let skinned_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("skinned shadow caster"),
        bind_group_layouts: &[Some(scene_layout), Some(caster_layout), Some(skin_layout)],
        immediate_size: 0,
    });
    let make = |kind: VertexKind| {
        let buffers = vertex_buffers(kind);
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(match kind {
                VertexKind::Static => "shadow caster",
                VertexKind::Deform => "deform shadow caster",
                VertexKind::Skinned => "skinned shadow caster",
            }),
            layout: Some(if kind == VertexKind::Skinned {
                &skinned_layout
            } else {
                &layout
            }),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(kind.entry_point()),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            // Cloth is one-sided geometry seen from both sides: draw every face.
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: SHADOW_MAP_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: wgpu::StencilState::default(),
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        })
    };
    [
        make(VertexKind::Static),
        make(VertexKind::Deform),
        make(VertexKind::Skinned),
    ]
}
