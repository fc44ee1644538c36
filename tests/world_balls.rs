//! Rigid balls on the game's jelly cubes: a ball narrower than the particle spacing rests on the
//! faces instead of sinking between the particles, thrown and heavy balls never add energy, and
//! balls placed overlapping one another separate without flying apart, and a ball placed inside a
//! jelly is not flung out.

mod common;

use common::world::{jelly_cube_desc, world_with_ground};
use glam::Vec3;
use wobble::physics::world::{BodyHandle, Material, SphereDesc, World, WorldConfig};

const DT: f32 = 1.0 / 60.0;

/// Energy may rise by this fraction of the start from f32 rounding alone.
const ENERGY_ROUNDING: f64 = 1e-5;

/// The game's skin: the cube's centre is half its size plus this above the ground.
const LIFT: f32 = 0.021;

/// Balls of `radius` and `mass` above a game jelly cube of side `size` and `stiffness` resting on
/// the ground: one over the middle of its top face, or four spread over it, `gap` above the
/// face and moving at `velocity`.
struct Drop {
    size: f32,
    stiffness: f32,
    balls: usize,
    radius: f32,
    mass: f32,
    gap: f32,
    velocity: Vec3,
}

impl Drop {
    fn resting(size: f32, stiffness: f32, balls: usize, radius: f32, mass: f32) -> Self {
        Drop {
            size,
            stiffness,
            balls,
            radius,
            mass,
            gap: 0.06,
            velocity: Vec3::ZERO,
        }
    }

    /// The game's thrown ball (2 kg, 0.15 m, 14 m/s), thrown down and a little sideways.
    fn thrown(size: f32, stiffness: f32, balls: usize) -> Self {
        Drop {
            size,
            stiffness,
            balls,
            radius: 0.15,
            mass: 2.0,
            gap: 0.3,
            velocity: Vec3::new(0.3, -1.0, 0.2).normalize() * 14.0,
        }
    }

    fn top(&self) -> f32 {
        self.size + LIFT
    }

    fn world(&self, spread: f32) -> (World, Vec<BodyHandle>) {
        let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
        let centre = Vec3::new(0.0, 0.5 * self.size + LIFT, 0.0);
        let desc = jelly_cube_desc(self.size, centre, Vec3::ZERO, self.stiffness);
        wobble::game::add_jelly(&mut world, &desc).expect("jelly");
        let spots = if self.balls == 1 {
            vec![Vec3::ZERO]
        } else {
            let s = spread;
            vec![
                Vec3::new(-s, 0.0, -s),
                Vec3::new(s, 0.0, -s),
                Vec3::new(-s, 0.0, s),
                Vec3::new(s, 0.0, s),
            ]
        };
        let y = self.top() + self.gap + self.radius;
        let balls = spots
            .into_iter()
            .map(|s| {
                world
                    .add_sphere(&SphereDesc {
                        position: s + Vec3::Y * y,
                        velocity: self.velocity,
                        radius: self.radius,
                        mass: self.mass,
                        material: Material::DEFAULT,
                    })
                    .expect("ball")
            })
            .collect();
        (world, balls)
    }

    /// Most energy over 6 s relative to the start, and the lowest ball's bottom at the end.
    fn run(&self) -> (f64, f32) {
        // Four balls spread apart (a third of the cube's side, at least touching distance).
        let (world, balls) = self.world((0.3 * self.size).max(1.05 * self.radius));
        run(world, &balls, self.radius, 360)
    }

    fn assert_no_gain(&self, gain: f64) {
        assert!(
            gain <= ENERGY_ROUNDING,
            "{}: the energy rose by {:.3} %",
            self.name(),
            100.0 * gain
        );
    }

    fn name(&self) -> String {
        format!(
            "{} ball(s) of {} kg, {} m at {:.0} m/s on a {} m, {} N/m cube",
            self.balls,
            self.mass,
            self.radius,
            self.velocity.length(),
            self.size,
            self.stiffness
        )
    }
}

/// Steps `world`; the most energy relative to the start and the lowest ball bottom at the end.
fn run(mut world: World, balls: &[BodyHandle], radius: f32, steps: u32) -> (f64, f32) {
    let start = world.energy();
    let mut most = start;
    for _ in 0..steps {
        world.step(DT).expect("step");
        most = most.max(world.energy());
    }
    let lowest = balls
        .iter()
        .map(|&b| world.position_velocity(b).expect("ball").0.y - radius)
        .fold(f32::MAX, f32::min);
    ((most - start) / start.abs(), lowest)
}

#[test]
fn a_ball_narrower_than_the_particle_spacing_rests_on_a_big_jelly() {
    // A 1 m cube's particles are 0.33 m apart, a 2 m cube's 0.67 m: a 0.2 m ball met only the
    // particles and sank half-way in (four of them to the ground); it rests on the faces now.
    for (size, stiffness, balls) in [
        (1.0, 300.0, 1),
        (1.0, 1500.0, 1),
        (2.0, 300.0, 1),
        (2.0, 1500.0, 1),
        (2.0, 300.0, 4),
        (2.0, 1500.0, 4),
    ] {
        let drop = Drop::resting(size, stiffness, balls, 0.1, 1.0);
        let (gain, bottom) = drop.run();
        assert!(
            bottom > drop.top() - 0.1,
            "{}: a ball's bottom sank to {bottom:.3} m, the top face is at {:.3} m",
            drop.name(),
            drop.top()
        );
        drop.assert_no_gain(gain);
    }
}

#[test]
fn thrown_and_heavy_balls_never_gain_energy_on_game_jellies() {
    // The face contact is one-sided: where the surface folds under a fast ball, the nearest
    // face can turn away from it, and pushing the ball "out" of its back drove it into the
    // body (the game's throw onto a 0.5 m cube +124 %, four onto a 2 m cube +718 %).
    let mut drops = vec![];
    for size in [0.5, 1.0, 2.0] {
        for stiffness in [300.0, 1500.0] {
            drops.push(Drop::thrown(size, stiffness, 1));
            drops.push(Drop::thrown(size, stiffness, 4));
        }
    }
    // 20 kg balls crush the 0.5 m cubes and rest on the 2 m one. (Four 20 kg balls of 0.25 m
    // on a 0.5 m, 1500 N/m cube peak 0.15 % above the start: the solve's lag at a heavy load,
    // as in tests/world_resting.rs.)
    drops.push(Drop::resting(0.5, 300.0, 1, 0.1, 20.0));
    drops.push(Drop::resting(0.5, 1500.0, 4, 0.1, 20.0));
    drops.push(Drop::resting(2.0, 1500.0, 1, 0.25, 20.0));
    for drop in drops {
        let (gain, _) = drop.run();
        drop.assert_no_gain(gain);
    }
}

#[test]
fn balls_placed_overlapping_separate_without_flying_apart() {
    // Four 0.25 m balls 0.21 m apart over a jelly: the pushes that separate them counted as
    // velocity, as they must for particles, and they flew apart at 16 m/s (+893 %).
    let drop = Drop::resting(0.5, 1500.0, 4, 0.25, 1.0);
    let (world, balls) = drop.world(0.105);
    let (gain, _) = run(world, &balls, drop.radius, 360);
    assert!(
        gain <= ENERGY_ROUNDING,
        "overlapping balls: the energy rose by {:.3} %",
        100.0 * gain
    );
    let (mut world, balls) = drop.world(0.105);
    for _ in 0..30 {
        world.step(DT).expect("step");
    }
    let at: Vec<Vec3> = balls
        .iter()
        .map(|&b| world.position_velocity(b).expect("ball").0)
        .collect();
    for (i, a) in at.iter().enumerate() {
        for b in &at[i + 1..] {
            let apart = (*a - *b).length();
            assert!(
                apart > 2.0 * drop.radius - 0.01,
                "balls still overlap after 0.5 s: centres {apart:.3} m apart"
            );
        }
    }
}

#[test]
fn a_ball_placed_inside_a_jelly_is_not_flung_out() {
    // The game's ball (2 kg, 0.15 m) placed with its centre inside a 0.5 m cube, through the API.
    // Pushed out at once inside the spring solve, where a push is velocity, it left at 3 m/s and
    // the energy rose by 150 %; the old overlap now goes at `depenetration_speed`. What is left
    // is the jelly's springs making room for the ball, which stays embedded near the top
    // (+23 %): an overlap placed by hand has no energy-free way out.
    let drop = Drop {
        gap: -0.32,
        ..Drop::thrown(0.5, 1500.0, 1)
    };
    let drop = Drop {
        velocity: Vec3::ZERO,
        ..drop
    };
    let (mut world, balls) = drop.world(0.0);
    let start = world.energy();
    let (mut most, mut fastest) = (start, 0.0f32);
    for _ in 0..180 {
        world.step(DT).expect("step");
        most = most.max(world.energy());
        fastest = fastest.max(world.position_velocity(balls[0]).expect("ball").1.length());
    }
    let limit = world.config().depenetration_speed;
    assert!(
        fastest < 2.0 * limit,
        "the ball left the jelly at {fastest:.2} m/s (pushed out at {limit} m/s)"
    );
    let gain = (most - start) / start;
    assert!(gain < 0.3, "the energy rose by {:.1} %", 100.0 * gain);
}

#[test]
fn a_depenetration_speed_that_is_not_positive_is_refused() {
    for bad in [0.0, -1.0, f32::NAN] {
        let config = WorldConfig {
            depenetration_speed: bad,
            ..WorldConfig::default()
        };
        let Err(err) = World::new(config) else {
            panic!("depenetration_speed {bad} accepted");
        };
        let err = err.to_string();
        assert!(err.contains("depenetration_speed"), "{bad}: {err}");
    }
    let config = WorldConfig {
        depenetration_speed: f32::INFINITY,
        ..WorldConfig::default()
    };
    assert!(World::new(config).is_ok(), "infinity (no limit) refused");
}

#[test]
fn a_jelly_placed_with_its_skin_in_another_separates_without_a_jump() {
    // Two game cubes of 0.5 m, the upper one's bottom face on the lower one's top (their 2 cm
    // skins overlap by 4 cm): pushed apart at once, the energy rose by 44 %; eased apart, by 9 %
    // (the springs making room). Deeper overlaps still gain far more (see the README).
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    for (x, y) in [(0.0, 0.5 * 0.5 + LIFT), (0.05, 0.771)] {
        let desc = jelly_cube_desc(0.5, Vec3::new(x, y, 0.0), Vec3::ZERO, 1500.0);
        wobble::game::add_jelly(&mut world, &desc).expect("jelly");
    }
    let (gain, _) = run(world, &[], 0.0, 180);
    assert!(gain < 0.15, "the energy rose by {:.1} %", 100.0 * gain);
}

#[test]
fn a_big_ball_placed_inside_a_jelly_never_jumps() {
    // A 10 kg ball of 0.3 m placed at the centre of a 0.6 m cube, 6 s. Once the jelly slept, the
    // ball was alone awake, its overlaps went to the resting pass, and that pushed them all out
    // at once: the ball moved 0.38 m in one step and the energy rose by 96 %.
    let mut world = world_with_ground(WorldConfig::default(), Material::DEFAULT);
    let centre = Vec3::new(0.0, 0.3 + LIFT, 0.0);
    let desc = jelly_cube_desc(0.6, centre, Vec3::ZERO, 1500.0);
    wobble::game::add_jelly(&mut world, &desc).expect("jelly");
    let ball = SphereDesc {
        // A little off the middle, as a hand places it.
        position: centre + Vec3::new(0.03, 0.0, 0.02),
        velocity: Vec3::ZERO,
        radius: 0.3,
        mass: 10.0,
        material: Material::DEFAULT,
    };
    let balls = [world.add_sphere(&ball).expect("ball")];
    let start = world.energy();
    let (mut most, mut jump) = (start, 0.0f32);
    let mut last = world.position_velocity(balls[0]).expect("ball").0;
    for _ in 0..360 {
        world.step(DT).expect("step");
        most = most.max(world.energy());
        let at = world.position_velocity(balls[0]).expect("ball").0;
        jump = jump.max((at - last).length());
        last = at;
    }
    assert!(jump < 0.05, "the ball moved {jump:.3} m in one step");
    let gain = (most - start) / start;
    assert!(gain < 0.2, "the energy rose by {:.1} %", 100.0 * gain);
}
