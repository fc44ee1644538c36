//! Resting contact: stacks stay stacked, piles fall asleep.

mod common;

use common::world::{centroid, convex_penetration, soft_cube, surface_gap, world_with_ground};
use glam::Vec3;
use wobble::physics::world::{BodyHandle, Material, SphereDesc, WorldConfig};

const SIZE: f32 = 0.5;
const SKIN: f32 = 0.005;
const DT: f32 = 1.0 / 60.0;

fn stack(config: WorldConfig) -> (wobble::physics::world::World, Vec<BodyHandle>) {
    let mut world = world_with_ground(config, Material::DEFAULT);
    let cubes = (0..3)
        .map(|k| {
            let y = SIZE * 0.5 + k as f32 * (SIZE + 0.02) + 0.02;
            world
                .add_deformable(soft_cube(
                    SIZE,
                    Vec3::new(0.0, y, 0.0),
                    SKIN,
                    Material::DEFAULT,
                ))
                .expect("cube")
        })
        .collect();
    (world, cubes)
}

/// Worst overlap this step: cube against cube (both ways) and particles below the ground.
fn interpenetration(world: &wobble::physics::world::World, cubes: &[BodyHandle]) -> f32 {
    let mut worst = 0.0f32;
    for (i, &a) in cubes.iter().enumerate() {
        for &b in &cubes[i + 1..] {
            worst = worst.max(convex_penetration(world, a, b));
            worst = worst.max(convex_penetration(world, b, a));
        }
        for p in &world.mesh(a).expect("mesh").particles.pos {
            worst = worst.max(-p.y);
        }
    }
    worst
}

#[test]
fn three_stacked_soft_cubes_rest_for_ten_seconds() {
    let config = WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    };
    let (mut world, cubes) = stack(config);
    let mut worst = 0.0f32;
    for _ in 0..120 {
        world.step(DT).expect("step");
        worst = worst.max(interpenetration(&world, &cubes));
    }
    let top_start = centroid(&world, cubes[2]);
    let mut worst_rest = 0.0f32;
    let mut min_gap = f32::MAX;
    for _ in 0..600 {
        world.step(DT).expect("step");
        worst_rest = worst_rest.max(interpenetration(&world, &cubes));
        min_gap = min_gap
            .min(surface_gap(&world, cubes[1], cubes[0]))
            .min(surface_gap(&world, cubes[2], cubes[1]));
    }
    let drift = (centroid(&world, cubes[2]) - top_start).length();
    let gaps = [
        surface_gap(&world, cubes[1], cubes[0]),
        surface_gap(&world, cubes[2], cubes[1]),
    ];
    println!(
        "particle-to-surface gaps between cubes: at the end {gaps:?}, smallest while resting \
         {min_gap:.6} (skins sum to {})",
        2.0 * SKIN
    );
    let heights: Vec<f32> = cubes.iter().map(|&c| centroid(&world, c).y).collect();
    println!(
        "worst interpenetration: settling {worst:.5} m, resting {worst_rest:.5} m ({:.2}% of the cube); top drift {drift:.5} m; centres {heights:?}",
        100.0 * worst.max(worst_rest) / SIZE
    );
    assert!(
        worst.max(worst_rest) < 0.02 * SIZE,
        "interpenetration {worst} / {worst_rest}"
    );
    assert!(drift < 0.01, "top cube drifted {drift} m");
    // Still a stack: each cube above the one below.
    assert!(heights[0] < heights[1] && heights[1] < heights[2]);
    assert!(heights[2] > 2.0 * SIZE, "stack collapsed: {heights:?}");
}

#[test]
fn settled_pile_reports_every_body_asleep() {
    let (mut world, cubes) = stack(WorldConfig::default());
    for _ in 0..600 {
        world.step(DT).expect("step");
    }
    for &c in &cubes {
        assert!(world.is_asleep(c).expect("body"), "{c:?} still awake");
    }
    world.step(DT).expect("step");
    let s = *world.stats();
    assert_eq!(s.bodies_awake, 0);
    assert_eq!(s.particles_integrated, 0);
    assert!(s.particles_skipped > 0);
    assert_eq!(s.contacts, 0, "sleepers cost nothing: {s:?}");
}

#[test]
fn thrown_ball_wakes_a_sleeping_pile() {
    let (mut world, cubes) = stack(WorldConfig::default());
    for _ in 0..600 {
        world.step(DT).expect("step");
    }
    assert!(cubes.iter().all(|&c| world.is_asleep(c).expect("body")));
    world
        .add_sphere(&SphereDesc {
            position: Vec3::new(-2.0, 1.3, 0.0),
            velocity: Vec3::new(12.0, 0.0, 0.0),
            radius: 0.1,
            mass: 2.0,
            material: Material::DEFAULT,
        })
        .expect("ball");
    let before = centroid(&world, cubes[2]);
    for _ in 0..60 {
        world.step(DT).expect("step");
    }
    assert!(!world.is_asleep(cubes[2]).expect("body") || centroid(&world, cubes[2]) != before);
    assert!(
        (centroid(&world, cubes[2]) - before).length() > 0.01,
        "the top cube was not hit"
    );
}

#[test]
fn parameter_change_wakes_a_sleeping_body() {
    let (mut world, cubes) = stack(WorldConfig::default());
    for _ in 0..600 {
        world.step(DT).expect("step");
    }
    assert!(cubes.iter().all(|&c| world.is_asleep(c).expect("body")));
    let soft = Material {
        restitution: 0.0,
        friction: 0.2,
    };
    world.set_material(cubes[0], soft).expect("material");
    let kind = wobble::physics::SpringKind(0);
    let params = wobble::physics::SpringKindParams::new(3000.0, 4.0);
    world
        .mesh_mut(cubes[1])
        .expect("mesh")
        .set_kind(kind, params)
        .expect("kind");
    assert!(!world.is_asleep(cubes[0]).expect("body"));
    assert!(!world.is_asleep(cubes[1]).expect("body"));
    assert!(world.is_asleep(cubes[2]).expect("body"));
    world.step(DT).expect("step");
    assert_eq!(world.stats().bodies_awake, 2);
}
