//! Dynamic spheres bouncing on the ground: the simplest moving thing a scene can have.

use crate::scene::SceneDesc;
use glam::Vec3;

/// Dynamic spheres, structure-of-arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Balls {
    /// Centres, metres.
    pub pos: Vec<Vec3>,
    /// Velocities, m/s.
    pub vel: Vec<Vec3>,
    /// Radii, metres.
    pub radius: Vec<f32>,
    /// Restitution against the ground.
    pub restitution: Vec<f32>,
    /// Index of the scene sphere each ball came from (for its colour).
    pub scene_index: Vec<usize>,
}

impl Balls {
    /// The scene's spheres that have a velocity.
    pub fn from_scene(scene: &SceneDesc) -> Self {
        let mut balls = Self::default();
        for (i, s) in scene.spheres.iter().enumerate() {
            if let Some(v) = s.velocity {
                balls.pos.push(Vec3::from_array(s.centre));
                balls.vel.push(Vec3::from_array(v));
                balls.radius.push(s.radius);
                balls.restitution.push(s.restitution);
                balls.scene_index.push(i);
            }
        }
        balls
    }

    /// Symplectic Euler, then a bounce off the plane y = 0.
    pub fn step(&mut self, dt: f32, gravity: Vec3) {
        let iter = self
            .pos
            .iter_mut()
            .zip(&mut self.vel)
            .zip(&self.radius)
            .zip(&self.restitution);
        for (((p, v), r), e) in iter {
            *v += gravity * dt;
            *p += *v * dt;
            if p.y < *r {
                p.y = *r;
                if v.y < 0.0 {
                    v.y = -v.y * e;
                }
            }
        }
    }

    /// Kinetic plus potential energy per unit mass, summed (for tests).
    pub fn specific_energy(&self, gravity: Vec3) -> f32 {
        self.pos
            .iter()
            .zip(&self.vel)
            .map(|(p, v)| 0.5 * v.length_squared() - gravity.dot(*p))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_ball(restitution: f32) -> Balls {
        Balls {
            pos: vec![Vec3::new(0.0, 2.0, 0.0)],
            vel: vec![Vec3::ZERO],
            radius: vec![0.5],
            restitution: vec![restitution],
            scene_index: vec![0],
        }
    }

    #[test]
    fn ball_never_goes_below_ground_and_loses_energy_on_bounces() {
        let g = Vec3::new(0.0, -9.81, 0.0);
        let mut balls = one_ball(0.5);
        let start = balls.specific_energy(g);
        for _ in 0..2400 {
            balls.step(1.0 / 120.0, g);
            assert!(balls.pos[0].y >= 0.5);
        }
        assert!(balls.specific_energy(g) < 0.5 * start);
    }
}
