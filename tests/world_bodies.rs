//! Body against body: soft bodies against each other, against balls and the player's capsule.

mod common;

use common::world::{centroid, convex_penetration, soft_cube, world_with_ground};
use glam::Vec3;
use wobble::physics::world::{closest_on_segment, CapsuleDesc, Material, World, WorldConfig};
use wobble::physics::{Environment, StepConfig};

const DT: f32 = 1.0 / 60.0;

#[test]
fn soft_cubes_thrown_at_each_other_bounce_without_passing_through() {
    let config = WorldConfig {
        step: StepConfig {
            environment: Environment::NONE,
            ..StepConfig::game_default()
        },
        ..WorldConfig::default()
    };
    let mut world = World::new(config).expect("world");
    let mut cube = |x: f32, vx: f32, y: f32| {
        let mut d = soft_cube(0.5, Vec3::new(x, y, 0.0), 0.005, Material::DEFAULT);
        d.mesh.particles.vel.fill(Vec3::new(vx, 0.0, 0.0));
        world.add_deformable(d).expect("cube")
    };
    // Offset in y so corners meet faces and edges meet edges.
    let (a, b) = (cube(-1.0, 4.0, 0.0), cube(1.0, -4.0, 0.2));
    let mut worst = 0.0f32;
    for _ in 0..90 {
        world.step(DT).expect("step");
        worst = worst
            .max(convex_penetration(&world, a, b))
            .max(convex_penetration(&world, b, a));
    }
    let (ca, cb) = (centroid(&world, a), centroid(&world, b));
    println!("soft-soft head-on at 8 m/s: worst interpenetration {worst:.4} m; centres {ca} {cb}");
    assert!(worst < 0.02 * 0.5, "interpenetration {worst}");
    assert!(ca.x < cb.x - 0.4, "passed through: {ca} {cb}");
    let va = world.mesh(a).expect("mesh").particles.vel[0].x;
    assert!(va < 0.5, "a is still pushing into b: {va}");
}

#[test]
fn player_capsule_pushes_a_sleeping_cube_and_never_overlaps_it() {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let cube = world
        .add_deformable(soft_cube(
            0.5,
            Vec3::new(0.0, 0.26, 0.0),
            0.005,
            Material::DEFAULT,
        ))
        .expect("cube");
    for _ in 0..120 {
        world.step(DT).expect("step");
    }
    assert!(
        world.is_asleep(cube).expect("cube"),
        "cube should have settled"
    );
    let start = centroid(&world, cube);
    let (radius, half) = (0.3, 0.5);
    let player = world
        .add_capsule(&CapsuleDesc {
            position: Vec3::new(-1.0, 0.8, 0.0),
            velocity: Vec3::ZERO,
            half_height: half,
            radius,
            material: Material::DEFAULT,
        })
        .expect("capsule");
    let mut closest = f32::MAX;
    for k in 0..90 {
        let pos = Vec3::new(-1.0 + 1.5 * k as f32 * DT, 0.8, 0.0);
        world
            .set_capsule(player, pos, Vec3::new(1.5, 0.0, 0.0))
            .expect("capsule");
        world.step(DT).expect("step");
        let c = world.position_velocity(player).expect("capsule").0;
        let (s0, s1) = (c - Vec3::Y * half, c + Vec3::Y * half);
        for p in &world.mesh(cube).expect("mesh").particles.pos {
            closest = closest.min((closest_on_segment(*p, s0, s1).0 - *p).length());
        }
    }
    let moved = centroid(&world, cube) - start;
    println!("capsule push: cube moved {moved}, closest particle to the core {closest:.4} (radius {radius})");
    assert!(moved.x > 0.3, "the cube was not pushed: {moved}");
    assert!(
        closest > radius - 0.02,
        "a particle entered the capsule: {closest}"
    );
}

#[test]
fn cloth_drapes_over_a_soft_cube_without_entering_it() {
    use wobble::physics::world::DeformableDesc;
    use wobble::physics::{build_cloth, ClothDesc};
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let cube = world
        .add_deformable(soft_cube(
            0.5,
            Vec3::new(0.0, 0.26, 0.0),
            0.005,
            Material::DEFAULT,
        ))
        .expect("cube");
    let (n, spacing) = (16u32, 0.06);
    let half = 0.5 * spacing * (n - 1) as f32;
    let cloth = build_cloth(&ClothDesc {
        width: n,
        height: n,
        spacing,
        origin: Vec3::new(-half, 0.8, -half),
        ..ClothDesc::default()
    })
    .expect("cloth");
    let sheet = world
        .add_deformable(DeformableDesc::cloth(cloth, 0.01, Material::DEFAULT))
        .expect("cloth");
    let mut worst = 0.0f32;
    for _ in 0..180 {
        world.step(DT).expect("step");
        worst = worst.max(convex_penetration(&world, sheet, cube));
    }
    let lowest_on_top =
        world.mesh(sheet).expect("mesh").particles.pos[(n * n / 2 + n / 2) as usize];
    println!(
        "cloth on soft cube: worst penetration {worst:.4} m, centre particle at {lowest_on_top}"
    );
    assert!(worst < 0.01, "cloth entered the cube by {worst} m");
    assert!(lowest_on_top.y > 0.5, "cloth fell through: {lowest_on_top}");
}
