//! Animated characters: the player's avatar, characters standing in the scene playing one clip,
//! and non-player characters walking looping paths on capsules of their own (the player's
//! controller, steered to the next waypoint: they walk the terrain, stop at walls, push jellies
//! and cloth, and bump into the player). Each fixed step advances their clips; the pose is
//! sampled once per frame, by the extraction.

use super::animator::{Animator, Gaits};
use super::Player;
use crate::model::Model;
use crate::physics::world::{Material, World, WorldError};
use crate::scene::{CharacterDesc, PlayerDesc, SceneDesc};
use glam::{Mat4, Quat, Vec2, Vec3};
use std::sync::Arc;

/// A walker moves on to the next waypoint within this distance of the current one, metres.
const ARRIVE: f32 = 0.4;
/// A walker that has not come `PROGRESS` metres closer to its waypoint in `GIVE_UP` seconds
/// walks on to the next one.
const PROGRESS: f32 = 0.05;
const GIVE_UP: f32 = 3.0;
/// A walker's capsule radius and mass (a grown-up: it shoves the player more than it is shoved).
const WALKER_RADIUS: f32 = 0.25;
const WALKER_MASS: f32 = 60.0;

/// One character.
#[derive(Clone, Debug)]
pub struct Character {
    /// Its model (shared).
    pub model: Arc<Model>,
    /// The skinned mesh drawn (the model's first skinned one).
    pub mesh: usize,
    /// Its clips and their weights.
    pub animator: Animator,
    /// Where it stands and faces (and its scale).
    pub world_from_model: Mat4,
    /// Its capsule and path, when it walks.
    pub walker: Option<Walker>,
}

/// A non-player character's legs: a controller and the path it follows.
#[derive(Clone, Debug)]
pub struct Walker {
    /// The capsule it walks on (the player's controller).
    pub body: Player,
    /// Waypoints (x, z), looped.
    pub path: Vec<Vec2>,
    /// Index of the waypoint it walks to.
    pub next: usize,
    /// Closest it has come to that waypoint, metres, and seconds since it last came closer.
    best: f32,
    stalled: f32,
    /// Work its capsule has done on the bodies it pushed, joules (what it takes back by being
    /// slowed is not counted): the energy it put into the world.
    pub work: f64,
}

/// The model's first skinned mesh (drawn with the primitives that share its node and skin:
/// [`Model::joined_skinned`]) and their height as drawn in the rest pose (skinned, so a
/// skeleton under a scaling node, like centimetres under a 0.01 root, counts its scale).
fn skinned_mesh(model: &Model) -> Option<(usize, f32)> {
    let mesh = model.meshes.iter().position(|m| m.skinning.is_some())?;
    let joined = model.joined_skinned(mesh)?;
    let skin = joined.skinning.as_ref()?.skin;
    let mut scratch = crate::model::SkinScratch::default();
    scratch.pose(model, skin, &model.rest_pose());
    let (mut drawn, mut normals) = (Vec::new(), Vec::new());
    scratch.skin(&joined, &mut drawn, &mut normals);
    let (lo, hi) = drawn.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
        (lo.min(p.y), hi.max(p.y))
    });
    Some((mesh, (hi - lo).max(1e-3)))
}

/// Model faces +z; the controller's yaw 0 faces -z.
fn placement(feet: Vec3, controller_yaw: f32, scale: f32) -> Mat4 {
    Mat4::from_scale_rotation_translation(
        Vec3::splat(scale),
        yaw_rotation(controller_yaw + std::f32::consts::PI),
        feet,
    )
}

/// A rotation about +y through libm: the same bits natively and in wasm (the state hash).
fn yaw_rotation(angle: f32) -> Quat {
    let half = 0.5 * angle;
    Quat::from_xyzw(0.0, libm::sinf(half), 0.0, libm::cosf(half))
}

/// The scene's characters (the loader has checked their models, clips and paths).
pub fn add_characters(
    world: &mut World,
    scene: &SceneDesc,
    material: Material,
) -> Result<Vec<Character>, WorldError> {
    let mut out = Vec::with_capacity(scene.characters.len());
    for c in &scene.characters {
        let Some(model) = scene.model(&c.model) else {
            continue;
        };
        let Some((mesh, height)) = skinned_mesh(&model) else {
            continue;
        };
        let character = if c.path.is_empty() {
            let clip = c.clip.as_deref().and_then(|n| model.clip(n)).unwrap_or(0);
            Character {
                mesh,
                animator: Animator::fixed(clip, c.time, c.speed),
                world_from_model: Mat4::from_rotation_translation(
                    yaw_rotation(c.yaw_degrees.to_radians()),
                    Vec3::from(c.position),
                ),
                walker: None,
                model,
            }
        } else {
            let Some(gaits) = Gaits::of(&model) else {
                continue;
            };
            let body = Player::new(world, &walker_desc(c, height), material)?;
            Character {
                mesh,
                animator: Animator::gait(gaits, c.walk_speed, 2.0 * c.walk_speed),
                world_from_model: placement(body.feet(), body.yaw, 1.0),
                walker: Some(Walker {
                    body,
                    path: c.path.iter().map(|&p| Vec2::from(p)).collect(),
                    next: 0,
                    best: f32::MAX,
                    stalled: 0.0,
                    work: 0.0,
                }),
                model,
            }
        };
        out.push(character);
    }
    Ok(out)
}

/// A walker's controller: the model's own height, a stroll, no jumping.
fn walker_desc(c: &CharacterDesc, height: f32) -> PlayerDesc {
    PlayerDesc {
        spawn: c.position,
        yaw_degrees: c.yaw_degrees + 180.0,
        radius: WALKER_RADIUS,
        height: height.max(2.0 * WALKER_RADIUS + 0.1),
        mass: WALKER_MASS,
        walk_speed: c.walk_speed,
        run_speed: c.walk_speed,
        jump_speed: 0.0,
        slope_limit_degrees: 40.0,
        color: [1.0; 3],
        model: None,
    }
}

/// The player's avatar, when its description names a model with idle and walk clips.
pub fn avatar(scene: &SceneDesc, player: &Player, desc: &PlayerDesc) -> Option<Character> {
    let model = scene.model(desc.model.as_deref()?)?;
    let (mesh, height) = skinned_mesh(&model)?;
    let gaits = Gaits::of(&model)?;
    let scale = desc.height / height;
    Some(Character {
        mesh,
        animator: Animator::gait(gaits, desc.walk_speed, desc.run_speed),
        world_from_model: placement(player.feet(), player.yaw, scale),
        walker: None,
        model,
    })
}

impl Character {
    /// A standing character's clip advances by one fixed step.
    pub fn step(&mut self, dt: f32) {
        if self.walker.is_none() {
            self.animator.step_fixed(&self.model, dt);
        }
    }

    /// A walker steers towards its waypoint and moves its capsule, before the world steps.
    pub fn walk(&mut self, world: &mut World, dt: f32) {
        let Some(w) = &mut self.walker else { return };
        let here = Vec2::new(w.body.pos.x, w.body.pos.z);
        let mut to = w.path[w.next] - here;
        if to.length() < w.best - PROGRESS {
            (w.best, w.stalled) = (to.length(), 0.0);
        } else {
            w.stalled += dt;
        }
        // Arrived, or blocked (a wall, a wedged jelly, the player standing in the way): on to
        // the next waypoint.
        if (to.length() < ARRIVE || w.stalled > GIVE_UP) && w.path.len() > 1 {
            w.next = (w.next + 1) % w.path.len();
            to = w.path[w.next] - here;
            (w.best, w.stalled) = (to.length(), 0.0);
        }
        let input = super::InputState {
            movement: if to.length() < ARRIVE {
                Vec2::ZERO
            } else {
                Vec2::new(0.0, 1.0)
            },
            ..Default::default()
        };
        w.body.control(&input, to, world, dt);
    }

    /// After the world steps: a walker feels what it pushed; its pose follows its body.
    pub fn follow(&mut self, world: &World, dt: f32) {
        let Some(w) = &mut self.walker else { return };
        if let Ok(impulse) = world.capsule_impulse(w.body.handle) {
            // The bodies felt the opposite of the impulse the capsule got, along its path.
            w.work += f64::from((-impulse).dot(w.body.motion));
        }
        w.body.react(world, dt);
        let body = &w.body;
        self.world_from_model = placement(body.feet(), body.yaw, 1.0);
        let speed = Vec2::new(body.motion.x, body.motion.z).length();
        self.animator
            .step_gait(&self.model, dt, speed, body.on_ground);
    }

    /// The player's avatar follows the player after a step.
    pub fn follow_player(&mut self, player: &Player, dt: f32) {
        let scale = self.world_from_model.x_axis.length();
        self.world_from_model = placement(player.feet(), player.yaw, scale);
        let speed = Vec2::new(player.motion.x, player.motion.z).length();
        self.animator
            .step_gait(&self.model, dt, speed, player.on_ground);
    }
}

/// Pushes two walking capsules apart where they overlap (horizontally, shared by inverse mass)
/// and removes their approach speed: the player and the walkers bump instead of passing
/// through each other (the world's capsules only meet soft bodies and balls).
pub fn separate(a: &mut Player, b: &mut Player) {
    let (ya, yb) = (a.pos.y, b.pos.y);
    let reach = a.half_height + a.radius + b.half_height + b.radius;
    if (ya - yb).abs() >= reach {
        return;
    }
    let d = Vec2::new(b.pos.x - a.pos.x, b.pos.z - a.pos.z);
    let gap = d.length();
    let overlap = a.radius + b.radius - gap;
    if overlap <= 0.0 {
        return;
    }
    let n = if gap > 1e-6 { d / gap } else { Vec2::X };
    let (wa, wb) = (1.0 / a.mass(), 1.0 / b.mass());
    let (sa, sb) = (wa / (wa + wb), wb / (wa + wb));
    let push = Vec3::new(n.x, 0.0, n.y) * overlap;
    a.pos -= push * sa;
    b.pos += push * sb;
    let n3 = Vec3::new(n.x, 0.0, n.y);
    let closing = (a.vel - b.vel).dot(n3);
    if closing > 0.0 {
        a.vel -= n3 * closing * sa;
        b.vel += n3 * closing * sb;
    }
}
