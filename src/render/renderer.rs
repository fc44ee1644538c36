//! The frame renderer: depth + ambient, then per light its stencil shadow volumes and an
//! additive lighting pass masked by the stencil, then tone mapping into the caller's view.

use super::culling::{light_reaches, light_scissor, Frustum};
use super::deform::DeformGpu;
use super::gpu_mesh::{GpuMeshes, MESH_SLOTS};
use super::lines::LineGpu;
use super::passes::{FramePass, PassStats};
use super::pipelines::Pipelines;
use super::shadow_map::{ShadowMode, MAX_SHADOW_MATRICES};
use super::shadow_map_gpu::ShadowMapGpu;
use super::skinned::SkinGpu;
use super::targets::{FrameTargets, SAMPLES};
use super::terrain::GpuTerrain;
use super::timer::PassTimer;
use crate::extract::{
    ExtractedFrame, ExtractedInstance, GpuGlobals, GpuInstance, GpuLight, LIGHT_UNIFORM_STRIDE,
};
use glam::{Mat4, Vec3};
use std::ops::Range;
use std::sync::Arc;

mod maps;
mod skinned;

/// Exposure curve shared with `tone_map` in `shaders/tonemap.wgsl`.
pub fn tone_map(c: Vec3) -> Vec3 {
    Vec3::ONE - Vec3::new((-c.x).exp(), (-c.y).exp(), (-c.z).exp())
}

/// Most lights drawn in one frame (the sun plus seven point lights).
pub const MAX_LIGHTS: usize = 8;

/// Instances of one mesh in this frame: casters first, so a volume draw is one range.
#[derive(Clone, Debug, Default)]
struct SlotInstances {
    all: Range<u32>,
    casters: Range<u32>,
}

/// Owns pipelines and buffers; draws frames into a caller's colour view.
pub struct Renderer {
    output_format: wgpu::TextureFormat,
    samples: u32,
    pipelines: Pipelines,
    tonemap_layout: wgpu::BindGroupLayout,
    globals: wgpu::Buffer,
    lights: wgpu::Buffer,
    scene_bind_group: wgpu::BindGroup,
    meshes: GpuMeshes,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    // Reused every frame, so drawing allocates nothing once a scene runs.
    instance_scratch: Vec<GpuInstance>,
    bounds_scratch: Vec<(Vec3, f32)>,
    light_scratch: Vec<GpuLight>,
    slots: [SlotInstances; MESH_SLOTS],
    targets: Option<FrameTargets>,
    stats: PassStats,
    /// Per deforming body (by its key): buffers built on first sight.
    deform: Vec<Option<DeformGpu>>,
    /// This frame's deforming bodies: (key, instance index).
    deform_draws: Vec<(usize, u32)>,
    /// Per skinned character (by its key): buffers built on first sight.
    skinned: Vec<Option<SkinGpu>>,
    /// This frame's skinned characters: key, and whether the view sees it (else it only casts).
    skinned_draws: Vec<(usize, bool)>,
    /// Characters the last upload left out: out of view, casting nothing into it.
    skinned_skipped: u32,
    skin_layout: wgpu::BindGroupLayout,
    /// The terrain's mesh, built when a frame first brings its grid.
    terrain: Option<GpuTerrain>,
    /// This frame's terrain instance, if it has terrain.
    terrain_draw: Option<u32>,
    shadow_mode: ShadowMode,
    maps: ShadowMapGpu,
    /// This frame's shadow-map matrices (sun first, then six per point light).
    map_matrices: Vec<Mat4>,
    /// Per light of this frame: whether shadow-map mode gave it a map to draw (CPU state, not
    /// read back from the GPU layout).
    light_has_map: Vec<bool>,
    /// Per-pass GPU timing, when a benchmark or the HUD asked for it.
    timer: Option<PassTimer>,
    /// The HUD's timing: read without waiting.
    timer_async: bool,
    /// GPU milliseconds of the last frame whose timestamps came back.
    gpu_ms: Option<f64>,
    /// Debug overlay lines.
    lines: LineGpu,
}

fn uniform_entry(binding: u32, dynamic: bool, size: u64) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: wgpu::BufferSize::new(size),
        },
        count: None,
    }
}

impl Renderer {
    /// Builds pipelines for output targets of `output_format` (an sRGB format gives correct
    /// output), 4x multisampled.
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Self {
        Self::with_samples(device, output_format, SAMPLES)
    }

    /// The same with `samples` per pixel: 1, or 4 (anything else is taken as 4).
    pub fn with_samples(
        device: &wgpu::Device,
        output_format: wgpu::TextureFormat,
        samples: u32,
    ) -> Self {
        let samples = if samples == 1 { 1 } else { SAMPLES };
        let globals_size = std::mem::size_of::<GpuGlobals>() as u64;
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: globals_size,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let lights = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lights"),
            size: LIGHT_UNIFORM_STRIDE * MAX_LIGHTS as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // The shader reads only the first 48 bytes of a light; the rest is stride padding.
        let light_binding_size = 48;
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                uniform_entry(0, false, globals_size),
                uniform_entry(1, true, light_binding_size),
            ],
        });
        let scene_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: &lights,
                        offset: 0,
                        size: wgpu::BufferSize::new(light_binding_size),
                    }),
                },
            ],
        });
        let tonemap_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tonemap"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let skin_layout = super::skinned::skin_layout(device);
        let maps = ShadowMapGpu::new(device, &scene_layout, &skin_layout);
        let lines = LineGpu::new(device, &scene_layout, samples);
        let pipelines = Pipelines::new(
            device,
            &scene_layout,
            &maps.lookup_layout,
            &skin_layout,
            &tonemap_layout,
            output_format,
            samples,
        );
        let instance_capacity = 64;
        Self {
            output_format,
            samples,
            pipelines,
            tonemap_layout,
            globals,
            lights,
            scene_bind_group,
            meshes: GpuMeshes::new(device),
            instances: instance_buffer(device, instance_capacity),
            instance_capacity,
            instance_scratch: Vec::with_capacity(instance_capacity),
            bounds_scratch: Vec::with_capacity(instance_capacity),
            light_scratch: Vec::with_capacity(MAX_LIGHTS),
            slots: Default::default(),
            targets: None,
            stats: PassStats::default(),
            deform: Vec::new(),
            deform_draws: Vec::new(),
            skinned: Vec::new(),
            skinned_draws: Vec::new(),
            skinned_skipped: 0,
            skin_layout,
            terrain: None,
            terrain_draw: None,
            shadow_mode: ShadowMode::default(),
            maps,
            map_matrices: Vec::with_capacity(MAX_SHADOW_MATRICES),
            light_has_map: Vec::with_capacity(MAX_LIGHTS),
            timer: None,
            timer_async: false,
            gpu_ms: None,
            lines,
        }
    }

    /// Samples per pixel of the scene targets.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The output format the pipelines were built for.
    pub fn output_format(&self) -> wgpu::TextureFormat {
        self.output_format
    }

    /// Switches between stencil shadow volumes and shadow maps (from the next frame on).
    pub fn set_shadow_mode(&mut self, mode: ShadowMode) {
        self.shadow_mode = mode;
    }

    /// Times every pass of the following frames (see [`Renderer::pass_times`]); false when the
    /// device has no timestamp queries.
    pub fn enable_pass_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer = PassTimer::new(device, queue);
        self.timer.is_some()
    }

    /// Times frames on the GPU for a HUD, never waiting (see [`Renderer::gpu_ms`]); false when
    /// the device has no timestamp queries.
    pub fn enable_gpu_ms(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer_async = self.enable_pass_timing(device, queue);
        self.timer_async
    }

    /// GPU milliseconds of a recent frame (all passes), once one has come back.
    pub fn gpu_ms(&self) -> Option<f64> {
        self.gpu_ms
    }

    /// GPU milliseconds of each pass of the last frame, waiting for it to finish.
    pub fn pass_times(&self, device: &wgpu::Device) -> Result<Vec<(&'static str, f64)>, String> {
        self.timer
            .as_ref()
            .map_or(Ok(Vec::new()), |t| t.read(device))
    }

    fn timestamps(&mut self, pass: FramePass) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        self.timer.as_mut()?.writes(pass.label())
    }

    /// How shadows are made.
    pub fn shadow_mode(&self) -> ShadowMode {
        self.shadow_mode
    }

    /// What the last frame drew and skipped.
    pub fn stats(&self) -> &PassStats {
        &self.stats
    }

    /// Shadow-volume geometry sizes: (cap triangles, edge quads) per caster mesh.
    pub fn volume_sizes(&self) -> [(usize, usize); MESH_SLOTS] {
        self.meshes.volume_sizes
    }

    /// (surface triangles, volume cap triangles, volume edge quads) of a built-in mesh.
    pub fn mesh_sizes(&self, kind: crate::extract::MeshKind) -> (usize, usize, usize) {
        let slot = GpuMeshes::slot(kind);
        let (caps, quads) = self.meshes.volume_sizes[slot];
        (self.meshes.surface_ranges[slot].len() / 3, caps, quads)
    }

    /// (cap triangles, edge quads) of each deforming body's volume, by key.
    pub fn deform_volume_sizes(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.deform.iter().flatten().map(|d| d.volume_size)
    }

    /// Draws `frame` into `target` (of `width` x `height` pixels). A zero-sized target draws
    /// nothing: a collapsed canvas is not an error.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &ExtractedFrame,
        target: &wgpu::TextureView,
        (width, height): (u32, u32),
    ) {
        if width == 0 || height == 0 {
            return;
        }
        if self.targets.as_ref().map(|t| t.size) != Some((width, height)) {
            self.targets = Some(FrameTargets::new(
                device,
                &self.tonemap_layout,
                (width, height),
                self.samples,
            ));
        }
        self.upload(device, queue, frame);
        // Taken out for the frame so the passes can borrow `self` mutably beside it.
        let Some(targets) = self.targets.take() else {
            return;
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("frame"),
        });
        self.stats = PassStats {
            characters_skinned: self.skinned_draws.len() as u32,
            characters_skipped: self.skinned_skipped,
            ..PassStats::default()
        };
        if let Some(t) = &mut self.timer {
            if self.timer_async {
                // Some adapters (SwiftShader) answer timestamps with zero: such a reading
                // clears the number, so the HUD shows CPU time rather than 0 ms or a stale one.
                if let Some(ms) = t.take_total() {
                    self.gpu_ms = (ms > 0.0).then_some(ms);
                }
            }
            t.begin_frame();
        }
        self.ambient_pass(&mut encoder, &targets, frame);
        if self.shadow_mode == ShadowMode::Maps {
            self.map_passes(&mut encoder, frame);
        }
        let frustum = Frustum::from_clip_from_world(frame.camera.clip_from_world);
        for (index, light) in frame.lights.iter().take(MAX_LIGHTS).enumerate() {
            let visible = light.radiance.max_element() > 0.0 && frustum.sees_light(&light.kind);
            let scissor = visible
                .then(|| light_scissor(frame.camera.clip_from_world, &light.kind, (width, height)))
                .flatten();
            let Some(scissor) = scissor else {
                self.stats.lights_skipped += 1;
                continue;
            };
            self.light_pass(
                &mut encoder,
                &targets,
                &frustum,
                index,
                &light.kind,
                scissor,
            );
        }
        self.overlay_pass(&mut encoder, &targets);
        self.tonemap_pass(&mut encoder, &targets, target);
        if let Some(t) = &self.timer {
            t.resolve(&mut encoder);
        }
        queue.submit([encoder.finish()]);
        self.targets = Some(targets);
        if let (Some(t), true) = (&mut self.timer, self.timer_async) {
            t.request();
        }
    }

    fn ambient_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &FrameTargets,
        frame: &ExtractedFrame,
    ) {
        let sky = frame.ambient.sky;
        let clear = wgpu::Color {
            r: f64::from(sky.x),
            g: f64::from(sky.y),
            b: f64::from(sky.z),
            a: 1.0,
        };
        let ts = self.timestamps(FramePass::Ambient);
        let mut pass =
            begin_scene_pass(encoder, targets, FramePass::Ambient, Some(clear), true, ts);
        pass.set_bind_group(0, &self.scene_bind_group, &[0]);
        self.draw_surfaces(&mut pass, false);
        pass.set_pipeline(&self.pipelines.sky);
        pass.draw(0..3, 0..1);
        self.stats.passes += 1;
    }

    /// Every surface, static then deforming: ambient pipelines, or the light's when `lit`.
    fn draw_surfaces(&mut self, pass: &mut wgpu::RenderPass<'_>, lit: bool) {
        let p = &self.pipelines;
        let (fixed, deforming) = match lit {
            false => (&p.ambient, &p.deform_ambient),
            true => (&p.light, &p.deform_light),
        };
        pass.set_pipeline(fixed);
        self.meshes.bind_surfaces(pass, &self.instances);
        for (slot, instances) in self.slots.iter().enumerate() {
            if !instances.all.is_empty() {
                pass.draw_indexed(
                    self.meshes.surface_ranges[slot].clone(),
                    0,
                    instances.all.clone(),
                );
                self.stats.surface_draws += 1;
            }
        }
        if let (Some(terrain), Some(instance)) = (&self.terrain, self.terrain_draw) {
            terrain.bind(pass, &self.instances);
            pass.draw_indexed(0..terrain.index_count, 0, instance..instance + 1);
            self.stats.surface_draws += 1;
        }
        pass.set_pipeline(deforming);
        for &(key, instance) in &self.deform_draws {
            if let Some(Some(body)) = self.deform.get(key) {
                body.bind(pass, &self.instances);
                pass.draw_indexed(0..body.surface_indices, 0, instance..instance + 1);
                self.stats.surface_draws += 1;
            }
        }
        self.draw_skinned_surfaces(pass, lit);
    }

    fn light_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &FrameTargets,
        frustum: &Frustum,
        index: usize,
        light: &crate::extract::LightKind,
        (x, y, w, h): (u32, u32, u32, u32),
    ) {
        let offset = (index as u64 * LIGHT_UNIFORM_STRIDE) as u32;
        let ts = self.timestamps(FramePass::Light(index));
        let mut pass = begin_scene_pass(encoder, targets, FramePass::Light(index), None, false, ts);
        pass.set_bind_group(0, &self.scene_bind_group, &[offset]);
        pass.set_bind_group(1, &self.maps.lookup, &[]);
        // A point light touches only the pixels of its range: volumes and shading stay inside.
        pass.set_scissor_rect(x, y, w, h);
        self.stats.light_pixels += u64::from(w) * u64::from(h);
        if self.shadow_mode == ShadowMode::Volumes {
            self.draw_volumes(&mut pass, frustum, light);
        }
        // 2. The light, added where the stencil is still zero (always, with shadow maps).
        pass.set_stencil_reference(0);
        self.draw_surfaces(&mut pass, true);
        self.stats.passes += 1;
        self.stats.lights_drawn += 1;
    }

    /// 1. Shadow volumes into the stencil (cleared to zero by the pass).
    fn draw_volumes(
        &mut self,
        pass: &mut wgpu::RenderPass<'_>,
        frustum: &Frustum,
        light: &crate::extract::LightKind,
    ) {
        pass.set_pipeline(&self.pipelines.volume);
        self.meshes.bind_volumes(pass, &self.instances);
        for (slot, instances) in self.slots.iter().enumerate() {
            let Some(indices) = self.meshes.volume_ranges[slot].clone() else {
                continue;
            };
            for i in instances.casters.clone() {
                let (centre, radius) = self.bounds_scratch[i as usize];
                if light_reaches(light, centre, radius)
                    && frustum.sees_volume(centre, radius, light)
                {
                    pass.draw_indexed(indices.clone(), 0, i..i + 1);
                    self.stats.volume_draws += 1;
                } else {
                    self.stats.volumes_culled += 1;
                }
            }
        }
        pass.set_pipeline(&self.pipelines.deform_volume);
        for &(key, instance) in &self.deform_draws {
            let Some(Some(body)) = self.deform.get(key) else {
                continue;
            };
            let Some(count) = body.volume_indices else {
                continue;
            };
            let (centre, radius) = body.bounds;
            if light_reaches(light, centre, radius) && frustum.sees_volume(centre, radius, light) {
                body.bind(pass, &self.instances);
                pass.draw_indexed(0..count, 0, instance..instance + 1);
                self.stats.volume_draws += 1;
            } else {
                self.stats.volumes_culled += 1;
            }
        }
        self.draw_skinned_volumes(pass, frustum, light);
    }

    /// Debug lines over the scene, then the samples resolved to one per pixel.
    fn overlay_pass(&mut self, encoder: &mut wgpu::CommandEncoder, targets: &FrameTargets) {
        let timestamp_writes = self.timestamps(FramePass::Overlay);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(FramePass::Overlay.label()),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.hdr,
                depth_slice: None,
                resolve_target: targets.resolved.as_ref(),
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    // With one sample the tone mapping reads this very target.
                    store: match targets.resolved {
                        Some(_) => wgpu::StoreOp::Discard,
                        None => wgpu::StoreOp::Store,
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Load,
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.scene_bind_group, &[0]);
        self.lines.draw(&mut pass);
        self.stats.overlay_lines = self.lines.count();
        self.stats.passes += 1;
    }

    fn tonemap_pass(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        targets: &FrameTargets,
        output: &wgpu::TextureView,
    ) {
        let timestamp_writes = self.timestamps(FramePass::Tonemap);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(FramePass::Tonemap.label()),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: output,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipelines.tonemap);
        pass.set_bind_group(0, &targets.tonemap_bind_group, &[]);
        pass.draw(0..3, 0..1);
        self.stats.passes += 1;
    }

    /// Writes globals, lights and instances (grouped by mesh, casters first) to the GPU,
    /// growing the instance buffer only when a frame has more instances than ever before.
    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &ExtractedFrame) {
        queue.write_buffer(
            &self.globals,
            0,
            bytemuck::bytes_of(&frame.globals_to_gpu()),
        );
        self.instance_scratch.clear();
        self.bounds_scratch.clear();
        for (slot, instances) in self.slots.iter_mut().enumerate() {
            let start = self.instance_scratch.len() as u32;
            for casters in [true, false] {
                let chosen = frame
                    .instances
                    .iter()
                    .filter(|i| GpuMeshes::slot(i.mesh) == slot && i.casts_shadow == casters);
                for instance in chosen {
                    self.instance_scratch.push(instance.to_gpu());
                    self.bounds_scratch
                        .push(GpuMeshes::bounding_sphere(instance));
                }
                if casters {
                    instances.casters = start..self.instance_scratch.len() as u32;
                }
            }
            instances.all = start..self.instance_scratch.len() as u32;
        }
        self.upload_deformables(device, queue, frame);
        self.upload_characters(device, queue, frame);
        self.lines.upload(device, queue, &frame.lines);
        self.upload_terrain(device, frame);
        if self.instance_scratch.len() > self.instance_capacity {
            self.instance_capacity = self.instance_scratch.len().next_power_of_two();
            self.instances = instance_buffer(device, self.instance_capacity);
        }
        queue.write_buffer(
            &self.instances,
            0,
            bytemuck::cast_slice(&self.instance_scratch),
        );
        self.light_scratch.clear();
        self.light_scratch
            .extend(frame.lights.iter().take(MAX_LIGHTS).map(|l| l.to_gpu()));
        if self.shadow_mode == ShadowMode::Maps {
            self.prepare_maps(device, queue, frame);
        }
        queue.write_buffer(&self.lights, 0, bytemuck::cast_slice(&self.light_scratch));
    }
}

impl Renderer {
    /// Builds the terrain mesh when the frame's grid is new, and appends its instance.
    fn upload_terrain(&mut self, device: &wgpu::Device, frame: &ExtractedFrame) {
        self.terrain_draw = None;
        let Some(t) = &frame.terrain else {
            return;
        };
        if !self
            .terrain
            .as_ref()
            .is_some_and(|g| Arc::ptr_eq(&g.grid.heights, &t.grid.heights))
        {
            self.terrain = Some(GpuTerrain::new(device, t.grid.clone()));
        }
        self.terrain_draw = Some(self.instance_scratch.len() as u32);
        let instance = ExtractedInstance {
            mesh: crate::extract::MeshKind::Plane,
            world_from_local: glam::Mat4::IDENTITY,
            albedo: t.albedo,
            checker_tile: t.checker_tile,
            specular: t.specular,
            casts_shadow: false,
        };
        self.instance_scratch.push(instance.to_gpu());
    }

    /// Builds buffers for bodies seen for the first time, refills every body's corners, and
    /// appends one instance per body (identity transform; albedo, normal mode, sphere centre).
    fn upload_deformables(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &ExtractedFrame,
    ) {
        self.deform_draws.clear();
        for body in &frame.deformables {
            let Some(positions) = frame.deform_positions.get(body.positions.clone()) else {
                continue;
            };
            if self.deform.len() <= body.key {
                self.deform.resize_with(body.key + 1, || None);
            }
            // A body's indices must stay inside its positions, or it is not drawn.
            let needed = body
                .triangles
                .iter()
                .flatten()
                .max()
                .map_or(0, |&i| i as usize + 1);
            if positions.len() < needed {
                continue;
            }
            let slot = &mut self.deform[body.key];
            if slot
                .as_ref()
                .is_some_and(|g| !Arc::ptr_eq(&g.triangles, &body.triangles))
            {
                // Another body took this key (a new scene): build its own buffers.
                *slot = None;
            }
            let gpu = slot.get_or_insert_with(|| DeformGpu::new(device, body, positions));
            gpu.update(queue, body, positions);
            self.deform_draws
                .push((body.key, self.instance_scratch.len() as u32));
            self.instance_scratch.push(body.to_gpu());
        }
    }
}

fn begin_scene_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    targets: &FrameTargets,
    kind: FramePass,
    clear_color: Option<wgpu::Color>,
    clear_depth: bool,
    timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    let load_color = clear_color.map_or(wgpu::LoadOp::Load, wgpu::LoadOp::Clear);
    let load_depth = if clear_depth {
        wgpu::LoadOp::Clear(1.0)
    } else {
        wgpu::LoadOp::Load
    };
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(kind.label()),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &targets.hdr,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: load_color,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: &targets.depth,
            depth_ops: Some(wgpu::Operations {
                load: load_depth,
                store: wgpu::StoreOp::Store,
            }),
            // Every light starts from a zero count.
            stencil_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0),
                store: wgpu::StoreOp::Discard,
            }),
        }),
        timestamp_writes,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A depth-only pass into one shadow map, cleared to the far plane.
fn begin_map_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    target: &wgpu::TextureView,
    timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(FramePass::ShadowMap.label()),
        color_attachments: &[],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: target,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: wgpu::StoreOp::Store,
            }),
            stencil_ops: None,
        }),
        timestamp_writes,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("instances"),
        size: (capacity * std::mem::size_of::<GpuInstance>()) as u64,
        usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}
