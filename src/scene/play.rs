//! The scene file's playable parts: the player and the third-person spring camera.

use serde::Deserialize;

/// The player: a kinematic capsule the controls drive.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a player object with keys spawn, yaw_degrees, radius, height, mass, walk_speed, run_speed, jump_speed, slope_limit_degrees, color, model"
)]
pub struct PlayerDesc {
    /// Where its feet stand at the start, metres.
    pub spawn: [f32; 3],
    /// Facing at the start, degrees about +Y (0 faces -Z).
    #[serde(default)]
    pub yaw_degrees: f32,
    /// Capsule radius, metres.
    #[serde(default = "default_radius")]
    pub radius: f32,
    /// Total height, metres (more than twice the radius).
    #[serde(default = "default_height")]
    pub height: f32,
    /// Mass the bodies it pushes feel, kg: a heavier jelly slows it down more.
    #[serde(default = "default_mass")]
    pub mass: f32,
    /// Walking speed, m/s.
    #[serde(default = "default_walk")]
    pub walk_speed: f32,
    /// Running speed (Shift), m/s.
    #[serde(default = "default_run")]
    pub run_speed: f32,
    /// Take-off speed of a jump, m/s (1.3 m high under 9.81 m/s² at 5 m/s).
    #[serde(default = "default_jump")]
    pub jump_speed: f32,
    /// Steepest ground it can walk up, degrees; steeper slopes block it like walls.
    #[serde(default = "default_slope")]
    pub slope_limit_degrees: f32,
    /// sRGB colour of the capsule.
    #[serde(default = "default_colour")]
    pub color: [f32; 3],
    /// A model drawn in place of the capsule (a built-in name or a glTF path): scaled to
    /// `height`, its idle, walk, run and jump clips follow the player's speed and jumps.
    #[serde(default)]
    pub model: Option<String>,
}

fn default_radius() -> f32 {
    0.3
}
fn default_height() -> f32 {
    1.6
}
fn default_mass() -> f32 {
    30.0
}
fn default_walk() -> f32 {
    3.0
}
fn default_run() -> f32 {
    6.0
}
fn default_jump() -> f32 {
    5.0
}
fn default_slope() -> f32 {
    40.0
}
fn default_colour() -> [f32; 3] {
    [0.25, 0.45, 0.85]
}

/// Which camera a scene uses.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CameraMode {
    /// Orbits `camera.target` (mouse drag, wheel): the test scenes' camera.
    Orbit,
    /// The seed's spring camera following the player (needs a `player`).
    Spring,
}

/// The seed's third-person camera (its Appendix A): a point mass tied to the player's head by a
/// spring of natural length `length`, stiffness and axial damping, acting on the camera only.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    default,
    deny_unknown_fields,
    expecting = "a spring object with keys length, stiffness, damping, mass, gravity, friction, radius, pitch_degrees, head"
)]
pub struct SpringDesc {
    /// Natural length: the distance at which the spring pulls no more, metres.
    pub length: f32,
    /// Spring constant, N/m.
    pub stiffness: f32,
    /// Axial damping, N s/m (on the relative velocity along the spring).
    pub damping: f32,
    /// Camera mass, kg.
    pub mass: f32,
    /// How much gravity the camera feels (0 = none, 1 = full).
    pub gravity: f32,
    /// Coulomb friction coefficient where the camera touches the ground or a wall.
    pub friction: f32,
    /// Collision radius, metres: the camera never ends a step nearer a surface.
    pub radius: f32,
    /// Starting elevation above the player, degrees.
    pub pitch_degrees: f32,
    /// Height of the point looked at above the player's feet, as a fraction of its height.
    pub head: f32,
}

impl Default for SpringDesc {
    fn default() -> Self {
        Self {
            length: 4.5,
            stiffness: 60.0,
            damping: 12.0,
            mass: 1.0,
            gravity: 0.0,
            friction: 0.3,
            radius: 0.25,
            pitch_degrees: 20.0,
            head: 0.9,
        }
    }
}
