//! What a character plays: clips at weights. A fixed character plays one clip; a walking one
//! (the player, a non-player character) blends idle, walk and run by its speed and crossfades
//! into its jump clip while airborne and out of it on landing. Nothing here allocates after
//! creation: the layers are made once and only their numbers change.

use crate::model::Model;

/// Crossfade times, seconds: into the air (take-off) and back to the ground (landing).
const TAKE_OFF: f32 = 0.12;
const LANDING: f32 = 0.25;
/// Where a jump clip starts (its crouch is skipped: the capsule has already left the ground)
/// and where it holds while the character is still in the air, as fractions of its length.
const JUMP_START: f32 = 0.19;
const JUMP_HOLD: f32 = 0.69;
/// Slowest gait rate, as a fraction of the clip's own pace: feet shuffle rather than freeze
/// while the weights still show the walk.
const MIN_GAIT_RATE: f32 = 0.4;

/// One clip at a weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layer {
    /// Index into the model's clips.
    pub clip: usize,
    /// Seconds into the clip.
    pub time: f32,
    /// Share of the pose, 0..=1 (the layers' weights sum to 1).
    pub weight: f32,
    /// Wrapped into the clip's length, or held at its end.
    pub looped: bool,
}

/// The clips a walking character blends, by index into its model's clips.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaits {
    /// Standing.
    pub idle: usize,
    /// Walking (also used for running when the model has no run).
    pub walk: usize,
    /// Running.
    pub run: Option<usize>,
    /// In the air.
    pub jump: Option<usize>,
}

impl Gaits {
    /// The model's `idle`, `walk`, `run` and `jump` clips; None without idle and walk.
    pub fn of(model: &Model) -> Option<Self> {
        Some(Self {
            idle: model.clip("idle")?,
            walk: model.clip("walk")?,
            run: model.clip("run"),
            jump: model.clip("jump"),
        })
    }
}

/// How the layers are driven.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drive {
    /// One clip at a fixed rate.
    Fixed { speed: f32 },
    /// Blended by speed and ground contact.
    Gait {
        gaits: Gaits,
        /// Speeds at which the walk and the run clips play at their own pace, m/s.
        walk_speed: f32,
        run_speed: f32,
        /// Shared stride phase of walk and run, 0..1, so their feet agree while blending.
        phase: f32,
        /// Weight of the jump clip, 0..=1.
        air: f32,
    },
}

/// A character's clips and their weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Animator {
    /// What is sampled and blended, in order: the first layer, then each next one blended in.
    pub layers: Vec<Layer>,
    drive: Drive,
}

/// Layer slots of a walking character.
const IDLE: usize = 0;
const WALK: usize = 1;
const RUN: usize = 2;
const JUMP: usize = 3;

impl Animator {
    /// Plays `clip` from `time` at `speed` times its pace, looped.
    pub fn fixed(clip: usize, time: f32, speed: f32) -> Self {
        Self {
            layers: vec![Layer {
                clip,
                time,
                weight: 1.0,
                looped: true,
            }],
            drive: Drive::Fixed { speed },
        }
    }

    /// Blends `gaits` by speed: the walk clip plays at its own pace at `walk_speed`, the run
    /// clip at `run_speed`. Starts standing.
    pub fn gait(gaits: Gaits, walk_speed: f32, run_speed: f32) -> Self {
        let layer = |clip, weight, looped| Layer {
            clip,
            time: 0.0,
            weight,
            looped,
        };
        Self {
            layers: vec![
                layer(gaits.idle, 1.0, true),
                layer(gaits.walk, 0.0, true),
                layer(gaits.run.unwrap_or(gaits.walk), 0.0, true),
                layer(gaits.jump.unwrap_or(gaits.idle), 0.0, false),
            ],
            drive: Drive::Gait {
                gaits,
                walk_speed: walk_speed.max(0.1),
                run_speed: run_speed.max(walk_speed.max(0.1) + 0.1),
                phase: 0.0,
                air: 0.0,
            },
        }
    }

    /// Advances a fixed clip by `dt` seconds.
    pub fn step_fixed(&mut self, model: &Model, dt: f32) {
        if let Drive::Fixed { speed } = self.drive {
            let layer = &mut self.layers[0];
            let duration = clip_length(model, layer.clip);
            layer.time = (layer.time + speed * dt).rem_euclid(duration);
        }
    }

    /// Advances a walking character by `dt`: `speed` is how fast it moves over the ground
    /// (m/s), `on_ground` whether it stands on something.
    pub fn step_gait(&mut self, model: &Model, dt: f32, speed: f32, on_ground: bool) {
        let Drive::Gait {
            gaits,
            walk_speed,
            run_speed,
            ref mut phase,
            ref mut air,
        } = self.drive
        else {
            return;
        };
        let speed = if speed.is_finite() {
            speed.max(0.0)
        } else {
            0.0
        };
        // Ground weights: idle -> walk up to the walk speed, walk -> run up to the run speed.
        let (idle, walk, run) = if speed <= walk_speed {
            let t = speed / walk_speed;
            (1.0 - t, t, 0.0)
        } else if gaits.run.is_some() {
            let t = ((speed - walk_speed) / (run_speed - walk_speed)).min(1.0);
            (0.0, 1.0 - t, t)
        } else {
            (0.0, 1.0, 0.0)
        };
        // Crossfade into the jump clip while airborne and out of it after landing.
        let was_airborne = *air > 0.0;
        *air = if gaits.jump.is_none() {
            0.0
        } else if on_ground {
            (*air - dt / LANDING).max(0.0)
        } else {
            (*air + dt / TAKE_OFF).min(1.0)
        };
        let jump_length = gaits.jump.map_or(1.0, |c| clip_length(model, c));
        let jump = &mut self.layers[JUMP];
        if !was_airborne && *air > 0.0 {
            jump.time = JUMP_START * jump_length;
        } else if on_ground {
            // The landing plays on to the clip's end while it fades out.
            jump.time = (jump.time + dt).min(jump_length);
        } else {
            jump.time = (jump.time + dt).min(JUMP_HOLD * jump_length);
        }
        // One stride phase for walk and run, at the pace of whichever dominates.
        let walk_length = clip_length(model, gaits.walk);
        let run_length = gaits.run.map_or(walk_length, |c| clip_length(model, c));
        let walk_rate = (speed / walk_speed).max(MIN_GAIT_RATE) / walk_length;
        let run_rate = (speed / run_speed).max(MIN_GAIT_RATE) / run_length;
        let moving = walk + run;
        let rate = if moving > 0.0 {
            (walk * walk_rate + run * run_rate) / moving
        } else {
            walk_rate
        };
        *phase = (*phase + rate * dt).rem_euclid(1.0);
        let ground = 1.0 - *air;
        let idle_length = clip_length(model, gaits.idle);
        let l = &mut self.layers;
        l[IDLE].time = (l[IDLE].time + dt).rem_euclid(idle_length);
        l[WALK].time = *phase * walk_length;
        l[RUN].time = *phase * run_length;
        l[IDLE].weight = idle * ground;
        l[WALK].weight = walk * ground;
        l[RUN].weight = run * ground;
        l[JUMP].weight = *air;
    }

    /// The layer with the most weight (what a test or the HUD calls "playing").
    pub fn dominant(&self) -> &Layer {
        let mut best = &self.layers[0];
        for l in &self.layers[1..] {
            if l.weight > best.weight {
                best = l;
            }
        }
        best
    }
}

/// A clip's length, never zero (a one-key clip still wraps).
fn clip_length(model: &Model, clip: usize) -> f32 {
    model
        .clips
        .get(clip)
        .map_or(1.0, |c| c.duration)
        .max(f32::EPSILON)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::builtin_model;

    fn walker() -> (std::sync::Arc<Model>, Animator) {
        let model = builtin_model("character").expect("built in");
        let gaits = Gaits::of(&model).expect("the character has idle and walk");
        (model, Animator::gait(gaits, 1.5, 6.0))
    }

    fn weights(a: &Animator) -> [f32; 4] {
        [0, 1, 2, 3].map(|i| a.layers[i].weight)
    }

    #[test]
    fn gait_weights_follow_speed_and_sum_to_one() {
        let (model, mut a) = walker();
        for (speed, dominant) in [
            (0.0, IDLE),
            (1.5, WALK),
            (3.0, WALK),
            (6.0, RUN),
            (9.0, RUN),
        ] {
            a.step_gait(&model, 1.0 / 120.0, speed, true);
            let w = weights(&a);
            let sum: f32 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-5, "weights {w:?} at {speed} m/s");
            assert_eq!(
                a.dominant().clip,
                a.layers[dominant].clip,
                "{w:?} at {speed}"
            );
        }
    }

    #[test]
    fn jump_fades_in_on_take_off_and_out_after_landing() {
        let (model, mut a) = walker();
        let dt = 1.0 / 120.0;
        a.step_gait(&model, dt, 3.0, false);
        let first = a.layers[JUMP].weight;
        assert!(
            first > 0.0 && first < 1.0,
            "a crossfade, not a cut: {first}"
        );
        for _ in 0..60 {
            a.step_gait(&model, dt, 3.0, false);
        }
        assert_eq!(a.layers[JUMP].weight, 1.0);
        let held = a.layers[JUMP].time;
        let length = model.clips[a.layers[JUMP].clip].duration;
        assert!(
            (held - JUMP_HOLD * length).abs() < 1e-5,
            "holds mid-air at {held}"
        );
        a.step_gait(&model, dt, 3.0, true);
        let landing = a.layers[JUMP].weight;
        assert!(landing > 0.9 && landing < 1.0, "{landing}");
        for _ in 0..60 {
            a.step_gait(&model, dt, 3.0, true);
        }
        assert_eq!(weights(&a)[JUMP], 0.0);
        let sum: f32 = weights(&a).iter().sum();
        assert!((sum - 1.0).abs() < 1e-5);
    }

    #[test]
    fn walk_and_run_share_one_stride_phase() {
        let (model, mut a) = walker();
        for _ in 0..37 {
            a.step_gait(&model, 1.0 / 60.0, 4.0, true);
        }
        let walk = &a.layers[WALK];
        let run = &a.layers[RUN];
        let walk_phase = walk.time / model.clips[walk.clip].duration;
        let run_phase = run.time / model.clips[run.clip].duration;
        assert!(
            (walk_phase - run_phase).abs() < 1e-5,
            "{walk_phase} vs {run_phase}"
        );
        assert!(walk_phase > 0.0);
    }

    #[test]
    fn odd_speeds_give_a_valid_blend() {
        let (model, mut a) = walker();
        for speed in [f32::NAN, f32::INFINITY, -3.0, 1e30] {
            a.step_gait(&model, 1.0 / 60.0, speed, true);
            let w = weights(&a);
            assert!(w.iter().all(|x| x.is_finite() && *x >= 0.0), "{w:?}");
            let sum: f32 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-5, "{w:?} at {speed}");
            assert!(a.layers.iter().all(|l| l.time.is_finite()));
        }
    }
}
