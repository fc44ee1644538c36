//! An orbit camera around a target point (the spring camera replaces it once there is a player).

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
        self.yaw += input.orbit.x;
        self.pitch = (self.pitch + input.orbit.y).clamp(MIN_PITCH, MAX_PITCH);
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
        let mut m = glam::camera::rh::proj::directx::perspective_infinite(
            self.fov_y,
            aspect.max(1e-3),
            self.near,
        );
        m.z_axis.z *= 1.0 - INFINITY_EPSILON;
        m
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
        };
        let mut cam = OrbitCamera::from_desc(&desc);
        let before = cam;
        cam.apply(&InputState {
            orbit: glam::Vec2::new(f32::NAN, f32::INFINITY),
            zoom: f32::NAN,
        });
        assert_eq!(cam, before);
        cam.apply(&InputState {
            orbit: glam::Vec2::new(0.0, 10.0),
            zoom: 1000.0,
        });
        assert_eq!(cam.pitch, MAX_PITCH);
        assert_eq!(cam.distance, MIN_DISTANCE);
    }
}
