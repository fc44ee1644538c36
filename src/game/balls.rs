//! Dynamic spheres (balls to throw): rigid balls in the collision world.

use super::BodyError;
use crate::physics::world::{BodyHandle, Material, SphereDesc, World};
use crate::scene::SceneDesc;
use glam::Vec3;

/// One ball: its handle in the world and the scene sphere it came from (for its look).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// The body in [`crate::game::Game::world`].
    pub handle: BodyHandle,
    /// Radius, metres.
    pub radius: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// Whether it casts shadows.
    pub casts_shadow: bool,
}

/// Adds the scene's spheres that have a velocity as balls.
pub fn add_balls(world: &mut World, scene: &SceneDesc) -> Result<Vec<Ball>, BodyError> {
    let mut balls = Vec::new();
    for (i, s) in scene.spheres.iter().enumerate() {
        let Some(v) = s.velocity else { continue };
        let desc = SphereDesc {
            position: Vec3::from_array(s.centre),
            velocity: Vec3::from_array(v),
            radius: s.radius,
            mass: s.mass,
            material: Material {
                restitution: s.restitution,
                friction: scene.materials.balls.friction,
            },
        };
        let handle = world.add_sphere(&desc).map_err(|error| BodyError {
            body: format!("spheres[{i}]"),
            error,
        })?;
        balls.push(Ball {
            handle,
            radius: s.radius,
            color: s.color,
            casts_shadow: s.casts_shadow,
        });
    }
    Ok(balls)
}
