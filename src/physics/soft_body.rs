//! Soft body from an exported triangle mesh: weld, surface, diagonal and volume springs.

use glam::{DVec3, Vec3};

use super::params::{finite, positive};
use super::{DegenerateReason, ParticleId, PhysicsError, SpringKind, SpringKindParams, SpringMesh};

/// Plain data describing how to turn a triangle mesh into a soft body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoftBodyDesc {
    /// Mass of each welded surface particle in kg.
    pub particle_mass: f32,
    /// Mass of the added centre particle in kg.
    pub centre_mass: f32,
    /// Springs along triangle edges.
    pub surface: SpringKindParams,
    /// Extra springs across pairs of nearly coplanar triangles (the quad's other diagonal).
    pub diagonal: SpringKindParams,
    /// Springs from each surface particle to the centre.
    pub volume: SpringKindParams,
    /// A diagonal is added across an edge only when the cosine of the angle between the two
    /// triangles' normals is at least this (0.5 = at most 60 degrees apart). Needs consistent winding.
    pub crease_cos: f32,
    /// Vertices closer than this (per axis, quantised to a grid of this pitch) are welded; 0 welds only
    /// bit-identical positions (`-0.0` equals `0.0`).
    pub weld_epsilon: f32,
    /// Uniform scale applied to the positions before anything else, so rest lengths are the scaled ones.
    pub scale: f32,
    /// Translation applied after scaling.
    pub translation: Vec3,
}

impl Default for SoftBodyDesc {
    fn default() -> Self {
        Self {
            particle_mass: 0.1,
            centre_mass: 0.1,
            surface: SpringKindParams::new(400.0, 1.0),
            diagonal: SpringKindParams::new(400.0, 1.0),
            volume: SpringKindParams::new(200.0, 1.0),
            crease_cos: 0.5,
            weld_epsilon: 0.0,
            scale: 1.0,
            translation: Vec3::ZERO,
        }
    }
}

/// A soft body: its spring mesh plus what a renderer needs to draw the original mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct SoftBody {
    /// Particles and springs (surface particles first, the centre last).
    pub mesh: SpringMesh,
    /// For each input vertex, the welded particle that moves it.
    pub vertex_to_particle: Vec<u32>,
    /// The input triangles in welded particle indices.
    pub triangles: Vec<[u32; 3]>,
    /// The centre particle.
    pub centre: ParticleId,
    /// Kind of the edge springs.
    pub surface_kind: SpringKind,
    /// Kind of the diagonal springs.
    pub diagonal_kind: SpringKind,
    /// Kind of the volume springs.
    pub volume_kind: SpringKind,
}

/// Builds a soft body from positions and triangle indices as a modelling package exports them.
///
/// Steps: validate the input, weld vertices sharing a position (deterministically, by sorting),
/// reject degenerate and duplicate triangles, add a surface spring per unique edge, a diagonal spring
/// across each pair of nearly flat triangles sharing an edge (unless their free vertices are already
/// joined), and a volume spring from every surface particle to an added centre particle.
pub fn build_soft_body(
    positions: &[Vec3],
    indices: &[u32],
    desc: &SoftBodyDesc,
) -> Result<SoftBody, PhysicsError> {
    positive("particle_mass", desc.particle_mass)?;
    positive("centre_mass", desc.centre_mass)?;
    positive("scale", desc.scale)?;
    finite("crease_cos", desc.crease_cos)?;
    super::params::non_negative("weld_epsilon", desc.weld_epsilon)?;
    for c in desc.translation.to_array() {
        finite("translation", c)?;
    }
    if positions.is_empty() || indices.is_empty() {
        return Err(PhysicsError::EmptyMesh {
            vertices: positions.len(),
            indices: indices.len(),
        });
    }
    if !indices.len().is_multiple_of(3) {
        return Err(PhysicsError::IndexCountNotMultipleOf3 {
            count: indices.len(),
        });
    }
    if let Some((i, &index)) = indices
        .iter()
        .enumerate()
        .find(|(_, &x)| x as usize >= positions.len())
    {
        return Err(PhysicsError::IndexOutOfRange {
            triangle: i / 3,
            index,
            vertex_count: positions.len(),
        });
    }
    if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
        return Err(PhysicsError::NonFiniteVertex { vertex });
    }
    if u32::try_from(positions.len()).is_err() {
        return Err(PhysicsError::TooManyParticles);
    }
    let placed: Vec<Vec3> = positions
        .iter()
        .map(|&p| p * desc.scale + desc.translation)
        .collect();
    if let Some(vertex) = placed.iter().position(|p| !p.is_finite()) {
        return Err(PhysicsError::NonFiniteVertex { vertex });
    }

    let (vertex_to_particle, particle_pos, unused) = weld(&placed, indices, desc.weld_epsilon);
    let triangles = welded_triangles(indices, &vertex_to_particle, &particle_pos)?;
    if let Some(vertex) = unused {
        return Err(PhysicsError::UnusedVertex { vertex });
    }

    let mut mesh = SpringMesh::new();
    let surface_kind = mesh.add_kind(desc.surface)?;
    let diagonal_kind = mesh.add_kind(desc.diagonal)?;
    let volume_kind = mesh.add_kind(desc.volume)?;
    for &p in &particle_pos {
        mesh.add_particle(p, desc.particle_mass)?;
    }

    let (edges, diagonals) = edges_and_diagonals(&triangles, &particle_pos, desc.crease_cos);
    for &(a, b) in &edges {
        mesh.add_spring(ParticleId(a), ParticleId(b), surface_kind)?;
    }
    for &(a, b) in &diagonals {
        mesh.add_spring(ParticleId(a), ParticleId(b), diagonal_kind)?;
    }

    // The centre is the plain average of the welded vertices, summed in particle order in f64.
    let sum = particle_pos
        .iter()
        .fold(DVec3::ZERO, |s, p| s + p.as_dvec3());
    let centre_pos = (sum / particle_pos.len() as f64).as_vec3();
    let centre = mesh.add_particle(centre_pos, desc.centre_mass)?;
    for i in 0..particle_pos.len() as u32 {
        mesh.add_spring(centre, ParticleId(i), volume_kind)?;
    }

    Ok(SoftBody {
        mesh,
        vertex_to_particle,
        triangles,
        centre,
        surface_kind,
        diagonal_kind,
        volume_kind,
    })
}

/// Grid key of a position: exact bit patterns, or cells of `eps`.
fn weld_key(p: Vec3, eps: f32) -> [i64; 3] {
    p.to_array().map(|c| {
        if eps > 0.0 {
            (f64::from(c) / f64::from(eps)).round() as i64
        } else {
            // Adding 0.0 turns -0.0 into +0.0 so both weld.
            i64::from((c + 0.0).to_bits())
        }
    })
}

/// Welds input vertices with equal keys. Particles are numbered in order of each group's smallest
/// input vertex, so the result does not depend on anything but the input order. Also returns the
/// first vertex whose group no triangle uses.
fn weld(placed: &[Vec3], indices: &[u32], eps: f32) -> (Vec<u32>, Vec<Vec3>, Option<usize>) {
    let mut keyed: Vec<([i64; 3], u32)> = placed
        .iter()
        .enumerate()
        .map(|(i, &p)| (weld_key(p, eps), i as u32))
        .collect();
    keyed.sort_unstable();
    // Representative (smallest input index) of each vertex's group.
    let mut rep = vec![0u32; placed.len()];
    let mut start = 0;
    while start < keyed.len() {
        let mut end = start + 1;
        while end < keyed.len() && keyed[end].0 == keyed[start].0 {
            end += 1;
        }
        let first = keyed[start].1;
        for &(_, v) in &keyed[start..end] {
            rep[v as usize] = first;
        }
        start = end;
    }
    let mut used = vec![false; placed.len()];
    for &i in indices {
        used[rep[i as usize] as usize] = true;
    }
    let mut particle_of_rep = vec![u32::MAX; placed.len()];
    let mut particle_pos = Vec::new();
    let mut unused = None;
    for v in 0..placed.len() {
        if rep[v] as usize == v {
            if !used[v] && unused.is_none() {
                unused = Some(v);
            }
            particle_of_rep[v] = particle_pos.len() as u32;
            particle_pos.push(placed[v]);
        }
    }
    let map = rep.iter().map(|&r| particle_of_rep[r as usize]).collect();
    (map, particle_pos, unused)
}

/// Maps triangles to welded particles and rejects degenerate and duplicate ones.
fn welded_triangles(
    indices: &[u32],
    map: &[u32],
    pos: &[Vec3],
) -> Result<Vec<[u32; 3]>, PhysicsError> {
    let mut tris = Vec::with_capacity(indices.len() / 3);
    for (t, c) in indices.chunks_exact(3).enumerate() {
        let tri = [map[c[0] as usize], map[c[1] as usize], map[c[2] as usize]];
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(PhysicsError::DegenerateTriangle {
                triangle: t,
                reason: DegenerateReason::RepeatedVertex,
            });
        }
        let [p0, p1, p2] = tri.map(|i| pos[i as usize].as_dvec3());
        let (e1, e2) = (p1 - p0, p2 - p0);
        // Relative test: sin^2 of the corner angle below 1e-12 counts as collinear.
        if e1.cross(e2).length_squared() <= 1e-12 * e1.length_squared() * e2.length_squared() {
            return Err(PhysicsError::DegenerateTriangle {
                triangle: t,
                reason: DegenerateReason::ZeroArea,
            });
        }
        tris.push(tri);
    }
    let mut sorted: Vec<([u32; 3], usize)> = tris
        .iter()
        .enumerate()
        .map(|(t, tri)| {
            let mut k = *tri;
            k.sort_unstable();
            (k, t)
        })
        .collect();
    sorted.sort_unstable();
    if let Some(w) = sorted.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(PhysicsError::DuplicateTriangle {
            first: w[0].1,
            second: w[1].1,
        });
    }
    Ok(tris)
}

/// Unique edges (sorted, `a < b`) and the diagonals across nearly flat triangle pairs.
/// Particle index pairs `(a, b)` with `a < b`.
type Pairs = Vec<(u32, u32)>;

fn edges_and_diagonals(tris: &[[u32; 3]], pos: &[Vec3], crease_cos: f32) -> (Pairs, Pairs) {
    // (lo, hi, triangle, vertex opposite the edge)
    let mut half: Vec<(u32, u32, u32, u32)> = Vec::with_capacity(tris.len() * 3);
    for (t, &[a, b, c]) in tris.iter().enumerate() {
        for (u, v, opp) in [(a, b, c), (b, c, a), (c, a, b)] {
            half.push((u.min(v), u.max(v), t as u32, opp));
        }
    }
    half.sort_unstable();
    let mut edges: Vec<(u32, u32)> = half.iter().map(|h| (h.0, h.1)).collect();
    edges.dedup();

    let normal = |t: u32| {
        let [a, b, c] = tris[t as usize].map(|i| pos[i as usize].as_dvec3());
        (b - a).cross(c - a)
    };
    let mut diagonals = Vec::new();
    let mut start = 0;
    while start < half.len() {
        let mut end = start + 1;
        while end < half.len() && (half[end].0, half[end].1) == (half[start].0, half[start].1) {
            end += 1;
        }
        // Only manifold edges (exactly two triangles) get a diagonal.
        if end - start == 2 {
            let (t1, o1) = (half[start].2, half[start].3);
            let (t2, o2) = (half[start + 1].2, half[start + 1].3);
            let pair = (o1.min(o2), o1.max(o2));
            let (n1, n2) = (normal(t1), normal(t2));
            let cos = n1.dot(n2) / (n1.length_squared() * n2.length_squared()).sqrt();
            if cos >= f64::from(crease_cos) && edges.binary_search(&pair).is_err() {
                diagonals.push(pair);
            }
        }
        start = end;
    }
    diagonals.sort_unstable();
    diagonals.dedup();
    (edges, diagonals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_quad_gets_its_other_diagonal() {
        let pos = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let idx = [0, 1, 2, 0, 2, 3];
        let body = build_soft_body(&pos, &idx, &SoftBodyDesc::default()).unwrap();
        assert_eq!(body.mesh.springs.count_of(body.surface_kind), 5);
        assert_eq!(body.mesh.springs.count_of(body.diagonal_kind), 1);
        assert_eq!(body.mesh.springs.count_of(body.volume_kind), 4);
    }

    #[test]
    fn creased_pair_gets_no_diagonal() {
        // Two triangles folded 90 degrees along the shared edge 0-1.
        let pos = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(0.5, 1.0, 0.0),
            Vec3::new(0.5, 0.0, 1.0),
        ];
        let idx = [0, 1, 2, 1, 0, 3];
        let body = build_soft_body(&pos, &idx, &SoftBodyDesc::default()).unwrap();
        assert_eq!(body.mesh.springs.count_of(body.diagonal_kind), 0);
    }

    #[test]
    fn epsilon_weld_joins_nearby_vertices() {
        let pos = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(1.0e-7, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        let idx = [0, 1, 2, 1, 4, 3];
        let desc = SoftBodyDesc {
            weld_epsilon: 1.0e-4,
            ..SoftBodyDesc::default()
        };
        let body = build_soft_body(&pos, &idx, &desc).unwrap();
        assert_eq!(body.vertex_to_particle, vec![0, 1, 2, 2, 3]);
    }
}
