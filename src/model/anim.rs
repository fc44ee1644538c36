//! Sampling clips into poses and blending poses; nothing here allocates once a pose exists.

use super::{Channel, Clip, Interpolation, Property};
use glam::{Quat, Vec3, Vec4};

/// A node transform: translation, rotation, scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation (unit quaternion).
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

/// Every node's local transform at one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// By node index.
    pub nodes: Vec<Trs>,
}

impl Pose {
    /// Copies `other` into this pose (same model: no allocation).
    pub fn copy_from(&mut self, other: &Pose) {
        self.nodes.clone_from(&other.nodes);
    }

    /// Moves this pose towards `other` by `weight` (0: unchanged, 1: `other`): translations and
    /// scales in straight lines, rotations by slerp on the shorter arc.
    pub fn blend_towards(&mut self, other: &Pose, weight: f32) {
        let w = weight.clamp(0.0, 1.0);
        for (a, b) in self.nodes.iter_mut().zip(&other.nodes) {
            a.translation = a.translation.lerp(b.translation, w);
            a.scale = a.scale.lerp(b.scale, w);
            a.rotation = a.rotation.slerp(b.rotation, w).normalize();
        }
    }
}

/// Where `t` falls among `times`: the key before it, the key after it, and the fraction of the
/// way between them (clamped to the first and last key outside the range).
fn bracket(times: &[f32], t: f32) -> (usize, usize, f32, f32) {
    let last = times.len().saturating_sub(1);
    if times.len() < 2 || t <= times[0] {
        return (0, 0, 0.0, 0.0);
    }
    if t >= times[last] {
        return (last, last, 0.0, 0.0);
    }
    // The first key after t; 1..=last here.
    let next = times.partition_point(|&k| k <= t);
    let prev = next - 1;
    let span = times[next] - times[prev];
    let s = if span > 0.0 {
        (t - times[prev]) / span
    } else {
        0.0
    };
    (prev, next, s, span)
}

impl Channel {
    /// The channel's value at time `t` (seconds; clamped to its keys).
    pub fn sample(&self, t: f32) -> Vec4 {
        let (a, b, s, span) = bracket(&self.times, t);
        let rotation = self.property == Property::Rotation;
        match self.interpolation {
            Interpolation::Step => self.values[a],
            Interpolation::Linear if rotation => {
                let qa = Quat::from_vec4(self.values[a]);
                let qb = Quat::from_vec4(self.values[b]);
                Vec4::from(qa.slerp(qb, s).normalize())
            }
            Interpolation::Linear => self.values[a].lerp(self.values[b], s),
            Interpolation::CubicSpline => {
                // Three values per key: in-tangent, value, out-tangent.
                let (va, vb) = (self.values[3 * a + 1], self.values[3 * b + 1]);
                let (out_a, in_b) = (self.values[3 * a + 2] * span, self.values[3 * b] * span);
                let (s2, s3) = (s * s, s * s * s);
                let v = va * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + out_a * (s3 - 2.0 * s2 + s)
                    + vb * (-2.0 * s3 + 3.0 * s2)
                    + in_b * (s3 - s2);
                match rotation {
                    true => v.normalize_or(Vec4::W),
                    false => v,
                }
            }
        }
    }
}

impl Clip {
    /// Writes the clip's animated properties at time `t` into `pose`; `looped` wraps `t` into
    /// the clip's duration, otherwise it is clamped there. Properties the clip does not animate
    /// keep what `pose` had.
    pub fn sample_into(&self, t: f32, looped: bool, pose: &mut Pose) {
        let t = if !t.is_finite() {
            0.0
        } else if looped && self.duration > 0.0 {
            t.rem_euclid(self.duration)
        } else {
            t.clamp(0.0, self.duration)
        };
        for channel in &self.channels {
            let Some(node) = pose.nodes.get_mut(channel.node) else {
                continue;
            };
            let v = channel.sample(t);
            match channel.property {
                Property::Translation => node.translation = v.truncate(),
                Property::Rotation => node.rotation = Quat::from_vec4(v),
                Property::Scale => node.scale = v.truncate(),
            }
        }
    }
}
