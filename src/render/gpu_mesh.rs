//! The built-in meshes on the GPU: surfaces for the lit passes, volumes for the stencil pass.

use super::mesh::{GpuVertex, MeshData};
use super::shadow_volume::{ShadowVolumeMesh, Sidedness};
use crate::extract::{ExtractedInstance, MeshKind, CAPSULE_CORE};
use glam::Vec3;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// How many built-in meshes there are.
pub const MESH_SLOTS: usize = 4;

/// Subdivisions of the icosphere: 1280 triangles, smooth at game sizes.
const SPHERE_LEVELS: u32 = 3;

/// Vertex and index buffers of all built-in meshes, and each one's index range.
pub struct GpuMeshes {
    surface_vertices: wgpu::Buffer,
    surface_indices: wgpu::Buffer,
    /// Index range of each mesh's surface.
    pub surface_ranges: [Range<u32>; MESH_SLOTS],
    volume_vertices: wgpu::Buffer,
    volume_indices: wgpu::Buffer,
    /// Index range of each mesh's shadow volume; None for meshes that never cast (the ground).
    pub volume_ranges: [Option<Range<u32>>; MESH_SLOTS],
    /// (cap triangles, edge quads) of each volume.
    pub volume_sizes: [(usize, usize); MESH_SLOTS],
}

/// Appends `mesh` to `all`, returning its index range.
fn append(all: &mut MeshData, vertices: &[GpuVertex], indices: &[u32]) -> Range<u32> {
    let base = all.vertices.len() as u32;
    let start = all.indices.len() as u32;
    all.indices.extend(indices.iter().map(|i| i + base));
    all.vertices.extend_from_slice(vertices);
    start..all.indices.len() as u32
}

fn buffer(
    device: &wgpu::Device,
    label: &str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage,
    })
}

impl GpuMeshes {
    /// The slot of each mesh kind, in draw order.
    pub fn slot(kind: MeshKind) -> usize {
        match kind {
            MeshKind::Plane => 0,
            MeshKind::Cube => 1,
            MeshKind::Sphere => 2,
            MeshKind::Capsule => 3,
        }
    }

    /// World-space bounding sphere of an instance (centre, radius).
    pub fn bounding_sphere(instance: &ExtractedInstance) -> (Vec3, f32) {
        let m = instance.world_from_local;
        let scale = m
            .x_axis
            .truncate()
            .length()
            .max(m.y_axis.truncate().length())
            .max(m.z_axis.truncate().length());
        let local_radius = match instance.mesh {
            MeshKind::Cube => 3.0f32.sqrt(),
            MeshKind::Sphere => 1.0,
            MeshKind::Plane => 2.0f32.sqrt(),
            MeshKind::Capsule => CAPSULE_CORE + 1.0,
        };
        (m.w_axis.truncate(), scale * local_radius)
    }

    /// Generates and uploads every mesh and its volume.
    pub fn new(device: &wgpu::Device) -> Self {
        let meshes = [
            MeshData::plane(),
            MeshData::cube(),
            MeshData::icosphere(SPHERE_LEVELS),
            MeshData::capsule(SPHERE_LEVELS, CAPSULE_CORE),
        ];
        let mut surfaces = MeshData::default();
        let mut volumes = MeshData::default();
        let mut surface_ranges: [Range<u32>; MESH_SLOTS] = Default::default();
        let mut volume_ranges: [Option<Range<u32>>; MESH_SLOTS] = Default::default();
        let mut volume_sizes = [(0, 0); MESH_SLOTS];
        for (slot, mesh) in meshes.iter().enumerate() {
            surface_ranges[slot] = append(&mut surfaces, &mesh.vertices, &mesh.indices);
            let positions: Vec<Vec3> = mesh
                .vertices
                .iter()
                .map(|v| Vec3::from_array(v.position))
                .collect();
            // The ground plane is open and never casts; the closed meshes do.
            if let Ok(volume) =
                ShadowVolumeMesh::build(&positions, &mesh.indices, Sidedness::Closed)
            {
                volume_ranges[slot] = Some(append(&mut volumes, &volume.vertices, &volume.indices));
                volume_sizes[slot] = (volume.cap_triangles, volume.edge_quads);
            }
        }
        let vertex = wgpu::BufferUsages::VERTEX;
        let index = wgpu::BufferUsages::INDEX;
        Self {
            surface_vertices: buffer(
                device,
                "surface vertices",
                bytemuck::cast_slice(&surfaces.vertices),
                vertex,
            ),
            surface_indices: buffer(
                device,
                "surface indices",
                bytemuck::cast_slice(&surfaces.indices),
                index,
            ),
            surface_ranges,
            volume_vertices: buffer(
                device,
                "volume vertices",
                bytemuck::cast_slice(&volumes.vertices),
                vertex,
            ),
            volume_indices: buffer(
                device,
                "volume indices",
                bytemuck::cast_slice(&volumes.indices),
                index,
            ),
            volume_ranges,
            volume_sizes,
        }
    }

    /// Binds surface geometry and the instance buffer.
    pub fn bind_surfaces(&self, pass: &mut wgpu::RenderPass<'_>, instances: &wgpu::Buffer) {
        bind_geometry(
            pass,
            &self.surface_vertices,
            &self.surface_indices,
            instances,
        );
    }

    /// Binds volume geometry and the instance buffer.
    pub fn bind_volumes(&self, pass: &mut wgpu::RenderPass<'_>, instances: &wgpu::Buffer) {
        bind_geometry(pass, &self.volume_vertices, &self.volume_indices, instances);
    }
}

/// Every scene pipeline reads vertices at slot 0, instances at slot 1 and 32-bit indices.
pub(super) fn bind_geometry(
    pass: &mut wgpu::RenderPass<'_>,
    vertices: &wgpu::Buffer,
    indices: &wgpu::Buffer,
    instances: &wgpu::Buffer,
) {
    pass.set_vertex_buffer(0, vertices.slice(..));
    pass.set_vertex_buffer(1, instances.slice(..));
    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
}
