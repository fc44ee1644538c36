//! Stability map of the game default over cloth resolution, stiffness and particle mass: the
//! peer bench's hanging cloth (2 m square, pinned at two corners, shear 0.5 k, bend 0.1 k,
//! damping 0.05) for 3 s of 1/60 s frames. Prints a Markdown table.
//!
//! `cargo run --release --example resolution_sweep` (about a minute).

use std::time::Instant;

use glam::Vec3;
use wobble::physics::{build_cloth, ClothDesc, SpringKindParams, StepConfig, Stepper};

fn main() {
    println!("| n | k (N/m) | particle mass (kg) | result | mean stretch | max stretch | centre of mass y at 3 s | ms per frame |");
    println!("|---:|---:|---:|---|---:|---:|---:|---:|");
    for n in [32u32, 64, 128] {
        for k in [10.0f32, 1e4, 1e8] {
            for mass in [1e-5f32, 1.0 / (n * n) as f32, 10.0] {
                run(n, k, mass);
            }
        }
    }
}

fn run(n: u32, k: f32, mass: f32) {
    let spring = |k| SpringKindParams::new(k, 0.05);
    let desc = ClothDesc {
        width: n,
        height: n,
        spacing: 2.0 / (n - 1) as f32,
        origin: Vec3::new(-1.0, 2.0, -1.0),
        particle_mass: mass,
        stretch: spring(k),
        shear: spring(0.5 * k),
        bend: spring(0.1 * k),
        pinned: vec![(0, 0), (n - 1, 0)],
        ..ClothDesc::default()
    };
    let Ok(mut cloth) = build_cloth(&desc) else {
        println!("| {n} | {k:e} | {mass:e} | build failed | | | | |");
        return;
    };
    let Ok(mut stepper) = Stepper::new(StepConfig::game_default()) else {
        return;
    };
    let start = Instant::now();
    let mut result = String::from("stable");
    for frame in 0..180 {
        if let Err(e) = stepper.step(&mut cloth.mesh) {
            result = format!("diverged at frame {frame}: {e}");
            break;
        }
    }
    let ms = start.elapsed().as_secs_f64() * 1000.0 / 180.0;
    let (mean, max) = cloth.stretch();
    let m = &cloth.mesh;
    let com =
        m.particles.pos.iter().map(|p| f64::from(p.y)).sum::<f64>() / m.particles.len() as f64;
    println!(
        "| {n} | {k:e} | {mass:.2e} | {result} | {:.2} % | {:.1} % | {com:.3} | {ms:.2} |",
        100.0 * mean,
        100.0 * max
    );
}
