// Depth and ambient pass: lays down depth for every later pass and the hemisphere ambient.

@vertex
fn vs_main(v: VertexIn, inst: InstanceIn) -> SurfaceOut {
    return surface_vertex(v, inst);
}

@fragment
fn fs_main(s: SurfaceOut) -> @location(0) vec4<f32> {
    let n = normalize(s.world_normal);
    let ambient = mix(globals.ground.rgb, globals.sky.rgb, 0.5 + 0.5 * n.y);
    return vec4<f32>(surface_albedo(s) * ambient, 1.0);
}

@vertex
fn vs_deform(v: DeformVertexIn, inst: InstanceIn) -> SurfaceOut {
    return deform_surface_vertex(v, inst);
}
