// Final pass: the linear HDR image through the exposure curve into the output target.

@group(0) @binding(0) var hdr: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle that covers the screen.
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

// Matches `tone_map` in src/render/renderer.rs.
fn tone_map(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(1.0) - exp(-c);
}

@fragment
fn fs_main(@builtin(position) pixel: vec4<f32>) -> @location(0) vec4<f32> {
    let c = textureLoad(hdr, vec2<i32>(pixel.xy), 0).rgb;
    return vec4<f32>(tone_map(c), 1.0);
}
