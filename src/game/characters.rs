//! Animated characters standing in the scene: a built-in model playing one clip. Each fixed step
//! advances its clock; the pose is sampled once per frame, by the extraction.

use crate::model::{builtin_model, Model};
use crate::scene::SceneDesc;
use glam::{Mat4, Quat, Vec3};
use std::sync::Arc;

/// One character.
#[derive(Clone, Debug)]
pub struct Character {
    /// Its model (shared).
    pub model: Arc<Model>,
    /// The skinned mesh drawn (the model's first skinned one).
    pub mesh: usize,
    /// The clip playing (index into the model's clips).
    pub clip: usize,
    /// Seconds into the clip (looped).
    pub time: f32,
    /// Playback rate.
    pub speed: f32,
    /// Where it stands and faces.
    pub world_from_model: Mat4,
}

/// The scene's characters (the loader has checked models and clips exist).
pub fn add_characters(scene: &SceneDesc) -> Vec<Character> {
    scene
        .characters
        .iter()
        .filter_map(|c| {
            let model = builtin_model(&c.model)?;
            let clip = model.clip(&c.clip)?;
            let mesh = model.meshes.iter().position(|m| m.skinning.is_some())?;
            Some(Character {
                clip,
                mesh,
                time: c.time,
                speed: c.speed,
                world_from_model: Mat4::from_rotation_translation(
                    Quat::from_rotation_y(c.yaw_degrees.to_radians()),
                    Vec3::from(c.position),
                ),
                model,
            })
        })
        .collect()
}

impl Character {
    /// Advances its clip by one fixed step.
    pub fn step(&mut self, dt: f32) {
        let duration = self.model.clips[self.clip].duration.max(f32::EPSILON);
        self.time = (self.time + self.speed * dt).rem_euclid(duration);
    }
}
