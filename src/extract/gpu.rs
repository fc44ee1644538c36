//! GPU layouts of extracted data: `#[repr(C)]` Pod structs mirrored in `shaders/*.wgsl`.

use bytemuck::{Pod, Zeroable};

/// Per-frame uniforms. Mirrored by `Globals` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuGlobals {
    /// View-projection, column-major.
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position; w unused (1).
    pub eye: [f32; 4],
    /// Linear sky ambient; w unused.
    pub sky: [f32; 4],
    /// Linear ground ambient; w unused.
    pub ground: [f32; 4],
    /// Inverse of `clip_from_world`: the sky's view rays.
    pub world_from_clip: [[f32; 4]; 4],
    /// Sky radiance straight up; w unused.
    pub zenith: [f32; 4],
    /// Sky radiance at the horizon, also the fog's; w: fog density per metre.
    pub horizon: [f32; 4],
    /// Direction towards the sun; w: 1 where the sky draws its glow.
    pub sun: [f32; 4],
}

/// Bytes between lights in the light uniform buffer: the dynamic-offset alignment WebGPU
/// guarantees (`minUniformBufferOffsetAlignment` is at most 256).
pub const LIGHT_UNIFORM_STRIDE: u64 = 256;

/// One light, at a dynamic offset. Mirrored by `Light` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuLight {
    /// xyz: direction towards the light (w = 0) or its position (w = 1).
    pub position: [f32; 4],
    /// Linear radiance; w unused.
    pub radiance: [f32; 4],
    /// x: range of a point light; yzw unused.
    pub params: [f32; 4],
    /// Pads the struct to `LIGHT_UNIFORM_STRIDE` so lights can be written as one array.
    pub _pad: [[f32; 4]; 13],
}

/// One end of a debug line. Mirrored by `LineIn` in `shaders/lines.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct LineVertex {
    /// World position, metres.
    pub position: [f32; 3],
    /// Linear radiance (bright: lines are tone-mapped like everything else).
    pub color: [f32; 3],
}

/// `GpuInstance::material.z` of a deforming body: normals from each triangle.
pub const NORMALS_FACE: f32 = 0.0;
/// `material.z`: smooth normals computed on the CPU.
pub const NORMALS_SMOOTH: f32 = 1.0;
/// `material.z`: position minus the centre (in `normal_from_local[i].w`), signed per vertex.
pub const NORMALS_SPHERE: f32 = 2.0;
/// `material.w`: the jelly shading of closed bodies (rim light, scatter).
pub const SHADING_JELLY: f32 = 1.0;
/// `material.w`: plain shading; a deforming sheet's shadow volume is lifted off it.
pub const SHADING_SHEET: f32 = 0.0;

/// Per-instance vertex data. Mirrored by `InstanceIn` in `shaders/common.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuInstance {
    /// Model matrix columns.
    pub world_from_local: [[f32; 4]; 4],
    /// Inverse-transpose of the model matrix, first three columns; for a deforming body the
    /// `w`s hold its centre (for [`NORMALS_SPHERE`]), otherwise unused.
    pub normal_from_local: [[f32; 4]; 3],
    /// Linear albedo; a unused (1).
    pub albedo: [f32; 4],
    /// x: checker tile (0 = plain), y: specular strength, z: a deforming body's `NORMALS_*`,
    /// w: `SHADING_*`.
    pub material: [f32; 4],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_wgsl_structs() {
        // WGSL: mat4x4 (64) + 3 x vec4 (48); uniform structs round to 16.
        assert_eq!(std::mem::size_of::<GpuGlobals>(), 224);
        // Light: 3 x vec4 used, padded to one dynamic-offset stride.
        assert_eq!(std::mem::size_of::<GpuLight>() as u64, LIGHT_UNIFORM_STRIDE);
        // Vertex attributes: 4 + 3 + 1 + 1 vec4s.
        assert_eq!(std::mem::size_of::<GpuInstance>(), 9 * 16);
        assert_eq!(std::mem::align_of::<GpuGlobals>(), 4);
    }
}
