//! The renderer's shadow-map mode: fit each light's matrices to this frame's casters, then draw
//! the casters' depth into the maps before the light passes sample them.

use super::{begin_map_pass, Renderer, MAX_LIGHTS};
use crate::extract::{ExtractedFrame, LightKind};
use crate::render::culling::{light_reaches, Frustum};
use crate::render::shadow_map::{fit_sun, point_faces, MapLookup, MATRIX_STRIDE};
use crate::render::FramePass;

impl Renderer {
    /// Matrices and per-light lookups for this frame; maps allocated on first use.
    pub(super) fn prepare_maps(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &ExtractedFrame,
    ) {
        let lights = &frame.lights[..frame.lights.len().min(MAX_LIGHTS)];
        let points = lights
            .iter()
            .filter(|l| matches!(l.kind, LightKind::Point { .. }))
            .count();
        self.maps.ensure(device, points);
        self.map_matrices.clear();
        // Matrix 0 is always the sun's slot, so face layers start at 1.
        self.map_matrices.push(glam::Mat4::IDENTITY);
        let sun = lights.iter().find_map(|l| match l.kind {
            LightKind::Directional { to_light } => fit_sun(-to_light, self.caster_bounds()),
            LightKind::Point { .. } => None,
        });
        self.light_has_map.clear();
        for (light, gpu) in lights.iter().zip(self.light_scratch.iter_mut()) {
            let lookup = match light.kind {
                LightKind::Directional { .. } => match sun {
                    Some((m, offset)) => {
                        self.map_matrices[0] = m;
                        MapLookup {
                            kind: 1.0,
                            normal_offset: offset,
                            first_matrix: 0.0,
                        }
                    }
                    None => MapLookup::NONE,
                },
                LightKind::Point { position, range } => {
                    let first = self.map_matrices.len();
                    let (faces, offset) = point_faces(position, range);
                    self.map_matrices.extend_from_slice(&faces);
                    MapLookup {
                        kind: 2.0,
                        normal_offset: offset,
                        first_matrix: first as f32,
                    }
                }
            };
            self.light_has_map.push(lookup.kind != MapLookup::NONE.kind);
            gpu.params[1] = lookup.kind;
            gpu.params[2] = lookup.normal_offset;
            gpu.params[3] = lookup.first_matrix;
        }
        self.maps.write_matrices(queue, &self.map_matrices);
    }

    /// Bounding spheres of every shadow caster this frame.
    fn caster_bounds(&self) -> impl Iterator<Item = (glam::Vec3, f32)> + '_ {
        let statics = self
            .slots
            .iter()
            .flat_map(|s| s.casters.clone())
            .filter_map(|i| self.bounds_scratch.get(i as usize).copied());
        let deforming = self
            .deform_draws
            .iter()
            .filter_map(|&(key, _)| self.deform.get(key)?.as_ref().map(|d| d.bounds));
        let skinned = self
            .skinned_draws
            .iter()
            .filter_map(|&(key, _)| self.skinned.get(key)?.as_ref().map(|c| c.bounds));
        statics.chain(deforming).chain(skinned)
    }

    /// One depth pass per matrix: the sun's map, then each point light's six faces. A caster is
    /// drawn into a face only if it is in the light's range and the face's frustum.
    pub(super) fn map_passes(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        frame: &ExtractedFrame,
    ) {
        let lights = &frame.lights[..frame.lights.len().min(MAX_LIGHTS)];
        let mut first_face = 1;
        for (index, light) in lights.iter().enumerate() {
            // Lights whose lookup got no map (a sun without casters) have nothing to draw.
            if !self.light_has_map.get(index).copied().unwrap_or(false) {
                continue;
            }
            match light.kind {
                LightKind::Directional { .. } => self.map_pass(encoder, 0, None),
                LightKind::Point { .. } => {
                    for face in 0..6 {
                        self.map_pass(encoder, first_face + face, Some(&light.kind));
                    }
                    first_face += 6;
                }
            }
        }
    }

    fn map_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        matrix: usize,
        light: Option<&LightKind>,
    ) {
        let Some(target) = self.maps.target(matrix) else {
            return;
        };
        let face = Frustum::from_clip_from_world(self.map_matrices[matrix]);
        let label = FramePass::ShadowMap.label();
        let ts = self.timer.as_mut().and_then(|t| t.writes(label));
        let visible = |(centre, radius): (glam::Vec3, f32)| {
            light.is_none_or(|l| {
                light_reaches(l, centre, radius) && face.sees_sphere(centre, radius)
            })
        };
        let mut pass = begin_map_pass(encoder, target, ts);
        pass.set_bind_group(0, &self.scene_bind_group, &[0]);
        pass.set_bind_group(
            1,
            &self.maps.caster_bind_group,
            &[(matrix as u64 * MATRIX_STRIDE) as u32],
        );
        pass.set_pipeline(&self.maps.static_pipeline);
        self.meshes.bind_surfaces(&mut pass, &self.instances);
        for (slot, instances) in self.slots.iter().enumerate() {
            for i in instances.casters.clone() {
                if self
                    .bounds_scratch
                    .get(i as usize)
                    .copied()
                    .is_some_and(visible)
                {
                    pass.draw_indexed(self.meshes.surface_ranges[slot].clone(), 0, i..i + 1);
                    self.stats.map_draws += 1;
                }
            }
        }
        pass.set_pipeline(&self.maps.deform_pipeline);
        for &(key, instance) in &self.deform_draws {
            let Some(Some(body)) = self.deform.get(key) else {
                continue;
            };
            if visible(body.bounds) {
                body.bind(&mut pass, &self.instances);
                pass.draw_indexed(0..body.surface_indices, 0, instance..instance + 1);
                self.stats.map_draws += 1;
            }
        }
        pass.set_pipeline(&self.maps.skinned_pipeline);
        for &(key, _) in &self.skinned_draws {
            let Some(Some(character)) = self.skinned.get(key) else {
                continue;
            };
            if visible(character.bounds) {
                character.bind(&mut pass);
                pass.draw_indexed(0..character.surface_indices, 0, 0..1);
                self.stats.map_draws += 1;
                self.stats.skinned_corners += u64::from(character.surface_indices);
            }
        }
        self.stats.passes += 1;
        self.stats.map_passes += 1;
    }
}
