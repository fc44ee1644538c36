//! `wobble replay`: plays a recorded input file natively, optionally writing the per-step trace,
//! and prints the game's state hash (the page's `wobble.replay(url)` gives the same).

use crate::game::{Replay, TraceRow};
use std::fmt::Write as _;
use std::time::Instant;

/// What a replay run measured.
pub struct ReplaySummary {
    /// The game's state hash at the end, as hex.
    pub hash: String,
    /// Steps played.
    pub steps: u64,
    /// Smallest camera clearance over the run, metres.
    pub min_clearance: f32,
    /// Longest run of consecutive steps in which a static collider hid the player.
    pub longest_hidden: u64,
    /// Physics (game step) milliseconds per step, mean.
    pub ms_per_step: f64,
}

/// Plays `input` (a replay file) in `scene` (or the replay's own scene), at most `steps` steps.
pub fn run(
    scene: Option<&str>,
    input: &str,
    steps: Option<u64>,
    trace: Option<&str>,
) -> Result<ReplaySummary, String> {
    let text = std::fs::read_to_string(input).map_err(|e| format!("{input}: cannot read: {e}"))?;
    let replay = Replay::parse(input, &text).map_err(|e| e.to_string())?;
    let scene = scene
        .map(str::to_owned)
        .or_else(|| replay.scene.clone())
        .ok_or_else(|| format!("{input}: names no scene; give --scene NAME"))?;
    let mut csv = String::new();
    let (mut min_clearance, mut hidden, mut longest_hidden) = (f32::INFINITY, 0u64, 0u64);
    let start = Instant::now();
    let app = crate::app::run_replay(&scene, &replay, steps, |step, game| {
        let Some(row) = game.trace_row() else { return };
        min_clearance = min_clearance.min(row.clearance);
        hidden = if row.sees_player { 0 } else { hidden + 1 };
        longest_hidden = longest_hidden.max(hidden);
        if trace.is_some() {
            let _ = writeln!(csv, "{}", row.csv(step));
        }
    })?;
    let elapsed = start.elapsed().as_secs_f64() * 1e3;
    if let Some(path) = trace {
        let text = format!("{}\n{csv}", TraceRow::CSV_HEADER);
        std::fs::write(path, text).map_err(|e| format!("{path}: cannot write: {e}"))?;
    }
    Ok(ReplaySummary {
        hash: format!("{:016x}", app.game().state_hash()),
        steps: app.steps(),
        min_clearance,
        longest_hidden,
        ms_per_step: elapsed / app.steps().max(1) as f64,
    })
}
