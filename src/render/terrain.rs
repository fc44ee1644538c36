//! The terrain on the GPU: a static mesh built once from the height samples the collider uses,
//! split along the same cell diagonal, so what is drawn is what bodies rest on.

use super::gpu_mesh::bind_geometry;
use super::mesh::{GpuVertex, MeshData};
use super::normals::grid_normals;
use crate::extract::HeightSamples;
use glam::Vec3;
use wgpu::util::DeviceExt;

/// Vertex and index buffers of one terrain grid.
pub struct GpuTerrain {
    /// The grid it was built from (rebuilt only when the frame brings another).
    pub grid: HeightSamples,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    /// Index count.
    pub index_count: u32,
}

/// Positions, upward normals and triangles (counter-clockwise seen from above) of a grid.
pub fn terrain_mesh(grid: &HeightSamples) -> MeshData {
    let n = grid.samples as usize;
    let positions: Vec<Vec3> = (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f32, (k / n) as f32);
            let x = grid.origin[0] + i * grid.spacing;
            let z = grid.origin[1] + j * grid.spacing;
            Vec3::new(x, grid.heights.get(k).copied().unwrap_or(0.0), z)
        })
        .collect();
    let mut normals = Vec::new();
    grid_normals(&positions, n, n, &mut normals);
    // Columns run along +x and rows along +z, so u x v points down: flip.
    let vertices = positions
        .iter()
        .zip(&normals)
        .map(|(p, nrm)| GpuVertex {
            position: p.to_array(),
            normal: (-*nrm).to_array(),
        })
        .collect();
    let mut mesh = MeshData {
        vertices,
        indices: Vec::with_capacity(6 * n.saturating_sub(1).pow(2)),
    };
    for j in 0..n.saturating_sub(1) as u32 {
        for i in 0..n.saturating_sub(1) as u32 {
            let at = |i: u32, j: u32| j * n as u32 + i;
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            // The collider's split: (a, b, d) and (b, c, d).
            mesh.indices.extend([a, d, b, b, d, c]);
        }
    }
    mesh
}

impl GpuTerrain {
    /// Uploads `grid`'s mesh.
    pub fn new(device: &wgpu::Device, grid: HeightSamples) -> Self {
        let mesh = terrain_mesh(&grid);
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("terrain vertices"),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("terrain indices"),
            contents: bytemuck::cast_slice(&mesh.indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        Self {
            grid,
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
        }
    }

    /// Binds the terrain's geometry and the instance buffer.
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>, instances: &wgpu::Buffer) {
        bind_geometry(pass, &self.vertices, &self.indices, instances);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn terrain_faces_up_and_follows_the_samples() {
        let grid = HeightSamples {
            origin: [-1.0, -1.0],
            spacing: 1.0,
            samples: 3,
            heights: vec![0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0].into(),
        };
        let mesh = terrain_mesh(&grid);
        assert_eq!(mesh.indices.len(), 4 * 6);
        assert_eq!(mesh.vertices[4].position, [0.0, 1.0, 0.0]);
        for t in mesh.indices.chunks(3) {
            let [a, b, c] =
                [t[0], t[1], t[2]].map(|i| Vec3::from(mesh.vertices[i as usize].position));
            assert!((b - a).cross(c - a).y > 0.0, "downward triangle {t:?}");
        }
        assert!(mesh.vertices.iter().all(|v| v.normal[1] > 0.0));
    }
}
