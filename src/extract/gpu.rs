//! GPU layouts of extracted data: `#[repr(C)]` Pod structs mirrored in `shaders/*.wgsl`.

use bytemuck::{Pod, Zeroable};

/// Per-frame uniforms. Mirrored by `Globals` in `shaders/lit.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuGlobals {
    /// View-projection, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position; w unused (1).
    pub eye: [f32; 4],
    /// Unit vector towards the sun; w unused.
    pub to_sun: [f32; 4],
    /// Linear sun radiance; w unused.
    pub sun_radiance: [f32; 4],
    /// Linear sky ambient; w unused.
    pub sky: [f32; 4],
    /// Linear ground ambient; w unused.
    pub ground: [f32; 4],
}

/// Per-instance vertex data. Mirrored by `InstanceIn` in `shaders/lit.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuInstance {
    /// Model matrix columns.
    pub world_from_local: [[f32; 4]; 4],
    /// Inverse-transpose of the model matrix, first three columns (w of each unused).
    pub normal_from_local: [[f32; 4]; 3],
    /// Linear albedo; a unused (1).
    pub albedo: [f32; 4],
    /// x: checker tile (0 = plain), y: specular strength, zw unused.
    pub material: [f32; 4],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_wgsl_structs() {
        // WGSL: mat4x4 (64) + 5 x vec4 (80); uniform structs round to 16.
        assert_eq!(std::mem::size_of::<GpuGlobals>(), 144);
        // Vertex attributes: 4 + 3 + 1 + 1 vec4s.
        assert_eq!(std::mem::size_of::<GpuInstance>(), 9 * 16);
        assert_eq!(std::mem::align_of::<GpuGlobals>(), 4);
    }
}
