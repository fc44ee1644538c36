//! The seed's third-person camera (Appendix A, "Applications: 3rd-Person Camera"): a physics
//! object with mass, position, velocity and force, tied to the player's head by the seed's
//! spring with a natural length and axial damping,
//!
//! `F = -(k (l - L0) + b (v_rel . chi)) chi`,
//!
//! acting on the camera only (the seed's one-way spring: the player never feels it), with
//! optional gravity and ground friction, stepped with the game's fixed step, looking at the head.
//! The seed's spring holds only the distance: a camera dragged behind a walking player trails
//! down to head height, and one that stops moves freely round the head. So the same spring
//! (stiffness on the arc length, damping on the velocity across the spring) also holds the pitch
//! and the yaw the mouse chose: walls and the player's walking push the camera about, it comes
//! back.
//! It collides: after each step it is pushed out of static colliders and deforming bodies, and
//! when a wall comes between it and the player it moves in front of the wall. The wheel changes
//! the natural length.

use super::surface::nearest_surface;
use super::{wrap_angle, Deformable, InputState};
use crate::physics::world::World;
use crate::scene::SpringDesc;
use glam::{Mat4, Vec2, Vec3};

/// Pitch limits of the camera about the head (radians): never under the feet, never overhead.
const MIN_PITCH: f32 = -0.6;
const MAX_PITCH: f32 = 1.35;
const MIN_LENGTH: f32 = 1.0;
const MAX_LENGTH: f32 = 30.0;
/// Push-out passes per step (a corner of two walls takes two).
const PUSH_PASSES: usize = 8;

/// `v` turned by `angle` about +Y (as `Quat::from_rotation_y`, with libm's sine so the page and
/// native runs agree bit for bit).
fn yaw_by(v: Vec3, angle: f32) -> Vec3 {
    let (s, c) = (libm::sinf(angle), libm::cosf(angle));
    Vec3::new(v.x * c + v.z * s, v.y, -v.x * s + v.z * c)
}

/// The spring camera's state.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringCamera {
    /// Eye position, metres.
    pub pos: Vec3,
    /// Velocity, m/s.
    pub vel: Vec3,
    /// Point looked at (the player's head), metres.
    pub target: Vec3,
    /// The spring's natural length now (the wheel changes it), metres.
    pub length: f32,
    /// Elevation the camera is held at above the head, radians (mouse look changes it).
    pub pitch: f32,
    /// Direction (about +Y, from the head) the camera is held at, radians (mouse look changes
    /// it; walls and the player's walking do not).
    pub yaw: f32,
    /// Parameters from the scene.
    pub desc: SpringDesc,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Near plane, metres.
    pub near: f32,
}

impl SpringCamera {
    /// A camera at rest behind `head`, opposite `facing`, at the spring's natural length.
    pub fn new(desc: &SpringDesc, head: Vec3, facing: Vec3, fov_y: f32, near: f32) -> Self {
        let pitch = desc.pitch_degrees.to_radians();
        let back = -facing.normalize_or(Vec3::NEG_Z);
        let dir = back * libm::cosf(pitch) + Vec3::Y * libm::sinf(pitch);
        Self {
            pos: head + dir * desc.length,
            vel: Vec3::ZERO,
            target: head,
            length: desc.length,
            pitch,
            yaw: libm::atan2f(back.x, back.z),
            desc: desc.clone(),
            fov_y,
            near,
        }
    }

    /// Mouse look and wheel, once per frame: turns the camera about the head, within limits.
    pub fn apply(&mut self, input: &InputState) {
        let input = input.sanitized();
        if input.look == glam::Vec2::ZERO && input.zoom == 0.0 {
            // Nothing to do, and recomputing the place from its angles would round it: a frame
            // without input must leave the state as it is (the page draws a varying number of
            // frames per step; its state must not depend on them).
            return;
        }
        self.length = (self.length * libm::powf(0.9, input.zoom)).clamp(MIN_LENGTH, MAX_LENGTH);
        let offset = self.pos - self.target;
        let dist = offset.length();
        if dist < 1e-4 {
            return;
        }
        let pitch = libm::asinf((offset.y / dist).clamp(-1.0, 1.0));
        let new_pitch = (pitch + input.look.y).clamp(MIN_PITCH, MAX_PITCH);
        self.pitch = (self.pitch + input.look.y).clamp(MIN_PITCH, MAX_PITCH);
        self.yaw = wrap_angle(self.yaw + input.look.x);
        let yawed = yaw_by(offset, input.look.x);
        let flat = Vec3::new(yawed.x, 0.0, yawed.z).normalize_or(Vec3::Z);
        let (sin, cos) = (libm::sinf(new_pitch), libm::cosf(new_pitch));
        self.pos = self.target + (flat * cos + Vec3::Y * sin) * dist;
        self.vel = yaw_by(self.vel, input.look.x);
    }

    /// One fixed step: the spring force from the head (moving at `head_vel`), gravity, then the
    /// collisions.
    pub fn step(
        &mut self,
        head: Vec3,
        head_vel: Vec3,
        world: &World,
        bodies: &[Deformable],
        dt: f32,
    ) {
        self.target = head;
        let d = &self.desc;
        let offset = self.pos - head;
        let l = offset.length();
        let chi = offset.try_normalize().unwrap_or(Vec3::Y);
        let flat = Vec3::new(chi.x, 0.0, chi.z)
            .try_normalize()
            .unwrap_or(Vec3::Z);
        let theta = libm::asinf(chi.y.clamp(-1.0, 1.0));
        // Unit directions of growing pitch and of yaw.
        let up = flat * -chi.y + Vec3::Y * Vec2::new(chi.x, chi.z).length();
        let side = Vec3::Y.cross(flat);
        let phi = libm::atan2f(flat.x, flat.z);
        let arc = self.length * Vec2::new(chi.x, chi.z).length();
        let v_rel = self.vel - head_vel;
        let spring = -(d.stiffness * (l - self.length) + d.damping * v_rel.dot(chi)) * chi
            - (d.stiffness * self.length * (theta - self.pitch) + d.damping * v_rel.dot(up)) * up
            - (d.stiffness * arc * wrap_angle(phi - self.yaw) + d.damping * v_rel.dot(side)) * side;
        let gravity = world.config().step.environment.gravity * d.gravity;
        // Semi-implicit Euler: the velocity first, then the position with it.
        self.vel += (spring / d.mass + gravity) * dt;
        self.pos += self.vel * dt;
        self.keep_sight(head, world);
        self.push_out(world, bodies);
    }

    /// A wall between the head and the camera: the camera moves in front of it.
    fn keep_sight(&mut self, head: Vec3, world: &World) {
        let r = self.desc.radius;
        let Some((t, _)) = world.cast_statics(head, self.pos) else {
            return;
        };
        let offset = self.pos - head;
        let len = offset.length();
        let dir = offset / len.max(1e-6);
        let keep = (t * len - r).max(0.0);
        self.pos = head + dir * keep;
        // Moving on into the wall would only be undone next step.
        self.vel -= dir * self.vel.dot(dir).max(0.0);
    }

    /// Out of statics and deforming bodies, losing the velocity into them (and some sliding
    /// velocity to friction).
    fn push_out(&mut self, world: &World, bodies: &[Deformable]) {
        let r = self.desc.radius;
        for _ in 0..PUSH_PASSES {
            let Some((dist, n)) = nearest_surface(world, bodies, self.pos, r) else {
                break;
            };
            self.pos += n * (r - dist);
            let vn = self.vel.dot(n);
            if vn < 0.0 {
                self.vel -= n * vn;
                let vt = self.vel;
                let slow = (self.desc.friction * -vn).min(vt.length());
                self.vel -= vt.normalize_or_zero() * slow;
            }
        }
    }

    /// View matrix: looking from the camera at the head.
    pub fn view_from_world(&self) -> Mat4 {
        let up = if (self.target - self.pos).normalize_or_zero().y.abs() > 0.999 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        glam::camera::rh::view::look_at_mat4(self.pos, self.target, up)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::box_collider;
    use crate::physics::world::WorldConfig;
    use crate::scene::BoxDesc;

    const DT: f32 = 1.0 / 120.0;

    fn world_with_wall() -> World {
        let mut world = World::new(WorldConfig::default()).expect("world");
        let wall = BoxDesc {
            centre: [0.0, 1.5, 2.0],
            half_extents: [3.0, 1.5, 0.1],
            yaw_degrees: 0.0,
            pitch_degrees: 0.0,
            color: [0.5; 3],
            casts_shadow: true,
        };
        world.add_trimesh(&box_collider(&wall)).expect("wall");
        world
    }

    #[test]
    fn a_wall_between_head_and_camera_brings_the_camera_in_front_of_it() {
        let world = world_with_wall();
        let head = Vec3::new(0.0, 1.5, 0.0);
        // Facing -z: the camera starts 4.5 m behind, on the far side of the wall at z = 2.
        let mut cam = SpringCamera::new(&SpringDesc::default(), head, Vec3::NEG_Z, 0.9, 0.1);
        assert!(cam.pos.z > 2.1);
        cam.step(head, Vec3::ZERO, &world, &[], DT);
        let r = cam.desc.radius;
        assert!(cam.pos.z <= 1.9 - r + 1e-4, "camera at z {}", cam.pos.z);
        assert!(world.cast_statics(cam.pos, head).is_none());
    }

    #[test]
    fn following_a_walking_head_it_settles_behind_at_length_and_pitch() {
        let world = World::new(WorldConfig::default()).expect("world");
        let desc = SpringDesc::default();
        let mut head = Vec3::new(0.0, 1.5, 0.0);
        let mut cam = SpringCamera::new(&desc, head, Vec3::NEG_Z, 0.9, 0.1);
        let walk = Vec3::new(0.0, 0.0, -3.0);
        let (mut longest, mut shortest, mut settled) = (0.0f32, f32::MAX, 0);
        for step in 0..600 {
            let v = if step < 240 { walk } else { Vec3::ZERO };
            head += v * DT;
            cam.step(head, v, &world, &[], DT);
            let l = cam.pos.distance(head);
            longest = longest.max(l);
            if step >= 240 {
                shortest = shortest.min(l);
                if (l - desc.length).abs() > 0.05 {
                    settled = step - 240;
                }
            }
        }
        println!(
            "spring camera at 3 m/s: stretched to {longest:.3} m; after the stop down to \
             {shortest:.3} m, within 5 cm of {} m after {settled} steps",
            desc.length
        );
        let d = cam.pos - head;
        let pitch = (d.y / d.length()).asin().to_degrees();
        assert!(
            (d.length() - desc.length).abs() < 0.01,
            "rests at {}",
            d.length()
        );
        assert!((pitch - desc.pitch_degrees).abs() < 0.5, "pitch {pitch}");
        assert!(d.z > 0.0, "not behind");
        // Lag while walking at 3 m/s, and no wild overshoot after the stop.
        assert!(longest < 1.25 * desc.length, "stretched to {longest}");
    }
}
