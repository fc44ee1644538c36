//! The platform-agnostic frame loop: input -> update -> step -> extract (render is the shell's).
//!
//! Simulation runs at a fixed step. A frame's real elapsed time is clamped and the number of
//! steps per frame is capped, so a stalled tab never makes the simulation explode or spiral.
//! The same scene and step count always give the same state, in the page and natively.

mod settings;
pub mod soak;

use crate::extract::{extract_frame, extract_overlays, ExtractedFrame, Overlays};
use crate::game::{BodyError, Game, InputState, Tuning};
use crate::scene::SceneDesc;

/// Frame-loop limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConfig {
    /// Longest real frame time that counts, seconds; a longer frame is treated as this long.
    pub max_frame_dt: f64,
    /// Most fixed steps taken in one frame; time beyond that is dropped, not owed.
    pub max_steps_per_frame: u32,
}

impl Default for LoopConfig {
    fn default() -> Self {
        Self {
            max_frame_dt: 0.1,
            max_steps_per_frame: 8,
        }
    }
}

/// Turns real elapsed time into a whole number of fixed steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedClock {
    fixed_dt: f64,
    accumulator: f64,
    config: LoopConfig,
}

impl FixedClock {
    /// A clock for steps of `fixed_dt` seconds (validated by the scene loader: finite, > 0).
    pub fn new(fixed_dt: f64, config: LoopConfig) -> Self {
        Self {
            fixed_dt,
            accumulator: 0.0,
            config,
        }
    }

    /// How many steps this frame takes, given the real time since the last frame.
    /// NaN, negative and huge values are clamped rather than trusted.
    pub fn steps_for(&mut self, real_dt: f64) -> u32 {
        let dt = if real_dt.is_finite() {
            real_dt.clamp(0.0, self.config.max_frame_dt)
        } else {
            0.0
        };
        self.accumulator += dt;
        let due = (self.accumulator / self.fixed_dt).floor();
        let steps = due.min(f64::from(self.config.max_steps_per_frame));
        if due > steps {
            self.accumulator = 0.0;
        } else {
            self.accumulator -= steps * self.fixed_dt;
        }
        steps as u32
    }
}

/// A running scene: game state, its clock, and counters the shells report.
#[derive(Clone, Debug)]
pub struct App {
    game: Game,
    clock: FixedClock,
    fixed_dt: f32,
    steps: u64,
    frames: u64,
    step_limit: Option<u64>,
    input: InputState,
    overlays: Overlays,
    tuning: Tuning,
    paused: bool,
}

impl App {
    /// Starts a validated scene; fails if one of its bodies cannot be built.
    pub fn new(scene: SceneDesc, config: LoopConfig) -> Result<Self, BodyError> {
        let fixed_dt = scene.world.fixed_dt;
        Ok(Self {
            clock: FixedClock::new(f64::from(fixed_dt), config),
            game: Game::new(scene)?,
            fixed_dt,
            steps: 0,
            frames: 0,
            step_limit: None,
            input: InputState::default(),
            overlays: Overlays::default(),
            tuning: Tuning::default(),
            paused: false,
        })
    }

    /// Stops stepping once `limit` fixed steps have run (tests compare frames at a known step).
    pub fn set_step_limit(&mut self, limit: Option<u64>) {
        self.step_limit = limit;
    }

    /// The step limit `set_step_limit` set.
    pub fn step_limit(&self) -> Option<u64> {
        self.step_limit
    }

    /// One frame of the loop: take input, update, step as the clock says. Returns steps taken.
    pub fn frame(&mut self, real_dt: f64, input: &InputState) -> u32 {
        self.input = input.sanitized();
        self.game.update(&self.input);
        if self.paused {
            self.frames += 1;
            return 0;
        }
        let due = self.clock.steps_for(real_dt);
        let allowed = match self.step_limit {
            Some(limit) => u64::from(due).min(limit.saturating_sub(self.steps)) as u32,
            None => due,
        };
        self.step(allowed);
        self.frames += 1;
        allowed
    }

    /// Runs exactly `n` fixed steps, with no input (headless capture and tests).
    pub fn step(&mut self, n: u32) {
        for _ in 0..n {
            self.game.step(self.fixed_dt);
        }
        self.steps += u64::from(n);
    }

    /// One fixed step driven by `input` (a replay's step): the frame's update, then the step.
    pub fn step_with(&mut self, input: &InputState) {
        self.input = input.sanitized();
        self.game.update(&self.input);
        self.step(1);
    }

    /// Starts the scene again from its description (R in the page): same bodies, same player,
    /// the step count back to 0.
    /// The panel's settings (integrator, substeps, gravity, spring multipliers, the camera
    /// spring) carry over.
    pub fn reset(&mut self) -> Result<(), BodyError> {
        let fresh = Game::new(self.game.scene.clone())?;
        let old = std::mem::replace(&mut self.game, fresh);
        self.carry_settings(&old);
        self.steps = 0;
        Ok(())
    }

    /// Copies what the renderer needs into `out`, reusing its buffers.
    pub fn extract(&self, aspect: f32, out: &mut ExtractedFrame) {
        extract_frame(&self.game, aspect, out);
        extract_overlays(&self.game, self.overlays, out);
    }

    /// The debug overlays drawn from the next frame on.
    pub fn set_overlays(&mut self, overlays: Overlays) {
        self.overlays = overlays;
    }

    /// The debug overlays drawn.
    pub fn overlays(&self) -> Overlays {
        self.overlays
    }

    /// Fixed steps run so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Frames run so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Simulated time, seconds.
    pub fn sim_time(&self) -> f64 {
        self.steps as f64 * f64::from(self.fixed_dt)
    }

    /// Drops the scene's next batch of jelly cubes (see [`Game::drop_jellies`]).
    pub fn drop_jellies(&mut self) -> Result<u32, String> {
        let added = self.game.drop_jellies()?;
        self.tuning.apply(&mut self.game)?;
        Ok(added)
    }

    /// The simulation state.
    pub fn game(&self) -> &Game {
        &self.game
    }
}

/// The game's state hash after `steps` fixed steps of `scene` (a built-in name or a file), as hex.
pub fn scene_hash(scene: &str, steps: u32) -> Result<String, String> {
    let scene = crate::scene::load_scene(scene).map_err(|e| e.to_string())?;
    let mut app = App::new(scene, LoopConfig::default()).map_err(|e| e.to_string())?;
    app.step(steps);
    Ok(format!("{:016x}", app.game().state_hash()))
}

/// Plays `replay` in `scene` (a built-in name or a file), at most `limit` steps, calling
/// `each` after every step; returns the app at the end (its state hash is the replay's result).
pub fn run_replay(
    scene: &str,
    replay: &crate::game::Replay,
    limit: Option<u64>,
    mut each: impl FnMut(u64, &Game),
) -> Result<App, String> {
    let scene = crate::scene::load_scene(scene).map_err(|e| e.to_string())?;
    let mut app = App::new(scene, LoopConfig::default()).map_err(|e| e.to_string())?;
    let limit = limit.unwrap_or(u64::MAX);
    for input in replay.per_step() {
        if app.steps() >= limit {
            break;
        }
        app.step_with(&input);
        each(app.steps(), &app.game);
    }
    Ok(app)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_takes_whole_steps_and_carries_the_remainder() {
        let mut clock = FixedClock::new(0.01, LoopConfig::default());
        assert_eq!(clock.steps_for(0.025), 2);
        assert_eq!(clock.steps_for(0.006), 1);
    }

    #[test]
    fn a_stalled_tab_costs_at_most_the_step_cap() {
        let config = LoopConfig {
            max_frame_dt: 0.1,
            max_steps_per_frame: 8,
        };
        let mut clock = FixedClock::new(1.0 / 120.0, config);
        assert_eq!(clock.steps_for(30.0), 8);
        // The excess is dropped, so the next normal frame is normal.
        assert_eq!(clock.steps_for(1.0 / 120.0), 1);
    }

    #[test]
    fn bad_frame_times_take_no_steps() {
        let mut clock = FixedClock::new(0.01, LoopConfig::default());
        assert_eq!(clock.steps_for(f64::NAN), 0);
        assert_eq!(clock.steps_for(-5.0), 0);
        assert_eq!(clock.steps_for(f64::INFINITY), 0);
    }

    #[test]
    fn step_limit_holds_the_state() {
        let scene = crate::scene::load_scene("basic").expect("basic loads");
        let mut app = App::new(scene, LoopConfig::default()).expect("builds");
        app.set_step_limit(Some(5));
        for _ in 0..10 {
            app.frame(0.05, &InputState::default());
        }
        assert_eq!(app.steps(), 5);
        assert_eq!(app.frames(), 10);
    }

    #[test]
    fn frame_by_frame_equals_fixed_stepping() {
        let scene = crate::scene::load_scene("basic").expect("basic loads");
        let mut by_frames = App::new(scene.clone(), LoopConfig::default()).expect("builds");
        let mut stepped = App::new(scene, LoopConfig::default()).expect("builds");
        // Uneven frame times, as a browser gives; what counts is the step count.
        for i in 0..50 {
            by_frames.frame(0.004 + 0.003 * f64::from(i % 5), &InputState::default());
        }
        stepped.step(by_frames.steps() as u32);
        assert_eq!(by_frames.game().state_hash(), stepped.game().state_hash());
    }
}
