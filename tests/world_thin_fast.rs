//! Soft bodies against thin and fast static geometry, with the game's jelly recipe and the default
//! step: no particle crosses a wall of any thickness at any speed, a thin slab never impales a
//! falling cube, contacts never add energy, and a stack of cubes settles and sleeps.

mod common;

use common::world::{game_jelly, jelly_cube_desc, world_with_ground};
use glam::{Quat, Vec3};
use wobble::game::box_collider;
use wobble::physics::world::{BodyHandle, Material, TriMeshDesc, World, WorldConfig};
use wobble::scene::BoxDesc;

/// The game jelly's contact skin (metres).
const SKIN: f32 = 0.02;

/// Energy may rise by this fraction of the start from f32 rounding alone.
const ENERGY_ROUNDING: f64 = 1e-5;

/// A game jelly cube of side `size` at `centre`, turned by `turn`, moving at `velocity`.
fn jelly(world: &mut World, size: f32, centre: Vec3, turn: Quat, velocity: Vec3) -> BodyHandle {
    game_jelly(world, size, centre, turn, velocity, 1500.0)
}

/// Total energy of the bodies (kinetic, springs and gravity's potential), joules.
fn energy(world: &World, bodies: &[BodyHandle]) -> f64 {
    let env = world.config().step.environment;
    bodies
        .iter()
        .map(|&h| world.mesh(h).expect("mesh").energy(&env))
        .sum()
}

/// A wall `thickness` thick whose near face is the plane x = 0 (3 m high, 3 m wide): a box, or a
/// single two-triangle sheet when the thickness is 0.
fn wall(thickness: f32) -> TriMeshDesc {
    if thickness == 0.0 {
        let (y0, y1, z) = (0.0, 3.0, 1.5);
        TriMeshDesc {
            vertices: vec![
                Vec3::new(0.0, y0, -z),
                Vec3::new(0.0, y1, -z),
                Vec3::new(0.0, y1, z),
                Vec3::new(0.0, y0, z),
            ],
            // Facing -x, where the cube comes from.
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            solid_depth: 0.0,
            material: Material::DEFAULT,
        }
    } else {
        box_collider(&BoxDesc {
            centre: [0.5 * thickness, 1.5, 0.0],
            half_extents: [0.5 * thickness, 1.5, 1.5],
            yaw_degrees: 0.0,
            pitch_degrees: 0.0,
            color: [0.5; 3],
            casts_shadow: true,
        })
    }
}

/// What a cube thrown face first at a wall did: the farthest any particle got past the wall's
/// near face (x = 0), and how many particles ended a step past its far face.
struct Throw {
    deepest: f32,
    through: usize,
    energy_rise: f64,
}

fn throw_at_wall(thickness: f32, speed: f32) -> Throw {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    world.add_trimesh(&wall(thickness)).expect("wall");
    let size = 0.3;
    let start = Vec3::new(-0.5 * size - 0.05, 1.5, 0.0);
    let cube = jelly(&mut world, size, start, Quat::IDENTITY, Vec3::X * speed);
    let e0 = energy(&world, &[cube]);
    let mut t = Throw {
        deepest: f32::MIN,
        through: 0,
        energy_rise: 0.0,
    };
    for _ in 0..60 {
        world.step(1.0 / 60.0).expect("step");
        let pos = &world.mesh(cube).expect("mesh").particles.pos;
        for p in pos {
            t.deepest = t.deepest.max(p.x);
        }
        t.through = t
            .through
            .max(pos.iter().filter(|p| p.x > thickness).count());
        t.energy_rise = t.energy_rise.max(energy(&world, &[cube]) - e0);
    }
    t
}

#[test]
fn no_particle_crosses_a_wall_of_any_thickness_at_any_speed() {
    let mut worst = (f32::MIN, 0.0, 0.0);
    let mut failures = Vec::new();
    for thickness in [0.0f32, 0.01, 0.05, 0.10] {
        for speed in [10.0f32, 30.0, 60.0, 120.0] {
            let t = throw_at_wall(thickness, speed);
            println!(
                "wall {thickness} m, {speed} m/s: deepest {:.4} m past the near face, {} past \
                 the far face, energy rise {:.3} J",
                t.deepest, t.through, t.energy_rise
            );
            if t.deepest > worst.0 {
                worst = (t.deepest, thickness, speed);
            }
            if t.through > 0 || t.deepest > 0.0 {
                failures.push((thickness, speed, t.deepest, t.through));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "particles crossed the near face (thickness, speed, deepest, through): {failures:?}"
    );
}

/// Signed volume a body's closed surface encloses (negative when inside out).
fn enclosed_volume(world: &World, h: BodyHandle) -> f32 {
    let pos = &world.mesh(h).expect("mesh").particles.pos;
    let c = pos.iter().copied().sum::<Vec3>() / pos.len() as f32;
    world
        .triangles(h)
        .expect("triangles")
        .iter()
        .map(|t| {
            let [a, b, d] = t.map(|k| pos[k as usize] - c);
            a.dot(b.cross(d)) / 6.0
        })
        .sum()
}

/// Cubes of 0.3 and 0.5 m thrown face first at 30, 50 and 80 m/s into a 5 cm wall: the volume
/// floor holds each above 0.7 of its rest volume (before it, 4 of the 6 turned inside out, down to
/// -1.12, and stayed so: inside out, every spring can sit at its rest length), each is within 5 %
/// of its rest volume from 2 s on, and its energy never rises.
#[test]
fn a_cube_thrown_into_a_wall_is_never_crushed_inside_out() {
    let mut failures = Vec::new();
    for size in [0.3f32, 0.5] {
        for speed in [30.0f32, 50.0, 80.0] {
            let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
            world.add_trimesh(&wall(0.05)).expect("wall");
            let start = Vec3::new(-0.5 * size - 0.05, 1.5, 0.0);
            let cube = jelly(&mut world, size, start, Quat::IDENTITY, Vec3::X * speed);
            let (v0, e0) = (enclosed_volume(&world, cube), energy(&world, &[cube]));
            let (mut least, mut off, mut rise) = (f32::MAX, 0.0f32, f64::MIN);
            for step in 0..300 {
                world.step(1.0 / 60.0).expect("step");
                let v = enclosed_volume(&world, cube) / v0;
                least = least.min(v);
                if step >= 120 {
                    off = off.max((v - 1.0).abs());
                }
                rise = rise.max(energy(&world, &[cube]) - e0);
            }
            println!(
                "{size} m cube at {speed} m/s: volume down to {least:.3} of rest, within \
                 {off:.3} of it from 2 s to 5 s, energy rise {rise:.3} J of {e0:.1} J"
            );
            if least < 0.7 || off > 0.05 || rise > ENERGY_ROUNDING * e0 {
                failures.push((size, speed, least, off, rise));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "(size, speed, least volume, volume off, energy rise): {failures:?}"
    );
}

/// A game cube turned inside out by hand (mirrored about its centre: every spring at its rest
/// length, so its springs never turn it back), flying and lying on the ground: the shape guard
/// puts it back into its shape in the next step, it stays so, and its energy never rises.
#[test]
fn a_cube_turned_inside_out_turns_back() {
    // Flying for 0.5 s (it lands later), lying for 2 s.
    let lying = Vec3::new(0.0, 0.25 + SKIN + 0.005, 0.0);
    for (name, centre, velocity, steps) in [
        (
            "flying",
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(2.0, 1.0, 0.5),
            30,
        ),
        ("on the ground", lying, Vec3::ZERO, 120),
    ] {
        let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
        let cube = jelly(&mut world, 0.5, centre, Quat::IDENTITY, velocity);
        let v0 = enclosed_volume(&world, cube);
        for p in &mut world.mesh_mut(cube).expect("mesh").particles.pos {
            p.x = 2.0 * centre.x - p.x;
        }
        let e0 = energy(&world, &[cube]);
        assert!(
            enclosed_volume(&world, cube) < -0.99 * v0,
            "{name}: mirrored"
        );
        let (mut off, mut rise) = (0.0f32, f64::MIN);
        for step in 0..steps {
            world.step(1.0 / 60.0).expect("step");
            if step >= 1 {
                off = off.max((enclosed_volume(&world, cube) / v0 - 1.0).abs());
            }
            rise = rise.max(energy(&world, &[cube]) - e0);
        }
        println!("{name}: volume within {off:.4} of rest from the second step, energy rise {rise:.4} J of {e0:.1} J");
        assert!(off < 0.05, "{name}: volume {off} off its rest");
        assert!(rise <= ENERGY_ROUNDING * e0, "{name}: energy rose {rise} J");
    }
}

/// Four game cubes with 1 kg particles stacked (57 kg each on springs of 1500 N/m: a load the
/// lower ones cannot carry): the stack topples, but no cube collapses inside out and the energy
/// never rises (before the volume floor: +1257 %, the cubes merged into a blob).
#[test]
fn an_overloaded_stack_topples_without_gaining_energy() {
    let material = wobble::scene::JellyMaterialDesc {
        particle_mass: 1.0,
        ..Default::default()
    };
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let cubes: Vec<BodyHandle> = (0..4)
        .map(|k| {
            let centre = Vec3::new(
                0.0,
                0.255 + SKIN + k as f32 * (0.5 + 2.0 * SKIN + 0.01),
                0.0,
            );
            let desc = jelly_cube_desc(0.5, centre, Vec3::ZERO, 1500.0);
            wobble::game::add_jelly_with(&mut world, &desc, &material)
                .expect("jelly")
                .handle
        })
        .collect();
    let v0 = enclosed_volume(&world, cubes[0]);
    let e0 = energy(&world, &cubes);
    let (mut least, mut rise) = (f32::MAX, f64::MIN);
    for _ in 0..600 {
        world.step(1.0 / 60.0).expect("step");
        for &c in &cubes {
            least = least.min(enclosed_volume(&world, c) / v0);
        }
        rise = rise.max(energy(&world, &cubes) - e0);
    }
    println!(
        "overloaded stack: volume down to {least:.3} of rest, energy rise {rise:.2} J of {e0:.1} J"
    );
    assert!(least > 0.5, "a cube collapsed to {least} of its volume");
    assert!(
        rise <= ENERGY_ROUNDING * e0,
        "energy rose {rise} J of {e0} J"
    );
}

/// Winding number of a closed triangle surface around `x` (1 inside, 0 outside), from the solid
/// angles of its triangles: it holds for a crumpled, non-convex body too.
fn winding(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3) -> f32 {
    let mut total = 0.0f64;
    for t in triangles {
        let [a, b, c] = t.map(|k| (pos[k as usize] - x).as_dvec3());
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let det = a.dot(b.cross(c));
        let div = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
        total += 2.0 * det.atan2(div);
    }
    (total / (4.0 * std::f64::consts::PI)) as f32
}

/// Distance from `x` to the nearest triangle of a surface.
fn depth_inside(pos: &[Vec3], triangles: &[[u32; 3]], x: Vec3) -> f32 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| pos[k as usize]);
            (wobble::physics::world::closest_on_triangle(x, a, b, c).0 - x).length()
        })
        .fold(f32::MAX, f32::min)
}

/// How deep the deepest of `points` inside the surface is (0 when none is).
fn deepest_inside(pos: &[Vec3], triangles: &[[u32; 3]], points: &[Vec3]) -> f32 {
    points
        .iter()
        .filter(|&&x| winding(pos, triangles, x) > 0.5)
        .map(|&x| depth_inside(pos, triangles, x))
        .fold(0.0, f32::max)
}

/// Points along the twelve edges of an axis-aligned box, every centimetre.
fn box_edge_points(centre: Vec3, half: Vec3) -> Vec<Vec3> {
    let mut points = Vec::new();
    let corner = |i: u32| {
        centre
            + half
                * Vec3::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -1.0 } else { 1.0 },
                )
    };
    for i in 0..8u32 {
        for bit in [1u32, 2, 4] {
            if i & bit != 0 {
                continue;
            }
            let (a, b) = (corner(i), corner(i | bit));
            let n = ((b - a).length() / 0.01).ceil() as u32;
            points.extend((0..=n).map(|k| a + (b - a) * (k as f32 / n as f32)));
        }
    }
    points
}

/// What a cube dropped on a slab did: the deepest any slab edge point got inside the body's
/// surface (metres), particles that ended a step inside the slab, and the largest rise of total
/// energy over the start.
struct Drop {
    edge_inside: f32,
    in_slab: usize,
    energy_rise: f64,
    e0: f64,
    /// The body's volume at the end over its rest volume (a crushed or inverted body hides the
    /// slab from the winding test).
    end_volume: f32,
}

fn drop_on_slab(thickness: f32, turn: Quat, offset: f32) -> Drop {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let (slab_centre, half) = (
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(0.6, 0.5 * thickness, 0.6),
    );
    let slab = box_collider(&BoxDesc {
        centre: slab_centre.to_array(),
        half_extents: half.to_array(),
        yaw_degrees: 0.0,
        pitch_degrees: 0.0,
        color: [0.5; 3],
        casts_shadow: true,
    });
    world.add_trimesh(&slab).expect("slab");
    let start = Vec3::new(offset, 11.0, 0.1);
    let cube = jelly(&mut world, 0.5, start, turn, Vec3::ZERO);
    let edges = box_edge_points(slab_centre, half);
    let (e0, v0) = (energy(&world, &[cube]), enclosed_volume(&world, cube));
    let mut d = Drop {
        end_volume: 1.0,
        edge_inside: 0.0,
        in_slab: 0,
        energy_rise: f64::MIN,
        e0,
    };
    for _ in 0..180 {
        world.step(1.0 / 60.0).expect("step");
        let pos = &world.mesh(cube).expect("mesh").particles.pos;
        let tris = world.triangles(cube).expect("triangles");
        d.edge_inside = d.edge_inside.max(deepest_inside(pos, tris, &edges));
        let inside_slab = |p: &&Vec3| ((**p - slab_centre).abs() - half).max_element() < 0.0;
        d.in_slab = d.in_slab.max(pos.iter().filter(inside_slab).count());
        d.energy_rise = d.energy_rise.max(energy(&world, &[cube]) - e0);
    }
    d.end_volume = enclosed_volume(&world, cube) / v0;
    d
}

#[test]
fn a_tilted_cube_dropped_from_ten_metres_is_never_impaled_by_a_thin_slab() {
    let tilts = [
        ("45 deg", Quat::from_rotation_z(45f32.to_radians())),
        (
            "30/30 deg",
            Quat::from_rotation_x(30f32.to_radians()) * Quat::from_rotation_z(30f32.to_radians()),
        ),
    ];
    let mut failures = Vec::new();
    for thickness in [0.01f32, 0.04, 0.10] {
        for (name, turn) in tilts {
            // Onto the middle of the slab, and onto its edge (from 4 cm inside to 2 cm beyond
            // it: which particle lands first on the edge changes from one to the next).
            for offset in [0.0f32, 0.56, 0.58, 0.59, 0.6, 0.61, 0.62] {
                let d = drop_on_slab(thickness, turn, offset);
                println!(
                    "slab {thickness} m, tilt {name}, {offset} m off centre: slab edge at most \
                     {:.4} m inside the body, {} particles in the slab, energy rise {:.4} J of \
                     {:.1} J, volume at the end {:.3} of rest",
                    d.edge_inside, d.in_slab, d.energy_rise, d.e0, d.end_volume
                );
                // Within the 2 cm skin: the edge may dent the surface, never run through it;
                // and the body ends upright.
                if d.edge_inside > SKIN
                    || d.in_slab > 0
                    || d.energy_rise > ENERGY_ROUNDING * d.e0
                    || d.end_volume < 0.9
                {
                    failures.push((thickness, name, offset));
                }
            }
        }
    }
    assert!(failures.is_empty(), "failed: {failures:?}");
}

/// A 0.5 m cube dropped from 1 m onto the top edge of a 3 m high blade (a zero-thickness sheet
/// and a 1 cm wall), face first, edge along the blade, edge across it and turned 30/30 deg: the
/// blade's edge never ends a step deeper inside the body than its skin, the body ends upright
/// (above half its rest volume: one crushed flat or inside out hides the blade from the winding
/// test) and energy never rises. Where it stops: from 3 m the 1 cm wall, edge across, gains
/// 0.43 J of 191 J; from 30 m 7 of the 8 cases end crushed (0.35-0.39 of the rest volume) or
/// inside out on the blade, which runs through them, and nothing turns them back.
#[test]
fn a_cube_dropped_onto_a_blade_is_dented_no_deeper_than_its_skin() {
    const DROP: f32 = 1.0;
    let turns = [
        ("face first", Quat::IDENTITY),
        ("edge along", Quat::from_rotation_z(45f32.to_radians())),
        ("edge across", Quat::from_rotation_x(45f32.to_radians())),
        (
            "30/30 deg",
            Quat::from_rotation_x(30f32.to_radians()) * Quat::from_rotation_z(30f32.to_radians()),
        ),
    ];
    let mut failures = Vec::new();
    for thickness in [0.0f32, 0.01] {
        let blade: Vec<Vec3> = if thickness == 0.0 {
            (0..=300)
                .map(|k| Vec3::new(0.0, 3.0, -1.5 + 0.01 * k as f32))
                .collect()
        } else {
            box_edge_points(
                Vec3::new(0.5 * thickness, 1.5, 0.0),
                Vec3::new(0.5 * thickness, 1.5, 1.5),
            )
        };
        for (name, turn) in turns {
            let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
            world.add_trimesh(&wall(thickness)).expect("blade");
            let start = Vec3::new(0.5 * thickness + 0.02, 3.0 + DROP + 0.5, 0.1);
            let cube = jelly(&mut world, 0.5, start, turn, Vec3::ZERO);
            let e0 = energy(&world, &[cube]);
            let v0 = enclosed_volume(&world, cube);
            let (mut dent, mut rise, mut least) = (0.0f32, f64::MIN, f32::MAX);
            for _ in 0..300 {
                world.step(1.0 / 60.0).expect("step");
                let pos = &world.mesh(cube).expect("mesh").particles.pos;
                let tris = world.triangles(cube).expect("triangles");
                dent = dent.max(deepest_inside(pos, tris, &blade));
                rise = rise.max(energy(&world, &[cube]) - e0);
                least = least.min(enclosed_volume(&world, cube) / v0);
            }
            let end = enclosed_volume(&world, cube) / v0;
            println!(
                "blade {thickness} m, {name}: edge at most {dent:.4} m inside the body, energy rise \
                 {rise:.4} J of {e0:.1} J, volume down to {least:.3} of rest, {end:.3} at the end"
            );
            // A body crushed flat or inside out hides the blade from the winding test.
            if dent > SKIN || rise > ENERGY_ROUNDING * e0 || end < 0.5 {
                failures.push((thickness, name, dent));
            }
        }
    }
    assert!(failures.is_empty(), "failed: {failures:?}");
}

/// Five game cubes stacked on the ground: the stack settles, sways less than 1 cm at the top and
/// sleeps within 10 s, and its energy never rises.
#[test]
fn five_stacked_cubes_settle_and_sleep_within_ten_seconds() {
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let cubes: Vec<_> = (0..5)
        .map(|k| {
            // A centimetre apart, skins (2 cm each) included.
            let centre = Vec3::new(0.0, 0.28 + 0.55 * k as f32, 0.0);
            jelly(&mut world, 0.5, centre, Quat::IDENTITY, Vec3::ZERO)
        })
        .collect();
    let top = cubes[4];
    let centre = |w: &World| {
        let p = &w.mesh(top).expect("mesh").particles.pos;
        p.iter().copied().sum::<Vec3>() / p.len() as f32
    };
    let start = centre(&world);
    let e0 = energy(&world, &cubes);
    let (mut drift, mut rise, mut asleep_at) = (0.0f32, f64::MIN, None);
    for step in 1..=600 {
        world.step(1.0 / 60.0).expect("step");
        let c = centre(&world) - start;
        drift = drift.max(Vec3::new(c.x, 0.0, c.z).length());
        rise = rise.max(energy(&world, &cubes) - e0);
        let all = cubes.iter().all(|&h| world.is_asleep(h).expect("body"));
        if all && asleep_at.is_none() {
            asleep_at = Some(step as f32 / 60.0);
        }
    }
    println!(
        "five-stack: asleep at {asleep_at:?} s, top drifted {drift:.4} m sideways, energy rise \
         {rise:.4} J of {e0:.1} J"
    );
    let asleep = asleep_at.expect("the stack never slept in 10 s");
    assert!(asleep <= 10.0);
    assert!(drift < 0.01, "the top cube drifted {drift} m");
    // Once 0.47 J (0.23 %), while the bottom cube compressed under four others: the resting
    // contacts pushed out, after the spring solve, what it had let in.
    assert!(rise <= ENERGY_ROUNDING * e0.abs(), "energy rose {rise} J");
}

/// Stacks of 3 to 12 cubes, soft to stiff, landing at the default step: energy never rises above
/// the start. The resting contacts once pushed apart, after the spring solve, what it had let in,
/// and the next solve gave it back: up to 2.6 % for 8 cubes of k 5000 (and at 4 substeps 30 %).
#[test]
fn landing_stacks_never_gain_energy_at_the_default_step() {
    let mut worst = (f64::MIN, 0, 0.0);
    for stiffness in [500.0f32, 5000.0, 30000.0] {
        for n in [3usize, 8, 12] {
            let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
            let cubes: Vec<_> = (0..n)
                .map(|k| {
                    let centre = Vec3::new(0.0, 0.28 + 0.55 * k as f32, 0.0);
                    game_jelly(
                        &mut world,
                        0.5,
                        centre,
                        Quat::IDENTITY,
                        Vec3::ZERO,
                        stiffness,
                    )
                })
                .collect();
            let e0 = energy(&world, &cubes);
            let mut rise = f64::MIN;
            for _ in 0..240 {
                world.step(1.0 / 60.0).expect("step");
                rise = rise.max(energy(&world, &cubes) - e0);
            }
            let share = rise / e0.abs();
            if share > worst.0 {
                worst = (share, n, stiffness);
            }
        }
    }
    let (share, n, stiffness) = worst;
    println!(
        "landing stacks: largest rise {:.5} % of the start ({n} cubes, k {stiffness})",
        100.0 * share
    );
    assert!(
        share <= ENERGY_ROUNDING,
        "{n} cubes of k {stiffness}: energy rose {share} of the start"
    );
}

/// 200 game cubes dropped in layers into the pen: the heap's total energy never rises above the
/// start (kinetic, springs and height), where it once went from 8.5 kJ to 484 kJ at 5 s (and,
/// while drops could start with overlapping skins, rose 14.8 J in the first step).
#[test]
fn two_hundred_cubes_piling_in_a_pen_never_gain_energy() {
    use wobble::bench::pile::{inner_half_for, pen_config, Pen};
    let mut pen = Pen::new(200, pen_config(inner_half_for(200))).expect("pen");
    let cubes = pen.cubes.clone();
    let e0 = energy(&pen.world, &cubes);
    let (mut rise, mut fastest) = (f64::MIN, 0.0f32);
    for _ in 0..360 {
        pen.world.step(1.0 / 60.0).expect("step");
        rise = rise.max(energy(&pen.world, &cubes) - e0);
        for &h in &cubes {
            let v = &pen.world.mesh(h).expect("mesh").particles.vel;
            fastest = v.iter().fold(fastest, |m, v| m.max(v.length()));
        }
    }
    println!("200-cube pen, 6 s: energy rise {rise:.3} J of {e0:.1} J, fastest particle {fastest:.2} m/s");
    assert!(rise <= ENERGY_ROUNDING * e0.abs(), "energy rose {rise} J");
}
