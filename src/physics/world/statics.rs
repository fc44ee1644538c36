//! Static colliders: planes, heightfield terrain and triangle meshes, each answering "where is the
//! surface nearest this point, and which way is out".

use glam::{Vec2, Vec3};

use super::desc::{
    HeightfieldDesc, Material, PlaneDesc, StaticSphereDesc, TriMeshDesc, WorldError,
};
use super::geometry::{closest_on_segment, closest_on_triangle, direction_or, triangle_normal};

/// Nearest surface point of a static collider: outward unit normal and signed distance (negative
/// inside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    /// Outward unit normal at the nearest point.
    pub normal: Vec3,
    /// Signed distance from the surface, negative when the point is inside.
    pub distance: f32,
}

/// A static collider stored in the world.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Static {
    Plane { normal: Vec3, offset: f32 },
    Sphere { centre: Vec3, radius: f32 },
    Heightfield(Heightfield),
    Mesh(TriMesh),
}

/// A static collider with its material.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StaticCollider {
    pub shape: Static,
    pub material: Material,
}

impl StaticCollider {
    pub fn plane(d: &PlaneDesc) -> Result<Self, WorldError> {
        d.material.validate()?;
        let (normal, len) = direction_or(d.normal, Vec3::ZERO);
        if len <= 0.0 || !d.offset.is_finite() || !normal.is_finite() {
            return Err(WorldError::InvalidDesc {
                what: "plane normal must be finite and non-zero, offset finite",
            });
        }
        Ok(Self {
            shape: Static::Plane {
                normal,
                offset: d.offset,
            },
            material: d.material,
        })
    }

    /// Nearest surface point to `p`, if `p` is within `reach` of the surface or inside.
    pub fn nearest(&self, p: Vec3, reach: f32) -> Option<SurfaceHit> {
        let hit = match &self.shape {
            Static::Plane { normal, offset } => SurfaceHit {
                normal: *normal,
                distance: normal.dot(p) - offset,
            },
            Static::Sphere { centre, radius } => {
                let (normal, dist) = direction_or(p - *centre, Vec3::Y);
                SurfaceHit {
                    normal,
                    distance: dist - radius,
                }
            }
            Static::Heightfield(h) => h.nearest(p, reach)?,
            Static::Mesh(m) => m.nearest(p, reach)?,
        };
        (hit.distance < reach).then_some(hit)
    }

    /// Whether a sphere can touch this collider (cheap rejection for meshes).
    pub fn may_touch(&self, centre: Vec3, radius: f32) -> bool {
        match &self.shape {
            Static::Mesh(m) => {
                let c = centre.clamp(m.min, m.max);
                (c - centre).length_squared() <= radius * radius
            }
            Static::Sphere {
                centre: c,
                radius: r,
            } => (*c - centre).length_squared() <= (r + radius) * (r + radius),
            Static::Plane { normal, offset } => normal.dot(centre) - offset <= radius,
            Static::Heightfield(_) => true,
        }
    }
}

impl StaticCollider {
    pub fn sphere(d: &StaticSphereDesc) -> Result<Self, WorldError> {
        d.material.validate()?;
        if !(d.centre.is_finite() && d.radius.is_finite() && d.radius > 0.0) {
            return Err(WorldError::InvalidDesc {
                what: "static sphere centre must be finite and radius > 0",
            });
        }
        Ok(Self {
            shape: Static::Sphere {
                centre: d.centre,
                radius: d.radius,
            },
            material: d.material,
        })
    }
}

/// Heights over a regular x-z grid (see [`HeightfieldDesc`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Heightfield {
    origin: Vec2,
    spacing: f32,
    columns: u32,
    rows: u32,
    heights: Vec<f32>,
    /// Highest sample and the smallest normal y of any cell half, for cheap rejection.
    max_height: f32,
    min_normal_y: f32,
}

impl Heightfield {
    /// Validates a description.
    pub fn new(d: &HeightfieldDesc) -> Result<Self, WorldError> {
        d.material.validate()?;
        if d.columns < 2 || d.rows < 2 {
            return Err(WorldError::InvalidDesc {
                what: "a heightfield needs at least 2 x 2 samples",
            });
        }
        if d.heights.len() != d.columns as usize * d.rows as usize {
            return Err(WorldError::InvalidDesc {
                what: "heightfield heights.len() must be columns * rows",
            });
        }
        if !(d.spacing.is_finite() && d.spacing > 0.0) {
            return Err(WorldError::invalid("spacing", d.spacing, "finite and > 0"));
        }
        if !d.origin.is_finite() || d.heights.iter().any(|h| !h.is_finite()) {
            return Err(WorldError::InvalidDesc {
                what: "heightfield origin and heights must be finite",
            });
        }
        let mut field = Self {
            origin: d.origin,
            spacing: d.spacing,
            columns: d.columns,
            rows: d.rows,
            heights: d.heights.clone(),
            max_height: d.heights.iter().fold(f32::MIN, |m, &h| m.max(h)),
            min_normal_y: 1.0,
        };
        for j in 0..d.rows - 1 {
            for i in 0..d.columns - 1 {
                // Sample both halves of the cell at their centroids.
                for (fx, fz) in [(1.0 / 3.0, 1.0 / 3.0), (2.0 / 3.0, 2.0 / 3.0)] {
                    let x = d.origin.x + (i as f32 + fx) * d.spacing;
                    let z = d.origin.y + (j as f32 + fz) * d.spacing;
                    field.min_normal_y = field.min_normal_y.min(field.height_and_normal(x, z).1.y);
                }
            }
        }
        Ok(field)
    }

    fn at(&self, i: u32, j: u32) -> f32 {
        self.heights[(j * self.columns + i) as usize]
    }

    /// Terrain height and upward unit normal under `(x, z)`. Outside the grid the border cells'
    /// planes extend.
    pub fn height_and_normal(&self, x: f32, z: f32) -> (f32, Vec3) {
        let s = self.spacing;
        let gx = (x - self.origin.x) / s;
        let gz = (z - self.origin.y) / s;
        let i = gx.floor().clamp(0.0, (self.columns - 2) as f32);
        let j = gz.floor().clamp(0.0, (self.rows - 2) as f32);
        let (fx, fz) = (gx - i, gz - j);
        let (i, j) = (i as u32, j as u32);
        let (h00, h10) = (self.at(i, j), self.at(i + 1, j));
        let (h01, h11) = (self.at(i, j + 1), self.at(i + 1, j + 1));
        // Cell split along the (1,0)-(0,1) diagonal; each half is a plane.
        let (h, dx, dz) = if fx + fz <= 1.0 {
            let (dx, dz) = (h10 - h00, h01 - h00);
            (h00 + dx * fx + dz * fz, dx, dz)
        } else {
            let (dx, dz) = (h11 - h01, h11 - h10);
            (h11 - dx * (1.0 - fx) - dz * (1.0 - fz), dx, dz)
        };
        let (n, _) = direction_or(Vec3::new(-dx, s, -dz), Vec3::Y);
        (h, n)
    }

    /// Distance between neighbouring samples (metres).
    pub fn spacing(&self) -> f32 {
        self.spacing
    }

    /// Terrain height under `(x, z)`.
    pub fn height(&self, x: f32, z: f32) -> f32 {
        self.height_and_normal(x, z).0
    }

    fn nearest(&self, p: Vec3, reach: f32) -> Option<SurfaceHit> {
        // Far above the highest sample: out of reach whatever the cell below.
        if (p.y - self.max_height) * self.min_normal_y >= reach {
            return None;
        }
        let (h, n) = self.height_and_normal(p.x, p.z);
        // Distance to the local plane along its normal.
        Some(SurfaceHit {
            normal: n,
            distance: (p.y - h) * n.y,
        })
    }
}

/// A static triangle soup with its bounding box.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TriMesh {
    pub(super) vertices: Vec<Vec3>,
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) normals: Vec<Vec3>,
    /// Unique edges `[lo, hi]`, sorted.
    edges: Vec<[u32; 2]>,
    solid_depth: f32,
    pub min: Vec3,
    pub max: Vec3,
}

impl TriMesh {
    pub fn new(d: &TriMeshDesc) -> Result<Self, WorldError> {
        d.material.validate()?;
        let n = d.vertices.len();
        if d.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return Err(WorldError::InvalidDesc {
                what: "triangle mesh index out of range",
            });
        }
        if d.vertices.iter().any(|v| !v.is_finite()) || d.triangles.is_empty() {
            return Err(WorldError::InvalidDesc {
                what: "triangle mesh needs finite vertices and at least one triangle",
            });
        }
        if !(d.solid_depth.is_finite() && d.solid_depth >= 0.0) {
            return Err(WorldError::invalid("solid_depth", d.solid_depth, ">= 0"));
        }
        let normals: Vec<Vec3> = d
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| d.vertices[i as usize]);
                triangle_normal(a, b, c)
            })
            .collect();
        let (mut min, mut max) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for &v in &d.vertices {
            min = min.min(v);
            max = max.max(v);
        }
        let edges = feature_edges(&d.triangles, &normals);
        Ok(Self {
            vertices: d.vertices.clone(),
            triangles: d.triangles.clone(),
            normals,
            edges,
            solid_depth: d.solid_depth,
            min,
            max,
        })
    }

    /// A mesh with no solid depth is a sheet: both of its sides are outside.
    pub fn two_sided(&self) -> bool {
        self.solid_depth == 0.0
    }

    /// Calls `f` with the vertices inside the sphere `(centre, r)` and points along the edges'
    /// chords inside it, `spacing` apart: a wall's corner or a table's edge can poke between a
    /// soft body's particles, which particle tests alone miss.
    pub fn feature_points(&self, centre: Vec3, r: f32, spacing: f32, mut f: impl FnMut(Vec3)) {
        let r2 = r * r;
        for &v in &self.vertices {
            if (v - centre).length_squared() <= r2 {
                f(v);
            }
        }
        for &[a, b] in &self.edges {
            let (a, b) = (self.vertices[a as usize], self.vertices[b as usize]);
            let (q, t) = closest_on_segment(centre, a, b);
            let off2 = (q - centre).length_squared();
            if off2 > r2 {
                continue;
            }
            let len = (b - a).length();
            let half = (r2 - off2).sqrt() / len.max(1e-9);
            let (t0, t1) = ((t - half).max(0.0), (t + half).min(1.0));
            let n = ((t1 - t0) * len / spacing).ceil().clamp(1.0, 256.0) as u32;
            for s in 1..n {
                f(a + (b - a) * (t0 + (t1 - t0) * s as f32 / n as f32));
            }
        }
    }

    /// Nearest triangle point (faces, edges and vertices): outside when in front of that triangle.
    fn nearest(&self, p: Vec3, reach: f32) -> Option<SurfaceHit> {
        let mut best: Option<(f32, SurfaceHit)> = None;
        let limit = reach.max(self.solid_depth);
        let pad = Vec3::splat(limit);
        if p.cmplt(self.min - pad).any() || p.cmpgt(self.max + pad).any() {
            return None;
        }
        for (t, &n) in self.triangles.iter().zip(&self.normals) {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            // Beyond the plane's reach on either side, no point of the triangle is nearer.
            let s = n.dot(p - a);
            if s * s > limit * limit || best.is_some_and(|(b2, _)| s * s >= b2) {
                continue;
            }
            let (q, _) = closest_on_triangle(p, a, b, c);
            let d = p - q;
            let d2 = d.dot(d);
            if d2 > limit * limit || best.is_some_and(|(b2, _)| d2 >= b2) {
                continue;
            }
            let inside = n.dot(p - a) < 0.0;
            let (dir, dist) = direction_or(d, -n);
            let hit = if inside && self.two_sided() {
                SurfaceHit {
                    normal: if dist > 0.0 { dir } else { -n },
                    distance: dist,
                }
            } else if inside {
                if dist > self.solid_depth {
                    continue;
                }
                SurfaceHit {
                    normal: -dir,
                    distance: -dist,
                }
            } else {
                SurfaceHit {
                    normal: if dist > 0.0 { dir } else { n },
                    distance: dist,
                }
            };
            best = Some((d2, hit));
        }
        best.map(|(_, h)| h)
    }
}

/// Unique edges `[lo, hi]`, sorted, where the surface bends or ends: an edge between two
/// coplanar triangles (a box face's diagonal) is no feature a soft body can catch on.
fn feature_edges(triangles: &[[u32; 3]], normals: &[Vec3]) -> Vec<[u32; 2]> {
    let mut edges: Vec<([u32; 2], u32)> = triangles
        .iter()
        .enumerate()
        .flat_map(|(t, &[a, b, c])| [([a, b], t), ([b, c], t), ([c, a], t)])
        .map(|([a, b], t)| ([a.min(b), a.max(b)], t as u32))
        .collect();
    edges.sort_unstable();
    let mut out: Vec<[u32; 2]> = Vec::new();
    for run in edges.chunk_by(|x, y| x.0 == y.0) {
        let first = normals[run[0].1 as usize];
        let flat = run.len() == 2 && first.dot(normals[run[1].1 as usize]) > 0.9999;
        if !flat {
            out.push(run[0].0);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sloped_heightfield_height_and_normal() {
        let d = HeightfieldDesc {
            origin: Vec2::ZERO,
            spacing: 1.0,
            columns: 3,
            rows: 3,
            heights: vec![0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0],
            material: Material::DEFAULT,
        };
        let h = Heightfield::new(&d).unwrap();
        let (y, n) = h.height_and_normal(0.5, 0.25);
        assert!((y - 0.5).abs() < 1e-6);
        let s = 0.5f32.sqrt();
        assert!((n - Vec3::new(-s, s, 0.0)).length() < 1e-6);
        assert!((h.height(1.75, 1.5) - 1.75).abs() < 1e-6);
    }
}
