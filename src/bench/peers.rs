//! The problems of the side-by-side bench with Bullet (`cargo xtask peers`, `docs/peers.md`):
//! a hanging cloth and a soft sphere dropped on the ground, built the same way natively and in
//! wasm so the JavaScript harness and the native run time identical code.

use glam::Vec3;

use crate::physics::world::{BodyHandle, DeformableDesc, Material, PlaneDesc, World, WorldConfig};
use crate::physics::{
    build_cloth, build_soft_body, Cloth, ClothDesc, Integrator, PhysicsError, SoftBodyDesc,
    SpringKindParams, StepConfig, Stepper,
};
use crate::scene::shapes::icosphere;

/// Side of the peer cloth in metres, its total mass in kg and its pins' height.
pub const CLOTH_SIZE: f32 = 2.0;
/// Total mass of the peer cloth in kg.
pub const CLOTH_MASS: f32 = 1.0;
/// Height of the pinned edge in metres.
pub const CLOTH_HEIGHT: f32 = 2.0;

/// How Wobble steps a peer problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerSetting {
    /// XPBD substeps per 1/60 s frame.
    pub substeps: u32,
    /// Symmetric sweeps per substep.
    pub iterations: u32,
    /// Long-range attachments to the pins.
    pub tethers: bool,
}

/// The 2 m, 1 kg cloth of `n x n` particles, horizontal at 2 m, pinned at the two corners of one
/// edge: stretch `k`, shear `0.5 k`, bend `0.1 k`, damping 0.05 on each.
pub struct PeerCloth {
    cloth: Cloth,
    stepper: Stepper,
    setting: PeerSetting,
}

/// The peer cloth's description with particles of `particle_mass` (the bench uses 1 kg in
/// total; the tests and the resolution sweep vary it): `n x n`, 2 m square, horizontal at 2 m,
/// pinned at the two corners of one edge, stretch `k`, shear `0.5 k`, bend `0.1 k`, damping 0.05,
/// tethered.
pub fn peer_cloth_desc(n: u32, k: f32, particle_mass: f32) -> ClothDesc {
    let spring = |k| SpringKindParams::new(k, 0.05);
    ClothDesc {
        width: n,
        height: n,
        spacing: CLOTH_SIZE / n.saturating_sub(1).max(1) as f32,
        origin: Vec3::new(-0.5 * CLOTH_SIZE, CLOTH_HEIGHT, -0.5 * CLOTH_SIZE),
        particle_mass,
        stretch: spring(k),
        shear: spring(0.5 * k),
        bend: spring(0.1 * k),
        pinned: vec![(0, 0), (n.saturating_sub(1), 0)],
        ..ClothDesc::default()
    }
}

impl PeerCloth {
    /// Builds the cloth and its stepper (1/60 s frames).
    pub fn new(n: u32, k: f32, setting: PeerSetting) -> Result<Self, PhysicsError> {
        let cloth = build_cloth(&ClothDesc {
            tethers: setting.tethers,
            ..peer_cloth_desc(n, k, CLOTH_MASS / (n * n) as f32)
        })?;
        let stepper = Stepper::new(StepConfig {
            substeps: setting.substeps,
            xpbd_iterations: setting.iterations,
            ..StepConfig::new(Integrator::Xpbd, 1.0 / 60.0)
        })?;
        Ok(Self {
            cloth,
            stepper,
            setting,
        })
    }

    /// One 1/60 s frame.
    pub fn step(&mut self) -> Result<(), PhysicsError> {
        self.stepper.step(&mut self.cloth.mesh)
    }

    /// Mean height of the particles in metres (the motion the bench compares).
    pub fn centre_height(&self) -> f32 {
        let pos = &self.cloth.mesh.particles.pos;
        (pos.iter().map(|p| f64::from(p.y)).sum::<f64>() / pos.len().max(1) as f64) as f32
    }

    /// Mean and largest structural stretch.
    pub fn stretch(&self) -> (f32, f32) {
        self.cloth.stretch()
    }

    /// Spring projections per frame: springs x substeps x iterations x 2 sweeps.
    pub fn spring_evaluations_per_frame(&self) -> f64 {
        let s = self.setting;
        self.cloth.mesh.springs.len() as f64 * f64::from(s.substeps * s.iterations * 2)
    }

    /// Whether every particle is still finite.
    pub fn is_finite(&self) -> bool {
        self.cloth.mesh.is_finite()
    }
}

/// A world that never sleeps, stepping with `step`, with a ground plane at y = 0 and `body`.
fn on_ground(step: StepConfig, body: DeformableDesc) -> Result<(World, BodyHandle), String> {
    let mut world = World::new(WorldConfig {
        sleep_time: None,
        step,
        ..WorldConfig::default()
    })
    .map_err(|e| e.to_string())?;
    world
        .add_plane(&PlaneDesc {
            normal: Vec3::Y,
            offset: 0.0,
            material: Material::DEFAULT,
        })
        .map_err(|e| e.to_string())?;
    let body = world.add_deformable(body).map_err(|e| e.to_string())?;
    Ok((world, body))
}

/// Ten Minute Physics' self-collision demo as Wobble runs it: a 30 x 200 cloth (6000 particles,
/// 1 cm apart, 1 cm thick) hanging straight down from 2 m, free, falling onto the ground and
/// heaping up; XPBD in 10 substeps per 1/60 s frame.
pub struct PeerHeap {
    world: World,
    body: BodyHandle,
    rest: Vec<Vec3>,
}

/// Self-collision thickness of the heap cloth, metres.
pub const HEAP_THICKNESS: f32 = 0.01;

impl PeerHeap {
    /// The world: ground at y = 0, the cloth above it.
    pub fn new() -> Result<Self, String> {
        let cloth = build_cloth(&ClothDesc {
            width: 30,
            height: 200,
            spacing: HEAP_THICKNESS,
            origin: Vec3::new(-0.15, 2.0, 0.0),
            u_axis: Vec3::X,
            v_axis: Vec3::NEG_Y,
            particle_mass: 0.001,
            stretch: SpringKindParams::new(1000.0, 0.01),
            shear: SpringKindParams::new(500.0, 0.01),
            bend: SpringKindParams::new(1.0, 0.001),
            self_collision: Some(HEAP_THICKNESS),
            ..ClothDesc::default()
        })
        .map_err(|e| e.to_string())?;
        let rest = cloth.mesh.particles.pos.clone();
        // As in Ten Minute Physics' demo: 10 substeps, and no particle faster than 0.2
        // thicknesses per substep, so layers cannot pass through each other.
        let step = StepConfig {
            substeps: 10,
            max_speed: Some(0.2 * HEAP_THICKNESS * 600.0),
            ..StepConfig::game_default()
        };
        let (world, body) =
            on_ground(step, DeformableDesc::cloth(cloth, 0.005, Material::DEFAULT))?;
        Ok(Self { world, body, rest })
    }

    /// One 1/60 s frame.
    pub fn step(&mut self) -> Result<(), String> {
        self.world.step(1.0 / 60.0).map_err(|e| e.to_string())
    }

    /// Among particles more than two thicknesses apart at rest: the smallest distance now, and
    /// how many pairs are closer than half the thickness (layers pressed into each other). Brute
    /// force: call it once, not per frame.
    pub fn far_pairs(&self) -> (f32, u32) {
        let Ok(mesh) = self.world.mesh(self.body) else {
            return (f32::NAN, 0);
        };
        let pos = &mesh.particles.pos;
        let (mut closest, mut pressed) = (f32::MAX, 0);
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                if self.rest[i].distance(self.rest[j]) > 2.0 * HEAP_THICKNESS {
                    let d = pos[i].distance(pos[j]);
                    closest = closest.min(d);
                    pressed += u32::from(d < 0.5 * HEAP_THICKNESS);
                }
            }
        }
        (closest, pressed)
    }

    /// Height of the highest particle in metres.
    pub fn top(&self) -> f32 {
        self.world.mesh(self.body).map_or(f32::NAN, |m| {
            m.particles.pos.iter().map(|p| p.y).fold(f32::MIN, f32::max)
        })
    }
}

/// A 0.5 m-radius soft sphere (icosphere, 642 surface particles and a centre, 1 kg) dropped from
/// 1 m onto a ground plane under the game default.
pub struct PeerSphere {
    world: World,
    body: BodyHandle,
    rest_volume: f32,
}

/// Radius of the peer sphere in metres.
pub const SPHERE_RADIUS: f32 = 0.5;
/// Height of the peer sphere's centre at the start, in metres.
pub const SPHERE_HEIGHT: f32 = 1.5;

impl PeerSphere {
    /// Builds the world: ground at y = 0, the sphere above it.
    pub fn new() -> Result<Self, String> {
        let shape = icosphere(3);
        let n = shape.positions.len() as f32;
        let desc = SoftBodyDesc {
            particle_mass: 0.9 / n,
            centre_mass: 0.1,
            surface: SpringKindParams::new(2000.0, 0.5),
            diagonal: SpringKindParams::new(2000.0, 0.5),
            volume: SpringKindParams::new(1000.0, 0.5),
            scale: SPHERE_RADIUS,
            translation: Vec3::new(0.0, SPHERE_HEIGHT, 0.0),
            ..SoftBodyDesc::default()
        };
        let body =
            build_soft_body(&shape.positions, &shape.indices, &desc).map_err(|e| e.to_string())?;
        let (world, body) = on_ground(
            StepConfig::game_default(),
            DeformableDesc::soft(body, 0.01, Material::DEFAULT),
        )?;
        let mut sphere = Self {
            world,
            body,
            rest_volume: 0.0,
        };
        sphere.rest_volume = sphere.volume();
        Ok(sphere)
    }

    /// One 1/60 s frame.
    pub fn step(&mut self) -> Result<(), String> {
        self.world.step(1.0 / 60.0).map_err(|e| e.to_string())
    }

    /// Enclosed volume over the volume at rest.
    pub fn volume_ratio(&self) -> f32 {
        self.volume() / self.rest_volume
    }

    /// Height of the centre particle in metres.
    pub fn centre_height(&self) -> f32 {
        // The builder puts the centre particle last.
        self.world
            .mesh(self.body)
            .ok()
            .and_then(|m| m.particles.pos.last())
            .map_or(f32::NAN, |p| p.y)
    }

    fn volume(&self) -> f32 {
        let (Ok(mesh), Ok(tris)) = (self.world.mesh(self.body), self.world.triangles(self.body))
        else {
            return f32::NAN;
        };
        let pos = &mesh.particles.pos;
        let v: f64 = tris
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (
                    pos[a as usize].as_dvec3(),
                    pos[b as usize].as_dvec3(),
                    pos[c as usize].as_dvec3(),
                );
                a.dot(b.cross(c))
            })
            .sum();
        (v / 6.0) as f32
    }
}
