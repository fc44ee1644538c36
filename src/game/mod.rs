//! Simulation state of a running scene and the player's controls. No GPU or web types.

mod balls;
mod bodies;
mod camera;
mod contacts;
mod input;

pub use balls::Balls;
pub use bodies::{Bodies, BodyError, Deformable};
pub use camera::OrbitCamera;
pub use input::InputState;

use crate::scene::SceneDesc;
use glam::Vec3;

/// Everything that changes while a scene runs.
#[derive(Clone, Debug)]
pub struct Game {
    /// The scene it was built from (static props are drawn straight from it).
    pub scene: SceneDesc,
    /// Dynamic spheres.
    pub balls: Balls,
    /// Jellies and cloth.
    pub bodies: Bodies,
    /// The view.
    pub camera: OrbitCamera,
    gravity: Vec3,
}

impl Game {
    /// Builds the simulation state of a validated scene.
    pub fn new(scene: SceneDesc) -> Result<Self, BodyError> {
        let balls = Balls::from_scene(&scene);
        let bodies = Bodies::from_scene(&scene)?;
        let camera = OrbitCamera::from_desc(&scene.camera);
        let gravity = Vec3::from_array(scene.world.gravity);
        Ok(Self {
            scene,
            balls,
            bodies,
            camera,
            gravity,
        })
    }

    /// Applies one frame's input (camera controls); called once per frame, not per step.
    pub fn update(&mut self, input: &InputState) {
        self.camera.apply(input);
    }

    /// Advances the simulation by one fixed step.
    pub fn step(&mut self, dt: f32) {
        self.balls.step(dt, self.gravity);
        if let Err(e) = self.bodies.step() {
            // Only a mesh edited into inconsistency fails; keep running rather than crash.
            log::error!("physics step failed: {e}");
        }
    }
}
