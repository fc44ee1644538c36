//! Reads the GPU's skinning back (native tests): every corner of a skinned mesh drawn as one
//! texel of a float target by `shaders/skin_probe.wgsl`, through the passes' own skinning code.

use super::pipelines::SKIN_BUFFER;
use super::skinned::{skin_layout, skin_vertices_of, SkinGpu};
use super::{GpuContext, RenderError};
use crate::model::Model;
use glam::{Mat4, Vec3};
use std::sync::Arc;

const SIDE: u32 = 256;

/// The GPU-skinned position of every corner of `model`'s mesh `mesh` under `joints`
/// (world-space joint matrices), with the mesh vertex each corner copies.
pub fn gpu_skinned_positions(
    ctx: &GpuContext,
    model: &Arc<Model>,
    mesh: usize,
    joints: &[Mat4],
) -> Result<Vec<(u32, Vec3)>, RenderError> {
    let device = &ctx.device;
    let source = model
        .meshes
        .get(mesh)
        .ok_or_else(|| RenderError::Readback(format!("no mesh {mesh}")))?;
    let corners = skin_vertices_of(source);
    let count = corners.vertices.len() as u32;
    if count > SIDE * SIDE {
        return Err(RenderError::Readback(format!(
            "{count} corners: at most {}",
            SIDE * SIDE
        )));
    }
    let layout = skin_layout(device);
    let mut skinned = SkinGpu::new(device, &layout, model, mesh)
        .ok_or_else(|| RenderError::Readback("the mesh has no triangles".into()))?;
    skinned.update(&ctx.queue, joints, Vec3::ONE, 0.0, (Vec3::ZERO, 1.0));
    let module =
        super::shaders::scene_module(device, "skin_probe.wgsl", super::shaders::SKIN_PROBE);
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("skin probe"),
        bind_group_layouts: &[None, None, Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("skin probe"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(SKIN_BUFFER)],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::PointList,
            ..Default::default()
        },
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: wgpu::TextureFormat::Rgba32Float,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let size = wgpu::Extent3d {
        width: SIDE,
        height: SIDE,
        depth_or_array_layers: 1,
    };
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("skin probe"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba32Float,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let row_bytes = SIDE * 16;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("skin probe readback"),
        size: u64::from(row_bytes * SIDE),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("skin probe"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        skinned.bind(&mut pass);
        pass.draw(0..count, 0..1);
    }
    encoder.copy_texture_to_buffer(
        target.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row_bytes),
                rows_per_image: Some(SIDE),
            },
        },
        size,
    );
    ctx.queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let texels: Vec<[f32; 4]> = {
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        bytemuck::cast_slice(&mapped).to_vec()
    };
    readback.unmap();
    Ok(corners
        .sources
        .iter()
        .take(count as usize)
        .zip(&texels)
        .map(|(&s, t)| (s, Vec3::new(t[0], t[1], t[2])))
        .collect())
}
