//! Friction and velocities where soft bodies rest on each other: static friction holds a cube on
//! a cube on a slope gentler than its friction angle, and the particles of a heap move as fast
//! as their stored velocities say.

mod common;

use common::world::{centroid, game_jelly};
use glam::{Quat, Vec3};
use wobble::bench::pile::{inner_half_for, pen_config, Pen};
use wobble::physics::world::{BodyHandle, Material, PlaneDesc, World, WorldConfig};

/// A game jelly cube of side `size` at `centre`, turned by `turn`.
fn jelly(world: &mut World, size: f32, centre: Vec3, turn: Quat) -> BodyHandle {
    game_jelly(world, size, centre, turn, Vec3::ZERO, 1500.0)
}

/// Two game cubes stacked on a 15 and a 20 degree plane (their friction, 0.6, holds to 31
/// degrees; the pair tips at about 27): from 1 s to 10 s the upper one moves less than 2 cm on
/// the lower one. A contact the spring solve had pushed clear once got no friction, and the
/// upper cube crept 17-21 cm at 20 degrees.
#[test]
fn a_cube_on_a_cube_on_a_slope_stays_put() {
    // Grippy ground too: with the lower cube asleep on it, friction once walked the upper one.
    for (degrees, ground) in [(15.0f32, 0.6f32), (20.0, 0.6), (20.0, 10.0)] {
        let t = degrees.to_radians();
        let n = Vec3::new(-t.sin(), t.cos(), 0.0);
        let mut world = World::new(WorldConfig::default()).expect("world");
        world
            .add_plane(&PlaneDesc {
                normal: n,
                offset: 0.0,
                material: Material {
                    restitution: 0.1,
                    friction: ground,
                },
            })
            .expect("plane");
        let turn = Quat::from_rotation_z(t);
        let lower = jelly(&mut world, 0.5, n * 0.27, turn);
        let upper = jelly(&mut world, 0.5, n * 0.82, turn);
        let offset = |w: &World| centroid(w, upper) - centroid(w, lower);
        let mut start = Vec3::ZERO;
        for step in 1..=600 {
            world.step(1.0 / 60.0).expect("step");
            if step == 60 {
                start = offset(&world);
            }
        }
        let slid = (offset(&world) - start).length();
        let asleep =
            world.is_asleep(upper).expect("upper") && world.is_asleep(lower).expect("lower");
        println!("{degrees} deg, ground friction {ground}: the upper cube slid {slid:.4} m on the lower one in 9 s, both asleep {asleep}");
        assert!(slid < 0.02, "{degrees} deg, ground {ground}: slid {slid} m");
        assert!(asleep, "{degrees} deg, ground {ground}: not asleep");
    }
}

/// 72 game cubes heaped in the pen, never put to sleep: after 5 s every particle's stored speed
/// is within 5 cm/s of how fast it actually moved over the last step, and at most a handful of
/// contacts are still found colliding. The push inside the spring solve once moved positions
/// only: a particle sitting still on the cube below kept over 1 m/s of approach, and hundreds of
/// contacts collided every step in a heap at rest.
#[test]
fn a_heap_moves_as_fast_as_its_velocities_say() {
    let mut config = pen_config(inner_half_for(72));
    config.sleep_time = None;
    let mut pen = Pen::new(72, config).expect("pen");
    for _ in 0..300 {
        pen.world.step(1.0 / 60.0).expect("step");
    }
    let before: Vec<Vec<Vec3>> = pen
        .cubes
        .iter()
        .map(|&h| pen.world.mesh(h).expect("mesh").particles.pos.clone())
        .collect();
    pen.world.step(1.0 / 60.0).expect("step");
    let mut worst = 0.0f32;
    for (&h, before) in pen.cubes.iter().zip(&before) {
        let p = &pen.world.mesh(h).expect("mesh").particles;
        for ((x, x0), v) in p.pos.iter().zip(before).zip(&p.vel) {
            let moved = (*x - *x0).length() * 60.0;
            worst = worst.max((v.length() - moved).abs());
        }
    }
    let colliding = pen.world.stats().colliding;
    println!("heap: stored speed off the motion by at most {worst:.4} m/s, {colliding} colliding contacts");
    assert!(worst < 0.05, "a stored speed is {worst} m/s off the motion");
    assert!(
        colliding <= 10,
        "{colliding} contacts colliding in the heap"
    );
}
