//! Long-range attachments (tethers) and the batched XPBD solve: a hanging cloth stays within its
//! rest distances at any resolution under every integrator, a released pin frees its tethers, a
//! bad tether is named, and tethers only ever take energy out.

use glam::Vec3;
use wobble::bench::peers::peer_cloth_desc;
use wobble::physics::{
    build_cloth, Cloth, ClothDesc, Environment, Integrator, PhysicsError, StepConfig, Stepper,
    Tether,
};

fn hanging(n: u32, k: f32, tethers: bool) -> Cloth {
    build_cloth(&ClothDesc {
        tethers,
        ..peer_cloth_desc(n, k, 1.0 / (n * n) as f32)
    })
    .unwrap()
}

/// Largest distance of any particle beyond its tether length, relative to that length.
fn worst_overreach(cloth: &Cloth) -> f32 {
    let p = &cloth.mesh.particles.pos;
    cloth
        .mesh
        .tethers
        .iter()
        .map(|t| {
            let d = p[t.particle as usize].distance(p[t.anchor as usize]);
            (d - t.length) / t.length.max(1e-6)
        })
        .fold(0.0, f32::max)
}

#[test]
fn the_builder_tethers_each_particle_to_its_two_nearest_pins_at_rest_distance() {
    let cloth = hanging(8, 1e4, true);
    let m = &cloth.mesh;
    assert_eq!(m.tethers.len(), 2 * (64 - 2));
    for t in &m.tethers {
        assert_eq!(m.particles.inv_mass[t.anchor as usize], 0.0);
        let rest =
            m.particles.pos[t.particle as usize].distance(m.particles.pos[t.anchor as usize]);
        assert!((rest - t.length).abs() <= 1e-6, "{t:?} vs {rest}");
    }
    assert!(hanging(8, 1e4, false).mesh.tethers.is_empty());
}

#[test]
fn tethers_hold_a_128_cloth_that_stretches_150_percent_without_them() {
    let mut with = hanging(128, 1e4, true);
    let mut without = hanging(128, 1e4, false);
    let mut stepper = Stepper::new(StepConfig::game_default()).unwrap();
    for _ in 0..120 {
        stepper.step(&mut with.mesh).unwrap();
        stepper.step(&mut without.mesh).unwrap();
    }
    let (mean, max) = with.stretch();
    assert!(
        mean <= 0.01 && max <= 0.10,
        "tethered: mean {mean} max {max}"
    );
    // Two tethers per particle are projected one after the other, so the first may be left a
    // little long; within 1 % of its length.
    assert!(worst_overreach(&with) <= 0.01, "{}", worst_overreach(&with));
    // The same cloth without tethers is what they fix (the sag grows with every row).
    let (_, max_free) = without.stretch();
    assert!(
        max_free > 0.3,
        "untethered max {max_free}: the test no longer shows the problem"
    );
}

#[test]
fn every_integrator_honours_tethers() {
    for integrator in [
        Integrator::SymplecticEuler,
        Integrator::VelocityVerlet,
        Integrator::ImplicitEuler,
        Integrator::Xpbd,
    ] {
        let mut cloth = hanging(16, 50.0, true);
        let mut stepper = Stepper::new(StepConfig {
            substeps: 16,
            ..StepConfig::new(integrator, 1.0 / 60.0)
        })
        .unwrap();
        for _ in 0..60 {
            stepper.step(&mut cloth.mesh).unwrap();
        }
        let over = worst_overreach(&cloth);
        assert!(
            over <= 0.01,
            "{integrator}: a particle is {over} beyond its tether"
        );
    }
}

#[test]
fn a_released_pin_frees_its_tethers() {
    let mut cloth = hanging(16, 1e4, true);
    let corner = cloth.particle(15, 0).0 as usize;
    cloth.mesh.particles.inv_mass[corner] = 16.0 * 16.0;
    let mut stepper = Stepper::new(StepConfig::game_default()).unwrap();
    for _ in 0..60 {
        stepper.step(&mut cloth.mesh).unwrap();
    }
    // Hanging from one corner, the far corner is farther from the released pin's rest spot than
    // any tether to it allowed.
    let p = &cloth.mesh.particles.pos;
    assert!(
        p[corner].y < 1.0,
        "released corner still up at {}",
        p[corner].y
    );
}

#[test]
fn a_tether_to_a_missing_particle_or_of_bad_length_is_named() {
    let mut cloth = hanging(4, 1e4, true);
    let mut stepper = Stepper::new(StepConfig::game_default()).unwrap();
    let last = cloth.mesh.tethers.len();
    cloth.mesh.tethers.push(Tether {
        particle: 99,
        anchor: 0,
        length: 1.0,
    });
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(
        matches!(err, PhysicsError::InvalidTether { tether, .. } if tether == last),
        "{err}"
    );
    assert!(err.to_string().contains("particle 99"), "{err}");
    cloth.mesh.tethers.pop();
    cloth.mesh.tethers[0].length = f32::NAN;
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("tether #0: length"), "{err}");
}

#[test]
fn tethers_only_take_energy_out() {
    // No gravity, a pinned cloth flung outwards: every tether that engages removes motion.
    let mut cloth = hanging(24, 1e3, true);
    let mut rng = 0x2545_f491_u32;
    for (v, &w) in cloth
        .mesh
        .particles
        .vel
        .iter_mut()
        .zip(&cloth.mesh.particles.inv_mass)
    {
        if w > 0.0 {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            *v = Vec3::new(0.0, (rng % 1000) as f32 / 100.0, 5.0);
        }
    }
    let env = Environment {
        gravity: Vec3::ZERO,
        air_drag: 0.0,
    };
    let start = cloth.mesh.energy(&env);
    let mut stepper = Stepper::new(StepConfig {
        environment: env,
        ..StepConfig::game_default()
    })
    .unwrap();
    let mut engaged = false;
    for _ in 0..120 {
        stepper.step(&mut cloth.mesh).unwrap();
        let e = cloth.mesh.energy(&env);
        assert!(e <= start * (1.0 + 1e-4), "energy rose to {e} from {start}");
        engaged |= worst_overreach(&cloth) > -1e-3;
    }
    assert!(engaged, "no tether ever went taut: the test shows nothing");
}
