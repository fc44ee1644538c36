//! Simulation state of a running scene and the player's controls. No GPU or web types.

mod animator;
mod balls;
mod bodies;
mod camera;
pub mod characters;
pub mod dropper;
mod input;
mod interact;
mod level;
mod player;
mod replay;
mod spring_camera;
mod surface;
mod tuning;

pub use animator::{Animator, Gaits, Layer};
pub use balls::Ball;
pub use bodies::{add_jelly, add_jelly_with, BodyError, Deformable};
pub use camera::{CameraRig, OrbitCamera};
pub use input::{InputState, Pointer};
pub use interact::{Grab, MAX_THROWN};
pub use level::{box_collider, world_config};
pub use player::Player;
pub use replay::{Replay, ReplayError, TraceRow};
pub use spring_camera::SpringCamera;
pub use surface::nearest_surface;
pub use tuning::{
    number_within as tuning_number, KindScale, Param, ParamKind, Tuning, CLOTH_KINDS, JELLY_KINDS,
};

use crate::physics::world::{World, WorldError};
use crate::physics::{hash_vec3s, HASH_SEED};
use crate::scene::{CameraMode, SceneDesc, TerrainGrid};
use glam::{Vec2, Vec3};
use std::sync::Arc;

/// An angle brought into -pi..pi (the player's facing, the camera's yaw).
fn wrap_angle(a: f32) -> f32 {
    (a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI
}

/// Everything that changes while a scene runs.
#[derive(Clone, Debug)]
pub struct Game {
    /// The scene it was built from (static props are drawn straight from it).
    pub scene: SceneDesc,
    /// Every dynamic body and static collider.
    pub world: World,
    /// Dynamic spheres.
    pub balls: Vec<Ball>,
    /// Jellies and cloth.
    pub bodies: Vec<Deformable>,
    /// Height samples of the terrain, when the scene has one (shared with the renderer).
    pub terrain: Option<Arc<TerrainGrid>>,
    /// The view.
    pub camera: CameraRig,
    /// The player, when the scene has one.
    pub player: Option<Player>,
    /// Controls held this frame (every step of the frame uses them).
    held: InputState,
    /// The particle held by the cursor, if any.
    pub grab: Option<Grab>,
    /// Balls the player threw, oldest first.
    thrown: Vec<crate::physics::world::BodyHandle>,
    /// Jelly cubes the dropper has added.
    dropped: u32,
    /// Animated characters (standing and walking).
    pub characters: Vec<characters::Character>,
    /// The player's animated model, when its description names one (drawn instead of the
    /// capsule).
    pub avatar: Option<characters::Character>,
}

impl Game {
    /// Builds the simulation state of a validated scene; an error names the scene's source and
    /// the body (`level.json: jellies[1]: ...`).
    pub fn new(scene: SceneDesc) -> Result<Self, BodyError> {
        let source = scene.source.clone();
        Self::build(scene).map_err(|e| match source.is_empty() {
            true => e,
            false => BodyError {
                body: format!("{source}: {}", e.body),
                error: e.error,
            },
        })
    }

    fn build(scene: SceneDesc) -> Result<Self, BodyError> {
        let (mut world, terrain) = level::build_level(&scene)?;
        let bodies = bodies::add_bodies(&mut world, &scene)?;
        let balls = balls::add_balls(&mut world, &scene)?;
        let player = match &scene.player {
            Some(desc) => {
                let material = bodies::material(&scene.materials.player);
                let player =
                    Player::new(&mut world, desc, material).map_err(|error| BodyError {
                        body: "player".into(),
                        error,
                    })?;
                Some(player)
            }
            None => None,
        };
        let cam = &scene.camera;
        let mode = cam.mode.unwrap_or(match player {
            Some(_) => CameraMode::Spring,
            None => CameraMode::Orbit,
        });
        let camera = match (&player, mode) {
            (Some(p), CameraMode::Spring) => CameraRig::Spring(SpringCamera::new(
                &cam.spring,
                p.feet() + Vec3::Y * (p.height() * cam.spring.head),
                p.facing(),
                cam.fov_y_degrees.to_radians(),
                cam.near,
            )),
            _ => CameraRig::Orbit(OrbitCamera::from_desc(cam)),
        };
        let initial = scene.dropper.as_ref().map_or(0, |d| d.initial);
        let walker_material = bodies::material(&scene.materials.player);
        let characters =
            characters::add_characters(&mut world, &scene, walker_material).map_err(|error| {
                BodyError {
                    body: "characters".into(),
                    error,
                }
            })?;
        let avatar = match (&player, &scene.player) {
            (Some(p), Some(desc)) => characters::avatar(&scene, p, desc),
            _ => None,
        };
        let mut game = Self {
            characters,
            avatar,
            scene,
            world,
            balls,
            bodies,
            terrain: terrain.map(Arc::new),
            camera,
            player,
            held: InputState::default(),
            grab: None,
            thrown: Vec::new(),
            dropped: 0,
        };
        game.drop_count(initial).map_err(|error| BodyError {
            body: "dropper.initial".into(),
            error,
        })?;
        Ok(game)
    }

    /// Applies one frame's input: the camera turns and zooms now; the held controls drive the
    /// player in every step until the next frame.
    pub fn update(&mut self, input: &InputState) {
        let input = input.sanitized();
        self.camera.apply(&input);
        self.held = input.held();
        if input.throw {
            self.throw_ball();
        }
        let ray = input
            .pointer
            .and_then(|p| interact::pointer_ray(&self.camera, &p));
        match (input.grab, self.grab, ray) {
            (false, _, _) => self.grab = None,
            (true, None, Some((origin, dir))) => {
                self.grab = interact::pick(&self.world, &self.bodies, origin, dir);
            }
            _ => {}
        }
    }

    /// Throws a ball from the player's head (or the eye, without a player) where the camera
    /// looks.
    pub fn throw_ball(&mut self) {
        let eye = self.camera.eye();
        let Some(dir) = (self.camera.target() - eye).try_normalize() else {
            return;
        };
        let (from, carry) = match (&self.player, self.player_head()) {
            (Some(p), Some(head)) => (head + dir * (p.radius + 0.3), p.motion),
            _ => (eye + dir * 0.5, Vec3::ZERO),
        };
        let thrown = interact::throw(
            &mut self.world,
            &mut self.balls,
            &mut self.thrown,
            from,
            dir,
            carry,
            bodies::material(&self.scene.materials.thrown),
        );
        if let Err(e) = thrown {
            log::error!("throwing a ball: {e}");
        }
    }

    /// Advances the simulation by one fixed step: the player moves, the world steps, the player
    /// feels the bodies it pushed, the spring camera follows.
    pub fn step(&mut self, dt: f32) {
        if let (Some(grab), Some(pointer)) = (self.grab, self.held.pointer) {
            if let Some((origin, dir)) = interact::pointer_ray(&self.camera, &pointer) {
                let target = origin + dir * grab.distance;
                if let Err(e) = interact::drag(&mut self.world, &self.bodies, &grab, target, dt) {
                    log::error!("grab: {e}");
                    self.grab = None;
                }
            }
        }
        self.separate_walkers();
        if let Some(p) = &mut self.player {
            let look = self.camera.target() - self.camera.eye();
            p.control(&self.held, Vec2::new(look.x, look.z), &mut self.world, dt);
        }
        for c in &mut self.characters {
            c.step(dt);
            c.walk(&mut self.world, dt);
        }
        if let Err(e) = self.world.step(dt) {
            // Only an absurd step fails (the clock never makes one); keep running, never crash.
            log::error!("physics step failed: {e}");
        }
        for c in &mut self.characters {
            c.follow(&self.world, dt);
        }
        if let Some(p) = &mut self.player {
            p.react(&self.world, dt);
            if let Some(avatar) = &mut self.avatar {
                avatar.follow_player(p, dt);
            }
            if let CameraRig::Spring(c) = &mut self.camera {
                let head = p.feet() + Vec3::Y * (p.height() * c.desc.head);
                c.step(head, p.motion, &self.world, &self.bodies, dt);
            }
        }
    }

    /// The player and the walking characters bump into each other, pair by pair.
    fn separate_walkers(&mut self) {
        for i in 0..self.characters.len() {
            let (head, tail) = self.characters.split_at_mut(i + 1);
            let Some(a) = head[i].walker.as_mut() else {
                continue;
            };
            if let Some(p) = self.player.as_mut() {
                characters::separate(p, &mut a.body);
            }
            for c in tail {
                if let Some(b) = c.walker.as_mut() {
                    characters::separate(&mut a.body, &mut b.body);
                }
            }
        }
    }

    /// The player's head: the point the spring camera looks at.
    pub fn player_head(&self) -> Option<Vec3> {
        let p = self.player.as_ref()?;
        Some(p.feet() + Vec3::Y * (p.height() * self.scene.camera.spring.head))
    }

    /// What a replay's trace records after a step.
    pub fn trace_row(&self) -> Option<TraceRow> {
        let p = self.player.as_ref()?;
        let eye = self.camera.eye();
        let head = self.player_head()?;
        let clearance = nearest_surface(&self.world, &self.bodies, eye, 1e3).map_or(1e3, |h| h.0);
        Some(TraceRow {
            position: p.pos,
            velocity: p.motion,
            on_ground: p.on_ground,
            eye,
            clearance,
            sees_player: self.world.cast_statics(eye, head).is_none(),
        })
    }

    /// Drops the scene's `dropper.count` more jelly cubes over its area, the first layer 0.6 m
    /// above the highest jelly particle there; returns how many were added (0 once
    /// `dropper.max_cubes` have been dropped). Fails when the scene has no dropper.
    pub fn drop_jellies(&mut self) -> Result<u32, String> {
        let count = match &self.scene.dropper {
            Some(d) => d.count,
            None => return Err(format!("scene `{}` has no dropper", self.scene.name)),
        };
        self.drop_count(count)
            .map_err(|e| format!("dropping jellies: {e}"))
    }

    /// Drops up to `count` cubes (none when the scene has no dropper).
    fn drop_count(&mut self, count: u32) -> Result<u32, WorldError> {
        let Some(d) = self.scene.dropper.clone() else {
            return Ok(0);
        };
        let count = count.min(d.max_cubes.saturating_sub(self.dropped));
        if count == 0 {
            return Ok(0);
        }
        let centre = glam::Vec2::from_array(d.centre);
        let mut top = 0.0f32;
        for body in self.bodies.iter().filter(|b| b.centre.is_some()) {
            if let Ok(mesh) = self.world.mesh(body.handle) {
                for p in &mesh.particles.pos {
                    let off = (glam::Vec2::new(p.x, p.z) - centre).abs();
                    if off.max_element() <= d.half_width + dropper::CUBE_SIZE {
                        top = top.max(p.y);
                    }
                }
            }
        }
        let base = top + 0.6 + 0.5 * dropper::CUBE_SIZE;
        dropper::drop_jellies(
            &mut self.world,
            &mut self.bodies,
            (count, self.dropped),
            (centre, d.half_width),
            base,
            &self.scene.materials.jelly,
        )?;
        self.dropped += count;
        Ok(count)
    }

    /// Jelly cubes dropped so far by [`Game::drop_jellies`].
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// Bit-exact hash of every body's state: equal natively and in wasm32 for the same scene
    /// and step count.
    pub fn state_hash(&self) -> u64 {
        let mut h = HASH_SEED;
        for body in &self.bodies {
            if let Ok(mesh) = self.world.mesh(body.handle) {
                let p = &mesh.particles;
                h = hash_vec3s(h, p.pos.iter().chain(&p.vel));
            }
        }
        for ball in &self.balls {
            if let Ok((p, v)) = self.world.position_velocity(ball.handle) {
                h = hash_vec3s(h, [&p, &v]);
            }
        }
        if let Some(p) = &self.player {
            h = hash_vec3s(h, [&p.pos, &p.vel]);
        }
        if let CameraRig::Spring(c) = &self.camera {
            h = hash_vec3s(h, [&c.pos, &c.vel]);
        }
        for c in self.avatar.iter().chain(&self.characters) {
            let place = c.world_from_model.w_axis.truncate();
            let facing = c.world_from_model.z_axis.truncate();
            h = hash_vec3s(h, [&place, &facing]);
            for l in &c.animator.layers {
                h = hash_vec3s(h, [&Vec3::new(l.time, l.weight, l.clip as f32)]);
            }
            if let Some(w) = &c.walker {
                h = hash_vec3s(h, [&w.body.pos, &w.body.vel]);
            }
        }
        h
    }
}
