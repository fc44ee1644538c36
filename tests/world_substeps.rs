//! Stiff soft bodies take more substeps: with XPBD the world raises a step's substeps while a
//! stiff soft body is awake, so stiff jellies thrown at the ground, at walls and under a thrown
//! ball keep their energy, and scenes without one cost what they did.

mod common;

use common::world::{jelly_cube_desc, world_with_ground};
use glam::{EulerRot, Quat, Vec3};
use wobble::game::box_collider;
use wobble::physics::world::{Material, SphereDesc, World, WorldConfig};
use wobble::scene::BoxDesc;

const DT: f32 = 1.0 / 60.0;

/// Energy may rise by this fraction of the start from f32 rounding alone.
const ENERGY_ROUNDING: f64 = 1e-5;

/// A game cube of side 0.5 m and `stiffness`, turned off its axes, thrown at `speed` down at the
/// ground or sideways into a 10 cm wall; the most energy over 3 s relative to the start and the
/// most substeps a step took.
fn throw(config: WorldConfig, stiffness: f32, speed: f32, wall: bool) -> (f64, u32) {
    let mut world = world_with_ground(config, Material::DEFAULT);
    if wall {
        let desc = BoxDesc {
            centre: [2.05, 1.5, 0.0],
            half_extents: [0.05, 1.5, 1.5],
            yaw_degrees: 0.0,
            pitch_degrees: 0.0,
            color: [0.5; 3],
            casts_shadow: true,
        };
        world.add_trimesh(&box_collider(&desc)).expect("wall");
    }
    let (centre, velocity) = if wall {
        (Vec3::new(1.0, 1.0, 0.0), Vec3::X * speed)
    } else {
        let down = Vec3::new(0.2, -1.0, 0.1).normalize();
        (Vec3::new(0.0, 1.5, 0.0), down * speed)
    };
    let desc = jelly_cube_desc(0.5, centre, velocity, stiffness);
    let h = wobble::game::add_jelly(&mut world, &desc)
        .expect("jelly")
        .handle;
    let turn = Quat::from_euler(EulerRot::XYZ, 0.3, 0.5, 0.2);
    for p in &mut world.mesh_mut(h).expect("mesh").particles.pos {
        *p = centre + turn * (*p - centre);
    }
    most_energy(world, 180)
}

/// Steps `world`; the most energy relative to the start and the most substeps a step took.
fn most_energy(mut world: World, steps: u32) -> (f64, u32) {
    let start = world.energy();
    let (mut most, mut substeps) = (start, 0);
    for _ in 0..steps {
        world.step(DT).expect("step");
        most = most.max(world.energy());
        substeps = substeps.max(world.stats().substeps);
    }
    ((most - start) / start, substeps)
}

/// The fixed step: substeps never raised.
fn fixed() -> WorldConfig {
    let mut config = WorldConfig::default();
    config.max_substeps = config.step.substeps;
    config
}

#[test]
fn stiff_jellies_thrown_at_the_ground_and_a_wall_never_gain_energy() {
    // At the fixed 8 substeps these gain +28 % to +333 % (k h^2 (w_a + w_b) = 5.2 and 10.4).
    // (120000 N/m would need 41 substeps, past the default `max_substeps` of 32: +2.4 % there.)
    for stiffness in [30000.0, 60000.0] {
        for speed in [10.0, 30.0] {
            for wall in [false, true] {
                let (gain, substeps) = throw(WorldConfig::default(), stiffness, speed, wall);
                let target = if wall { "a wall" } else { "the ground" };
                assert!(
                    gain <= ENERGY_ROUNDING,
                    "{stiffness} N/m cube at {speed} m/s into {target}: the energy rose by \
                     {:.3} % at {substeps} substeps",
                    100.0 * gain
                );
            }
        }
    }
    // The fixed step is what gained: the raise, not the throw, holds it.
    let (gain, substeps) = throw(fixed(), 30000.0, 10.0, false);
    assert_eq!(substeps, 8);
    assert!(
        gain > 0.1,
        "the fixed step held a 30000 N/m throw ({:.3} %): this test no longer shows the raise",
        100.0 * gain
    );
}

#[test]
fn the_game_ball_thrown_onto_stiff_jellies_never_gains_energy() {
    for (size, stiffness) in [
        (0.5, 30000.0),
        (1.0, 30000.0),
        (2.0, 30000.0),
        (1.0, 10000.0),
    ] {
        let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
        let centre = Vec3::new(0.0, 0.5 * size + 0.021, 0.0);
        let desc = jelly_cube_desc(size, centre, Vec3::ZERO, stiffness);
        wobble::game::add_jelly(&mut world, &desc).expect("jelly");
        world
            .add_sphere(&SphereDesc {
                position: Vec3::new(0.0, size + 0.5, 0.0),
                velocity: Vec3::new(0.3, -1.0, 0.2).normalize() * 14.0,
                radius: 0.15,
                mass: 2.0,
                material: Material::DEFAULT,
            })
            .expect("ball");
        let (gain, substeps) = most_energy(world, 360);
        assert!(
            gain <= ENERGY_ROUNDING,
            "the game's ball onto a {size} m, {stiffness} N/m cube: the energy rose by {:.3} % \
             at {substeps} substeps",
            100.0 * gain
        );
    }
}

#[test]
fn substeps_rise_with_stiffness_only_as_far_as_needed() {
    let most = |stiffness: f32, config: WorldConfig| {
        let mut world = world_with_ground(config, Material::DEFAULT);
        let desc = jelly_cube_desc(0.5, Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, stiffness);
        wobble::game::add_jelly(&mut world, &desc).expect("jelly");
        most_energy(world, 2).1
    };
    let config = WorldConfig::default();
    // The game's jelly costs what it did; stiffer ones take more, up to the most allowed.
    assert_eq!(most(1500.0, config), config.step.substeps);
    let (k30, k60) = (most(30000.0, config), most(60000.0, config));
    assert!(
        config.step.substeps < k30 && k30 < k60 && k60 <= config.max_substeps,
        "substeps {k30} at 30000 N/m and {k60} at 60000 N/m"
    );
    assert_eq!(most(1e6, config), config.max_substeps);
    // The stats say when the cap held a step back.
    let mut world = world_with_ground(config, Material::DEFAULT);
    let desc = jelly_cube_desc(0.5, Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, 1e6);
    wobble::game::add_jelly(&mut world, &desc).expect("jelly");
    world.step(DT).expect("step");
    let stats = world.stats();
    assert!(
        stats.substeps_wanted > stats.substeps,
        "wanted {} ran {}",
        stats.substeps_wanted,
        stats.substeps
    );
    assert_eq!(most(1e6, fixed()), config.step.substeps);
    // A stiffness edited through `mesh_mut` counts from the next step.
    let mut world = world_with_ground(config, Material::DEFAULT);
    let desc = jelly_cube_desc(0.5, Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, 1500.0);
    let h = wobble::game::add_jelly(&mut world, &desc)
        .expect("jelly")
        .handle;
    world.step(DT).expect("step");
    assert_eq!(world.stats().substeps, config.step.substeps);
    let mesh = world.mesh_mut(h).expect("mesh");
    for k in 0..mesh.kinds.len() {
        let mut params = mesh.kinds[k];
        params.stiffness = 30000.0;
        let kind = wobble::physics::SpringKind(k as _);
        mesh.set_kind(kind, params).expect("kind");
    }
    world.step(DT).expect("step");
    assert_eq!(world.stats().substeps, k30);
    // Asleep, a stiff body raises nothing.
    let mut world = world_with_ground(config, Material::DEFAULT);
    let desc = jelly_cube_desc(0.5, Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, 1e6);
    let h = wobble::game::add_jelly(&mut world, &desc)
        .expect("jelly")
        .handle;
    world.put_to_sleep(h).expect("sleep");
    world.step(DT).expect("step");
    assert_eq!(world.stats().substeps, config.step.substeps);
    for bad in [0, 1001] {
        let config = WorldConfig {
            max_substeps: bad,
            ..WorldConfig::default()
        };
        let Err(err) = World::new(config) else {
            panic!("max_substeps {bad} accepted");
        };
        let err = err.to_string();
        assert!(err.contains("max_substeps"), "{bad}: {err}");
    }
}
