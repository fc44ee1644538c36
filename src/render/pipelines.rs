//! Pipeline state for each pass. The depth-stencil format and the vertex layouts are shared,
//! so every scene pipeline can draw in the same render pass as the others.

use super::deform::DeformVertex;
use super::mesh::GpuVertex;
use super::shaders;
use super::skinned::SkinVertex;
use super::targets::{DEPTH_FORMAT, HDR_FORMAT};
use crate::extract::GpuInstance;

/// Every pipeline a frame uses.
pub struct Pipelines {
    /// Depth + ambient.
    pub ambient: wgpu::RenderPipeline,
    /// Stencil shadow volumes (no colour).
    pub volume: wgpu::RenderPipeline,
    /// One light, additive, stencil-masked.
    pub light: wgpu::RenderPipeline,
    /// HDR to output.
    pub tonemap: wgpu::RenderPipeline,
    /// The sky where no surface was drawn.
    pub sky: wgpu::RenderPipeline,
    /// The same three passes for deforming bodies (their own vertex format).
    pub deform_ambient: wgpu::RenderPipeline,
    /// Deforming bodies' shadow volumes.
    pub deform_volume: wgpu::RenderPipeline,
    /// Deforming bodies' light pass.
    pub deform_light: wgpu::RenderPipeline,
    /// The same three for skinned characters (skinned in the vertex shader).
    pub skinned_ambient: wgpu::RenderPipeline,
    /// Skinned characters' shadow volumes.
    pub skinned_volume: wgpu::RenderPipeline,
    /// Skinned characters' light pass.
    pub skinned_light: wgpu::RenderPipeline,
}

/// Which vertex format (and vertex entry point) a scene pipeline draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexKind {
    /// Static meshes with the instance buffer (`vs_main`).
    Static,
    /// Deforming bodies' corners with the instance buffer (`vs_deform`).
    Deform,
    /// Skinned corners, their character in bind group 2 (`vs_skinned`).
    Skinned,
}

impl VertexKind {
    /// The vertex shader entry point.
    pub fn entry_point(self) -> &'static str {
        match self {
            Self::Static => "vs_main",
            Self::Deform => "vs_deform",
            Self::Skinned => "vs_skinned",
        }
    }
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 9] = wgpu::vertex_attr_array![
    2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
    6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4, 10 => Float32x4
];

const DEFORM_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![11 => Float32x3, 12 => Float32x3, 13 => Float32x3, 14 => Float32x3];

pub(crate) const SKIN_ATTRIBUTES: [wgpu::VertexAttribute; 11] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x3,
    3 => Uint16x4, 4 => Uint16x4, 5 => Uint16x4,
    6 => Float32x4, 7 => Float32x4, 8 => Float32x4,
    9 => Float32x4, 10 => Uint32
];

/// The skinned corners alone (skinned pipelines take no instance buffer).
pub(crate) const SKIN_BUFFER: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: std::mem::size_of::<SkinVertex>() as u64,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &SKIN_ATTRIBUTES,
};

pub(super) fn vertex_buffers(kind: VertexKind) -> [Option<wgpu::VertexBufferLayout<'static>>; 2] {
    let (stride, attributes): (usize, &'static [wgpu::VertexAttribute]) = match kind {
        VertexKind::Static => (std::mem::size_of::<GpuVertex>(), &VERTEX_ATTRIBUTES),
        VertexKind::Deform => (std::mem::size_of::<DeformVertex>(), &DEFORM_ATTRIBUTES),
        VertexKind::Skinned => return [Some(SKIN_BUFFER), None],
    };
    [
        Some(wgpu::VertexBufferLayout {
            array_stride: stride as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<GpuInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &INSTANCE_ATTRIBUTES,
        }),
    ]
}

/// Stencil faces for z-fail: count volume faces behind the visible surface.
fn z_fail_face(depth_fail_op: wgpu::StencilOperation) -> wgpu::StencilFaceState {
    wgpu::StencilFaceState {
        compare: wgpu::CompareFunction::Always,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op,
        pass_op: wgpu::StencilOperation::Keep,
    }
}

/// Only where the count is zero (reference 0) is the surface lit.
const UNSHADOWED: wgpu::StencilFaceState = wgpu::StencilFaceState {
    compare: wgpu::CompareFunction::Equal,
    fail_op: wgpu::StencilOperation::Keep,
    depth_fail_op: wgpu::StencilOperation::Keep,
    pass_op: wgpu::StencilOperation::Keep,
};

#[derive(Clone)]
struct SceneDesc<'a> {
    label: &'a str,
    vertex: VertexKind,
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    stencil: wgpu::StencilState,
    cull_mode: Option<wgpu::Face>,
    unclipped_depth: bool,
    color: Option<wgpu::ColorTargetState>,
    samples: u32,
}

/// Every pipeline drawing into the scene targets renders at their sample count.
pub(super) fn scene_multisample(samples: u32) -> wgpu::MultisampleState {
    wgpu::MultisampleState {
        count: samples,
        ..Default::default()
    }
}

fn scene_pipeline(device: &wgpu::Device, d: SceneDesc<'_>) -> wgpu::RenderPipeline {
    let buffers = vertex_buffers(d.vertex);
    let targets = [d.color];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(d.label),
        layout: Some(d.layout),
        vertex: wgpu::VertexState {
            module: d.module,
            entry_point: Some(d.vertex.entry_point()),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: d.cull_mode,
            unclipped_depth: d.unclipped_depth,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(d.depth_write),
            depth_compare: Some(d.depth_compare),
            stencil: d.stencil,
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: scene_multisample(d.samples),
        fragment: Some(wgpu::FragmentState {
            module: d.module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Pipelines {
    /// Builds them all. `unclipped_depth` is used when the device has DEPTH_CLIP_CONTROL.
    pub fn new(
        device: &wgpu::Device,
        scene_layout: &wgpu::BindGroupLayout,
        shadow_lookup_layout: &wgpu::BindGroupLayout,
        skin_layout: &wgpu::BindGroupLayout,
        tonemap_layout: &wgpu::BindGroupLayout,
        output_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let unclipped_depth = device
            .features()
            .contains(wgpu::Features::DEPTH_CLIP_CONTROL);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(scene_layout)],
            immediate_size: 0,
        });
        // The light pass also reads the shadow maps (placeholders in the volume mode).
        let lit_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lit"),
            bind_group_layouts: &[Some(scene_layout), Some(shadow_lookup_layout)],
            immediate_size: 0,
        });
        // Skinned characters bind their joints as group 2 (group 1 is the light pass's maps).
        let skinned_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("skinned"),
            bind_group_layouts: &[Some(scene_layout), None, Some(skin_layout)],
            immediate_size: 0,
        });
        let skinned_lit_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("skinned lit"),
            bind_group_layouts: &[
                Some(scene_layout),
                Some(shadow_lookup_layout),
                Some(skin_layout),
            ],
            immediate_size: 0,
        });
        let hdr_target = |blend| {
            Some(wgpu::ColorTargetState {
                format: HDR_FORMAT,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })
        };
        let ambient_module = shaders::scene_module(device, "ambient.wgsl", shaders::AMBIENT);
        let ambient_desc = SceneDesc {
            label: "ambient",
            vertex: VertexKind::Static,
            module: &ambient_module,
            layout: &layout,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            stencil: wgpu::StencilState::default(),
            cull_mode: Some(wgpu::Face::Back),
            unclipped_depth: false,
            color: hdr_target(None),
            samples,
        };
        let volume_module =
            shaders::scene_module(device, "shadow_volume.wgsl", shaders::SHADOW_VOLUME);
        let volume_desc = SceneDesc {
            label: "shadow volumes",
            vertex: VertexKind::Static,
            module: &volume_module,
            layout: &layout,
            depth_write: false,
            // Less, not LessEqual: a front cap lying on its own surface must count as
            // behind it, or every caster would shadow its own lit side.
            depth_compare: wgpu::CompareFunction::Less,
            stencil: wgpu::StencilState {
                front: z_fail_face(wgpu::StencilOperation::DecrementWrap),
                back: z_fail_face(wgpu::StencilOperation::IncrementWrap),
                read_mask: 0xff,
                write_mask: 0xff,
            },
            cull_mode: None,
            unclipped_depth,
            color: Some(wgpu::ColorTargetState {
                format: HDR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::empty(),
            }),
            samples,
        };
        let light_module = shaders::scene_module(device, "light.wgsl", shaders::LIGHT);
        let additive = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::REPLACE,
        };
        let light_desc = SceneDesc {
            label: "light",
            vertex: VertexKind::Static,
            module: &light_module,
            layout: &lit_layout,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Equal,
            stencil: wgpu::StencilState {
                front: UNSHADOWED,
                back: UNSHADOWED,
                read_mask: 0xff,
                write_mask: 0,
            },
            cull_mode: Some(wgpu::Face::Back),
            unclipped_depth: false,
            color: hdr_target(Some(additive)),
            samples,
        };
        let all = |d: SceneDesc<'_>, labels: [&str; 2], skinned_layout: &wgpu::PipelineLayout| {
            (
                scene_pipeline(device, d.clone()),
                scene_pipeline(
                    device,
                    SceneDesc {
                        label: labels[0],
                        vertex: VertexKind::Deform,
                        ..d.clone()
                    },
                ),
                scene_pipeline(
                    device,
                    SceneDesc {
                        label: labels[1],
                        vertex: VertexKind::Skinned,
                        layout: skinned_layout,
                        ..d
                    },
                ),
            )
        };
        let (ambient, deform_ambient, skinned_ambient) = all(
            ambient_desc,
            ["deform ambient", "skinned ambient"],
            &skinned_layout,
        );
        let (volume, deform_volume, skinned_volume) = all(
            volume_desc,
            ["deform shadow volumes", "skinned shadow volumes"],
            &skinned_layout,
        );
        let (light, deform_light, skinned_light) = all(
            light_desc,
            ["deform light", "skinned light"],
            &skinned_lit_layout,
        );
        let tonemap = tonemap_pipeline(device, tonemap_layout, output_format);
        let sky = sky_pipeline(device, &layout, samples);
        Self {
            sky,
            ambient,
            volume,
            light,
            tonemap,
            deform_ambient,
            deform_volume,
            deform_light,
            skinned_ambient,
            skinned_volume,
            skinned_light,
        }
    }
}

/// A pipeline that draws over the scene into the HDR target without writing depth: the sky
/// and the debug lines.
pub(super) struct OverlayDesc<'a> {
    pub label: &'a str,
    pub layout: &'a wgpu::PipelineLayout,
    pub module: &'a wgpu::ShaderModule,
    pub fragment: &'a str,
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub topology: wgpu::PrimitiveTopology,
    pub depth_compare: wgpu::CompareFunction,
    pub samples: u32,
}

pub(super) fn overlay_pipeline(device: &wgpu::Device, d: &OverlayDesc<'_>) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(d.label),
        layout: Some(d.layout),
        vertex: wgpu::VertexState {
            module: d.module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: d.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: d.topology,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(false),
            depth_compare: Some(d.depth_compare),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: scene_multisample(d.samples),
        fragment: Some(wgpu::FragmentState {
            module: d.module,
            entry_point: Some(d.fragment),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: HDR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn sky_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    samples: u32,
) -> wgpu::RenderPipeline {
    let module = shaders::scene_module(device, "sky.wgsl", shaders::SKY);
    overlay_pipeline(
        device,
        &OverlayDesc {
            label: "sky",
            layout,
            module: &module,
            fragment: "fs_main",
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
            // The sky sits at depth 1: only still-cleared samples pass.
            depth_compare: wgpu::CompareFunction::LessEqual,
            samples,
        },
    )
}

fn tonemap_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    output_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let module = shaders::module(device, "tonemap.wgsl", shaders::TONEMAP);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("tonemap"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("tonemap"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: output_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod layout_tests {
    use super::*;

    /// Each vertex layout's attributes tile its struct exactly: a field added to the struct
    /// without its attribute (or the reverse) fails here, not as garbage on screen.
    #[test]
    fn vertex_layouts_cover_their_structs() {
        let end = |attributes: &[wgpu::VertexAttribute]| {
            attributes
                .iter()
                .map(|a| a.offset + a.format.size())
                .max()
                .unwrap_or(0)
        };
        assert_eq!(std::mem::size_of::<GpuVertex>(), 24);
        assert_eq!(end(&VERTEX_ATTRIBUTES), 24);
        assert_eq!(std::mem::size_of::<DeformVertex>(), 48);
        assert_eq!(end(&DEFORM_ATTRIBUTES), 48);
        assert_eq!(std::mem::size_of::<SkinVertex>(), 128);
        assert_eq!(end(&SKIN_ATTRIBUTES), 128);
        assert_eq!(
            end(&INSTANCE_ATTRIBUTES) as usize,
            std::mem::size_of::<GpuInstance>()
        );
    }
}
