//! Builders: welding, spring counts, and the errors bad input produces.

use glam::Vec3;
use wobble::physics::{
    build_cloth, build_soft_body, ClothDesc, DegenerateReason, Integrator, PhysicsError,
    SoftBodyDesc, SpringKindParams, SpringMesh, StepConfig, Stepper,
};

fn cube8() -> (Vec<Vec3>, Vec<u32>) {
    let p = (0..8u32)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
        .collect();
    #[rustfmt::skip]
    let idx = vec![
        0, 2, 1, 1, 2, 3,
        4, 5, 6, 5, 7, 6,
        0, 1, 4, 1, 5, 4,
        2, 6, 3, 3, 6, 7,
        0, 4, 2, 2, 4, 6,
        1, 3, 5, 3, 7, 5,
    ];
    (p, idx)
}

/// The same cube as an exporter writes it with per-face normals: 4 vertices per face, 24 in all.
fn cube24() -> (Vec<Vec3>, Vec<u32>) {
    let (p8, idx8) = cube8();
    let mut pos = Vec::new();
    let mut idx = Vec::new();
    for face in idx8.chunks(6) {
        let mut corners: Vec<u32> = face.to_vec();
        corners.sort_unstable();
        corners.dedup();
        let base = pos.len() as u32;
        pos.extend(corners.iter().map(|&c| p8[c as usize]));
        idx.extend(
            face.iter()
                .map(|c| base + corners.iter().position(|x| x == c).unwrap() as u32),
        );
    }
    (pos, idx)
}

fn counts(p: &[Vec3], idx: &[u32]) -> (usize, usize, usize, usize) {
    let body = build_soft_body(p, idx, &SoftBodyDesc::default()).unwrap();
    let s = &body.mesh.springs;
    (
        s.count_of(body.surface_kind),
        s.count_of(body.diagonal_kind),
        s.count_of(body.volume_kind),
        body.mesh.particles.len(),
    )
}

#[test]
fn cube_with_8_vertices_gets_18_edges_6_diagonals_8_volume_springs_9_masses() {
    let (p, idx) = cube8();
    assert_eq!(counts(&p, &idx), (18, 6, 8, 9));
}

#[test]
fn cube_exported_with_24_split_vertices_welds_to_the_same_springs() {
    let (p, idx) = cube24();
    assert_eq!(p.len(), 24);
    assert_eq!(counts(&p, &idx), (18, 6, 8, 9));
    let body = build_soft_body(&p, &idx, &SoftBodyDesc::default()).unwrap();
    assert_eq!(body.vertex_to_particle.len(), 24);
    for (v, &particle) in body.vertex_to_particle.iter().enumerate() {
        assert_eq!(body.mesh.particles.pos[particle as usize], p[v]);
    }
}

#[test]
fn scaling_happens_before_rest_lengths() {
    let (p, idx) = cube8();
    let body = build_soft_body(
        &p,
        &idx,
        &SoftBodyDesc {
            scale: 2.0,
            ..SoftBodyDesc::default()
        },
    )
    .unwrap();
    let shortest = body
        .mesh
        .springs
        .rest
        .iter()
        .copied()
        .fold(f32::MAX, f32::min);
    assert!((shortest - 3f32.sqrt()).abs() < 1e-6 || (shortest - 2.0).abs() < 1e-6);
}

#[test]
fn duplicate_triangle_is_rejected_naming_both_triangles() {
    let (p, mut idx) = cube8();
    idx.extend_from_slice(&[3, 1, 2]); // triangle 12 repeats triangle 1 in another order
    let err = build_soft_body(&p, &idx, &SoftBodyDesc::default()).unwrap_err();
    assert_eq!(
        err,
        PhysicsError::DuplicateTriangle {
            first: 1,
            second: 12
        }
    );
    let msg = err.to_string();
    assert!(msg.contains("1") && msg.contains("12"), "{msg}");
}

#[test]
fn duplicate_found_after_welding_split_vertices() {
    let (p, mut idx) = cube24();
    let (p8, _) = cube8();
    let mut p = p;
    // A copy of triangle 0 built from fresh vertices at the same positions.
    let base = p.len() as u32;
    for &c in &idx[0..3].to_vec() {
        p.push(p[c as usize]);
    }
    let _ = p8;
    idx.extend_from_slice(&[base, base + 1, base + 2]);
    let err = build_soft_body(&p, &idx, &SoftBodyDesc::default()).unwrap_err();
    assert_eq!(
        err,
        PhysicsError::DuplicateTriangle {
            first: 0,
            second: 12
        }
    );
}

#[test]
fn degenerate_triangles_are_rejected() {
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2.0, 0.0, 0.0)];
    let repeated = build_soft_body(&p, &[0, 1, 2, 1, 1, 2], &SoftBodyDesc::default()).unwrap_err();
    assert_eq!(
        repeated,
        PhysicsError::DegenerateTriangle {
            triangle: 1,
            reason: DegenerateReason::RepeatedVertex
        }
    );
    let flat = build_soft_body(&p, &[0, 1, 2, 0, 1, 3], &SoftBodyDesc::default()).unwrap_err();
    assert_eq!(
        flat,
        PhysicsError::DegenerateTriangle {
            triangle: 1,
            reason: DegenerateReason::ZeroArea
        }
    );
    assert!(flat.to_string().contains("triangle 1"));
}

#[test]
fn bad_meshes_are_errors_not_panics() {
    let d = SoftBodyDesc::default();
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
    assert!(matches!(
        build_soft_body(&[], &[], &d),
        Err(PhysicsError::EmptyMesh { .. })
    ));
    assert!(matches!(
        build_soft_body(&p, &[], &d),
        Err(PhysicsError::EmptyMesh { .. })
    ));
    assert_eq!(
        build_soft_body(&p, &[0, 1], &d),
        Err(PhysicsError::IndexCountNotMultipleOf3 { count: 2 })
    );
    assert_eq!(
        build_soft_body(&p, &[0, 1, 3], &d),
        Err(PhysicsError::IndexOutOfRange {
            triangle: 0,
            index: 3,
            vertex_count: 3
        })
    );
    let nan = vec![Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y];
    assert_eq!(
        build_soft_body(&nan, &[0, 1, 2], &d),
        Err(PhysicsError::NonFiniteVertex { vertex: 1 })
    );
    let inf = vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::INFINITY, 0.0)];
    assert_eq!(
        build_soft_body(&inf, &[0, 1, 2], &d),
        Err(PhysicsError::NonFiniteVertex { vertex: 2 })
    );
    let bad_k = SoftBodyDesc {
        surface: SpringKindParams::new(f32::NAN, 0.0),
        ..d
    };
    assert!(matches!(
        build_soft_body(&p, &[0, 1, 2], &bad_k),
        Err(PhysicsError::InvalidParameter {
            name: "stiffness",
            ..
        })
    ));
    let bad_m = SoftBodyDesc {
        particle_mass: -1.0,
        ..d
    };
    assert!(matches!(
        build_soft_body(&p, &[0, 1, 2], &bad_m),
        Err(PhysicsError::InvalidParameter { .. })
    ));
}

#[test]
fn cloth_spring_counts_match_the_grid_formulas() {
    for (w, h) in [(2u32, 2u32), (3, 2), (5, 7), (16, 16)] {
        let cloth = build_cloth(&ClothDesc {
            width: w,
            height: h,
            ..ClothDesc::default()
        })
        .unwrap();
        let s = &cloth.mesh.springs;
        let (w, h) = (w as usize, h as usize);
        assert_eq!(s.count_of(cloth.stretch_kind), (w - 1) * h + w * (h - 1));
        assert_eq!(s.count_of(cloth.shear_kind), 2 * (w - 1) * (h - 1));
        assert_eq!(s.count_of(cloth.bend_kind), (w - 2) * h + w * (h - 2));
        assert_eq!(cloth.mesh.particles.len(), w * h);
    }
}

#[test]
fn cloth_pins_and_rejects_bad_input() {
    let cloth = build_cloth(&ClothDesc {
        pinned: vec![(0, 0), (15, 0)],
        ..ClothDesc::default()
    })
    .unwrap();
    assert_eq!(cloth.mesh.particles.inv_mass[0], 0.0);
    assert_eq!(cloth.mesh.particles.inv_mass[15], 0.0);
    assert!(cloth.mesh.particles.inv_mass[1] > 0.0);
    assert!(build_cloth(&ClothDesc {
        width: 1,
        ..ClothDesc::default()
    })
    .is_err());
    assert!(build_cloth(&ClothDesc {
        pinned: vec![(16, 0)],
        ..ClothDesc::default()
    })
    .is_err());
    assert!(build_cloth(&ClothDesc {
        particle_mass: f32::NAN,
        ..ClothDesc::default()
    })
    .is_err());
    assert!(build_cloth(&ClothDesc {
        bend: SpringKindParams::new(1.0, -0.1),
        ..ClothDesc::default()
    })
    .is_err());
}

#[test]
fn absurd_step_parameters_are_errors() {
    for dt in [0.0, -0.01, f32::NAN, f32::INFINITY, 1.5] {
        let err = Stepper::new(StepConfig::new(Integrator::SymplecticEuler, dt)).unwrap_err();
        assert!(err.to_string().contains("dt"), "{err}");
    }
    assert!(Stepper::new(StepConfig {
        substeps: 0,
        ..StepConfig::new(Integrator::Rk4, 0.01)
    })
    .is_err());
    assert!(Stepper::new(StepConfig {
        cg_tolerance: f32::NAN,
        ..StepConfig::new(Integrator::ImplicitEuler, 0.01)
    })
    .is_err());
    let mut cfg = StepConfig::new(Integrator::Xpbd, 0.01);
    cfg.environment.gravity.y = f32::NAN;
    assert!(Stepper::new(cfg).is_err());
    let mut mesh = SpringMesh::new();
    assert!(mesh.add_kind(SpringKindParams::new(-1.0, 0.0)).is_err());
    assert!(mesh.add_particle(Vec3::ZERO, 0.0).is_err());
    assert!(mesh.add_particle(Vec3::ZERO, f32::INFINITY).is_err());
}

#[test]
fn stepper_rejects_a_hand_built_mesh_with_bad_indices() {
    let mut mesh = SpringMesh::new();
    let k = mesh.add_kind(SpringKindParams::new(1.0, 0.0)).unwrap();
    let a = mesh.add_particle(Vec3::ZERO, 1.0).unwrap();
    let b = mesh.add_particle(Vec3::X, 1.0).unwrap();
    mesh.add_spring(a, b, k).unwrap();
    mesh.springs.ends[0][1] = 9;
    let mut stepper = Stepper::new(StepConfig::new(Integrator::SymplecticEuler, 0.01)).unwrap();
    assert!(stepper.step(&mut mesh).is_err());
}
