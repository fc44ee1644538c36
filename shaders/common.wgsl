// Shared by every scene pipeline; src/render/shaders.rs prepends it to each of them.

// Mirrors GpuGlobals in src/extract/gpu.rs.
struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    sky: vec4<f32>,
    ground: vec4<f32>,
    world_from_clip: mat4x4<f32>,
    zenith: vec4<f32>,
    // w: fog density per metre.
    horizon: vec4<f32>,
    // Towards the sun; w = 1 where there is one.
    sun: vec4<f32>,
};

// Mirrors GpuLight in src/extract/gpu.rs (padding omitted: it only sets the stride).
struct Light {
    // xyz: direction towards the light (w = 0) or its position (w = 1).
    position: vec4<f32>,
    radiance: vec4<f32>,
    // x: range of a point light.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<uniform> light: Light;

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

struct SurfaceOut {
    // Invariant: the depth pass, the shadow volumes and every light pass must produce
    // bit-identical depth for the same vertex, or depth-equal tests and caps flicker.
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
    // x: checker tile, y: specular, z: deforming normal mode, w: 1 for jelly.
    @location(3) material: vec4<f32>,
};

// The share of a surface's own light left after the fog between it and the eye.
fn fog_transmittance(world: vec3<f32>) -> f32 {
    return exp(-globals.horizon.w * distance(world, globals.eye.xyz));
}

fn is_jelly(s: SurfaceOut) -> bool {
    return s.material.w > 0.5;
}

const CHECKER_DARKEN: f32 = 0.82;
const SHININESS: f32 = 48.0;

fn world_from_local(inst: InstanceIn) -> mat4x4<f32> {
    return mat4x4<f32>(inst.world_from_local_0, inst.world_from_local_1,
                       inst.world_from_local_2, inst.world_from_local_3);
}

fn normal_from_local(inst: InstanceIn) -> mat3x3<f32> {
    return mat3x3<f32>(inst.normal_from_local_0.xyz, inst.normal_from_local_1.xyz,
                       inst.normal_from_local_2.xyz);
}

fn surface_vertex(v: VertexIn, inst: InstanceIn) -> SurfaceOut {
    let world = world_from_local(inst) * vec4<f32>(v.position, 1.0);
    var out: SurfaceOut;
    out.clip = globals.clip_from_world * world;
    out.world_pos = world.xyz;
    out.world_normal = normal_from_local(inst) * v.normal;
    out.albedo = inst.albedo.rgb;
    out.material = inst.material;
    return out;
}

// Albedo with the world-space checker of the ground (material.x = tile size, 0 = plain).
fn surface_albedo(s: SurfaceOut) -> vec3<f32> {
    let tile = s.material.x;
    if (tile > 0.0) {
        let cell = floor(s.world_pos.xz / tile);
        if (((i32(cell.x) + i32(cell.y)) & 1) == 1) {
            return s.albedo * CHECKER_DARKEN;
        }
    }
    return s.albedo;
}

// Mirrors DeformVertex in src/render/deform.rs: a corner of a deforming triangle carries its
// triangle's other two corners, so the shader can compute the face normal (the seed's trick).
struct DeformVertexIn {
    @location(11) position: vec3<f32>,
    @location(12) prev: vec3<f32>,
    @location(13) next: vec3<f32>,
    // Smooth mode: the CPU normal. Sphere mode: x is the concavity sign.
    @location(14) normal: vec3<f32>,
};

// Normal of a deforming body; material.z picks the mode (0 face, 1 smooth, 2 sphere) and the
// sphere centre rides in the w components of the (identity) normal matrix.
fn deform_normal(v: DeformVertexIn, inst: InstanceIn) -> vec3<f32> {
    let mode = inst.material.z;
    if (mode < 0.5) {
        return cross(v.next - v.position, v.prev - v.position);
    }
    if (mode < 1.5) {
        return v.normal;
    }
    let centre = vec3<f32>(inst.normal_from_local_0.w, inst.normal_from_local_1.w, inst.normal_from_local_2.w);
    return (v.position - centre) * v.normal.x;
}

fn deform_surface_vertex(v: DeformVertexIn, inst: InstanceIn) -> SurfaceOut {
    var out: SurfaceOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world_pos = v.position;
    out.world_normal = deform_normal(v, inst);
    out.albedo = inst.albedo.rgb;
    out.material = inst.material;
    return out;
}

// Mirrors GpuSkin in src/render/skinned.rs: one character's colour and joint matrices (world
// from bind pose).
struct Skin {
    albedo: vec4<f32>,
    material: vec4<f32>,
    joints: array<mat4x4<f32>, 128>,
};

@group(2) @binding(0) var<uniform> skin: Skin;

// Mirrors SkinVertex in src/render/skinned.rs: a corner of a skinned triangle carries all three
// corners (bind pose, joints, weights), in the same order in each of the three.
struct SkinVertexIn {
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) c: vec3<f32>,
    @location(3) joints_a: vec4<u32>,
    @location(4) joints_b: vec4<u32>,
    @location(5) joints_c: vec4<u32>,
    @location(6) weights_a: vec4<f32>,
    @location(7) weights_b: vec4<f32>,
    @location(8) weights_c: vec4<f32>,
    @location(9) color: vec4<f32>,
    @location(10) corner: u32,
};

// Linear blend skinning, as the CPU reference `model::skin_vertices` does it.
fn skin_matrix(j: vec4<u32>, w: vec4<f32>) -> mat4x4<f32> {
    return skin.joints[j.x] * w.x + skin.joints[j.y] * w.y + skin.joints[j.z] * w.z +
        skin.joints[j.w] * w.w;
}

fn skin_point(p: vec3<f32>, j: vec4<u32>, w: vec4<f32>) -> vec3<f32> {
    return (skin_matrix(j, w) * vec4<f32>(p, 1.0)).xyz;
}

struct SkinnedCorner {
    world: vec3<f32>,
    // Of the skinned triangle (not unit): the same bits in all three of its corners.
    face_normal: vec3<f32>,
};

// This vertex's corner of the skinned triangle a, b, c, with its face normal.
fn corner_of(v: SkinVertexIn, a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> SkinnedCorner {
    var out: SkinnedCorner;
    out.face_normal = cross(b - a, c - a);
    out.world = select(select(c, b, v.corner == 1u), a, v.corner == 0u);
    return out;
}

fn skinned_corner(v: SkinVertexIn) -> SkinnedCorner {
    let a = skin_point(v.a, v.joints_a, v.weights_a);
    let b = skin_point(v.b, v.joints_b, v.weights_b);
    let c = skin_point(v.c, v.joints_c, v.weights_c);
    return corner_of(v, a, b, c);
}

// The surface passes cull back faces: a triangle its skinning mirrors (a joint scaled by -1,
// so a negative determinant) would show its inside. Its corners b and c trade places, which
// restores the winding and the outward normal; all three corners decide alike (corner a's
// blend). The volume and map passes keep `skinned_corner`: they do not cull.
fn skinned_surface_corner(v: SkinVertexIn) -> SkinnedCorner {
    let m = skin_matrix(v.joints_a, v.weights_a);
    let a = (m * vec4<f32>(v.a, 1.0)).xyz;
    let b = skin_point(v.b, v.joints_b, v.weights_b);
    let c = skin_point(v.c, v.joints_c, v.weights_c);
    if (determinant(mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz)) < 0.0) {
        return corner_of(v, a, c, b);
    }
    return corner_of(v, a, b, c);
}

fn skinned_surface_vertex(v: SkinVertexIn) -> SurfaceOut {
    let s = skinned_surface_corner(v);
    var out: SurfaceOut;
    out.clip = globals.clip_from_world * vec4<f32>(s.world, 1.0);
    out.world_pos = s.world;
    out.world_normal = s.face_normal;
    out.albedo = v.color.rgb * skin.albedo.rgb;
    out.material = skin.material;
    return out;
}
