// One light's additive pass: Lambert + Blinn-Phong where the stencil says unshadowed, or, in
// the shadow-map mode, where the light's map says so (src/render/shadow_map.rs).

@group(1) @binding(0) var sun_map: texture_depth_2d;
@group(1) @binding(1) var face_maps: texture_depth_2d_array;
@group(1) @binding(2) var shadow_sampler: sampler_comparison;
@group(1) @binding(3) var<uniform> shadow_matrices: array<mat4x4<f32>, 48>;

// 1 where the light's shadow map sees `world` (params.y: 0 no map, 1 sun, 2 point faces;
// params.z: normal offset; params.w: first matrix), filtered over 2 x 2 texels.
fn map_visibility(world: vec3<f32>, n: vec3<f32>) -> f32 {
    let kind = light.params.y;
    if (kind < 0.5) {
        return 1.0;
    }
    var index = u32(light.params.w);
    var offset = light.params.z;
    if (kind > 1.5) {
        // The face by the major axis, in the order of point_faces: +x -x +y -y +z -z.
        let d = world - light.position.xyz;
        let a = abs(d);
        var face = 4u + select(1u, 0u, d.z > 0.0);
        if (a.x >= a.y && a.x >= a.z) {
            face = select(1u, 0u, d.x > 0.0);
        } else if (a.y >= a.z) {
            face = 2u + select(1u, 0u, d.y > 0.0);
        }
        index = index + face;
        offset = offset * length(d);
    }
    let p = shadow_matrices[index] * vec4<f32>(world + n * offset, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    // Beyond the farthest caster is as deep as the map goes; nearer than the nearest, unshadowed.
    let depth = clamp(ndc.z, 0.0, 1.0);
    if (kind < 1.5) {
        let seen = textureSampleCompareLevel(sun_map, shadow_sampler, uv, depth);
        let inside = all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0));
        return select(1.0, seen, inside);
    }
    return textureSampleCompareLevel(face_maps, shadow_sampler, uv, i32(index) - 1, depth);
}

const JELLY_SHININESS: f32 = 120.0;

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
    // Plain Lambert even on jelly: a wrapped term would light exactly the band where the
    // stencil volume cuts along triangle edges, and show the cut as a saw-tooth.
    let diffuse = max(n_dot_l, 0.0);
    let shininess = select(SHININESS, JELLY_SHININESS, is_jelly(s));
    let specular = s.material.y * pow(max(dot(n, h), 0.0), shininess) * step(0.0, n_dot_l);
    let visible = map_visibility(s.world_pos, n) * fog_transmittance(s.world_pos);
    let radiance = light.radiance.rgb * attenuation * visible;
    return vec4<f32>((surface_albedo(s) * diffuse + specular) * radiance, 1.0);
}

@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> SurfaceOut {
    return deform_surface_vertex(v, inst);
}

@vertex
fn vs_skinned(v: SkinVertexIn) -> SurfaceOut {
    return skinned_surface_vertex(v);
}
