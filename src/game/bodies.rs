//! The scene's deforming bodies (jellies and cloth) as spring meshes, stepped by the physics
//! core. Contacts here are the interim ones of [`super::contacts`] until the collision world
//! (issue 4) takes over.

use super::contacts::StaticColliders;
use crate::physics::{
    build_cloth, build_soft_body, ClothDesc, PhysicsError, SoftBodyDesc, SpringKindParams,
    SpringMesh, StepConfig, Stepper,
};
use crate::scene::{shapes, JellyShape, NormalMode, SceneDesc};
use glam::Vec3;
use std::sync::Arc;

/// One deforming body.
#[derive(Clone, Debug)]
pub struct Deformable {
    /// Particles and springs.
    pub mesh: SpringMesh,
    /// Surface triangles in particle indices (shared with the renderer, never copied per frame).
    pub triangles: Arc<[[u32; 3]]>,
    /// Particles that carry the surface (the soft body's centre particle comes after them).
    pub surface_particles: usize,
    /// A cloth is an open sheet: lit and shadowed from both sides.
    pub two_sided: bool,
    /// Grid shape of a cloth, for its grid normals.
    pub grid: Option<(usize, usize)>,
    /// The soft body's centre particle, for the sphere normal approximation.
    pub centre: Option<usize>,
    /// sRGB colour.
    pub color: [f32; 3],
    /// How its normals are made.
    pub normals: NormalMode,
    /// Particle radius for contacts, metres.
    pub thickness: f32,
}

/// Why a scene's bodies could not be built.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyError {
    /// Which body, e.g. `jellies[1]`.
    pub body: String,
    /// What the physics builder said.
    pub error: PhysicsError,
}

impl std::fmt::Display for BodyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.body, self.error)
    }
}

impl std::error::Error for BodyError {}

/// All deforming bodies of a scene and the stepper that moves them.
#[derive(Clone, Debug)]
pub struct Bodies {
    /// The bodies, in scene order (jellies, then cloths).
    pub list: Vec<Deformable>,
    stepper: Stepper,
    colliders: StaticColliders,
}

fn jelly(desc: &crate::scene::JellyDesc) -> Result<Deformable, PhysicsError> {
    let shape = match desc.shape {
        JellyShape::Cube => shapes::cube_grid(3),
        JellyShape::Ball => shapes::icosphere(2),
    };
    let k = desc.stiffness;
    let body = build_soft_body(
        &shape.positions,
        &shape.indices,
        &SoftBodyDesc {
            particle_mass: 0.05,
            centre_mass: 0.2,
            surface: SpringKindParams::new(k, 0.5),
            diagonal: SpringKindParams::new(k, 0.5),
            volume: SpringKindParams::new(k * 0.5, 0.5),
            scale: desc.size * 0.5,
            translation: Vec3::from_array(desc.centre),
            ..SoftBodyDesc::default()
        },
    )?;
    let mut mesh = body.mesh;
    for v in mesh.particles.vel.iter_mut() {
        *v = Vec3::from_array(desc.velocity);
    }
    let surface_particles = body.centre.0 as usize;
    Ok(Deformable {
        mesh,
        triangles: body.triangles.into(),
        surface_particles,
        two_sided: false,
        grid: None,
        centre: Some(body.centre.0 as usize),
        color: desc.color,
        normals: desc.normals,
        thickness: 0.02,
    })
}

fn cloth(desc: &crate::scene::ClothSheetDesc) -> Result<Deformable, PhysicsError> {
    let [w, h] = desc.resolution;
    let cloth = build_cloth(&ClothDesc {
        width: w,
        height: h,
        spacing: desc.spacing,
        origin: Vec3::from_array(desc.origin),
        u_axis: Vec3::from_array(desc.u_axis),
        v_axis: Vec3::from_array(desc.v_axis),
        particle_mass: 0.01,
        stretch: SpringKindParams::new(200.0, 0.05),
        shear: SpringKindParams::new(60.0, 0.05),
        bend: SpringKindParams::new(4.0, 0.01),
        pinned: desc.pinned.iter().map(|p| (p[0], p[1])).collect(),
    })?;
    let mut triangles = Vec::with_capacity(((w - 1) * (h - 1) * 2) as usize);
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let k = j * w + i;
            triangles.push([k, k + 1, k + w + 1]);
            triangles.push([k, k + w + 1, k + w]);
        }
    }
    // Wind the triangles so their normals follow u x v (the grid normals' orientation).
    Ok(Deformable {
        surface_particles: (w * h) as usize,
        mesh: cloth.mesh,
        triangles: triangles.into(),
        two_sided: true,
        grid: Some((w as usize, h as usize)),
        centre: None,
        color: desc.color,
        normals: desc.normals,
        thickness: 0.015,
    })
}

impl Bodies {
    /// Builds every jelly and cloth of `scene`.
    pub fn from_scene(scene: &SceneDesc) -> Result<Self, BodyError> {
        let mut list = Vec::with_capacity(scene.jellies.len() + scene.cloths.len());
        for (i, j) in scene.jellies.iter().enumerate() {
            list.push(jelly(j).map_err(|error| BodyError {
                body: format!("jellies[{i}]"),
                error,
            })?);
        }
        for (i, c) in scene.cloths.iter().enumerate() {
            list.push(cloth(c).map_err(|error| BodyError {
                body: format!("cloths[{i}]"),
                error,
            })?);
        }
        let mut config = StepConfig::game_default();
        // The lab's default substep (1/60 s over 8) at the scene's fixed step.
        config.dt = scene.world.fixed_dt;
        config.substeps = ((scene.world.fixed_dt / (1.0 / 480.0)).round() as u32).max(1);
        config.environment.gravity = Vec3::from_array(scene.world.gravity);
        config.environment.air_drag = 0.05;
        let stepper = Stepper::new(config).map_err(|error| BodyError {
            body: "world".into(),
            error,
        })?;
        Ok(Self {
            list,
            stepper,
            colliders: StaticColliders::from_scene(scene),
        })
    }

    /// One fixed step: springs and gravity, then contacts with the ground and static props.
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        for body in &mut self.list {
            self.stepper.step(&mut body.mesh)?;
            self.colliders
                .resolve(&mut body.mesh.particles, body.thickness);
        }
        Ok(())
    }
}
