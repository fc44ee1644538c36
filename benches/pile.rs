//! World step cost of the pile problem (`wobble::bench::pile`): the game's jelly cubes in a walled
//! pen, while the heap forms (from 1 s after the drop), once it has settled (5 s, 200 cubes only)
//! and with every cube asleep.
//!
//! `cargo bench --bench pile`. Each sample steps a copy of the same state, so every sample
//! measures the same moment of the pile.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion};
use wobble::bench::pile::{inner_half_for, pen_config, Pen};

const DT: f32 = 1.0 / 60.0;

fn pen_after(cubes: u32, seconds: f32) -> Pen {
    let mut pen =
        Pen::new(cubes, pen_config(inner_half_for(cubes))).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..(seconds / DT).round() as u32 {
        pen.world.step(DT).unwrap_or_else(|e| panic!("{e}"));
    }
    pen
}

fn bench_pile(c: &mut Criterion) {
    let mut group = c.benchmark_group("pile_of_game_cubes");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (cubes, label, seconds) in [
        (200u32, "piling", 1.0f32),
        (200, "settled", 5.0),
        (1000, "piling", 1.0),
    ] {
        let mut pen = pen_after(cubes, seconds);
        group.bench_with_input(BenchmarkId::new(label, cubes), &cubes, |b, _| {
            b.iter_batched(
                || pen.world.clone(),
                |mut world| world.step(DT).unwrap_or_else(|e| panic!("{e}")),
                BatchSize::LargeInput,
            );
        });
        pen.world.step(DT).unwrap_or_else(|e| panic!("{e}"));
        let s = *pen.world.stats();
        let sub = u64::from(s.substeps.max(1));
        println!(
            "{cubes} {label}: {} contacts and {} soft pairs per substep, {} awake",
            s.contacts / sub,
            s.soft_soft_pairs / sub,
            s.bodies_awake
        );
        if label == "piling" {
            for h in pen.cubes.clone() {
                pen.world.put_to_sleep(h).unwrap_or_else(|e| panic!("{e}"));
            }
            group.bench_with_input(BenchmarkId::new("asleep", cubes), &cubes, |b, _| {
                b.iter(|| pen.world.step(DT).unwrap_or_else(|e| panic!("{e}")));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_pile);
criterion_main!(benches);
