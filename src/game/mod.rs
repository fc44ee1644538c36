//! Simulation state of a running scene and the player's controls. No GPU or web types.

mod balls;
mod camera;
mod input;

pub use balls::Balls;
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
    /// The view.
    pub camera: OrbitCamera,
    gravity: Vec3,
}

impl Game {
    /// Builds the simulation state of a validated scene.
    pub fn new(scene: SceneDesc) -> Self {
        let balls = Balls::from_scene(&scene);
        let camera = OrbitCamera::from_desc(&scene.camera);
        let gravity = Vec3::from_array(scene.world.gravity);
        Self {
            scene,
            balls,
            camera,
            gravity,
        }
    }

    /// Applies one frame's input (camera controls); called once per frame, not per step.
    pub fn update(&mut self, input: &InputState) {
        self.camera.apply(input);
    }

    /// Advances the simulation by one fixed step.
    pub fn step(&mut self, dt: f32) {
        self.balls.step(dt, self.gravity);
    }
}
