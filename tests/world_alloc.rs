//! Once a scene runs, a world step allocates nothing (scratch buffers are owned by the world).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use common::world::{soft_cube, world_with_ground};
use glam::Vec3;
use wobble::physics::world::{Material, SphereDesc, WorldConfig};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as ours.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as ours.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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
    // Let the scratch buffers grow to this scene's needs.
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..60 {
        world.step(1.0 / 60.0).expect("step");
    }
    let during = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(during, 0, "{during} allocations in 60 steps");
}
