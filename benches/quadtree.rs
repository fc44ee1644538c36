//! Broad phase on a moving crowd: one physics step's worth of work per iteration, i.e. move every
//! object a little (the bookkeeping cost) and then find every overlapping pair.
//!
//! The world is 200 m x 200 m; radii run 0.2 to 2 m, mostly small (90 % below 0.5 m, 1 % above
//! 1 m); objects walk at up to 1.5 m/s with a 1/60 s step and bounce off the walls. Compared:
//! the loose quadtree (8 levels, 0.78 m cells at the bottom), a uniform grid with 4 m cells (every
//! object fits a cell), a uniform grid with 2 m cells (the 1 % biggest go to its oversize list),
//! and brute force up to 10 000 objects.
//!
//! In that fixed world the density grows with n (100 000 objects overlap in ~285 000 pairs), so
//! no method can be linear there. A second group keeps the density of the 10 000-object case
//! (0.25 objects per m^2) and grows the world instead, with the quadtree one level deeper per
//! doubling of the side, so its smallest cells stay ~0.78 m: that group shows the per-object
//! cost of the structure itself.
//!
//! `cargo bench --bench quadtree -- --warm-up-time 1 --measurement-time 2`; throughput is objects
//! per second.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{Vec2, Vec3};
use wobble::physics::quadtree::{
    BroadPhase, BruteForce, ObjectId, Quadtree, QuadtreeDesc, UniformGrid, UniformGridDesc,
};

const SIZES: [usize; 8] = [100, 200, 300, 1000, 3000, 10_000, 30_000, 100_000];
/// Brute force does n^2 / 2 tests: 10 000 objects is already 50 million per step.
const BRUTE_FORCE_MAX: usize = 10_000;
const HALF_WIDTH: f32 = 100.0;
/// Objects per square metre in the constant-density group.
const DENSITY: f32 = 0.25;
const DT: f32 = 1.0 / 60.0;

/// A small deterministic generator (PCG-style LCG), so every run benches the same crowd.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

/// The crowd's state, kept outside the broad phase the way a physics world keeps it.
struct Crowd {
    /// Objects stay in `-wall..=wall` on x and z.
    wall: f32,
    pos: Vec<Vec3>,
    vel: Vec<Vec2>,
    radius: Vec<f32>,
    ids: Vec<ObjectId>,
}

impl Crowd {
    fn new(n: usize, half_width: f32) -> Self {
        let mut rng = Rng(0x5eed ^ n as u64);
        let wall = half_width - 2.0;
        let mut c = Crowd {
            wall,
            pos: Vec::new(),
            vel: Vec::new(),
            radius: Vec::new(),
            ids: Vec::new(),
        };
        for _ in 0..n {
            let (x, z) = (rng.range(-wall, wall), rng.range(-wall, wall));
            c.pos.push(Vec3::new(x, 0.0, z));
            let (vx, vz) = (rng.range(-1.5, 1.5), rng.range(-1.5, 1.5));
            c.vel.push(Vec2::new(vx, vz));
            let size = rng.next();
            c.radius.push(if size < 0.9 {
                rng.range(0.2, 0.5)
            } else if size < 0.99 {
                rng.range(0.5, 1.0)
            } else {
                rng.range(1.0, 2.0)
            });
        }
        c
    }

    fn fill(&mut self, bp: &mut impl BroadPhase) {
        self.ids = (0..self.pos.len())
            .map(|i| match bp.insert(self.pos[i], self.radius[i], i as u32) {
                Ok(id) => id,
                Err(e) => panic!("insert {i}: {e}"),
            })
            .collect();
    }

    /// One step: integrate, bounce off the walls, tell the broad phase.
    fn step(&mut self, bp: &mut impl BroadPhase) {
        for i in 0..self.pos.len() {
            let (p, v) = (&mut self.pos[i], &mut self.vel[i]);
            p.x += v.x * DT;
            p.z += v.y * DT;
            if p.x.abs() > self.wall {
                v.x = -v.x;
            }
            if p.z.abs() > self.wall {
                v.y = -v.y;
            }
            if let Err(e) = bp.move_object(self.ids[i], *p, self.radius[i]) {
                panic!("move {i}: {e}");
            }
        }
    }
}

/// A quadtree whose smallest cells are about 0.78 m (depth 8 for the 200 m world).
fn quadtree(half_width: f32) -> Quadtree {
    let max_depth = (2.0 * half_width / 0.78).log2().round().clamp(1.0, 12.0) as u8;
    match Quadtree::new(&QuadtreeDesc {
        centre: Vec2::ZERO,
        half_width,
        max_depth,
    }) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    }
}

fn grid(half_width: f32, cell: f32) -> UniformGrid {
    let cells_per_side = (2.0 * half_width / cell).round() as u32;
    match UniformGrid::new(&UniformGridDesc {
        centre: Vec2::ZERO,
        half_width,
        cells_per_side,
    }) {
        Ok(g) => g,
        Err(e) => panic!("{e}"),
    }
}

fn pair_count(bp: &impl BroadPhase) -> usize {
    let mut n = 0;
    bp.for_each_pair(|_, _| n += 1);
    n
}

type Group<'a> = criterion::BenchmarkGroup<'a, criterion::measurement::WallTime>;

fn bench_one(
    group: &mut Group<'_>,
    name: &str,
    n: usize,
    half_width: f32,
    mut bp: impl BroadPhase,
    expected_pairs: usize,
) {
    let mut crowd = Crowd::new(n, half_width);
    crowd.fill(&mut bp);
    // Every method must find the same pairs, or the timing means nothing.
    assert_eq!(pair_count(&bp), expected_pairs, "{name} at n = {n}");
    let mut pairs = Vec::with_capacity(4 * expected_pairs + 16);
    group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
        b.iter(|| {
            crowd.step(&mut bp);
            pairs.clear();
            bp.pairs_into(&mut pairs);
            black_box(pairs.len())
        });
    });
}

/// Benches every method on `n` objects in a world of this half-width.
fn bench_size(group: &mut Group<'_>, n: usize, half_width: f32, grids: &[f32], brute_force: bool) {
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(if n >= 10_000 { 10 } else { 30 });
    let expected = {
        let mut t = quadtree(half_width);
        Crowd::new(n, half_width).fill(&mut t);
        pair_count(&t)
    };
    bench_one(
        group,
        "quadtree",
        n,
        half_width,
        quadtree(half_width),
        expected,
    );
    for &cell in grids {
        let name = format!("grid_{cell}m");
        bench_one(
            group,
            &name,
            n,
            half_width,
            grid(half_width, cell),
            expected,
        );
    }
    if brute_force {
        bench_one(
            group,
            "brute_force",
            n,
            half_width,
            BruteForce::new(),
            expected,
        );
    }
}

fn config(group: &mut Group<'_>) {
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
}

fn bench_fixed_world(c: &mut Criterion) {
    let mut group = c.benchmark_group("broadphase_step");
    config(&mut group);
    for n in SIZES {
        bench_size(&mut group, n, HALF_WIDTH, &[4.0, 2.0], n <= BRUTE_FORCE_MAX);
    }
    group.finish();
}

fn bench_constant_density(c: &mut Criterion) {
    let mut group = c.benchmark_group("broadphase_step_constant_density");
    config(&mut group);
    for n in [1000, 3000, 10_000, 30_000, 100_000] {
        let half_width = 0.5 * (n as f32 / DENSITY).sqrt();
        bench_size(&mut group, n, half_width, &[2.0], false);
    }
    group.finish();
}

criterion_group!(benches, bench_fixed_world, bench_constant_density);
criterion_main!(benches);
