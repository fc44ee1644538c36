//! Continuous collision of particles against static colliders: a particle's motion over a substep
//! is a segment, and where that segment enters a collider through its surface the particle goes
//! back to the side it came from. Contacts at the predicted positions only see where a particle
//! ends; a fast one ends past a thin wall's middle and is pushed out of its far face.

use glam::Vec3;

use super::body::{Body, Deformable, Shape};
use super::desc::DeformableKind;
use super::geometry::{closest_on_triangle, direction_or, triangle_normal};
use super::statics::{Heightfield, Static, StaticCollider, TriMesh};

/// Where a segment first enters a static collider: the fraction of the segment, the outward
/// normal on the side it came from, and how far out along it the segment started.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Entry {
    pub t: f32,
    pub normal: Vec3,
    pub start: f32,
}

/// How far behind a surface a segment may start and still count as coming from the front: the
/// resting solver leaves particles a hair inside after its last pass.
const START_SLACK: f32 = 1e-3;

/// Most passes of the feature sweep over one body and collider.
const FEATURE_PASSES: u32 = 4;

impl StaticCollider {
    /// First entry of the segment `from..to` into this collider, if any. A plane is crossed
    /// only by short moves (a fast particle's predicted position is pushed out on the right side
    /// at any depth), but the sweep after the resting contacts catches a particle that another
    /// contact pushed under it.
    pub fn entry(&self, from: Vec3, to: Vec3) -> Option<Entry> {
        match &self.shape {
            Static::Plane { normal, offset } => plane_entry(*normal, *offset, from, to),
            Static::Sphere { centre, radius } => sphere_entry(*centre, *radius, from, to),
            Static::Heightfield(h) => terrain_entry(h, from, to),
            Static::Mesh(m) => m.entry(from, to),
        }
    }
}

fn plane_entry(normal: Vec3, offset: f32, from: Vec3, to: Vec3) -> Option<Entry> {
    let (s0, s1) = (normal.dot(from) - offset, normal.dot(to) - offset);
    if s0 < -START_SLACK || s1 >= 0.0 || s0 <= s1 {
        return None;
    }
    Some(Entry {
        t: (s0.max(0.0) / (s0.max(0.0) - s1)).clamp(0.0, 1.0),
        normal,
        start: s0,
    })
}

fn sphere_entry(centre: Vec3, radius: f32, from: Vec3, to: Vec3) -> Option<Entry> {
    let (f, d) = (from - centre, to - from);
    let c = f.dot(f) - radius * radius;
    if c < -2.0 * radius * START_SLACK {
        // Started inside: the nearest-surface push handles it.
        return None;
    }
    let a = d.dot(d);
    let b = f.dot(d);
    let disc = b * b - a * c;
    if a <= 0.0 || b >= 0.0 || disc < 0.0 {
        return None;
    }
    let t = ((-b - disc.sqrt()) / a).max(0.0);
    if t > 1.0 {
        return None;
    }
    let (normal, _) = direction_or(from + d * t - centre, Vec3::Y);
    Some(Entry {
        t,
        normal,
        start: normal.dot(from - centre) - radius,
    })
}

/// Terrain is a height function: a particle below it is pushed up wherever it is, so only a
/// segment that dips under a ridge and comes out beyond it needs the sweep. Sampled at a quarter
/// of the grid spacing, then bisected.
fn terrain_entry(h: &Heightfield, from: Vec3, to: Vec3) -> Option<Entry> {
    let below = |p: Vec3| p.y < h.height(p.x, p.z);
    if below(from) {
        return None;
    }
    let along = (to - from) * Vec3::new(1.0, 0.0, 1.0);
    let n = (along.length() / (0.25 * h.spacing()))
        .ceil()
        .clamp(1.0, 64.0) as u32;
    let mut t0 = 0.0;
    for k in 1..=n {
        let t1 = k as f32 / n as f32;
        if below(from + (to - from) * t1) {
            let (mut lo, mut hi) = (t0, t1);
            for _ in 0..12 {
                let mid = 0.5 * (lo + hi);
                if below(from + (to - from) * mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let p = from + (to - from) * lo;
            let (y, normal) = h.height_and_normal(p.x, p.z);
            return Some(Entry {
                t: lo,
                normal,
                start: normal.dot(from - Vec3::new(p.x, y, p.z)),
            });
        }
        t0 = t1;
    }
    None
}

impl TriMesh {
    /// First triangle the segment passes through from its front (or, for a sheet with no
    /// solid depth, from either side), within the triangle.
    fn entry(&self, from: Vec3, to: Vec3) -> Option<Entry> {
        let (lo, hi) = (from.min(to), from.max(to));
        if hi.cmplt(self.min).any() || lo.cmpgt(self.max).any() {
            return None;
        }
        let two_sided = self.two_sided();
        let mut best: Option<Entry> = None;
        for (tri, &n) in self.triangles.iter().zip(&self.normals) {
            let a = self.vertices[tri[0] as usize];
            let (s0, s1) = (n.dot(from - a), n.dot(to - a));
            let (side, s0, s1) = if s0 >= 0.0 || !two_sided {
                (n, s0, s1)
            } else {
                (-n, -s0, -s1)
            };
            // Starts in front (or a hair behind) and ends behind.
            if s0 < -START_SLACK || s1 >= 0.0 || s0 <= s1 {
                continue;
            }
            let t = (s0.max(0.0) / (s0.max(0.0) - s1)).clamp(0.0, 1.0);
            if best.is_some_and(|b| b.t <= t) {
                continue;
            }
            let p = from + (to - from) * t;
            let [a, b, c] = tri.map(|i| self.vertices[i as usize]);
            let (q, _) = closest_on_triangle(p, a, b, c);
            // Within the triangle, with a little slack so a segment through a shared edge hits.
            if (q - p).length_squared() <= 1e-10 {
                best = Some(Entry {
                    t,
                    normal: side,
                    start: s0,
                });
            }
        }
        best
    }
}

/// Stage 7 for the awake deformables: every particle whose substep motion entered a static
/// collider goes back to the entry point, a skin's thickness out along the surface normal, and
/// loses its velocity into the surface (Coulomb friction takes tangential speed in proportion).
/// Only removes speed, so it cannot add energy. Returns the particles stopped.
pub(crate) fn sweep_particles(
    bodies: &mut [Body],
    awake: &[u32],
    statics: &[StaticCollider],
) -> u64 {
    let mut stopped = 0;
    for &i in awake {
        let body = &mut bodies[i as usize];
        let (centre, radius, material) = (body.centre, body.radius, body.material);
        let Shape::Deformable(d) = &mut body.shape else {
            continue;
        };
        for s in statics {
            if !s.may_touch(centre, radius) {
                continue;
            }
            // Under terrain is always pushed up, the way it came from; only a move longer than
            // the skin can pass a ridge and come out beyond it.
            let shortest = match s.shape {
                Static::Heightfield(_) => d.thickness,
                _ => 0.0,
            };
            let p = &mut d.mesh.particles;
            for k in 0..p.len() {
                let (from, to) = (d.start[k], p.pos[k]);
                if p.inv_mass[k] <= 0.0 || (to - from).length_squared() < shortest * shortest {
                    continue;
                }
                let Some(hit) = s.entry(from, to) else {
                    continue;
                };
                let n = hit.normal;
                // No farther out than it started: pushing a particle beyond its start against
                // the springs that pulled it in would add their energy every substep.
                let out = hit.start.clamp(0.0, d.thickness);
                p.pos[k] = from + (to - from) * hit.t + n * out;
                let v = p.vel[k];
                let vn = v.dot(n);
                if vn < 0.0 {
                    let vt = v - n * vn;
                    let (dir, speed) = direction_or(vt, Vec3::ZERO);
                    let friction = s.material.combine(material).friction;
                    let keep = (speed + friction * vn).max(0.0);
                    p.vel[k] = dir * keep;
                }
                stopped += 1;
            }
        }
    }
    stopped
}

/// A static point that passed through one of a soft body's faces during the substep: the face,
/// the touched point's weights, and the face's normal and the point's signed distance at the end.
struct Pierce {
    t: f32,
    tri: [u32; 3],
    w: [f32; 3],
    normal: Vec3,
    behind: f32,
    /// How far in front of the face the point was at the start of the substep.
    ahead: f32,
}

/// Stage 7 for static mesh features against soft bodies: a vertex or edge point of a static mesh
/// (a slab's edge, a wall's corner) that went through one of the body's faces during the substep,
/// from in front of it to behind it, pushes that face back out a skin's thickness, and the face
/// loses its speed towards the point. Found by the body's own motion, not by the nearest face
/// at the end: once an edge is deep inside a body, the nearest face may be on the far side and
/// would pull the body over it. A point that crossed no face but is found inside, within a few
/// skins of the nearest face, pushes that face back onto itself. Returns the faces pushed back.
pub(crate) fn sweep_features(
    bodies: &mut [Body],
    awake: &[u32],
    statics: &[StaticCollider],
    h: f32,
    gravity: f32,
) -> u64 {
    let mut pushed = 0;
    for &i in awake {
        let body = &mut bodies[i as usize];
        let (centre, radius) = (body.centre, body.radius);
        let pad = body.travel(h, gravity);
        let Shape::Deformable(d) = &mut body.shape else {
            continue;
        };
        let near_mesh =
            |s: &StaticCollider| matches!(s.shape, Static::Mesh(_)) && s.may_touch(centre, radius);
        if d.kind != DeformableKind::Soft || !statics.iter().any(near_mesh) {
            continue;
        }
        d.fit_tree();
        let (lo, hi) = d.tree.bounds();
        let pad = pad + d.thickness;
        // A quarter of the narrow phase's spacing: an edge of the body crossing the static edge
        // between two probes dents the surface by up to about the probe spacing.
        let spacing = 0.25 * d.feature_spacing;
        let (lo, hi) = (lo - Vec3::splat(pad), hi + Vec3::splat(pad));
        for s in statics {
            let Static::Mesh(m) = &s.shape else {
                continue;
            };
            if !s.may_touch(centre, radius) {
                continue;
            }
            // Pushing a face back moves its neighbours too, which may then have passed a point.
            for _ in 0..FEATURE_PASSES {
                let before = pushed;
                m.feature_points(centre, radius, spacing, |x| {
                    if x.cmplt(lo).any() || x.cmpgt(hi).any() {
                        return;
                    }
                    if let Some(p) = pierce(d, x, pad).or_else(|| resting_inside(d, x, pad)) {
                        push_face_back(d, &p);
                        pushed += 1;
                    }
                });
                if pushed == before {
                    break;
                }
            }
        }
    }
    pushed
}

/// The earliest face of `d` that static point `x` passed through in this substep.
fn pierce(d: &Deformable, x: Vec3, pad: f32) -> Option<Pierce> {
    let (x0, x1) = (&d.start, &d.mesh.particles.pos);
    let mut best: Option<Pierce> = None;
    d.tree
        .for_each_in_box(x - Vec3::splat(pad), x + Vec3::splat(pad), |tri| {
            let [a1, b1, c1] = tri.map(|k| x1[k as usize]);
            let n1 = triangle_normal(a1, b1, c1);
            let s1 = n1.dot(x - a1);
            if s1 >= 0.0 {
                return;
            }
            let [a0, b0, c0] = tri.map(|k| x0[k as usize]);
            let s0 = triangle_normal(a0, b0, c0).dot(x - a0);
            if s0 < -START_SLACK {
                return;
            }
            // Signed distance taken as linear in time: where it crosses zero, the point must lie
            // on the face as it was then.
            let t = (s0.max(0.0) / (s0.max(0.0) - s1)).clamp(0.0, 1.0);
            if best.as_ref().is_some_and(|b| b.t <= t) {
                return;
            }
            let lerp = |p: Vec3, q: Vec3| p + (q - p) * t;
            let (q, w) = closest_on_triangle(x, lerp(a0, a1), lerp(b0, b1), lerp(c0, c1));
            if (q - x).length_squared() > d.thickness * d.thickness {
                return;
            }
            best = Some(Pierce {
                t,
                tri,
                w,
                normal: n1,
                behind: s1,
                ahead: s0,
            });
        });
    best
}

/// A static point that is inside the body and within [`HOLD_DEPTH`] skins of its nearest face,
/// behind it: that face, to be pushed back onto the point. A point that crossed no face in this
/// substep gets here when the body slid or turned over it: a slab's edge pressing into the
/// crease between two faces was behind one face's plane (beyond that face's border) before the
/// face came over it. `pad` widens the tree's boxes (fitted to the predictions) to the positions.
fn resting_inside(d: &Deformable, x: Vec3, pad: f32) -> Option<Pierce> {
    let pos = &d.mesh.particles.pos;
    let reach = HOLD_DEPTH * d.thickness;
    let mut best: Option<(f32, Pierce)> = None;
    let r = Vec3::splat(reach + pad);
    d.tree.for_each_in_box(x - r, x + r, |tri| {
        let [a, b, c] = tri.map(|k| pos[k as usize]);
        let (q, w) = closest_on_triangle(x, a, b, c);
        let d2 = (q - x).length_squared();
        if d2 > reach * reach || best.as_ref().is_some_and(|(b2, _)| *b2 <= d2) {
            return;
        }
        let normal = triangle_normal(a, b, c);
        let p = Pierce {
            t: 0.0,
            tri,
            w,
            normal,
            behind: normal.dot(x - a),
            ahead: 0.0,
        };
        best = Some((d2, p));
    });
    let (_, p) = best?;
    (p.behind < 0.0 && winding_number(pos, &d.triangles, x) > 0.5).then_some(p)
}

/// The generalized winding number of a closed surface around `x` (1 inside, 0 outside, also for
/// a dented or non-convex surface), from the triangles' solid angles (Van Oosterom and
/// Strackee 1983).
fn winding_number(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3) -> f32 {
    let mut sum = 0.0f32;
    for t in triangles {
        let [a, b, c] = t.map(|k| pos[k as usize] - x);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let det = a.dot(b.cross(c));
        let div = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        sum += 2.0 * det.atan2(div);
    }
    sum / (4.0 * std::f32::consts::PI)
}

/// How many skins deep inside a soft body a static point may be and still push the nearest
/// face back onto itself; deeper, the nearest face may be the far one.
const HOLD_DEPTH: f32 = 3.0;

/// Moves the pierced face back along its normal until the point is as far in front as it was at
/// the start of the substep (at most a skin's thickness), split over its particles by weight and
/// inverse mass, and removes the face's speed towards it.
fn push_face_back(d: &mut Deformable, p: &Pierce) {
    let part = &mut d.mesh.particles;
    let im = p.tri.map(|k| part.inv_mass[k as usize]);
    let wsum: f32 = (0..3).map(|k| p.w[k] * p.w[k] * im[k]).sum();
    if wsum <= 0.0 {
        return;
    }
    // Back to where it started at most, as for particles.
    let out = p.ahead.clamp(0.0, d.thickness);
    let shift = p.normal * ((out - p.behind) / wsum);
    let v: Vec3 = (0..3).map(|k| part.vel[p.tri[k] as usize] * p.w[k]).sum();
    let approach = v.dot(p.normal).max(0.0) / wsum;
    for ((&i, &w), &im) in p.tri.iter().zip(&p.w).zip(&im) {
        let (i, share) = (i as usize, w * im);
        part.pos[i] -= shift * share;
        part.vel[i] -= p.normal * (approach * share);
    }
}
