//! Dropping more of the game's jelly cubes into a square area in layers: the pile scene's
//! "drop jellies" button and the pile lab (`wobble pile`) both make their heaps this way.

use glam::{Quat, Vec2, Vec3};

use super::bodies::{add_jelly_with, Deformable};
use crate::physics::world::{World, WorldError};
use crate::scene::{JellyDesc, JellyMaterialDesc, JellyShape, NormalMode};

/// Edge of the dropped jelly cube, metres.
pub const CUBE_SIZE: f32 = 0.5;
/// Spring stiffness of the dropped jellies (the game's recipe), N/m.
pub const CUBE_STIFFNESS: f32 = 1500.0;
/// Distance between drop positions in a layer, metres.
const PITCH: f32 = 0.75;
/// Height between layers, metres.
const LAYER: f32 = 0.72;

/// `count` jellies for drop number `first..first + count`: layers of a square grid `PITCH` apart
/// that fits a square of half width `half_width` around `centre` (x, z), the first layer `base`
/// metres up, each cube shifted and coloured by a fixed pseudo-random sequence so the heap does
/// not stack in columns.
pub fn jelly_drops(
    count: u32,
    first: u32,
    (centre, half_width): (Vec2, f32),
    base: f32,
) -> Vec<JellyDesc> {
    let side = (((2.0 * half_width - CUBE_SIZE) / PITCH) as u32).max(1);
    let per_layer = side * side;
    let start = -0.5 * PITCH * (side - 1) as f32;
    (first..first + count)
        .map(|k| {
            let mut r = Jitter(k.wrapping_mul(2_654_435_761).wrapping_add(12_345));
            let (layer, cell) = ((k - first) / per_layer, (k - first) % per_layer);
            let x = centre.x + start + PITCH * (cell % side) as f32 + 0.08 * r.next();
            let z = centre.y + start + PITCH * (cell / side) as f32 + 0.08 * r.next();
            let y = base + LAYER * layer as f32;
            let hue = (k % 7) as f32 / 7.0;
            JellyDesc {
                shape: Some(JellyShape::Cube),
                mesh: None,
                node: None,
                open: false,
                centre: [x, y, z],
                size: CUBE_SIZE,
                color: [
                    0.35 + 0.5 * hue,
                    0.8 - 0.4 * hue,
                    0.45 + 0.3 * r.next().abs(),
                ],
                normals: NormalMode::Face,
                crease_degrees: 60.0,
                stiffness: CUBE_STIFFNESS,
                velocity: [0.0; 3],
            }
        })
        .collect()
}

/// How far jelly number `k` is turned (up to about 26 degrees about a tilted axis).
pub fn drop_turn(k: u32) -> Quat {
    let mut r = Jitter(k.wrapping_mul(40_503).wrapping_add(977));
    let axis = Vec3::new(r.next(), 1.0, r.next()).normalize_or(Vec3::Y);
    Quat::from_axis_angle(axis, 0.45 * r.next())
}

/// Adds the jellies of [`jelly_drops`] to `world`, each turned by [`drop_turn`] about its centre,
/// and appends them to `out`.
pub fn drop_jellies(
    world: &mut World,
    out: &mut Vec<Deformable>,
    (count, first): (u32, u32),
    area: (Vec2, f32),
    base: f32,
    material: &JellyMaterialDesc,
) -> Result<(), WorldError> {
    for (k, desc) in (first..).zip(jelly_drops(count, first, area, base)) {
        let body = add_jelly_with(world, &desc, material)?;
        let centre = Vec3::from_array(desc.centre);
        let turn = drop_turn(k);
        for p in &mut world.mesh_mut(body.handle)?.particles.pos {
            *p = centre + turn * (*p - centre);
        }
        out.push(body);
    }
    Ok(())
}

/// A small deterministic sequence in [-1, 1] (xorshift), the same natively and in wasm.
struct Jitter(u32);

impl Jitter {
    fn next(&mut self) -> f32 {
        let mut x = self.0.max(1);
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        (x >> 8) as f32 / (1u32 << 23) as f32 - 1.0
    }
}
