//! Stage 3's narrow phase: turns a body (against the static colliders) or a pair of bodies into
//! contacts, evaluated at the predicted positions.

use glam::Vec3;

use super::body::{Body, Deformable, Shape};
use super::contact::{evaluate, point_of, start_velocity, Contact, Side};
use super::desc::{DeformableKind, StepStats};
use super::geometry::closest_on_triangle;
use super::statics::StaticCollider;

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
        resting_impulse: 0.0,
        pushed: 0.0,
    };
    if evaluate(&mut c, bodies, statics, true, reach) {
        keep(out, bodies, statics, c);
    }
}

/// Completes an evaluated contact with its material and start velocity and keeps it.
fn keep(out: &mut Vec<Contact>, bodies: &[Body], statics: &[StaticCollider], mut c: Contact) {
    c.material = material_of(bodies, statics, c.a).combine(material_of(bodies, statics, c.b));
    c.vn0 = start_velocity(bodies, &c);
    out.push(c);
}

fn material_of(bodies: &[Body], statics: &[StaticCollider], side: Side) -> super::desc::Material {
    match side {
        Side::Static(k) => statics[k as usize].material,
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
                // The collider is asked once per particle, and only a hit builds a contact
                // (what `evaluate` would find at the prediction, without asking again).
                for (p, &x) in d.pred.iter().enumerate() {
                    let Some(hit) = s.nearest(x, d.thickness + reach) else {
                        continue;
                    };
                    let c = Contact {
                        a: Side::Particle(i, p as u32),
                        b: Side::Static(k),
                        normal: hit.normal,
                        depth: d.thickness - hit.distance,
                        vn0: 0.0,
                        material: super::desc::Material::DEFAULT,
                        impulse: 0.0,
                        resting_impulse: 0.0,
                        pushed: 0.0,
                    };
                    keep(out, bodies, statics, c);
                }
            }
            Shape::Ball(_) => push(out, bodies, statics, Side::Ball(i), Side::Static(k), reach),
            // The game moves the player; the world does not stop it at walls.
            Shape::Capsule(_) => {}
        }
    }
}

/// A particle that may touch another body during this step, the triangle of that body it
/// touched last (`NO_TRIANGLE` when none), and, when it touched none, until when it is known
/// clear: while the other body's surface has moved less than `clear_until - moved` (its
/// [`Deformable::moved`]) minus the particle's own motion since `at`, it cannot have come within
/// reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    pub particle: u32,
    pub triangle: [u32; 3],
    pub clear_until: f64,
    pub at: Vec3,
}

/// No triangle remembered.
const NO_TRIANGLE: [u32; 3] = [u32::MAX; 3];

/// Particles of `i` that may touch `j` during a pair's substeps: for two deformables, the
/// candidates of [`candidates`] (`i`'s against `j`, then `j`'s against `i`), and how far the two
/// bodies' particles can move towards each other in this substep.
pub(crate) type PairCandidates<'a> = (&'a mut [Candidate], &'a mut [Candidate], f32);

/// Contacts between bodies `i` and `j` (bounding spheres overlap).
pub(crate) fn pair(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    (i, j): (u32, u32),
    reach: f32,
    stats: &mut StepStats,
    (ci, cj, motion): PairCandidates<'_>,
) {
    let (bi, bj) = (&bodies[i as usize], &bodies[j as usize]);
    match (&bi.shape, &bj.shape) {
        (Shape::Deformable(di), Shape::Deformable(dj)) => {
            match (di.kind, dj.kind) {
                // Cloth particles drape over the soft body's skin, and soft particles rest on
                // the sheet's triangles (two-sided: the sheet has no inside), so a jelly smaller
                // than the cloth's spacing cannot fall between its particles.
                (DeformableKind::Soft, DeformableKind::Soft)
                | (DeformableKind::Cloth, DeformableKind::Soft)
                | (DeformableKind::Soft, DeformableKind::Cloth) => {
                    if (di.kind, dj.kind) == (DeformableKind::Soft, DeformableKind::Soft) {
                        stats.soft_soft_pairs += 1;
                    }
                    particles_vs_surface(out, bodies, statics, (i, j), ci, reach, motion);
                    particles_vs_surface(out, bodies, statics, (j, i), cj, reach, motion);
                }
                (DeformableKind::Cloth, DeformableKind::Cloth) => stats.pairs_skipped += 1,
            }
        }
        (Shape::Deformable(d), Shape::Ball(_) | Shape::Capsule(_)) => {
            let other = side_of(bj, j);
            for p in 0..d.mesh.particles.len() as u32 {
                push(out, bodies, statics, Side::Particle(i, p), other, reach);
            }
            // A ball and the capsule's feet rest on a soft body's surface too: narrower than the
            // particle spacing, they would otherwise sink between the particles (a 1 kg ball of
            // 0.1 m went through a 1 m cube to the ground). Not on cloth: its particles are
            // close, and a kinematic foot through the thin sheet flips the normal.
            if let (DeformableKind::Soft, Some((feet, r))) = (d.kind, point_of(bodies, other, true))
            {
                if let Some((_, tri)) = d.tree.nearest(feet, r + d.thickness + reach) {
                    push(
                        out,
                        bodies,
                        statics,
                        other,
                        Side::Triangle(i, tri, [0.0; 3]),
                        reach,
                    );
                }
            }
        }
        (Shape::Ball(_) | Shape::Capsule(_), Shape::Deformable(_)) => {
            pair(out, bodies, statics, (j, i), reach, stats, (cj, ci, motion));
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

/// Whether the narrow phase of a pair reads particle candidates (two deformables, not both cloth).
pub(crate) fn uses_candidates(bodies: &[Body], (i, j): (u32, u32)) -> bool {
    match (&bodies[i as usize].shape, &bodies[j as usize].shape) {
        (Shape::Deformable(a), Shape::Deformable(b)) => {
            (a.kind, b.kind) != (DeformableKind::Cloth, DeformableKind::Cloth)
        }
        _ => false,
    }
}

/// Appends the particles of `i` that can touch `j`'s surface before the step ends: those within
/// `travel` (both bodies' motion bound for the rest of the step) plus the skins and `reach` of it
/// at the prediction, and, for a closed `j`, those inside it. Found once per step and pair, so the
/// substeps test a handful of particles instead of every particle in `j`'s box.
pub(crate) fn candidates(
    bodies: &[Body],
    (i, j): (u32, u32),
    reach: f32,
    travel: f32,
    out: &mut Vec<Candidate>,
) {
    let (Shape::Deformable(di), Shape::Deformable(dj)) =
        (&bodies[i as usize].shape, &bodies[j as usize].shape)
    else {
        return;
    };
    let gap = di.thickness + dj.thickness + reach + travel;
    let (lo, hi) = dj.tree.bounds();
    let (plo, phi) = (lo - Vec3::splat(gap), hi + Vec3::splat(gap));
    for (p, &x) in di.pred.iter().enumerate() {
        if x.cmplt(plo).any() || x.cmpgt(phi).any() {
            continue;
        }
        if dj.tree.any_within(x, gap) || inside_soft(dj, x) {
            out.push(Candidate {
                particle: p as u32,
                triangle: NO_TRIANGLE,
                clear_until: f64::NEG_INFINITY,
                at: x,
            });
        }
    }
}

/// Copies into `new` (one side of a pair's candidates) what each particle that was also in `old`
/// knew: its triangle and how long it stays clear (both are in particle order).
pub(crate) fn carry_over(new: &mut [Candidate], old: &[Candidate]) {
    let mut old = old.iter().peekable();
    for n in new {
        while old.next_if(|o| o.particle < n.particle).is_some() {}
        if let Some(o) = old.next_if(|o| o.particle == n.particle) {
            *n = *o;
        }
    }
}

fn side_of(body: &Body, index: u32) -> Side {
    match body.shape {
        Shape::Capsule(_) => Side::Capsule(index),
        _ => Side::Ball(index),
    }
}

/// Candidate particles of body `i` against the surface triangles of body `j`: for each one near
/// `j`, the nearest triangle point (face, edge or vertex) becomes a contact. A soft `j` is closed
/// (a particle found inside is pushed out); a cloth `j` is an open sheet (only triangles within
/// reach count).
///
/// Contacts persist: a particle whose closest point is still inside the face it touched in the
/// last substep, within reach, keeps that face without a search (a resting heap re-finds almost
/// every contact this way). A particle the search found clear of `j` by more than the reach is
/// not searched again until its own motion and the farthest any particle of `j` moved since
/// could have closed the clearance (what they moved, not the bound `motion` per substep: a
/// jiggling heap moves a few times less than its fastest particle allows), unless it is found
/// inside `j`. Only a particle that slid to the face's border, ran out of clearance or is
/// inside searches.
fn particles_vs_surface(
    out: &mut Vec<Contact>,
    bodies: &[Body],
    statics: &[StaticCollider],
    (i, j): (u32, u32),
    candidates: &mut [Candidate],
    reach: f32,
    motion: f32,
) {
    let (Shape::Deformable(di), Shape::Deformable(dj)) =
        (&bodies[i as usize].shape, &bodies[j as usize].shape)
    else {
        return;
    };
    let gap = di.thickness + dj.thickness + reach;
    // Searching a little further buys substeps without a search.
    let slack = gap.max(4.0 * motion);
    for c in candidates {
        let p = c.particle;
        let Some(&x) = di.pred.get(p as usize) else {
            continue;
        };
        // "Inside" is tested by face planes, which a dented body's motion can turn about a
        // point that stays well clear of its surface (a particle 7 cm inside a cube of a
        // forming heap, with no contact): a clear particle is skipped only while not inside.
        if c.triangle == NO_TRIANGLE
            && dj.moved + f64::from((x - c.at).length()) < c.clear_until
            && !inside_soft(dj, x)
        {
            continue;
        }
        let (still, last) = on_face(dj, c.triangle, x, gap);
        let tri = if still {
            Some(c.triangle)
        } else {
            match touch(dj, x, gap, slack, last) {
                Touch::Contact(tri) => Some(tri),
                Touch::Clear(clearance) => {
                    c.clear_until = dj.moved + f64::from(clearance);
                    c.at = x;
                    None
                }
            }
        };
        c.triangle = tri.unwrap_or(NO_TRIANGLE);
        if let Some(tri) = tri {
            let side = Side::Triangle(j, tri, [0.0; 3]);
            push(out, bodies, statics, Side::Particle(i, p), side, f32::MAX);
        }
    }
}

/// What a search of a deformable's triangles found for one point.
enum Touch {
    /// The triangle the point touches.
    Contact([u32; 3]),
    /// Outside and clear of every triangle by more than the reach, by at least this much.
    Clear(f32),
}

/// The triangle of deformable `d` that `x` touches: the nearest one within `gap`, or, when `x`
/// is inside a soft body's closed surface (the skin was crossed), the nearest one at any
/// distance. Otherwise how far beyond `gap` the nearest triangle is, up to `slack`. `last` is
/// the distance to the face `x` touched before (infinite for none): nothing farther can be
/// the answer, so the search starts bounded by it (the same answer, a fraction of the boxes).
fn touch(d: &Deformable, x: Vec3, gap: f32, slack: f32, last: f32) -> Touch {
    let (lo, hi) = d.tree.bounds();
    let pad = Vec3::splat(gap + slack);
    if x.cmplt(lo - pad).any() || x.cmpgt(hi + pad).any() {
        return Touch::Clear(slack);
    }
    // Widened past the nearest search's tie tolerance, so the last face and its ties stay in;
    // searched again unbounded when that finds nothing: for a particle 2.4e-5 m from its last
    // face, 5 m up, f32 rounding is more than the widening, and a touching particle was let go.
    let bounded = (gap + slack).min(last * (1.0 + 1e-3));
    let mut found = d.tree.nearest(x, bounded);
    if found.is_none() && bounded < gap + slack {
        found = d.tree.nearest(x, gap + slack);
    }
    if let Some((d2, tri)) = found {
        if d2 <= gap * gap {
            return Touch::Contact(tri);
        }
    }
    if inside_soft(d, x) {
        return match found {
            Some((_, tri)) => Touch::Contact(tri),
            None => d
                .tree
                .nearest(x, f32::INFINITY)
                .map_or(Touch::Clear(0.0), |(_, tri)| Touch::Contact(tri)),
        };
    }
    Touch::Clear(found.map_or(slack, |(d2, _)| d2.sqrt() - gap))
}

/// Whether `x` still projects inside the face of `tri` (not onto its border), within `gap` of it
/// on either side: then it is the face the search would find on a convex patch. Also the
/// distance from `x` to that triangle (infinite for none).
fn on_face(d: &Deformable, tri: [u32; 3], x: Vec3, gap: f32) -> (bool, f32) {
    if tri == NO_TRIANGLE {
        return (false, f32::INFINITY);
    }
    let [a, b, c] = tri.map(|k| d.pred[k as usize]);
    let (q, w) = closest_on_triangle(x, a, b, c);
    let d2 = (x - q).length_squared();
    (w.iter().all(|&w| w > 1e-3) && d2 <= gap * gap, d2.sqrt())
}

/// Whether `x` is inside soft body `d`'s closed surface (a cloth has no inside).
fn inside_soft(d: &Deformable, x: Vec3) -> bool {
    let (lo, hi) = d.tree.bounds();
    d.kind == DeformableKind::Soft
        && x.cmpge(lo).all()
        && x.cmple(hi).all()
        && inside_closed(&d.pred, &d.triangles, x)
}

/// Whether `x` is behind every face plane of a (convex-ish) closed surface.
pub(super) fn inside_closed(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3) -> bool {
    triangles.iter().all(|t| {
        let [a, b, c] = t.map(|k| pos[k as usize]);
        (b - a).cross(c - a).dot(x - a) < 0.0
    })
}
