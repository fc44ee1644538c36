//! Run-time settings the page's panel changes, by key: the integrator, substeps, gravity, the
//! stiffness and damping of each spring kind (as multipliers of the scene's values) and the
//! spring camera's parameters. Platform-free, so native tests drive exactly what the panel does.

use super::{CameraRig, Game};
use crate::physics::{Integrator, SpringKindParams};
use serde::Serialize;

/// Spring kinds of a jelly, in the order its builder adds them.
pub const JELLY_KINDS: [&str; 3] = ["surface", "diagonal", "volume"];
/// Spring kinds of a cloth, in the order its builder adds them.
pub const CLOTH_KINDS: [&str; 3] = ["stretch", "shear", "bend"];

const INTEGRATOR_NAMES: [&str; 6] = [
    Integrator::ALL[0].name(),
    Integrator::ALL[1].name(),
    Integrator::ALL[2].name(),
    Integrator::ALL[3].name(),
    Integrator::ALL[4].name(),
    Integrator::ALL[5].name(),
];

/// How a setting is edited.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ParamKind {
    /// A number within `min..=max`, shown in steps of `step`.
    Number {
        /// Smallest accepted.
        min: f64,
        /// Largest accepted.
        max: f64,
        /// Slider step.
        step: f64,
    },
    /// One of the named options.
    Choice {
        /// Accepted values.
        options: Vec<&'static str>,
    },
    /// On (1) or off (0).
    Toggle,
}

/// One setting as a panel shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Param {
    /// What `set` takes, e.g. `jelly.volume.stiffness`.
    pub key: String,
    /// Current value, as `set` accepts it.
    pub value: String,
    /// How it is edited.
    #[serde(flatten)]
    pub kind: ParamKind,
}

/// Multipliers on one spring kind's stiffness and damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KindScale {
    /// Stiffness multiplier.
    pub stiffness: f32,
    /// Damping multiplier.
    pub damping: f32,
}

impl Default for KindScale {
    fn default() -> Self {
        Self {
            stiffness: 1.0,
            damping: 1.0,
        }
    }
}

/// The multipliers, and each body's spring kinds as the scene built them.
#[derive(Clone, Debug, Default)]
pub struct Tuning {
    /// Jelly kinds, in [`JELLY_KINDS`] order.
    pub jelly: [KindScale; 3],
    /// Cloth kinds, in [`CLOTH_KINDS`] order.
    pub cloth: [KindScale; 3],
    base: Vec<Vec<SpringKindParams>>,
}

/// Parses `value` as a number within `min..=max` for `key`.
pub fn number_within(key: &str, value: &str, min: f64, max: f64) -> Result<f64, String> {
    if value.trim().is_empty() {
        return Err(format!("`{key}` needs a number within {min}..={max}"));
    }
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{key}`: `{value}` is not a number"))?;
    match v.is_finite() && (min..=max).contains(&v) {
        true => Ok(v),
        false => Err(format!("`{key}` must be within {min}..={max}, got {value}")),
    }
}

/// `value` is shown as the f32 it is (9.81, not 9.8100004196).
fn number(key: String, value: f32, min: f64, max: f64, step: f64) -> Param {
    Param {
        key,
        value: format!("{value}"),
        kind: ParamKind::Number { min, max, step },
    }
}

/// Ranges of the camera spring's fields: the scene loader's (`scene::load`).
const CAMERA_RANGES: [(&str, f64, f64, f64); 6] = [
    ("length", 0.5, 50.0, 0.1),
    ("stiffness", 0.01, 1e5, 1.0),
    ("damping", 0.0, 1e5, 0.5),
    ("mass", 0.01, 1e4, 0.1),
    ("gravity", 0.0, 1.0, 0.05),
    ("friction", 0.0, 10.0, 0.05),
];

impl Tuning {
    /// The settings of `game` now.
    pub fn params(&self, game: &Game) -> Vec<Param> {
        let step = &game.world.config().step;
        let mut out = vec![
            Param {
                key: "integrator".into(),
                value: step.integrator.name().into(),
                kind: ParamKind::Choice {
                    options: INTEGRATOR_NAMES.to_vec(),
                },
            },
            number("substeps".into(), step.substeps as f32, 1.0, 64.0, 1.0),
            number(
                "gravity".into(),
                step.environment.gravity.y,
                -30.0,
                30.0,
                0.1,
            ),
        ];
        for (group, names, scales) in [
            ("jelly", JELLY_KINDS, &self.jelly),
            ("cloth", CLOTH_KINDS, &self.cloth),
        ] {
            for (name, s) in names.iter().zip(scales) {
                let key = |field: &str| format!("{group}.{name}.{field}");
                out.push(number(key("stiffness"), s.stiffness, 0.0, 100.0, 0.05));
                out.push(number(key("damping"), s.damping, 0.0, 100.0, 0.05));
            }
        }
        if let CameraRig::Spring(cam) = &game.camera {
            let d = &cam.desc;
            let values = [
                cam.length,
                d.stiffness,
                d.damping,
                d.mass,
                d.gravity,
                d.friction,
            ];
            for ((name, min, max, step), v) in CAMERA_RANGES.into_iter().zip(values) {
                out.push(number(format!("camera.{name}"), v, min, max, step));
            }
        }
        out
    }

    /// Sets `key` (one of [`Tuning::params`]' keys) to `value`; an unknown key or a value out of
    /// range is an error naming both, and changes nothing.
    pub fn set(&mut self, game: &mut Game, key: &str, value: &str) -> Result<(), String> {
        let mut config = *game.world.config();
        match key {
            "integrator" => {
                config.step.integrator = Integrator::ALL
                    .into_iter()
                    .find(|i| i.name() == value.trim())
                    .ok_or_else(|| {
                        format!(
                            "`integrator` must be one of {}, got `{value}`",
                            INTEGRATOR_NAMES.join(", ")
                        )
                    })?;
            }
            "substeps" => {
                let n = number_within(key, value, 1.0, 64.0)?;
                if n.fract() != 0.0 {
                    return Err(format!("`substeps` must be a whole number, got {value}"));
                }
                config.step.substeps = n as u32;
            }
            "gravity" => {
                config.step.environment.gravity.y = number_within(key, value, -30.0, 30.0)? as f32
            }
            _ if key.starts_with("camera.") => return set_camera(game, key, value),
            _ => return self.set_scale(game, key, value),
        }
        game.world.set_config(config).map_err(|e| e.to_string())
    }

    fn set_scale(&mut self, game: &mut Game, key: &str, value: &str) -> Result<(), String> {
        let unknown = || format!("unknown setting `{key}`");
        let mut parts = key.split('.');
        let (Some(group), Some(kind), Some(field), None) =
            (parts.next(), parts.next(), parts.next(), parts.next())
        else {
            return Err(unknown());
        };
        let (names, scales) = match group {
            "jelly" => (JELLY_KINDS, &mut self.jelly),
            "cloth" => (CLOTH_KINDS, &mut self.cloth),
            _ => return Err(unknown()),
        };
        let index = names.iter().position(|n| *n == kind).ok_or_else(unknown)?;
        let v = number_within(key, value, 0.0, 100.0)? as f32;
        match field {
            "stiffness" => scales[index].stiffness = v,
            "damping" => scales[index].damping = v,
            _ => return Err(unknown()),
        }
        self.apply(game)
    }

    /// Writes the multipliers into every body's spring kinds (call after bodies are added).
    pub fn apply(&mut self, game: &mut Game) -> Result<(), String> {
        for (i, body) in game.bodies.iter().enumerate() {
            let mesh = game
                .world
                .mesh_mut(body.handle)
                .map_err(|e| e.to_string())?;
            if self.base.len() <= i {
                self.base.push(mesh.kinds.clone());
            }
            let scales = match body.two_sided {
                true => &self.cloth,
                false => &self.jelly,
            };
            for ((kind, base), s) in mesh.kinds.iter_mut().zip(&self.base[i]).zip(scales) {
                kind.stiffness = base.stiffness * s.stiffness;
                kind.damping = base.damping * s.damping;
            }
            game.world.wake(body.handle).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Forgets the bodies (the scene restarts); the multipliers stay.
    pub fn forget_bodies(&mut self) {
        self.base.clear();
    }
}

fn set_camera(game: &mut Game, key: &str, value: &str) -> Result<(), String> {
    let CameraRig::Spring(cam) = &mut game.camera else {
        return Err(format!("`{key}`: this scene's camera has no spring"));
    };
    let name = key.trim_start_matches("camera.");
    let (_, min, max, _) = CAMERA_RANGES
        .into_iter()
        .find(|r| r.0 == name)
        .ok_or_else(|| format!("unknown setting `{key}`"))?;
    let v = number_within(key, value, min, max)? as f32;
    let d = &mut cam.desc;
    match name {
        "length" => (cam.length, d.length) = (v, v),
        "stiffness" => d.stiffness = v,
        "damping" => d.damping = v,
        "mass" => d.mass = v,
        "gravity" => d.gravity = v,
        _ => d.friction = v,
    }
    Ok(())
}
