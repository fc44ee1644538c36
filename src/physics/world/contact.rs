//! Contacts: what touches what, their geometry at predicted or current positions, and the two
//! solvers (colliding impulses with restitution, resting impulses with positional correction).
//!
//! A contact's side `a` is a point with a radius (a particle with its body's thickness or a ball);
//! side `b` is anything. The normal points from `b` to `a`; `depth > 0` means they overlap.

use glam::Vec3;

use super::body::{Body, Shape};
use super::desc::{DeformableKind, Material};
use super::geometry::{closest_on_segment, closest_on_triangle, direction_or, triangle_normal};
use super::statics::StaticCollider;

/// One side of a contact: up to three weighted particles of one body, a ball, the capsule, or a
/// static collider (infinite mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Side {
    Static(u32),
    Particle(u32, u32),
    Ball(u32),
    Capsule(u32),
    /// Body, triangle's particles, barycentric weights of the touched point.
    Triangle(u32, [u32; 3], [f32; 3]),
}

impl Side {
    /// The body of a side (none for a static collider).
    pub(crate) fn body(self) -> Option<u32> {
        match self {
            Side::Static(_) => None,
            Side::Particle(b, _) | Side::Ball(b) | Side::Capsule(b) | Side::Triangle(b, ..) => {
                Some(b)
            }
        }
    }
}

/// A contact between two sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Contact {
    pub a: Side,
    pub b: Side,
    pub normal: Vec3,
    pub depth: f32,
    /// Normal relative velocity when the contact was found (start of the substep).
    pub vn0: f32,
    pub material: Material,
    /// Normal impulse accumulated by the colliding solver.
    pub impulse: f32,
    /// Normal impulse accumulated by the resting solver's passes (never below zero).
    pub resting_impulse: f32,
    /// How far the pushes inside the spring solve separated it in this substep (metres).
    pub pushed: f32,
}

/// Position and radius of side `a` (for the capsule, its lower end: its feet against a surface).
pub(crate) fn point_of(bodies: &[Body], side: Side, predicted: bool) -> Option<(Vec3, f32)> {
    match side {
        Side::Particle(b, i) => match &bodies[b as usize].shape {
            Shape::Deformable(d) => {
                let x = if predicted {
                    &d.pred
                } else {
                    &d.mesh.particles.pos
                };
                Some((x[i as usize], d.thickness))
            }
            _ => None,
        },
        Side::Ball(b) => match &bodies[b as usize].shape {
            Shape::Ball(s) => Some((if predicted { s.pred } else { s.pos }, s.radius)),
            _ => None,
        },
        Side::Capsule(b) => match &bodies[b as usize].shape {
            Shape::Capsule(c) => {
                let (feet, _) = c.segment(if predicted { c.pred } else { c.pos });
                Some((feet, c.radius))
            }
            _ => None,
        },
        _ => None,
    }
}

/// Recomputes a contact's normal and depth (and touched point) at predicted or current positions.
/// `reach` is how far apart the surfaces may be and still count; returns false beyond it.
pub(crate) fn evaluate(
    c: &mut Contact,
    bodies: &[Body],
    statics: &[StaticCollider],
    predicted: bool,
    reach: f32,
) -> bool {
    let Some((p, ra)) = point_of(bodies, c.a, predicted) else {
        return false;
    };
    let (normal, depth) = match c.b {
        Side::Static(k) => match statics[k as usize].nearest(p, ra + reach) {
            Some(hit) => (hit.normal, ra - hit.distance),
            None => return false,
        },
        Side::Ball(_) => {
            let Some((q, rb)) = point_of(bodies, c.b, predicted) else {
                return false;
            };
            let (n, dist) = direction_or(p - q, Vec3::Y);
            (n, ra + rb - dist)
        }
        Side::Capsule(j) => {
            let Shape::Capsule(cap) = &bodies[j as usize].shape else {
                return false;
            };
            let (s0, s1) = cap.segment(if predicted { cap.pred } else { cap.pos });
            let (q, _) = closest_on_segment(p, s0, s1);
            let (n, dist) = direction_or(p - q, Vec3::Y);
            (n, ra + cap.radius - dist)
        }
        Side::Triangle(j, tri, ref mut w) => {
            let Shape::Deformable(d) = &bodies[j as usize].shape else {
                return false;
            };
            let x = if predicted {
                &d.pred
            } else {
                &d.mesh.particles.pos
            };
            let [v0, v1, v2] = tri.map(|i| x[i as usize]);
            let (q, bary) = closest_on_triangle(p, v0, v1, v2);
            *w = bary;
            let face = triangle_normal(v0, v1, v2);
            let (mut dir, mut dist) = direction_or(p - q, face);
            // Near the face's own direction, use the face normal: edge and vertex normals that
            // tilt a little would otherwise push resting stacks sideways, step after step.
            if dir.dot(face) > 0.9 {
                (dir, dist) = (face, face.dot(p - q));
            }
            let rb = d.thickness;
            let behind = face.dot(p - v0) < 0.0;
            // A ball touches a face from the front only: where the surface has folded under it,
            // the nearest face can be turned away, and "behind it" pushed the ball into the body
            // (a 14 m/s throw onto a 0.5 m cube tangled it and raised the energy by 132 %).
            if behind && matches!(c.a, Side::Ball(_)) {
                return false;
            }
            if d.kind == DeformableKind::Soft && behind {
                // Behind the face: the particle is inside the other body's skin.
                (-dir, ra + rb + dist)
            } else {
                (dir, ra + rb - dist)
            }
        }
        Side::Particle(..) => return false,
    };
    c.normal = normal;
    c.depth = depth;
    depth > -reach
}

/// Velocity of a side.
fn velocity(bodies: &[Body], side: Side) -> Vec3 {
    let body = |b: u32| &bodies[b as usize];
    match side {
        Side::Static(_) => Vec3::ZERO,
        Side::Particle(b, i) => match &body(b).shape {
            Shape::Deformable(d) => d.mesh.particles.vel[i as usize],
            _ => Vec3::ZERO,
        },
        Side::Triangle(b, t, w) => match &body(b).shape {
            Shape::Deformable(d) => {
                let v = &d.mesh.particles.vel;
                v[t[0] as usize] * w[0] + v[t[1] as usize] * w[1] + v[t[2] as usize] * w[2]
            }
            _ => Vec3::ZERO,
        },
        Side::Ball(b) => match &body(b).shape {
            Shape::Ball(s) => s.vel,
            _ => Vec3::ZERO,
        },
        Side::Capsule(b) => match &body(b).shape {
            Shape::Capsule(c) => c.vel,
            _ => Vec3::ZERO,
        },
    }
}

/// How far a side moved during this substep. A sleeper has not moved: its start positions are
/// those of the last substep it was awake, and friction undoing that stale "slide" every substep
/// walked a cube resting on a sleeping one uphill (22 cm in 9 s on a 20 degree slope).
fn displacement(bodies: &[Body], side: Side) -> Vec3 {
    let body = |b: u32| &bodies[b as usize];
    if side.body().is_some_and(|b| body(b).asleep) {
        return Vec3::ZERO;
    }
    match side {
        Side::Static(_) => Vec3::ZERO,
        Side::Particle(b, i) => match &body(b).shape {
            Shape::Deformable(d) => d.mesh.particles.pos[i as usize] - d.start[i as usize],
            _ => Vec3::ZERO,
        },
        Side::Triangle(b, t, w) => match &body(b).shape {
            Shape::Deformable(d) => {
                let (x, x0) = (&d.mesh.particles.pos, &d.start);
                let m = |k: usize| (x[t[k] as usize] - x0[t[k] as usize]) * w[k];
                m(0) + m(1) + m(2)
            }
            _ => Vec3::ZERO,
        },
        Side::Ball(b) => match &body(b).shape {
            Shape::Ball(s) => s.pos - s.start,
            _ => Vec3::ZERO,
        },
        Side::Capsule(b) => match &body(b).shape {
            Shape::Capsule(c) => c.pred - c.start,
            _ => Vec3::ZERO,
        },
    }
}

/// Positional Coulomb friction (Mueller et al. 2020, "Detailed rigid body simulation with extended
/// position based dynamics"): undoes the relative sliding of this substep when it is within
/// `friction * depth`, else a `friction * depth` share of it. This is what keeps stacks from creeping.
fn positional_friction(bodies: &mut [Body], c: &Contact, depth: f32, w: f32) {
    let dx = displacement(bodies, c.a) - displacement(bodies, c.b);
    let slide = dx - c.normal * dx.dot(c.normal);
    let (t, len) = direction_or(slide, Vec3::ZERO);
    if len <= 0.0 {
        return;
    }
    let undo = len.min(c.material.friction * depth);
    let shift = t * (-undo / w);
    apply(bodies, c.a, shift, true);
    apply(bodies, c.b, -shift, true);
}

/// Effective inverse mass of a side along any direction (sleeping bodies are immovable).
fn inv_mass(bodies: &[Body], side: Side) -> f32 {
    let body = |b: u32| &bodies[b as usize];
    match side {
        Side::Static(_) | Side::Capsule(_) => 0.0,
        Side::Particle(b, i) => match &body(b).shape {
            Shape::Deformable(d) if !body(b).asleep => d.mesh.particles.inv_mass[i as usize],
            _ => 0.0,
        },
        Side::Triangle(b, t, w) => match &body(b).shape {
            Shape::Deformable(d) if !body(b).asleep => {
                let im = &d.mesh.particles.inv_mass;
                (0..3).map(|k| w[k] * w[k] * im[t[k] as usize]).sum()
            }
            _ => 0.0,
        },
        Side::Ball(b) => match &body(b).shape {
            Shape::Ball(s) if !body(b).asleep => s.inv_mass,
            _ => 0.0,
        },
    }
}

/// Adds `k * w_i * inv_mass_i` to each particle's velocity (`shift` false) or position (true).
fn apply(bodies: &mut [Body], side: Side, k: Vec3, shift: bool) {
    let (b, tri, w, n) = match side {
        Side::Particle(b, i) => (b, [i, 0, 0], [1.0, 0.0, 0.0], 1),
        Side::Triangle(b, t, w) => (b, t, w, 3),
        Side::Ball(b) => (b, [0; 3], [1.0, 0.0, 0.0], 0),
        Side::Capsule(b) => {
            // Kinematic: it does not move, but it keeps the reaction for the game.
            if let (Shape::Capsule(c), false) = (&mut bodies[b as usize].shape, shift) {
                c.received += k;
            }
            return;
        }
        Side::Static(_) => return,
    };
    let body = &mut bodies[b as usize];
    if body.asleep {
        return;
    }
    match &mut body.shape {
        Shape::Deformable(d) => {
            let p = &mut d.mesh.particles;
            for k_i in 0..n {
                let i = tri[k_i] as usize;
                let dv = k * (w[k_i] * p.inv_mass[i]);
                if shift {
                    p.pos[i] += dv;
                } else {
                    p.vel[i] += dv;
                }
            }
        }
        Shape::Ball(s) => {
            if shift {
                s.pos += k * s.inv_mass;
            } else {
                s.vel += k * s.inv_mass;
            }
        }
        Shape::Capsule(_) => {}
    }
}

/// Relative velocity `v_a - v_b` and the summed inverse mass.
fn relative(bodies: &[Body], c: &Contact) -> (Vec3, f32) {
    (
        velocity(bodies, c.a) - velocity(bodies, c.b),
        inv_mass(bodies, c.a) + inv_mass(bodies, c.b),
    )
}

/// Records the start-of-substep normal velocity of a new contact.
pub(crate) fn start_velocity(bodies: &[Body], c: &Contact) -> f32 {
    relative(bodies, c).0.dot(c.normal)
}

/// Removes up to `limit` of tangential impulse (Coulomb) from the relative sliding velocity.
fn friction(bodies: &mut [Body], c: &Contact, limit: f32) {
    let (v, w) = relative(bodies, c);
    if w <= 0.0 || limit <= 0.0 {
        return;
    }
    let vt = v - c.normal * v.dot(c.normal);
    let (t, speed) = direction_or(vt, Vec3::ZERO);
    let jt = (speed / w).min(limit);
    apply(bodies, c.a, t * -jt, false);
    apply(bodies, c.b, t * jt, false);
}

/// Stage 4: colliding contacts (overlapping at the prediction and approaching faster than
/// `resting_speed` at the start of the substep) get impulses that make them separate at
/// `restitution` times the start-of-substep speed. Returns how many contacts bounced.
pub(crate) fn solve_colliding(
    contacts: &mut [Contact],
    bodies: &mut [Body],
    iterations: u32,
    resting_speed: f32,
) -> u64 {
    let colliding = |c: &Contact| c.depth > 0.0 && c.vn0 < -resting_speed;
    for _ in 0..iterations {
        for c in contacts.iter_mut().filter(|c| colliding(c)) {
            let (v, w) = relative(bodies, c);
            if w <= 0.0 {
                continue;
            }
            let target = -c.material.restitution * c.vn0;
            let total = (c.impulse + (target - v.dot(c.normal)) / w).max(0.0);
            let dj = total - c.impulse;
            c.impulse = total;
            apply(bodies, c.a, c.normal * dj, false);
            apply(bodies, c.b, c.normal * -dj, false);
        }
    }
    let mut count = 0;
    for c in contacts.iter().filter(|c| colliding(c)) {
        friction(bodies, c, c.material.friction * c.impulse);
        count += 1;
    }
    count
}

/// Moves the two sides apart along the normal by the contact's depth, split by inverse mass
/// (`w` their sum; a static side does not move).
fn push_out(bodies: &mut [Body], c: &Contact, w: f32) {
    let shift = c.normal * (c.depth / w);
    apply(bodies, c.a, shift, true);
    apply(bodies, c.b, -shift, true);
}

/// Inside the spring solve (between its sweeps): pushes apart whatever overlaps, split by
/// inverse mass (the solve counts the push in the substep's motion), so springs and contacts
/// settle together instead of the resting contacts undoing, after the solve, what the springs
/// let in. Between two moving bodies, an overlap older than the substep goes back by at most
/// `old_limit` per substep (see [`depenetration`]).
pub(crate) fn push_apart(
    contacts: &mut [Contact],
    bodies: &mut [Body],
    statics: &[StaticCollider],
    h: f32,
    old_limit: f32,
) {
    for c in contacts.iter_mut() {
        if !evaluate(c, bodies, statics, false, 0.0) || c.depth <= 0.0 {
            continue;
        }
        let w = inv_mass(bodies, c.a) + inv_mass(bodies, c.b);
        if w <= 0.0 {
            continue;
        }
        c.depth = c.depth.min(depenetration(bodies, c, old_limit));
        if c.depth <= 0.0 {
            continue;
        }
        push_out(bodies, c, w);
        // The push is part of the substep's motion, so it is velocity too, as the solve makes
        // it for particles: a ball keeps its share (a ball that only moved gave the particles
        // it pushed their momentum for free, and a 20 kg ball settling on a jelly cube raised
        // the energy by 68 %), and the kinematic capsule feels it as an impulse (standing on a
        // jelly, walking into one), like the resting impulses.
        // Between two rigid sides (balls) it stays a pure correction, as it is without XPBD
        // bodies in the world: four balls placed overlapping flew apart at 16 m/s (+893 %).
        if !(is_soft(c.a) || is_soft(c.b)) {
            c.pushed += c.depth;
            continue;
        }
        let impulse = c.normal * (c.depth / (w * h));
        for (side, sign) in [(c.a, 1.0), (c.b, -1.0)] {
            // (`apply` gives the capsule's share to `received`.)
            if matches!(side, Side::Ball(_) | Side::Capsule(_)) {
                apply(bodies, side, impulse * sign, false);
            }
        }
        c.pushed += c.depth;
    }
}

/// Whether a side is particles of a soft body or cloth.
fn is_soft(s: Side) -> bool {
    matches!(s, Side::Particle(..) | Side::Triangle(..))
}

/// How far a contact may still be pushed apart in this substep: all that the substep's own
/// motion pressed in, plus `old_limit` of an older overlap. Everything pushed inside the solve
/// becomes velocity, and an old overlap pushed out at once flung what it separated: a ball placed
/// with its centre inside a jelly cube gained +150 %, and in a heap of overloaded jelly balls,
/// tangled, 9 cm pushes each substep threw particles out at 20 m/s. Against a static collider or
/// the kinematic capsule every overlap goes at once: neither yields, and a particle left inside
/// the capsule is stepped on. Between two balls the push is no velocity, so it is not limited.
fn depenetration(bodies: &[Body], c: &Contact, old_limit: f32) -> f32 {
    let kinematic = |s: Side| matches!(s, Side::Static(_) | Side::Capsule(_));
    if kinematic(c.a) || kinematic(c.b) || !(is_soft(c.a) || is_soft(c.b)) {
        return f32::INFINITY;
    }
    let closing = -(displacement(bodies, c.a) - displacement(bodies, c.b)).dot(c.normal);
    closing.max(0.0) + old_limit - c.pushed
}

/// Stage 6: every contact still overlapping after integration loses its approaching normal
/// velocity (fully inelastic, an impulse accumulated over the passes that never pulls), then
/// Coulomb friction acts with the normal impulse that took; a last pass puts back what is still
/// inside a static collider. With `shift_out` (no push inside the spring solve) overlaps are also
/// pushed apart here, an old one between two moving bodies by at most `old_limit` per pass (as in
/// [`push_apart`]); after the solve, that push stored spring energy the next solve released
/// (a landing stack of five gained 0.23 %), so with XPBD what is left waits for the next
/// substep's solve. Returns the corrections made.
pub(crate) fn solve_resting(
    contacts: &mut [Contact],
    bodies: &mut [Body],
    statics: &[StaticCollider],
    iterations: u32,
    h: f32,
    (shift_out, old_limit): (bool, f32),
) -> u64 {
    let mut count = 0;
    for pass in 0..iterations {
        for c in contacts.iter_mut() {
            let touching = evaluate(c, bodies, statics, false, 0.0) && c.depth > 0.0;
            // One the solve pushed clear touched in this substep all the same: skipped, it lost
            // its friction, and a cube on a cube on a 20 degree slope crept 17 cm in 9 s.
            if !touching && c.resting_impulse <= 0.0 && c.pushed <= 0.0 {
                continue;
            }
            let (v, w) = relative(bodies, c);
            if w <= 0.0 {
                continue;
            }
            let mut eased = 0.0;
            if touching && shift_out {
                // An old overlap is eased out here too (each pass may take `old_limit`): with
                // only a ball awake in a sleeping jelly, all its overlaps went at once and a
                // 10 kg ball placed inside a 0.6 m cube moved 0.38 m in one step (+96 %).
                let depth = c.depth.min(depenetration(bodies, c, old_limit));
                if depth > 0.0 {
                    push_out(bodies, &Contact { depth, ..*c }, w);
                    eased = depth;
                }
            }
            // Projected Gauss-Seidel on the accumulated impulse: a later pass takes back what
            // an earlier one gave where another contact has since stopped the approach. Two
            // soft bodies touch through two contacts (each one's particles against the other's
            // faces); each removing the whole approach once threw a particle off at 1-2 m/s
            // every substep while it sat still.
            let total = (c.resting_impulse - v.dot(c.normal) / w).max(0.0);
            let jn = total - c.resting_impulse;
            c.resting_impulse = total;
            apply(bodies, c.a, c.normal * jn, false);
            apply(bodies, c.b, c.normal * -jn, false);
            if pass == 0 && (touching || c.pushed > 0.0) {
                // Pushes inside the spring solve count towards the normal correction too.
                let depth = c.depth.max(0.0) + c.pushed;
                positional_friction(bodies, c, depth, w);
                // The positional push acts like an impulse of depth / (h w) for friction's bound.
                friction(bodies, c, c.material.friction * (jn + depth / (h * w)));
            }
            // Counted against the limit of the next pass (reset below: nothing was pushed inside
            // a solve).
            c.pushed += eased;
            count += u64::from(touching);
        }
    }
    if shift_out {
        contacts.iter_mut().for_each(|c| c.pushed = 0.0);
    }
    // The push inside the spring solve is part of the substep's motion, so it leaves its
    // distance over h as separating speed (1 mm is 0.5 m/s): what was pushed leaves at no more
    // than its restitution of the start-of-substep approach (Mueller et al. 2020).
    for c in contacts.iter_mut().filter(|c| c.pushed > 0.0) {
        let (v, w) = relative(bodies, c);
        if w <= 0.0 {
            continue;
        }
        let allowed = (-c.material.restitution * c.vn0).max(0.0);
        let vn = v.dot(c.normal);
        if vn > allowed {
            let jn = (allowed - vn) / w;
            apply(bodies, c.a, c.normal * jn, false);
            apply(bodies, c.b, c.normal * -jn, false);
        }
    }
    // Static surfaces have the last word: a particle squeezed between one and something that
    // cannot yield (the kinematic capsule, a heap above it) ends on the static's side, and the
    // other contact stays open for the next substep. Solved in order, the capsule's push came
    // after the ground's and drove the particles under a walker into the ground.
    for c in contacts
        .iter_mut()
        .filter(|c| matches!(c.b, Side::Static(_)))
    {
        if !evaluate(c, bodies, statics, false, 0.0) || c.depth <= 0.0 {
            continue;
        }
        // After a solve that pushed, only a centre behind the surface is put back; a shallower
        // overlap waits for the next solve. Lifting every particle the springs had let sink by
        // a fraction of a millimetre shook what rests above it: a cube on a cube on a 20 degree
        // slope crept 18 cm in 9 s (0.5 cm without), and a heap never stopped sliding.
        let radius = point_of(bodies, c.a, false).map_or(0.0, |(_, r)| r);
        if !shift_out && c.depth <= radius {
            continue;
        }
        let (v, w) = relative(bodies, c);
        if w <= 0.0 {
            continue;
        }
        push_out(bodies, c, w);
        let vn = v.dot(c.normal);
        if vn < 0.0 {
            apply(bodies, c.a, c.normal * (-vn / w), false);
        }
        count += 1;
    }
    count
}
