// One-pixel lines as OpenGL draws them: the diamond-exit rule of shading-cpu's `line`
// module, so that both renderers draw the same pixels. Each line is one instance of six
// vertices: a screen-space quad of two triangles that covers exactly the pixels the rule
// gives. Needs shade.wgsl before it (for the frame's viewport).
//
// For a line flatter than 45° (x-major) the quad spans whole columns, from the first column
// drawn to the last, and half a pixel above and below the line; a pixel is covered when its
// centre is inside, the upper one on a tie (the top-left fill rule). The end columns follow
// the diamond-exit rule: the start pixel is drawn when the start lies in its diamond or the
// line crosses the pixel's centre column inside it; the end pixel when the end lies outside
// its diamond and the line crossed the centre column inside it. Steeper lines swap x and y.

struct LineCorner {
    // The corner in clip space (outside the view when the line draws nothing).
    clip: vec4<f32>,
    // The corner's position along the original segment a → b in clip space (0 at a, 1 at b):
    // attributes at the corner are mix(a, b, s), which makes them perspective-correct.
    s: f32,
    // Screen position of the clipped segment's ends, for the fragment depth of wireframe.
    screen_a: vec3<f32>,
    screen_b: vec3<f32>,
}

// The quad's corner for vertex `index` (0..6) of the line from clip position `ca` to `cb`.
fn line_corner(ca: vec4<f32>, cb: vec4<f32>, index: u32) -> LineCorner {
    var out: LineCorner;
    out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
    out.s = 0.0;
    // Clip to the near (z ≥ 0) and far (z ≤ w) planes, as parameters along a → b.
    var s0 = 0.0;
    var s1 = 1.0;
    let near_a = ca.z;
    let near_b = cb.z;
    if near_a < 0.0 && near_b < 0.0 {
        return out;
    }
    if near_a < 0.0 {
        s0 = max(s0, near_a / (near_a - near_b));
    } else if near_b < 0.0 {
        s1 = min(s1, near_a / (near_a - near_b));
    }
    let far_a = ca.w - ca.z;
    let far_b = cb.w - cb.z;
    if far_a < 0.0 && far_b < 0.0 {
        return out;
    }
    if far_a < 0.0 {
        s0 = max(s0, far_a / (far_a - far_b));
    } else if far_b < 0.0 {
        s1 = min(s1, far_a / (far_a - far_b));
    }
    if s0 >= s1 {
        return out;
    }
    let pa = mix(ca, cb, s0);
    let pb = mix(ca, cb, s1);
    let size = frame.viewport.xy;
    let a = vec3<f32>((pa.x / pa.w + 1.0) * 0.5 * size.x, (1.0 - pa.y / pa.w) * 0.5 * size.y, pa.z / pa.w);
    let b = vec3<f32>((pb.x / pb.w + 1.0) * 0.5 * size.x, (1.0 - pb.y / pb.w) * 0.5 * size.y, pb.z / pb.w);
    out.screen_a = a;
    out.screen_b = b;
    let d = b.xy - a.xy;
    if d.x == 0.0 && d.y == 0.0 {
        return out;
    }
    // (major, minor) coordinates.
    let x_major = abs(d.x) >= abs(d.y);
    var am = a.x;
    var an = a.y;
    var bm = b.x;
    var bn = b.y;
    if !x_major {
        am = a.y;
        an = a.x;
        bm = b.y;
        bn = b.x;
    }
    let dm = bm - am;
    let slope = (bn - an) / dm;
    let step = select(-1.0, 1.0, dm > 0.0);
    let start_cell = floor(am);
    let end_cell = floor(bm);
    let start_minor = an + (start_cell + 0.5 - am) * slope;
    let end_minor = an + (end_cell + 0.5 - am) * slope;
    let in_a = abs(a.x - floor(a.x) - 0.5) + abs(a.y - floor(a.y) - 0.5) < 0.5;
    let in_b = abs(b.x - floor(b.x) - 0.5) + abs(b.y - floor(b.y) - 0.5) < 0.5;
    let crosses_a = start_minor > floor(an) && start_minor < floor(an) + 1.0;
    let crosses_b = end_minor > floor(bn) && end_minor < floor(bn) + 1.0;
    let draw_start = in_a || ((start_cell + 0.5 - am) * step > 0.0 && crosses_a);
    let draw_end = !in_b && (end_cell + 0.5 - bm) * step < 0.0 && crosses_b;
    let first = start_cell + select(step, 0.0, draw_start);
    let last = end_cell - select(step, 0.0, draw_end);
    if (last - first) * step < 0.0 {
        return out;
    }
    // Corners 0..3: (low or high end) × (half a pixel before or after the line).
    let corner = array<u32, 6>(0u, 1u, 2u, 2u, 1u, 3u)[index];
    let major = select(min(first, last), max(first, last) + 1.0, (corner & 1u) == 1u);
    let minor = an + (major - am) * slope + select(-0.5, 0.5, (corner & 2u) == 2u);
    // Along the clipped segment in screen space, then in clip space (perspective).
    let t = (major - am) / dm;
    let inv_w = (1.0 - t) / pa.w + t / pb.w;
    let s = t / pb.w / inv_w;
    let w = 1.0 / inv_w;
    var position = vec2<f32>(major, minor);
    if !x_major {
        position = vec2<f32>(minor, major);
    }
    let ndc = vec2<f32>(position.x / size.x * 2.0 - 1.0, 1.0 - position.y / size.y * 2.0);
    let z = mix(a.z, b.z, t);
    out.clip = vec4<f32>(ndc * w, z * w, w);
    out.s = s0 + (s1 - s0) * s;
    return out;
}

// The depth of a wireframe edge at a pixel centre, computed from the edge's lower end (in
// (major, minor) order) whichever way the edge is drawn: two triangles sharing an edge get
// the same depth bit for bit, and the first one drawn keeps the pixel ("less"), as on the CPU.
// `ends` holds (from, to, z_low, z_high) along the major axis; `major` is 0 for x, 1 for y.
fn edge_depth(centre: vec2<f32>, ends: vec4<f32>, major: u32) -> f32 {
    let c = select(centre.x, centre.y, major == 1u);
    return ends.z + (ends.w - ends.z) * ((c - ends.x) / (ends.y - ends.x));
}

// `edge_depth`'s ends for the segment between screen positions a and b (with depths in z).
fn edge_ends(a: vec3<f32>, b: vec3<f32>) -> vec4<f32> {
    let major = select(0u, 1u, abs(b.x - a.x) < abs(b.y - a.y));
    var am = a.x;
    var an = a.y;
    var bm = b.x;
    var bn = b.y;
    if major == 1u {
        am = a.y;
        an = a.x;
        bm = b.y;
        bn = b.x;
    }
    if am < bm || (am == bm && an <= bn) {
        return vec4<f32>(am, bm, a.z, b.z);
    }
    return vec4<f32>(bm, am, b.z, a.z);
}

fn edge_major(a: vec3<f32>, b: vec3<f32>) -> u32 {
    return select(0u, 1u, abs(b.x - a.x) < abs(b.y - a.y));
}
