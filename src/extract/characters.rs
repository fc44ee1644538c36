//! Characters into the frame: each one's clip sampled once (however many passes draw it) into
//! world-space joint matrices, reusing the frame's pose buffers.

use super::{ExtractedCharacter, ExtractedFrame};
use crate::game::Game;
use crate::model::{Pose, SkinScratch};
use glam::Vec3;

/// A character's reusable pose buffers.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct PoseScratch {
    pose: Option<Pose>,
    skin: SkinScratch,
}

pub(super) fn extract_characters(game: &Game, out: &mut ExtractedFrame) {
    out.characters.clear();
    out.joint_matrices.clear();
    if out.pose_scratch.len() < game.characters.len() {
        out.pose_scratch
            .resize_with(game.characters.len(), PoseScratch::default);
    }
    for (key, (c, scratch)) in game
        .characters
        .iter()
        .zip(&mut out.pose_scratch)
        .enumerate()
    {
        let model = &c.model;
        let Some(skin) = model.meshes[c.mesh].skinning.as_ref().map(|s| s.skin) else {
            continue;
        };
        let pose = scratch.pose.get_or_insert_with(|| model.rest_pose());
        if pose.nodes.len() != model.nodes.len() {
            *pose = model.rest_pose();
        }
        model.clips[c.clip].sample_into(c.time, true, pose);
        scratch.skin.pose(model, skin, pose);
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
