//! Simulation state of a running scene and the player's controls. No GPU or web types.

mod balls;
mod bodies;
mod camera;
mod input;
mod level;

pub use balls::Ball;
pub use bodies::{add_jelly, BodyError, Deformable};
pub use camera::OrbitCamera;
pub use input::InputState;
pub use level::{box_collider, world_config};

use crate::physics::world::World;
use crate::physics::{hash_vec3s, HASH_SEED};
use crate::scene::{SceneDesc, TerrainGrid};
use std::sync::Arc;

/// Everything that changes while a scene runs.
#[derive(Clone, Debug)]
pub struct Game {
    /// The scene it was built from (static props are drawn straight from it).
    pub scene: SceneDesc,
    /// Every dynamic body and static collider.
    pub world: World,
    /// Dynamic spheres.
    pub balls: Vec<Ball>,
    /// Jellies and cloth.
    pub bodies: Vec<Deformable>,
    /// Height samples of the terrain, when the scene has one (shared with the renderer).
    pub terrain: Option<Arc<TerrainGrid>>,
    /// The view.
    pub camera: OrbitCamera,
}

impl Game {
    /// Builds the simulation state of a validated scene.
    pub fn new(scene: SceneDesc) -> Result<Self, BodyError> {
        let (mut world, terrain) = level::build_level(&scene)?;
        let bodies = bodies::add_bodies(&mut world, &scene)?;
        let balls = balls::add_balls(&mut world, &scene)?;
        let camera = OrbitCamera::from_desc(&scene.camera);
        Ok(Self {
            scene,
            world,
            balls,
            bodies,
            terrain: terrain.map(Arc::new),
            camera,
        })
    }

    /// Applies one frame's input (camera controls); called once per frame, not per step.
    pub fn update(&mut self, input: &InputState) {
        self.camera.apply(input);
    }

    /// Advances the simulation by one fixed step.
    pub fn step(&mut self, dt: f32) {
        if let Err(e) = self.world.step(dt) {
            // Only an absurd step fails (the clock never makes one); keep running, never crash.
            log::error!("physics step failed: {e}");
        }
    }

    /// Bit-exact hash of every body's state: equal natively and in wasm32 for the same scene
    /// and step count.
    pub fn state_hash(&self) -> u64 {
        let mut h = HASH_SEED;
        for body in &self.bodies {
            if let Ok(mesh) = self.world.mesh(body.handle) {
                let p = &mesh.particles;
                h = hash_vec3s(h, p.pos.iter().chain(&p.vel));
            }
        }
        for ball in &self.balls {
            if let Ok((p, v)) = self.world.position_velocity(ball.handle) {
                h = hash_vec3s(h, [&p, &v]);
            }
        }
        h
    }
}
