//! The view: an orbit camera around a fixed point (the test scenes) or the spring camera that
//! follows the player, and the projection both share.

use super::spring_camera::SpringCamera;
use super::InputState;
use crate::scene::CameraDesc;
use glam::{Mat4, Vec3};

/// Camera pose as yaw, pitch and distance around a target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// Point looked at.
    pub target: Vec3,
    /// Rotation about +Y, radians.
    pub yaw: f32,
    /// Elevation above the ground plane, radians.
    pub pitch: f32,
    /// Distance from target, metres.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Near plane, metres.
    pub near: f32,
}

/// Depth slack at infinity: a few steps of a 24-bit depth buffer.
const INFINITY_EPSILON: f32 = 4.0 / 16_777_216.0;
const MIN_PITCH: f32 = 0.05;
const MAX_PITCH: f32 = 1.5;
const MIN_DISTANCE: f32 = 1.0;
const MAX_DISTANCE: f32 = 60.0;

impl OrbitCamera {
    /// The pose a scene's camera description gives.
    pub fn from_desc(desc: &CameraDesc) -> Self {
        let target = Vec3::from_array(desc.target);
        let offset = Vec3::from_array(desc.eye) - target;
        let distance = offset.length();
        Self {
            target,
            yaw: offset.x.atan2(offset.z),
            pitch: (offset.y / distance).asin(),
            distance,
            fov_y: desc.fov_y_degrees.to_radians(),
            near: desc.near,
        }
    }

    /// Turns and zooms by one frame's input, within limits.
    pub fn apply(&mut self, input: &InputState) {
        let input = input.sanitized();
        self.yaw += input.look.x;
        self.pitch = (self.pitch + input.look.y).clamp(MIN_PITCH, MAX_PITCH);
        self.distance = (self.distance * 0.9f32.powf(input.zoom)).clamp(MIN_DISTANCE, MAX_DISTANCE);
    }

    /// World-space eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, cy * cp)
    }

    /// View matrix.
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Projection with an infinite far plane, depth 0..1 (WebGPU clip space, NDC y up:
    /// glam's `directx` convention). Depth is scaled by 1 - `INFINITY_EPSILON` so points at
    /// infinity (extruded shadow volumes, w = 0) land just inside the far plane rather than on
    /// it, where clipping would cut holes in the volumes (Lengyel's tweaked infinite projection).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        projection(self.fov_y, self.near, aspect)
    }
}

fn projection(fov_y: f32, near: f32, aspect: f32) -> Mat4 {
    let mut m =
        glam::camera::rh::proj::directx::perspective_infinite(fov_y, aspect.max(1e-3), near);
    m.z_axis.z *= 1.0 - INFINITY_EPSILON;
    m
}

/// The scene's camera: an orbit camera or the spring camera.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraRig {
    /// Orbits a fixed target.
    Orbit(OrbitCamera),
    /// Follows the player on a spring.
    Spring(SpringCamera),
}

impl CameraRig {
    /// Mouse look and wheel, once per frame.
    pub fn apply(&mut self, input: &InputState) {
        match self {
            Self::Orbit(c) => c.apply(input),
            Self::Spring(c) => c.apply(input),
        }
    }

    /// World-space eye position.
    pub fn eye(&self) -> Vec3 {
        match self {
            Self::Orbit(c) => c.eye(),
            Self::Spring(c) => c.pos,
        }
    }

    /// The point looked at.
    pub fn target(&self) -> Vec3 {
        match self {
            Self::Orbit(c) => c.target,
            Self::Spring(c) => c.target,
        }
    }

    /// View matrix.
    pub fn view_from_world(&self) -> Mat4 {
        match self {
            Self::Orbit(c) => c.view_from_world(),
            Self::Spring(c) => c.view_from_world(),
        }
    }

    /// Projection (see [`OrbitCamera::clip_from_view`]).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        match self {
            Self::Orbit(c) => c.clip_from_view(aspect),
            Self::Spring(c) => projection(c.fov_y, c.near, aspect),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_round_trips_the_scene_eye() {
        let desc = CameraDesc {
            eye: [3.0, 2.0, 4.0],
            target: [0.5, 1.0, 0.0],
            fov_y_degrees: 50.0,
            near: 0.1,
            mode: None,
            spring: Default::default(),
        };
        let cam = OrbitCamera::from_desc(&desc);
        assert!(cam.eye().distance(Vec3::from_array(desc.eye)) < 1e-5);
    }

    #[test]
    fn nan_input_is_ignored_and_limits_hold() {
        let desc = CameraDesc {
            eye: [0.0, 2.0, 5.0],
            target: [0.0; 3],
            fov_y_degrees: 50.0,
            near: 0.1,
            mode: None,
            spring: Default::default(),
        };
        let mut cam = OrbitCamera::from_desc(&desc);
        let before = cam;
        cam.apply(&InputState {
            look: glam::Vec2::new(f32::NAN, f32::INFINITY),
            zoom: f32::NAN,
            ..InputState::default()
        });
        assert_eq!(cam, before);
        cam.apply(&InputState {
            look: glam::Vec2::new(0.0, 10.0),
            zoom: 1000.0,
            ..InputState::default()
        });
        assert_eq!(cam.pitch, MAX_PITCH);
        assert_eq!(cam.distance, MIN_DISTANCE);
    }
}
