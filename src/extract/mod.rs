//! Extraction: a CPU snapshot of what one frame draws, copied out of the game state.
//! The renderer reads only this; it never sees the simulation.

mod gpu;

pub use gpu::{GpuGlobals, GpuInstance};

use crate::game::Game;
use glam::{Mat4, Quat, Vec3, Vec4};

/// Built-in meshes the renderer owns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum MeshKind {
    /// Unit cube, half extent 1.
    Cube,
    /// Unit sphere, radius 1.
    Sphere,
    /// Unit square in x-z, half extent 1, facing +Y.
    Plane,
}

impl MeshKind {
    /// Every kind, in draw order.
    pub const ALL: [MeshKind; 3] = [MeshKind::Plane, MeshKind::Cube, MeshKind::Sphere];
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
}

/// The camera as the renderer needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedCamera {
    /// View-projection.
    pub clip_from_world: Mat4,
    /// Eye position.
    pub eye: Vec3,
}

/// Lights of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtractedLights {
    /// Unit vector towards the sun.
    pub to_sun: Vec3,
    /// Linear sun colour times intensity.
    pub sun_radiance: Vec3,
    /// Linear sky ambient (also the clear colour before tone mapping).
    pub sky: Vec3,
    /// Linear ground ambient.
    pub ground: Vec3,
}

/// Everything one frame draws. Reused between frames: extraction clears and refills it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedFrame {
    /// The view.
    pub camera: ExtractedCamera,
    /// The lights.
    pub lights: ExtractedLights,
    /// Objects to draw.
    pub instances: Vec<ExtractedInstance>,
}

impl Default for ExtractedFrame {
    fn default() -> Self {
        Self {
            camera: ExtractedCamera {
                clip_from_world: Mat4::IDENTITY,
                eye: Vec3::ZERO,
            },
            lights: ExtractedLights {
                to_sun: Vec3::Y,
                sun_radiance: Vec3::ONE,
                sky: Vec3::ZERO,
                ground: Vec3::ZERO,
            },
            instances: Vec::new(),
        }
    }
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
    let sun = &scene.sun;
    let amb = &scene.ambient;
    out.lights = ExtractedLights {
        to_sun: -Vec3::from_array(sun.direction).normalize_or(Vec3::NEG_Y),
        sun_radiance: srgb_to_linear(sun.color) * sun.intensity,
        sky: srgb_to_linear(amb.sky) * amb.intensity,
        ground: srgb_to_linear(amb.ground) * amb.intensity,
    };
    out.instances.clear();
    let g = &scene.ground;
    out.instances.push(ExtractedInstance {
        mesh: MeshKind::Plane,
        world_from_local: Mat4::from_scale(Vec3::new(g.half_size, 1.0, g.half_size)),
        albedo: srgb_to_linear(g.color),
        checker_tile: g.tile,
        specular: 0.05,
    });
    for b in &scene.boxes {
        out.instances.push(ExtractedInstance {
            mesh: MeshKind::Cube,
            world_from_local: Mat4::from_scale_rotation_translation(
                Vec3::from_array(b.half_extents),
                Quat::from_rotation_y(b.yaw_degrees.to_radians()),
                Vec3::from_array(b.centre),
            ),
            albedo: srgb_to_linear(b.color),
            checker_tile: 0.0,
            specular: 0.2,
        });
    }
    let balls = &game.balls;
    let static_spheres = scene.spheres.iter().filter(|s| s.velocity.is_none());
    let static_iter = static_spheres.map(|s| (Vec3::from_array(s.centre), s.radius, s.color));
    let ball_iter = balls
        .pos
        .iter()
        .zip(&balls.radius)
        .zip(&balls.scene_index)
        .map(|((p, r), i)| (*p, *r, scene.spheres[*i].color));
    for (centre, radius, color) in static_iter.chain(ball_iter) {
        out.instances.push(ExtractedInstance {
            mesh: MeshKind::Sphere,
            world_from_local: Mat4::from_scale_rotation_translation(
                Vec3::splat(radius),
                Quat::IDENTITY,
                centre,
            ),
            albedo: srgb_to_linear(color),
            checker_tile: 0.0,
            specular: 0.5,
        });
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
        let l = &self.lights;
        GpuGlobals {
            clip_from_world: self.camera.clip_from_world.to_cols_array_2d(),
            eye: self.camera.eye.extend(1.0).to_array(),
            to_sun: l.to_sun.extend(0.0).to_array(),
            sun_radiance: l.sun_radiance.extend(0.0).to_array(),
            sky: l.sky.extend(0.0).to_array(),
            ground: l.ground.extend(0.0).to_array(),
        }
    }
}
