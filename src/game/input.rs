//! Input as plain data, filled by the platform shell once per frame.

use glam::Vec2;

/// What the player did since the last frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InputState {
    /// Camera orbit: x = yaw, y = pitch, in radians.
    pub orbit: Vec2,
    /// Zoom steps: positive moves the camera closer.
    pub zoom: f32,
}

impl InputState {
    /// Input with non-finite values replaced by zero, so a bad event cannot poison the camera.
    pub fn sanitized(&self) -> Self {
        let finite = |v: f32| if v.is_finite() { v } else { 0.0 };
        Self {
            orbit: Vec2::new(finite(self.orbit.x), finite(self.orbit.y)),
            zoom: finite(self.zoom),
        }
    }
}
