//! The renderer's skinned characters: buffers on first sight, joints every frame, and their
//! draws in the surface and volume passes (the shadow-map passes draw them in `maps.rs`).

use super::{light_reaches, Renderer};
use crate::extract::{ExtractedFrame, LightKind};
use crate::render::culling::Frustum;
use crate::render::skinned::SkinGpu;
use std::sync::Arc;

impl Renderer {
    /// Builds buffers for characters seen for the first time and writes every character's
    /// joints (this frame's pose) into its uniform.
    pub(super) fn upload_characters(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &ExtractedFrame,
    ) {
        self.skinned_draws.clear();
        self.skinned_skipped = 0;
        let frustum = Frustum::from_clip_from_world(frame.camera.clip_from_world);
        for character in &frame.characters {
            if !needed(frame, &frustum, character.bounds) {
                // Neither in view nor casting into it: no joints, no draws.
                self.skinned_skipped += 1;
                continue;
            }
            let Some(joints) = frame.joint_matrices.get(character.joints.clone()) else {
                continue;
            };
            if self.skinned.len() <= character.key {
                self.skinned.resize_with(character.key + 1, || None);
            }
            let slot = &mut self.skinned[character.key];
            let same = |g: &SkinGpu| {
                Arc::ptr_eq(&g.source.0, &character.model) && g.source.1 == character.mesh
            };
            if slot.as_ref().is_some_and(|g| !same(g)) {
                // Another model took this key (a new scene): build its own buffers.
                *slot = None;
            }
            if slot.is_none() {
                *slot = SkinGpu::new(device, &self.skin_layout, &character.model, character.mesh);
            }
            if let Some(gpu) = slot {
                gpu.update(
                    queue,
                    joints,
                    character.albedo,
                    character.specular,
                    character.bounds,
                );
                let (centre, radius) = character.bounds;
                let seen = frustum.sees_sphere(centre, radius);
                self.skinned_draws.push((character.key, seen));
            }
        }
    }

    /// Skinned surfaces in view: ambient pipeline, or the light's when `lit`.
    pub(super) fn draw_skinned_surfaces(&mut self, pass: &mut wgpu::RenderPass<'_>, lit: bool) {
        if self.skinned_draws.is_empty() {
            return;
        }
        pass.set_pipeline(match lit {
            false => &self.pipelines.skinned_ambient,
            true => &self.pipelines.skinned_light,
        });
        for &(key, seen) in &self.skinned_draws {
            if !seen {
                continue;
            }
            if let Some(Some(character)) = self.skinned.get(key) {
                character.bind(pass);
                pass.draw_indexed(0..character.surface_indices, 0, 0..1);
                self.stats.surface_draws += 1;
                self.stats.skinned_corners += u64::from(character.surface_indices);
            }
        }
    }

    /// Skinned shadow volumes, culled like the others.
    pub(super) fn draw_skinned_volumes(
        &mut self,
        pass: &mut wgpu::RenderPass<'_>,
        frustum: &Frustum,
        light: &LightKind,
    ) {
        if self.skinned_draws.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipelines.skinned_volume);
        for &(key, _) in &self.skinned_draws {
            let Some(Some(character)) = self.skinned.get(key) else {
                continue;
            };
            let Some(count) = character.volume_indices else {
                continue;
            };
            let (centre, radius) = character.bounds;
            if light_reaches(light, centre, radius) && frustum.sees_volume(centre, radius, light) {
                character.bind(pass);
                pass.draw_indexed(0..count, 0, 0..1);
                self.stats.volume_draws += 1;
                self.stats.skinned_corners += u64::from(count);
            } else {
                self.stats.volumes_culled += 1;
            }
        }
    }
}

/// Whether a character must be skinned this frame: the view sees it, or one of the lights that
/// light the view casts its shadow into the view.
fn needed(frame: &ExtractedFrame, frustum: &Frustum, (centre, radius): (glam::Vec3, f32)) -> bool {
    frustum.sees_sphere(centre, radius)
        || frame.lights.iter().take(super::MAX_LIGHTS).any(|l| {
            l.radiance.max_element() > 0.0
                && frustum.sees_light(&l.kind)
                && light_reaches(&l.kind, centre, radius)
                && frustum.sees_volume(centre, radius, &l.kind)
        })
}
