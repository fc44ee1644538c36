//! Behaviour of single springs and the force law: period, momentum, clamp, one-sided springs.

use glam::Vec3;
use wobble::physics::{
    accumulate_forces, build_cloth, ClothDesc, Environment, Integrator, ParticleId,
    SpringKindParams, SpringMesh, StepConfig, Stepper,
};

/// Particle 0 pinned at the origin, particle 1 of mass `m` at `x = 1 + stretch`, joined by a spring
/// of rest length 1.
fn one_spring(k: f32, b: f32, m: f32, stretch: f32, kind: SpringKindParams) -> SpringMesh {
    let mut mesh = SpringMesh::new();
    let kind = mesh
        .add_kind(SpringKindParams {
            stiffness: k,
            damping: b,
            ..kind
        })
        .unwrap();
    let a = mesh.add_particle(Vec3::ZERO, 1.0).unwrap();
    let p = mesh.add_particle(Vec3::X, m).unwrap();
    mesh.add_spring(a, p, kind).unwrap();
    mesh.particles.pin(a).unwrap();
    mesh.particles.pos[1].x += stretch;
    mesh
}

/// Period (relative error against the exact one) and the amplitude's growth (last swing's over
/// the first) of an undamped spring at omega * dt = 0.05 over `steps` steps.
fn oscillation(integrator: Integrator, steps: u32) -> (f32, f32) {
    let (k, m) = (400.0f32, 0.5f32);
    let omega = (k / m).sqrt();
    let dt = 0.05 / omega;
    let mut mesh = one_spring(k, 0.0, m, 0.1, SpringKindParams::new(0.0, 0.0));
    let config = StepConfig {
        environment: Environment::NONE,
        ..StepConfig::new(integrator, dt)
    };
    let mut stepper = Stepper::new(config).unwrap();
    // Times of upward zero crossings of the displacement, linearly interpolated, and the peak
    // displacement of each swing.
    let (mut crossings, mut peaks) = (Vec::new(), vec![0.0f32]);
    let mut prev = mesh.particles.pos[1].x - 1.0;
    for n in 1..steps {
        stepper.step(&mut mesh).unwrap();
        let cur = mesh.particles.pos[1].x - 1.0;
        if prev < 0.0 && cur >= 0.0 {
            let frac = prev / (prev - cur);
            crossings.push((n as f32 - 1.0 + frac) * dt);
            peaks.push(0.0);
        }
        if let Some(peak) = peaks.last_mut() {
            *peak = peak.max(cur.abs());
        }
        prev = cur;
    }
    assert!(crossings.len() > 10, "{integrator:?}: too few swings");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f32;
    let exact = 2.0 * std::f32::consts::PI / omega;
    // The first and last full swings (the partial ones at the ends are left out).
    let growth = peaks[peaks.len() - 2] / peaks[1];
    ((period - exact).abs() / exact, growth)
}

#[test]
fn symplectic_euler_keeps_period_and_amplitude_where_explicit_euler_does_not() {
    // Analytically at omega * dt = 0.05: symplectic Euler's period is 0.0104 % short and its
    // amplitude bounded; explicit Euler's is 0.083 % long and it grows 0.125 % per step.
    let (period, growth) = oscillation(Integrator::SymplecticEuler, 20_000);
    assert!(
        period < 2e-4,
        "symplectic Euler: period off by {:.4} %",
        period * 100.0
    );
    assert!(
        (growth - 1.0).abs() < 0.01,
        "symplectic Euler: amplitude x{growth}"
    );
    let (period, growth) = oscillation(Integrator::ExplicitEuler, 2_000);
    assert!(
        period > 6e-4,
        "explicit Euler: period off by only {:.4} %",
        period * 100.0
    );
    assert!(growth > 2.0, "explicit Euler: amplitude only x{growth}");
}

/// A small deterministic generator so the test needs no dependency.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
    fn vec(&mut self) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0
    }
}

#[test]
fn internal_spring_forces_sum_to_zero_on_a_random_mesh() {
    let mut rng = Lcg(7);
    let mut mesh = SpringMesh::new();
    let kinds: Vec<_> = (0..3)
        .map(|i| {
            mesh.add_kind(SpringKindParams::new(
                10.0 + 40.0 * i as f32,
                0.3 * i as f32,
            ))
            .unwrap()
        })
        .collect();
    for _ in 0..60 {
        mesh.add_particle(rng.vec(), 0.1 + rng.next()).unwrap();
    }
    for s in 0..300u32 {
        let a = (rng.next() * 60.0) as u32 % 60;
        let b = (a + 1 + (rng.next() * 58.0) as u32) % 60;
        mesh.add_spring(ParticleId(a), ParticleId(b), kinds[s as usize % 3])
            .unwrap();
    }
    // Move everything off rest and give random velocities.
    for (p, v) in mesh
        .particles
        .pos
        .iter_mut()
        .zip(mesh.particles.vel.iter_mut())
    {
        *p += rng.vec() * 0.2;
        *v = rng.vec();
    }
    let p = &mut mesh.particles;
    accumulate_forces(&mesh.springs, &mesh.kinds, &p.pos, &p.vel, &mut p.force);
    let total: Vec3 = p.force.iter().copied().sum();
    let scale: f32 = p.force.iter().map(|f| f.length()).sum();
    assert!(scale > 1.0);
    assert!(
        total.length() < 1e-5 * scale,
        "net force {total} (sum of magnitudes {scale})"
    );
}

#[test]
fn seed_clamp_removes_velocity_along_an_overstretched_spring() {
    let run = |kind: SpringKindParams| {
        let mut mesh = one_spring(100.0, 0.0, 1.0, 0.5, kind);
        mesh.particles.vel[1] = Vec3::new(2.0, 1.0, 0.0);
        let config = StepConfig {
            environment: Environment::NONE,
            ..StepConfig::new(Integrator::SymplecticEuler, 0.001)
        };
        Stepper::new(config).unwrap().step(&mut mesh).unwrap();
        mesh.particles.vel[1]
    };
    let free = run(SpringKindParams::new(0.0, 0.0));
    let clamped = run(SpringKindParams::new(0.0, 0.0).with_tolerance(0.1));
    assert!(
        free.x > 1.0,
        "without the clamp the spring keeps its stretching velocity: {free}"
    );
    assert!(
        clamped.x.abs() < 1e-3,
        "with the clamp the velocity along the spring is removed: {clamped}"
    );
    assert!(
        (clamped.y - 1.0).abs() < 5e-3,
        "the clamp keeps the perpendicular velocity: {clamped}"
    );
    // Within tolerance nothing is clamped.
    let mut mesh = one_spring(
        100.0,
        0.0,
        1.0,
        0.05,
        SpringKindParams::new(0.0, 0.0).with_tolerance(0.1),
    );
    mesh.particles.vel[1] = Vec3::new(2.0, 0.0, 0.0);
    let config = StepConfig {
        environment: Environment::NONE,
        ..StepConfig::new(Integrator::SymplecticEuler, 0.001)
    };
    Stepper::new(config).unwrap().step(&mut mesh).unwrap();
    assert!(mesh.particles.vel[1].x > 1.5);
}

#[test]
fn one_sided_spring_moves_only_its_b_end() {
    let mut mesh = SpringMesh::new();
    let kind = mesh
        .add_kind(SpringKindParams::new(50.0, 1.0).one_sided())
        .unwrap();
    let player = mesh.add_particle(Vec3::ZERO, 1.0).unwrap();
    let camera = mesh.add_particle(Vec3::new(0.0, 0.0, 3.0), 1.0).unwrap();
    mesh.add_spring(player, camera, kind).unwrap();
    mesh.particles.pos[1].z = 5.0;
    let config = StepConfig {
        environment: Environment::NONE,
        ..StepConfig::new(Integrator::SymplecticEuler, 0.01)
    };
    let mut stepper = Stepper::new(config).unwrap();
    for _ in 0..10 {
        stepper.step(&mut mesh).unwrap();
    }
    assert_eq!(mesh.particles.pos[0], Vec3::ZERO);
    assert!(mesh.particles.pos[1].z < 5.0);
}

#[test]
fn cloth_forces_balance_except_at_pins() {
    let mut cloth = build_cloth(&ClothDesc {
        width: 6,
        height: 5,
        ..ClothDesc::default()
    })
    .unwrap();
    let mut rng = Lcg(3);
    for p in cloth.mesh.particles.pos.iter_mut() {
        *p += rng.vec() * 0.01;
    }
    let p = &mut cloth.mesh.particles;
    accumulate_forces(
        &cloth.mesh.springs,
        &cloth.mesh.kinds,
        &p.pos,
        &p.vel,
        &mut p.force,
    );
    let total: Vec3 = p.force.iter().copied().sum();
    assert!(total.length() < 1e-4, "{total}");
}
