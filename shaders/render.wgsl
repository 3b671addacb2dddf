// The three shading models (SPEC §2), and wireframe edges. Needs lighting.wgsl, shade.wgsl
// and line_quad.wgsl before it.
//
// Flat shading: WGSL's @interpolate(flat) takes the first vertex of a triangle, SPEC's
// provoking vertex is the last. The renderer de-indexes each triangle and gives all three of
// its vertices the same flat source (the centroid with the face normal, or the last vertex),
// so every vertex lights the same point and which one WGSL picks no longer matters.

override SHADING: u32 = 2u; // 0 flat, 1 Gouraud, 2 Phong, 3 adaptive (per triangle, Phong or Gouraud)
override TEXTURED: bool = false;
// Wireframe with culling: edges of back faces are not drawn (the triangle pipeline culls itself).
override CULL_BACK: bool = false;
// A batch of several materials: each triangle names its own; with one, it is read at index 0
// (a constant the compiler folds, as before batching).
override MANY_MATERIALS: bool = false;
// GL_LIGHT_MODEL_TWO_SIDE for the batch's materials: back faces (clockwise on screen) lit with
// the negated normal: per vertex (both sides lit) in Gouraud and flat, per pixel in Phong.
override TWO_SIDED: bool = false;
// Some material of the batch emits: E added to every fragment, after the texture.
override EMISSION: bool = false;
// The batch's emission texture multiplies E (sampled per pixel, as the base colour).
override EMISSION_TEXTURED: bool = false;

// A batch of an object's consecutive parts that share a pipeline and a texture, drawn at once
// from one vertex buffer: their materials, each triangle naming its own (`triangles`).
const BATCH_MATERIALS: u32 = 192u;

struct Object {
    model: mat4x4<f32>,
    // The normal matrix (inverse-transpose of the model's 3×3), as three columns.
    normal0: vec4<f32>,
    normal1: vec4<f32>,
    normal2: vec4<f32>,
    // x: 1 where the object is shaded from the eye (see `rebuilt_position`).
    flags: vec4<u32>,
    materials: array<Material, BATCH_MATERIALS>,
}

@group(1) @binding(0) var<uniform> object: Object;
// Per triangle, its plane n·p = d as (n, d) in the frame centred on the eye, formed in f64:
// for objects shaded from the eye (one unused entry otherwise).
@group(1) @binding(1) var<storage, read> planes: array<vec4<f32>>;
// Per triangle: bit 0, for adaptive shading, 1 where it is shaded per pixel, 0 where its lit
// corners are interpolated (decided on the CPU from lighting-math's error bound); the other
// bits, its material's index in `object.materials`.
@group(1) @binding(2) var<storage, read> triangles: array<u32>;
@group(2) @binding(0) var surface_texture: texture_2d<f32>;
@group(2) @binding(1) var surface_sampler: sampler;
@group(2) @binding(2) var emission_texture: texture_2d<f32>;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) flat_position: vec3<f32>,
    @location(5) flat_normal: vec3<f32>,
    @location(6) flat_color: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    // Gouraud: the lit color, interpolated perspective-correctly.
    @location(4) lit: vec3<f32>,
    // Flat: the lit color, the same at all three vertices.
    @location(5) @interpolate(flat) flat_lit: vec3<f32>,
    // Phong, shaded from the eye: the triangle's plane.
    @location(6) @interpolate(flat) plane: vec4<f32>,
    // Adaptive: whether the triangle is shaded per pixel.
    @location(7) @interpolate(flat) per_pixel: u32,
    // The triangle's material in `object.materials`.
    @location(8) @interpolate(flat) material: u32,
    // Two-sided: the lit colors of the back side (the negated normal).
    @location(9) lit_back: vec3<f32>,
    @location(10) @interpolate(flat) flat_lit_back: vec3<f32>,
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

// The vertex stage of one vertex: clip position, world position and normal, and the lit
// color of the per-vertex models.
fn vertex(v: VertexIn, material: u32) -> VertexOut {
    var out: VertexOut;
    out.material = material;
    let world = to_world(v.position);
    out.clip = frame.view_projection * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = world_normal(v.normal);
    out.color = v.color;
    out.uv = v.uv;
    out.lit = vec3<f32>(0.0);
    out.flat_lit = vec3<f32>(0.0);
    out.plane = vec4<f32>(0.0);
    out.per_pixel = 0u;
    out.lit_back = vec3<f32>(0.0);
    out.flat_lit_back = vec3<f32>(0.0);
    let m = object.materials[material_slot(material)];
    if SHADING == 1u || SHADING == 3u {
        out.lit = shade(m, world, out.normal, v.color);
        if TWO_SIDED {
            out.lit_back = shade(m, world, -out.normal, v.color);
        }
    }
    if SHADING == 0u {
        // The face normal comes un-normalized (its direction is all that matters).
        let face = normal_matrix() * v.flat_normal;
        out.flat_lit = shade(m, to_world(v.flat_position), face, v.flat_color);
        if TWO_SIDED {
            out.flat_lit_back = shade(m, to_world(v.flat_position), -face, v.flat_color);
        }
    }
    return out;
}

// The material and adaptive flag of a triangle (`triangles`), read only where needed.
fn triangle_of(t: u32) -> u32 {
    if MANY_MATERIALS || SHADING == 3u {
        return triangles[t];
    }
    return 0u;
}

fn material_of(triangle: u32) -> u32 {
    return material_slot(triangle >> 1u);
}

// A material's slot in `object.materials`: 0 where the batch has one (a constant).
fn material_slot(material: u32) -> u32 {
    if MANY_MATERIALS {
        return material;
    }
    return 0u;
}

@vertex
fn vs_main(@builtin(vertex_index) index: u32, v: VertexIn) -> VertexOut {
    let triangle = triangle_of(index / 3u);
    var out = vertex(v, material_of(triangle));
    if SHADING >= 2u && object.flags.x != 0u {
        out.plane = planes[index / 3u];
    }
    if SHADING == 3u {
        out.per_pixel = triangle & 1u;
    }
    return out;
}

// For an object shaded from the eye (the frame's origin): the point where the pixel's view
// ray meets the triangle's plane, exact to f32's precision of the distance to the eye, where
// interpolating across a triangle much larger than that distance would cancel. Elsewhere, or
// for a ray in the plane, the interpolated position.
fn rebuilt_position(pixel: vec2<f32>, plane: vec4<f32>, interpolated: vec3<f32>) -> vec3<f32> {
    let ray = frame.ray_start.xyz + frame.ray_across.xyz * pixel.x + frame.ray_down.xyz * pixel.y;
    let along = dot(plane.xyz, ray);
    if SHADING < 2u || object.flags.x == 0u || abs(along) <= 1e-6 * length(ray) {
        return interpolated;
    }
    return ray * (plane.w / along);
}

// A fragment's interpolated inputs, as `surface` reads them.
struct Fragment {
    world: vec3<f32>,
    normal: vec3<f32>,
    color: vec3<f32>,
    uv: vec2<f32>,
    lit: vec3<f32>,
    flat_lit: vec3<f32>,
    lit_back: vec3<f32>,
    flat_lit_back: vec3<f32>,
    per_pixel: u32,
    material: u32,
    // A back face of a two-sided batch: lit with the negated normal.
    back: bool,
}

// The lit color of a fragment, in every model: I = E + C ⊙ (…), the texture in C.
fn surface(f: Fragment) -> vec3<f32> {
    let m = object.materials[material_slot(f.material)];
    var lit: vec3<f32>;
    if SHADING == 2u || (SHADING == 3u && f.per_pixel != 0u) {
        var normal = f.normal;
        if TWO_SIDED && f.back {
            normal = -normal;
        }
        lit = shade(m, f.world, normal, f.color);
    } else if SHADING == 1u || SHADING == 3u {
        lit = f.lit;
        if TWO_SIDED && f.back {
            lit = f.lit_back;
        }
    } else {
        lit = f.flat_lit;
        if TWO_SIDED && f.back {
            lit = f.flat_lit_back;
        }
    }
    if TEXTURED {
        lit = lit * textureSample(surface_texture, surface_sampler, f.uv).rgb;
    }
    if EMISSION {
        var glow = m.emission;
        if EMISSION_TEXTURED {
            glow = glow * textureSample(emission_texture, surface_sampler, f.uv).rgb;
        }
        lit = saturate3(lit + glow);
    }
    return lit;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let world = rebuilt_position(in.clip.xy, in.plane, in.world);
    let f = Fragment(world, in.normal, in.color, in.uv, in.lit, in.flat_lit, in.lit_back, in.flat_lit_back, in.per_pixel, in.material, TWO_SIDED && !front);
    return vec4<f32>(surface(f), 1.0);
}

// Wireframe: one instance per triangle edge, its two ends (the flat source is the
// triangle's, the same for both), drawn as OpenGL's one-pixel line (line_quad.wgsl).
struct EdgeIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) flat_position: vec3<f32>,
    @location(5) flat_normal: vec3<f32>,
    @location(6) flat_color: vec3<f32>,
    @location(7) end_position: vec3<f32>,
    @location(8) end_normal: vec3<f32>,
    @location(9) end_color: vec3<f32>,
    @location(10) end_uv: vec2<f32>,
    @location(11) opposite: vec3<f32>,
}

struct EdgeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) lit: vec3<f32>,
    @location(5) @interpolate(flat) flat_lit: vec3<f32>,
    // The edge's depth along its major axis (see `edge_depth`).
    @location(6) @interpolate(flat) ends: vec4<f32>,
    @location(7) @interpolate(flat) major: u32,
    @location(8) @interpolate(flat) per_pixel: u32,
    @location(9) @interpolate(flat) material: u32,
    @location(10) lit_back: vec3<f32>,
    @location(11) @interpolate(flat) flat_lit_back: vec3<f32>,
    // 1 where the edge's triangle is a back face (clockwise seen from the eye).
    @location(12) @interpolate(flat) back: u32,
}

@vertex
fn vs_edge(@builtin(vertex_index) index: u32, @builtin(instance_index) instance: u32, e: EdgeIn) -> EdgeOut {
    // One instance per triangle edge, three per triangle.
    let triangle = triangle_of(instance / 3u);
    let material = material_of(triangle);
    let a = vertex(VertexIn(e.position, e.normal, e.color, e.uv, e.flat_position, e.flat_normal, e.flat_color), material);
    let b = vertex(VertexIn(e.end_position, e.end_normal, e.end_color, e.end_uv, e.flat_position, e.flat_normal, e.flat_color), material);
    var corner = line_corner(a.clip, b.clip, index);
    // A back face (clockwise seen from the eye) draws none of its edges: the same test as the
    // screen's winding, wherever the triangle is clipped.
    let c = to_world(e.opposite);
    let facing = dot(cross(b.world - a.world, c - a.world), frame.eye - a.world);
    if CULL_BACK && facing <= 0.0 {
        corner.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
    }
    var out: EdgeOut;
    out.clip = corner.clip;
    out.world = mix(a.world, b.world, corner.s);
    out.normal = mix(a.normal, b.normal, corner.s);
    out.color = mix(a.color, b.color, corner.s);
    out.uv = mix(a.uv, b.uv, corner.s);
    out.lit = mix(a.lit, b.lit, corner.s);
    out.flat_lit = a.flat_lit;
    out.lit_back = mix(a.lit_back, b.lit_back, corner.s);
    out.flat_lit_back = a.flat_lit_back;
    out.back = u32(TWO_SIDED && facing < 0.0);
    out.ends = edge_ends(corner.screen_a, corner.screen_b);
    out.major = edge_major(corner.screen_a, corner.screen_b);
    out.per_pixel = 0u;
    if SHADING == 3u {
        out.per_pixel = triangle & 1u;
    }
    out.material = material;
    return out;
}

struct EdgeFragment {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_edge(in: EdgeOut) -> EdgeFragment {
    var out: EdgeFragment;
    let f = Fragment(in.world, in.normal, in.color, in.uv, in.lit, in.flat_lit, in.lit_back, in.flat_lit_back, in.per_pixel, in.material, in.back != 0u);
    out.color = vec4<f32>(surface(f), 1.0);
    out.depth = clamp(edge_depth(in.clip.xy, in.ends, in.major), 0.0, 1.0);
    return out;
}
