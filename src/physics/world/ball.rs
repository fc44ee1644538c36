//! Ball integration: exact ballistic motion split into moves shorter than half the radius, each
//! checked against the static colliders, so a fast ball cannot tunnel through a thin wall.

use glam::Vec3;

use super::body::Ball;
use super::desc::Material;
use super::statics::StaticCollider;

/// Most sub-moves per substep (a 100 m/s ball of 5 cm radius at 480 Hz needs 9).
const MAX_MOVES: u32 = 64;

/// Advances `ball` by `h` under `gravity`, resolving static contacts after every sub-move:
/// out of the wall, and bounced (or stopped, below `resting_speed`) if it was approaching.
pub(crate) fn advance(
    ball: &mut Ball,
    material: Material,
    statics: &[StaticCollider],
    gravity: Vec3,
    h: f32,
    resting_speed: f32,
) {
    let travel = (ball.vel * h).length() + gravity.length() * h * h;
    let moves = (travel / (0.5 * ball.radius))
        .ceil()
        .clamp(1.0, MAX_MOVES as f32);
    let dt = h / moves;
    for _ in 0..moves as u32 {
        // Exact for constant gravity, so an elastic ball keeps its energy.
        ball.pos += ball.vel * dt + gravity * (0.5 * dt * dt);
        ball.vel += gravity * dt;
        for s in statics {
            if !s.may_touch(ball.pos, ball.radius) {
                continue;
            }
            let Some(hit) = s.nearest(ball.pos, ball.radius) else {
                continue;
            };
            ball.pos += hit.normal * (ball.radius - hit.distance);
            let vn = ball.vel.dot(hit.normal);
            if vn < 0.0 {
                let e = material.combine(s.material).restitution;
                let bounce = if vn < -resting_speed { 1.0 + e } else { 1.0 };
                ball.vel -= hit.normal * (vn * bounce);
            }
        }
    }
}
