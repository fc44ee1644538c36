//! A heap of jelly sleeps, and a ball dropped into the sleeping heap wakes the cubes near where
//! it lands, not the heap. The pen holds 72 of the game's cubes in two layers (the 200-cube pen
//! of `wobble pile` takes about 20 s to sleep; docs/collisions.md has its numbers).

use glam::Vec3;
use wobble::bench::pile::{inner_half_for, pen_config, Pen};
use wobble::physics::world::{Material, SphereDesc};

const DT: f32 = 1.0 / 60.0;

fn centre(pen: &Pen, k: usize) -> Vec3 {
    let p = &pen.world.mesh(pen.cubes[k]).expect("mesh").particles.pos;
    p.iter().copied().sum::<Vec3>() / p.len() as f32
}

#[test]
fn a_two_layer_heap_sleeps_and_a_dropped_ball_wakes_only_its_neighbourhood() {
    let cubes = 72;
    let mut pen = Pen::new(cubes, pen_config(inner_half_for(cubes))).expect("pen");
    for _ in 0..600 {
        pen.world.step(DT).expect("step");
    }
    let awake = |pen: &Pen| -> Vec<usize> {
        (0..pen.cubes.len())
            .filter(|&k| !pen.world.is_asleep(pen.cubes[k]).expect("cube"))
            .collect()
    };
    let still = awake(&pen).len();
    println!("10 s: {still} of {cubes} cubes awake");
    // Measured 0 (9 once; the last ones creep at about 2 cm/s where cubes lean on the walls).
    assert!(
        still * 5 <= cubes as usize,
        "{still} of {cubes} still awake at 10 s"
    );

    for &h in &pen.cubes {
        pen.world.put_to_sleep(h).expect("cube");
    }
    let start = Vec3::new(0.4, 2.5, 0.2);
    let ball = pen
        .world
        .add_sphere(&SphereDesc {
            position: start,
            velocity: Vec3::new(0.0, -4.0, 0.0),
            radius: 0.2,
            mass: 1.0,
            material: Material {
                restitution: 0.3,
                friction: 0.5,
            },
        })
        .expect("ball");
    let mut path = Vec::new();
    let mut woken = vec![false; pen.cubes.len()];
    for _ in 0..90 {
        pen.world.step(DT).expect("step");
        path.push(pen.world.position_velocity(ball).expect("ball").0);
        for k in awake(&pen) {
            woken[k] = true;
        }
    }
    let distance = |k: usize| {
        let c = centre(&pen, k);
        path.iter()
            .map(|p| (*p - c).length())
            .fold(f32::MAX, f32::min)
    };
    let woken: Vec<usize> = (0..woken.len()).filter(|&k| woken[k]).collect();
    // A cube touches the ball when its centre comes within half its diagonal plus the radius.
    let touched = woken.iter().filter(|&&k| distance(k) < 0.65).count();
    let farthest = woken.iter().map(|&k| distance(k)).fold(0.0f32, f32::max);
    println!(
        "ball: woke {} of {cubes} cubes, {touched} of them touched by it, farthest {farthest:.2} m \
         from its path",
        woken.len()
    );
    assert!(touched >= 1, "the ball woke none of the cubes it hit");
    // Those it hits push their neighbours, which wake; the rest of the heap sleeps on. Measured
    // 13 cubes, 1.23 m away at most (11 before the ball kept the contact pushes as velocity and
    // so bounced off the heap instead of sinking into it); 21 (1.6 m) while waking read the
    // particles' mean velocity, which a cube wobbling in place (or just woken) has, instead of
    // its sustained motion.
    assert!(farthest <= 1.6, "a cube {farthest} m from the ball woke");
    assert!(
        woken.len() * 5 <= cubes as usize,
        "{} cubes woke",
        woken.len()
    );
}
