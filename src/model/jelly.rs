//! The project's own jelly model: a blob creature (a gumdrop with two eye bumps) on a geodesic
//! sphere, exported the way modelling tools export a mesh with a UV unwrap: two UV islands
//! (front and back), whose shared border vertices are split into a copy per island, so the
//! soft-body builder has seams to weld. `wobble assets` writes it to [`JELLY_PATH`].
//!
//! (A latitude-longitude sphere was tried first: its poles' fans of thin triangles and crowded
//! rings gained energy without bound under the player's capsule; see the README.)

use super::glb::BufferBuilder;
use crate::scene::shapes::icosphere;
use glam::{Vec2, Vec3};
use serde_json::json;
use std::collections::HashMap;
use std::f32::consts::PI;

/// Where the generated jelly lives in the repository.
pub const JELLY_PATH: &str = "assets/models/jelly.glb";
/// Subdivisions of the icosahedron.
const LEVELS: u32 = 2;
/// Distinct points once the seam copies are welded: the geodesic sphere's vertices.
pub const JELLY_WELDED_POINTS: usize = 10 * 4usize.pow(LEVELS) + 2;

/// The blob's surface point in unit direction `dir` (the eyes look along +z): about 1 m wide
/// and 0.9 m tall.
fn surface(dir: Vec3) -> Vec3 {
    // A gumdrop: a flatter bottom and a fuller top.
    let y = if dir.y < 0.0 {
        0.7 * dir.y
    } else {
        1.1 * dir.y
    };
    let mut p = Vec3::new(0.5 * dir.x, 0.42 * y, 0.5 * dir.z);
    for side in [-0.38f32, 0.38] {
        let eye = Vec3::new(
            libm::sinf(1.0) * libm::sinf(side),
            libm::cosf(1.0),
            libm::sinf(1.0) * libm::cosf(side),
        );
        let angle = libm::acosf(dir.dot(eye).clamp(-1.0, 1.0));
        p += dir * 0.1 * libm::expf(-(angle * angle) / (2.0 * 0.16 * 0.16));
    }
    p
}

/// Positions, normals, UVs and indices, split along the border of the two UV islands.
fn split_mesh() -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec2>, Vec<u32>) {
    let sphere = icosphere(LEVELS);
    let placed: Vec<Vec3> = sphere.positions.iter().map(|&d| surface(d)).collect();
    // Smooth normals on the welded surface; both copies of a seam vertex share them.
    let mut smooth = vec![Vec3::ZERO; placed.len()];
    for t in sphere.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| placed[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            smooth[i as usize] += n;
        }
    }
    let (mut pos, mut nor, mut uv, mut indices) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut copies: HashMap<(u32, bool), u32> = HashMap::new();
    for t in sphere.indices.chunks_exact(3) {
        let centroid: Vec3 = t.iter().map(|&i| sphere.positions[i as usize]).sum();
        let front = centroid.z >= 0.0;
        for &i in t {
            let next = pos.len() as u32;
            let index = *copies.entry((i, front)).or_insert(next);
            if index == next {
                let p = placed[i as usize];
                pos.push(p);
                nor.push(smooth[i as usize].normalize_or_zero());
                // Each island projected on its own half of the texture.
                let u =
                    0.25 * (if front { p.x } else { -p.x }) / 0.6 + if front { 0.25 } else { 0.75 };
                uv.push(Vec2::new(
                    u.clamp(0.0, 1.0),
                    (0.5 - p.y / PI).clamp(0.0, 1.0),
                ));
            }
            indices.push(index);
        }
    }
    (pos, nor, uv, indices)
}

/// The jelly as `.glb` bytes (the same bytes every run).
pub fn jelly_glb() -> Vec<u8> {
    let (pos, nor, uv, indices) = split_mesh();
    let mut buf = BufferBuilder::default();
    let flat3 = |v: &[Vec3]| -> Vec<f32> { v.iter().flat_map(|p| p.to_array()).collect() };
    let uvs: Vec<f32> = uv.iter().flat_map(|p| p.to_array()).collect();
    let attributes = json!({
        "POSITION": buf.floats(&flat3(&pos), "VEC3", true, true),
        "NORMAL": buf.floats(&flat3(&nor), "VEC3", true, false),
        "TEXCOORD_0": buf.floats(&uvs, "VEC2", true, false),
    });
    let indices = buf.indices(&indices);
    let doc = json!({
        "asset": { "version": "2.0", "generator": "wobble jelly generator (src/model/jelly.rs)" },
        "scene": 0,
        "scenes": [{ "name": "jelly", "nodes": [0] }],
        "nodes": [{ "name": "blob", "mesh": 0 }],
        "meshes": [{ "name": "blob", "primitives": [{ "attributes": attributes, "indices": indices, "mode": 4 }] }],
    });
    buf.finish(doc)
}
