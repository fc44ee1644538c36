//! Recorded input: a replay file drives the game step by step, natively and in the page, so a
//! test can play the game and the page and the native build can be compared by hash.
//!
//! ```json
//! { "scene": "level",
//!   "inputs": [
//!     { "steps": 120 },
//!     { "steps": 240, "move": [0, 1], "run": true },
//!     { "steps": 1, "look": [0.5, 0] },
//!     { "steps": 60, "jump": true } ] }
//! ```
//!
//! Each entry holds its controls for `steps` fixed steps (default 1): `move`, `run`, `jump`,
//! `grab` and `pointer` (normalised device coordinates on a 16:9 view); `look` (radians: yaw
//! left, pitch up), `zoom` (wheel steps) and `throw` act once, at the entry's first step.

use super::{InputState, Pointer};
use glam::{Vec2, Vec3};
use serde::Deserialize;

/// Longest replay, in fixed steps (an hour at 120 Hz).
pub const MAX_REPLAY_STEPS: u64 = 432_000;

/// A parsed, validated replay.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a replay object with keys scene, inputs"
)]
pub struct Replay {
    /// Scene it was recorded in (a built-in name or a file); the command line may override it.
    #[serde(default)]
    pub scene: Option<String>,
    /// The input, entry by entry.
    pub inputs: Vec<ReplayEntry>,
}

/// Controls held for a number of fixed steps.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a replay entry object with keys steps, movement, run, jump, look, zoom, throw, grab, pointer"
)]
pub struct ReplayEntry {
    /// Fixed steps this entry lasts (>= 1).
    #[serde(default = "one")]
    pub steps: u32,
    /// Movement stick: x right, y forward, each in -1..=1.
    #[serde(default, rename = "move")]
    pub movement: [f32; 2],
    /// Run held.
    #[serde(default)]
    pub run: bool,
    /// Jump held.
    #[serde(default)]
    pub jump: bool,
    /// Look at the entry's first step: yaw left, pitch up, radians.
    #[serde(default)]
    pub look: [f32; 2],
    /// Wheel steps at the entry's first step (positive: closer).
    #[serde(default)]
    pub zoom: f32,
    /// Throw a ball at the entry's first step.
    #[serde(default)]
    pub throw: bool,
    /// Grab held (picks what is under `pointer` when it starts).
    #[serde(default)]
    pub grab: bool,
    /// The cursor in normalised device coordinates (x right, y up, -1..=1) on a 16:9 view.
    #[serde(default)]
    pub pointer: Option<[f32; 2]>,
}

/// The view shape replays assume for `pointer`.
pub const REPLAY_ASPECT: f32 = 16.0 / 9.0;

fn one() -> u32 {
    1
}

/// Why a replay file cannot be used: its name, where, and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayError {
    /// File or source name.
    pub source_name: String,
    /// Where: `line:column` or an entry like `inputs[3].move`.
    pub place: String,
    /// What is wrong.
    pub problem: String,
}

impl std::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}: {}", self.source_name, self.place, self.problem)
    }
}

impl std::error::Error for ReplayError {}

impl Replay {
    /// Parses and validates replay JSON; `source_name` appears in every error.
    pub fn parse(source_name: &str, text: &str) -> Result<Self, ReplayError> {
        let fail = |place: String, problem: String| ReplayError {
            source_name: source_name.to_owned(),
            place,
            problem,
        };
        let replay: Self = serde_json::from_str(text)
            .map_err(|e| fail(format!("{}:{}", e.line(), e.column()), e.to_string()))?;
        let mut total = 0u64;
        for (i, e) in replay.inputs.iter().enumerate() {
            if e.steps == 0 {
                return Err(fail(
                    format!("inputs[{i}].steps"),
                    "must be at least 1".into(),
                ));
            }
            total += u64::from(e.steps);
            if e.movement.iter().any(|m| !(-1.0..=1.0).contains(m)) {
                return Err(fail(
                    format!("inputs[{i}].move"),
                    "must have both components within -1..=1".into(),
                ));
            }
            if e.look.iter().any(|l| !(-10.0..=10.0).contains(l)) {
                return Err(fail(
                    format!("inputs[{i}].look"),
                    "must be within -10..=10 radians".into(),
                ));
            }
            if e.pointer
                .is_some_and(|p| p.iter().any(|c| !(-1.0..=1.0).contains(c)))
            {
                return Err(fail(
                    format!("inputs[{i}].pointer"),
                    "must have both components within -1..=1".into(),
                ));
            }
            if !(-100.0..=100.0).contains(&e.zoom) {
                return Err(fail(
                    format!("inputs[{i}].zoom"),
                    "must be within -100..=100".into(),
                ));
            }
        }
        if total > MAX_REPLAY_STEPS {
            return Err(fail(
                "inputs".into(),
                format!("last {total} steps, more than the {MAX_REPLAY_STEPS} allowed"),
            ));
        }
        Ok(replay)
    }

    /// Total fixed steps.
    pub fn steps(&self) -> u64 {
        self.inputs.iter().map(|e| u64::from(e.steps)).sum()
    }

    /// The input of every fixed step, in order.
    pub fn per_step(&self) -> impl Iterator<Item = InputState> + '_ {
        self.inputs.iter().flat_map(|e| {
            let held = InputState {
                movement: Vec2::from_array(e.movement),
                run: e.run,
                jump: e.jump,
                look: Vec2::ZERO,
                zoom: 0.0,
                throw: false,
                grab: e.grab,
                pointer: e.pointer.map(|p| Pointer {
                    ndc: Vec2::from_array(p),
                    aspect: REPLAY_ASPECT,
                }),
            };
            let first = InputState {
                look: Vec2::from_array(e.look),
                zoom: e.zoom,
                throw: e.throw,
                ..held
            };
            std::iter::once(first).chain(std::iter::repeat_n(held, e.steps as usize - 1))
        })
    }
}

/// One step of a replay's trace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceRow {
    /// Player capsule centre.
    pub position: Vec3,
    /// Player velocity: its motion over the step.
    pub velocity: Vec3,
    /// Whether it stood on something.
    pub on_ground: bool,
    /// Camera eye.
    pub eye: Vec3,
    /// Distance from the eye to the nearest solid surface (statics, jelly and cloth).
    pub clearance: f32,
    /// Whether no static collider stands between the eye and the player's head.
    pub sees_player: bool,
}

impl TraceRow {
    /// The CSV header matching [`TraceRow::csv`].
    pub const CSV_HEADER: &'static str =
        "step,x,y,z,vx,vy,vz,on_ground,eye_x,eye_y,eye_z,clearance,sees_player";

    /// One CSV line (without the newline).
    pub fn csv(&self, step: u64) -> String {
        let (p, v, e) = (self.position, self.velocity, self.eye);
        format!(
            "{step},{:.5},{:.5},{:.5},{:.5},{:.5},{:.5},{},{:.5},{:.5},{:.5},{:.5},{}",
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            u8::from(self.on_ground),
            e.x,
            e.y,
            e.z,
            self.clearance,
            u8::from(self.sees_player)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_expand_to_steps_with_look_only_at_the_first() {
        let r = Replay::parse(
            "t.json",
            r#"{ "inputs": [ { "steps": 3, "move": [0, 1], "look": [0.5, 0] }, { "jump": true } ] }"#,
        )
        .expect("parses");
        let steps: Vec<InputState> = r.per_step().collect();
        assert_eq!(steps.len(), 4);
        assert_eq!(steps[0].look.x, 0.5);
        assert_eq!(steps[1].look.x, 0.0);
        assert_eq!(steps[2].movement.y, 1.0);
        assert!(steps[3].jump && steps[3].movement == Vec2::ZERO);
    }

    #[test]
    fn bad_replays_name_the_file_and_the_place() {
        let cases = [
            (r#"{ "inputs": [ { "steps": 0 } ] }"#, "inputs[0].steps"),
            (
                r#"{ "inputs": [ {}, { "move": [2, 0] } ] }"#,
                "inputs[1].move",
            ),
            (r#"{ "inputs": [ { "jumpp": true } ] }"#, "1:"),
            (
                r#"{ "inputs": [ { "steps": 400000 }, { "steps": 400000 } ] }"#,
                "inputs",
            ),
        ];
        for (text, place) in cases {
            let e = Replay::parse("bad.json", text).expect_err(text);
            assert_eq!(e.source_name, "bad.json");
            assert!(e.place.starts_with(place), "{text}: {e}");
        }
    }
}
