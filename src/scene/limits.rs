//! Caps on what a scene may ask for, checked while validating, before anything is built: a
//! scene that wants ten million particles is refused, not allocated.

use super::{JellyShape, SceneDesc};

/// Largest scene file, bytes (the built-in scenes are under 8 KiB).
pub const MAX_SCENE_BYTES: usize = 1 << 20;
/// Particles in all: jellies, cloths and every cube the dropper may add.
pub const MAX_PARTICLES: usize = 250_000;
/// Springs in all, counted the same way.
pub const MAX_SPRINGS: usize = 2_000_000;
/// Bodies in all: boxes, spheres, jellies, cloths and the dropper's `max_cubes`.
pub const MAX_BODIES: usize = 4_096;
/// Point lights (a frame draws the sun and the first [`crate::render::MAX_LIGHTS`] - 1 of them,
/// in both shadow modes).
pub const MAX_POINT_LIGHTS: usize = 64;
/// Animated characters.
pub const MAX_CHARACTERS: usize = 64;
/// Most distinct model files one scene may name.
pub const MAX_MODEL_FILES: usize = 16;
/// Most vertices of a jelly built from a model's mesh.
pub const MAX_JELLY_MESH_VERTICES: usize = 20_000;
/// Most waypoints on one character's path.
pub const MAX_PATH_POINTS: usize = 256;
/// Hills on the terrain.
pub const MAX_HILLS: usize = 256;
/// Every position stays within this many metres of the origin on each axis (f32 keeps
/// millimetres there; the broad phase's cells stay finite).
pub const MAX_COORDINATE: f32 = 10_000.0;
/// Every length (sizes, radii, half extents, the ground's half size), metres.
pub const MAX_LENGTH: f32 = 1_000.0;
/// And at least this, metres (a subnormal size would pass "greater than zero").
pub const MIN_LENGTH: f32 = 0.001;
/// Every initial speed, m/s.
pub const MAX_SPEED: f32 = 1_000.0;
/// Every light's intensity (sun, point lights, ambient), at least 0: a negative one subtracted
/// light and drew black holes; the built-in scenes use 0.4-2.6.
pub const MAX_INTENSITY: f32 = 1_000.0;

/// Particles and springs a body or a scene builds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BodyCounts {
    /// Particles.
    pub particles: usize,
    /// Springs.
    pub springs: usize,
}

impl std::ops::Add for BodyCounts {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self {
            particles: self.particles + other.particles,
            springs: self.springs + other.springs,
        }
    }
}

/// What one jelly of `shape` builds in the game (welded surface plus a centre particle).
pub const fn jelly_counts(shape: JellyShape) -> BodyCounts {
    match shape {
        JellyShape::Cube => BodyCounts {
            particles: 57,
            springs: JELLY_CUBE_SPRINGS,
        },
        JellyShape::Ball => BodyCounts {
            particles: 163,
            springs: JELLY_BALL_SPRINGS,
        },
    }
}

// Surface edges, the diagonals across them and one volume spring per surface particle:
// 162 + 126 + 56 for the cube (3 x 3 faces), 480 + 480 + 162 for the ball (icosphere level 2).
// A test builds both and compares.
const JELLY_CUBE_SPRINGS: usize = 344;
const JELLY_BALL_SPRINGS: usize = 1122;

/// What a `width` x `height` cloth builds: stretch, shear and bend springs on the grid.
pub const fn cloth_counts(width: u32, height: u32) -> BodyCounts {
    let (w, h) = (width as usize, height as usize);
    let stretch = (w - 1) * h + w * (h - 1);
    let shear = 2 * (w - 1) * (h - 1);
    let bend = w.saturating_sub(2) * h + w * h.saturating_sub(2);
    BodyCounts {
        particles: w * h,
        springs: stretch + shear + bend,
    }
}

/// A jelly from a model's mesh at most: a particle per vertex and the centre; per triangle
/// three edges and a diagonal and a half (each shared with a neighbour: counted whole here);
/// a volume spring per vertex.
fn mesh_jelly_counts(scene: &SceneDesc, j: &super::JellyDesc) -> BodyCounts {
    let (vertices, triangles) = super::models::jelly_mesh_size(scene, j).unwrap_or((0, 0));
    BodyCounts {
        particles: vertices + 1,
        springs: 3 * triangles + triangles * 3 / 2 + vertices,
    }
}

/// Everything a scene builds at most (the dropper counted full). Cloth resolutions must already
/// be checked (at least 2 on each axis).
pub fn scene_counts(scene: &SceneDesc) -> BodyCounts {
    let jellies = scene
        .jellies
        .iter()
        .map(|j| match j.shape {
            Some(shape) => jelly_counts(shape),
            None => mesh_jelly_counts(scene, j),
        })
        .fold(BodyCounts::default(), |a, b| a + b);
    let cloths = scene
        .cloths
        .iter()
        .map(|c| cloth_counts(c.resolution[0], c.resolution[1]))
        .fold(BodyCounts::default(), |a, b| a + b);
    let cube = jelly_counts(JellyShape::Cube);
    let dropped = scene.dropper.as_ref().map_or(0, |d| d.max_cubes as usize);
    jellies
        + cloths
        + BodyCounts {
            particles: cube.particles * dropped,
            springs: cube.springs * dropped,
        }
}

/// Bodies a scene adds at most.
pub fn scene_bodies(scene: &SceneDesc) -> usize {
    scene.boxes.len()
        + scene.spheres.len()
        + scene.jellies.len()
        + scene.cloths.len()
        + scene.dropper.as_ref().map_or(0, |d| d.max_cubes as usize)
}
