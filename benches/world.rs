//! World step cost with 10, 100 and 1000 soft cubes on heightfield terrain, awake and asleep.
//!
//! `cargo bench --bench world`. The asleep scene is the awake one with every body put to sleep: the
//! goal is that it costs under 5 % of the awake one.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::{Vec2, Vec3};
use wobble::physics::world::{DeformableDesc, HeightfieldDesc, Material, World, WorldConfig};
use wobble::physics::{build_soft_body, SoftBodyDesc, SpringKindParams};

const DT: f32 = 1.0 / 60.0;

/// A cube of side `s` with each face split into 2 x 2 quads (26 surface particles + centre).
fn cube(s: f32, centre: Vec3) -> DeformableDesc {
    let shape = wobble::scene::shapes::cube_grid(2);
    let pos: Vec<Vec3> = shape
        .positions
        .iter()
        .map(|&p| p * (0.5 * s) + centre)
        .collect();
    let idx = shape.indices;
    let desc = SoftBodyDesc {
        particle_mass: 0.05,
        centre_mass: 0.05,
        surface: SpringKindParams::new(6000.0, 4.0),
        diagonal: SpringKindParams::new(6000.0, 4.0),
        volume: SpringKindParams::new(3000.0, 4.0),
        ..SoftBodyDesc::default()
    };
    match build_soft_body(&pos, &idx, &desc) {
        Ok(b) => DeformableDesc::soft(b, 0.005, Material::DEFAULT),
        Err(e) => panic!("cube: {e}"),
    }
}

/// `count` cubes on a gentle terrain, settled for one second; asleep or kept awake.
fn scene(count: u32, asleep: bool) -> World {
    let config = WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    };
    let mut world = World::new(config).unwrap_or_else(|e| panic!("{e}"));
    let side = (count as f32).sqrt().ceil() as u32;
    let cols = 2 * side + 3;
    let heights = (0..cols * cols)
        .map(|k| 0.05 * ((k % cols) as f32 * 0.9).sin() * ((k / cols) as f32 * 0.7).cos())
        .collect();
    let terrain = HeightfieldDesc {
        origin: Vec2::splat(-1.0),
        spacing: 0.5,
        columns: cols,
        rows: cols,
        heights,
        material: Material::DEFAULT,
    };
    world
        .add_heightfield(&terrain)
        .unwrap_or_else(|e| panic!("{e}"));
    for k in 0..count {
        let c = Vec3::new((k % side) as f32, 0.35, (k / side) as f32);
        world
            .add_deformable(cube(0.5, c))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    for _ in 0..60 {
        world.step(DT).unwrap_or_else(|e| panic!("{e}"));
    }
    if asleep {
        let handles: Vec<_> = world.bodies().collect();
        for h in handles {
            world.put_to_sleep(h).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    world
}

fn bench_world(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step_soft_cubes_on_terrain");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for count in [10u32, 100, 1000] {
        for asleep in [false, true] {
            let mut world = scene(count, asleep);
            let label = if asleep { "asleep" } else { "awake" };
            group.bench_with_input(BenchmarkId::new(label, count), &count, |b, _| {
                b.iter(|| world.step(DT).unwrap_or_else(|e| panic!("{e}")));
            });
            let s = world.stats();
            println!(
                "{count} {label}: integrated {} skipped {} particles, {} contacts per step",
                s.particles_integrated, s.particles_skipped, s.contacts
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench_world);
criterion_main!(benches);
