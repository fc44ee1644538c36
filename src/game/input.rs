//! Input as plain data, filled by the platform shell once per frame (or by a replay per step).

use glam::Vec2;

/// What the player does this frame: held controls plus look and zoom since the last frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InputState {
    /// Movement stick: x = right, y = forward, each in -1..=1 (WASD gives -1, 0 or 1; a
    /// longer vector is shortened to length 1).
    pub movement: Vec2,
    /// Run (Shift) held.
    pub run: bool,
    /// Jump (Space) held: the player jumps whenever it stands on something.
    pub jump: bool,
    /// Look: x = yaw to the left, y = pitch upward, in radians, since the last frame.
    pub look: Vec2,
    /// Zoom steps since the last frame: positive moves the camera closer.
    pub zoom: f32,
    /// Throw a ball where the camera looks (F): once, this frame.
    pub throw: bool,
    /// Grab held (mouse button or touch): picks the jelly or cloth under `pointer` when pressed,
    /// drags it while held, lets go when released.
    pub grab: bool,
    /// The cursor, when it is over the view (with pointer lock: the centre of the view).
    pub pointer: Option<Pointer>,
}

/// A cursor position on the view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pointer {
    /// Normalised device coordinates: x right, y up, each -1..=1.
    pub ndc: Vec2,
    /// The view's width over its height.
    pub aspect: f32,
}

impl InputState {
    /// Input with non-finite values replaced by zero and the stick clamped to the unit disc, so
    /// a bad event cannot poison the game.
    pub fn sanitized(&self) -> Self {
        let finite = |v: f32| if v.is_finite() { v } else { 0.0 };
        let movement = Vec2::new(finite(self.movement.x), finite(self.movement.y));
        Self {
            movement: movement.clamp_length_max(1.0),
            run: self.run,
            jump: self.jump,
            look: Vec2::new(finite(self.look.x), finite(self.look.y)),
            zoom: finite(self.zoom),
            throw: self.throw,
            grab: self.grab,
            pointer: self.pointer.filter(|p| {
                p.ndc.is_finite()
                    && p.ndc.abs().max_element() <= 1.0
                    && p.aspect.is_finite()
                    && p.aspect > 0.0
            }),
        }
    }

    /// The held controls only (look, zoom and throw are per frame: a frame's later steps get
    /// none).
    pub fn held(&self) -> Self {
        Self {
            look: Vec2::ZERO,
            zoom: 0.0,
            throw: false,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitized_drops_non_finite_values_and_shortens_the_stick() {
        let input = InputState {
            movement: Vec2::new(3.0, 4.0),
            look: Vec2::new(f32::NAN, 0.5),
            zoom: f32::INFINITY,
            ..InputState::default()
        }
        .sanitized();
        assert!((input.movement.length() - 1.0).abs() < 1e-6);
        assert_eq!(input.look, Vec2::new(0.0, 0.5));
        assert_eq!(input.zoom, 0.0);
    }
}
