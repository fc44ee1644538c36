// Debug overlay lines, drawn after the lights: full colour where in front of the scene,
// dimmed where a surface hides them (so a jelly's inner springs still show).

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec3<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
};

@vertex
fn vs_main(v: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_visible(l: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(l.color, 1.0);
}

@fragment
fn fs_hidden(l: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(l.color * 0.25, 1.0);
}
