//! Vertex normals on the CPU (seed, Appendix B), for meshes rebuilt every frame.
//!
//! - [`VertexAdjacency`] is computed once per mesh: for every vertex, the triangles using it.
//!   With it, [`corner_normals`] runs in linear time: each triangle corner averages the
//!   area-weighted normals of the triangles around its vertex that are within the crease
//!   angle of its own triangle, so cubes keep sharp edges while spheres come out smooth.
//! - [`grid_normals`] needs no adjacency at all: a grid's neighbours follow from (i, j).

use glam::Vec3;

/// Triangles around each vertex, as a compressed list (offsets + one flat array).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexAdjacency {
    offsets: Vec<u32>,
    triangles: Vec<u32>,
}

impl VertexAdjacency {
    /// Builds the adjacency of `triangles` over `vertex_count` vertices (indices in range).
    pub fn new(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        let mut counts = vec![0u32; vertex_count + 1];
        for t in triangles {
            for &v in t {
                counts[v as usize + 1] += 1;
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let offsets = counts.clone();
        let mut fill = counts;
        let mut list = vec![0u32; triangles.len() * 3];
        for (ti, t) in triangles.iter().enumerate() {
            for &v in t {
                list[fill[v as usize] as usize] = ti as u32;
                fill[v as usize] += 1;
            }
        }
        Self {
            offsets,
            triangles: list,
        }
    }

    /// The triangles using vertex `v`.
    pub fn around(&self, v: u32) -> &[u32] {
        let (a, b) = (
            self.offsets[v as usize] as usize,
            self.offsets[v as usize + 1] as usize,
        );
        &self.triangles[a..b]
    }
}

/// Twice-area-weighted (unnormalised) normal of a triangle.
fn face_cross(positions: &[Vec3], t: [u32; 3]) -> Vec3 {
    let [a, b, c] = t.map(|i| positions[i as usize]);
    (b - a).cross(c - a)
}

/// Per-corner normals (three per triangle, in triangle order) into `out`, which is resized
/// once and then reused. A neighbour triangle joins a corner's average when the cosine between
/// its normal and the corner's own triangle's normal is above `crease_cos` (-1 = always smooth).
/// `face_scratch` holds one normal per triangle between calls.
pub fn corner_normals(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    adjacency: &VertexAdjacency,
    crease_cos: f32,
    face_scratch: &mut Vec<Vec3>,
    out: &mut Vec<Vec3>,
) {
    face_scratch.clear();
    face_scratch.extend(triangles.iter().map(|&t| face_cross(positions, t)));
    out.clear();
    for (ti, t) in triangles.iter().enumerate() {
        let own = face_scratch[ti].normalize_or_zero();
        for &v in t {
            let mut sum = Vec3::ZERO;
            for &other in adjacency.around(v) {
                let n = face_scratch[other as usize];
                // The cross product's length is twice the area: summing it weights by area.
                if n.normalize_or_zero().dot(own) > crease_cos || other as usize == ti {
                    sum += n;
                }
            }
            out.push(sum.normalize_or(own));
        }
    }
}

/// Normals of a `width` x `height` row-major grid of points (cloth, terrain) into `out`:
/// each vertex sums the normals of the up to eight triangles of its four neighbouring cells
/// (each cell split along one diagonal, as the cloth mesh is). Orientation: u (columns) x v (rows).
pub fn grid_normals(positions: &[Vec3], width: usize, height: usize, out: &mut Vec<Vec3>) {
    out.clear();
    out.resize(width * height, Vec3::ZERO);
    if width < 2 || height < 2 || positions.len() < width * height {
        return;
    }
    let at = |i: usize, j: usize| positions[j * width + i];
    for j in 0..height - 1 {
        for i in 0..width - 1 {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            let first = (b - a).cross(c - a);
            let second = (c - a).cross(d - a);
            for (idx, n) in [
                (j * width + i, first + second),
                (j * width + i + 1, first),
                ((j + 1) * width + i + 1, first + second),
                ((j + 1) * width + i, second),
            ] {
                out[idx] += n;
            }
        }
    }
    for n in out.iter_mut() {
        *n = n.normalize_or(Vec3::Y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::mesh::MeshData;
    use crate::render::shadow_volume::weld_positions;

    fn welded(mesh: &MeshData) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let raw: Vec<Vec3> = mesh
            .vertices
            .iter()
            .map(|v| Vec3::from_array(v.position))
            .collect();
        let (positions, remap) = weld_positions(&raw);
        let tris = mesh
            .indices
            .chunks(3)
            .map(|t| [t[0], t[1], t[2]].map(|i| remap[i as usize]))
            .collect();
        (positions, tris)
    }

    #[test]
    fn cube_corners_keep_creases_but_smooth_mode_rounds_them() {
        let (positions, tris) = welded(&MeshData::cube());
        let adjacency = VertexAdjacency::new(&tris, positions.len());
        let (mut faces, mut out) = (Vec::new(), Vec::new());
        corner_normals(&positions, &tris, &adjacency, 0.5, &mut faces, &mut out);
        // With a crease at 60 degrees every corner normal is its face's axis.
        for (ti, t) in tris.iter().enumerate() {
            let face = face_cross(&positions, *t).normalize();
            for c in 0..3 {
                assert!(out[ti * 3 + c].dot(face) > 0.9999);
            }
        }
        corner_normals(&positions, &tris, &adjacency, -1.0, &mut faces, &mut out);
        // Smooth: a corner normal points out along the diagonal, about 55 degrees off each face.
        let corner = out[0];
        assert!(
            corner.x.abs() > 0.3 && corner.y.abs() > 0.3 && corner.z.abs() > 0.3,
            "{corner}"
        );
    }

    #[test]
    fn sphere_normals_point_outward() {
        let (positions, tris) = welded(&MeshData::icosphere(2));
        let adjacency = VertexAdjacency::new(&tris, positions.len());
        let (mut faces, mut out) = (Vec::new(), Vec::new());
        corner_normals(&positions, &tris, &adjacency, 0.5, &mut faces, &mut out);
        for (ti, t) in tris.iter().enumerate() {
            for (c, &v) in t.iter().enumerate() {
                assert!(out[ti * 3 + c].dot(positions[v as usize].normalize()) > 0.99);
            }
        }
    }

    #[test]
    fn area_weighting_favours_the_big_triangle() {
        // Vertex 0 shared by a big triangle facing +z and a small one tilted towards +x.
        let positions = [
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 4.0, 0.0),
            Vec3::new(0.0, -0.1, 0.1),
            Vec3::new(0.0, 0.0, 0.1),
        ];
        let tris = [[0, 1, 2], [0, 3, 4]];
        let adjacency = VertexAdjacency::new(&tris, positions.len());
        let (mut faces, mut out) = (Vec::new(), Vec::new());
        corner_normals(&positions, &tris, &adjacency, -1.0, &mut faces, &mut out);
        assert!(out[0].z > 0.99, "{}", out[0]);
    }

    #[test]
    fn flat_grid_faces_up_and_bent_grid_tilts() {
        let (w, h) = (4, 3);
        let mut positions: Vec<Vec3> = (0..h)
            .flat_map(|j| (0..w).map(move |i| Vec3::new(i as f32, 0.0, -(j as f32))))
            .collect();
        let mut out = Vec::new();
        grid_normals(&positions, w, h, &mut out);
        assert!(out.iter().all(|n| n.dot(Vec3::Y) > 0.9999));
        for p in positions.iter_mut() {
            p.y = p.x * 0.5;
        }
        grid_normals(&positions, w, h, &mut out);
        assert!(out.iter().all(|n| n.x < -0.4 && n.y > 0.8));
    }
}
