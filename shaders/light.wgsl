// One light's additive pass: Lambert + Blinn-Phong where the stencil says unshadowed.

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> SurfaceOut {
    return surface_vertex(v, inst);
}

// Inverse-square falloff, smoothly cut to zero at the range (so culling by range is exact).
fn point_attenuation(distance: f32, range: f32) -> f32 {
    let x = clamp(1.0 - pow(distance / range, 4.0), 0.0, 1.0);
    return x * x / (distance * distance + 1.0);
}

@fragment
fn fs_main(s: SurfaceOut) -> @location(0) vec4<f32> {
    let n = normalize(s.world_normal);
    var l = light.position.xyz;
    var attenuation = 1.0;
    if (light.position.w > 0.5) {
        let to_light = light.position.xyz - s.world_pos;
        let distance = length(to_light);
        l = to_light / max(distance, 1e-4);
        attenuation = point_attenuation(distance, light.params.x);
    }
    let v = normalize(globals.eye.xyz - s.world_pos);
    let h = normalize(l + v);
    let n_dot_l = dot(n, l);
    let diffuse = max(n_dot_l, 0.0);
    let specular = s.material.y * pow(max(dot(n, h), 0.0), SHININESS) * step(0.0, n_dot_l);
    let radiance = light.radiance.rgb * attenuation;
    return vec4<f32>((surface_albedo(s) * diffuse + specular) * radiance, 1.0);
}

@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> SurfaceOut {
    return deform_surface_vertex(v, inst);
}
