//! Procedural shapes shared by the physics builders and the renderer (the project ships no
//! third-party meshes): positions and counter-clockwise triangle indices.

use glam::Vec3;

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shape {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Three indices per triangle, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// A geodesic sphere of radius 1: an icosahedron subdivided `levels` times. No seams and no
/// degenerate pole triangles, so it welds into a closed mesh.
pub fn icosphere(levels: u32) -> Shape {
    let t = (1.0 + 5.0f32.sqrt()) / 2.0;
    let corners = [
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
    ];
    let mut points: Vec<Vec3> = corners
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
    Shape {
        positions: points,
        indices: faces.into_iter().flatten().collect(),
    }
}

/// The unit box every box is placed from (by [`crate::scene::BoxDesc::world_from_local`]): 8
/// corners at ±1 and 12 triangles wound counter-clockwise seen from outside. The renderer's
/// cube has the same extent with split faces for flat normals.
pub fn unit_box() -> (Vec<Vec3>, Vec<u32>) {
    let corners = (0..8u32)
        .map(|i| {
            Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) * 2.0 - 1.0
        })
        .collect();
    #[rustfmt::skip]
    let indices = vec![
        0, 2, 1, 1, 2, 3, // z = -1
        4, 5, 6, 5, 7, 6, // z = +1
        0, 1, 4, 1, 5, 4, // y = -1
        2, 6, 3, 3, 6, 7, // y = +1
        0, 4, 2, 2, 4, 6, // x = -1
        1, 3, 5, 3, 7, 5, // x = +1
    ];
    (corners, indices)
}

/// A cube of half extent 1 whose faces are `n` x `n` grids, exported the way a modelling
/// package does: each face has its own vertices, so edges are split and need welding.
pub fn cube_grid(n: u32) -> Shape {
    let n = n.max(1);
    let mut shape = Shape::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut normal = Vec3::ZERO;
            normal[axis] = sign;
            let mut u = Vec3::ZERO;
            u[(axis + 1) % 3] = 1.0;
            let v = normal.cross(u);
            let first = shape.positions.len() as u32;
            for j in 0..=n {
                for i in 0..=n {
                    let (a, b) = (
                        2.0 * i as f32 / n as f32 - 1.0,
                        2.0 * j as f32 / n as f32 - 1.0,
                    );
                    shape.positions.push(normal + u * a + v * b);
                }
            }
            let row = n + 1;
            for j in 0..n {
                for i in 0..n {
                    let k = first + j * row + i;
                    shape
                        .indices
                        .extend([k, k + 1, k + row + 1, k, k + row + 1, k + row]);
                }
            }
        }
    }
    shape
}

/// A UV sphere of radius 1 as modelling packages export it: `segments` columns and `rings` rows
/// of vertices with the seam column duplicated and a full row of copies at each pole, positions
/// from f64 sine and cosine (so seam and pole copies differ by rounding). `build_soft_body` welds it.
pub fn uv_sphere(segments: u32, rings: u32) -> Shape {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut positions = Vec::with_capacity(((rings + 1) * (segments + 1)) as usize);
    for r in 0..=rings {
        let theta = std::f64::consts::PI * f64::from(r) / f64::from(rings);
        for s in 0..=segments {
            let phi = std::f64::consts::TAU * f64::from(s) / f64::from(segments);
            // libm's, so native and wasm builds make the same mesh.
            let (st, ct, sp, cp) = (
                libm::sin(theta),
                libm::cos(theta),
                libm::sin(phi),
                libm::cos(phi),
            );
            positions.push(Vec3::new((st * cp) as f32, ct as f32, (st * sp) as f32));
        }
    }
    let id = |r: u32, s: u32| r * (segments + 1) + s;
    let mut indices = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            // Counter-clockwise seen from outside; the pole rows get one triangle per quad.
            if r > 0 {
                indices.extend([id(r, s), id(r, s + 1), id(r + 1, s)]);
            }
            if r + 1 < rings {
                indices.extend([id(r, s + 1), id(r + 1, s + 1), id(r + 1, s)]);
            }
        }
    }
    Shape { positions, indices }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outward(shape: &Shape) -> bool {
        shape.indices.chunks(3).all(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| shape.positions[i as usize]);
            (b - a).cross(c - a).dot(a + b + c) > 0.0
        })
    }

    #[test]
    fn shapes_wind_outward() {
        assert!(outward(&icosphere(2)));
        assert!(outward(&cube_grid(3)));
        assert!(outward(&uv_sphere(24, 12)));
    }

    #[test]
    fn counts_follow_the_subdivision() {
        assert_eq!(icosphere(2).indices.len(), 20 * 16 * 3);
        assert_eq!(cube_grid(2).positions.len(), 6 * 9);
        // Pole rows get one triangle per quad.
        assert_eq!(uv_sphere(24, 12).indices.len(), 24 * (2 * 12 - 2) * 3);
    }
}
