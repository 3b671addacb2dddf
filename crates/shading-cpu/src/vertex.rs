//! The vertex stage: world transforms with the normal matrix, per-vertex (Gouraud, provoking
//! flat) or per-face (centroid flat) lighting, and the attribute layout of each model.

use glam::{DMat4, DVec3, DVec4, Vec3};
use lighting_math::{Eye, LightSet, Material};
use rayon::prelude::*;
use scene::Object;

use lighting_math::{SurfacePoint, Terms};

/// Where each model keeps its attributes (indices into [`ClipVertex::attributes`]).
pub mod layout {
    /// Phong: world position.
    pub const POSITION: usize = 0;
    /// Phong: world normal.
    pub const NORMAL: usize = 3;
    /// Phong: surface color `C`; Gouraud: the lit color.
    pub const COLOR: usize = 6;
    /// Texture coordinates (every model, when textured).
    pub const UV: usize = 9;
    /// Adaptive: the lit corner colors of a triangle shaded per pixel in some of its regions
    /// only (interpolated in the others).
    pub const LIT: usize = 11;
}

/// The arithmetic the lighting equation runs in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Precision {
    /// f32 throughout (the fast path).
    #[default]
    F32,
    /// The equation in f64 (per vertex, per face, per pixel), on attributes interpolated in
    /// f64 from their f32 vertex values: the accuracy reference the trade-off study uses.
    F64,
}

impl Precision {
    /// Both precisions, fast first.
    pub const ALL: [Precision; 2] = [Precision::F32, Precision::F64];

    /// `f32` or `f64`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

impl std::fmt::Display for Precision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The frame an object is shaded in ([`scene::Object::shading_origin`]): centred on its
/// bounding box's centre, or on the eye when the eye is closer to the object than the
/// object's size, with the lights and the eye shifted there in f64 and then rounded. So
/// `l = P − p` and `v = e − p` are differences of small numbers, exact in f32 however far
/// the object is from the world origin, the eye from the object, or a light from the surface.
#[derive(Default)]
pub struct ShadingFrame {
    /// The centre, in world coordinates ([`scene::Object::shading_origin`]).
    pub origin: DVec3,
    /// Whether the centre is the eye: Phong positions are then rebuilt from the view rays.
    pub at_eye: bool,
    /// The eye, relative to [`ShadingFrame::origin`].
    pub eye: Vec3,
    /// The eye in f64 (for [`Precision::F64`]).
    pub eye64: DVec3,
    /// The eye as the equation sees it: [`ShadingFrame::eye`], or the infinite viewer's
    /// direction ([`scene::Scene::viewer`]).
    pub view: Eye,
    /// The same in f64.
    pub view64: Eye<DVec3>,
    /// The lights, relative to the origin, sorted by type.
    pub lights: LightSet,
    /// The same in f64 (for [`Precision::F64`]).
    pub lights64: LightSet<DVec3>,
}

impl ShadingFrame {
    /// Re-centres the frame on `object` (no allocation once the light sets have their size).
    pub fn center_on(&mut self, scene: &scene::Scene, object: &Object, precision: Precision) {
        let origin = object.shading_origin(scene.camera.eye.as_dvec3());
        (self.origin, self.at_eye) = (origin.point, origin.at_eye);
        self.eye64 = scene.camera.eye.as_dvec3() - self.origin;
        self.eye = self.eye64.as_vec3();
        let target = scene.camera.target.as_dvec3() - self.origin;
        self.view64 = scene.viewer.eye(self.eye64, target);
        self.view = self.view64.convert();
        let origin = self.origin;
        self.lights.rebuild(scene.lights.iter().map(|l| l.relative_to(origin)));
        if precision == Precision::F64 {
            self.lights64.rebuild(scene.lights.iter().map(|l| l.convert::<DVec3>().relative_to(origin)));
        }
    }
}

/// What the lighting of one object needs.
pub struct Lighting<'a> {
    /// The object's shading frame (lights and eye relative to its centre).
    pub frame: &'a ShadingFrame,
    /// f32 or f64.
    pub precision: Precision,
    /// The terms the scene needs (specular, attenuation, Blinn-Phong).
    pub terms: Terms,
}

impl Lighting<'_> {
    /// The equation at one point (via the specialised [`LightSet::shade`]), the point in the
    /// object's shading frame.
    #[inline]
    pub fn shade(&self, material: &Material, surface: SurfacePoint) -> Vec3 {
        let frame = self.frame;
        match self.precision {
            Precision::F32 => frame.lights.shade(self.terms, material, surface, frame.view),
            Precision::F64 => {
                let SurfacePoint { position, normal, color } = surface;
                let surface = SurfacePoint::new(position.as_dvec3(), normal.as_dvec3(), color.as_dvec3());
                // Rounded to f32 saturating: a sum past f32::MAX is not infinity (Gouraud would
                // interpolate it into NaN).
                let lit = frame.lights64.shade(self.terms, &material.convert(), surface, frame.view64);
                lit.as_vec3().min(Vec3::splat(f32::MAX))
            }
        }
    }
}

/// Below this many vertices the vertex stage runs on the calling thread: handing a few
/// microseconds of work to the pool costs more than it saves.
const PARALLEL_VERTICES: usize = 4096;

/// Per-vertex results of one object, reused between frames.
#[derive(Default)]
pub struct VertexScratch {
    /// World positions relative to the object's [`ShadingFrame::origin`] (computed in f64,
    /// then rounded to f32, so that `P − p` and `e − p` keep their precision).
    pub world: Vec<Vec3>,
    /// World normals (unit, or zero).
    pub normals: Vec<Vec3>,
    /// Clip-space positions, in f64 (see [`ClipVertex`]).
    pub clip: Vec<DVec4>,
    /// Screen positions `[x, y, z, 1/w]` ([`project`]), used where a triangle needs no
    /// clipping (then every corner has `w > 0`).
    pub screen: Vec<[f32; 4]>,
    /// The planes each vertex is outside of ([`crate::clip::outcode`]).
    pub outcodes: Vec<u8>,
    /// Each screen position's x and y snapped to fixed point ([`crate::raster::snap`]), as
    /// setup snaps them (exact where a triangle needs no clipping; meaningless elsewhere).
    pub snapped: Vec<[i32; 2]>,
    /// Lit color per vertex (Gouraud, provoking flat).
    pub lit: Vec<Vec3>,
    /// Lit color per vertex with the negated normal, for the back faces of two-sided parts
    /// (`GL_LIGHT_MODEL_TWO_SIDE`; filled only for those parts' vertices).
    pub lit_back: Vec<Vec3>,
    /// Marks the vertices [`VertexScratch::light_part`] must light (0) or has lit.
    pub lit_by: Vec<u32>,
}

impl VertexScratch {
    /// Transforms every vertex of `object` for a `width × height` target; `origin` is the
    /// centre of its [`ShadingFrame`].
    pub fn transform(
        &mut self,
        object: &Object,
        view_projection: DMat4,
        origin: glam::DVec3,
        (width, height): (u32, u32),
    ) {
        let mesh = &object.mesh;
        let n = mesh.positions.len();
        // Positions to clip space in f64, from the model-space positions (not the f32 world
        // positions), so that huge coordinates keep their precision for rasterization.
        let job = TransformJob {
            object,
            model: object.model.as_dmat4(),
            origin,
            normal_matrix: mesh::normal_matrix(object.model),
            model_view_projection: view_projection * object.model.as_dmat4(),
            width,
            height,
        };
        // Every list is overwritten: resized only when the mesh changes.
        self.world.resize(n, Vec3::ZERO);
        self.normals.resize(n, Vec3::ZERO);
        self.clip.resize(n, DVec4::ZERO);
        self.screen.resize(n, [0.0; 4]);
        self.outcodes.resize(n, 0);
        self.snapped.resize(n, [0; 2]);
        let chunk = |(c, ((((world, normals), clip), screen), (outcodes, snapped))): VertexChunk| {
            let out = VertexOut { world, normals, clip, screen, outcodes, snapped };
            transform_chunk(&job, c * TRANSFORM_CHUNK, out);
        };
        let lists =
            self.world.par_chunks_mut(TRANSFORM_CHUNK).zip(self.normals.par_chunks_mut(TRANSFORM_CHUNK));
        let lists = lists.zip(self.clip.par_chunks_mut(TRANSFORM_CHUNK));
        let lists = lists.zip(self.screen.par_chunks_mut(TRANSFORM_CHUNK));
        let codes =
            self.outcodes.par_chunks_mut(TRANSFORM_CHUNK).zip(self.snapped.par_chunks_mut(TRANSFORM_CHUNK));
        let lists = lists.zip(codes).enumerate();
        if n < PARALLEL_VERTICES {
            lists.with_min_len(usize::MAX).for_each(chunk);
        } else {
            lists.for_each(chunk);
        }
        self.lit.clear();
        self.lit.resize(n, Vec3::ZERO);
        self.lit_back.clear();
        self.lit_by.clear();
        self.lit_by.resize(n, u32::MAX);
    }

    /// Asks the CPU to bring in what binning reads of vertex `v` (its outcode and snapped
    /// position; a hint).
    #[inline(always)]
    pub fn prefetch_snapped(&self, v: usize) {
        if let (Some(outcode), Some(snapped)) = (self.outcodes.get(v), self.snapped.get(v)) {
            crate::simd::prefetch_lines(outcode);
            crate::simd::prefetch_lines(snapped);
        }
    }

    /// Lights every vertex that `indices` (one part's triangles) refer to, in parallel, for
    /// the per-vertex models (Gouraud, provoking flat); for a two-sided material, with the
    /// negated normal too (into [`VertexScratch::lit_back`]).
    pub fn light_part(&mut self, object: &Object, indices: &[u32], material: &Material, lighting: &Lighting) {
        if material.two_sided {
            self.lit_back.resize(self.lit.len(), Vec3::ZERO);
        }
        if indices.len() == object.mesh.indices.len() {
            // The part is the whole mesh: every vertex (one no triangle uses is never read).
            self.lit_by.fill(0);
        } else {
            for &v in indices {
                self.lit_by[v as usize] = 0;
            }
        }
        let (world, normals) = (&self.world, &self.normals);
        let at = |v: usize, normal: Vec3| {
            lighting.shade(material, SurfacePoint::new(world[v], normal, surface_color(object, v)))
        };
        if material.two_sided {
            // Before the front colors: those mark the vertices done.
            let back = |(v, (lit, used)): (usize, (&mut Vec3, &u32))| {
                if *used == 0 {
                    *lit = at(v, -normals[v]);
                }
            };
            if self.lit.len() < PARALLEL_VERTICES {
                self.lit_back.iter_mut().zip(self.lit_by.iter()).enumerate().for_each(back);
            } else {
                self.lit_back.par_iter_mut().zip(self.lit_by.par_iter()).enumerate().for_each(back);
            }
        }
        let light = |(v, (lit, used)): (usize, (&mut Vec3, &mut u32))| {
            if *used == 0 {
                *lit = at(v, normals[v]);
                *used = u32::MAX;
            }
        };
        if self.lit.len() < PARALLEL_VERTICES {
            self.lit.iter_mut().zip(self.lit_by.iter_mut()).enumerate().for_each(light);
        } else {
            self.lit.par_iter_mut().zip(self.lit_by.par_iter_mut()).enumerate().for_each(light);
        }
    }

    /// Whether triangle `corners` is a back face seen from `eye` (both in the shading frame):
    /// its corners run clockwise on screen, which for a perspective camera is the eye on the
    /// side of its plane its winding's normal `(b − a) × (c − a)` turns away from.
    #[inline]
    pub fn back_facing(&self, corners: [usize; 3], eye: Vec3) -> bool {
        let [a, b, c] = corners.map(|v| self.world[v]);
        (b - a).cross(c - a).dot(eye - a) < 0.0
    }
}

/// Vertices per chunk of the vertex stage.
const TRANSFORM_CHUNK: usize = 1024;

/// One chunk of the vertex stage's lists, as rayon hands it out.
type VertexChunk<'a> = (
    usize,
    (
        (((&'a mut [Vec3], &'a mut [Vec3]), &'a mut [DVec4]), &'a mut [[f32; 4]]),
        (&'a mut [u8], &'a mut [[i32; 2]]),
    ),
);

/// What transforming one object's vertices needs.
struct TransformJob<'a> {
    object: &'a Object,
    model: DMat4,
    origin: DVec3,
    normal_matrix: glam::Mat3,
    model_view_projection: DMat4,
    width: u32,
    height: u32,
}

/// One chunk of [`VertexScratch`]'s per-vertex lists.
struct VertexOut<'a> {
    world: &'a mut [Vec3],
    normals: &'a mut [Vec3],
    clip: &'a mut [DVec4],
    screen: &'a mut [[f32; 4]],
    outcodes: &'a mut [u8],
    snapped: &'a mut [[i32; 2]],
}

/// Transforms the vertices from `first` on (as many as `out` holds): world position and
/// normal, clip and screen position, outcode and snapped position, in one pass.
#[inline(always)]
fn transform_chunk_body(job: &TransformJob, first: usize, out: VertexOut) {
    let mesh = &job.object.mesh;
    let positions = &mesh.positions[first..first + out.world.len()];
    for (i, &p) in positions.iter().enumerate() {
        out.world[i] = (job.model.transform_point3(p.as_dvec3()) - job.origin).as_vec3();
        let clip = job.model_view_projection * p.as_dvec3().extend(1.0);
        out.clip[i] = clip;
        let screen = project(clip, job.width, job.height);
        out.screen[i] = screen;
        out.outcodes[i] = crate::clip::outcode(clip);
        // (Within the guard band a snapped coordinate fits an i32; outside, it is not used.)
        out.snapped[i] = [crate::raster::snap(screen[0]) as i32, crate::raster::snap(screen[1]) as i32];
    }
    match &mesh.normals {
        Some(normals) => {
            for (out, &n) in out.normals.iter_mut().zip(&normals[first..]) {
                *out = lighting_math::normalize(job.normal_matrix * n).unwrap_or(Vec3::ZERO);
            }
        }
        None => out.normals.fill(Vec3::ZERO),
    }
}

crate::with_avx2! {
    /// [`transform_chunk_body`], with AVX2 where the CPU has it.
    fn transform_chunk[][](job: &TransformJob, first: usize, out: VertexOut) => transform_chunk_body
}

/// A clip-space position after the perspective divide and the viewport transform of a
/// `width × height` target: `[x, y, z, 1/w]`, x and y in pixels (row 0 at the top), z in
/// `[0, 1]`.
#[inline(always)]
pub fn project(clip: DVec4, width: u32, height: u32) -> [f32; 4] {
    let inv_w = 1.0 / clip.w;
    let ndc: DVec4 = clip * inv_w;
    [
        ((ndc.x + 1.0) * 0.5 * width as f64) as f32,
        ((1.0 - ndc.y) * 0.5 * height as f64) as f32,
        (ndc.z * 0.5 + 0.5) as f32,
        inv_w as f32,
    ]
}

/// The surface color `C` of vertex `v`: its vertex color, else the object's color.
#[inline]
pub fn surface_color(object: &Object, v: usize) -> Vec3 {
    object.mesh.colors.as_ref().map_or(object.color, |c| c[v])
}
