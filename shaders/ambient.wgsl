// Depth and ambient pass: lays down depth for every later pass and the hemisphere ambient.

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> SurfaceOut {
    return surface_vertex(v, inst);
}

// Jelly: a glassy rim (Schlick's Fresnel) reflecting the sky, plus a little light that
// scatters through the body, so the dark side never goes flat.
fn jelly_ambient(s: SurfaceOut, n: vec3<f32>, ambient: vec3<f32>) -> vec3<f32> {
    let v = normalize(globals.eye.xyz - s.world_pos);
    let fresnel = 0.04 + 0.96 * pow(1.0 - clamp(abs(dot(n, v)), 0.0, 1.0), 5.0);
    let reflected = mix(globals.horizon.rgb, globals.zenith.rgb, clamp(reflect(-v, n).y, 0.0, 1.0));
    let scattered = s.albedo * (ambient * 1.3 + 0.08 * globals.horizon.rgb);
    return mix(scattered, reflected, fresnel * 0.8);
}

@fragment
fn fs_main(s: SurfaceOut) -> @location(0) vec4<f32> {
    let n = normalize(s.world_normal);
    let ambient = mix(globals.ground.rgb, globals.sky.rgb, 0.5 + 0.5 * n.y);
    var c = surface_albedo(s) * ambient;
    if (is_jelly(s)) {
        c = jelly_ambient(s, n, ambient);
    }
    let t = fog_transmittance(s.world_pos);
    return vec4<f32>(c * t + globals.horizon.rgb * (1.0 - t), 1.0);
}

@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> SurfaceOut {
    return deform_surface_vertex(v, inst);
}

@vertex
fn vs_skinned(v: SkinVertexIn) -> SurfaceOut {
    return skinned_surface_vertex(v);
}
