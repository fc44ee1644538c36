//! Shadow-volume meshes, built once per mesh at load and extruded in the vertex shader.
//!
//! Every triangle gets its own three vertices carrying its face normal, and every edge gets a
//! degenerate quad joining the two faces' copies of it. The shader pushes a vertex to infinity
//! (w = 0) when its face looks away from the light: light-facing triangles stay as the front
//! cap, the others become the back cap at infinity, and the quads on silhouette edges open up
//! into the volume's sides. Quads between two faces that agree stay degenerate and draw nothing.

use glam::Vec3;
use std::fmt;

/// One vertex of a volume mesh: a position and the normal of the face it belongs to.
/// Read as `VertexIn` (`shaders/common.wgsl`) by `shaders/shadow_volume.wgsl`: the same layout
/// as `GpuVertex`.
pub type VolumeVertex = super::mesh::GpuVertex;

/// How to treat a mesh whose edges are not all shared by exactly two triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sidedness {
    /// The mesh must be closed; an open edge is an error.
    Closed,
    /// An open surface (cloth, a leaf): both sides cast, so every triangle is doubled with the
    /// opposite winding, which closes every edge.
    TwoSided,
}

/// Why a volume cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ShadowMeshError {
    /// Some edges are used by one triangle, or by more than two.
    NotClosed {
        /// Edges used by one triangle only.
        open_edges: usize,
        /// Edges used by three or more triangles, or twice in the same direction.
        non_manifold_edges: usize,
        /// One offending edge, as welded vertex indices.
        example: (u32, u32),
    },
    /// The index list is malformed.
    BadIndices(String),
}

impl fmt::Display for ShadowMeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotClosed {
                open_edges,
                non_manifold_edges,
                example,
            } => write!(
                f,
                "mesh is not closed: {open_edges} open and {non_manifold_edges} non-manifold edges \
                 (e.g. vertices {} and {}); cast it as two-sided or close it",
                example.0, example.1
            ),
            Self::BadIndices(why) => write!(f, "bad index list: {why}"),
        }
    }
}

impl std::error::Error for ShadowMeshError {}

/// A volume mesh ready to upload.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ShadowVolumeMesh {
    /// Three per cap triangle.
    pub vertices: Vec<VolumeVertex>,
    /// Cap triangles first, then two triangles per edge quad.
    pub indices: Vec<u32>,
    /// Triangles of the source (doubled when two-sided).
    pub cap_triangles: usize,
    /// For each vertex, the input vertex it copies (deforming meshes refill positions from it).
    pub corner_sources: Vec<u32>,
    /// For each cap triangle, the input triangle it copies (the back sheet repeats them).
    pub cap_sources: Vec<u32>,
    /// One per edge.
    pub edge_quads: usize,
}

/// Welds equal positions so split vertices (UV or normal seams) share an index.
/// Sorting, not hashing, keeps the result deterministic.
pub fn weld_positions(positions: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
    // Adding +0.0 turns -0.0 into 0.0, so the two weld.
    let key = |p: Vec3| {
        let p = p + Vec3::ZERO;
        [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]
    };
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    order.sort_by_key(|&i| (key(positions[i as usize]), i));
    let mut remap = vec![0u32; positions.len()];
    let mut welded: Vec<Vec3> = Vec::new();
    let mut last_key = None;
    for &i in &order {
        let p = positions[i as usize] + Vec3::ZERO;
        if last_key != Some(key(p)) {
            welded.push(p);
            last_key = Some(key(p));
        }
        remap[i as usize] = welded.len() as u32 - 1;
    }
    (welded, remap)
}

/// A directed edge of triangle `tri`, from `a` to `b` (welded indices).
#[derive(Clone, Copy, Debug)]
struct HalfEdge {
    a: u32,
    b: u32,
    tri: u32,
    corner: u32,
}

impl ShadowVolumeMesh {
    /// Builds the volume mesh of indexed triangles (counter-clockwise from outside).
    /// Degenerate (zero-area) triangles are dropped: they cast nothing.
    pub fn build(
        positions: &[Vec3],
        indices: &[u32],
        sidedness: Sidedness,
    ) -> Result<Self, ShadowMeshError> {
        if !indices.len().is_multiple_of(3) {
            return Err(ShadowMeshError::BadIndices(format!(
                "{} indices is not a multiple of 3",
                indices.len()
            )));
        }
        if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(ShadowMeshError::BadIndices(format!(
                "index {bad} >= {} vertices",
                positions.len()
            )));
        }
        let (welded, remap) = weld_positions(positions);
        // One input vertex per welded position, to map volume vertices back to the input.
        let mut representative = vec![u32::MAX; welded.len()];
        for (i, &w) in remap.iter().enumerate() {
            if representative[w as usize] == u32::MAX {
                representative[w as usize] = i as u32;
            }
        }
        let mut triangles: Vec<[u32; 3]> = Vec::with_capacity(indices.len() / 3 * 2);
        let mut sources: Vec<u32> = Vec::with_capacity(indices.len() / 3 * 2);
        for (ti, t) in indices.chunks_exact(3).enumerate() {
            let tri = [t[0], t[1], t[2]].map(|i| remap[i as usize]);
            let [p0, p1, p2] = tri.map(|i| welded[i as usize]);
            if (p1 - p0).cross(p2 - p0).length_squared() > 0.0 {
                triangles.push(tri);
                sources.push(ti as u32);
            }
        }
        // The back sheet gets its own vertex numbers so its interior edges pair among
        // themselves; only the boundary then joins the two sheets.
        let sheet = welded.len() as u32;
        if sidedness == Sidedness::TwoSided {
            let back: Vec<[u32; 3]> = triangles
                .iter()
                .map(|t| [t[0] + sheet, t[2] + sheet, t[1] + sheet])
                .collect();
            triangles.extend(back);
            sources.extend_from_within(..);
        }
        let mut mesh = Self {
            cap_triangles: triangles.len(),
            cap_sources: sources,
            ..Self::default()
        };
        for tri in &triangles {
            mesh.corner_sources
                .extend(tri.map(|i| representative[(i % sheet) as usize]));
            let [p0, p1, p2] = tri.map(|i| welded[(i % sheet) as usize]);
            let normal = (p1 - p0).cross(p2 - p0).normalize();
            let base = mesh.vertices.len() as u32;
            for p in [p0, p1, p2] {
                mesh.vertices.push(VolumeVertex {
                    position: p.to_array(),
                    normal: normal.to_array(),
                });
            }
            mesh.indices.extend([base, base + 1, base + 2]);
        }
        mesh.add_edge_quads(&triangles, sheet)?;
        Ok(mesh)
    }

    /// Pairs each directed edge a->b with its twin b->a and adds the quad between them.
    /// Edges left single are paired across the two sheets of a two-sided mesh (vertex
    /// numbers modulo `sheet`), which closes its boundary; any still single are open.
    fn add_edge_quads(
        &mut self,
        triangles: &[[u32; 3]],
        sheet: u32,
    ) -> Result<(), ShadowMeshError> {
        let mut half_edges: Vec<HalfEdge> = Vec::with_capacity(triangles.len() * 3);
        for (t, tri) in triangles.iter().enumerate() {
            for corner in 0..3u32 {
                let (a, b) = (tri[corner as usize], tri[(corner as usize + 1) % 3]);
                half_edges.push(HalfEdge {
                    a,
                    b,
                    tri: t as u32,
                    corner,
                });
            }
        }
        let mut non_manifold = Vec::new();
        let single = self.pair_half_edges(half_edges, u32::MAX, &mut non_manifold);
        let open = self.pair_half_edges(single, sheet, &mut non_manifold);
        let example = open
            .first()
            .or(non_manifold.first())
            .map(|h| (h.a % sheet, h.b % sheet));
        match example {
            None => Ok(()),
            Some(example) => Err(ShadowMeshError::NotClosed {
                open_edges: open.len(),
                non_manifold_edges: non_manifold.len(),
                example,
            }),
        }
    }

    /// Adds a quad for every undirected edge (vertex numbers modulo `modulus`) used exactly
    /// once in each direction; returns the half-edges used once, and collects the rest.
    fn pair_half_edges(
        &mut self,
        mut half_edges: Vec<HalfEdge>,
        modulus: u32,
        non_manifold: &mut Vec<HalfEdge>,
    ) -> Vec<HalfEdge> {
        let key = |h: &HalfEdge| {
            let (a, b) = (h.a % modulus, h.b % modulus);
            (a.min(b), a.max(b))
        };
        half_edges.sort_by_key(|h| (key(h), h.a % modulus > h.b % modulus, h.tri));
        let mut single = Vec::new();
        let mut i = 0;
        while i < half_edges.len() {
            let mut j = i + 1;
            while j < half_edges.len() && key(&half_edges[j]) == key(&half_edges[i]) {
                j += 1;
            }
            match &half_edges[i..j] {
                [first, second] if first.a % modulus == second.b % modulus => {
                    self.push_quad(first, second)
                }
                [only] => single.push(*only),
                group => non_manifold.extend_from_slice(group),
            }
            i = j;
        }
        single
    }

    /// The quad of edge a->b of `first` (whose twin b->a is in `second`): its copies of the
    /// edge's ends are first's (a, b) and second's (b, a).
    fn push_quad(&mut self, first: &HalfEdge, second: &HalfEdge) {
        let vertex = |h: &HalfEdge, offset: u32| h.tri * 3 + (h.corner + offset) % 3;
        let (a1, b1) = (vertex(first, 0), vertex(first, 1));
        let (b2, a2) = (vertex(second, 0), vertex(second, 1));
        // Wound so that whichever face stays, the side continues the cap's orientation.
        self.indices.extend([b1, a1, a2, b1, a2, b2]);
        self.edge_quads += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::mesh::MeshData;

    fn positions(mesh: &MeshData) -> Vec<Vec3> {
        mesh.vertices
            .iter()
            .map(|v| Vec3::from_array(v.position))
            .collect()
    }

    #[test]
    fn closed_cube_has_every_edge_shared_by_two_faces() {
        let cube = MeshData::cube();
        let volume = ShadowVolumeMesh::build(&positions(&cube), &cube.indices, Sidedness::Closed)
            .expect("closed");
        assert_eq!(volume.cap_triangles, 12);
        assert_eq!(volume.edge_quads, 18);
        assert_eq!(volume.indices.len(), 12 * 3 + 18 * 6);
    }

    #[test]
    fn icosphere_is_closed() {
        let sphere = MeshData::icosphere(2);
        let volume =
            ShadowVolumeMesh::build(&positions(&sphere), &sphere.indices, Sidedness::Closed)
                .expect("closed");
        assert_eq!(volume.edge_quads * 2, volume.cap_triangles * 3);
    }

    #[test]
    fn open_mesh_is_reported_and_two_sided_closes_it() {
        let plane = MeshData::plane();
        let err = ShadowVolumeMesh::build(&positions(&plane), &plane.indices, Sidedness::Closed)
            .unwrap_err();
        assert!(
            matches!(
                err,
                ShadowMeshError::NotClosed {
                    open_edges: 4,
                    non_manifold_edges: 0,
                    ..
                }
            ),
            "{err}"
        );
        let two_sided =
            ShadowVolumeMesh::build(&positions(&plane), &plane.indices, Sidedness::TwoSided)
                .expect("closes");
        // Two sheets of 2 triangles: each sheet's diagonal, plus 4 boundary edges joining them.
        assert_eq!(two_sided.cap_triangles, 4);
        assert_eq!(two_sided.edge_quads, 6);
        assert_eq!(two_sided.cap_sources, vec![0, 1, 0, 1]);
        assert_eq!(&two_sided.corner_sources[..3], &plane.indices[..3]);
        assert_eq!(two_sided.edge_quads * 2, two_sided.cap_triangles * 3);
    }

    #[test]
    fn bad_indices_are_errors() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(ShadowVolumeMesh::build(&p, &[0, 1], Sidedness::Closed).is_err());
        assert!(ShadowVolumeMesh::build(&p, &[0, 1, 7], Sidedness::Closed).is_err());
    }

    #[test]
    fn welding_merges_split_vertices_and_signed_zero() {
        let p = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(-0.0, 1.0, 0.0), Vec3::X];
        let (welded, remap) = weld_positions(&p);
        assert_eq!(welded.len(), 2);
        assert_eq!(remap[0], remap[1]);
    }
}
