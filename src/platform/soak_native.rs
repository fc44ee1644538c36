//! `wobble soak`: built-in scenes soaked on all cores, one markdown row per scene.

use super::live_bytes::LiveBytes;
use crate::app::soak::{soak, SoakReport};
use std::time::Instant;

/// Memory may grow this much after the first ten simulated seconds (scratch that peaks late).
pub const MEMORY_SLACK_BYTES: isize = 64 << 10;

struct Row {
    report: SoakReport,
    wall_s: f64,
    warm_bytes: isize,
    most_bytes: isize,
}

fn soak_one(scene: &str, seconds: f64) -> Result<Row, String> {
    let start = Instant::now();
    let (mut warm, mut most) = (None, 0);
    let report = soak(scene, seconds, |s| {
        if s.time >= 10.0_f64.min(seconds) {
            let now = LiveBytes::thread_live();
            warm.get_or_insert(now);
            most = most.max(now);
        }
    })?;
    let warm_bytes = warm.unwrap_or(0);
    Ok(Row {
        report,
        wall_s: start.elapsed().as_secs_f64(),
        warm_bytes,
        most_bytes: most.max(warm_bytes),
    })
}

/// Soaks `scenes` for `seconds` each; prints the table and fails if any scene failed a check.
pub fn run(scenes: &[String], seconds: f64) -> Result<(), String> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 86_400.0) {
        return Err(format!("soak: --seconds {seconds} must be in (0, 86400]"));
    }
    // Every scene must load before an hour is spent on the first.
    for scene in scenes {
        crate::scene::load_scene(scene).map_err(|e| format!("soak: {e}"))?;
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut rows: Vec<Option<Result<Row, String>>> = (0..scenes.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    (t..scenes.len())
                        .step_by(threads)
                        .map(|i| (i, soak_one(&scenes[i], seconds)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (i, row) in h.join().unwrap_or_default() {
                rows[i] = Some(row);
            }
        }
    });
    println!(
        "| scene | bodies | simulated s | steps | wall s | energy start -> max -> end, J | bound, J \
         | lowest point over the ground, m | lost | live bytes at 10 s -> most after | result |"
    );
    println!("|---|---:|---:|---:|---:|---|---:|---:|---:|---|---|");
    let mut failures = Vec::new();
    for (scene, row) in scenes.iter().zip(rows) {
        let row = match row {
            Some(Ok(row)) => row,
            Some(Err(e)) => {
                failures.push(e.clone());
                println!("| {scene} | | | | | | | | | | {e} |");
                continue;
            }
            None => {
                failures.push(format!("{scene}: its soak thread panicked"));
                continue;
            }
        };
        let r = &row.report;
        let mut problems = r.problems();
        if row.most_bytes - row.warm_bytes > MEMORY_SLACK_BYTES {
            problems.push(format!(
                "memory grew by {} bytes",
                row.most_bytes - row.warm_bytes
            ));
        }
        let result = match problems.is_empty() {
            true => "ok".to_owned(),
            false => problems.join("; "),
        };
        println!(
            "| {scene} | {} | {seconds} | {} | {:.1} | {:.1} -> {:.1} -> {:.1} | {:.1} | {:.4} | {} | {} -> {} | {result} |",
            r.bodies,
            r.steps,
            row.wall_s,
            r.initial_energy,
            r.max_energy,
            r.final_energy,
            r.energy_bound(),
            r.clearance,
            r.lost,
            row.warm_bytes,
            row.most_bytes,
        );
        if !problems.is_empty() {
            failures.push(format!("{scene}: {result}"));
        }
    }
    match failures.is_empty() {
        true => Ok(()),
        false => Err(failures.join("\n")),
    }
}
