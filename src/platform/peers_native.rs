//! Native runs of the peer bench's cases, timed like `web/bench/peers.mjs` times the wasm ones
//! (same problems, same metrics, JSON out) so the page can put native next to wasm.

use std::time::Instant;

use crate::bench::peers::{PeerCloth, PeerHeap, PeerSetting, PeerSphere};

/// One untimed run of `frames` frames of the peer cloth that records the centre height of every
/// frame, the end stretch and whether it exploded; then `runs` timed runs (ms per frame of each).
pub fn cloth(
    n: u32,
    k: f32,
    setting: PeerSetting,
    runs: u32,
    frames: u32,
) -> Result<String, String> {
    let make = || PeerCloth::new(n, k, setting).map_err(|e| e.to_string());
    let mut cloth = make()?;
    let mut heights = Vec::new();
    let mut exploded = false;
    for _ in 0..frames {
        exploded |= cloth.step().is_err();
        heights.push(cloth.centre_height());
    }
    let (mean, max) = cloth.stretch();
    let evaluations = cloth.spring_evaluations_per_frame();
    exploded |= !cloth.is_finite() || max > 1.0;
    let mut ms = Vec::new();
    for _ in 0..runs {
        let mut cloth = make()?;
        let start = Instant::now();
        for _ in 0..frames {
            // Failures were counted in the recorded run; the timed runs are identical.
            let _ = cloth.step();
        }
        ms.push(start.elapsed().as_secs_f64() * 1000.0 / f64::from(frames.max(1)));
    }
    Ok(serde_json::json!({
        "ms": ms, "mean": mean, "max": max, "exploded": exploded, "heights": heights,
        "evaluationsPerFrame": evaluations,
    })
    .to_string())
}

/// The self-collision heap the same way: one recorded run (closest far pair and top at the
/// end), then `runs` timed runs.
pub fn heap(runs: u32, frames: u32) -> Result<String, String> {
    let mut heap = PeerHeap::new()?;
    let mut failed = false;
    for _ in 0..frames {
        failed |= heap.step().is_err();
    }
    let ((closest, pressed), top) = (heap.far_pairs(), heap.top());
    let mut ms = Vec::new();
    for _ in 0..runs {
        let mut heap = PeerHeap::new()?;
        let start = Instant::now();
        for _ in 0..frames {
            let _ = heap.step();
        }
        ms.push(start.elapsed().as_secs_f64() * 1000.0 / f64::from(frames.max(1)));
    }
    Ok(serde_json::json!({
        "ms": ms, "closest": closest, "pressed": pressed, "top": top, "exploded": failed,
    })
    .to_string())
}

/// The dropped sphere the same way: one recorded run (end and smallest volume ratio, end height),
/// then `runs` timed runs.
pub fn sphere(runs: u32, frames: u32) -> Result<String, String> {
    let mut sphere = PeerSphere::new()?;
    let (mut min, mut failed) = (f32::MAX, false);
    for _ in 0..frames {
        failed |= sphere.step().is_err();
        min = min.min(sphere.volume_ratio());
    }
    let (end, height) = (sphere.volume_ratio(), sphere.centre_height());
    let mut ms = Vec::new();
    for _ in 0..runs {
        let mut sphere = PeerSphere::new()?;
        let start = Instant::now();
        for _ in 0..frames {
            let _ = sphere.step();
        }
        ms.push(start.elapsed().as_secs_f64() * 1000.0 / f64::from(frames.max(1)));
    }
    Ok(serde_json::json!({
        "ms": ms, "volumeEnd": end, "volumeMin": min, "heightEnd": height, "exploded": failed,
    })
    .to_string())
}
