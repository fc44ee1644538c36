//! Built-in meshes, generated procedurally (the project ships no third-party assets).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// A vertex of a static mesh. Mirrored by `VertexIn` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuVertex {
    /// Local position.
    pub position: [f32; 3],
    /// Local unit normal.
    pub normal: [f32; 3],
}

/// Indexed triangles (counter-clockwise seen from outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertices.
    pub vertices: Vec<GpuVertex>,
    /// Triangle indices.
    pub indices: Vec<u32>,
}

impl MeshData {
    fn push_vertex(&mut self, p: Vec3, n: Vec3) -> u32 {
        let index = self.vertices.len() as u32;
        self.vertices.push(GpuVertex {
            position: p.to_array(),
            normal: n.to_array(),
        });
        index
    }

    /// A cube of half extent 1 with flat faces (24 vertices, 12 triangles).
    pub fn cube() -> Self {
        let mut mesh = Self::default();
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                let mut n = Vec3::ZERO;
                n[axis] = sign;
                let mut u = Vec3::ZERO;
                u[(axis + 1) % 3] = 1.0;
                let v = n.cross(u);
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
                let first = mesh.vertices.len() as u32;
                for (a, b) in corners {
                    mesh.push_vertex(n + u * a + v * b, n);
                }
                mesh.indices
                    .extend([first, first + 1, first + 2, first, first + 2, first + 3]);
            }
        }
        mesh
    }

    /// A geodesic sphere of radius 1 with smooth normals (see [`crate::extract::unit_icosphere`]).
    pub fn icosphere(levels: u32) -> Self {
        let (positions, indices) = crate::extract::unit_icosphere(levels);
        let mut mesh = Self::default();
        for p in positions {
            mesh.push_vertex(p, p);
        }
        mesh.indices = indices;
        mesh
    }

    /// A capsule of radius 1 along Y: the icosphere's halves moved `core` up and down (the
    /// triangles across the equator become its side). Closed, like the sphere.
    pub fn capsule(levels: u32, core: f32) -> Self {
        let (positions, indices) = crate::extract::unit_icosphere(levels);
        let mut mesh = Self::default();
        for p in positions {
            let shift = if p.y >= 0.0 { core } else { -core };
            mesh.push_vertex(p + Vec3::Y * shift, p);
        }
        mesh.indices = indices;
        mesh
    }

    /// A square of half extent 1 in the x-z plane, facing +Y.
    pub fn plane() -> Self {
        let mut mesh = Self::default();
        for (x, z) in [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            mesh.push_vertex(Vec3::new(x, 0.0, z), Vec3::Y);
        }
        mesh.indices.extend([0, 1, 2, 0, 2, 3]);
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle's winding must agree with its vertex normals (front faces are CCW).
    fn assert_outward(mesh: &MeshData) {
        for t in mesh.indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.vertices[i as usize]);
            let pa = Vec3::from_array(a.position);
            let face = (Vec3::from_array(b.position) - pa).cross(Vec3::from_array(c.position) - pa);
            if face.length() > 1e-6 {
                assert!(
                    face.dot(Vec3::from_array(a.normal)) > 0.0,
                    "inward triangle {t:?}"
                );
            }
        }
    }

    #[test]
    fn builtin_meshes_wind_outward() {
        assert_outward(&MeshData::cube());
        assert_outward(&MeshData::icosphere(2));
        assert_outward(&MeshData::capsule(2, 1.5));
        assert_outward(&MeshData::plane());
    }

    #[test]
    fn cube_has_six_faces() {
        let cube = MeshData::cube();
        assert_eq!(cube.vertices.len(), 24);
        assert_eq!(cube.indices.len(), 36);
    }
}
