//! Cloth self-collision: a strip folded in three and dropped onto the ground keeps its layers
//! apart, where the same strip without it collapses into itself; bad settings are named.

use glam::Vec3;
use wobble::physics::world::{DeformableDesc, Material, PlaneDesc, World, WorldConfig};
use wobble::physics::{
    build_cloth, Cloth, ClothDesc, Integrator, PhysicsError, SelfCollision, SpringKindParams,
    StepConfig, Stepper,
};

const THICKNESS: f32 = 0.015;
const SPACING: f32 = 0.02;

/// A 16 x 48 strip, free (the heap test folds it before dropping it).
fn strip(self_collision: bool) -> Cloth {
    build_cloth(&ClothDesc {
        width: 16,
        height: 48,
        spacing: SPACING,
        origin: Vec3::new(-0.15, 1.0, 0.0),
        u_axis: Vec3::X,
        v_axis: Vec3::NEG_Y,
        particle_mass: 0.001,
        stretch: SpringKindParams::new(1000.0, 0.01),
        shear: SpringKindParams::new(500.0, 0.01),
        bend: SpringKindParams::new(1.0, 0.001),
        self_collision: self_collision.then_some(THICKNESS),
        ..ClothDesc::default()
    })
    .unwrap()
}

/// Smallest distance between particles that were at least two thicknesses apart at rest.
fn closest_far_pair(pos: &[Vec3], rest: &[Vec3]) -> f32 {
    let mut best = f32::MAX;
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            if rest[i].distance(rest[j]) > 2.0 * THICKNESS {
                best = best.min(pos[i].distance(pos[j]));
            }
        }
    }
    best
}

/// Folds the strip like paper into three layers along its length, one spacing apart, just
/// above the ground: without self-collision the upper layers fall through the lower ones.
fn fold_in_three(pos: &mut [Vec3]) {
    let rows = pos.len() / 16;
    let layer_rows = rows.div_ceil(3);
    for (k, p) in pos.iter_mut().enumerate() {
        let (row, col) = (k / 16, k % 16);
        let (layer, t) = (row / layer_rows, row % layer_rows);
        let along = if layer % 2 == 0 {
            t
        } else {
            layer_rows - 1 - t
        };
        *p = Vec3::new(
            col as f32 * SPACING,
            0.05 + layer as f32 * SPACING,
            along as f32 * SPACING,
        );
    }
}

/// Drops the folded strip on a ground plane for 2 s; the closest far pair over the run and the
/// highest particle at the end.
fn drop_on_ground(self_collision: bool) -> (f32, f32) {
    let mut cloth = strip(self_collision);
    let rest = cloth.mesh.particles.pos.clone();
    fold_in_three(&mut cloth.mesh.particles.pos);
    let mut world = World::new(WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    })
    .unwrap();
    world
        .add_plane(&PlaneDesc {
            normal: Vec3::Y,
            offset: 0.0,
            material: Material::DEFAULT,
        })
        .unwrap();
    let h = world
        .add_deformable(DeformableDesc::cloth(cloth, 0.005, Material::DEFAULT))
        .unwrap();
    let mut closest = f32::MAX;
    for _ in 0..120 {
        world.step(1.0 / 60.0).unwrap();
        closest = closest.min(closest_far_pair(
            &world.mesh(h).unwrap().particles.pos,
            &rest,
        ));
    }
    let top = world
        .mesh(h)
        .unwrap()
        .particles
        .pos
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    (closest, top)
}

#[test]
fn a_folded_strip_dropped_on_the_ground_keeps_its_layers_instead_of_collapsing_into_itself() {
    let (with, top_with) = drop_on_ground(true);
    let (without, _) = drop_on_ground(false);
    println!("closest far pair {with} m with, {without} m without; heap {top_with} m tall");
    // Layers stay apart (the push is one projection per substep, so allow some squeeze) ...
    assert!(
        with >= 0.5 * THICKNESS,
        "closest layers {with} m apart with self-collision"
    );
    // ... and stack: the heap is several layers tall, not one sheet.
    assert!(top_with > 2.0 * THICKNESS, "heap only {top_with} m tall");
    // Without it the same strip passes through itself.
    assert!(
        without < 0.2 * THICKNESS,
        "closest {without} m without: the test shows nothing"
    );
}

#[test]
fn self_collision_is_refused_outside_xpbd_and_with_bad_settings() {
    let mut cloth = strip(true);
    let mut stepper =
        Stepper::new(StepConfig::new(Integrator::SymplecticEuler, 1.0 / 600.0)).unwrap();
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("XPBD"), "{err}");
    let err = SelfCollision::new(f32::NAN, 0.3, vec![Vec3::ZERO]).unwrap_err();
    assert!(err.to_string().contains("thickness"), "{err}");
    let err = SelfCollision::new(0.01, 2.0, vec![Vec3::ZERO]).unwrap_err();
    assert!(err.to_string().contains("friction"), "{err}");
    // Rest positions that do not match the mesh are caught at the step.
    let mut cloth = strip(true);
    if let Some(sc) = &mut cloth.mesh.self_collision {
        sc.rest.pop();
    }
    let mut stepper = Stepper::new(StepConfig::game_default()).unwrap();
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(
        matches!(err, PhysicsError::InconsistentMesh { .. }),
        "{err}"
    );
}
