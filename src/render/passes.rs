//! The passes of a frame, in order, and what each frame drew or skipped.

/// One render pass of a frame. The order of a frame is: `Ambient`, then `Light(i)` for each
/// light that can light something visible, then `Overlay` and `Tonemap`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FramePass {
    /// Depth and ambient light for every surface.
    Ambient,
    /// Shadow-map mode: one light's (or one point-light face's) caster depth.
    ShadowMap,
    /// Shadow volumes of light i into the stencil, then light i added where unshadowed.
    Light(usize),
    /// Debug lines over the scene, then the samples resolved to one per pixel.
    Overlay,
    /// HDR to the output target.
    Tonemap,
}

const LIGHT_LABELS: [&str; 8] = [
    "light 0", "light 1", "light 2", "light 3", "light 4", "light 5", "light 6", "light 7",
];

impl FramePass {
    /// Debug label (shows in GPU debuggers and error messages).
    pub fn label(self) -> &'static str {
        match self {
            Self::Ambient => "ambient",
            Self::ShadowMap => "shadow map",
            Self::Light(i) => LIGHT_LABELS.get(i).copied().unwrap_or("light"),
            Self::Overlay => "overlay",
            Self::Tonemap => "tonemap",
        }
    }
}

/// Counts of the last frame, so tests and benchmarks can see skipped work.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassStats {
    /// Render passes run.
    pub passes: u32,
    /// Lights drawn.
    pub lights_drawn: u32,
    /// Lights skipped: dark, or out of view.
    pub lights_skipped: u32,
    /// Shadow volumes drawn (one per caster per light).
    pub volume_draws: u32,
    /// Shadow volumes culled: out of the light's range, or unable to reach the view.
    pub volumes_culled: u32,
    /// Surface draw calls.
    pub surface_draws: u32,
    /// Pixels inside the light passes' scissor rectangles, summed over lights.
    pub light_pixels: u64,
    /// Shadow-map depth passes (one per sun, six per point light).
    pub map_passes: u32,
    /// Caster draws into shadow maps.
    pub map_draws: u32,
    /// Debug overlay lines drawn.
    pub overlay_lines: u32,
    /// Characters skinned this frame (their joints uploaded, drawn in some pass).
    pub characters_skinned: u32,
    /// Characters skipped: out of view and casting no shadow into it.
    pub characters_skipped: u32,
    /// Triangle corners the GPU skins: surfaces, shadow volumes and shadow-map depth, each
    /// pass that draws a character counted.
    pub skinned_corners: u64,
}
