// The three shading models (SPEC §2). Needs lighting.wgsl and shade.wgsl before it.
//
// Flat shading: WGSL's @interpolate(flat) takes the first vertex of a triangle, SPEC's
// provoking vertex is the last. The renderer de-indexes each triangle and gives all three of
// its vertices the same flat source (the centroid with the face normal, or the last vertex),
// so every vertex lights the same point and which one WGSL picks no longer matters.

override SHADING: u32 = 2u; // 0 flat, 1 Gouraud, 2 Phong
override TEXTURED: bool = false;
override WIREFRAME: bool = false;

struct Object {
    model: mat4x4<f32>,
    // The normal matrix (inverse-transpose of the model's 3×3), as three columns.
    normal0: vec4<f32>,
    normal1: vec4<f32>,
    normal2: vec4<f32>,
    material: Material,
}

@group(1) @binding(0) var<uniform> object: Object;
@group(2) @binding(0) var surface_texture: texture_2d<f32>;
@group(2) @binding(1) var surface_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) flat_position: vec3<f32>,
    @location(5) flat_normal: vec3<f32>,
    @location(6) flat_colour: vec3<f32>,
    @location(7) barycentric: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec3<f32>,
    @location(3) uv: vec2<f32>,
    // Gouraud: the lit colour, interpolated perspective-correctly.
    @location(4) lit: vec3<f32>,
    // Flat: the lit colour, the same at all three vertices.
    @location(5) @interpolate(flat) flat_lit: vec3<f32>,
    // Screen-space (linear) barycentrics: their gradient is constant over the triangle.
    @location(6) @interpolate(linear) barycentric: vec3<f32>,
}

fn normal_matrix() -> mat3x3<f32> {
    return mat3x3<f32>(object.normal0.xyz, object.normal1.xyz, object.normal2.xyz);
}

fn to_world(p: vec3<f32>) -> vec3<f32> {
    let w = object.model * vec4<f32>(p, 1.0);
    return w.xyz / w.w;
}

fn world_normal(n: vec3<f32>) -> vec3<f32> {
    return safe_normalize(normal_matrix() * n, vec3<f32>(0.0));
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = to_world(v.position);
    out.clip = frame.view_projection * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = world_normal(v.normal);
    out.colour = v.colour;
    out.uv = v.uv;
    out.barycentric = v.barycentric;
    out.lit = vec3<f32>(0.0);
    out.flat_lit = vec3<f32>(0.0);
    if SHADING == 1u {
        out.lit = shade(object.material, world, out.normal, v.colour);
    }
    if SHADING == 0u {
        // The face normal comes un-normalized (its direction is all that matters).
        out.flat_lit = shade(object.material, to_world(v.flat_position), normal_matrix() * v.flat_normal, v.flat_colour);
    }
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    // Distance to each edge in pixels: λ / |∇λ| with screen-space λ (exactly the CPU's
    // edge function over the edge length); derivatives before any branch.
    let dx = dpdx(in.barycentric);
    let dy = dpdy(in.barycentric);
    let gradient = sqrt(dx * dx + dy * dy);
    let edge = in.barycentric / max(gradient, vec3<f32>(1e-12));
    if WIREFRAME && min(edge.x, min(edge.y, edge.z)) >= 1.0 {
        discard;
    }
    var lit: vec3<f32>;
    if SHADING == 2u {
        lit = shade(object.material, in.world, in.normal, in.colour);
    } else if SHADING == 1u {
        lit = in.lit;
    } else {
        lit = in.flat_lit;
    }
    if TEXTURED {
        lit = lit * textureSample(surface_texture, surface_sampler, in.uv).rgb;
    }
    return vec4<f32>(lit, 1.0);
}
