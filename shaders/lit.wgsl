// Forward lit pass: sun (Lambert + Blinn-Phong) and hemisphere ambient, with a world-space
// checker for the ground. Output is linear; the sRGB target encodes it.

// Mirrors GpuGlobals in src/extract/gpu.rs.
struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    to_sun: vec4<f32>,
    sun_radiance: vec4<f32>,
    sky: vec4<f32>,
    ground: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// Mirrors GpuVertex in src/render/mesh.rs.
struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// Mirrors GpuInstance in src/extract/gpu.rs.
struct InstanceIn {
    @location(2) world_from_local_0: vec4<f32>,
    @location(3) world_from_local_1: vec4<f32>,
    @location(4) world_from_local_2: vec4<f32>,
    @location(5) world_from_local_3: vec4<f32>,
    @location(6) normal_from_local_0: vec4<f32>,
    @location(7) normal_from_local_1: vec4<f32>,
    @location(8) normal_from_local_2: vec4<f32>,
    @location(9) albedo: vec4<f32>,
    @location(10) material: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    @location(3) material: vec4<f32>,
};

const EXPOSURE: f32 = 1.0;
const SHININESS: f32 = 48.0;
const CHECKER_DARKEN: f32 = 0.82;

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> VertexOut {
    let world_from_local = mat4x4<f32>(
        inst.world_from_local_0, inst.world_from_local_1,
        inst.world_from_local_2, inst.world_from_local_3);
    let normal_from_local = mat3x3<f32>(
        inst.normal_from_local_0.xyz, inst.normal_from_local_1.xyz, inst.normal_from_local_2.xyz);
    let world = world_from_local * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.clip_from_world * world;
    out.world_pos = world.xyz;
    out.world_normal = normal_from_local * v.normal;
    out.albedo = inst.albedo.rgb;
    out.material = inst.material;
    return out;
}

// Matches `tone_map` in src/render/renderer.rs (the clear colour goes through it too).
fn tone_map(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(1.0) - exp(-c * EXPOSURE);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.world_normal);
    var albedo = in.albedo;
    let tile = in.material.x;
    if (tile > 0.0) {
        let cell = floor(in.world_pos.xz / tile);
        let odd = (i32(cell.x) + i32(cell.y)) & 1;
        if (odd == 1) {
            albedo = albedo * CHECKER_DARKEN;
        }
    }
    let l = globals.to_sun.xyz;
    let v = normalize(globals.eye.xyz - in.world_pos);
    let h = normalize(l + v);
    let diffuse = max(dot(n, l), 0.0);
    let specular = in.material.y * pow(max(dot(n, h), 0.0), SHININESS) * step(0.0, dot(n, l));
    let ambient = mix(globals.ground.rgb, globals.sky.rgb, 0.5 + 0.5 * n.y);
    let radiance = globals.sun_radiance.rgb;
    let color = albedo * (ambient + diffuse * radiance) + specular * radiance;
    return vec4<f32>(tone_map(color), 1.0);
}
