//! The game's level on the collision world: bodies rest on the terrain, stay out of the walls,
//! settle to sleep, and the whole game steps deterministically.

mod common;

use glam::{Vec2, Vec3};
use wobble::game::Game;
use wobble::physics::world::{Heightfield, HeightfieldDesc, Material};
use wobble::scene::{load_scene, terrain_grid};

const DT: f32 = 1.0 / 120.0;

fn level() -> Game {
    let scene = load_scene("level").expect("level loads");
    Game::new(scene).expect("level builds")
}

fn terrain_of(game: &Game) -> Heightfield {
    let ground = &game.scene.ground;
    let grid = terrain_grid(ground, ground.terrain.as_ref().expect("level has terrain"));
    Heightfield::new(&HeightfieldDesc {
        origin: Vec2::from_array(grid.origin),
        spacing: grid.spacing,
        columns: grid.samples,
        rows: grid.samples,
        heights: grid.heights.to_vec(),
        material: Material::DEFAULT,
    })
    .expect("terrain is valid")
}

/// How deep `p` is inside the scene's boxes (0 when outside all of them).
fn depth_in_boxes(game: &Game, p: Vec3) -> f32 {
    game.scene
        .boxes
        .iter()
        .map(|b| {
            // In the unit box's frame the box is ±1 on every axis (pitch included).
            let local = b.world_from_local().inverse().transform_point3(p);
            let half = Vec3::from_array(b.half_extents);
            ((Vec3::ONE - local.abs()) * half).min_element()
        })
        .fold(0.0, f32::max)
}

#[test]
fn bodies_stay_on_the_terrain_and_out_of_the_walls() {
    let mut game = level();
    let terrain = terrain_of(&game);
    let (mut worst_below, mut worst_inside) = (0.0f32, 0.0f32);
    for step in 0..1200 {
        game.step(DT);
        if step % 5 != 0 {
            continue;
        }
        for body in &game.bodies {
            let mesh = game.world.mesh(body.handle).expect("a deformable");
            for &p in &mesh.particles.pos {
                assert!(p.is_finite(), "step {step}: non-finite particle");
                worst_below = worst_below.max(terrain.height(p.x, p.z) - p.y);
                worst_inside = worst_inside.max(depth_in_boxes(&game, p));
            }
        }
    }
    eprintln!("worst: {worst_below} m below the terrain, {worst_inside} m inside a wall");
    // Particles carry a 1.5-2 cm skin; a few millimetres more is the solver's slack.
    assert!(
        worst_below < 0.03,
        "a particle sank {worst_below} m into the terrain"
    );
    assert!(
        worst_inside < 0.03,
        "a particle went {worst_inside} m into a wall"
    );
}

#[test]
fn the_stacked_jellies_settle_and_sleep() {
    let mut game = level();
    for _ in 0..1200 {
        game.step(DT);
    }
    let stack = &game.bodies[..2];
    for body in stack {
        assert!(game.world.is_asleep(body.handle).expect("exists"));
    }
    // Still stacked: the top cube's lowest particle is above the bottom cube's highest.
    let top = game.world.mesh(stack[1].handle).expect("mesh");
    let bottom = game.world.mesh(stack[0].handle).expect("mesh");
    let lowest_top = top
        .particles
        .pos
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    let highest_bottom = bottom
        .particles
        .pos
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(
        lowest_top > highest_bottom - 0.03,
        "{lowest_top} vs {highest_bottom}"
    );
    let stats = game.world.stats();
    assert!(
        stats.bodies_asleep >= 2 && stats.particles_skipped > 0,
        "{stats:?}"
    );
}

#[test]
fn the_thrown_ball_stays_inside_the_courtyard() {
    let mut game = level();
    let ball = game.balls[0].handle;
    for _ in 0..600 {
        game.step(DT);
        let (p, _) = game.world.position_velocity(ball).expect("a ball");
        assert!(
            p.z > -7.8 && p.x < 7.8,
            "the ball left through a wall at {p}"
        );
    }
}

/// The level in another process gives the same state bits (the page's test compares wasm).
#[test]
fn the_game_steps_the_same_in_another_process() {
    let other = common::wobble_output(&["hash", "--scene", "level", "--steps", "240"]);
    let here = wobble::app::scene_hash("level", 240).expect("level");
    assert_eq!(here, other);
    assert_ne!(here, wobble::app::scene_hash("level", 239).expect("level"));
}

#[test]
fn the_tablecloth_drapes_over_the_boulder_past_its_equator() {
    let mut game = level();
    let boulder = &game.scene.spheres[0];
    let (centre, radius) = (Vec3::from_array(boulder.centre), boulder.radius);
    for _ in 0..480 {
        game.step(DT);
    }
    let cloth = game
        .bodies
        .iter()
        .filter(|b| b.two_sided)
        .map(|b| {
            &game
                .world
                .mesh(b.handle)
                .expect("a deformable")
                .particles
                .pos
        })
        .find(|pos| {
            let mean = pos.iter().copied().sum::<Vec3>() / pos.len() as f32;
            (mean.x - centre.x).hypot(mean.z - centre.z) < radius
        })
        .expect("a cloth lies on the boulder");
    let below = cloth.iter().filter(|p| p.y < centre.y).count();
    let lowest = cloth.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let inside = cloth
        .iter()
        .map(|&p| radius - p.distance(centre))
        .fold(0.0, f32::max);
    println!(
        "{below} of {} particles below the equator, lowest {:.2} m under the centre, {inside:.3} m deepest inside",
        cloth.len(),
        centre.y - lowest
    );
    // A tablecloth, not a cap: a third of it hangs below the sphere's equator.
    assert!(
        below * 3 > cloth.len(),
        "only {below} of {} below the equator",
        cloth.len()
    );
    assert!(
        centre.y - lowest > 0.4,
        "the lowest corner hangs {:.2} m down",
        centre.y - lowest
    );
    assert!(
        inside < 0.02,
        "a particle is {inside:.3} m inside the boulder"
    );
}
