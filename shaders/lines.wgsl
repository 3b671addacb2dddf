// Unlit lines (the lesson's axes): the color interpolated from one end to the other,
// depth-tested against the scene, one pixel wide as OpenGL draws lines (line_quad.wgsl).
// Needs lighting.wgsl, shade.wgsl and line_quad.wgsl before it.

// One instance per line.
struct LineIn {
    @location(0) start: vec3<f32>,
    @location(1) start_color: vec3<f32>,
    @location(2) end: vec3<f32>,
    @location(3) end_color: vec3<f32>,
}

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

@vertex
fn vs_line(@builtin(vertex_index) index: u32, line: LineIn) -> LineOut {
    let a = frame.view_projection * vec4<f32>(line.start, 1.0);
    let b = frame.view_projection * vec4<f32>(line.end, 1.0);
    let corner = line_corner(a, b, index);
    var out: LineOut;
    out.clip = corner.clip;
    out.color = mix(line.start_color, line.end_color, corner.s);
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.color, 1.0);
}
