//! Piles of jelly: 200 of the game's cubes dropped into a pen of 20 cm walls heap up with a
//! bounded number of contacts per particle, and no particle ends a step inside a wall or below
//! the ground by more than 1 cm (the contact skin is 2 cm on top of that).

use wobble::bench::pile::{inner_half_for, pen_config, Pen};

#[test]
fn two_hundred_game_cubes_heap_in_the_pen_with_bounded_contacts_and_walls_that_hold() {
    let cubes = 200;
    let mut pen = Pen::new(cubes, pen_config(inner_half_for(cubes))).expect("pen");
    let particles: usize = pen
        .cubes
        .iter()
        .map(|&h| pen.world.mesh(h).expect("mesh").particles.len())
        .sum();
    // Welded: 56 surface particles and the centre per cube, not the split faces' 98.
    assert_eq!(particles, 57 * cubes as usize);
    let (mut wall, mut ground, mut most, mut outside) = (0.0f32, 0.0f32, 0u32, 0u32);
    let mut peak_contacts = 0u64;
    for _ in 0..180 {
        pen.world.step(1.0 / 60.0).expect("step");
        let p = pen.penetration();
        wall = wall.max(p.wall_depth);
        ground = ground.max(p.below_ground);
        outside = outside.max(p.outside);
        let s = pen.world.stats();
        most = most.max(s.max_contacts_per_particle);
        peak_contacts = peak_contacts.max(s.contacts / u64::from(s.substeps));
    }
    println!(
        "3 s: deepest {wall} m in a wall, {ground} m below ground, {outside} outside, \
         at most {most} contacts per particle, peak {peak_contacts} contacts per substep"
    );
    // One contact per particle per static collider and per neighbouring body: a particle in a
    // corner of the heap touches the ground, a wall and a few cubes.
    assert!(most <= 6, "{most} contacts on one particle");
    assert!(
        peak_contacts <= 2 * particles as u64,
        "{peak_contacts} contacts for {particles} particles"
    );
    assert!(wall <= 0.01, "a particle {wall} m inside a wall");
    assert!(ground <= 0.01, "a particle {ground} m below the ground");
    assert_eq!(outside, 0, "particles left the pen");
}

/// A tower of five game cubes thrown sideways at 3 m/s against walls of 20 cm and of 2 cm: the
/// tower's weight and momentum press it into the wall, and no particle gets more than 1 cm in.
#[test]
fn a_five_cube_tower_thrown_against_a_wall_stays_out_of_it() {
    use glam::Vec3;
    use wobble::game::{add_jelly, box_collider};
    use wobble::physics::world::{Material, PlaneDesc, World, WorldConfig};
    use wobble::scene::{BoxDesc, JellyDesc, JellyShape, NormalMode};
    for thickness in [0.2f32, 0.02] {
        let mut world = World::new(WorldConfig::default()).expect("world");
        world
            .add_plane(&PlaneDesc {
                normal: Vec3::Y,
                offset: 0.0,
                material: Material::DEFAULT,
            })
            .expect("ground");
        let wall = BoxDesc {
            centre: [0.6 + 0.5 * thickness, 2.0, 0.0],
            half_extents: [0.5 * thickness, 2.0, 2.0],
            yaw_degrees: 0.0,
            pitch_degrees: 0.0,
            color: [0.5; 3],
            casts_shadow: true,
        };
        world.add_trimesh(&box_collider(&wall)).expect("wall");
        let cubes: Vec<_> = (0..5)
            .map(|k| {
                let desc = JellyDesc {
                    shape: Some(JellyShape::Cube),
                    mesh: None,
                    node: None,
                    open: false,
                    centre: [0.0, 0.27 + 0.54 * k as f32, 0.0],
                    size: 0.5,
                    color: [0.5; 3],
                    normals: NormalMode::Face,
                    crease_degrees: 60.0,
                    stiffness: 1500.0,
                    velocity: [3.0, 0.0, 0.0],
                };
                add_jelly(&mut world, &desc).expect("cube").handle
            })
            .collect();
        let face = 0.6;
        let mut deepest = f32::MIN;
        for _ in 0..180 {
            world.step(1.0 / 60.0).expect("step");
            for &h in &cubes {
                for p in &world.mesh(h).expect("mesh").particles.pos {
                    deepest = deepest.max(p.x - face);
                }
            }
        }
        println!("{thickness} m wall: deepest particle {deepest} m past its face");
        assert!(
            deepest <= 0.01,
            "{thickness} m wall: a particle {deepest} m inside"
        );
    }
}

/// The 200-cube heap settles and sleeps within 10 s of simulated time, staying out of the walls
/// and the ground. A sleeper's stale start positions once fed friction a phantom slide every
/// substep, walking its awake neighbours, and 53-70 of the 200 were still awake at 10 s.
#[test]
fn two_hundred_cubes_heap_and_sleep_within_ten_seconds() {
    let cubes = 200;
    let mut pen = Pen::new(cubes, pen_config(inner_half_for(cubes))).expect("pen");
    let mut asleep_at = None;
    for step in 1..=600 {
        pen.world.step(1.0 / 60.0).expect("step");
        if pen.world.stats().bodies_awake == 0 {
            asleep_at = Some(step as f32 / 60.0);
            break;
        }
    }
    let awake = pen.world.stats().bodies_awake;
    let depth = pen.penetration();
    println!(
        "200 cubes: all asleep at {asleep_at:?} s ({awake} awake at the end), deepest in a wall {:.4} m, below ground {:.4} m",
        depth.wall_depth, depth.below_ground
    );
    assert!(
        asleep_at.is_some(),
        "{awake} of {cubes} still awake at 10 s"
    );
    assert!(depth.wall_depth <= 0.01 && depth.below_ground <= 0.01 && depth.outside == 0);
}
