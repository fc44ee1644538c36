//! The browser shell: a wasm-bindgen API that the page's JavaScript drives
//! (`web/main.js` owns the canvas, resizes and the requestAnimationFrame loop).

use crate::app::{App, LoopConfig};
use crate::extract::ExtractedFrame;
use crate::game::InputState;
use crate::render::{GpuContext, Renderer};
use crate::scene::load_scene;
use wasm_bindgen::prelude::*;

const NO_ADAPTER_HINT: &str = "this browser offers no WebGPU adapter \
    (try a current Chrome, Edge or Firefox, or enable WebGPU in its settings)";

/// A running Wobble in one canvas.
#[wasm_bindgen]
pub struct Wobble {
    app: App,
    ctx: GpuContext,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    view_format: wgpu::TextureFormat,
    renderer: Renderer,
    frame: ExtractedFrame,
    input: InputState,
    last_ms: Option<f64>,
    rendered_frames: u64,
    scene_name: String,
    /// Physics (and game update) milliseconds per fixed step, smoothed over recent frames.
    physics_ms: f64,
    /// CPU milliseconds of extracting and encoding a frame, smoothed.
    render_cpu_ms: f64,
}

/// The built-in scene names (the page loads only these).
#[wasm_bindgen(js_name = builtinScenes)]
pub fn builtin_scenes() -> Vec<String> {
    crate::scene::BUILTIN_SCENES
        .iter()
        .map(|(name, _)| (*name).to_owned())
        .collect()
}

/// The physics determinism hash of `steps` steps, as hex: equal to `wobble hash --steps N`
/// natively when the step is bit-identical across native and wasm32.
#[wasm_bindgen(js_name = physicsHash)]
pub fn physics_hash(steps: u32) -> String {
    format!("{:016x}", crate::physics::reference_hash_run(steps))
}

/// The game's state hash after `steps` fixed steps of built-in scene `scene` (collision world
/// included), as hex: equal to `wobble hash --scene NAME --steps N` natively.
#[wasm_bindgen(js_name = sceneHash)]
pub fn scene_hash(scene: &str, steps: u32) -> Result<String, JsError> {
    crate::app::scene_hash(scene, steps).map_err(|e| JsError::new(&e))
}

/// Plays a replay file's text (`source` names it in errors) in its scene, headless, and returns
/// the game's state hash as hex: equal to `wobble replay --input FILE` natively.
#[wasm_bindgen(js_name = replayHash)]
pub fn replay_hash(text: &str, source: &str) -> Result<String, JsError> {
    let replay =
        crate::game::Replay::parse(source, text).map_err(|e| JsError::new(&e.to_string()))?;
    let scene = replay
        .scene
        .clone()
        .ok_or_else(|| JsError::new(&format!("{source}: names no scene")))?;
    let app =
        crate::app::run_replay(&scene, &replay, None, |_, _| {}).map_err(|e| JsError::new(&e))?;
    Ok(format!("{:016x}", app.game().state_hash()))
}

/// Starts `scene` (a built-in name) in `canvas`. `step_limit` (from the page's `?steps=N`)
/// stops the simulation after that many fixed steps, so tests see a known frame; `samples`
/// (`?msaa=`) is 4 (the default) or 1 samples per pixel.
#[wasm_bindgen(js_name = startWobble)]
pub async fn start_wobble(
    canvas: web_sys::HtmlCanvasElement,
    scene: String,
    step_limit: Option<f64>,
    samples: Option<u32>,
) -> Result<Wobble, JsError> {
    console_error_panic_hook::set_once();
    let scene = load_scene(&scene).map_err(|e| JsError::new(&e.to_string()))?;
    let scene_name = scene.name.clone();
    let (width, height) = (canvas.width().max(1), canvas.height().max(1));
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let surface = instance
        .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
        .map_err(|e| JsError::new(&format!("cannot use the canvas for WebGPU: {e}")))?;
    let ctx = GpuContext::new(instance, Some(&surface), NO_ADAPTER_HINT)
        .await
        .map_err(|e| JsError::new(&e.to_string()))?;
    let caps = surface.get_capabilities(&ctx.adapter);
    // Canvases offer non-sRGB formats; draw through an sRGB view of them, as the native
    // capture does, so both encode colour identically.
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| !f.is_srgb())
        .or_else(|| caps.formats.first().copied())
        .ok_or_else(|| JsError::new("the canvas offers no texture format"))?;
    let view_format = format.add_srgb_suffix();
    let config = wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: Default::default(),
        width,
        height,
        present_mode: wgpu::PresentMode::Fifo,
        desired_maximum_frame_latency: 2,
        alpha_mode: wgpu::CompositeAlphaMode::Opaque,
        view_formats: vec![view_format],
    };
    surface.configure(&ctx.device, &config);
    let mut renderer = Renderer::with_samples(
        &ctx.device,
        view_format,
        samples.unwrap_or(crate::render::SAMPLES),
    );
    // The HUD's render ms: GPU timestamps where the adapter has them, else CPU time.
    renderer.enable_gpu_ms(&ctx.device, &ctx.queue);
    let mut app =
        App::new(scene, LoopConfig::default()).map_err(|e| JsError::new(&e.to_string()))?;
    app.set_step_limit(
        step_limit
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map(|s| s as u64),
    );
    Ok(Wobble {
        app,
        ctx,
        surface,
        config,
        view_format,
        renderer,
        frame: ExtractedFrame::default(),
        input: InputState::default(),
        last_ms: None,
        rendered_frames: 0,
        scene_name,
        physics_ms: 0.0,
        render_cpu_ms: 0.0,
    })
}

#[wasm_bindgen]
impl Wobble {
    /// The canvas's drawing buffer changed size (CSS size times devicePixelRatio).
    /// Zero sizes are remembered and draw nothing until the canvas has area again.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.config.width = width;
        self.config.height = height;
        if width > 0 && height > 0 {
            self.surface.configure(&self.ctx.device, &self.config);
        }
    }

    /// Look by a pointer drag or mouse move, radians (yaw to the left, pitch upward): orbits
    /// the orbit camera, turns the spring camera about the player.
    pub fn look(&mut self, yaw: f32, pitch: f32) {
        self.input.look += glam::Vec2::new(yaw, pitch);
    }

    /// The held controls, kept until changed: the movement stick (x right, y forward, each in
    /// -1..=1), run and jump.
    #[wasm_bindgen(js_name = setControls)]
    pub fn set_controls(&mut self, move_x: f32, move_y: f32, run: bool, jump: bool) {
        self.input.movement = glam::Vec2::new(move_x, move_y);
        (self.input.run, self.input.jump) = (run, jump);
    }

    /// The cursor over the canvas in normalised device coordinates (x right, y up, -1..=1) on a
    /// view `aspect` wide per unit of height, and whether the grab button is down: pressing it
    /// over a jelly or cloth grabs it, holding drags it, releasing lets go.
    #[wasm_bindgen(js_name = setPointer)]
    pub fn set_pointer(&mut self, x: f32, y: f32, aspect: f32, grab: bool) {
        self.input.pointer = Some(crate::game::Pointer {
            ndc: glam::Vec2::new(x, y),
            aspect,
        });
        self.input.grab = grab;
    }

    /// The cursor left the canvas: no pointer, no grab.
    #[wasm_bindgen(js_name = clearPointer)]
    pub fn clear_pointer(&mut self) {
        (self.input.pointer, self.input.grab) = (None, false);
    }

    /// Whether the cursor holds a jelly or cloth now.
    pub fn grabbing(&self) -> bool {
        self.app.game().grab.is_some()
    }

    /// Throws a ball where the camera looks (F), at the next frame.
    #[wasm_bindgen(js_name = throwBall)]
    pub fn throw_ball(&mut self) {
        self.input.throw = true;
    }

    /// The running game's state hash, as hex (changes whenever the simulation does).
    #[wasm_bindgen(js_name = stateHash)]
    pub fn state_hash(&self) -> String {
        format!("{:016x}", self.app.game().state_hash())
    }

    /// Starts the scene again (R).
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.app.reset().map_err(|e| JsError::new(&e.to_string()))
    }

    /// Switches shadows between `volumes` (stencil shadow volumes) and `maps` (shadow maps).
    #[wasm_bindgen(js_name = setShadowMode)]
    pub fn set_shadow_mode(&mut self, mode: &str) -> Result<(), JsError> {
        let mode = crate::render::ShadowMode::parse(mode).ok_or_else(|| {
            JsError::new(&format!(
                "unknown shadow mode `{mode}`: use volumes or maps"
            ))
        })?;
        self.renderer.set_shadow_mode(mode);
        Ok(())
    }

    /// Every panel setting as JSON: `[{ key, value, type: "number"|"choice"|"toggle", min, max,
    /// step, options }]`.
    pub fn params(&self) -> Result<String, JsError> {
        serde_json::to_string(&self.app.params()).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Sets one panel setting (see `params`); a bad key or value is an error naming it.
    #[wasm_bindgen(js_name = setParam)]
    pub fn set_param(&mut self, key: &str, value: &str) -> Result<(), JsError> {
        self.app.set_param(key, value).map_err(|e| JsError::new(&e))
    }

    /// Pauses (true) or resumes the simulation; frames keep drawing.
    #[wasm_bindgen(js_name = setPaused)]
    pub fn set_paused(&mut self, paused: bool) {
        self.app.set_paused(paused);
    }

    /// One fixed step (the panel's Step button, meant for while paused).
    pub fn step(&mut self) {
        self.app.single_step();
    }

    /// Camera zoom steps (mouse wheel).
    pub fn zoom(&mut self, steps: f32) {
        self.input.zoom += steps;
    }

    /// One animation frame at `now_ms` (the requestAnimationFrame timestamp).
    pub fn frame(&mut self, now_ms: f64) {
        let dt = self.last_ms.map_or(0.0, |last| (now_ms - last) / 1000.0);
        self.last_ms = Some(now_ms);
        let performance = web_sys::window().and_then(|w| w.performance());
        let start = performance.as_ref().map(|p| p.now());
        let steps = self.app.frame(dt, &self.input);
        if let (Some(p), Some(start), true) = (&performance, start, steps > 0) {
            let per_step = (p.now() - start) / f64::from(steps);
            // The first measured frame starts the average.
            self.physics_ms = if self.physics_ms > 0.0 {
                0.9 * self.physics_ms + 0.1 * per_step
            } else {
                per_step
            };
        }
        self.input = self.input.held();
        let (width, height) = (self.config.width, self.config.height);
        if width == 0 || height == 0 {
            return;
        }
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.ctx.device, &self.config);
                return;
            }
            _ => return,
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        let render_start = performance.as_ref().map(|p| p.now());
        self.app
            .extract(width as f32 / height as f32, &mut self.frame);
        self.renderer.render(
            &self.ctx.device,
            &self.ctx.queue,
            &self.frame,
            &view,
            (width, height),
        );
        if let (Some(p), Some(start)) = (&performance, render_start) {
            self.render_cpu_ms = 0.9 * self.render_cpu_ms + 0.1 * (p.now() - start);
        }
        self.ctx.queue.present(texture);
        self.rendered_frames += 1;
    }

    /// Drops the scene's next batch of jelly cubes (the pile scene's button, key J); returns how
    /// many were added (0 once the scene's limit is reached). Fails when the scene has no dropper.
    #[wasm_bindgen(js_name = dropJellies)]
    pub fn drop_jellies(&mut self) -> Result<u32, JsError> {
        self.app.drop_jellies().map_err(|e| JsError::new(&e))
    }

    /// Read-only numbers for tests and the HUD.
    pub fn stats(&self) -> Result<JsValue, JsError> {
        let game = self.app.game();
        let world = game.world.stats();
        let substeps = f64::from(world.substeps.max(1));
        let pass = self.renderer.stats();
        let (particles, springs) = game.bodies.iter().fold((0usize, 0usize), |(p, s), b| {
            game.world.mesh(b.handle).map_or((p, s), |m| {
                (p + m.particles.pos.len(), s + m.springs.ends.len())
            })
        });
        let drop_count = game.scene.dropper.as_ref().map_or(0, |d| d.count);
        let eye = game.camera.eye();
        let mut fields: Vec<(&str, JsValue)> = vec![
            ("frame", (self.rendered_frames as f64).into()),
            ("steps", (self.app.steps() as f64).into()),
            ("simTime", self.app.sim_time().into()),
            ("scene", self.scene_name.clone().into()),
            ("adapter", self.ctx.adapter_name().into()),
            ("backend", self.ctx.backend_name().into()),
            ("width", self.config.width.into()),
            ("height", self.config.height.into()),
            ("shadows", self.renderer.shadow_mode().name().into()),
            ("bodies", (game.world.body_count() as f64).into()),
            ("awake", world.bodies_awake.into()),
            ("asleep", world.bodies_asleep.into()),
            ("contacts", (world.contacts as f64 / substeps).into()),
            ("physicsMs", self.physics_ms.into()),
            ("paused", self.app.paused().into()),
            ("renderCpuMs", self.render_cpu_ms.into()),
            ("particles", (particles as f64).into()),
            ("springs", (springs as f64).into()),
            (
                "particlesSkipped",
                (world.particles_skipped as f64 / substeps).into(),
            ),
            ("lightsDrawn", pass.lights_drawn.into()),
            ("lightsCulled", pass.lights_skipped.into()),
            ("castersDrawn", (pass.volume_draws + pass.map_draws).into()),
            ("castersCulled", pass.volumes_culled.into()),
            ("mapPasses", pass.map_passes.into()),
            ("overlayLines", pass.overlay_lines.into()),
            ("dropper", (drop_count > 0).into()),
            ("dropCount", drop_count.into()),
            ("dropped", game.dropped().into()),
            ("grabbing", game.grab.is_some().into()),
            ("balls", (game.balls.len() as f64).into()),
            (
                "eye",
                js_sys::Array::of3(&eye.x.into(), &eye.y.into(), &eye.z.into()).into(),
            ),
        ];
        if let Some(ms) = self.renderer.gpu_ms() {
            fields.push(("gpuMs", ms.into()));
        }
        if let Some(p) = &game.player {
            let player = object(&[
                ("x", p.pos.x.into()),
                ("y", p.pos.y.into()),
                ("z", p.pos.z.into()),
                ("onGround", p.on_ground.into()),
            ])?;
            fields.push(("player", player));
        }
        object(&fields)
    }
}

/// A plain JS object with these fields.
fn object(fields: &[(&str, JsValue)]) -> Result<JsValue, JsError> {
    let out = js_sys::Object::new();
    for (key, value) in fields {
        js_sys::Reflect::set(&out, &(*key).into(), value)
            .map_err(|_| JsError::new("cannot build the stats object"))?;
    }
    Ok(out.into())
}
