//! Stage 3's narrow phase: turns a body (against the static colliders) or a pair of bodies into
//! contacts, evaluated at the predicted positions.

use glam::Vec3;

use super::body::{Body, Shape};
use super::contact::{evaluate, start_velocity, Contact, Side};
use super::desc::{DeformableKind, StepStats};
use super::geometry::closest_on_segment;
use super::geometry::closest_on_triangle;
use super::statics::{Static, StaticCollider, TriMesh};

/// Tries one contact; keeps it when the surfaces are within `reach` at the prediction.
fn push(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    a: Side,
    b: Side,
    reach: f32,
) {
    let mut c = Contact {
        a,
        b,
        normal: Vec3::Y,
        depth: 0.0,
        vn0: 0.0,
        material: super::desc::Material::DEFAULT,
        impulse: 0.0,
    };
    if evaluate(&mut c, bodies, statics, true, reach) {
        c.material = material_of(bodies, statics, a).combine(material_of(bodies, statics, b));
        c.vn0 = start_velocity(bodies, &c);
        out.push(c);
    }
}

fn material_of(bodies: &[Body], statics: &[StaticCollider], side: Side) -> super::desc::Material {
    match side {
        Side::Static(k) | Side::Fixed(k, _) => statics[k as usize].material,
        Side::Particle(b, _) | Side::Ball(b) | Side::Capsule(b) | Side::Triangle(b, ..) => {
            bodies[b as usize].material
        }
    }
}

/// Contacts of body `i` with every static collider its bounding sphere can touch.
pub(crate) fn body_vs_statics(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    i: u32,
    reach: f32,
) {
    let body = &bodies[i as usize];
    for (k, s) in statics.iter().enumerate() {
        if !s.may_touch(body.centre, body.radius) {
            continue;
        }
        let k = k as u32;
        match &body.shape {
            Shape::Deformable(d) => {
                for p in 0..d.mesh.particles.len() as u32 {
                    push(
                        out,
                        bodies,
                        statics,
                        Side::Particle(i, p),
                        Side::Static(k),
                        reach,
                    );
                }
                if let (Static::Mesh(m), DeformableKind::Soft) = (&s.shape, d.kind) {
                    mesh_features_vs_surface(out, bodies, statics, (i, k), m, reach);
                }
            }
            Shape::Ball(_) => push(out, bodies, statics, Side::Ball(i), Side::Static(k), reach),
            // The game moves the player; the world does not stop it at walls.
            Shape::Capsule(_) => {}
        }
    }
}

/// Contacts between bodies `i` and `j` (bounding spheres overlap).
pub(crate) fn pair(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    (i, j): (u32, u32),
    reach: f32,
    stats: &mut StepStats,
) {
    let (bi, bj) = (&bodies[i as usize], &bodies[j as usize]);
    match (&bi.shape, &bj.shape) {
        (Shape::Deformable(di), Shape::Deformable(dj)) => {
            match (di.kind, dj.kind) {
                (DeformableKind::Soft, DeformableKind::Soft) => {
                    stats.soft_soft_pairs += 1;
                    particles_vs_surface(out, bodies, statics, i, j, reach);
                    particles_vs_surface(out, bodies, statics, j, i, reach);
                }
                // Cloth particles drape over the soft body's skin, and soft particles rest on
                // the sheet's triangles (two-sided: the sheet has no inside), so a jelly smaller
                // than the cloth's spacing cannot fall between its particles.
                (DeformableKind::Cloth, DeformableKind::Soft) => {
                    particles_vs_surface(out, bodies, statics, i, j, reach);
                    particles_vs_surface(out, bodies, statics, j, i, reach);
                }
                (DeformableKind::Soft, DeformableKind::Cloth) => {
                    particles_vs_surface(out, bodies, statics, j, i, reach);
                    particles_vs_surface(out, bodies, statics, i, j, reach);
                }
                (DeformableKind::Cloth, DeformableKind::Cloth) => stats.pairs_skipped += 1,
            }
        }
        (Shape::Deformable(d), Shape::Ball(_) | Shape::Capsule(_)) => {
            let other = side_of(bj, j);
            for p in 0..d.mesh.particles.len() as u32 {
                push(out, bodies, statics, Side::Particle(i, p), other, reach);
            }
        }
        (Shape::Ball(_) | Shape::Capsule(_), Shape::Deformable(_)) => {
            pair(out, bodies, statics, (j, i), reach, stats);
        }
        (Shape::Ball(_), Shape::Ball(_) | Shape::Capsule(_)) => {
            push(out, bodies, statics, Side::Ball(i), side_of(bj, j), reach);
        }
        (Shape::Capsule(_), Shape::Ball(_)) => {
            push(out, bodies, statics, Side::Ball(j), Side::Capsule(i), reach);
        }
        (Shape::Capsule(_), Shape::Capsule(_)) => {}
    }
}

fn side_of(body: &Body, index: u32) -> Side {
    match body.shape {
        Shape::Capsule(_) => Side::Capsule(index),
        _ => Side::Ball(index),
    }
}

/// Particles of body `i` against the surface triangles of body `j`: for each particle inside
/// `j`'s bounding sphere, the nearest triangle point (face, edge or vertex) becomes a contact.
/// A soft `j` is closed (a particle found inside is pushed out); a cloth `j` is an open sheet
/// (only triangles within reach count).
fn particles_vs_surface(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    i: u32,
    j: u32,
    reach: f32,
) {
    let (Shape::Deformable(di), Shape::Deformable(dj)) =
        (&bodies[i as usize].shape, &bodies[j as usize].shape)
    else {
        return;
    };
    let bj = &bodies[j as usize];
    let gap = di.thickness + dj.thickness + reach;
    let (lo, hi) = padded_bounds(&dj.pred, gap);
    for (p, &x) in di.pred.iter().enumerate() {
        let r = bj.radius + gap;
        if (x - bj.centre).length_squared() > r * r || x.cmplt(lo).any() || x.cmpgt(hi).any() {
            continue;
        }
        let tri = match dj.kind {
            DeformableKind::Soft => contact_triangle(&dj.pred, &dj.triangles, x, gap),
            DeformableKind::Cloth => nearest_triangle(&dj.pred, &dj.triangles, x, gap).map(|t| t.1),
        };
        if let Some(tri) = tri {
            let side = Side::Triangle(j, tri, [0.0; 3]);
            push(
                out,
                bodies,
                statics,
                Side::Particle(i, p as u32),
                side,
                f32::MAX,
            );
        }
    }
}

/// The triangle `x` touches: the nearest one within `gap`, or, when `x` is inside the closed
/// surface (the skin was crossed), the nearest one at any distance.
fn contact_triangle(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3, gap: f32) -> Option<[u32; 3]> {
    match nearest_triangle(pos, triangles, x, gap) {
        Some((_, tri)) => Some(tri),
        None if inside_closed(pos, triangles, x) => {
            nearest_triangle(pos, triangles, x, f32::INFINITY).map(|(_, tri)| tri)
        }
        None => None,
    }
}

/// The triangle nearest `x` (faces, edges and vertices) among those whose plane passes within
/// `within` of it, and the squared distance to it. The plane test is a cheap filter: a far point
/// needs no closest-point search.
///
/// Ties (a point nearest a shared edge or vertex) go to the triangle that faces the point most
/// directly, so a corner resting on a corner pushes along the top face's normal, not a side's.
fn nearest_triangle(
    pos: &[Vec3],
    triangles: &[[u32; 3]],
    x: Vec3,
    within: f32,
) -> Option<(f32, [u32; 3])> {
    let mut best: Option<(f32, f32, [u32; 3])> = None;
    let within2 = within * within;
    for &tri in triangles {
        let [a, b, c] = tri.map(|k| pos[k as usize]);
        let n = (b - a).cross(c - a);
        let s = n.dot(x - a);
        if s * s > within2 * n.length_squared() {
            continue;
        }
        let (q, _) = closest_on_triangle(x, a, b, c);
        let d2 = (x - q).length_squared();
        if d2 > within2 {
            continue;
        }
        let facing = || n.dot(x - q) / (n.length_squared() * d2).sqrt().max(1e-30);
        let better = match best {
            None => true,
            Some((b2, bf, _)) => {
                d2 < b2 * (1.0 - 1e-4) || (d2 <= b2 * (1.0 + 1e-4) && facing() > bf)
            }
        };
        if better {
            best = Some((d2, facing(), tri));
        }
    }
    best.map(|(d2, _, tri)| (d2, tri))
}

/// Vertices and edges of static mesh `k` against the faces of soft body `i`: a wall's corner or a
/// table's edge can poke between a soft body's particles, which particle tests alone miss. Edges
/// are sampled inside the body's bounding sphere at the body's feature spacing.
fn mesh_features_vs_surface(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    (i, k): (u32, u32),
    mesh: &TriMesh,
    reach: f32,
) {
    let body = &bodies[i as usize];
    let Shape::Deformable(d) = &body.shape else {
        return;
    };
    let (centre, r) = (body.centre, body.radius);
    let gap = d.thickness + reach;
    let (lo, hi) = padded_bounds(&d.pred, gap);
    let mut probe = |x: Vec3| {
        if (x - centre).length_squared() > r * r || x.cmplt(lo).any() || x.cmpgt(hi).any() {
            return;
        }
        if let Some(tri) = contact_triangle(&d.pred, &d.triangles, x, gap) {
            let side = Side::Triangle(i, tri, [0.0; 3]);
            push(out, bodies, statics, Side::Fixed(k, x), side, f32::MAX);
        }
    };
    let (vertices, edges) = mesh.features();
    for &v in vertices {
        probe(v);
    }
    for &[a, b] in edges {
        let (a, b) = (vertices[a as usize], vertices[b as usize]);
        let (q, t) = closest_on_segment(centre, a, b);
        let off2 = (q - centre).length_squared();
        if off2 > r * r {
            continue;
        }
        // The chord of the segment inside the sphere, sampled at the feature spacing.
        let len = (b - a).length();
        let half = (r * r - off2).sqrt() / len.max(1e-9);
        let (t0, t1) = ((t - half).max(0.0), (t + half).min(1.0));
        let n = ((t1 - t0) * len / d.feature_spacing)
            .ceil()
            .clamp(1.0, 256.0) as u32;
        for s in 1..n {
            probe(a + (b - a) * (t0 + (t1 - t0) * s as f32 / n as f32));
        }
    }
}

/// The box around `points`, grown by `pad` on every side: a point outside it touches nothing.
fn padded_bounds(points: &[Vec3], pad: f32) -> (Vec3, Vec3) {
    let (lo, hi) = points.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    (lo - Vec3::splat(pad), hi + Vec3::splat(pad))
}

/// Whether `x` is behind every face plane of a (convex-ish) closed surface.
fn inside_closed(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3) -> bool {
    triangles.iter().all(|t| {
        let [a, b, c] = t.map(|k| pos[k as usize]);
        (b - a).cross(c - a).dot(x - a) < 0.0
    })
}
