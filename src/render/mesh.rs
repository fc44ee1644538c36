//! Built-in meshes, generated procedurally (the project ships no third-party assets).

use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// A vertex of a static mesh. Mirrored by `VertexIn` in `shaders/lit.wgsl`.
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

    /// A geodesic sphere of radius 1: an icosahedron subdivided `levels` times. No seams and
    /// no degenerate pole triangles, so it welds into a closed mesh for shadow volumes.
    pub fn icosphere(levels: u32) -> Self {
        let t = (1.0 + 5.0f32.sqrt()) / 2.0;
        let mut points: Vec<Vec3> = [
            (-1.0, t, 0.0),
            (1.0, t, 0.0),
            (-1.0, -t, 0.0),
            (1.0, -t, 0.0),
            (0.0, -1.0, t),
            (0.0, 1.0, t),
            (0.0, -1.0, -t),
            (0.0, 1.0, -t),
            (t, 0.0, -1.0),
            (t, 0.0, 1.0),
            (-t, 0.0, -1.0),
            (-t, 0.0, 1.0),
        ]
        .iter()
        .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
        .collect();
        let mut faces: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..levels {
            // Each edge's midpoint is made once, keyed by its sorted end indices.
            let mut midpoints: Vec<((u32, u32), u32)> = Vec::new();
            let mut midpoint = |a: u32, b: u32, points: &mut Vec<Vec3>| {
                let key = (a.min(b), a.max(b));
                if let Some(&(_, m)) = midpoints.iter().find(|(k, _)| *k == key) {
                    return m;
                }
                points.push(((points[a as usize] + points[b as usize]) * 0.5).normalize());
                let m = points.len() as u32 - 1;
                midpoints.push((key, m));
                m
            };
            let mut next = Vec::with_capacity(faces.len() * 4);
            for [a, b, c] in faces {
                let ab = midpoint(a, b, &mut points);
                let bc = midpoint(b, c, &mut points);
                let ca = midpoint(c, a, &mut points);
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            faces = next;
        }
        let mut mesh = Self::default();
        for p in points {
            mesh.push_vertex(p, p);
        }
        mesh.indices = faces.into_iter().flatten().collect();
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
        assert_outward(&MeshData::plane());
    }

    #[test]
    fn cube_has_six_faces() {
        let cube = MeshData::cube();
        assert_eq!(cube.vertices.len(), 24);
        assert_eq!(cube.indices.len(), 36);
    }
}
