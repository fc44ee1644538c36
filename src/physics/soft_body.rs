//! Soft body from an exported triangle mesh: weld, surface, diagonal and volume springs.

use std::collections::HashMap;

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
    /// Vertices closer than this fraction of the mesh's bounding-box diagonal (per axis) are welded
    /// into one particle, so the seams and pole copies an exporter leaves (and the rounding of
    /// sin/cos or of a split face) close up. 0 welds only bit-identical positions (`-0.0` equals
    /// `0.0`). Default 1e-5 (10 um on a 1 m mesh).
    pub weld_tolerance: f32,
    /// Uniform scale applied to the positions before anything else, so rest lengths are the scaled ones.
    pub scale: f32,
    /// Translation applied after scaling.
    pub translation: Vec3,
    /// Refuse a surface that is not closed and consistently wound after welding (a soft body
    /// with a hole leaks its shape: its volume springs hold nothing there).
    pub require_closed: bool,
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
            weld_tolerance: 1e-5,
            scale: 1.0,
            translation: Vec3::ZERO,
            require_closed: false,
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
    /// Input vertices no triangle uses (after welding): they get no particle and follow the centre.
    pub unused_vertices: usize,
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
    if !(MIN_SCALE..=MAX_SCALE).contains(&desc.scale) {
        return Err(PhysicsError::InvalidParameter {
            name: "scale",
            value: desc.scale.into(),
            expected: "between 1e-6 and 1e6",
        });
    }
    finite("crease_cos", desc.crease_cos)?;
    super::params::non_negative("weld_tolerance", desc.weld_tolerance)?;
    if desc.weld_tolerance > 0.01 {
        return Err(PhysicsError::InvalidParameter {
            name: "weld_tolerance",
            value: desc.weld_tolerance.into(),
            expected: "at most 0.01 of the mesh size (more would merge real vertices)",
        });
    }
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

    let eps = weld_distance(&placed, indices, desc.weld_tolerance)?;
    let (mut vertex_to_particle, particle_pos, unused_vertices) = weld(&placed, indices, eps);
    let triangles = welded_triangles(indices, &vertex_to_particle, &particle_pos)?;
    if desc.require_closed {
        check_closed(&triangles, &particle_pos)?;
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
    for p in &mut vertex_to_particle {
        if *p == u32::MAX {
            *p = centre.0;
        }
    }

    Ok(SoftBody {
        mesh,
        vertex_to_particle,
        triangles,
        centre,
        surface_kind,
        diagonal_kind,
        volume_kind,
        unused_vertices,
    })
}

/// Smallest and largest accepted [`SoftBodyDesc::scale`].
pub const MIN_SCALE: f32 = 1e-6;
/// See [`MIN_SCALE`].
pub const MAX_SCALE: f32 = 1e6;

/// The absolute weld distance: `tolerance` times the bounding-box diagonal of the vertices the
/// triangles use. Rejects a mesh whose size is not finite, and a distance so small next to the
/// coordinates that f32 positions cannot resolve it (the grid key would saturate).
fn weld_distance(placed: &[Vec3], indices: &[u32], tolerance: f32) -> Result<f32, PhysicsError> {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for &i in indices {
        let p = placed[i as usize];
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let diagonal = (hi.as_dvec3() - lo.as_dvec3()).length();
    let largest = lo.abs().max(hi.abs()).max_element();
    if !(diagonal.is_finite() && diagonal < f64::from(f32::MAX)) {
        return Err(PhysicsError::InvalidParameter {
            name: "scale",
            value: diagonal,
            expected: "small enough that the mesh's size (and every rest length) is finite",
        });
    }
    if tolerance == 0.0 {
        return Ok(0.0);
    }
    let eps = (f64::from(tolerance) * diagonal) as f32;
    // A weld distance below the spacing of f32 values at these coordinates welds nothing useful;
    // below 2^-40 of them the grid key loses meaning.
    if !(eps > 0.0 && f64::from(largest) / f64::from(eps) < 2f64.powi(40)) {
        return Err(PhysicsError::InvalidParameter {
            name: "weld_tolerance",
            value: tolerance.into(),
            expected: "large enough to be resolved at the mesh's coordinates (weld distance > 2^-40 of the largest coordinate), or 0 for exact welding",
        });
    }
    Ok(eps)
}

/// Grid cell of a position: exact bit patterns, or cells of `eps`.
fn weld_key(p: Vec3, eps: f32) -> [i64; 3] {
    p.to_array().map(|c| {
        if eps > 0.0 {
            (f64::from(c) / f64::from(eps)).floor() as i64
        } else {
            // Adding 0.0 turns -0.0 into +0.0 so both weld.
            i64::from((c + 0.0).to_bits())
        }
    })
}

/// Welds input vertices within `eps` of each other per axis (0: equal positions only). Vertices
/// are visited in input order and join the group of the first earlier vertex in reach (searched in
/// the 27 neighbouring cells, so a seam straddling a cell border welds too), so the result depends
/// on nothing but the input. Particles are numbered in order of each group's first vertex;
/// vertices of groups no triangle uses map to `u32::MAX`. Also returns how many such vertices.
fn weld(placed: &[Vec3], indices: &[u32], eps: f32) -> (Vec<u32>, Vec<Vec3>, usize) {
    let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut rep = vec![0u32; placed.len()];
    // Exact keys have no neighbours worth searching.
    let reach = if eps > 0.0 { 1 } else { 0 };
    for (v, &p) in placed.iter().enumerate() {
        let key = weld_key(p, eps);
        let mut best = v as u32;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    let k = [key[0] + dx, key[1] + dy, key[2] + dz];
                    for &u in cells.get(&k).map_or(&[][..], Vec::as_slice) {
                        let close = (placed[u as usize] - p).abs().max_element() <= eps;
                        if close && rep[u as usize] < best {
                            best = rep[u as usize];
                        }
                    }
                }
            }
        }
        rep[v] = best;
        cells.entry(key).or_default().push(v as u32);
    }
    let mut used = vec![false; placed.len()];
    for &i in indices {
        used[rep[i as usize] as usize] = true;
    }
    let mut particle_of_rep = vec![u32::MAX; placed.len()];
    let mut particle_pos = Vec::new();
    for v in 0..placed.len() {
        if rep[v] as usize == v && used[v] {
            particle_of_rep[v] = particle_pos.len() as u32;
            particle_pos.push(placed[v]);
        }
    }
    let map: Vec<u32> = rep.iter().map(|&r| particle_of_rep[r as usize]).collect();
    let unused = map.iter().filter(|&&p| p == u32::MAX).count();
    (map, particle_pos, unused)
}

/// Every edge has exactly two triangles, which run it in opposite directions.
fn check_closed(tris: &[[u32; 3]], pos: &[Vec3]) -> Result<(), PhysicsError> {
    // (lo, hi, runs lo -> hi)
    let mut half: Vec<(u32, u32, bool)> = Vec::with_capacity(tris.len() * 3);
    for &[a, b, c] in tris {
        for (u, v) in [(a, b), (b, c), (c, a)] {
            half.push((u.min(v), u.max(v), u < v));
        }
    }
    half.sort_unstable();
    for run in half.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        if run.len() != 2 || run[0].2 == run[1].2 {
            return Err(PhysicsError::NotClosed {
                from: pos[run[0].0 as usize].to_array(),
                to: pos[run[0].1 as usize].to_array(),
                triangles: run.len(),
            });
        }
    }
    // Consistently wound and closed: the sign of the enclosed volume says which way round.
    let volume: f64 = tris
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| pos[i as usize].as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    if volume < 0.0 {
        return Err(PhysicsError::InsideOut { volume });
    }
    Ok(())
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
            weld_tolerance: 1.0e-4,
            ..SoftBodyDesc::default()
        };
        let body = build_soft_body(&pos, &idx, &desc).unwrap();
        assert_eq!(body.vertex_to_particle, vec![0, 1, 2, 2, 3]);
    }
}
