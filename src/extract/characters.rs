//! Characters into the frame: each one's clip sampled once (however many passes draw it) into
//! world-space joint matrices, reusing the frame's pose buffers.

use super::{ExtractedCharacter, ExtractedFrame};
use crate::game::Animator;
use crate::game::Game;
use crate::model::{Model, Pose, SkinScratch};
use glam::Vec3;

/// A character's reusable pose buffers: the rest pose, the blended pose, one layer's sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct PoseScratch {
    poses: Option<[Pose; 3]>,
    skin: SkinScratch,
}

/// Samples the animator's layers and blends them into `pose` (each layer moves the pose
/// towards its sample by its share of the weight so far, so the weights act as a weighted
/// average whatever their order).
fn blend_layers(model: &Model, animator: &Animator, [rest, pose, layer]: &mut [Pose; 3]) {
    pose.copy_from(rest);
    let mut total = 0.0f32;
    for l in animator.layers.iter().filter(|l| l.weight > 0.0) {
        let Some(clip) = model.clips.get(l.clip) else {
            continue;
        };
        total += l.weight;
        if total == l.weight {
            clip.sample_into(l.time, l.looped, pose);
        } else {
            layer.copy_from(rest);
            clip.sample_into(l.time, l.looped, layer);
            pose.blend_towards(layer, l.weight / total);
        }
    }
}

pub(super) fn extract_characters(game: &Game, out: &mut ExtractedFrame) {
    out.characters.clear();
    out.joint_matrices.clear();
    let count = game.characters.len() + usize::from(game.avatar.is_some());
    if out.pose_scratch.len() < count {
        out.pose_scratch.resize_with(count, PoseScratch::default);
    }
    for (key, (c, scratch)) in game
        .avatar
        .iter()
        .chain(&game.characters)
        .zip(&mut out.pose_scratch)
        .enumerate()
    {
        let model = &c.model;
        let Some(skin) = model.meshes[c.mesh].skinning.as_ref().map(|s| s.skin) else {
            continue;
        };
        let poses = scratch
            .poses
            .get_or_insert_with(|| [(); 3].map(|_| model.rest_pose()));
        if poses[0].nodes.len() != model.nodes.len() {
            *poses = [(); 3].map(|_| model.rest_pose());
        }
        blend_layers(model, &c.animator, poses);
        scratch.skin.pose(model, skin, &poses[1]);
        let start = out.joint_matrices.len();
        out.joint_matrices
            .extend(scratch.skin.joints.iter().map(|j| c.world_from_model * *j));
        // Bounds from the joints' positions, grown by the widest part (half a metre covers
        // the character's boxes around their joints).
        let joints = &model.skins[skin].joints;
        let points = joints.iter().map(|&n| {
            c.world_from_model
                .transform_point3(scratch.skin.globals[n].transform_point3(Vec3::ZERO))
        });
        let (lo, hi) = points.fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
        let centre = (lo + hi) * 0.5;
        out.characters.push(ExtractedCharacter {
            key,
            model: std::sync::Arc::clone(model),
            mesh: c.mesh,
            joints: start..out.joint_matrices.len(),
            albedo: Vec3::ONE,
            specular: 0.25,
            bounds: (centre, (hi - lo).length() * 0.5 + 0.5),
        });
    }
}
