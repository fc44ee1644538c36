//! Deforming bodies on the GPU. Topology (surface triangles and shadow-volume quads) is built
//! once per body; every frame only the corner vertices are refilled from the particles.

use super::normals::{corner_normals, grid_normals, VertexAdjacency};
use super::shadow_volume::{ShadowVolumeMesh, Sidedness};
use crate::extract::ExtractedDeformable;
use crate::extract::NormalMode;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use wgpu::util::DeviceExt;

/// A corner of a deforming triangle. Mirrored by `DeformVertexIn` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct DeformVertex {
    /// This corner.
    pub position: [f32; 3],
    /// The triangle's previous corner (counter-clockwise order).
    pub prev: [f32; 3],
    /// The triangle's next corner.
    pub next: [f32; 3],
    /// Smooth mode: the normal; sphere mode: x is the concavity sign; face mode: unused.
    pub normal: [f32; 3],
}

/// GPU buffers and per-body scratch of one deforming body.
pub struct DeformGpu {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    /// Indices of the surface (all cap triangles: both sheets of a two-sided body).
    pub surface_indices: u32,
    /// Indices of surface plus edge quads, or None when the body could not get a volume.
    pub volume_indices: Option<u32>,
    corner_sources: Vec<u32>,
    cap_sources: Vec<u32>,
    front_caps: usize,
    signs: Vec<f32>,
    adjacency: VertexAdjacency,
    faces: Vec<Vec3>,
    normals: Vec<Vec3>,
    scratch: Vec<DeformVertex>,
    /// Bounding sphere of the last fill.
    pub bounds: (Vec3, f32),
    /// (cap triangles, edge quads) of the volume.
    pub volume_size: (usize, usize),
    /// The triangles it was built for: another body under the same key needs new buffers.
    pub triangles: std::sync::Arc<[[u32; 3]]>,
}

/// Möller-Trumbore: distance along `dir` (unit or not) to the triangle, if hit.
fn ray_hits(origin: Vec3, dir: Vec3, [a, b, c]: [Vec3; 3]) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let t = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then_some(t)
}

/// The seed's sign for the sphere approximation: +1 where the ray from the centre first leaves
/// the surface at this vertex (convex), -1 where it crossed the surface an odd number of times
/// before reaching it (a concave pocket, whose normal points back towards the centre).
pub fn concavity_signs(positions: &[Vec3], triangles: &[[u32; 3]], centre: Vec3) -> Vec<f32> {
    (0..positions.len() as u32)
        .map(|i| {
            let p = positions[i as usize];
            let crossings = triangles
                .iter()
                .filter(|t| !t.contains(&i))
                .filter_map(|t| ray_hits(centre, p - centre, t.map(|v| positions[v as usize])))
                .filter(|&t| t > 1e-4 && t < 1.0 - 1e-4)
                .count();
            if crossings % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        })
        .collect()
}

impl DeformGpu {
    /// Builds the body's buffers from its first frame (the rest shape).
    pub fn new(device: &wgpu::Device, body: &ExtractedDeformable, positions: &[Vec3]) -> Self {
        let flat: Vec<u32> = body.triangles.iter().flatten().copied().collect();
        let sidedness = if body.two_sided {
            Sidedness::TwoSided
        } else {
            Sidedness::Closed
        };
        let (mesh, has_volume) = match ShadowVolumeMesh::build(positions, &flat, sidedness) {
            Ok(mesh) => (mesh, true),
            Err(e) => {
                // Draw it anyway, unshadowed, and say why.
                log::warn!("deforming body {} casts no shadow: {e}", body.key);
                let fallback = ShadowVolumeMesh::build(positions, &flat, Sidedness::TwoSided)
                    .unwrap_or_default();
                (fallback, false)
            }
        };
        let surface_indices = (mesh.cap_triangles * 3) as u32;
        let volume_indices = has_volume.then_some(mesh.indices.len() as u32);
        let vertex_count = mesh.corner_sources.len();
        let vertices = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("deform vertices"),
            size: (vertex_count.max(1) * std::mem::size_of::<DeformVertex>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("deform indices"),
            contents: bytemuck::cast_slice(if mesh.indices.is_empty() {
                &[0u32; 3]
            } else {
                &mesh.indices
            }),
            usage: wgpu::BufferUsages::INDEX,
        });
        let signs = match body.normals {
            NormalMode::Sphere => concavity_signs(positions, &body.triangles, body.centre),
            _ => Vec::new(),
        };
        Self {
            vertices,
            indices,
            surface_indices,
            volume_indices,
            front_caps: body.triangles.len(),
            corner_sources: mesh.corner_sources,
            cap_sources: mesh.cap_sources,
            signs,
            adjacency: VertexAdjacency::new(&body.triangles, positions.len()),
            faces: Vec::new(),
            normals: Vec::new(),
            scratch: Vec::with_capacity(vertex_count),
            bounds: (Vec3::ZERO, 0.0),
            triangles: std::sync::Arc::clone(&body.triangles),
            volume_size: (mesh.cap_triangles, mesh.edge_quads),
        }
    }

    /// Refills the corner vertices from this frame's positions and uploads them.
    pub fn update(&mut self, queue: &wgpu::Queue, body: &ExtractedDeformable, positions: &[Vec3]) {
        if body.normals == NormalMode::Smooth {
            match body.grid {
                Some((w, h)) => grid_normals(positions, w, h, &mut self.normals),
                None => corner_normals(
                    positions,
                    &body.triangles,
                    &self.adjacency,
                    body.crease_cos,
                    &mut self.faces,
                    &mut self.normals,
                ),
            }
        }
        self.scratch.clear();
        let corners = self.corner_sources.len();
        for k in 0..corners {
            let (cap, corner) = (k / 3, k % 3);
            let source = |c: usize| positions[self.corner_sources[cap * 3 + c] as usize];
            let particle = self.corner_sources[k] as usize;
            let back = cap >= self.front_caps;
            let normal = match body.normals {
                NormalMode::Face => Vec3::ZERO,
                NormalMode::Smooth => {
                    let n = match body.grid {
                        Some(_) => self.normals[particle],
                        // Closed bodies have no back sheet: caps follow the input triangles.
                        None => self.normals[self.cap_sources[cap] as usize * 3 + corner],
                    };
                    if back {
                        -n
                    } else {
                        n
                    }
                }
                NormalMode::Sphere => {
                    Vec3::new(self.signs.get(particle).copied().unwrap_or(1.0), 0.0, 0.0)
                }
            };
            self.scratch.push(DeformVertex {
                position: source(corner).to_array(),
                prev: source((corner + 2) % 3).to_array(),
                next: source((corner + 1) % 3).to_array(),
                normal: normal.to_array(),
            });
        }
        let centroid = positions.iter().copied().sum::<Vec3>() / positions.len().max(1) as f32;
        let radius = positions
            .iter()
            .map(|p| p.distance(centroid))
            .fold(0.0, f32::max);
        self.bounds = (centroid, radius);
        queue.write_buffer(&self.vertices, 0, bytemuck::cast_slice(&self.scratch));
    }

    /// Binds this body's corners and the shared instance buffer.
    pub fn bind(&self, pass: &mut wgpu::RenderPass<'_>, instances: &wgpu::Buffer) {
        super::gpu_mesh::bind_geometry(pass, &self.vertices, &self.indices, instances);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_convex_ball_has_every_sign_positive() {
        let (positions, indices) = crate::extract::unit_icosphere(1);
        let tris: Vec<[u32; 3]> = indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        assert!(concavity_signs(&positions, &tris, Vec3::ZERO)
            .iter()
            .all(|&s| s == 1.0));
    }

    #[test]
    fn a_dented_vertex_behind_another_surface_is_negative() {
        // A ball whose vertex 0 is pushed in past the centre-side of the opposite... simpler:
        // a vertex seen from the centre through a triangle in front of it.
        let positions = [
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(1.0, -1.0, 1.0),
            Vec3::new(0.0, 1.0, 1.0),
        ];
        let tris = [[1, 2, 3]];
        let signs = concavity_signs(&positions, &tris, Vec3::ZERO);
        assert_eq!(signs[0], -1.0);
    }
}
