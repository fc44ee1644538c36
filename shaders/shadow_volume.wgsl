// Shadow volumes extruded entirely in the vertex shader (see src/render/shadow_volume.rs).
// A vertex whose face looks away from the light goes to infinity (w = 0) straight away from
// it; the stencil counts volume faces behind the visible surface (z-fail), so the camera
// may stand inside a volume.

// `offset` moves the near end of the volume that far away from the light (see vs_deform).
fn extrude(world: vec3<f32>, face_normal: vec3<f32>, offset: f32) -> vec4<f32> {
    let is_point = light.position.w > 0.5;
    let to_light = select(light.position.xyz, light.position.xyz - world, is_point);
    if (dot(face_normal, to_light) < 0.0) {
        let away = select(-light.position.xyz, world - light.position.xyz, is_point);
        return globals.clip_from_world * vec4<f32>(away, 0.0);
    }
    let near = world - normalize(to_light) * offset;
    return globals.clip_from_world * vec4<f32>(near, 1.0);
}

// A cloth sheet starts its volume this far behind itself, so the small wrinkles of a sheet
// made of 10 cm triangles do not shadow their own neighbours triangle by triangle (the
// flag's dark specks); real folds, deeper than this, still do.
const SHEET_OFFSET: f32 = 0.06;

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> @builtin(position) @invariant vec4<f32> {
    let world = world_from_local(inst) * vec4<f32>(v.position, 1.0);
    return extrude(world.xyz, normal_from_local(inst) * v.normal, 0.0);
}

// Deforming bodies: the face normal comes from the corner's two neighbours, every frame.
@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> @builtin(position) @invariant vec4<f32> {
    // material.w is 1 for a closed jelly, 0 for a cloth sheet.
    let offset = select(SHEET_OFFSET, 0.0, inst.material.w > 0.5);
    return extrude(v.position, cross(v.next - v.position, v.prev - v.position), offset);
}

// Skinned characters: the corner skins its whole triangle for the face normal.
@vertex
fn vs_skinned(v: SkinVertexIn) -> @builtin(position) @invariant vec4<f32> {
    let s = skinned_corner(v);
    return extrude(s.world, s.face_normal, 0.0);
}

// The volume pass writes only the stencil (the colour write mask is empty).
@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}
