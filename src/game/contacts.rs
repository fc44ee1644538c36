//! Interim particle contacts: project particles out of the ground plane and the scene's static
//! spheres and boxes, removing the inward velocity and damping the sliding one. The collision
//! world of issue 4 (edges, resting contact, body-body) replaces this.

use crate::physics::Particles;
use crate::scene::SceneDesc;
use glam::{Quat, Vec3};

/// Fraction of tangential velocity kept per contact step.
const SLIDE_KEEP: f32 = 0.9;

#[derive(Clone, Copy, Debug, PartialEq)]
struct StaticBox {
    centre: Vec3,
    half: Vec3,
    rotation: Quat,
}

/// The static shapes particles collide with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StaticColliders {
    spheres: Vec<(Vec3, f32)>,
    boxes: Vec<StaticBox>,
}

impl StaticColliders {
    /// The ground, static spheres and boxes of a scene.
    pub fn from_scene(scene: &SceneDesc) -> Self {
        let spheres = scene
            .spheres
            .iter()
            .filter(|s| s.velocity.is_none())
            .map(|s| (Vec3::from_array(s.centre), s.radius))
            .collect();
        let boxes = scene
            .boxes
            .iter()
            .map(|b| StaticBox {
                centre: Vec3::from_array(b.centre),
                half: Vec3::from_array(b.half_extents),
                rotation: Quat::from_rotation_y(b.yaw_degrees.to_radians()),
            })
            .collect();
        Self { spheres, boxes }
    }

    /// Pushes every free particle out of every collider by `thickness`.
    pub fn resolve(&self, particles: &mut Particles, thickness: f32) {
        let free = particles.inv_mass.iter().map(|&w| w > 0.0);
        for ((p, v), is_free) in particles
            .pos
            .iter_mut()
            .zip(particles.vel.iter_mut())
            .zip(free)
        {
            if !is_free {
                continue;
            }
            if p.y < thickness {
                p.y = thickness;
                push_out(v, Vec3::Y);
            }
            for &(c, r) in &self.spheres {
                let d = *p - c;
                let reach = r + thickness;
                if d.length_squared() < reach * reach {
                    let n = d.normalize_or(Vec3::Y);
                    *p = c + n * reach;
                    push_out(v, n);
                }
            }
            for b in &self.boxes {
                let local = b.rotation.inverse() * (*p - b.centre);
                let depth = b.half + Vec3::splat(thickness) - local.abs();
                if depth.min_element() > 0.0 {
                    // Leave through the nearest face.
                    let axis = if depth.x <= depth.y && depth.x <= depth.z {
                        0
                    } else if depth.y <= depth.z {
                        1
                    } else {
                        2
                    };
                    let mut n = Vec3::ZERO;
                    n[axis] = if local[axis] >= 0.0 { 1.0 } else { -1.0 };
                    let mut moved = local;
                    moved[axis] = n[axis] * (b.half[axis] + thickness);
                    *p = b.centre + b.rotation * moved;
                    push_out(v, b.rotation * n);
                }
            }
        }
    }
}

fn push_out(v: &mut Vec3, n: Vec3) {
    let vn = v.dot(n);
    let normal_part = if vn < 0.0 { n * vn } else { Vec3::ZERO };
    let tangential = *v - n * vn;
    *v = (*v - normal_part - tangential) + tangential * SLIDE_KEEP;
}
