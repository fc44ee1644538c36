//! The App's run-time settings by key, for the page's panel and native tests: the game's
//! (`game::Tuning`), plus the frame clamp, the debug overlays, pause and single step.

use super::App;
use crate::extract::Overlays;
use crate::game::{tuning_number as number_within, CameraRig, Game, Param, ParamKind};

impl App {
    /// Every setting with its current value and how it is edited.
    pub fn params(&self) -> Vec<Param> {
        let mut out = self.tuning.params(&self.game);
        out.push(Param {
            key: "clamp".into(),
            value: format!("{}", self.clock.config.max_frame_dt as f32),
            kind: ParamKind::Number {
                min: 0.01,
                max: 1.0,
                step: 0.01,
            },
        });
        let on = [
            self.overlays.springs,
            self.overlays.normals,
            self.overlays.quadtree,
            self.overlays.contacts,
            self.overlays.camera_spring,
        ];
        for (name, on) in Overlays::NAMES.into_iter().zip(on) {
            out.push(Param {
                key: format!("overlay.{name}"),
                value: if on { "1" } else { "0" }.into(),
                kind: ParamKind::Toggle,
            });
        }
        out
    }

    /// Sets one of [`App::params`]' keys; errors name the key and the accepted values.
    pub fn set_param(&mut self, key: &str, value: &str) -> Result<(), String> {
        if key == "clamp" {
            self.clock.config.max_frame_dt = number_within(key, value, 0.01, 1.0)?;
            return Ok(());
        }
        if let Some(name) = key.strip_prefix("overlay.") {
            let on = match value.trim() {
                "1" | "true" | "on" => true,
                "0" | "false" | "off" => false,
                _ => return Err(format!("`{key}` must be 1 or 0, got `{value}`")),
            };
            return self.overlays.set(name, on);
        }
        self.tuning.set(&mut self.game, key, value)
    }

    /// Stops (true) or resumes stepping; frames still draw and the camera still turns.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
    }

    /// Whether stepping is paused.
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// One fixed step with the held controls (the panel's "step" while paused).
    pub fn single_step(&mut self) {
        let held = self.input.held();
        self.step_with(&held);
    }

    /// After a reset: the old game's world settings and camera spring, and the spring
    /// multipliers applied to the new bodies.
    pub(super) fn carry_settings(&mut self, old: &Game) {
        if let Err(e) = self.game.world.set_config(*old.world.config()) {
            log::error!("reset: keeping the settings: {e}");
        }
        if let (CameraRig::Spring(new), CameraRig::Spring(old)) =
            (&mut self.game.camera, &old.camera)
        {
            (new.desc, new.length) = (old.desc.clone(), old.length);
        }
        self.tuning.forget_bodies();
        if let Err(e) = self.tuning.apply(&mut self.game) {
            log::error!("reset: keeping the spring multipliers: {e}");
        }
    }
}
