//! The game default holds the cloths and soft bodies users bring: any resolution up to 128x128,
//! stiffness 10 to 1e8 N/m, particle mass 1e-5 to 10 kg, node degree in the hundreds; damping
//! never pumps energy; a diverging step says so and is undone; exported seams weld.

use glam::Vec3;
use wobble::bench::peers::peer_cloth_desc;
use wobble::physics::{
    build_cloth, build_soft_body, Cloth, ClothDesc, Environment, Integrator, PhysicsError,
    SoftBodyDesc, SpringMesh, StepConfig, Stepper,
};
use wobble::scene::shapes::{cube_grid, icosphere, uv_sphere};

/// The peer bench's cloth: 2 m square, `n` x `n`, pinned at the two corners of one edge, starting
/// horizontal, shear 0.5 k and bend 0.1 k, damping 0.05.
fn hanging_cloth(n: u32, k: f32, particle_mass: f32) -> Cloth {
    build_cloth(&peer_cloth_desc(n, k, particle_mass)).unwrap()
}

fn fastest(mesh: &SpringMesh) -> f32 {
    mesh.particles
        .vel
        .iter()
        .map(|v| v.length())
        .fold(0.0, f32::max)
}

#[test]
fn game_default_holds_hanging_cloths_at_every_resolution_stiffness_and_mass() {
    let mut failures = Vec::new();
    for n in [16u32, 64, 128] {
        for k in [10.0f32, 1e4, 1e8] {
            for mass in [1e-5f32, 10.0] {
                let mut cloth = hanging_cloth(n, k, mass);
                let mut stepper = Stepper::new(StepConfig::game_default()).unwrap();
                // 1.5 s: the old solver exploded within 0.6 s on these.
                for frame in 0..90 {
                    if let Err(e) = stepper.step(&mut cloth.mesh) {
                        failures.push(format!("{n}x{n} k {k} m {mass}: frame {frame}: {e}"));
                        break;
                    }
                }
                let speed = fastest(&cloth.mesh);
                // Free fall for 1.5 s reaches 15 m/s; a swing a little more.
                if !(cloth.mesh.is_finite() && speed < 40.0) {
                    failures.push(format!(
                        "{n}x{n} k {k} m {mass}: fastest particle {speed} m/s"
                    ));
                }
                // Where the springs are stiff next to the cloth's weight (the exact hanging
                // stretch is far below 1 %), the solve and the tethers must keep them near their
                // length: under 1 % on average and 10 % at worst, at every resolution.
                let load = n as f32 * mass * 9.81 / (k * 2.0 / (n - 1) as f32);
                let (mean, max) = cloth.stretch();
                if k >= 1e4 && load < 1e-3 && (mean > 0.01 || max > 0.10) {
                    failures.push(format!(
                        "{n}x{n} k {k} m {mass}: stretch mean {mean} max {max}"
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A random kick, the same every run.
fn kick(mesh: &mut SpringMesh, speed: f32) {
    let mut seed = 0x2545_f491u32;
    for v in &mut mesh.particles.vel {
        for c in 0..3 {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            v[c] = ((seed >> 8) as f32 / 16_777_216.0 - 0.5) * 2.0 * speed;
        }
    }
}

/// Runs `seconds` without gravity and returns the largest energy seen over the initial one.
fn energy_growth(mut mesh: SpringMesh, config: StepConfig, seconds: f32) -> f64 {
    let env = Environment::NONE;
    let config = StepConfig {
        environment: env,
        ..config
    };
    let mut stepper = Stepper::new(config).unwrap();
    let e0 = mesh.energy(&env);
    let mut worst = 1.0f64;
    for _ in 0..(seconds / config.dt) as u32 {
        stepper.step(&mut mesh).unwrap();
        let e = mesh.energy(&env);
        assert!(e.is_finite(), "energy became {e}");
        worst = worst.max(e / e0);
    }
    worst
}

fn sphere_body(segments: u32, particle_mass: f32, centre_mass: f32) -> SpringMesh {
    let s = uv_sphere(segments, segments / 2);
    let desc = SoftBodyDesc {
        particle_mass,
        centre_mass,
        scale: 0.5,
        ..SoftBodyDesc::default()
    };
    build_soft_body(&s.positions, &s.indices, &desc)
        .unwrap()
        .mesh
}

/// Random kicks up to k/m 1e6 per particle, and the sharpest kick (neighbours pushed in opposite
/// directions) up to 1e5. Known limit: at k/m 1e6 that sharp kick's energy rises about 3x before
/// it decays, and several hundred times at 1e9 (never an explosion: see the sweep above), because
/// XPBD turns the unconverged residual of an over-constrained mesh into velocity; more substeps
/// or iterations remove it (docs/lab/resolution.md).
#[test]
fn damping_never_pumps_energy_into_light_heavily_connected_bodies() {
    // (mesh, what): the centre's node degree is the surface particle count.
    let cases = [
        (
            sphere_body(24, 0.1, 0.1),
            "UV sphere 24x12, centre degree 266",
        ),
        (
            sphere_body(32, 0.01, 0.01),
            "UV sphere 32x16, centre degree 482",
        ),
        (
            sphere_body(64, 0.01, 0.01),
            "UV sphere 64x32 (1987 particles), centre degree 1986",
        ),
        (
            sphere_body(32, 0.001, 10.0),
            "UV sphere 32x16, heavy centre",
        ),
        (
            hanging_cloth(70, 1e4, 1e-2).mesh,
            "70x70 cloth (4900 particles), k/m 1e6",
        ),
    ];
    for (mut mesh, what) in cases {
        for v in &mut mesh.particles.inv_mass {
            // Free every particle: the kick is the only energy.
            if *v == 0.0 {
                *v = 1e4;
            }
        }
        kick(&mut mesh, 0.1);
        for config in [
            StepConfig::game_default(),
            StepConfig {
                substeps: 2,
                cg_iterations: 10,
                ..StepConfig::new(Integrator::ImplicitEuler, 1.0 / 60.0)
            },
        ] {
            let growth = energy_growth(mesh.clone(), config, 4.0);
            // f32 positions round the elastic energy of a stiff mesh; 1e-4 is well above that
            // and far below the old solver's 300x.
            assert!(
                growth <= 1.0 + 1e-4,
                "{what}, {}: energy rose to {growth} x its start",
                config.integrator
            );
        }
    }
}

#[test]
fn the_sharpest_kick_gains_no_energy_up_to_k_over_m_1e5() {
    let mut cloth = hanging_cloth(51, 1e3, 1e-2);
    cloth.mesh.particles.inv_mass.fill(100.0);
    for (i, v) in cloth.mesh.particles.vel.iter_mut().enumerate() {
        *v = Vec3::splat(if i % 2 == 0 { 0.3 } else { -0.3 });
    }
    let growth = energy_growth(cloth.mesh, StepConfig::game_default(), 4.0);
    assert!(growth <= 1.0 + 1e-4, "energy rose to {growth} x its start");
}

#[test]
fn explicit_integrators_refuse_damping_they_cannot_integrate_and_hold_energy_where_they_can() {
    let mut mesh = sphere_body(24, 0.1, 0.1);
    kick(&mut mesh, 0.1);
    let config = StepConfig {
        substeps: 8,
        environment: Environment::NONE,
        ..StepConfig::new(Integrator::SymplecticEuler, 1.0 / 60.0)
    };
    let before = mesh.particles.pos.clone();
    let err = Stepper::new(config).unwrap().step(&mut mesh).unwrap_err();
    // The centre (last particle) carries 266 damped springs on 0.1 kg.
    assert!(
        matches!(err, PhysicsError::UnstableDamping { particle: 266, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("particle 266"), "{err}");
    assert_eq!(mesh.particles.pos, before, "a refused step moved the mesh");
    // Heavier centre and enough substeps: within the bound, energy does not rise.
    let heavy = sphere_body(24, 0.1, 10.0);
    let mut kicked = heavy;
    kick(&mut kicked, 0.1);
    for integrator in [Integrator::SymplecticEuler, Integrator::VelocityVerlet] {
        let config = StepConfig {
            substeps: 32,
            ..StepConfig::new(integrator, 1.0 / 60.0)
        };
        let growth = energy_growth(kicked.clone(), config, 2.0);
        assert!(growth <= 1.0 + 1e-3, "{integrator}: energy x{growth}");
    }
}

#[test]
fn a_diverging_step_is_undone_and_names_the_particle() {
    let mut cloth = hanging_cloth(16, 1e12, 0.01);
    let config = StepConfig {
        max_speed: None,
        ..StepConfig::new(Integrator::ExplicitEuler, 1.0 / 60.0)
    };
    let mut stepper = Stepper::new(config).unwrap();
    let mut error = None;
    for _ in 0..60 {
        let before = cloth.mesh.particles.pos.clone();
        if let Err(e) = stepper.step(&mut cloth.mesh) {
            assert_eq!(cloth.mesh.particles.pos, before, "not restored");
            error = Some(e);
            break;
        }
    }
    let error = error.expect("explicit Euler at k = 1e12 must diverge");
    assert!(matches!(error, PhysicsError::Diverged { .. }), "{error}");
    assert!(error.to_string().contains("particle"), "{error}");
    assert!(cloth.mesh.is_finite());
    assert!(cloth.mesh.particles.vel.iter().all(|v| *v == Vec3::ZERO));
}

#[test]
fn absurd_parameters_are_refused_where_they_are_set_and_when_edited_later() {
    let base = StepConfig::game_default();
    for (what, config) in [
        (
            "substeps",
            StepConfig {
                substeps: 1_000_000,
                ..base
            },
        ),
        (
            "xpbd_iterations",
            StepConfig {
                xpbd_iterations: 1000,
                ..base
            },
        ),
        (
            "air_drag",
            StepConfig {
                environment: Environment {
                    air_drag: 1000.0,
                    ..Environment::default()
                },
                ..base
            },
        ),
        (
            "air_drag",
            StepConfig {
                environment: Environment {
                    air_drag: 90.0,
                    ..Environment::default()
                },
                ..StepConfig::new(Integrator::SymplecticEuler, 1.0 / 60.0)
            },
        ),
        (
            "runaway_speed",
            StepConfig {
                runaway_speed: f32::NAN,
                ..base
            },
        ),
    ] {
        let err = Stepper::new(config).unwrap_err();
        assert!(err.to_string().contains(what), "{what}: {err}");
    }
    // Implicit drag: XPBD takes a strong one without NaN.
    let mut cloth = hanging_cloth(16, 1e4, 0.01);
    let drag = StepConfig {
        environment: Environment {
            air_drag: 100.0,
            ..Environment::default()
        },
        ..base
    };
    let mut stepper = Stepper::new(drag).unwrap();
    for _ in 0..120 {
        stepper.step(&mut cloth.mesh).unwrap();
    }
    assert!(cloth.mesh.is_finite());
    // Fields edited by hand after the first step are checked on the next.
    cloth.mesh.kinds[0].stiffness = f32::NAN;
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("stiffness"), "{err}");
    cloth.mesh.kinds[0].stiffness = 1e4;
    cloth.mesh.particles.inv_mass[5] = -1.0;
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("particle 5"), "{err}");
    cloth.mesh.particles.inv_mass[5] = 1e9;
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("particle 5"), "{err}");
    cloth.mesh.particles.inv_mass[5] = 100.0;
    cloth.mesh.particles.pos[12].y = f32::NAN;
    let err = stepper.step(&mut cloth.mesh).unwrap_err();
    assert!(err.to_string().contains("particle 12"), "{err}");
    // Masses and scales out of range.
    let s = icosphere(1);
    for desc in [
        SoftBodyDesc {
            particle_mass: 1e-9,
            ..SoftBodyDesc::default()
        },
        SoftBodyDesc {
            scale: 1e30,
            ..SoftBodyDesc::default()
        },
        SoftBodyDesc {
            weld_tolerance: 0.5,
            ..SoftBodyDesc::default()
        },
    ] {
        assert!(build_soft_body(&s.positions, &s.indices, &desc).is_err());
    }
}

#[test]
fn exported_seams_and_poles_weld_by_default_wherever_the_mesh_is_placed() {
    for translation in [Vec3::ZERO, Vec3::new(123.4, 5.6, -78.9), Vec3::splat(-1e4)] {
        for scale in [0.01f32, 0.5, 30.0] {
            let desc = SoftBodyDesc {
                scale,
                translation,
                ..SoftBodyDesc::default()
            };
            let closed = |positions: &[Vec3], indices: &[u32]| {
                build_soft_body(positions, indices, &desc)
                    .unwrap()
                    .mesh
                    .particles
                    .len()
                    - 1
            };
            let uv = uv_sphere(24, 12);
            assert_eq!(
                closed(&uv.positions, &uv.indices),
                24 * 11 + 2,
                "uv sphere at {translation} x{scale}"
            );
            for n in [2u32, 3, 5] {
                let c = cube_grid(n);
                let count = (6 * n * n + 2) as usize;
                assert_eq!(
                    closed(&c.positions, &c.indices),
                    count,
                    "cube_grid({n}) at {translation} x{scale}"
                );
            }
            let ico = icosphere(2);
            assert_eq!(
                closed(&ico.positions, &ico.indices),
                10 * 16 + 2,
                "icosphere(2)"
            );
        }
    }
}

#[test]
fn unused_vertices_are_counted_not_fatal_and_a_tolerance_too_fine_is_refused() {
    let mut s = icosphere(1);
    s.positions.push(Vec3::new(5.0, 5.0, 5.0));
    let body = build_soft_body(&s.positions, &s.indices, &SoftBodyDesc::default()).unwrap();
    assert_eq!(body.unused_vertices, 1);
    assert_eq!(*body.vertex_to_particle.last().unwrap(), body.centre.0);
    let fine = SoftBodyDesc {
        weld_tolerance: 1e-20,
        translation: Vec3::splat(1e3),
        ..SoftBodyDesc::default()
    };
    let err = build_soft_body(&s.positions, &s.indices, &fine).unwrap_err();
    assert!(err.to_string().contains("weld_tolerance"), "{err}");
    // Exact welding stays available and keeps the seam open.
    let uv = uv_sphere(24, 12);
    let exact = SoftBodyDesc {
        weld_tolerance: 0.0,
        ..SoftBodyDesc::default()
    };
    match build_soft_body(&uv.positions, &uv.indices, &exact) {
        Ok(b) => assert!(b.mesh.particles.len() > 24 * 11 + 3),
        Err(e) => assert!(e.to_string().contains("degenerate"), "{e}"),
    }
}

#[test]
fn an_edited_world_body_fails_the_step_by_name_before_anything_moves() {
    use wobble::physics::world::{DeformableDesc, Material, PlaneDesc, World, WorldConfig};
    let mut world = World::new(WorldConfig::default()).unwrap();
    world
        .add_plane(&PlaneDesc {
            normal: Vec3::Y,
            offset: 0.0,
            material: Material::DEFAULT,
        })
        .unwrap();
    let ball = |x: f32| {
        let s = icosphere(2);
        let desc = SoftBodyDesc {
            scale: 0.3,
            translation: Vec3::new(x, 1.0, 0.0),
            ..SoftBodyDesc::default()
        };
        let body = build_soft_body(&s.positions, &s.indices, &desc).unwrap();
        DeformableDesc::soft(body, 0.02, Material::DEFAULT)
    };
    let _first = world.add_deformable(ball(-2.0)).unwrap();
    let second = world.add_deformable(ball(2.0)).unwrap();
    world.step(1.0 / 60.0).unwrap();
    world.mesh_mut(second).unwrap().kinds[0].stiffness = f32::NAN;
    let before = world.mesh(second).unwrap().particles.pos.clone();
    let err = world.step(1.0 / 60.0).unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains(&format!("body #{}", second.index())),
        "{text}"
    );
    assert!(text.contains("stiffness"), "{text}");
    assert_eq!(world.mesh(second).unwrap().particles.pos, before);
    world.mesh_mut(second).unwrap().kinds[0].stiffness = 400.0;
    world.step(1.0 / 60.0).unwrap();
    assert_eq!(world.divergences().0, 0);
}

#[test]
fn a_pin_outside_the_cloth_grid_names_the_cell_and_the_grid() {
    let err = build_cloth(&ClothDesc {
        width: 10,
        height: 10,
        pinned: vec![(10, 0)],
        ..ClothDesc::default()
    })
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("column 10, row 0") && text.contains("10 x 10"),
        "{text}"
    );
}
