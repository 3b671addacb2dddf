// Unlit lines (the viewer's axes): the colour as given, depth-tested against the scene.
// Needs lighting.wgsl and shade.wgsl before it (for the frame's view-projection).

struct LineVertex {
    @location(0) position: vec3<f32>,
    @location(1) colour: vec3<f32>,
}

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec3<f32>,
}

@vertex
fn vs_line(v: LineVertex) -> LineOut {
    var out: LineOut;
    out.clip = frame.view_projection * vec4<f32>(v.position, 1.0);
    out.colour = v.colour;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.colour, 1.0);
}
