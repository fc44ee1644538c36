//! The player: a character controller on the world's kinematic capsule.
//!
//! Each fixed step the controller turns the held controls into a velocity, moves the capsule in
//! short sub-moves and pushes it out of every static collider it entered (walkable ground lifts
//! it straight up, so it stands still on slopes; steeper surfaces push it sideways, like walls).
//! The world then sweeps the capsule through the soft bodies and balls, which it pushes with
//! contact impulses; what they push back with comes to the player as a change of momentum, so a
//! jelly carries its weight and a heavy one slows it down.

use super::{wrap_angle, InputState};
use crate::physics::world::{BodyHandle, CapsuleDesc, Material, World, WorldError};
use crate::scene::PlayerDesc;
use glam::{Vec2, Vec3};

/// Speed change per second towards the wished velocity on the ground and in the air (m/s²).
const GROUND_ACCEL: f32 = 30.0;
const AIR_ACCEL: f32 = 6.0;
/// Turning speed of the facing, radians per second.
const TURN_RATE: f32 = 10.0;
/// Longest sub-move, as a fraction of the radius: the capsule cannot skip a wall.
const SUB_MOVE: f32 = 0.4;
/// Push-out passes per sub-move (a corner takes two).
const PUSH_PASSES: usize = 4;
/// Sample spheres along the capsule's core: a horizontal edge between two cannot reach far in.
const SAMPLES: usize = 5;
/// How far down the controller looks for ground under a walking player (stairs, slopes).
const SNAP: f32 = 0.06;
/// Depth left after the push-out that counts as wedged (metres).
const STUCK: f32 = 0.01;
/// Share of its weight a body must carry, per step, to count as ground.
const SUPPORT: f32 = 0.4;
/// Rate (1/s) at which the legs absorb bouncing on a soft body: a 30 kg player on a light
/// jelly's springs would otherwise bob for ever (the jelly's own damping is made for its mass).
const KNEES: f32 = 4.0;

/// The player's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Player {
    /// Its capsule in [`crate::game::Game::world`].
    pub handle: BodyHandle,
    /// Capsule centre, metres.
    pub pos: Vec3,
    /// Velocity, m/s (after the bodies' push-back: what the next step starts from).
    pub vel: Vec3,
    /// How fast it actually moved in the last step (its path over the step), m/s.
    pub motion: Vec3,
    /// Facing, radians about +Y (0 faces -Z).
    pub yaw: f32,
    /// Whether it stood on something at the end of the last step.
    pub on_ground: bool,
    /// Half the core segment, metres.
    pub half_height: f32,
    /// Radius, metres.
    pub radius: f32,
    desc: PlayerDesc,
    /// Cosine of the slope limit: ground whose normal is at least this upright is walkable.
    walkable: f32,
    /// Whether the last step stood on static ground (the bodies' share comes after the step).
    on_static: bool,
}

impl Player {
    /// Adds the player's capsule to the world.
    pub fn new(
        world: &mut World,
        desc: &PlayerDesc,
        material: Material,
    ) -> Result<Self, WorldError> {
        let half_height = 0.5 * desc.height - desc.radius;
        let pos = Vec3::from_array(desc.spawn) + Vec3::Y * (half_height + desc.radius);
        let handle = world.add_capsule(&CapsuleDesc {
            position: pos,
            velocity: Vec3::ZERO,
            half_height,
            radius: desc.radius,
            material,
        })?;
        Ok(Self {
            handle,
            pos,
            vel: Vec3::ZERO,
            motion: Vec3::ZERO,
            yaw: desc.yaw_degrees.to_radians(),
            on_ground: false,
            half_height,
            radius: desc.radius,
            walkable: libm::cosf(desc.slope_limit_degrees.to_radians()),
            desc: desc.clone(),
            on_static: false,
        })
    }

    /// Where its feet are.
    pub fn feet(&self) -> Vec3 {
        self.pos - Vec3::Y * (self.half_height + self.radius)
    }

    /// Total height, metres.
    pub fn height(&self) -> f32 {
        self.desc.height
    }

    /// Mass, kg.
    pub fn mass(&self) -> f32 {
        self.desc.mass
    }

    /// sRGB colour.
    pub fn color(&self) -> [f32; 3] {
        self.desc.color
    }

    /// Unit vector it faces. (The game's angles go through libm: the same bits natively and in
    /// wasm, which the state hash needs.)
    pub fn facing(&self) -> Vec3 {
        Vec3::new(-libm::sinf(self.yaw), 0.0, -libm::cosf(self.yaw))
    }

    /// Before the world steps: velocity from the controls (`forward` is the camera's horizontal
    /// look direction), the move against the static colliders, and the capsule's path for the
    /// world's step.
    pub fn control(&mut self, input: &InputState, forward: Vec2, world: &mut World, dt: f32) {
        let gravity = world.config().step.environment.gravity;
        let forward = forward.try_normalize().unwrap_or(Vec2::new(0.0, -1.0));
        let right = Vec2::new(-forward.y, forward.x);
        let stick = input.movement.clamp_length_max(1.0);
        let speed = if input.run {
            self.desc.run_speed
        } else {
            self.desc.walk_speed
        };
        let wish = (right * stick.x + forward * stick.y) * speed;
        let horizontal = Vec2::new(self.vel.x, self.vel.z);
        let accel = if self.on_ground {
            GROUND_ACCEL
        } else {
            AIR_ACCEL
        };
        let change = (wish - horizontal).clamp_length_max(accel * dt);
        (self.vel.x, self.vel.z) = (horizontal.x + change.x, horizontal.y + change.y);
        if wish.length_squared() > 1e-6 {
            let target = libm::atan2f(-wish.x, -wish.y);
            let turn = wrap_angle(target - self.yaw);
            self.yaw = wrap_angle(self.yaw + turn.clamp(-TURN_RATE * dt, TURN_RATE * dt));
        }
        let jumping = self.on_ground && input.jump;
        if jumping {
            self.vel.y = self.vel.y.max(0.0) + self.desc.jump_speed;
        }
        self.vel += gravity * dt;
        let start = self.pos;
        let delta = self.vel * dt;
        let moves = (delta.length() / (SUB_MOVE * self.radius))
            .ceil()
            .clamp(1.0, 32.0);
        self.on_static = false;
        let stuck_at_start = self.penetration(world) > STUCK;
        for _ in 0..moves as u32 {
            let before = self.pos;
            self.pos += delta / moves;
            self.push_out(world);
            if !stuck_at_start && self.penetration(world) > STUCK {
                // Wedged (a gap narrower than the capsule, a corner): the pushes disagree, and
                // following them would shoot it through. Stay where it was.
                self.pos = before;
                (self.vel.x, self.vel.z) = (0.0, 0.0);
                break;
            }
        }
        if self.on_ground && !jumping && !self.on_static && self.vel.y <= 0.0 {
            // Walking down a slope or off a small step: keep the feet on the ground.
            let before = (self.pos, self.vel);
            self.pos.y -= SNAP + horizontal.length() * dt;
            self.push_out(world);
            if !self.on_static {
                (self.pos, self.vel) = before;
            }
        }
        // The world sweeps the capsule from where it was to where it now is during its step.
        let path = (self.pos - start) / dt;
        self.motion = path;
        if let Err(e) = world.set_capsule(self.handle, start, path) {
            log::error!("player capsule: {e}");
        }
    }

    /// After the world steps: the bodies' push-back changes the player's momentum, and a body
    /// that carried enough of its weight counts as ground.
    pub fn react(&mut self, world: &World, dt: f32) {
        let mut impulse = world.capsule_impulse(self.handle).unwrap_or(Vec3::ZERO);
        // Sideways, the bodies push back at most as hard as the legs push (a stretched flag or a
        // wedged jelly stops the player; it does not sling it back down the hill).
        let legs = self.desc.mass * GROUND_ACCEL * dt;
        let flat = Vec2::new(impulse.x, impulse.z).clamp_length_max(legs);
        (impulse.x, impulse.z) = (flat.x, flat.y);
        self.vel += impulse / self.desc.mass;
        let weight = self.desc.mass * world.config().step.environment.gravity.length() * dt;
        self.on_ground = self.on_static || impulse.y > SUPPORT * weight;
        if self.on_ground && !self.on_static {
            self.vel.y /= 1.0 + KNEES * dt;
        }
    }

    /// Centre of sample sphere `k` of [`SAMPLES`], bottom to top of the core.
    fn sample(&self, k: usize) -> Vec3 {
        let along = -1.0 + 2.0 * k as f32 / (SAMPLES - 1) as f32;
        self.pos + Vec3::Y * (along * self.half_height)
    }

    /// How deep the capsule is inside any static collider (0 when clear).
    fn penetration(&self, world: &World) -> f32 {
        let mut deepest = 0.0f32;
        for k in 0..SAMPLES {
            let sample = self.sample(k);
            world.static_hits(sample, self.radius, |hit| {
                deepest = deepest.max(self.radius - hit.distance);
            });
        }
        deepest
    }

    /// Pushes the capsule out of every static collider its sample spheres are inside, and
    /// removes the velocity into them.
    fn push_out(&mut self, world: &World) {
        let r = self.radius;
        for _ in 0..PUSH_PASSES {
            let mut moved = false;
            for k in 0..SAMPLES {
                let sample = self.sample(k);
                let mut deepest: Option<(f32, Vec3)> = None;
                world.static_hits(sample, r, |hit| {
                    if deepest.is_none_or(|(d, _)| hit.distance < d) {
                        deepest = Some((hit.distance, hit.normal));
                    }
                });
                let Some((distance, n)) = deepest.filter(|(d, _)| *d < r) else {
                    continue;
                };
                let depth = (r - distance).min(2.0 * r);
                let flat = Vec3::new(n.x, 0.0, n.z);
                if n.y >= self.walkable {
                    // Walkable: straight up, so standing on a slope does not slide.
                    self.pos.y += depth / n.y;
                    self.vel.y = self.vel.y.max(0.0);
                    self.on_static = true;
                } else if n.y < -0.5 || flat.length_squared() < 1e-6 {
                    // A ceiling.
                    self.pos += n * depth;
                    self.vel -= n * self.vel.dot(n).min(0.0);
                } else {
                    // Too steep to stand on: a wall, pushed out of sideways.
                    let len = flat.length();
                    let out = flat / len;
                    self.pos += out * (depth / len).min(2.0 * r);
                    self.vel -= out * self.vel.dot(out).min(0.0);
                }
                moved = true;
            }
            if !moved {
                break;
            }
        }
    }
}
