// The sky behind everything: drawn last in the ambient pass at the far plane, so only pixels
// no surface covered run it. Horizon to zenith, with a glow around the sun.

struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> SkyOut {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var out: SkyOut;
    out.ndc = uv * 2.0 - 1.0;
    // z = w: depth 1, which only the cleared far plane equals.
    out.clip = vec4<f32>(out.ndc, 1.0, 1.0);
    return out;
}

// The exposure curve of tonemap.wgsl and its inverse: the gradient is mixed in displayed
// colour, so a white horizon does not swamp a blue zenith (radiance grows without bound
// towards white).
fn shown(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(1.0) - exp(-c);
}

fn radiance(s: vec3<f32>) -> vec3<f32> {
    return -log(vec3<f32>(1.0) - min(s, vec3<f32>(0.999)));
}

fn sky_colour(dir: vec3<f32>) -> vec3<f32> {
    let up = clamp(dir.y, 0.0, 1.0);
    let t = pow(up, 0.6);
    var c = radiance(mix(shown(globals.horizon.rgb), shown(globals.zenith.rgb), t));
    // Below the horizon (beyond the ground's edge): the horizon, a little darker.
    c = c * mix(1.0, 0.85, smoothstep(0.0, 0.1, -dir.y));
    let towards_sun = max(dot(dir, globals.sun.xyz), 0.0);
    let glow = 0.6 * pow(towards_sun, 48.0) + 4.0 * smoothstep(0.9990, 0.9996, towards_sun);
    return c + vec3<f32>(1.0, 0.9, 0.75) * glow * globals.sun.w;
}

@fragment
fn fs_main(s: SkyOut) -> @location(0) vec4<f32> {
    // A point on the view ray (any depth inside the frustum will do).
    let p = globals.world_from_clip * vec4<f32>(s.ndc, 0.5, 1.0);
    let dir = normalize(p.xyz / p.w - globals.eye.xyz);
    return vec4<f32>(sky_colour(dir), 1.0);
}
