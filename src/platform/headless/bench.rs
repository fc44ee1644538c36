//! `wobble render-bench`: GPU time per pass (timestamp queries) and wall time per frame for the
//! test scenes in both shadow modes, with the geometry each frame draws.

use super::{Headless, CAPTURE_FORMAT};
use crate::app::{App, LoopConfig};
use crate::extract::ExtractedFrame;
use crate::render::{RenderError, ShadowMode};
use crate::scene::load_scene;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::time::Instant;

/// Scenes timed when none are named.
pub const BENCH_SCENES: &[&str] = &[
    "basic",
    "shadow-box",
    "two-lights",
    "inside-shadow",
    "jelly",
    "normals",
    "level",
];

/// What to time.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Scene names or files.
    pub scenes: Vec<String>,
    /// Timed frames per scene and mode (after 3 warm-up frames).
    pub frames: u32,
    /// Output size.
    pub size: (u32, u32),
    /// Fixed steps run before timing (bodies have landed and deformed).
    pub steps: u32,
    /// Samples per pixel, 4 or 1.
    pub samples: u32,
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(0.0)
}

/// Surface triangles, shadow-volume cap triangles and edge quads of one frame's casters.
fn geometry(headless: &Headless, frame: &ExtractedFrame) -> (usize, usize, usize) {
    let (mut tris, mut caps, mut quads) = (0, 0, 0);
    for i in &frame.instances {
        let (t, c, q) = headless.renderer.mesh_sizes(i.mesh);
        tris += t;
        if i.casts_shadow {
            (caps, quads) = (caps + c, quads + q);
        }
    }
    tris += frame
        .deformables
        .iter()
        .map(|d| d.triangles.len())
        .sum::<usize>();
    if let Some(t) = &frame.terrain {
        tris += 2 * (t.grid.samples as usize - 1).pow(2);
    }
    for (c, q) in headless.renderer.deform_volume_sizes() {
        (caps, quads) = (caps + c, quads + q);
    }
    (tris, caps, quads)
}

/// Times every scene in both modes; returns a markdown report.
pub fn render_bench(options: &BenchOptions) -> Result<String, String> {
    let err = |e: RenderError| e.to_string();
    let mut out = String::new();
    if options.frames == 0 {
        return Err("render-bench: --frames must be at least 1".into());
    }
    let mut headless = Headless::with_samples(options.samples).map_err(err)?;
    let timed = headless
        .renderer
        .enable_pass_timing(&headless.ctx.device, &headless.ctx.queue);
    let (w, h) = options.size;
    let _ = writeln!(
        out,
        "Adapter: {} on {}; {w}x{h}, {}x MSAA; median of {} frames after {} steps. GPU ms per pass{}.\n",
        headless.ctx.adapter_name(),
        headless.ctx.backend_name(),
        headless.renderer.samples(),
        options.frames,
        options.steps,
        if timed {
            ""
        } else {
            " unavailable (no TIMESTAMP_QUERY)"
        }
    );
    out.push_str("| scene | shadows | triangles | skinned corners (characters) | volume caps | volume quads | lit screens | ambient | shadow maps | lights | overlay + resolve | tonemap | GPU total | wall per frame |\n");
    out.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let target = headless
        .ctx
        .device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("bench target"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: CAPTURE_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    for name in &options.scenes {
        let scene = load_scene(name).map_err(|e| e.to_string())?;
        let mut app = App::new(scene, LoopConfig::default()).map_err(|e| e.to_string())?;
        app.step(options.steps);
        let mut frame = ExtractedFrame::default();
        app.extract(w as f32 / h as f32, &mut frame);
        for mode in [ShadowMode::Volumes, ShadowMode::Maps] {
            headless.renderer.set_shadow_mode(mode);
            let mut passes: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
            let mut walls = Vec::new();
            for i in 0..options.frames + 3 {
                let start = Instant::now();
                let (device, queue) = (&headless.ctx.device, &headless.ctx.queue);
                headless
                    .renderer
                    .render(device, queue, &frame, &view, (w, h));
                let times = headless.renderer.pass_times(device)?;
                device
                    .poll(wgpu::PollType::wait_indefinitely())
                    .map_err(|e| e.to_string())?;
                if i < 3 {
                    continue;
                }
                walls.push(start.elapsed().as_secs_f64() * 1e3);
                let mut sums: BTreeMap<&str, f64> = BTreeMap::new();
                for (label, ms) in times {
                    let group = if label.starts_with("light") {
                        "lights"
                    } else {
                        label
                    };
                    *sums.entry(group).or_default() += ms;
                }
                let total: f64 = sums.values().sum();
                sums.insert("total", total);
                for (k, v) in sums {
                    passes.entry(k).or_default().push(v);
                }
            }
            let (tris, caps, quads) = geometry(&headless, &frame);
            // Light passes' scissored area in full screens (the sun is always one).
            let stats = headless.renderer.stats();
            let lit = stats.light_pixels as f64 / f64::from(w * h);
            // Corners the GPU skins per frame, over every pass that draws a character.
            let skinned = format!(
                "{} ({} skinned, {} skipped)",
                stats.skinned_corners, stats.characters_skinned, stats.characters_skipped
            );
            let mut cell = |k: &str| match passes.get_mut(k) {
                Some(v) => format!("{:.2}", median(v)),
                None => "-".into(),
            };
            let _ = writeln!(
                out,
                "| {} | {} | {tris} | {skinned} | {} | {} | {lit:.2} | {} | {} | {} | {} | {} | {} | {:.2} |",
                name,
                mode.name(),
                if mode == ShadowMode::Volumes {
                    caps.to_string()
                } else {
                    "-".into()
                },
                if mode == ShadowMode::Volumes {
                    quads.to_string()
                } else {
                    "-".into()
                },
                cell("ambient"),
                cell("shadow map"),
                cell("lights"),
                cell("overlay"),
                cell("tonemap"),
                cell("total"),
                median(&mut walls),
            );
        }
    }
    Ok(out)
}
