//! Skinned characters on the GPU. Every corner of a triangle carries all three corners' bind
//! positions, joints and weights, so the vertex shader skins the whole triangle and rebuilds
//! its face normal after skinning: the surface passes shade with it and the shadow-volume pass
//! extrudes with it, exactly as for soft bodies (whose corners carry their neighbours).

use super::shadow_volume::{ShadowVolumeMesh, Sidedness};
use crate::model::{ModelMesh, MAX_JOINTS};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// A corner of a skinned triangle. Mirrored by `SkinVertexIn` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct SkinVertex {
    /// The triangle's corners in the bind pose, the same order in all three of its vertices
    /// (so all three compute the same normal, bit for bit).
    pub corners: [[f32; 3]; 3],
    /// Each corner's four joint slots.
    pub joints: [[u16; 4]; 3],
    /// Each corner's four weights.
    pub weights: [[f32; 4]; 3],
    /// This vertex's colour (linear RGBA).
    pub color: [f32; 4],
    /// Which corner this vertex is (0, 1 or 2).
    pub corner: u32,
}

/// The per-character uniform. Mirrored by `Skin` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuSkin {
    /// Multiplies the vertex colours; w unused.
    pub albedo: [f32; 4],
    /// As `GpuInstance::material` (specular in y).
    pub material: [f32; 4],
    /// World-space joint matrices (unused slots are identity).
    pub joints: [[f32; 16]; MAX_JOINTS],
}

/// Buffers of one character mesh.
pub struct SkinGpu {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    uniform: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// Indices of the surface (the cap triangles).
    pub surface_indices: u32,
    /// Indices of surface plus edge quads; None when the mesh is not closed (no shadow).
    pub volume_indices: Option<u32>,
    /// The mesh it was built for (another one under the same key needs new buffers).
    pub source: (std::sync::Arc<crate::model::Model>, usize),
    /// This frame's world bounding sphere.
    pub bounds: (Vec3, f32),
}

/// A mesh's skinned corners, ready to upload.
pub struct SkinMesh {
    /// Three per cap triangle.
    pub vertices: Vec<SkinVertex>,
    /// Caps, then edge quads.
    pub indices: Vec<u32>,
    /// Indices of the caps alone.
    pub cap_indices: usize,
    /// Whether it is closed (casts a shadow volume).
    pub closed: bool,
    /// The mesh vertex each corner copies.
    pub sources: Vec<u32>,
}

/// The skinned volume mesh of `mesh`: every cap corner with its triangle's three corners.
pub fn skin_vertices_of(mesh: &ModelMesh) -> SkinMesh {
    let build = |sidedness| ShadowVolumeMesh::build(&mesh.positions, &mesh.indices, sidedness);
    let (volume, closed) = match build(Sidedness::Closed) {
        Ok(v) => (v, true),
        Err(e) => {
            log::warn!("{} casts no shadow volume: {e}", mesh.name);
            // A surface the volume builder refuses (faces shared by two touching parts,
            // say) is still drawn, as its bare triangles.
            let v = build(Sidedness::TwoSided).unwrap_or_else(|_| bare_triangles(mesh));
            (v, false)
        }
    };
    let rigid = ([0u16; 4], [1.0f32, 0.0, 0.0, 0.0]);
    let skin = |i: usize| match &mesh.skinning {
        Some(s) => (s.joints[i], s.weights[i]),
        None => rigid,
    };
    let mut vertices = Vec::with_capacity(volume.corner_sources.len());
    for (k, &source) in volume.corner_sources.iter().enumerate() {
        let cap = k / 3;
        let corners: [usize; 3] =
            std::array::from_fn(|c| volume.corner_sources[cap * 3 + c] as usize);
        let color = mesh
            .colors
            .as_ref()
            .map_or([1.0; 4], |c| c[source as usize].to_array());
        vertices.push(SkinVertex {
            corners: corners.map(|c| mesh.positions[c].to_array()),
            joints: corners.map(|c| skin(c).0),
            weights: corners.map(|c| skin(c).1),
            color,
            corner: (k % 3) as u32,
        });
    }
    SkinMesh {
        vertices,
        indices: volume.indices,
        cap_indices: volume.cap_triangles * 3,
        closed,
        sources: volume.corner_sources,
    }
}

/// The mesh's triangles alone, as cap corners: no edge quads, so no volume.
fn bare_triangles(mesh: &ModelMesh) -> ShadowVolumeMesh {
    let corner_sources: Vec<u32> = mesh.indices.clone();
    ShadowVolumeMesh {
        indices: (0..corner_sources.len() as u32).collect(),
        cap_triangles: corner_sources.len() / 3,
        cap_sources: (0..(corner_sources.len() / 3) as u32).collect(),
        corner_sources,
        ..ShadowVolumeMesh::default()
    }
}

impl SkinGpu {
    /// Builds the buffers of `model`'s mesh `mesh` and its uniform bound through `layout`.
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        model: &std::sync::Arc<crate::model::Model>,
        mesh: usize,
    ) -> Option<Self> {
        let SkinMesh {
            vertices,
            indices,
            cap_indices: caps,
            closed,
            ..
        } = skin_vertices_of(&model.joined_skinned(mesh)?);
        if vertices.is_empty() {
            return None;
        }
        let vertices_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("skinned vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("skinned indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("skin"),
            size: std::mem::size_of::<GpuSkin>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("skin"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        Some(Self {
            vertices: vertices_buffer,
            indices: indices_buffer,
            uniform,
            bind_group,
            surface_indices: caps as u32,
            volume_indices: closed.then_some(indices.len() as u32),
            source: (std::sync::Arc::clone(model), mesh),
            bounds: (Vec3::ZERO, 0.0),
        })
    }

    /// Writes this frame's joints, colour and specular.
    pub fn update(
        &mut self,
        queue: &wgpu::Queue,
        joints: &[Mat4],
        albedo: Vec3,
        specular: f32,
        bounds: (Vec3, f32),
    ) {
        let mut skin = GpuSkin {
            albedo: albedo.extend(1.0).to_array(),
            material: [0.0, specular, 0.0, 0.0],
            joints: [Mat4::IDENTITY.to_cols_array(); MAX_JOINTS],
        };
        for (slot, m) in skin.joints.iter_mut().zip(joints) {
            *slot = m.to_cols_array();
        }
        // Only the slots the skin uses: the rest are never read.
        let used = std::mem::offset_of!(GpuSkin, joints)
            + joints.len().min(MAX_JOINTS) * std::mem::size_of::<[f32; 16]>();
        queue.write_buffer(&self.uniform, 0, &bytemuck::bytes_of(&skin)[..used]);
        self.bounds = bounds;
    }

    /// Binds its vertices, indices and uniform (group 2).
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(2, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
    }
}

/// The bind group layout of the skin uniform (group 2 of the skinned pipelines).
pub fn skin_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("skin"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<GpuSkin>() as u64),
            },
            count: None,
        }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two boxes, one standing on the other: their shared face is in both, so its rim edges
    /// have four triangles and no volume builds, closed or two-sided.
    #[test]
    fn the_shaders_joint_array_holds_max_joints() {
        let source = include_str!("../../shaders/common.wgsl");
        let declared = format!("joints: array<mat4x4<f32>, {MAX_JOINTS}>");
        assert!(source.contains(&declared), "common.wgsl lacks `{declared}`");
    }

    #[test]
    fn touching_parts_are_drawn_without_a_volume() {
        const BOX: [u32; 36] = [
            0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7,
            6, 3, 0, 4, 3, 4, 7,
        ];
        let corners = |y: f32| {
            [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
                .into_iter()
                .map(move |[x, z]| Vec3::new(x, y, z))
        };
        let positions: Vec<Vec3> = [0.0, 1.0, 1.0, 2.0].into_iter().flat_map(corners).collect();
        let indices: Vec<u32> = BOX
            .iter()
            .copied()
            .chain(BOX.iter().map(|i| i + 8))
            .collect();
        let stack = ModelMesh {
            name: "stack".into(),
            normals: vec![Vec3::Y; positions.len()],
            positions,
            uvs: None,
            colors: None,
            indices,
            skinning: None,
            node: 0,
        };
        let mesh = skin_vertices_of(&stack);
        assert!(!mesh.closed);
        assert_eq!(mesh.cap_indices, 72, "all 24 triangles drawn");
        assert_eq!(mesh.vertices.len(), 72);
    }
}
