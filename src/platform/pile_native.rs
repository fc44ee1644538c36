//! `wobble pile`: the pen of jelly cubes stepped for a while, one line per sample (contacts,
//! pairs, cost, awake bodies, worst penetration), for profiling and `docs/collisions.md`.

use std::io::{self, Write};
use std::time::Instant;

use crate::bench::pile::{inner_half_for, pen_config, Pen};

/// Steps `cubes` cubes for `seconds` of simulated time at 1/60 s and prints a markdown table row
/// every `every` seconds (ms per step averaged over the interval, stats of its last step).
/// With `asleep`, every cube is then put to sleep and one more row (`asleep`) times `every`
/// seconds of the sleeping pile. A closed pipe (`| head`) ends the run quietly.
pub fn run(cubes: u32, seconds: f32, every: f32, asleep: bool) -> Result<(), String> {
    match table(cubes, seconds, every, asleep, &mut io::stdout().lock()) {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|e| e.to_string()),
    }
}

fn table(
    cubes: u32,
    seconds: f32,
    every: f32,
    asleep: bool,
    out: &mut impl Write,
) -> io::Result<()> {
    let mut pen = Pen::new(cubes, pen_config(inner_half_for(cubes))).map_err(io::Error::other)?;
    let dt = 1.0 / 60.0;
    let steps = (seconds / dt).round() as u32;
    let per = ((every / dt).round() as u32).max(1);
    writeln!(out, "| t s | candidates/step | contacts/substep | per particle | soft pairs/substep | ms per 1/60 s step | awake | worst in wall m | in wall | below ground m | outside | max contacts/particle |")?;
    writeln!(
        out,
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    )?;
    let (mut worst_wall, mut worst_ground) = (0.0f32, 0.0f32);
    let mut elapsed = 0.0;
    for s in 1..=steps {
        let start = Instant::now();
        pen.world.step(dt).map_err(io::Error::other)?;
        elapsed += start.elapsed().as_secs_f64();
        let p = pen.penetration();
        worst_wall = worst_wall.max(p.wall_depth);
        worst_ground = worst_ground.max(p.below_ground);
        // A row every `per` steps, and one for a shorter remainder at the end.
        let since = s % per;
        if since == 0 || s == steps {
            let n = if since == 0 { per } else { since };
            row(
                &pen,
                &format!("{:.2}", s as f32 * dt),
                elapsed / f64::from(n),
                out,
            )?;
            elapsed = 0.0;
        }
    }
    if asleep {
        for h in pen.cubes.clone() {
            pen.world.put_to_sleep(h).map_err(io::Error::other)?;
        }
        let start = Instant::now();
        for _ in 0..per {
            pen.world.step(dt).map_err(io::Error::other)?;
        }
        let seconds = start.elapsed().as_secs_f64() / f64::from(per);
        row(&pen, "asleep", seconds, out)?;
    }
    writeln!(
        out,
        "worst over the run: {worst_wall:.4} m inside a wall, {worst_ground:.4} m below ground"
    )?;
    Ok(())
}

/// One table row: the last step's stats and `seconds` per step.
fn row(pen: &Pen, t: &str, seconds: f64, out: &mut impl Write) -> io::Result<()> {
    let st = *pen.world.stats();
    let sub = u64::from(st.substeps.max(1));
    let particles: usize = pen
        .cubes
        .iter()
        .filter_map(|&h| pen.world.mesh(h).ok())
        .map(|m| m.particles.len())
        .sum();
    let p = pen.penetration();
    writeln!(
        out,
        "| {t} | {} | {} | {:.2} | {} | {} | {} | {:.4} | {} | {:.4} | {} | {} |",
        st.candidate_particles,
        st.contacts / sub,
        st.contacts as f64 / sub as f64 / particles.max(1) as f64,
        st.soft_soft_pairs / sub,
        milliseconds(seconds * 1000.0),
        st.bodies_awake,
        p.wall_depth,
        p.in_wall,
        p.below_ground,
        p.outside,
        st.max_contacts_per_particle,
    )
}

/// Two decimals, four below 0.1 ms (a sleeping pile steps in microseconds).
fn milliseconds(ms: f64) -> String {
    match ms < 0.1 {
        true => format!("{ms:.4}"),
        false => format!("{ms:.2}"),
    }
}
