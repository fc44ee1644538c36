//! Simulation state of a running scene and the player's controls. No GPU or web types.

mod balls;
mod bodies;
mod camera;
pub mod dropper;
mod input;
mod level;

pub use balls::Ball;
pub use bodies::{add_jelly, BodyError, Deformable};
pub use camera::OrbitCamera;
pub use input::InputState;
pub use level::{box_collider, world_config};

use crate::physics::world::{World, WorldError};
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
    /// Jelly cubes the dropper has added.
    dropped: u32,
}

impl Game {
    /// Builds the simulation state of a validated scene.
    pub fn new(scene: SceneDesc) -> Result<Self, BodyError> {
        let (mut world, terrain) = level::build_level(&scene)?;
        let bodies = bodies::add_bodies(&mut world, &scene)?;
        let balls = balls::add_balls(&mut world, &scene)?;
        let camera = OrbitCamera::from_desc(&scene.camera);
        let initial = scene.dropper.as_ref().map_or(0, |d| d.initial);
        let mut game = Self {
            scene,
            world,
            balls,
            bodies,
            terrain: terrain.map(Arc::new),
            camera,
            dropped: 0,
        };
        game.drop_count(initial).map_err(|error| BodyError {
            body: "dropper.initial".into(),
            error,
        })?;
        Ok(game)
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

    /// Drops the scene's `dropper.count` more jelly cubes over its area, the first layer 0.6 m
    /// above the highest jelly particle there; returns how many were added (0 once
    /// `dropper.max_cubes` have been dropped). Fails when the scene has no dropper.
    pub fn drop_jellies(&mut self) -> Result<u32, String> {
        let count = match &self.scene.dropper {
            Some(d) => d.count,
            None => return Err(format!("scene `{}` has no dropper", self.scene.name)),
        };
        self.drop_count(count)
            .map_err(|e| format!("dropping jellies: {e}"))
    }

    /// Drops up to `count` cubes (none when the scene has no dropper).
    fn drop_count(&mut self, count: u32) -> Result<u32, WorldError> {
        let Some(d) = self.scene.dropper.clone() else {
            return Ok(0);
        };
        let count = count.min(d.max_cubes.saturating_sub(self.dropped));
        if count == 0 {
            return Ok(0);
        }
        let centre = glam::Vec2::from_array(d.centre);
        let mut top = 0.0f32;
        for body in self.bodies.iter().filter(|b| b.centre.is_some()) {
            if let Ok(mesh) = self.world.mesh(body.handle) {
                for p in &mesh.particles.pos {
                    let off = (glam::Vec2::new(p.x, p.z) - centre).abs();
                    if off.max_element() <= d.half_width + dropper::CUBE_SIZE {
                        top = top.max(p.y);
                    }
                }
            }
        }
        let base = top + 0.6 + 0.5 * dropper::CUBE_SIZE;
        dropper::drop_jellies(
            &mut self.world,
            &mut self.bodies,
            (count, self.dropped),
            (centre, d.half_width),
            base,
        )?;
        self.dropped += count;
        Ok(count)
    }

    /// Jelly cubes dropped so far by [`Game::drop_jellies`].
    pub fn dropped(&self) -> u32 {
        self.dropped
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
