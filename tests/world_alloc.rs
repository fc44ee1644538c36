//! Once a scene runs, a world step allocates nothing (scratch buffers are owned by the world),
//! neither does posing a character (sampling and blending clips, joint matrices, the CPU
//! skinning), and neither does the level's game loop.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use common::world::{soft_cube, world_with_ground};
use glam::Vec3;
use wobble::physics::world::{Material, SphereDesc, WorldConfig};

struct Counting;

thread_local! {
    // Per thread, so the tests (run in parallel) count only their own allocations; a const
    // Cell needs no allocation of its own.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn count() {
    ALLOCATIONS.with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as ours.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as ours.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as ours.
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn world_step_does_not_allocate_once_running() {
    let config = WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    };
    let mut world = world_with_ground(config, Material::DEFAULT);
    for k in 0..3 {
        let c = Vec3::new(0.1 * k as f32, 0.3 + 0.55 * k as f32, 0.0);
        world
            .add_deformable(soft_cube(0.5, c, 0.005, Material::DEFAULT))
            .expect("cube");
    }
    world
        .add_sphere(&SphereDesc {
            position: Vec3::new(0.0, 3.0, 0.0),
            velocity: Vec3::ZERO,
            radius: 0.1,
            mass: 1.0,
            material: Material::DEFAULT,
        })
        .expect("ball");
    // Let the scratch buffers grow to this scene's needs: the cubes land and settle (the last
    // growth measured was at step 128, as the top cube's contacts peaked).
    for _ in 0..240 {
        world.step(1.0 / 60.0).expect("step");
    }
    let before = allocations();
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} allocations in 120 steps");
}

#[test]
fn posing_a_character_does_not_allocate_once_running() {
    use wobble::model::{character, load_model, SkinScratch, NO_RESOURCES};
    let model =
        load_model("character.glb", &character::character_glb(), NO_RESOURCES).expect("loads");
    let (walk, run) = (
        model.clip("walk").expect("walk"),
        model.clip("run").expect("run"),
    );
    let (mut a, mut b) = (model.rest_pose(), model.rest_pose());
    let mut scratch = SkinScratch::default();
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    let mut frame = |t: f32| {
        // Walk blending into run by speed, as the player will.
        model.clips[walk].sample_into(t, true, &mut a);
        model.clips[run].sample_into(t * 1.3, true, &mut b);
        a.blend_towards(&b, 0.4);
        scratch.pose(&model, 0, &a);
        scratch.skin(&model.meshes[0], &mut positions, &mut normals);
    };
    frame(0.0);
    let before = allocations();
    for k in 0..120 {
        frame(k as f32 / 60.0);
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} allocations in 120 posed frames");
    assert_eq!(positions.len(), model.meshes[0].positions.len());
}

#[test]
fn the_level_plays_without_allocating_once_running() {
    // The page's soak test in miniature: the game's own loop (walkers pushing jellies, bodies
    // meeting for the first time seconds in). The world's pair and candidate buffers used to
    // grow as bodies first met (at steps 538 to 2169), and the page's wasm memory with them.
    let scene = wobble::scene::load_scene("level").expect("level");
    let mut game = wobble::game::Game::new(scene).expect("builds");
    let input = wobble::game::InputState::default();
    let dt = 1.0 / 120.0;
    for _ in 0..300 {
        game.update(&input);
        game.step(dt);
    }
    let before = allocations();
    for _ in 0..2400 {
        game.update(&input);
        game.step(dt);
    }
    let during = allocations() - before;
    assert_eq!(during, 0, "{during} allocations in 2400 steps of the level");
}
