//! Dropping more of the game's jelly cubes into a square area in layers: the pile scene's
//! "drop jellies" button and the pile lab (`wobble pile`) both make their heaps this way.

use glam::{Mat3, Quat, Vec2, Vec3};

use super::bodies::{add_jelly_with, Deformable};
use crate::physics::world::{World, WorldError};
use crate::scene::{JellyDesc, JellyMaterialDesc, JellyShape, NormalMode};

/// Edge of the dropped jelly cube, metres.
pub const CUBE_SIZE: f32 = 0.5;
/// Spring stiffness of the dropped jellies (the game's recipe), N/m.
pub const CUBE_STIFFNESS: f32 = 1500.0;
/// Distance between drop positions in a layer with the game's 2 cm skin, metres.
const PITCH: f32 = 0.75;
/// Height between layers, metres.
const LAYER: f32 = 0.72;
/// Largest sideways shift of a drop from its grid point, metres.
const JITTER: f32 = 0.08;
/// Half extent of a cube turned by [`drop_turn`], at most (0.7577 and 0.7161 of the edge
/// sideways and upright, sampled over 100 000 turns), metres.
const TURNED_HALF: f32 = 0.758 * CUBE_SIZE;

/// Grid pitch and layer height for `skin`: an unturned, unshifted cube stays clear of a turned,
/// shifted neighbour's skin (so [`drop_jellies`] can always place one).
fn spacing(skin: f32) -> (f32, f32) {
    let clear = TURNED_HALF + 0.5 * CUBE_SIZE + 2.0 * skin + SPAWN_GAP;
    (PITCH.max(clear + JITTER), LAYER.max(clear))
}

/// Surfaces of two drops are at least their skins plus this apart, metres.
const SPAWN_GAP: f32 = 0.0005;

/// `count` jellies for drop number `first..first + count` with their grid points: layers of a
/// square grid (`PITCH` apart for the game's skin, more for thicker ones) that fits a square of
/// half width `half_width` around `centre` (x, z), the first layer `base` metres up, each cube
/// shifted from its grid point and coloured by a fixed pseudo-random sequence so the heap does
/// not stack in columns.
pub fn jelly_drops(
    count: u32,
    first: u32,
    (centre, half_width): (Vec2, f32),
    base: f32,
    skin: f32,
) -> Vec<(JellyDesc, Vec3)> {
    let (pitch, layer_height) = spacing(skin);
    let side = (((2.0 * half_width - CUBE_SIZE) / pitch) as u32).max(1);
    let per_layer = side * side;
    let start = -0.5 * pitch * (side - 1) as f32;
    (first..first + count)
        .map(|k| {
            let mut r = Jitter(k.wrapping_mul(2_654_435_761).wrapping_add(12_345));
            let (layer, cell) = ((k - first) / per_layer, (k - first) % per_layer);
            let gx = centre.x + start + pitch * (cell % side) as f32;
            let gz = centre.y + start + pitch * (cell / side) as f32;
            let (x, z) = (gx + JITTER * r.next(), gz + JITTER * r.next());
            let y = base + layer_height * layer as f32;
            let hue = (k % 7) as f32 / 7.0;
            let desc = JellyDesc {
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
            };
            (desc, Vec3::new(gx, y, gz))
        })
        .collect()
}

/// How far jelly number `k` is turned: `share` of up to about 26 degrees about a tilted axis.
/// `libm`'s sine and cosine, so native and wasm builds place the cubes to the same bit (std's
/// call the platform's).
pub fn drop_turn(k: u32, share: f32) -> Quat {
    let mut r = Jitter(k.wrapping_mul(40_503).wrapping_add(977));
    let axis = Vec3::new(r.next(), 1.0, r.next()).normalize_or(Vec3::Y);
    let half = 0.5 * share * 0.45 * r.next();
    let s = libm::sinf(half);
    Quat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, libm::cosf(half))
}

/// Adds the jellies of [`jelly_drops`] to `world`, each turned fully by [`drop_turn`] about its centre,
/// and appends them to `out`. A drop whose skin would touch an earlier one's is turned less
/// (half, a quarter, then not at all and on its grid point): bodies that start overlapping are
/// pushed apart in their first step, which adds energy (14.8 J in the 200-cube pen).
pub fn drop_jellies(
    world: &mut World,
    out: &mut Vec<Deformable>,
    (count, first): (u32, u32),
    area: (Vec2, f32),
    base: f32,
    material: &JellyMaterialDesc,
) -> Result<(), WorldError> {
    let gap = 2.0 * material.skin + SPAWN_GAP;
    let mut placed: Vec<(Vec3, Mat3)> = Vec::with_capacity(count as usize);
    for (k, (mut desc, grid)) in (first..).zip(jelly_drops(count, first, area, base, material.skin))
    {
        let shifted = Vec3::from_array(desc.centre);
        let tries = [
            (shifted, drop_turn(k, 1.0)),
            (shifted, drop_turn(k, 0.5)),
            (shifted, drop_turn(k, 0.25)),
            (grid, Quat::IDENTITY),
        ];
        let clear = |&(c, q): &(Vec3, Quat)| {
            let m = Mat3::from_quat(q);
            placed
                .iter()
                .all(|&(pc, pm)| cubes_apart(c, m, pc, pm, gap))
        };
        let (centre, turn) = tries.iter().copied().find(clear).unwrap_or(tries[3]);
        desc.centre = centre.to_array();
        let body = add_jelly_with(world, &desc, material)?;
        for p in &mut world.mesh_mut(body.handle)?.particles.pos {
            *p = centre + turn * (*p - centre);
        }
        placed.push((centre, Mat3::from_quat(turn)));
        out.push(body);
    }
    Ok(())
}

/// Whether two drop cubes (centres, rotations) are more than `gap` apart along one of their 15
/// separating axes (face normals and edge crosses): then their surfaces are at least that far apart.
fn cubes_apart(ca: Vec3, a: Mat3, cb: Vec3, b: Mat3, gap: f32) -> bool {
    let d = cb - ca;
    let half = 0.5 * CUBE_SIZE;
    if d.length() > 2.0 * half * 3f32.sqrt() + gap {
        return true;
    }
    let (ea, eb) = (
        [a.x_axis, a.y_axis, a.z_axis],
        [b.x_axis, b.y_axis, b.z_axis],
    );
    let apart_along = |axis: Vec3| {
        let Some(n) = axis.try_normalize() else {
            return false;
        };
        let reach = |e: &[Vec3; 3]| half * e.iter().map(|v| v.dot(n).abs()).sum::<f32>();
        d.dot(n).abs() > reach(&ea) + reach(&eb) + gap
    };
    ea.iter().chain(&eb).any(|&n| apart_along(n))
        || ea
            .iter()
            .any(|&u| eb.iter().any(|&v| apart_along(u.cross(v))))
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
