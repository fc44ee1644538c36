//! Forces from the surroundings, and the range checks shared by all parameters.

use glam::Vec3;

use super::PhysicsError;

/// External forces applied to every free particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Environment {
    /// Gravitational acceleration in m/s^2 (Y up, so usually `(0, -9.81, 0)`).
    pub gravity: Vec3,
    /// Linear air drag as a rate in 1/s: each free particle feels the acceleration `-air_drag * v`.
    /// Expressing it per unit mass keeps light and heavy particles falling alike.
    pub air_drag: f32,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            air_drag: 0.0,
        }
    }
}

impl Environment {
    /// No gravity and no drag.
    pub const NONE: Self = Self {
        gravity: Vec3::ZERO,
        air_drag: 0.0,
    };

    /// Checks that every field is finite and the drag is not negative.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        for c in self.gravity.to_array() {
            finite("gravity", c)?;
        }
        non_negative("air_drag", self.air_drag)
    }
}

/// Rejects NaN and infinity.
pub(crate) fn finite(name: &'static str, value: f32) -> Result<(), PhysicsError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PhysicsError::InvalidParameter {
            name,
            value: value.into(),
            expected: "finite",
        })
    }
}

/// Accepts finite values >= 0.
pub(crate) fn non_negative(name: &'static str, value: f32) -> Result<(), PhysicsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PhysicsError::InvalidParameter {
            name,
            value: value.into(),
            expected: "finite and >= 0",
        })
    }
}

/// Accepts finite values > 0.
pub(crate) fn positive(name: &'static str, value: f32) -> Result<(), PhysicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PhysicsError::InvalidParameter {
            name,
            value: value.into(),
            expected: "finite and > 0",
        })
    }
}
