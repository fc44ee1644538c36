//! Test-only check of the narrow phase's shortcuts (candidates once per step, faces kept across
//! substeps, clear particles skipped while they cannot have come within reach): after each
//! contact search, every soft particle within reach of another soft body's surface, or inside
//! it, must hold a contact with that body, as a search of every triangle would give it.

use std::cell::Cell;
use std::collections::HashSet;

use super::body::Shape;
use super::contact::Side;
use super::desc::DeformableKind;
use super::geometry::closest_on_triangle;
use super::narrow::inside_closed;
use super::World;

thread_local! {
    /// Whether `after_find_contacts` checks (set by the test that wants it; the check costs a
    /// search of every triangle for every particle of every pair).
    pub(super) static ENABLED: Cell<bool> = const { Cell::new(false) };
    /// Particles checked so far that were within reach (so a test knows the check saw contacts).
    pub(super) static CHECKED: Cell<u64> = const { Cell::new(0) };
}

/// Panics, naming the particle, if a soft particle within reach of another awake-paired soft
/// body (at the predictions) has no contact with it.
pub(super) fn after_find_contacts(world: &World) {
    if !ENABLED.with(Cell::get) {
        return;
    }
    let held: HashSet<(u32, u32, u32)> = world
        .contacts
        .iter()
        .filter_map(|c| match (c.a, c.b) {
            (Side::Particle(a, p), Side::Triangle(b, ..)) => Some((a, p, b)),
            _ => None,
        })
        .collect();
    let margin = world.config.contact_margin;
    let soft = |i: usize| match &world.bodies[i].shape {
        Shape::Deformable(d) if d.kind == DeformableKind::Soft => Some(d),
        _ => None,
    };
    for i in 0..world.bodies.len() {
        for j in 0..world.bodies.len() {
            let (Some(di), Some(dj)) = (soft(i), soft(j)) else {
                continue;
            };
            let (bi, bj) = (&world.bodies[i], &world.bodies[j]);
            let reach = bi.radius + bj.radius;
            if i == j || (bi.asleep && bj.asleep) || bi.centre.distance(bj.centre) > reach {
                continue;
            }
            let gap = di.thickness + dj.thickness + margin;
            for (p, &x) in di.pred.iter().enumerate() {
                let nearest = dj
                    .triangles
                    .iter()
                    .map(|t| {
                        let [a, b, c] = t.map(|k| dj.pred[k as usize]);
                        x.distance(closest_on_triangle(x, a, b, c).0)
                    })
                    .fold(f32::INFINITY, f32::min);
                let inside = inside_closed(&dj.pred, &dj.triangles, x);
                // A hair inside the reach: the search and this one round differently.
                if !(inside || nearest < gap * (1.0 - 1e-3)) {
                    continue;
                }
                CHECKED.with(|c| c.set(c.get() + 1));
                assert!(
                    held.contains(&(i as u32, p as u32, j as u32)),
                    "step {}: particle {p} of body {i} is {nearest} m from body {j}'s surface \
                     (reach {gap} m, inside: {inside}) and has no contact with it",
                    world.steps
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

    use super::*;
    use crate::physics::world::{Material, PlaneDesc, WorldConfig};

    /// A heap of the game's jelly cubes forming (dropped in two layers onto the ground, tumbling
    /// onto each other for 1.5 s): at every substep the narrow phase's shortcuts lose no contact
    /// that a search of every triangle finds.
    #[test]
    fn the_narrow_phase_finds_every_soft_contact_in_a_forming_heap() {
        let mut world = World::new(WorldConfig::default()).expect("world");
        world
            .add_plane(&PlaneDesc {
                normal: Vec3::Y,
                offset: 0.0,
                material: Material::DEFAULT,
            })
            .expect("ground");
        let mut cubes = Vec::new();
        crate::game::dropper::drop_jellies(
            &mut world,
            &mut cubes,
            (14, 0),
            (Vec2::ZERO, 0.8),
            0.6,
            &crate::scene::JellyMaterialDesc::default(),
        )
        .expect("cubes");
        ENABLED.with(|e| e.set(true));
        for _ in 0..90 {
            world.step(1.0 / 60.0).expect("step");
        }
        ENABLED.with(|e| e.set(false));
        let checked = CHECKED.with(Cell::get);
        // The check is only worth something if the heap touched: thousands of particles in reach.
        assert!(checked > 10_000, "only {checked} particles were in reach");
    }
}
