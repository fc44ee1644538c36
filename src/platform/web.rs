//! The browser shell: a wasm-bindgen API that the page's JavaScript drives
//! (`web/main.js` owns the canvas, resizes and the requestAnimationFrame loop).

use super::web_gpu::Gpu;
use crate::app::{App, LoopConfig};
use crate::extract::ExtractedFrame;
use crate::game::InputState;
use crate::render::ShadowMode;
use crate::scene::{load_scene, parse_scene_with, SceneDesc};
use wasm_bindgen::prelude::*;

/// A running Wobble in one canvas: the simulation, and the GPU side while it has one.
#[wasm_bindgen]
pub struct Wobble {
    app: App,
    /// None after `destroy`; replaced after a device loss.
    gpu: Option<Gpu>,
    shadow_mode: ShadowMode,
    frame: ExtractedFrame,
    input: InputState,
    /// F presses not yet thrown: one ball a frame, so two taps inside one slow frame are two
    /// balls (not one), and never two in one place.
    pending_throws: u32,
    last_ms: Option<f64>,
    rendered_frames: u64,
    scene_name: String,
    /// Physics (and game update) milliseconds per fixed step, smoothed over recent frames.
    physics_ms: f64,
    /// CPU milliseconds of extracting and encoding a frame, smoothed.
    render_cpu_ms: f64,
}

/// The global property the panic hook writes its message to, for the page's error state
/// (after a panic the module traps, so the page cannot ask Rust for the message).
const PANIC_PROPERTY: &str = "__wobblePanic";

/// Logs panics to the console and leaves their message where the page finds it.
/// Wobble's own warnings and errors to the browser console (wgpu's stay out: the page reports
/// device errors itself).
struct ConsoleLog;

impl log::Log for ConsoleLog {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= log::Level::Warn && metadata.target().starts_with("wobble")
    }

    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        let text = JsValue::from(format!("wobble: {}", record.args()));
        match record.level() {
            log::Level::Error => web_sys::console::error_1(&text),
            _ => web_sys::console::warn_1(&text),
        }
    }

    fn flush(&self) {}
}

pub(super) fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if log::set_logger(&ConsoleLog).is_ok() {
            log::set_max_level(log::LevelFilter::Warn);
        }
        std::panic::set_hook(Box::new(|info| {
            console_error_panic_hook::hook(info);
            let _ = js_sys::Reflect::set(
                &js_sys::global(),
                &PANIC_PROPERTY.into(),
                &info.to_string().into(),
            );
        }));
    });
}

/// A model file fetched by the page: its name, bytes, and the buffers it names by URI
/// (a `.gltf`'s neighbouring `.bin`), each `[uri, Uint8Array]` as the file writes the URI.
struct FetchedModel {
    file: String,
    bytes: Vec<u8>,
    resources: Vec<(String, Vec<u8>)>,
}

/// `[name, Uint8Array, [[uri, Uint8Array], ...]?]` from the page.
fn fetched_model(entry: &JsValue) -> Option<FetchedModel> {
    let entry = js_sys::Array::from(entry);
    let pairs = |list: JsValue| -> Vec<(String, Vec<u8>)> {
        if !list.is_object() {
            return Vec::new();
        }
        js_sys::Array::from(&list)
            .iter()
            .filter_map(|pair| {
                let pair = js_sys::Array::from(&pair);
                Some((
                    pair.get(0).as_string()?,
                    js_sys::Uint8Array::new(&pair.get(1)).to_vec(),
                ))
            })
            .collect()
    };
    Some(FetchedModel {
        file: entry.get(0).as_string()?,
        bytes: js_sys::Uint8Array::new(&entry.get(1)).to_vec(),
        resources: pairs(entry.get(2)),
    })
}

impl FetchedModel {
    /// Parses it through the one loader natives use too, `source` naming it in errors.
    fn load(&self, source: &str) -> Result<crate::model::Model, crate::model::ModelError> {
        crate::model::load_model(source, &self.bytes, |uri| {
            self.resources
                .iter()
                .find(|(u, _)| u == uri)
                .map(|(_, bytes)| bytes.clone())
                .ok_or_else(|| format!("`{uri}` was not fetched with the model"))
        })
    }
}

/// A built-in scene by name, or the scene JSON `text` fetched from `name` (a URL) with the
/// model files it names, fetched by the page: `models` is an array of
/// `[name, Uint8Array, resources]` (the name as the scene writes it; see [`FetchedModel`]).
fn scene_from(
    name: &str,
    text: Option<String>,
    models: Option<js_sys::Array>,
) -> Result<SceneDesc, JsError> {
    let scene = match text {
        Some(text) => {
            let files: Vec<FetchedModel> = models
                .iter()
                .flat_map(|a| a.iter())
                .filter_map(|entry| fetched_model(&entry))
                .collect();
            let mut load = |file: &str| match files.iter().find(|f| f.file == file) {
                Some(model) => model.load(&format!("{file} (next to {name})")),
                None => Err(crate::model::ModelError::new(
                    file,
                    "the file",
                    "was not fetched with the scene",
                )),
            };
            parse_scene_with(name, text.as_bytes(), &mut load)
        }
        None => load_scene(name),
    };
    scene.map_err(|e| JsError::new(&e.to_string()))
}

/// What a model file holds (`wobble model` in the page): `[name, bytes, resources]` as a
/// scene's models are given.
#[wasm_bindgen(js_name = describeModel)]
pub fn describe_model(entry: JsValue) -> Result<String, JsError> {
    let model = fetched_model(&entry).ok_or_else(|| JsError::new("describeModel: no model"))?;
    let loaded = model
        .load(&model.file)
        .map_err(|e| JsError::new(&e.to_string()))?;
    Ok(loaded.summary())
}

/// The built-in model names (a scene's models that are not these are fetched next to it).
#[wasm_bindgen(js_name = builtinModels)]
pub fn builtin_models() -> Vec<String> {
    crate::model::BUILTIN_MODELS
        .iter()
        .map(|(name, _)| (*name).to_owned())
        .collect()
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

/// Starts `scene` (a built-in name, or a URL whose fetched JSON is `scene_text`) on `gpu`.
/// `step_limit` (from the page's `?steps=N`) stops the simulation after that many fixed steps,
/// so tests see a known frame.
#[wasm_bindgen(js_name = startWobble)]
pub fn start_wobble(
    gpu: Gpu,
    scene: String,
    scene_text: Option<String>,
    step_limit: Option<f64>,
    models: Option<js_sys::Array>,
) -> Result<Wobble, JsError> {
    install_panic_hook();
    let desc = scene_from(&scene, scene_text, models)?;
    let scene_name = desc.name.clone();
    let mut app =
        App::new(desc, LoopConfig::default()).map_err(|e| JsError::new(&e.to_string()))?;
    app.set_step_limit(
        step_limit
            .filter(|s| s.is_finite() && *s >= 0.0)
            .map(|s| s as u64),
    );
    Ok(Wobble {
        app,
        shadow_mode: gpu.renderer.shadow_mode(),
        gpu: Some(gpu),
        frame: ExtractedFrame::default(),
        input: InputState::default(),
        pending_throws: 0,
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
        if let Some(gpu) = &mut self.gpu {
            gpu.resize(width, height);
        }
    }

    /// Whether the GPU device is gone (lost, or destroyed by a test's `debugLoseDevice`): the
    /// page then makes a new `Gpu` and hands it to `replaceGpu`. Nothing steps meanwhile.
    #[wasm_bindgen(js_name = deviceLost)]
    pub fn device_lost(&self) -> bool {
        self.gpu.as_ref().is_none_or(Gpu::is_lost)
    }

    /// Draws from now on with `gpu` (after a device loss): same game, same step, same shadow
    /// mode and size; the clock restarts so the pause does not become a jump.
    #[wasm_bindgen(js_name = replaceGpu)]
    pub fn replace_gpu(&mut self, mut gpu: Gpu) {
        if let Some(old) = &self.gpu {
            gpu.resize(old.config.width, old.config.height);
        }
        gpu.renderer.set_shadow_mode(self.shadow_mode);
        self.gpu = Some(gpu);
        self.last_ms = None;
    }

    /// Test hook: destroys the device as a driver reset would lose it.
    #[wasm_bindgen(js_name = debugLoseDevice)]
    pub fn debug_lose_device(&self) {
        if let Some(gpu) = &self.gpu {
            gpu.ctx.device.destroy();
        }
    }

    /// Test hook: panics, as a bug would, so the page's error state can be checked.
    #[wasm_bindgen(js_name = debugPanic)]
    pub fn debug_panic(&self) {
        panic!("debugPanic was called (a test of the page's error state)");
    }

    /// Frees the GPU device and its resources now; the page calls `free()` after this.
    pub fn destroy(&mut self) {
        if let Some(gpu) = self.gpu.take() {
            gpu.destroy();
        }
    }

    /// Forgets the last frame's time, so the next frame steps nothing (after a pause for being
    /// offscreen or in a hidden tab: the simulation continues without a jump).
    #[wasm_bindgen(js_name = restartClock)]
    pub fn restart_clock(&mut self) {
        self.last_ms = None;
    }

    /// Switches to another scene (a built-in name, or a URL whose fetched JSON is `text`); on
    /// an error the running scene stays.
    #[wasm_bindgen(js_name = setScene)]
    pub fn set_scene(
        &mut self,
        name: &str,
        text: Option<String>,
        models: Option<js_sys::Array>,
    ) -> Result<(), JsError> {
        let desc = scene_from(name, text, models)?;
        let scene_name = desc.name.clone();
        let mut app =
            App::new(desc, LoopConfig::default()).map_err(|e| JsError::new(&e.to_string()))?;
        app.set_step_limit(self.app.step_limit());
        app.set_paused(self.app.paused());
        self.app = app;
        self.scene_name = scene_name;
        self.last_ms = None;
        self.pending_throws = 0;
        Ok(())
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

    /// Throws a ball where the camera looks (F), at the next frame without one.
    #[wasm_bindgen(js_name = throwBall)]
    pub fn throw_ball(&mut self) {
        let most = crate::game::MAX_THROWN as u32;
        self.pending_throws = (self.pending_throws + 1).min(most);
    }

    /// The running game's state hash, as hex (changes whenever the simulation does).
    #[wasm_bindgen(js_name = stateHash)]
    pub fn state_hash(&self) -> String {
        format!("{:016x}", self.app.game().state_hash())
    }

    /// Starts the scene again (R).
    pub fn reset(&mut self) -> Result<(), JsError> {
        self.pending_throws = 0;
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
        self.shadow_mode = mode;
        if let Some(gpu) = &mut self.gpu {
            gpu.renderer.set_shadow_mode(mode);
        }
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

    /// Frames drawn so far (cheaper than `stats().frame`, for the page's loop).
    pub fn drawn(&self) -> f64 {
        self.rendered_frames as f64
    }

    /// Whether stepping is paused (cheap, for the page's loop).
    #[wasm_bindgen(js_name = isPaused)]
    pub fn is_paused(&self) -> bool {
        self.app.paused()
    }

    /// Camera zoom steps (mouse wheel).
    pub fn zoom(&mut self, steps: f32) {
        self.input.zoom += steps;
    }

    /// One animation frame at `now_ms` (the requestAnimationFrame timestamp). Without a
    /// working device nothing steps or draws (the page is replacing it).
    pub fn frame(&mut self, now_ms: f64) {
        if self.device_lost() {
            self.last_ms = None;
            return;
        }
        let dt = self.last_ms.map_or(0.0, |last| (now_ms - last) / 1000.0);
        self.last_ms = Some(now_ms);
        let performance = web_sys::window().and_then(|w| w.performance());
        let start = performance.as_ref().map(|p| p.now());
        if self.pending_throws > 0 {
            self.input.throw = true;
            self.pending_throws -= 1;
        }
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
        let Some(gpu) = &mut self.gpu else { return };
        let (width, height) = (gpu.config.width, gpu.config.height);
        if width == 0 || height == 0 {
            return;
        }
        let texture = match gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gpu.surface.configure(&gpu.ctx.device, &gpu.config);
                return;
            }
            _ => return,
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(gpu.view_format),
            ..Default::default()
        });
        let render_start = performance.as_ref().map(|p| p.now());
        self.app
            .extract(width as f32 / height as f32, &mut self.frame);
        gpu.renderer.render(
            &gpu.ctx.device,
            &gpu.ctx.queue,
            &self.frame,
            &view,
            (width, height),
        );
        if let (Some(p), Some(start)) = (&performance, render_start) {
            self.render_cpu_ms = 0.9 * self.render_cpu_ms + 0.1 * (p.now() - start);
        }
        gpu.ctx.queue.present(texture);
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
        let gpu = self
            .gpu
            .as_ref()
            .ok_or_else(|| JsError::new("this Wobble was destroyed"))?;
        let pass = gpu.renderer.stats();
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
            ("adapter", gpu.ctx.adapter_name().into()),
            ("backend", gpu.ctx.backend_name().into()),
            ("width", gpu.config.width.into()),
            ("height", gpu.config.height.into()),
            ("shadows", self.shadow_mode.name().into()),
            ("bodies", (game.world.body_count() as f64).into()),
            ("awake", world.bodies_awake.into()),
            ("asleep", world.bodies_asleep.into()),
            ("contacts", (world.contacts as f64 / substeps).into()),
            ("physicsMs", self.physics_ms.into()),
            ("paused", self.app.paused().into()),
            ("deviceLost", self.device_lost().into()),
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
        if let Some(ms) = gpu.renderer.gpu_ms() {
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
