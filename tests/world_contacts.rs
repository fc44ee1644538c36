//! Contacts against terrain, walls and balls: nothing passes through, nothing gains energy.

mod common;

use common::world::{cube_mesh, soft_cube, world_with_ground};
use glam::{Vec2, Vec3};
use wobble::physics::world::{
    DeformableDesc, HeightfieldDesc, Material, PlaneDesc, SphereDesc, TriMeshDesc, World,
    WorldConfig,
};
use wobble::physics::{
    build_cloth, build_soft_body, ClothDesc, Environment, SoftBodyDesc, StepConfig,
};

const DT: f32 = 1.0 / 60.0;

#[test]
fn soft_cube_on_terrain_never_sinks_below_its_thickness() {
    let mut world = World::new(WorldConfig::default()).expect("world");
    let (cols, rows) = (21u32, 21u32);
    let heights = (0..rows)
        .flat_map(|j| {
            (0..cols).map(move |i| 0.3 * ((i as f32 * 0.7).sin() + (j as f32 * 0.5).cos()))
        })
        .collect();
    let terrain = world
        .add_heightfield(&HeightfieldDesc {
            origin: Vec2::new(-5.0, -5.0),
            spacing: 0.5,
            columns: cols,
            rows,
            heights,
            material: Material::DEFAULT,
        })
        .expect("terrain");
    let skin = 0.01;
    let cube = world
        .add_deformable(soft_cube(
            0.5,
            Vec3::new(0.3, 2.0, -0.2),
            skin,
            Material::DEFAULT,
        ))
        .expect("cube");
    let mut worst = f32::MIN;
    for _ in 0..300 {
        world.step(DT).expect("step");
        let field = world.heightfield(terrain).expect("heightfield");
        for p in &world.mesh(cube).expect("mesh").particles.pos {
            worst = worst.max(field.height(p.x, p.z) - p.y);
        }
    }
    println!("deepest particle below the terrain: {worst:.5} m (skin {skin} m)");
    assert!(worst <= skin, "a particle went {worst} m below the terrain");
}

/// A box wall `x in [x0, x0 + t]` as a closed triangle mesh.
fn wall(x0: f32, t: f32) -> TriMeshDesc {
    let (pos, idx) = cube_mesh(1.0, 1, Vec3::splat(0.5));
    let vertices = pos
        .iter()
        .map(|p| Vec3::new(x0 + p.x * t, p.y * 3.0, (p.z - 0.5) * 3.0))
        .collect();
    TriMeshDesc {
        vertices,
        triangles: idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        solid_depth: 0.5 * t,
        material: Material::DEFAULT,
    }
}

#[test]
fn ball_at_30_mps_does_not_pass_through_a_10_cm_wall() {
    for radius in [0.1, 0.03] {
        let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
        world.add_trimesh(&wall(2.0, 0.1)).expect("wall");
        let ball = world
            .add_sphere(&SphereDesc {
                position: Vec3::new(0.0, 1.0, 0.0),
                velocity: Vec3::new(30.0, 0.0, 0.0),
                radius,
                mass: 0.5,
                material: Material::DEFAULT,
            })
            .expect("ball");
        let mut max_x = f32::MIN;
        for _ in 0..120 {
            world.step(DT).expect("step");
            max_x = max_x.max(world.position_velocity(ball).expect("ball").0.x);
        }
        println!("radius {radius}: furthest centre x {max_x:.4} (wall face at 2.0)");
        assert!(max_x <= 2.0 - radius + 1e-3, "ball reached x = {max_x}");
        assert!(world.position_velocity(ball).expect("ball").1.x <= 0.0);
    }
}

#[test]
fn elastic_ball_drop_never_gains_energy() {
    let bouncy = Material {
        restitution: 1.0,
        friction: 0.0,
    };
    let config = WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    };
    let mut world = world_with_ground(config, bouncy);
    let ball = world
        .add_sphere(&SphereDesc {
            position: Vec3::new(0.0, 2.0, 0.0),
            velocity: Vec3::ZERO,
            radius: 0.1,
            mass: 1.0,
            material: bouncy,
        })
        .expect("ball");
    let g = 9.81f64;
    let energy = |w: &World| {
        let (p, v) = w.position_velocity(ball).expect("ball");
        0.5 * f64::from(v.length_squared()) + g * f64::from(p.y)
    };
    let e0 = energy(&world);
    let mut worst = 0.0f64;
    let mut lowest = f64::MAX;
    for _ in 0..600 {
        world.step(DT).expect("step");
        let e = energy(&world);
        worst = worst.max(e - e0);
        lowest = lowest.min(e);
    }
    println!("elastic drop: start {e0:.5} J/kg, largest gain {worst:.2e}, lowest {lowest:.5}");
    assert!(worst <= 1e-5 * e0, "gained {worst} J/kg");
    assert!(lowest > 0.9 * e0, "an elastic ball lost too much: {lowest}");
}

#[test]
fn cloth_dropped_on_a_sphere_has_no_particle_inside_it() {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let (centre, radius) = (Vec3::new(0.0, 0.5, 0.0), 0.5);
    let ball = world
        .add_sphere(&SphereDesc {
            position: centre,
            velocity: Vec3::ZERO,
            radius,
            mass: 500.0,
            material: Material::DEFAULT,
        })
        .expect("ball");
    let n = 20u32;
    let spacing = 0.08;
    let half = 0.5 * spacing * (n - 1) as f32;
    let cloth = build_cloth(&ClothDesc {
        width: n,
        height: n,
        spacing,
        origin: Vec3::new(-half, 1.4, -half),
        stretch: wobble::physics::SpringKindParams::new(800.0, 0.1),
        shear: wobble::physics::SpringKindParams::new(200.0, 0.1),
        bend: wobble::physics::SpringKindParams::new(20.0, 0.02),
        ..ClothDesc::default()
    })
    .expect("cloth");
    let sheet = world
        .add_deformable(DeformableDesc::cloth(cloth, 0.01, Material::DEFAULT))
        .expect("cloth");
    let mut closest = f32::MAX;
    for _ in 0..240 {
        world.step(DT).expect("step");
        let c = world.position_velocity(ball).expect("ball").0;
        for p in &world.mesh(sheet).expect("mesh").particles.pos {
            closest = closest.min((*p - c).length());
        }
    }
    println!("closest cloth particle to the sphere centre: {closest:.4} m (radius {radius})");
    assert!(
        closest >= radius,
        "a particle entered the sphere: {closest}"
    );
    // It draped: some particles hang below the top of the sphere.
    let low = world
        .mesh(sheet)
        .expect("mesh")
        .particles
        .pos
        .iter()
        .any(|p| p.y < 0.8);
    assert!(low, "cloth did not drape");
}

#[test]
fn same_scene_steps_bit_identically() {
    let run = || {
        let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
        for k in 0..2 {
            let c = Vec3::new(0.1 * k as f32, 0.4 + 0.6 * k as f32, 0.0);
            world
                .add_deformable(soft_cube(0.5, c, 0.005, Material::DEFAULT))
                .expect("cube");
        }
        for _ in 0..60 {
            world.step(DT).expect("step");
        }
        let h = world.bodies().nth(1).expect("cube");
        world.mesh(h).expect("mesh").particles.pos.clone()
    };
    let (a, b) = (run(), run());
    assert!(a
        .iter()
        .zip(&b)
        .all(|(p, q)| p.to_array().map(f32::to_bits) == q.to_array().map(f32::to_bits)));
}

#[test]
fn plane_and_config_reject_nonsense() {
    let mut world = World::new(WorldConfig::default()).expect("world");
    let bad = PlaneDesc {
        normal: Vec3::ZERO,
        offset: 0.0,
        material: Material::DEFAULT,
    };
    assert!(world.add_plane(&bad).is_err());
    assert!(world.step(f32::NAN).is_err());
    let config = WorldConfig {
        step: StepConfig {
            environment: Environment::NONE,
            substeps: 0,
            ..StepConfig::game_default()
        },
        ..WorldConfig::default()
    };
    assert!(World::new(config).is_err());
    // A zero sleep window or speed would never sleep, silently: refused, naming the field.
    for (config, field) in [
        (
            WorldConfig {
                sleep_time: Some(0.0),
                ..WorldConfig::default()
            },
            "sleep_time",
        ),
        (
            WorldConfig {
                sleep_speed: 0.0,
                ..WorldConfig::default()
            },
            "sleep_speed",
        ),
        (
            WorldConfig {
                sleep_speed: -1.0,
                ..WorldConfig::default()
            },
            "sleep_speed",
        ),
        (
            WorldConfig {
                sleep_time: Some(f32::NAN),
                ..WorldConfig::default()
            },
            "sleep_time",
        ),
    ] {
        let err = World::new(config).expect_err("refused").to_string();
        assert!(err.contains(field), "{err}");
        // Zero, negative and NaN get the same rule, not "finite and >= 0" for some of them.
        assert!(err.contains("finite and > 0 while sleeping is on"), "{err}");
    }
    let off = WorldConfig {
        sleep_speed: 0.0,
        sleep_time: None,
        ..WorldConfig::default()
    };
    assert!(World::new(off).is_ok(), "sleeping off needs no speed");
}

#[test]
fn bodies_with_nan_velocities_or_a_negative_size_are_refused_by_name() {
    // Before, the broad phase reported a non-finite centre and blamed the position, and a
    // jelly of size -1 failed on a `scale` of -0.5 the user never set.
    let mut world = World::new(WorldConfig::default()).expect("world");
    for velocity in [Vec3::NAN, Vec3::INFINITY] {
        let ball = SphereDesc {
            position: Vec3::Y,
            velocity,
            radius: 0.1,
            mass: 1.0,
            material: Material::DEFAULT,
        };
        let err = world.add_sphere(&ball).expect_err("refused").to_string();
        assert!(err.contains("velocity"), "{err}");
        let mut cube = soft_cube(0.5, Vec3::Y, 0.01, Material::DEFAULT);
        cube.mesh.particles.vel[3] = velocity;
        let err = world.add_deformable(cube).expect_err("refused").to_string();
        assert!(
            err.contains("particle 3") && err.contains("velocity"),
            "{err}"
        );
    }
    let jelly = common::world::jelly_cube_desc(-1.0, Vec3::Y, Vec3::ZERO, 1500.0);
    let err = wobble::game::add_jelly(&mut world, &jelly)
        .expect_err("refused")
        .to_string();
    assert!(err.contains("size") && err.contains("-1"), "{err}");
    assert_eq!(world.body_count(), 0);
}

/// A soft cube resting on a 20 degree ramp (a static triangle mesh slab): how far it moves in 3 s.
fn slide_on_ramp(friction: f32) -> f32 {
    let material = Material {
        restitution: 0.0,
        friction,
    };
    let mut world = World::new(WorldConfig::default()).expect("world");
    let angle = 20f32.to_radians();
    let turn = glam::Quat::from_rotation_z(angle);
    // A 6 m x 0.2 m x 2 m slab whose top face passes through the origin.
    let (pos, idx) = cube_mesh(1.0, 1, Vec3::ZERO);
    let vertices = pos
        .iter()
        .map(|p| turn * (Vec3::new(p.x * 6.0, p.y * 0.2 - 0.1, p.z * 2.0)))
        .collect();
    world
        .add_trimesh(&TriMeshDesc {
            vertices,
            triangles: idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            solid_depth: 0.1,
            material,
        })
        .expect("ramp");
    let skin = 0.005;
    let centre = turn * Vec3::new(0.0, 0.25 + 2.0 * skin, 0.0);
    let cube = world
        .add_deformable(common::world::soft_cube_turned(
            0.5, centre, turn, skin, material,
        ))
        .expect("cube");
    let start = common::world::centroid(&world, cube);
    for _ in 0..180 {
        world.step(DT).expect("step");
    }
    (common::world::centroid(&world, cube) - start).length()
}

#[test]
fn coulomb_friction_holds_a_cube_on_a_ramp_or_lets_it_slide() {
    let (grippy, slippery) = (slide_on_ramp(0.8), slide_on_ramp(0.1));
    println!("20 degree ramp, 3 s: mu 0.8 moved {grippy:.4} m, mu 0.1 moved {slippery:.3} m");
    assert!(grippy < 0.01, "tan 20 deg < 0.8, yet it slid {grippy} m");
    assert!(
        slippery > 0.5,
        "tan 20 deg > 0.1, yet it only slid {slippery} m"
    );
}

#[test]
fn soft_cube_dropped_over_a_table_edge_never_enters_the_table() {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    // Table: x in [-2, 0], y in [0, 0.5], z in [-1, 1].
    let (min, max) = (Vec3::new(-2.0, 0.0, -1.0), Vec3::new(0.0, 0.5, 1.0));
    let (pos, idx) = cube_mesh(1.0, 1, Vec3::splat(0.5));
    world
        .add_trimesh(&TriMeshDesc {
            vertices: pos.iter().map(|p| min + *p * (max - min)).collect(),
            triangles: idx.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            solid_depth: 0.25,
            material: Material::DEFAULT,
        })
        .expect("table");
    let cube = world
        .add_deformable(soft_cube(
            0.5,
            Vec3::new(0.05, 1.05, 0.1),
            0.005,
            Material::DEFAULT,
        ))
        .expect("cube");
    let (mut worst, mut poke) = (f32::MIN, f32::MIN);
    for _ in 0..240 {
        world.step(DT).expect("step");
        for p in &world.mesh(cube).expect("mesh").particles.pos {
            let inside = (*p - min).min(max - *p).min_element();
            worst = worst.max(inside);
        }
        // The table's top edges, sampled every centimetre, against the cube's faces.
        for k in 0..=200 {
            let z = -1.0 + 0.01 * k as f32;
            for edge in [Vec3::new(0.0, 0.5, z), Vec3::new(-2.0, 0.5, z)] {
                poke = poke.max(common::world::point_depth(&world, cube, edge));
            }
        }
    }
    let end = common::world::centroid(&world, cube);
    println!(
        "table edge: deepest particle inside the table {worst:.4} m; deepest the table edge \
         poked into the cube {poke:.4} m; cube ends at {end}"
    );
    assert!(worst <= 0.0, "a particle went {worst} m into the table");
    assert!(poke < 0.01, "the table's edge poked {poke} m into the cube");
}

#[test]
fn elastic_soft_cube_drop_never_gains_energy() {
    let bouncy = Material {
        restitution: 1.0,
        friction: 0.0,
    };
    let config = WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    };
    let env = config.step.environment;
    let mut world = world_with_ground(config, bouncy);
    let cube = world
        .add_deformable(soft_cube(0.5, Vec3::new(0.0, 1.5, 0.0), 0.005, bouncy))
        .expect("cube");
    let e0 = world.mesh(cube).expect("mesh").energy(&env);
    let mut worst = f64::MIN;
    for _ in 0..300 {
        world.step(DT).expect("step");
        worst = worst.max(world.mesh(cube).expect("mesh").energy(&env) - e0);
    }
    println!("elastic soft cube: start {e0:.4} J, largest gain {worst:.2e} J");
    assert!(worst <= 1e-4 * e0.abs(), "gained {worst} J");
}

#[test]
fn a_jelly_smaller_than_the_cloth_spacing_rests_on_the_sheet_instead_of_falling_through() {
    // A trampoline of 0.25 m cells pinned at its corners, and a 0.16 m jelly dropped on the
    // middle of one cell: no cloth particle is under it, so only its own particles against the
    // sheet's triangles can hold it.
    let mut world = World::new(WorldConfig {
        sleep_time: None,
        ..WorldConfig::default()
    })
    .expect("world");
    let n = 9u32;
    let spacing = 0.25;
    let half = 0.5 * spacing * (n - 1) as f32;
    let cloth = build_cloth(&ClothDesc {
        width: n,
        height: n,
        spacing,
        origin: Vec3::new(-half, 1.0, -half),
        particle_mass: 0.05,
        stretch: wobble::physics::SpringKindParams::new(2000.0, 0.5),
        shear: wobble::physics::SpringKindParams::new(500.0, 0.5),
        bend: wobble::physics::SpringKindParams::new(10.0, 0.1),
        pinned: vec![(0, 0), (n - 1, 0), (0, n - 1), (n - 1, n - 1)],
        ..ClothDesc::default()
    })
    .expect("cloth");
    world
        .add_deformable(DeformableDesc::cloth(cloth, 0.01, Material::DEFAULT))
        .expect("cloth");
    let shape = wobble::scene::shapes::icosphere(2);
    let desc = SoftBodyDesc {
        particle_mass: 0.005,
        centre_mass: 0.005,
        scale: 0.08,
        translation: Vec3::new(0.125, 1.5, 0.125),
        ..SoftBodyDesc::default()
    };
    let body = build_soft_body(&shape.positions, &shape.indices, &desc).expect("jelly");
    let jelly = world
        .add_deformable(DeformableDesc::soft(body, 0.01, Material::DEFAULT))
        .expect("jelly");
    for _ in 0..180 {
        world.step(DT).expect("step");
    }
    let lowest = world
        .mesh(jelly)
        .expect("mesh")
        .particles
        .pos
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    // The sheet sags under it, but the jelly stays on top (it would be at the ground, 1 m
    // below, had it passed through).
    assert!(
        lowest > 0.6,
        "the jelly fell through the cloth: lowest particle at {lowest} m"
    );
}
