//! Primitive assembly: a part's triangles lit (per face, or from the lit vertices), clipped,
//! projected, set up for rasterization and binned into bands of rows, in parallel chunks.
//! Each chunk writes its triangles straight into their own slots of the frame's list (one a
//! mesh triangle; the rare extra pieces of a clipped triangle are appended after the part),
//! and the bins are merged in submission order (so the image is the same for any number of
//! threads).

use std::sync::atomic::{AtomicU64, AtomicU8, Ordering};

use glam::{Vec2, Vec3};
use lighting_math::PerPixelRegions;
use rayon::prelude::*;
use scene::{Scene, Shading};

use crate::clip::{classify, clip_triangle, ClipVertex, MAX_ATTRIBUTES};
use crate::model::{
    flat_color, interpolation, lit_colors, lit_material, prefetch_vertex, triangle_vertices, AttributeWindow,
    Interpolation,
};
use crate::raster::{dropped_before_setup, setup, CullFace, ScreenVertex, Triangle};
use crate::vertex::{layout, project, Lighting, VertexScratch};

/// Rows per band: the unit of parallel work (here, where triangles are binned by band).
pub const BAND_ROWS: usize = 16;

/// How many triangles ahead the setup (and binning, and a strip-path frame's strips) asks
/// for their vertices (see [`VertexScratch::prefetch`]).
pub(crate) const PREFETCH_AHEAD: usize = 8;

/// Triangles per chunk of the parallel setup.
const SETUP_CHUNK: usize = 2048;

/// The same where each triangle's error bound is computed (adaptive): more work a triangle,
/// so smaller chunks keep both threads busy on small meshes.
const BOUNDED_SETUP_CHUNK: usize = 256;

/// Where a part's triangles go: the target's size, the faces to cull and the part's id.
#[derive(Clone, Copy)]
pub(crate) struct Target {
    pub width: u32,
    pub height: u32,
    pub cull: CullFace,
    pub part: u32,
}

/// How a part is shaded: its object's model and, in a frame of several models or an adaptive
/// one (`mixed`), the budget of the adaptive model; each triangle then says whether it is
/// shaded per pixel ([`Triangle::per_pixel`]).
#[derive(Clone, Copy)]
pub(crate) struct PartShading<'a> {
    pub shading: Shading,
    pub mixed: bool,
    pub budget: f32,
    /// Adaptive: the object's decisions so far, per mesh triangle (see [`Decisions`]); else
    /// none.
    pub decisions: Decided<'a>,
}

/// A triangle whose decision is not known yet.
const UNDECIDED: u8 = 0;
/// A triangle interpolated everywhere.
const INTERPOLATED: u8 = 1;
/// A triangle shaded per pixel everywhere.
const PER_PIXEL: u8 = 2;
/// A triangle shaded per pixel in some regions: they are in [`Decisions::regions`].
const PARTLY: u8 = 3;

/// An adaptive object's decisions, as the setup reads and writes them.
#[derive(Clone, Copy, Default)]
pub(crate) struct Decided<'a> {
    /// Per mesh triangle: [`UNDECIDED`], [`INTERPOLATED`], [`PER_PIXEL`] or [`PARTLY`].
    states: &'a [AtomicU8],
    /// Per mesh triangle: the regions of a [`PARTLY`] one.
    regions: &'a [AtomicU64],
}

impl Decided<'_> {
    /// Mesh triangle `t`'s regions shaded per pixel, where decided.
    #[inline(always)]
    fn get(&self, t: usize) -> Option<PerPixelRegions> {
        match self.states.get(t)?.load(Ordering::Acquire) {
            INTERPOLATED => Some(PerPixelRegions::NONE),
            PER_PIXEL => Some(PerPixelRegions::ALL),
            PARTLY => Some(PerPixelRegions::from_bits(self.regions[t].load(Ordering::Relaxed))),
            _ => None,
        }
    }

    /// Keeps mesh triangle `t`'s decision (nothing where the object keeps none).
    #[inline(always)]
    fn set(&self, t: usize, regions: PerPixelRegions) {
        let Some(state) = self.states.get(t) else { return };
        let decided = if regions.is_none() {
            INTERPOLATED
        } else if regions.is_all() {
            PER_PIXEL
        } else {
            self.regions[t].store(regions.bits(), Ordering::Relaxed);
            PARTLY
        };
        // Release: the regions are seen by whoever sees the state.
        state.store(decided, Ordering::Release);
    }
}

/// An adaptive object's per-triangle decisions, kept while nothing they depend on changes
/// (the mesh, the model matrix, the eye, the lights, the materials, the budget, the specular
/// model): a still view pays for the error bound once, a moving one every frame.
#[derive(Default)]
pub(crate) struct Decisions {
    mesh: usize,
    model: glam::Mat4,
    eye: Vec3,
    view: lighting_math::Eye,
    lights: lighting_math::LightSet,
    materials: Vec<lighting_math::Material>,
    budget: f32,
    specular: lighting_math::SpecularModel,
    /// Per mesh triangle: [`UNDECIDED`], [`INTERPOLATED`], [`PER_PIXEL`] or [`PARTLY`].
    states: Vec<AtomicU8>,
    /// Per mesh triangle: the regions of a [`PARTLY`] one.
    regions: Vec<AtomicU64>,
}

impl Decisions {
    /// Forgets the decisions if anything they depend on differs from the last frame's.
    pub fn refresh(&mut self, scene: &Scene, object: &scene::Object, frame: &crate::vertex::ShadingFrame) {
        let mesh = std::sync::Arc::as_ptr(&object.mesh) as usize;
        let materials = object.parts.iter().map(|p| p.material);
        let same = self.mesh == mesh
            && self.states.len() == object.mesh.triangle_count()
            && self.model == object.model
            && self.eye == frame.eye
            && self.view == frame.view
            && self.lights == frame.lights
            && self.materials.iter().copied().eq(materials.clone())
            && self.budget == scene.error_budget
            && self.specular == scene.specular;
        if same {
            return;
        }
        (self.mesh, self.model, self.eye, self.view) = (mesh, object.model, frame.eye, frame.view);
        self.lights.clone_from(&frame.lights);
        self.materials.clear();
        self.materials.extend(materials);
        (self.budget, self.specular) = (scene.error_budget, scene.specular);
        let count = object.mesh.triangle_count();
        self.states.clear();
        self.states.resize_with(count, || AtomicU8::new(UNDECIDED));
        // Read only where a state says so: the old values may stay.
        self.regions.resize_with(count, AtomicU64::default);
    }

    /// The decisions, for the setup to read and write.
    pub fn decided(&self) -> Decided<'_> {
        Decided { states: &self.states, regions: &self.regions }
    }
}

/// The kept corner attributes of a frame's triangles: triangle `i`'s corner `k` holds
/// attributes `window.first..` at `data[i·stride + k·len..]`.
#[derive(Clone, Copy)]
pub(crate) struct CornerAttributes<'a> {
    /// The values, triangle after triangle.
    pub data: &'a [f32],
    /// Which attributes they are.
    pub window: AttributeWindow,
}

impl<'a> CornerAttributes<'a> {
    /// Triangle `id`'s three corners; `window` is the frame's (a kernel passes it as a
    /// constant, see the kernels' `model::window`).
    #[inline(always)]
    pub fn of(&self, id: u32, window: AttributeWindow) -> Corners<'a> {
        debug_assert_eq!(window, self.window);
        let (AttributeWindow { first, len }, stride) = (window, window.stride());
        let start = id as usize * stride;
        Corners { values: &self.data[start..start + stride], first, len }
    }
}

/// One triangle's corner attributes (see [`CornerAttributes`]).
#[derive(Clone, Copy)]
pub(crate) struct Corners<'a> {
    values: &'a [f32],
    first: usize,
    len: usize,
}

impl<'a> Corners<'a> {
    /// The corners `values` of one triangle, for `window` (`3 · window.len` floats).
    #[inline(always)]
    pub fn new(values: &'a [f32], window: AttributeWindow) -> Self {
        Corners { values, first: window.first, len: window.len }
    }
}

impl Corners<'_> {
    /// Attribute `at` of corner `k` (in the triangle's set-up vertex order).
    #[inline(always)]
    pub fn get(&self, k: usize, at: usize) -> f32 {
        self.values[k * self.len + at - self.first]
    }

    /// Attributes `at..at + 3` of corner `k`.
    #[inline(always)]
    pub fn vec3(&self, k: usize, at: usize) -> Vec3 {
        Vec3::new(self.get(k, at), self.get(k, at + 1), self.get(k, at + 2))
    }

    /// Attributes `at..at + 2` of corner `k`.
    #[inline(always)]
    pub fn vec2(&self, k: usize, at: usize) -> Vec2 {
        Vec2::new(self.get(k, at), self.get(k, at + 1))
    }
}

/// A band's column range when no triangle reaches it.
const NO_COLUMNS: (i32, i32) = (i32::MAX, 0);

/// Marks a chunk's bin entry as an extra piece (an index into [`Chunk`]'s extra lists, not a
/// slot).
const EXTRA: u32 = 1 << 31;

/// One chunk's bins (binned as its triangles are set up, while each is in cache) and the
/// pieces of its clipped triangles past each one's first (with their corner attributes and,
/// where the frame keeps them, planes): the first piece goes into the triangle's own slot of
/// the frame's list ([`Slots`]).
#[derive(Default)]
pub(crate) struct Chunk {
    extra_triangles: Vec<Triangle>,
    extra_attributes: Vec<f32>,
    extra_planes: Vec<[f32; 4]>,
    /// Per band of [`BAND_ROWS`] rows, the chunk's triangles that reach it, in order: each a
    /// slot (the mesh triangle's offset in the chunk) or `EXTRA |` an index into
    /// `extra_triangles`.
    bins: Vec<Vec<u32>>,
    /// Per band, the columns `low..high` its triangles in this chunk reach (`(i32::MAX, 0)`
    /// for none).
    columns: Vec<(i32, i32)>,
    /// The bands `bands.0..bands.1` that some triangle of the chunk reaches.
    bands: (usize, usize),
    /// How many of its triangles are shaded per pixel.
    per_pixel: usize,
    /// How many triangles it set up.
    count: usize,
}

impl Chunk {
    /// Empties the chunk for a frame of `bands` bands.
    fn clear(&mut self, bands: usize) {
        self.extra_triangles.clear();
        self.extra_attributes.clear();
        self.extra_planes.clear();
        let bands_used = self.bands;
        // (An empty chunk's range is `(bands, 0)`.)
        let used = |len: usize| bands_used.0.min(bands_used.1).min(len)..bands_used.1.min(len);
        let in_bins = used(self.bins.len());
        for bin in &mut self.bins[in_bins] {
            bin.clear();
        }
        self.columns.clear();
        self.columns.resize(bands, NO_COLUMNS);
        self.bins.resize_with(bands, Vec::new);
        (self.bands, self.per_pixel, self.count) = ((bands, 0), 0, 0);
    }
}

/// A chunk's slots in the frame's lists: one triangle, its corners' attributes and (where the
/// frame keeps them; else empty) its plane per mesh triangle of the chunk.
struct Slots<'a> {
    triangles: &'a mut [Triangle],
    attributes: &'a mut [f32],
    planes: &'a mut [[f32; 4]],
}

impl<'a> Slots<'a> {
    /// The first `n` slots and the rest (`stride` floats of attributes a slot).
    fn split_at(self, n: usize, stride: usize) -> (Slots<'a>, Slots<'a>) {
        let (t0, t1) = self.triangles.split_at_mut(n);
        let (a0, a1) = self.attributes.split_at_mut(n * stride);
        let (p0, p1) = self.planes.split_at_mut(n.min(self.planes.len()));
        (
            Slots { triangles: t0, attributes: a0, planes: p0 },
            Slots { triangles: t1, attributes: a1, planes: p1 },
        )
    }
}

/// Where a chunk sets its triangles up: the triangle being set up's slot, then the chunk's
/// extra pieces.
struct ChunkSink<'a, 'b> {
    chunk: &'b mut Chunk,
    slots: &'b mut Slots<'a>,
    /// The slot of the mesh triangle being set up, and whether a piece of it has filled it.
    slot: usize,
    filled: bool,
}

impl Sink for ChunkSink<'_, '_> {
    /// Writes a set-up triangle and its corners' attributes into its slot (or, past its
    /// triangle's first piece, the chunk's extra lists) and bins it into the bands it reaches.
    #[inline(always)]
    fn push(&mut self, t: Triangle, corners: &[f32]) {
        let chunk = &mut *self.chunk;
        let (first, last) = (t.y0 as usize / BAND_ROWS, (t.y1 as usize - 1) / BAND_ROWS);
        chunk.bands = (chunk.bands.0.min(first), chunk.bands.1.max(last + 1));
        chunk.per_pixel += t.per_pixel as usize;
        chunk.count += 1;
        for columns in &mut chunk.columns[first..=last] {
            *columns = (columns.0.min(t.x0), columns.1.max(t.x1));
        }
        let local = if self.filled {
            let extra = chunk.extra_triangles.len() as u32;
            chunk.extra_triangles.push(t);
            chunk.extra_attributes.extend_from_slice(corners);
            EXTRA | extra
        } else {
            self.filled = true;
            let stride = corners.len();
            self.slots.attributes[self.slot * stride..][..stride].copy_from_slice(corners);
            self.slots.triangles[self.slot] = t;
            self.slot as u32
        };
        for bin in &mut chunk.bins[first..=last] {
            bin.push(local);
        }
    }
}

/// The frame's set-up triangles, in submission order, and (for a Phong frame with an object
/// shaded from the eye) each one's plane `n · p = d` as `[n, d]` in its object's shading frame
/// (formed in f64; zero for objects shaded from their centre): Phong rebuilds those objects'
/// positions from the view rays.
///
/// Each part takes one slot a mesh triangle, then its clipped triangles' extra pieces; a
/// culled triangle's slot is a hole that no bin names. The lists keep their length between
/// frames (their first `len` slots are this frame's), so that the chunks write into them
/// without a pass that fills them first.
#[derive(Default)]
pub(crate) struct SetUp {
    triangles: Vec<Triangle>,
    /// The corner attributes of `triangles` (see [`CornerAttributes`]).
    attributes: Vec<f32>,
    planes: Vec<[f32; 4]>,
    /// How many slots this frame uses so far.
    len: usize,
    /// How many triangles this frame has set up so far.
    count: usize,
    /// Which attributes `attributes` keeps.
    pub window: AttributeWindow,
    /// Whether `planes` is kept this frame.
    pub keeps_planes: bool,
    /// Per band of [`BAND_ROWS`] rows, the indices of the triangles that reach it, in
    /// submission order.
    bins: Vec<Vec<u32>>,
    /// How many of the frame's triangles are shaded per pixel.
    per_pixel: usize,
    /// Per band, the columns `low..high` its triangles reach (`(i32::MAX, 0)` for none).
    columns: Vec<(i32, i32)>,
}

impl SetUp {
    /// Starts a frame `height` rows tall: no triangles, corners keeping `window`.
    pub fn start(&mut self, window: AttributeWindow, keeps_planes: bool, height: u32) {
        (self.len, self.count, self.window, self.keeps_planes, self.per_pixel) =
            (0, 0, window, keeps_planes, 0);
        let bands = (height as usize).div_ceil(BAND_ROWS);
        self.bins.resize_with(bands, Vec::new);
        for bin in &mut self.bins {
            bin.clear();
        }
        self.columns.clear();
        self.columns.resize(bands, NO_COLUMNS);
    }

    /// The columns `low..high` that the triangles of band `band` reach (`low ≥ high` for
    /// none): outside them a band's depth, ids and pixels are never read by rasterization.
    pub fn columns(&self, band: usize) -> (usize, usize) {
        let (low, high) = self.columns[band];
        (low.max(0) as usize, high.max(0) as usize)
    }

    /// The number of bands of [`BAND_ROWS`] rows this frame has.
    pub fn band_count(&self) -> usize {
        self.bins.len()
    }

    /// How many triangles the frame has set up.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Per band of [`BAND_ROWS`] rows, the triangles (indices into [`SetUp::triangles`]) that
    /// reach it, in submission order (never a hole).
    pub fn bins(&self) -> &[Vec<u32>] {
        &self.bins
    }

    /// How many of the frame's triangles are shaded per pixel.
    pub fn per_pixel(&self) -> usize {
        self.per_pixel
    }

    /// The frame's set-up triangles, by slot (the holes hold stale triangles: only the bins
    /// say which are this frame's).
    pub fn triangles(&self) -> &[Triangle] {
        &self.triangles[..self.len]
    }

    /// Their corner attributes.
    pub fn attributes(&self) -> CornerAttributes<'_> {
        CornerAttributes { data: &self.attributes[..self.len * self.window.stride()], window: self.window }
    }

    /// Their planes (empty unless [`SetUp::keeps_planes`]).
    pub fn planes(&self) -> &[[f32; 4]] {
        if self.keeps_planes {
            &self.planes[..self.len]
        } else {
            &[]
        }
    }

    /// Makes the lists at least `end` slots long. Grown, never shrunk: only new room is
    /// filled.
    fn grow(&mut self, end: usize) {
        let stride = self.window.stride();
        if self.triangles.len() < end {
            self.triangles.resize(end, Triangle::default());
        }
        if self.attributes.len() < end * stride {
            self.attributes.resize(end * stride, 0.0);
        }
        if self.keeps_planes && self.planes.len() < end {
            self.planes.resize(end, [0.0; 4]);
        }
    }

    /// The slots `range`, for the chunks to set up into.
    fn slots(&mut self, range: std::ops::Range<usize>) -> Slots<'_> {
        let stride = self.window.stride();
        let planes = if self.keeps_planes { &mut self.planes[range.clone()] } else { &mut [] };
        Slots {
            attributes: &mut self.attributes[range.start * stride..range.end * stride],
            triangles: &mut self.triangles[range],
            planes,
        }
    }

    /// Takes in a part's `chunks`, set up into the `slots` slots from `self.len` on (`chunk`
    /// a chunk): their extra pieces appended after, their bins merged in parallel.
    fn append(&mut self, chunks: &[Chunk], slots: usize, chunk: usize) {
        let bands =
            chunks.iter().fold((usize::MAX, 0), |(low, high), c| (low.min(c.bands.0), high.max(c.bands.1)));
        self.per_pixel += chunks.iter().map(|c| c.per_pixel).sum::<usize>();
        self.count += chunks.iter().map(|c| c.count).sum::<usize>();
        let range = bands.0.min(bands.1)..bands.1;
        for c in chunks {
            for (columns, &of_chunk) in self.columns[range.clone()].iter_mut().zip(&c.columns[range.clone()])
            {
                *columns = (columns.0.min(of_chunk.0), columns.1.max(of_chunk.1));
            }
        }
        let start = self.len;
        // The extra pieces (rare: a triangle cut by the near or far plane) after the slots.
        let extras = chunks.iter().map(|c| c.extra_triangles.len()).sum::<usize>();
        let end = start + slots + extras;
        if extras > 0 {
            self.grow(end);
            let stride = self.window.stride();
            let mut at = start + slots;
            for c in chunks {
                let n = c.extra_triangles.len();
                self.triangles[at..at + n].copy_from_slice(&c.extra_triangles);
                self.attributes[at * stride..(at + n) * stride].copy_from_slice(&c.extra_attributes);
                if self.keeps_planes {
                    self.planes[at..at + n].copy_from_slice(&c.extra_planes);
                }
                at += n;
            }
        }
        // Each band's bin gets the chunks' bins one after another, each entry its slot's or
        // its extra piece's index in the frame's list.
        let merge = |(band, bin): (usize, &mut Vec<u32>)| {
            let mut extra = (start + slots) as u32;
            for (c, of_chunk) in chunks.iter().enumerate() {
                let slot = (start + c * chunk) as u32;
                bin.extend(of_chunk.bins[bands.0 + band].iter().map(|&local| {
                    if local & EXTRA == 0 {
                        slot + local
                    } else {
                        extra + (local & !EXTRA)
                    }
                }));
                extra += of_chunk.extra_triangles.len() as u32;
            }
        };
        let bins = &mut self.bins[range];
        if chunks.len() == 1 {
            bins.iter_mut().enumerate().for_each(merge);
        } else {
            bins.par_iter_mut().enumerate().for_each(merge);
        }
        self.len = end;
    }
}

/// Sets up one part's triangles (their vertices transformed, and lit where per-vertex, in
/// the job's scratch) into `set_up`; `chunks` are the per-chunk bins and extra lists, reused.
pub(crate) fn assemble_part(job: &PartJob, chunks: &mut Vec<Chunk>, set_up: &mut SetUp) {
    let part = job.part;
    let first = part.indices.start / 3;
    let count = part.indices.end / 3 - first;
    let chunk = if job.how.shading == Shading::Adaptive { BOUNDED_SETUP_CHUNK } else { SETUP_CHUNK };
    let used = count.div_ceil(chunk);
    if chunks.len() < used {
        chunks.resize_with(used, Chunk::default);
    }
    let chunks = &mut chunks[..used];
    let job = ChunkJob {
        part: *job,
        first,
        count,
        chunk,
        keeps_planes: set_up.keeps_planes,
        bands: set_up.band_count(),
    };
    let start = set_up.len;
    set_up.grow(start + count);
    set_up_chunks(&job, chunks, 0, set_up.slots(start..start + count));
    set_up.append(chunks, count, chunk);
}

/// Sets up `chunks` (the first chunk `c`) into their `slots`, halves in parallel (one chunk
/// runs on the calling thread: handing it to the pool would only add a wait).
fn set_up_chunks(job: &ChunkJob, chunks: &mut [Chunk], c: usize, slots: Slots) {
    match chunks {
        // A part without triangles.
        [] => return,
        [out] => return set_up_chunk(job, c, out, slots),
        _ => {}
    }
    let half = chunks.len() / 2;
    let (left, right) = chunks.split_at_mut(half);
    let (first, rest) = slots.split_at(half * job.chunk, job.part.window.stride());
    rayon::join(|| set_up_chunks(job, left, c, first), || set_up_chunks(job, right, c + half, rest));
}

/// What setting up one part's triangles needs.
#[derive(Clone, Copy)]
pub(crate) struct PartJob<'a> {
    /// The scene (its flat source and specular model).
    pub scene: &'a Scene,
    /// The part's object.
    pub object: &'a scene::Object,
    /// The part.
    pub part: &'a scene::Part,
    /// The object's transformed (and, where per-vertex, lit) vertices.
    pub scratch: &'a VertexScratch,
    /// The object's lighting.
    pub lighting: &'a Lighting<'a>,
    /// Where its triangles go.
    pub target: Target,
    /// How they are shaded.
    pub how: PartShading<'a>,
    /// The corner attributes the frame keeps.
    pub window: AttributeWindow,
}

/// Where set-up triangles go: a chunk's lists, or a kernel that shades them at once.
pub(crate) trait Sink {
    /// Takes one set-up triangle (a piece of a mesh triangle) and its corners' attributes
    /// (the [`Sink::window`] of the frame's [`AttributeWindow`], in the triangle's vertex
    /// order).
    fn push(&mut self, t: Triangle, corners: &[f32]);

    /// The attributes it takes of a triangle's corners: the frame's `window`, or (a sink that
    /// shades a mixed frame's interpolated triangles at once) only what those read.
    #[inline(always)]
    fn window(&self, window: AttributeWindow, _per_pixel: bool) -> AttributeWindow {
        window
    }
}

/// What every chunk of one part's setup shares.
struct ChunkJob<'a> {
    part: PartJob<'a>,
    /// The part's first triangle and its number of triangles.
    first: usize,
    count: usize,
    /// Triangles per chunk.
    chunk: usize,
    keeps_planes: bool,
    bands: usize,
}

/// Sets up chunk `c` of a part's triangles into its `slots` and `out`: each triangle's
/// vertices gathered, lit where the model needs it, clipped, projected, set up and binned.
#[inline(always)]
fn set_up_chunk_body(job: &ChunkJob, c: usize, out: &mut Chunk, mut slots: Slots) {
    let ChunkJob { part: ref part_job, first, count, chunk, keeps_planes, .. } = *job;
    let PartJob { object, lighting, .. } = *part_job;
    let forms_planes = keeps_planes && lighting.frame.at_eye;
    let model = object.model.as_dmat4();
    let origin = lighting.frame.origin;
    out.clear(job.bands);
    let start = first + c * chunk;
    let end = (start + chunk).min(first + count);
    let mut sink = ChunkSink { chunk: out, slots: &mut slots, slot: 0, filled: false };
    for t in start..end {
        if t + PREFETCH_AHEAD < end {
            prefetch_triangle(part_job, t + PREFETCH_AHEAD);
        }
        (sink.slot, sink.filled) = (t - start, false);
        let emitted = set_up_triangle(part_job, t, object.mesh.triangle(t), &mut sink);
        if keeps_planes && emitted > 0 {
            let plane = if forms_planes {
                eye_plane(object, &model, origin, object.mesh.triangle(t))
            } else {
                [0.0; 4]
            };
            sink.slots.planes[t - start] = plane;
            sink.chunk.extra_planes.extend(std::iter::repeat_n(plane, emitted - 1));
        }
    }
}

/// The plane of mesh triangle `corners` of `object` (`model`: its transform in f64) relative to
/// the shading frame's `origin`, for positions rebuilt from the eye. The frame list and the
/// strips both form it here, so their per-pixel images agree bit for bit.
#[inline(always)]
pub(crate) fn eye_plane(
    object: &scene::Object,
    model: &glam::DMat4,
    origin: glam::DVec3,
    corners: [usize; 3],
) -> [f32; 4] {
    mesh::triangle_plane(
        corners.map(|v| model.transform_point3(object.mesh.positions[v].as_dvec3()) - origin),
    )
}

crate::with_avx2! {
    /// [`set_up_chunk_body`], with AVX2 where the CPU has it.
    fn set_up_chunk[][](job: &ChunkJob, c: usize, out: &mut Chunk, slots: Slots) => set_up_chunk_body
}

/// Asks the CPU to bring in the vertices of mesh triangle `t` (a few ahead of the one being
/// set up: meshes index them all over).
#[inline(always)]
fn prefetch_triangle(job: &PartJob, t: usize) {
    prefetch_corners(job, job.object.mesh.triangle(t));
}

/// Asks the CPU to bring in the vertices `corners` of a triangle (see [`prefetch_triangle`]).
#[inline(always)]
pub(crate) fn prefetch_corners(job: &PartJob, corners: [usize; 3]) {
    let shading = if job.how.mixed { Shading::Adaptive } else { job.how.shading };
    for v in corners {
        prefetch_vertex(job.scratch, v, shading);
    }
}

/// Sets up mesh triangle `t` of a part (its vertices `corners`) into `out`: its vertices
/// gathered, lit where the model needs it, clipped, projected and set up; returns how many
/// triangles it gave `out` (a clipped triangle becomes a fan, a hidden one none).
#[inline(always)]
pub(crate) fn set_up_triangle<S: Sink>(job: &PartJob, t: usize, corners: [usize; 3], out: &mut S) -> usize {
    let PartJob { scene, object, part, scratch, lighting, target, how, window } = *job;
    let outcodes = [scratch.outcodes[corners[0]], scratch.outcodes[corners[1]], scratch.outcodes[corners[2]]];
    let class = classify(outcodes[0], outcodes[1], outcodes[2]);
    // Wholly outside, or a face setup drops for its facing (a back face of a closed mesh,
    // most often): none of its attributes is read. (Without culling, setup drops only faces
    // without area, too rare to test for here.)
    if class.is_none() {
        return 0;
    }
    if target.cull != CullFace::None && class == Some(false) {
        let snapped = [scratch.snapped[corners[0]], scratch.snapped[corners[1]], scratch.snapped[corners[2]]];
        if dropped_before_setup(snapped, target.cull) {
            return 0;
        }
    }
    let (shading, flat_source) = (how.shading, scene.flat_source);
    // A mixed frame keeps Phong's attributes for a triangle that may be shaded per pixel; one
    // known to be interpolated reads its lit colors only (the others stay zero).
    let interpolated =
        shading == Shading::Gouraud || how.decisions.get(t).is_some_and(PerPixelRegions::is_none);
    let fetched = match how.mixed {
        true if interpolated => Shading::Gouraud,
        true => Shading::Phong,
        false => shading,
    };
    // A back face of a two-sided part is lit with its negated normals.
    let back = part.material.two_sided && scratch.back_facing(corners, lighting.frame.eye);
    let vertices = triangle_vertices(object, scratch, corners, fetched, back);
    // Lit (and decided) only if some of it is set up (not for a culled or clipped-away face).
    let flat = || {
        if how.mixed || shading != Shading::Flat {
            Vec3::ZERO
        } else {
            let material = lit_material(part);
            flat_color(object, scratch, (corners, back), &material, (shading, flat_source), lighting)
        }
    };
    let gouraud = || {
        let lit = || corners.map(|v| lit_colors(scratch, back)[v]);
        if let Some(regions) = how.decisions.get(t) {
            return Interpolation { lit: (!regions.is_all()).then(lit), regions };
        }
        let (material, specular) = (&lit_material(part), scene.specular);
        let models = (shading, flat_source);
        let decided =
            interpolation(object, scratch, (corners, back), material, models, specular, how.budget, lighting);
        how.decisions.set(t, decided.regions);
        decided
    };
    let decide = Decide { mixed: how.mixed, per_pixel: shading.is_per_pixel(), gouraud };
    let projected = corners.map(|v| scratch.screen[v]);
    emit(out, window, (vertices, projected, class), flat, decide, target)
}

/// How [`emit`] decides whether a triangle is shaded per pixel.
struct Decide<G: Fn() -> Interpolation> {
    /// A mixed frame: `gouraud` decides (its colors replace the surface colors where it is
    /// interpolated everywhere, and go to [`layout::LIT`] where only in some regions).
    mixed: bool,
    /// Otherwise: whether the frame's model is shaded per pixel.
    per_pixel: bool,
    /// How a triangle is shaded ([`interpolation`]).
    gouraud: G,
}

/// Writes `colors` over attributes `at..at + 3` of three vertices' `attributes`.
fn replace_colors<'a>(
    attributes: impl Iterator<Item = &'a mut [f32; MAX_ATTRIBUTES]>,
    colors: [Vec3; 3],
    at: usize,
) {
    for (a, c) in attributes.zip(colors) {
        a[at..at + 3].copy_from_slice(&c.to_array());
    }
}

/// Clips (where needed), projects and sets up one triangle (its corners, their screen
/// positions from [`project`], used where it needs no clipping, and its [`classify`]),
/// appending the result and its
/// corners' `window` of attributes; returns how many triangles it appended (a clipped
/// triangle becomes a fan, a hidden one none).
#[inline(always)]
fn emit<S: Sink, G: Fn() -> Interpolation>(
    out: &mut S,
    window: AttributeWindow,
    (mut vertices, projected, class): ([ClipVertex; 3], [[f32; 4]; 3], Option<bool>),
    flat: impl Fn() -> Vec3,
    decide: Decide<G>,
    target: Target,
) -> usize {
    let flat_color = None;
    let Target { width, height, .. } = target;
    // Decided once, when the first piece is set up; a clipped triangle's corners interpolate
    // the colors, so there they are replaced before clipping. Its pieces' weights are not
    // the triangle's, so they cannot find its regions: it is shaded per pixel everywhere
    // unless it is interpolated everywhere.
    let mut decided: Option<Interpolation> = None;
    let recolor = class != Some(true);
    if decide.mixed && !recolor {
        let mut interpolation = (decide.gouraud)();
        match interpolation.lit {
            Some(lit) if interpolation.regions.is_none() => {
                replace_colors(vertices.iter_mut().map(|v| &mut v.attributes), lit, layout::COLOR)
            }
            _ => interpolation = Interpolation::PER_PIXEL,
        }
        decided = Some(interpolation);
    }
    let at = |[x, y, z, inv_w]: [f32; 4], v: &ClipVertex| ScreenVertex {
        x,
        y,
        z,
        inv_w,
        attributes: v.attributes,
    };
    let screen = |v: &ClipVertex| at(project(v.clip, width, height), v);
    let mut pieces = Pieces { out, window, target, flat, flat_color, decide, decided, recolor, pushed: 0 };
    match class {
        None => {}
        Some(false) => pieces.push([0, 1, 2].map(|k| at(projected[k], &vertices[k])), 7),
        Some(true) => {
            let mut polygon = [ClipVertex::default(); 9];
            let n = clip_triangle(vertices, &mut polygon);
            // A fan keeps the polygon's winding, so culling still sees the original face. Of
            // each fan triangle, wireframe draws the edges on the polygon's boundary only.
            for k in 1..n.saturating_sub(1) {
                let edges = (k == 1) as u8 | 2 | (((k + 2 == n) as u8) << 2);
                pieces.push([screen(&polygon[0]), screen(&polygon[k]), screen(&polygon[k + 1])], edges);
            }
        }
    }
    pieces.pushed
}

/// What [`emit`] sets up the pieces of one triangle with (a struct with an inlined method,
/// not a closure: a closure is compiled apart, without the AVX2 of the setup it runs in).
struct Pieces<'a, S: Sink, F: Fn() -> Vec3, G: Fn() -> Interpolation> {
    out: &'a mut S,
    window: AttributeWindow,
    target: Target,
    flat: F,
    /// The flat color, once lit.
    flat_color: Option<Vec3>,
    decide: Decide<G>,
    /// The decision, once made.
    decided: Option<Interpolation>,
    /// Whether a decided triangle's corner colors are replaced here (not before clipping).
    recolor: bool,
    /// How many pieces it has set up.
    pushed: usize,
}

/// Packs `window` of the corners `tri` in `order` into `out`; returns `window`.
#[inline(always)]
fn pack_corners(
    tri: &[ScreenVertex; 3],
    order: [usize; 3],
    window: AttributeWindow,
    out: &mut [f32; 3 * MAX_ATTRIBUTES],
) -> AttributeWindow {
    let range = window.first..window.first + window.len;
    for (k, &corner) in order.iter().enumerate() {
        out[k * window.len..(k + 1) * window.len].copy_from_slice(&tri[corner].attributes[range.clone()]);
    }
    window
}

impl<S: Sink, F: Fn() -> Vec3, G: Fn() -> Interpolation> Pieces<'_, S, F, G> {
    /// Sets up one piece (the triangle, or a triangle of its clipped fan) and appends it.
    #[inline(always)]
    fn push(&mut self, mut tri: [ScreenVertex; 3], edges: u8) {
        let Target { width, height, cull, part } = self.target;
        if let Some(mut t) = setup(tri, width, height, cull) {
            t.part = part;
            t.flat_color = *self.flat_color.get_or_insert_with(&self.flat);
            t.edges = edges;
            t.per_pixel = self.decide.per_pixel;
            t.regions = if t.per_pixel { PerPixelRegions::ALL } else { PerPixelRegions::NONE };
            if self.decide.mixed {
                let Interpolation { lit, regions } = *self.decided.get_or_insert_with(&self.decide.gouraud);
                t.per_pixel = !regions.is_none();
                // In the set-up vertex order.
                t.regions = if t.swapped { regions.swapped() } else { regions };
                if let (Some(lit), true) = (lit, self.recolor) {
                    let at = if regions.is_none() { layout::COLOR } else { layout::LIT };
                    replace_colors(tri.iter_mut().map(|v| &mut v.attributes), lit, at);
                }
            }
            // Setup swapped corners 1 and 2 to make the triangle clockwise.
            let order = if t.swapped { [0, 2, 1] } else { [0, 1, 2] };
            // Each branch packs a window known when compiled (a copy of a run-time length
            // calls `memmove`); outside a mixed frame the two are the same.
            let mut corners = [0.0; 3 * MAX_ATTRIBUTES];
            let window = if t.per_pixel {
                pack_corners(&tri, order, self.out.window(self.window, true), &mut corners)
            } else {
                pack_corners(&tri, order, self.out.window(self.window, false), &mut corners)
            };
            self.out.push(t, &corners[..window.stride()]);
            self.pushed += 1;
        }
    }
}
