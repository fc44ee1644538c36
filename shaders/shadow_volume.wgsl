// Shadow volumes extruded entirely in the vertex shader (see src/render/shadow_volume.rs).
// A vertex whose face looks away from the light goes to infinity (w = 0) straight away from
// it; the stencil counts volume faces behind the visible surface (z-fail), so the camera
// may stand inside a volume.

fn extrude(world: vec3<f32>, face_normal: vec3<f32>) -> vec4<f32> {
    let is_point = light.position.w > 0.5;
    let to_light = select(light.position.xyz, light.position.xyz - world, is_point);
    if (dot(face_normal, to_light) < 0.0) {
        let away = select(-light.position.xyz, world - light.position.xyz, is_point);
        return globals.clip_from_world * vec4<f32>(away, 0.0);
    }
    return globals.clip_from_world * vec4<f32>(world, 1.0);
}

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> @builtin(position) @invariant vec4<f32> {
    let world = world_from_local(inst) * vec4<f32>(v.position, 1.0);
    return extrude(world.xyz, normal_from_local(inst) * v.normal);
}

// Deforming bodies: the face normal comes from the corner's two neighbours, every frame.
@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> @builtin(position) @invariant vec4<f32> {
    return extrude(v.position, cross(v.next - v.position, v.prev - v.position));
}

// The volume pass writes only the stencil (the colour write mask is empty).
@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}
