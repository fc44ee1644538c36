//! Every integrator: rest stays rest, runs are bit-identical, and the damped spring converges.

mod common;

use glam::Vec3;
use wobble::physics::{
    build_cloth, build_soft_body, reference_hash_run, state_hash, ClothDesc, Environment,
    Integrator, SoftBodyDesc, SpringKindParams, SpringMesh, StepConfig, Stepper,
};

fn cube() -> (Vec<Vec3>, Vec<u32>) {
    let p = (0..8u32)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
        .collect();
    #[rustfmt::skip]
    let idx = vec![0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5];
    (p, idx)
}

fn config(integrator: Integrator, dt: f32, env: Environment) -> StepConfig {
    StepConfig {
        environment: env,
        ..StepConfig::new(integrator, dt)
    }
}

#[test]
fn meshes_at_rest_stay_at_rest_for_ten_seconds_with_every_integrator() {
    let (p, idx) = cube();
    for integrator in Integrator::ALL {
        let body = build_soft_body(&p, &idx, &SoftBodyDesc::default()).unwrap();
        let cloth = build_cloth(&ClothDesc {
            width: 6,
            height: 6,
            ..ClothDesc::default()
        })
        .unwrap();
        for mut mesh in [body.mesh, cloth.mesh] {
            let start = mesh.particles.pos.clone();
            let mut stepper =
                Stepper::new(config(integrator, 1.0 / 60.0, Environment::NONE)).unwrap();
            for _ in 0..600 {
                stepper.step(&mut mesh).unwrap();
            }
            let drift = mesh
                .particles
                .pos
                .iter()
                .zip(&start)
                .map(|(a, b)| (*a - *b).length())
                .fold(0.0, f32::max);
            assert!(drift < 1e-6, "{integrator}: drifted {drift} m");
        }
    }
}

#[test]
fn pinned_cloth_at_rest_under_gravity_stays_pinned() {
    for integrator in Integrator::ALL {
        let mut cloth = build_cloth(&ClothDesc {
            width: 4,
            height: 4,
            pinned: (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).collect(),
            ..ClothDesc::default()
        })
        .unwrap();
        let start = cloth.mesh.particles.pos.clone();
        let mut stepper =
            Stepper::new(config(integrator, 1.0 / 60.0, Environment::default())).unwrap();
        for _ in 0..600 {
            stepper.step(&mut cloth.mesh).unwrap();
        }
        assert_eq!(cloth.mesh.particles.pos, start, "{integrator}");
    }
}

fn run_scene(integrator: Integrator) -> u64 {
    let (p, idx) = cube();
    let mut body = build_soft_body(&p, &idx, &SoftBodyDesc::default()).unwrap();
    body.mesh.particles.vel[3] = Vec3::new(1.0, 2.0, -0.5);
    let mut stepper = Stepper::new(StepConfig {
        substeps: 3,
        ..config(integrator, 0.01, Environment::default())
    })
    .unwrap();
    for _ in 0..200 {
        stepper.step(&mut body.mesh).unwrap();
    }
    state_hash(&body.mesh.particles)
}

/// The same run in another process (another address layout, another hasher seed) gives the
/// same bits: only the inputs decide the result. (The page's test compares with wasm too.)
#[test]
fn a_run_in_another_process_is_bit_identical() {
    let other = common::wobble_output(&["hash", "--steps", "50"]);
    assert_eq!(format!("{:016x}", reference_hash_run(50)), other);
    assert_ne!(reference_hash_run(50), reference_hash_run(49));
    // Different integrators really do different things.
    assert_ne!(run_scene(Integrator::Rk4), run_scene(Integrator::Xpbd));
}

/// Damped spring with one pinned end: k = 100, m = 1, b = 1 (damping ratio 0.05), released 0.1 m
/// stretched. Returns the displacement error at t = 1 s against the closed form.
fn damped_spring_error(integrator: Integrator, dt: f32) -> f64 {
    let (k, b, m, x0) = (100.0f64, 1.0f64, 1.0f64, 0.1f64);
    let mut mesh = SpringMesh::new();
    let kind = mesh
        .add_kind(SpringKindParams::new(k as f32, b as f32))
        .unwrap();
    let a = mesh.add_particle(Vec3::ZERO, 1.0).unwrap();
    let p = mesh.add_particle(Vec3::X, m as f32).unwrap();
    mesh.add_spring(a, p, kind).unwrap();
    mesh.particles.pin(a).unwrap();
    mesh.particles.pos[1].x += x0 as f32;
    let mut cfg = config(integrator, dt, Environment::NONE);
    cfg.max_speed = None;
    cfg.cg_tolerance = 1e-7;
    let mut stepper = Stepper::new(cfg).unwrap();
    let steps = (1.0 / dt).round() as u32;
    for _ in 0..steps {
        stepper.step(&mut mesh).unwrap();
    }
    let t = f64::from(steps) * f64::from(dt);
    let (w0, zeta) = ((k / m).sqrt(), b / (2.0 * (k * m).sqrt()));
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact = x0 * (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
    (f64::from(mesh.particles.pos[1].x) - 1.0 - exact).abs()
}

#[test]
fn every_integrator_converges_on_the_damped_spring_with_its_order() {
    // (integrator, coarse dt, smallest error ratio accepted per halving: ~2^order, loosely)
    let cases = [
        (Integrator::ExplicitEuler, 0.002, 1.6),
        (Integrator::SymplecticEuler, 0.004, 1.6),
        (Integrator::VelocityVerlet, 0.02, 3.0),
        (Integrator::Rk4, 0.05, 10.0),
        (Integrator::ImplicitEuler, 0.004, 1.6),
        (Integrator::Xpbd, 0.004, 1.6),
    ];
    for (integrator, dt, min_ratio) in cases {
        let e1 = damped_spring_error(integrator, dt);
        let e2 = damped_spring_error(integrator, dt / 2.0);
        let e3 = damped_spring_error(integrator, dt / 4.0);
        assert!(
            e1 / e2 > min_ratio && e2 / e3 > min_ratio,
            "{integrator}: errors {e1:e} {e2:e} {e3:e}"
        );
    }
}
