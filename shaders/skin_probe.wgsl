// Test probe: each skinned corner written as one texel of an Rgba32Float target (vertex i at
// column i % 256, row i / 256), so a test can read the GPU's skinning back and compare it with
// the CPU reference. The same `skinned_corner` as every pass.

struct ProbeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) world: vec3<f32>,
};

@vertex
fn vs_main(v: SkinVertexIn, @builtin(vertex_index) i: u32) -> ProbeOut {
    let x = f32(i % 256u) + 0.5;
    let y = f32(i / 256u) + 0.5;
    var out: ProbeOut;
    out.clip = vec4<f32>(x / 128.0 - 1.0, 1.0 - y / 128.0, 0.0, 1.0);
    out.world = skinned_corner(v).world;
    return out;
}

@fragment
fn fs_main(p: ProbeOut) -> @location(0) vec4<f32> {
    return vec4<f32>(p.world, 1.0);
}
