// Shadow-map depth from one light's view (a sun map or a point-light face): depth only.

@group(1) @binding(0) var<uniform> caster_clip_from_world: mat4x4<f32>;

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> @builtin(position) vec4<f32> {
    return caster_clip_from_world * (world_from_local(inst) * vec4<f32>(v.position, 1.0));
}

@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> @builtin(position) vec4<f32> {
    return caster_clip_from_world * vec4<f32>(v.position, 1.0);
}

@vertex
fn vs_skinned(v: SkinVertexIn) -> @builtin(position) vec4<f32> {
    return caster_clip_from_world * vec4<f32>(skinned_corner(v).world, 1.0);
}
