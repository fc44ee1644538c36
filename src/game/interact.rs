//! Things the player does to the world: grab a jelly or cloth under the cursor and drag it on a
//! spring, throw balls where the camera looks.

use super::{Ball, CameraRig, Deformable, Pointer};
use crate::physics::world::{BodyHandle, Material, SphereDesc, World, WorldError};
use glam::{Vec3, Vec4};

/// The grab spring (N/m) and the most force it pulls with (N): enough to lift a 1 m jelly.
const GRAB_STIFFNESS: f32 = 150.0;
const GRAB_MAX_FORCE: f32 = 150.0;
/// Particles this near the held one are pulled too, less the farther they are (metres).
const GRAB_REACH: f32 = 0.4;
/// Farthest pick, metres.
const PICK_RANGE: f32 = 60.0;
/// Thrown balls: radius, mass and speed along the look.
const THROWN_RADIUS: f32 = 0.15;
const THROWN_MASS: f32 = 2.0;
const THROWN_SPEED: f32 = 14.0;
/// Most thrown balls at once: after that the oldest is thrown again.
pub const MAX_THROWN: usize = 16;
const THROWN_COLOUR: [f32; 3] = [0.95, 0.35, 0.2];

/// A held particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grab {
    /// Index into [`crate::game::Game::bodies`].
    pub body: usize,
    /// Particle index in that body.
    pub particle: u32,
    /// Distance along the cursor ray at which it is held.
    pub distance: f32,
}

/// The ray through the cursor: origin (the eye) and unit direction.
pub fn pointer_ray(camera: &CameraRig, pointer: &Pointer) -> Option<(Vec3, Vec3)> {
    let clip_from_world = camera.clip_from_view(pointer.aspect) * camera.view_from_world();
    let world_from_clip = clip_from_world.inverse();
    let unproject = |z: f32| {
        let p = world_from_clip * Vec4::new(pointer.ndc.x, pointer.ndc.y, z, 1.0);
        (p.w.abs() > 1e-12).then(|| p.truncate() / p.w)
    };
    let (near, far) = (unproject(0.0)?, unproject(0.5)?);
    let dir = (far - near).try_normalize()?;
    Some((camera.eye(), dir))
}

/// The particle of the nearest jelly or cloth triangle the ray hits before any static collider
/// (the triangle's vertex nearest the hit), if any.
pub fn pick(world: &World, bodies: &[Deformable], origin: Vec3, dir: Vec3) -> Option<Grab> {
    let mut best: Option<(f32, Grab)> = None;
    for (index, body) in bodies.iter().enumerate() {
        let Ok(mesh) = world.mesh(body.handle) else {
            continue;
        };
        let x = &mesh.particles.pos;
        for tri in body.triangles.iter() {
            // A bad index reads as NaN, which no ray hits.
            let [a, b, c] = tri.map(|i| x.get(i as usize).copied().unwrap_or(Vec3::NAN));
            let Some((t, bary)) = ray_triangle(origin, dir, a, b, c) else {
                continue;
            };
            if t > PICK_RANGE || best.is_some_and(|(b, _)| t >= b) {
                continue;
            }
            let k = (0..3)
                .max_by(|&a, &b| bary[a].total_cmp(&bary[b]))
                .unwrap_or(0);
            let particle = tri[k];
            if mesh
                .particles
                .inv_mass
                .get(particle as usize)
                .is_none_or(|&w| w <= 0.0)
            {
                continue;
            }
            best = Some((
                t,
                Grab {
                    body: index,
                    particle,
                    distance: t,
                },
            ));
        }
    }
    let (t, grab) = best?;
    // A wall in front of the body hides it.
    match world.cast_statics(origin, origin + dir * t) {
        Some(_) => None,
        None => Some(grab),
    }
}

/// Moller-Trumbore, both faces: distance along the ray and barycentric weights.
fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, [f32; 3])> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    let t = e2.dot(q) * inv;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 0.0).then_some((t, [1.0 - u - v, u, v]))
}

/// One step of the grab spring: a force `GRAB_STIFFNESS * (target - held)` (capped at
/// [`GRAB_MAX_FORCE`]) pulls the held particle towards the point `distance` along the cursor
/// ray, spread over its neighbours within [`GRAB_REACH`] (less the farther they are, by mass),
/// with critical damping for that patch: one light particle pulled alone would only stretch its
/// springs, not lift a jelly.
pub fn drag(
    world: &mut World,
    bodies: &[Deformable],
    grab: &Grab,
    target: Vec3,
    dt: f32,
) -> Result<(), WorldError> {
    let Some(body) = bodies.get(grab.body) else {
        return Ok(());
    };
    let mesh = world.mesh_mut(body.handle)?;
    let p = &mut mesh.particles;
    let Some(held) = p.pos.get(grab.particle as usize).copied() else {
        return Ok(());
    };
    let weight = |x: Vec3, w: f32| {
        let falloff = 1.0 - x.distance(held) / GRAB_REACH;
        if falloff > 0.0 && w > 0.0 {
            falloff
        } else {
            0.0
        }
    };
    // The patch's mass and mean velocity, for the force's share and the damping.
    let (mut mass, mut momentum) = (0.0f32, Vec3::ZERO);
    for ((x, v), &w) in p.pos.iter().zip(&p.vel).zip(&p.inv_mass) {
        let k = weight(*x, w);
        if k > 0.0 {
            mass += k / w;
            momentum += *v * (k / w);
        }
    }
    if mass <= 0.0 {
        return Ok(());
    }
    let damping = 2.0 * (GRAB_STIFFNESS * mass).sqrt();
    let force = (GRAB_STIFFNESS * (target - held) - damping * momentum / mass)
        .clamp_length_max(GRAB_MAX_FORCE);
    let accel = force / mass;
    for ((x, v), &w) in p.pos.iter().zip(p.vel.iter_mut()).zip(&p.inv_mass) {
        let k = weight(*x, w);
        if k > 0.0 {
            *v += accel * (k * dt);
        }
    }
    Ok(())
}

/// Throws a ball from `from` along `dir` (plus `carry`, the thrower's own velocity): a new ball
/// until [`MAX_THROWN`] exist, then the oldest again.
pub fn throw(
    world: &mut World,
    balls: &mut Vec<Ball>,
    thrown: &mut Vec<BodyHandle>,
    from: Vec3,
    dir: Vec3,
    carry: Vec3,
    material: Material,
) -> Result<(), WorldError> {
    let velocity = dir * THROWN_SPEED + carry;
    // Clear of jellies: a ball placed inside one is pushed out with energy (pressed against a
    // jelly and looking at it, the player's throw started inside it).
    let from = (0..=10)
        .map(|k| from - dir * (0.05 * k as f32))
        .find(|&p| !world.sphere_touches_soft_body(p, THROWN_RADIUS))
        .unwrap_or(from);
    if thrown.len() >= MAX_THROWN {
        let oldest = thrown.remove(0);
        world.set_ball(oldest, from, velocity)?;
        thrown.push(oldest);
        return Ok(());
    }
    let handle = world.add_sphere(&SphereDesc {
        position: from,
        velocity,
        radius: THROWN_RADIUS,
        mass: THROWN_MASS,
        material,
    })?;
    balls.push(Ball {
        handle,
        radius: THROWN_RADIUS,
        color: THROWN_COLOUR,
        casts_shadow: true,
    });
    thrown.push(handle);
    Ok(())
}
