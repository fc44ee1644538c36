//! Spring force accumulation + integration on cloth grids, per spring per step, for every integrator.
//!
//! `cargo bench --bench physics`; throughput is in springs (elements) per second.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use wobble::physics::{build_cloth, ClothDesc, Integrator, SpringMesh, StepConfig, Stepper};

fn cloth(n: u32) -> SpringMesh {
    let desc = ClothDesc {
        width: n,
        height: n,
        spacing: 1.0 / n as f32,
        pinned: vec![(0, 0), (n - 1, 0)],
        ..ClothDesc::default()
    };
    match build_cloth(&desc) {
        Ok(c) => c.mesh,
        Err(e) => panic!("cloth {n}: {e}"),
    }
}

fn bench_integrators(c: &mut Criterion) {
    for n in [64u32, 256] {
        let mut group = c.benchmark_group(format!("cloth_{n}x{n}"));
        group
            .sample_size(10)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(2));
        for integrator in Integrator::ALL {
            let mut mesh = cloth(n);
            group.throughput(Throughput::Elements(mesh.springs.len() as u64));
            let config = StepConfig {
                cg_iterations: 20,
                ..StepConfig::new(integrator, 1.0 / 600.0)
            };
            let mut stepper = match Stepper::new(config) {
                Ok(s) => s,
                Err(e) => panic!("{e}"),
            };
            group.bench_function(BenchmarkId::from_parameter(integrator.name()), |b| {
                b.iter(|| stepper.step(&mut mesh))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_integrators);
criterion_main!(benches);
