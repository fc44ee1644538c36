//! Stability map of the game default over cloth resolution, stiffness and particle mass: the
//! peer bench's hanging cloth (2 m square, pinned at two corners, shear 0.5 k, bend 0.1 k,
//! damping 0.05) for 3 s of 1/60 s frames; then soft spheres from 267 to 1987 particles with a
//! light, default and heavy centre, kicked without gravity for 10 s. Prints Markdown tables.
//!
//! `cargo run --release --example resolution_sweep` (about two minutes).

use std::time::Instant;

use glam::Vec3;
use wobble::bench::peers::peer_cloth_desc;
use wobble::physics::{
    build_cloth, build_soft_body, Environment, SoftBodyDesc, StepConfig, Stepper,
};
use wobble::scene::shapes::uv_sphere;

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
    println!();
    println!("| sphere | particles | centre degree | centre mass (kg) | result | largest energy / start | energy at 10 s / start | ms per frame |");
    println!("|---|---:|---:|---:|---|---:|---:|---:|");
    for segments in [24u32, 40, 64] {
        for centre in [0.001f32, 0.1, 10.0] {
            sphere(segments, centre);
        }
    }
}

/// A UV sphere soft body (default springs, 0.1 kg surface particles, radius 0.5 m) given a random
/// 0.1 m/s kick with no gravity or drag: its energy may only fall.
fn sphere(segments: u32, centre_mass: f32) {
    let shape = uv_sphere(segments, segments / 2);
    let desc = SoftBodyDesc {
        centre_mass,
        scale: 0.5,
        ..SoftBodyDesc::default()
    };
    let Ok(body) = build_soft_body(&shape.positions, &shape.indices, &desc) else {
        println!("| {segments}x{} | build failed | | | | | | |", segments / 2);
        return;
    };
    let mut mesh = body.mesh;
    let mut rng = 0x9e37_79b9_u32;
    for v in &mut mesh.particles.vel {
        let mut r = || {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            (rng % 2001) as f32 / 1000.0 - 1.0
        };
        *v = Vec3::new(r(), r(), r()) * 0.1;
    }
    let env = Environment {
        gravity: Vec3::ZERO,
        air_drag: 0.0,
    };
    let Ok(mut stepper) = Stepper::new(StepConfig {
        environment: env,
        ..StepConfig::game_default()
    }) else {
        return;
    };
    let e0 = mesh.energy(&env);
    let (mut worst, mut result) = (1.0f64, String::from("stable"));
    let start = Instant::now();
    for frame in 0..600 {
        if let Err(e) = stepper.step(&mut mesh) {
            result = format!("diverged at frame {frame}: {e}");
            break;
        }
        worst = worst.max(mesh.energy(&env) / e0);
    }
    let ms = start.elapsed().as_secs_f64() * 1000.0 / 600.0;
    let n = mesh.particles.len();
    println!(
        "| {segments}x{} | {n} | {} | {centre_mass} | {result} | {worst:.4} | {:.4} | {ms:.2} |",
        segments / 2,
        n - 1,
        mesh.energy(&env) / e0
    );
}

fn run(n: u32, k: f32, mass: f32) {
    let desc = peer_cloth_desc(n, k, mass);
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
