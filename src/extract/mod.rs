//! Extraction: a CPU snapshot of what one frame draws, copied out of the game state.
//! The renderer reads only this; it never sees the simulation.

mod characters;
mod gpu;
mod overlays;

pub use gpu::{GpuGlobals, GpuInstance, GpuLight, LineVertex, LIGHT_UNIFORM_STRIDE};

/// How a deforming body's normals are made each frame (the renderer's copy of the scene's
/// choice).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalMode {
    /// Each triangle's normal, computed in the vertex shader.
    #[default]
    Face,
    /// Smooth with a crease angle, on the CPU.
    Smooth,
    /// Position minus centre, with a per-vertex sign for concave parts.
    Sphere,
}

impl From<crate::scene::NormalMode> for NormalMode {
    fn from(mode: crate::scene::NormalMode) -> Self {
        match mode {
            crate::scene::NormalMode::Face => Self::Face,
            crate::scene::NormalMode::Smooth => Self::Smooth,
            crate::scene::NormalMode::Sphere => Self::Sphere,
        }
    }
}

/// Height samples on a square grid: the terrain collider's, for the renderer's mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightSamples {
    /// (x, z) of sample (0, 0).
    pub origin: [f32; 2],
    /// Distance between samples, metres.
    pub spacing: f32,
    /// Samples per side.
    pub samples: u32,
    /// Row-major heights: sample (i, j) is `heights[j * samples + i]`. The same `Arc` every
    /// frame (the renderer rebuilds its mesh only for a new one).
    pub heights: Arc<[f32]>,
}

/// A geodesic sphere of radius 1 (positions, which are also its normals, and triangle
/// indices): the shape the renderer's sphere and capsule meshes are made of.
pub fn unit_icosphere(levels: u32) -> (Vec<Vec3>, Vec<u32>) {
    let shape = crate::scene::shapes::icosphere(levels);
    (shape.positions, shape.indices)
}
pub use overlays::{extract_overlays, Overlays, MAX_OVERLAY_LINES};

use crate::game::Game;
use glam::{Mat4, Quat, Vec3, Vec4};
use gpu::{NORMALS_FACE, NORMALS_SMOOTH, NORMALS_SPHERE, SHADING_JELLY, SHADING_SHEET};
use std::ops::Range;
use std::sync::Arc;

/// Built-in meshes the renderer owns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum MeshKind {
    /// Unit cube, half extent 1.
    Cube,
    /// Unit sphere, radius 1.
    Sphere,
    /// Unit square in x-z, half extent 1, facing +Y.
    Plane,
    /// Capsule of radius 1 along Y, its core `CAPSULE_CORE` long on each side of the centre.
    Capsule,
}

/// Half length of the unit capsule's core: the default player's proportions (0.5 m / 0.3 m).
pub const CAPSULE_CORE: f32 = 5.0 / 3.0;

impl MeshKind {
    /// Every kind, in draw order.
    pub const ALL: [MeshKind; 4] = [
        MeshKind::Plane,
        MeshKind::Cube,
        MeshKind::Sphere,
        MeshKind::Capsule,
    ];
}

/// One drawn object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedInstance {
    /// Which mesh.
    pub mesh: MeshKind,
    /// Placement.
    pub world_from_local: Mat4,
    /// Linear albedo.
    pub albedo: Vec3,
    /// World-space checker tile size (0 = plain).
    pub checker_tile: f32,
    /// Specular strength.
    pub specular: f32,
    /// Whether it casts shadow volumes.
    pub casts_shadow: bool,
}

/// The camera as the renderer needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedCamera {
    /// View-projection.
    pub clip_from_world: Mat4,
    /// Eye position.
    pub eye: Vec3,
}

/// Where a light is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// A sun: parallel rays; the vector points towards the light.
    Directional {
        /// Unit vector towards the light.
        to_light: Vec3,
    },
    /// A point light with a cut-off range.
    Point {
        /// Position.
        position: Vec3,
        /// Reach, metres.
        range: f32,
    },
}

/// One shadow-casting light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedLight {
    /// Where it is.
    pub kind: LightKind,
    /// Linear colour times intensity.
    pub radiance: Vec3,
}

/// Hemisphere ambient light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedAmbient {
    /// Linear sky ambient (also the background).
    pub sky: Vec3,
    /// Linear ground ambient.
    pub ground: Vec3,
    /// Sky radiance straight up (pre tone mapping).
    pub zenith: Vec3,
    /// Sky radiance at the horizon and the fog's colour.
    pub horizon: Vec3,
    /// Fog per metre (0: none).
    pub fog_density: f32,
}

/// Everything one frame draws. Reused between frames: extraction clears and refills it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedFrame {
    /// The view.
    pub camera: ExtractedCamera,
    /// Ambient light.
    pub ambient: ExtractedAmbient,
    /// Shadow-casting lights, the sun first.
    pub lights: Vec<ExtractedLight>,
    /// Objects to draw.
    pub instances: Vec<ExtractedInstance>,
    /// Deforming bodies to draw.
    pub deformables: Vec<ExtractedDeformable>,
    /// Positions of every deforming body, one after another (see `ExtractedDeformable::positions`).
    pub deform_positions: Vec<Vec3>,
    /// The terrain, when the scene has one (it replaces the ground plane).
    pub terrain: Option<ExtractedTerrain>,
    /// Debug overlay lines, two vertices each (empty unless an overlay is on).
    pub lines: Vec<LineVertex>,
    /// Skinned characters to draw.
    pub characters: Vec<ExtractedCharacter>,
    /// Every character's joint matrices (world from bind pose), one after another.
    pub joint_matrices: Vec<Mat4>,
    /// Per-vertex normals the normals overlay reuses between frames.
    normal_scratch: Vec<Vec3>,
    /// Per character: the pose buffers its sampling reuses between frames.
    pose_scratch: Vec<characters::PoseScratch>,
}

/// A skinned character: which mesh of which model, and this frame's joint matrices. The GPU
/// skins it in every pass; the renderer builds its buffers once per key.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedCharacter {
    /// Stable identity across frames.
    pub key: usize,
    /// The model (shared, not copied).
    pub model: Arc<crate::model::Model>,
    /// Which of its meshes (a skinned one).
    pub mesh: usize,
    /// Its joint matrices in `ExtractedFrame::joint_matrices`, world-space: world from model
    /// times the joint's global transform times its inverse bind matrix.
    pub joints: Range<usize>,
    /// Multiplies the vertex colours (linear).
    pub albedo: Vec3,
    /// Specular strength.
    pub specular: f32,
    /// World bounding sphere of the posed mesh, for culling.
    pub bounds: (Vec3, f32),
}

/// Heightfield terrain: static, so the renderer builds its mesh once per grid it is given.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedTerrain {
    /// The height samples.
    pub grid: HeightSamples,
    /// Linear albedo.
    pub albedo: Vec3,
    /// World-space checker tile size (0 = plain).
    pub checker_tile: f32,
    /// Specular strength.
    pub specular: f32,
}

/// A deforming body (jelly, cloth): its current particle positions and how to draw them.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedDeformable {
    /// Stable identity across frames (the renderer keeps its buffers by it).
    pub key: usize,
    /// Triangles in particle indices (shared, not copied).
    pub triangles: Arc<[[u32; 3]]>,
    /// This body's surface positions in `ExtractedFrame::deform_positions`.
    pub positions: Range<usize>,
    /// Open sheet: drawn and shadowed from both sides.
    pub two_sided: bool,
    /// Grid shape, for grid normals.
    pub grid: Option<(usize, usize)>,
    /// Centre for the sphere normal approximation.
    pub centre: Vec3,
    /// How normals are made.
    pub normals: NormalMode,
    /// Smooth mode: cosine of the crease angle.
    pub crease_cos: f32,
    /// Linear albedo.
    pub albedo: Vec3,
    /// Specular strength.
    pub specular: f32,
}

impl Default for ExtractedFrame {
    fn default() -> Self {
        Self {
            camera: ExtractedCamera {
                clip_from_world: Mat4::IDENTITY,
                eye: Vec3::ZERO,
            },
            ambient: ExtractedAmbient {
                sky: Vec3::ZERO,
                ground: Vec3::ZERO,
                zenith: Vec3::ZERO,
                horizon: Vec3::ZERO,
                fog_density: 0.0,
            },
            lights: Vec::new(),
            instances: Vec::new(),
            deformables: Vec::new(),
            deform_positions: Vec::new(),
            terrain: None,
            lines: Vec::new(),
            characters: Vec::new(),
            joint_matrices: Vec::new(),
            normal_scratch: Vec::new(),
            pose_scratch: Vec::new(),
        }
    }
}

/// The radiance that tone-maps to the linear colour `shown` (the inverse of `tone_map`), so a
/// scene's sky colours are the colours the viewer sees.
pub fn displayed_radiance(shown: Vec3) -> Vec3 {
    let f = |v: f32| -(1.0 - v.clamp(0.0, 0.99)).ln();
    Vec3::new(f(shown.x), f(shown.y), f(shown.z))
}

/// sRGB (as written in scene files) to linear.
pub fn srgb_to_linear(c: [f32; 3]) -> Vec3 {
    let f = |v: f32| {
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    Vec3::new(f(c[0]), f(c[1]), f(c[2]))
}

/// Fills `out` with the frame `game` shows at the given aspect ratio.
pub fn extract_frame(game: &Game, aspect: f32, out: &mut ExtractedFrame) {
    let scene = &game.scene;
    let cam = &game.camera;
    out.camera = ExtractedCamera {
        clip_from_world: cam.clip_from_view(aspect) * cam.view_from_world(),
        eye: cam.eye(),
    };
    let amb = &scene.ambient;
    let sky = srgb_to_linear(amb.sky) * amb.intensity;
    let (zenith, horizon, fog_density) = match &scene.sky {
        Some(s) => (
            displayed_radiance(srgb_to_linear(s.zenith)),
            displayed_radiance(srgb_to_linear(s.horizon)),
            s.fog_density,
        ),
        // The old flat background overhead, paler towards the horizon.
        None => {
            // What the tone mapping shows for it (`render::tone_map`).
            let shown = Vec3::ONE - (-sky).exp();
            (sky, displayed_radiance(shown.lerp(Vec3::ONE, 0.35)), 0.0)
        }
    };
    out.ambient = ExtractedAmbient {
        sky,
        ground: srgb_to_linear(amb.ground) * amb.intensity,
        zenith,
        horizon,
        fog_density,
    };
    out.lights.clear();
    let sun = &scene.sun;
    out.lights.push(ExtractedLight {
        kind: LightKind::Directional {
            to_light: -Vec3::from_array(sun.direction).normalize_or(Vec3::NEG_Y),
        },
        radiance: srgb_to_linear(sun.color) * sun.intensity,
    });
    out.lights
        .extend(scene.point_lights.iter().map(|l| ExtractedLight {
            kind: LightKind::Point {
                position: Vec3::from_array(l.position),
                range: l.range,
            },
            radiance: srgb_to_linear(l.color) * l.intensity,
        }));
    out.instances.clear();
    let g = &scene.ground;
    out.terrain = game.terrain.as_ref().map(|grid| ExtractedTerrain {
        grid: HeightSamples {
            origin: grid.origin,
            spacing: grid.spacing,
            samples: grid.samples,
            heights: Arc::clone(&grid.heights),
        },
        albedo: srgb_to_linear(g.color),
        checker_tile: g.tile,
        specular: scene.materials.ground.specular,
    });
    if out.terrain.is_none() {
        out.instances.push(ExtractedInstance {
            mesh: MeshKind::Plane,
            world_from_local: Mat4::from_scale(Vec3::new(g.half_size, 1.0, g.half_size)),
            albedo: srgb_to_linear(g.color),
            checker_tile: g.tile,
            specular: scene.materials.ground.specular,
            casts_shadow: false,
        });
    }
    for b in &scene.boxes {
        out.instances.push(ExtractedInstance {
            mesh: MeshKind::Cube,
            world_from_local: b.world_from_local(),
            albedo: srgb_to_linear(b.color),
            checker_tile: 0.0,
            specular: scene.materials.boxes.specular,
            casts_shadow: b.casts_shadow,
        });
    }
    let static_spheres = scene.spheres.iter().filter(|s| s.velocity.is_none());
    let static_iter = static_spheres.map(|s| {
        (
            Vec3::from_array(s.centre),
            s.radius,
            s.color,
            s.casts_shadow,
        )
    });
    let ball_iter = game.balls.iter().filter_map(|b| {
        let (centre, _) = game.world.position_velocity(b.handle).ok()?;
        Some((centre, b.radius, b.color, b.casts_shadow))
    });
    for (centre, radius, color, casts_shadow) in static_iter.chain(ball_iter) {
        out.instances.push(ExtractedInstance {
            mesh: MeshKind::Sphere,
            world_from_local: Mat4::from_scale_rotation_translation(
                Vec3::splat(radius),
                Quat::IDENTITY,
                centre,
            ),
            albedo: srgb_to_linear(color),
            checker_tile: 0.0,
            specular: scene.materials.spheres.specular,
            casts_shadow,
        });
    }
    extract_player(game, out);
    extract_deformables(game, out);
    characters::extract_characters(game, out);
}

/// The player without a model: a capsule with a nose that shows where it faces.
fn extract_player(game: &Game, out: &mut ExtractedFrame) {
    let Some(p) = &game.player else { return };
    if game.avatar.is_some() {
        return;
    }
    let rotation = Quat::from_rotation_y(p.yaw);
    let half = p.half_height + p.radius;
    out.instances.push(ExtractedInstance {
        mesh: MeshKind::Capsule,
        world_from_local: Mat4::from_scale_rotation_translation(
            Vec3::new(p.radius, half / (CAPSULE_CORE + 1.0), p.radius),
            rotation,
            p.pos,
        ),
        albedo: srgb_to_linear(p.color()),
        checker_tile: 0.0,
        specular: game.scene.materials.player.specular,
        casts_shadow: true,
    });
    let nose = 0.25 * p.radius;
    out.instances.push(ExtractedInstance {
        mesh: MeshKind::Sphere,
        world_from_local: Mat4::from_scale_rotation_translation(
            Vec3::splat(nose),
            rotation,
            p.pos + p.facing() * (p.radius + 0.4 * nose) + Vec3::Y * (0.6 * p.half_height),
        ),
        albedo: srgb_to_linear([0.95, 0.75, 0.6]),
        checker_tile: 0.0,
        specular: game.scene.materials.player.specular,
        casts_shadow: true,
    });
}

/// Copies the deforming bodies' positions (reusing `out`'s buffers).
fn extract_deformables(game: &Game, out: &mut ExtractedFrame) {
    out.deformables.clear();
    out.deform_positions.clear();
    let materials = &game.scene.materials;
    for (key, body) in game.bodies.iter().enumerate() {
        let Ok(mesh) = game.world.mesh(body.handle) else {
            continue;
        };
        let start = out.deform_positions.len();
        let pos = &mesh.particles.pos;
        out.deform_positions
            .extend_from_slice(&pos[..body.surface_particles.min(pos.len())]);
        let centre = body
            .centre
            .and_then(|c| pos.get(c).copied())
            .unwrap_or(Vec3::ZERO);
        out.deformables.push(ExtractedDeformable {
            key,
            triangles: Arc::clone(&body.triangles),
            positions: start..out.deform_positions.len(),
            two_sided: body.two_sided,
            grid: body.grid,
            centre,
            normals: body.normals.into(),
            crease_cos: body.crease_cos,
            albedo: srgb_to_linear(body.color),
            specular: match body.two_sided {
                true => materials.cloth.surface.specular,
                false => materials.jelly.surface.specular,
            },
        });
    }
}

impl ExtractedDeformable {
    /// The GPU layout of this body's instance: positions are already in world space; the
    /// sphere centre rides in the `w` of the normal matrix's columns.
    pub fn to_gpu(&self) -> GpuInstance {
        let c = self.centre;
        let normals = match self.normals {
            NormalMode::Face => NORMALS_FACE,
            NormalMode::Smooth => NORMALS_SMOOTH,
            NormalMode::Sphere => NORMALS_SPHERE,
        };
        // A closed body (jelly) gets the jelly shading.
        let shading = match self.two_sided {
            true => SHADING_SHEET,
            false => SHADING_JELLY,
        };
        GpuInstance {
            world_from_local: Mat4::IDENTITY.to_cols_array_2d(),
            normal_from_local: [
                [1.0, 0.0, 0.0, c.x],
                [0.0, 1.0, 0.0, c.y],
                [0.0, 0.0, 1.0, c.z],
            ],
            albedo: self.albedo.extend(1.0).to_array(),
            material: [0.0, self.specular, normals, shading],
        }
    }
}

impl ExtractedInstance {
    /// The GPU layout of this instance.
    pub fn to_gpu(&self) -> GpuInstance {
        let normal_from_local = self.world_from_local.inverse().transpose();
        GpuInstance {
            world_from_local: self.world_from_local.to_cols_array_2d(),
            normal_from_local: [
                normal_from_local.x_axis.to_array(),
                normal_from_local.y_axis.to_array(),
                normal_from_local.z_axis.to_array(),
            ],
            albedo: self.albedo.extend(1.0).to_array(),
            material: Vec4::new(self.checker_tile, self.specular, 0.0, 0.0).to_array(),
        }
    }
}

impl ExtractedFrame {
    /// The GPU layout of the per-frame uniforms.
    pub fn globals_to_gpu(&self) -> GpuGlobals {
        GpuGlobals {
            clip_from_world: self.camera.clip_from_world.to_cols_array_2d(),
            eye: self.camera.eye.extend(1.0).to_array(),
            sky: self.ambient.sky.extend(0.0).to_array(),
            ground: self.ambient.ground.extend(0.0).to_array(),
            world_from_clip: self.camera.clip_from_world.inverse().to_cols_array_2d(),
            zenith: self.ambient.zenith.extend(0.0).to_array(),
            horizon: self
                .ambient
                .horizon
                .extend(self.ambient.fog_density)
                .to_array(),
            sun: match self.lights.first() {
                Some(ExtractedLight {
                    kind: LightKind::Directional { to_light },
                    radiance,
                }) if radiance.max_element() > 0.0 => to_light.extend(1.0).to_array(),
                _ => [0.0, 1.0, 0.0, 0.0],
            },
        }
    }
}

impl ExtractedLight {
    /// The GPU layout of this light.
    pub fn to_gpu(&self) -> GpuLight {
        let (position, range) = match self.kind {
            LightKind::Directional { to_light } => (to_light.extend(0.0), 0.0),
            LightKind::Point { position, range } => (position.extend(1.0), range),
        };
        GpuLight {
            position: position.to_array(),
            radiance: self.radiance.extend(0.0).to_array(),
            params: [range, 0.0, 0.0, 0.0],
            _pad: [[0.0; 4]; 13],
        }
    }
}
