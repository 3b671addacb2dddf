//! Primitive assembly: a part's triangles lit (per face, or from the lit vertices), clipped,
//! projected and set up for rasterization, in parallel chunks concatenated in submission
//! order (so the image is the same for any number of threads).

use glam::{DVec4, Vec3};
use rayon::prelude::*;
use scene::Scene;

use crate::clip::{classify, clip_triangle, ClipVertex};
use crate::raster::{setup, CullFace, ScreenVertex, Triangle};
use crate::vertex::{triangle_vertices, Lighting, VertexScratch};

/// Triangles per chunk of the parallel setup.
const SETUP_CHUNK: usize = 2048;

/// Where a part's triangles go: the target's size, the faces to cull and the part's id.
#[derive(Clone, Copy)]
pub(crate) struct Target {
    pub width: u32,
    pub height: u32,
    pub cull: CullFace,
    pub part: u32,
}

/// One chunk's set-up triangles and, where the frame keeps them, their planes.
#[derive(Default)]
pub(crate) struct Chunk {
    triangles: Vec<Triangle>,
    planes: Vec<[f32; 4]>,
}

/// The frame's set-up triangles, in submission order, and (for a Phong frame with an object
/// shaded from the eye) each one's plane `n · p = d` as `[n, d]` in its object's shading frame
/// (formed in f64; zero for objects shaded from their centre): Phong rebuilds those objects'
/// positions from the view rays.
#[derive(Default)]
pub(crate) struct SetUp {
    pub triangles: Vec<Triangle>,
    pub planes: Vec<[f32; 4]>,
    /// Whether `planes` is kept this frame.
    pub keeps_planes: bool,
}

/// Sets up one part's triangles (their vertices transformed, and lit where per-vertex, in
/// `scratch`) and appends them to `set_up`; `chunks` are the per-chunk lists, reused.
#[allow(clippy::too_many_arguments)]
pub(crate) fn setup_part(
    scene: &Scene,
    object: &scene::Object,
    part: &scene::Part,
    scratch: &VertexScratch,
    lighting: &Lighting,
    target: Target,
    chunks: &mut Vec<Chunk>,
    set_up: &mut SetUp,
) {
    let first = part.indices.start / 3;
    let count = part.indices.end / 3 - first;
    let used = count.div_ceil(SETUP_CHUNK);
    if chunks.len() < used {
        chunks.resize_with(used, Chunk::default);
    }
    let (shading, flat_source) = (scene.shading, scene.flat_source);
    let keeps_planes = set_up.keeps_planes;
    let forms_planes = keeps_planes && lighting.frame.at_eye;
    let model = object.model.as_dmat4();
    let origin = lighting.frame.origin;
    chunks[..used].par_iter_mut().enumerate().for_each(|(c, out)| {
        out.triangles.clear();
        out.planes.clear();
        let start = first + c * SETUP_CHUNK;
        for t in start..(start + SETUP_CHUNK).min(first + count) {
            let corners = object.mesh.triangle(t);
            let (vertices, flat) =
                triangle_vertices(object, scratch, corners, &part.material, shading, flat_source, lighting);
            let emitted = emit(&mut out.triangles, vertices, flat, target);
            if keeps_planes {
                let plane = if forms_planes {
                    mesh::triangle_plane(
                        corners.map(|v| model.transform_point3(object.mesh.positions[v].as_dvec3()) - origin),
                    )
                } else {
                    [0.0; 4]
                };
                out.planes.extend(std::iter::repeat_n(plane, emitted));
            }
        }
    });
    for out in &chunks[..used] {
        set_up.triangles.extend_from_slice(&out.triangles);
        set_up.planes.extend_from_slice(&out.planes);
    }
}

/// Clips (where needed), projects and sets up one triangle, appending the result; returns how
/// many triangles it appended (a clipped triangle becomes a fan, a hidden one none).
fn emit(out: &mut Vec<Triangle>, vertices: [ClipVertex; 3], flat: Vec3, target: Target) -> usize {
    let before = out.len();
    let Target { width, height, cull, part } = target;
    let screen = |v: &ClipVertex| -> ScreenVertex {
        let inv_w = 1.0 / v.clip.w;
        let ndc: DVec4 = v.clip * inv_w;
        ScreenVertex {
            x: ((ndc.x + 1.0) * 0.5 * width as f64) as f32,
            y: ((1.0 - ndc.y) * 0.5 * height as f64) as f32,
            z: (ndc.z * 0.5 + 0.5) as f32,
            inv_w: inv_w as f32,
            attributes: v.attributes,
        }
    };
    let mut push = |tri: [ScreenVertex; 3], edges: u8| {
        if let Some(mut t) = setup(tri, width, height, cull) {
            t.part = part;
            t.flat_color = flat;
            t.edges = edges;
            out.push(t);
        }
    };
    match classify(vertices[0].clip, vertices[1].clip, vertices[2].clip) {
        None => {}
        Some(false) => push([screen(&vertices[0]), screen(&vertices[1]), screen(&vertices[2])], 7),
        Some(true) => {
            let mut polygon = [ClipVertex::default(); 9];
            let n = clip_triangle(vertices, &mut polygon);
            // A fan keeps the polygon's winding, so culling still sees the original face. Of
            // each fan triangle, wireframe draws the edges on the polygon's boundary only.
            for k in 1..n.saturating_sub(1) {
                let edges = (k == 1) as u8 | 2 | (((k + 2 == n) as u8) << 2);
                push([screen(&polygon[0]), screen(&polygon[k]), screen(&polygon[k + 1])], edges);
            }
        }
    }
    out.len() - before
}
