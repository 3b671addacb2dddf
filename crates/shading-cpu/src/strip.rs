//! Immediate frames: flat, Gouraud and (in f32) adaptive or mixed (no texture, no wireframe)
//! set up and shaded strip by strip of rows, each triangle rasterized as soon as it is set up,
//! while it is still in registers: no list of set-up triangles is written to memory and read
//! back. An adaptive strip draws every triangle interpolated first (Gouraud's arithmetic, its
//! lit corners) and lists only those shaded per pixel (in some or all of their regions). Once
//! it has rasterized everything, each listed triangle is rasterized again and shaded per pixel
//! where its depth is still the buffer's (and its region is per pixel): each visible pixel
//! once, with no visibility buffer.
//!
//! The setup stage transforms (and lights) the vertices and bins each mesh triangle, in
//! parallel chunks of [`CHUNK`], by the strips of [`STRIP_ROWS`] rows its bounding box reaches
//! (found from the snapped vertices as setup finds it; every strip where it needs clipping):
//! into each strip's bin where it reaches at most [`MOST_BINS`] strips, else once into the
//! chunk's wide list. Each strip then walks the frame's parts and chunks in submission order,
//! its bin merged with the wide triangles that reach it, and sets up, exactly as a frame with a
//! list would, each of those triangles. A triangle that crosses strips is set up once in each,
//! identically, so the image is bit-identical for any number of threads.

use rayon::prelude::*;
use scene::{Scene, Shading};

use crate::assemble::{
    eye_plane, prefetch_corners, set_up_triangle, CornerAttributes, Corners, Decided, Decisions, PartJob,
    PartShading, Sink, Target, PREFETCH_AHEAD,
};
use crate::clip::classify;
use crate::model::{self, AttributeWindow};
use crate::pixel::Pixel;
use crate::raster::{pixels_between, CullFace, Triangle};
use crate::shade::{
    forward_kept_apart, forward_triangle, forward_triangle_apart, lit_corners, KeptSpans, ShadeInputs,
    VisiblePass,
};
use crate::vertex::{Lighting, Precision, ShadingFrame, VertexScratch};

/// Rows per strip: the unit of parallel work of a strip-path frame.
pub(crate) const STRIP_ROWS: usize = 32;

/// Mesh triangles per chunk of the parallel binning.
const CHUNK: usize = 2048;

/// Rows or columns `low..high` (`low ≥ high`: none).
type Reach = (u32, u32);

/// Nothing reached.
const NOWHERE: Reach = (u32::MAX, 0);

/// The union of two reaches.
#[inline(always)]
fn union(a: Reach, b: Reach) -> Reach {
    (a.0.min(b.0), a.1.max(b.1))
}

/// One part of a strip-path frame, as its strips set it up.
#[derive(Clone, Copy)]
struct StripPart {
    /// The object and the part within it.
    object: u32,
    part: u32,
    /// Its part id ([`Triangle::part`]).
    part_id: u32,
    /// Its object's model (flat or Gouraud).
    shading: Shading,
    /// The faces its object culls.
    cull: CullFace,
    /// Its chunks in [`Strips::chunks`].
    chunks: (usize, usize),
}

/// A triangle reaching more strips than this is kept once, in its chunk's wide list, rather
/// than in the bin of each strip: a triangle then takes at most this many bin entries, however
/// tall it is (memory stays within [`scene::TRIANGLE_BYTES`] a triangle).
const MOST_BINS: usize = 2;

/// One binned mesh triangle: its index and its three vertices (read in order by the strip,
/// not looked up in the mesh).
type Entry = [u32; 4];

/// One chunk of a part's triangles, binned by the strips they may reach.
#[derive(Default)]
struct StripChunk {
    /// Per strip, the chunk's mesh triangles that may reach it (and at most
    /// [`MOST_BINS`] strips), in order.
    bins: Vec<Vec<Entry>>,
    /// The chunk's triangles that may reach more strips, in order, each with the strips
    /// `low..high` it may reach.
    wide: Vec<(Entry, (u32, u32))>,
    /// Per strip, the columns those triangles may reach.
    columns: Vec<Reach>,
    /// The strips `strips.0..strips.1` that some triangle of the chunk may reach.
    strips: (usize, usize),
}

impl StripChunk {
    /// Empties the chunk for a frame of `strips` strips (its lists keep their capacity).
    fn clear(&mut self, strips: usize) {
        let used = self.strips.0.min(self.strips.1).min(self.bins.len())..self.strips.1.min(self.bins.len());
        for bin in &mut self.bins[used] {
            bin.clear();
        }
        self.bins.resize_with(strips, Vec::new);
        self.wide.clear();
        self.columns.clear();
        self.columns.resize(strips, NOWHERE);
        self.strips = (strips, 0);
    }
}

/// A strip-path frame's parts and their triangles binned by strip, reused between frames
/// (the lists keep their capacity).
#[derive(Default)]
pub(crate) struct Strips {
    parts: Vec<StripPart>,
    chunks: Vec<StripChunk>,
    /// How many of `chunks` the frame uses.
    used: usize,
    /// Per strip, the columns its triangles may reach.
    columns: Vec<Reach>,
}

impl Strips {
    /// Starts a frame of `height` rows: no parts.
    pub fn start(&mut self, height: u32) {
        self.parts.clear();
        self.used = 0;
        self.columns.clear();
        self.columns.resize((height as usize).div_ceil(STRIP_ROWS), NOWHERE);
    }

    /// Adds part `p` of `object` (index `o`, its vertices transformed in `scratch` for a
    /// `width × height` target), binning its triangles by the strips they may reach, in
    /// parallel chunks.
    pub fn add_part(
        &mut self,
        (o, object, scratch): (usize, &scene::Object, &VertexScratch),
        (p, part_id): (usize, u32),
        (shading, cull): (Shading, CullFace),
        (width, height): (u32, u32),
    ) {
        let part = &object.parts[p];
        let first = part.indices.start / 3;
        let count = part.indices.end / 3 - first;
        let strips = self.columns.len();
        let (start, end) = (self.used, self.used + count.div_ceil(CHUNK));
        if self.chunks.len() < end {
            self.chunks.resize_with(end, StripChunk::default);
        }
        let bin = |(c, chunk): (usize, &mut StripChunk)| {
            chunk.clear(strips);
            let triangles = (first + c * CHUNK, first + ((c + 1) * CHUNK).min(count));
            bin_chunk(object, scratch, triangles, (width, height), chunk);
        };
        let chunks = &mut self.chunks[start..end];
        if chunks.len() == 1 {
            bin((0, &mut chunks[0]));
        } else {
            chunks.par_iter_mut().enumerate().for_each(bin);
        }
        for chunk in &*chunks {
            for (reach, &of_chunk) in self.columns.iter_mut().zip(&chunk.columns) {
                *reach = union(*reach, of_chunk);
            }
        }
        self.used = end;
        self.parts.push(StripPart {
            object: o as u32,
            part: p as u32,
            part_id,
            shading,
            cull,
            chunks: (start, end),
        });
    }

    /// How many triangles the frame keeps in its chunks' wide lists, and how many bin
    /// entries in all (for tests).
    #[cfg(test)]
    pub fn entries(&self) -> (usize, usize) {
        let used = &self.chunks[..self.used];
        let bins = used.iter().map(|c| c.bins.iter().map(Vec::len).sum::<usize>()).sum();
        (used.iter().map(|c| c.wide.len()).sum(), bins)
    }

    /// Per strip, how many triangles the frame's bins hold (for tests).
    #[cfg(test)]
    pub fn bin_sizes(&self) -> Vec<usize> {
        let used = &self.chunks[..self.used];
        let wide = |c: &StripChunk, strip: usize| {
            c.wide.iter().filter(|(_, (low, high))| *low as usize <= strip && strip < *high as usize).count()
        };
        (0..self.columns.len())
            .map(|strip| used.iter().map(|c| c.bins[strip].len() + wide(c, strip)).sum())
            .collect()
    }

    /// The columns that the triangles of strip `strip` may reach (`low ≥ high`: none):
    /// outside them the strip's depth is never read by rasterization.
    pub fn columns(&self, strip: usize) -> (usize, usize) {
        let (low, high) = self.columns[strip];
        (low as usize, high as usize)
    }
}

/// Bins triangles `triangles.0..triangles.1` of `object` into `chunk` by the strips they reach.
#[inline(always)]
fn bin_chunk_body(
    object: &scene::Object,
    scratch: &VertexScratch,
    triangles: (usize, usize),
    size: (u32, u32),
    chunk: &mut StripChunk,
) {
    for t in triangles.0..triangles.1 {
        if t + PREFETCH_AHEAD < triangles.1 {
            for v in object.mesh.triangle(t + PREFETCH_AHEAD) {
                scratch.prefetch_snapped(v);
            }
        }
        let corners = object.mesh.triangle(t);
        let (rows, columns) = triangle_reach(scratch, corners, size);
        if rows.0 >= rows.1 || columns.0 >= columns.1 {
            continue;
        }
        let (low, high) = (rows.0 as usize / STRIP_ROWS, (rows.1 as usize - 1) / STRIP_ROWS);
        chunk.strips = (chunk.strips.0.min(low), chunk.strips.1.max(high + 1));
        let entry = [t as u32, corners[0] as u32, corners[1] as u32, corners[2] as u32];
        for reach in &mut chunk.columns[low..=high] {
            *reach = union(*reach, columns);
        }
        if high - low < MOST_BINS {
            for bin in &mut chunk.bins[low..=high] {
                bin.push(entry);
            }
        } else {
            chunk.wide.push((entry, (low as u32, high as u32 + 1)));
        }
    }
}

crate::with_avx2! {
    /// [`bin_chunk_body`], with AVX2 where the CPU has it.
    fn bin_chunk[][](
        object: &scene::Object,
        scratch: &VertexScratch,
        triangles: (usize, usize),
        size: (u32, u32),
        chunk: &mut StripChunk,
    ) => bin_chunk_body
}

/// The rows and columns a mesh triangle (its vertices `corners`) may reach on a `width × height` target:
/// its bounding box as setup finds it (from the same snapped corners) where it needs no
/// clipping, every row and column where it does, none where it is entirely outside a clip
/// plane.
#[inline(always)]
fn triangle_reach(
    scratch: &VertexScratch,
    corners: [usize; 3],
    (width, height): (u32, u32),
) -> (Reach, Reach) {
    let outcodes = corners.map(|v| scratch.outcodes[v]);
    match classify(outcodes[0], outcodes[1], outcodes[2]) {
        None => (NOWHERE, NOWHERE),
        Some(true) => ((0, height), (0, width)),
        Some(false) => {
            let [a, b, c] = corners.map(|v| scratch.snapped[v]);
            let span = |k: usize, size: u32| -> Reach {
                let (a, b, c) = (a[k] as i64, b[k] as i64, c[k] as i64);
                let (first, end) = pixels_between(a.min(b).min(c), a.max(b).max(c), size);
                if first >= end {
                    return NOWHERE;
                }
                (first as u32, end as u32)
            };
            (span(1, height), span(0, width))
        }
    }
}

/// What a strip's kernel reads besides the shading inputs.
pub(crate) struct StripFrame<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// The frame's parts and their reach.
    pub strips: &'a Strips,
    /// Each object's transformed (and lit) vertices.
    pub scratches: &'a [VertexScratch],
    /// Each object's shading frame.
    pub frames: &'a [ShadingFrame],
    /// A frame of several models or an adaptive one: each triangle decided as it is set up
    /// (an adaptive object's decisions kept in `decisions`).
    pub mixed: bool,
    /// Each object's decisions (adaptive objects').
    pub decisions: &'a [Decisions],
    /// The lighting's arithmetic and terms.
    pub precision: Precision,
    pub terms: lighting_math::Terms,
    /// The target's size.
    pub width: u32,
    pub height: u32,
}

/// A strip's triangles shaded per pixel (in a mixed frame), kept for the second pass once
/// the strip has rasterized them all.
#[derive(Default)]
pub(crate) struct PerPixelList {
    triangles: Vec<Triangle>,
    /// Their corners' attributes (the frame's window).
    attributes: Vec<f32>,
    /// Their planes, where their object is shaded from the eye (else zero).
    planes: Vec<[f32; 4]>,
    /// The spans the first pass solved for them.
    kept: KeptSpans,
}

impl PerPixelList {
    /// Keeps at most `most` spans for the second pass ([`KeptSpans::limit`]).
    #[cfg(test)]
    pub(crate) fn limit_kept_spans(&mut self, most: usize) {
        self.kept.limit(most);
    }

    /// Empties the list (keeping its capacity).
    fn clear(&mut self) {
        self.triangles.clear();
        self.attributes.clear();
        self.planes.clear();
        self.kept.clear();
    }
}

/// A mixed frame's strip's per-pixel triangles: the list, and the pass that shades them.
pub(crate) struct Deferral<'a, P> {
    pub list: &'a mut PerPixelList,
    pub pass: VisiblePass<P>,
}

/// The mesh triangle being set up, for the plane of a per-pixel piece of an object shaded
/// from the eye (formed in f64 from the mesh, as the frame list forms it).
#[derive(Clone, Copy)]
struct MeshTriangle<'a> {
    object: &'a scene::Object,
    frame: &'a ShadingFrame,
    corners: [usize; 3],
}

/// Shades each triangle a strip's setup gives it at once, into the strip's depth and pixels;
/// in a mixed frame, a triangle shaded per pixel (in all or some of its regions) also goes
/// into the strip's list, for the second pass.
struct ForwardSink<'a, 'b, P: Pixel, const MODEL: u8> {
    inputs: &'a ShadeInputs<'b>,
    rows: (i32, i32),
    width: usize,
    depth: &'a mut [f32],
    pixels: &'a mut [P],
    window: AttributeWindow,
    /// How many triangles whose first row is in the strip it has set up, and how many of
    /// those are shaded per pixel.
    count: usize,
    per_pixel: usize,
    /// A mixed frame's list of per-pixel triangles.
    deferral: Option<Deferral<'a, P>>,
    /// The mesh triangle being set up.
    mesh_triangle: Option<MeshTriangle<'a>>,
}

impl<P: Pixel, const MODEL: u8> Sink for ForwardSink<'_, '_, P, MODEL> {
    /// A mixed frame's interpolated triangles: their lit colors only.
    #[inline(always)]
    fn window(&self, window: AttributeWindow, per_pixel: bool) -> AttributeWindow {
        if MODEL == model::ADAPTIVE && !per_pixel {
            AttributeWindow::of(Shading::Gouraud, false)
        } else {
            window
        }
    }

    #[inline(always)]
    fn push(&mut self, t: Triangle, corners: &[f32]) {
        if t.y1 <= self.rows.0 || t.y0 >= self.rows.1 {
            return;
        }
        // Counted once: in the strip of its first row (which sets it up too).
        let first_row = (t.y0 >= self.rows.0) as usize;
        self.count += first_row;
        let window = self.window(self.window, t.per_pixel);
        let colors = lit_corners::<MODEL>(&t, &Corners::new(corners, window));
        let (inputs, rows, width) = (self.inputs, self.rows, self.width);
        let (depth, pixels) = (&mut *self.depth, &mut *self.pixels);
        if MODEL != model::ADAPTIVE {
            return forward_triangle::<P, MODEL>(inputs, (&t, &colors), rows, width, depth, pixels);
        }
        // The first pass: every triangle interpolated, by Gouraud's arithmetic (a per-pixel
        // triangle's per-pixel lanes are shaded again by the second pass), or its depth
        // alone where it has no lit corners.
        // (Gouraud's kernel reads `per_pixel` as "its depth only": so where it is shaded per
        // pixel everywhere. A flag of the triangle, not an argument: as an argument, this
        // out-of-line call lost its code generation, +12% a frame.)
        let mut first = t;
        first.per_pixel = t.per_pixel && t.regions.is_all();
        if let (Some(deferral), true) = (&mut self.deferral, t.per_pixel) {
            self.per_pixel += first_row;
            let list = &mut *deferral.list;
            list.triangles.push(t);
            list.attributes.extend_from_slice(corners);
            let plane = match self.mesh_triangle {
                Some(MeshTriangle { object, frame, corners }) if frame.at_eye => {
                    eye_plane(object, &object.model.as_dmat4(), frame.origin, corners)
                }
                _ => [0.0; 4],
            };
            list.planes.push(plane);
            // Its spans kept for the second pass, which then solves no row again.
            let kept = &mut list.kept;
            let first = (&first, &colors);
            return forward_kept_apart::<P, { model::GOURAUD }>(
                inputs, first, rows, width, depth, pixels, kept,
            );
        }
        forward_triangle_apart::<P, { model::GOURAUD }>(
            inputs,
            (&first, &colors),
            rows,
            width,
            depth,
            pixels,
        );
    }
}

/// Sets up, in submission order, the triangles binned for strip `strip` of `frame`, each
/// into `sink` (corners keeping `window`).
#[inline(always)]
fn walk_strip<'a, P: Pixel, const MODEL: u8>(
    frame: &'a StripFrame,
    strip: usize,
    window: AttributeWindow,
    sink: &mut ForwardSink<'a, '_, P, MODEL>,
) {
    let strips = frame.strips;
    let scene = frame.scene;
    for part in &strips.parts {
        let o = part.object as usize;
        let object = &scene.objects[o];
        let shading_frame = &frame.frames[o];
        let lighting = Lighting { frame: shading_frame, precision: frame.precision, terms: frame.terms };
        let decisions = match frame.decisions.get(o) {
            Some(decisions) if part.shading == Shading::Adaptive => decisions.decided(),
            _ => Decided::default(),
        };
        let job = PartJob {
            scene,
            object,
            part: &object.parts[part.part as usize],
            scratch: &frame.scratches[o],
            lighting: &lighting,
            target: Target { width: frame.width, height: frame.height, cull: part.cull, part: part.part_id },
            how: PartShading {
                shading: part.shading,
                mixed: frame.mixed,
                budget: scene.error_budget,
                decisions,
            },
            window,
        };
        let corners = |[_, a, b, c]: Entry| [a as usize, b as usize, c as usize];
        let here = strip as u32;
        let of = (object, shading_frame);
        for chunk in &strips.chunks[part.chunks.0..part.chunks.1] {
            // The strip's bin and the chunk's wide triangles that reach it, merged in order.
            let (bin, wide) = (&chunk.bins[strip], &chunk.wide);
            let mut w = 0;
            for (i, &entry) in bin.iter().enumerate() {
                if let Some(&ahead) = bin.get(i + PREFETCH_AHEAD) {
                    prefetch_corners(&job, corners(ahead));
                }
                while let Some(&(wide_entry, (low, high))) = wide.get(w).filter(|(e, _)| e[0] < entry[0]) {
                    if low <= here && here < high {
                        set_up_entry(&job, of, wide_entry, sink);
                    }
                    w += 1;
                }
                set_up_entry(&job, of, entry, sink);
            }
            for &(wide_entry, (low, high)) in &wide[w..] {
                if low <= here && here < high {
                    set_up_entry(&job, of, wide_entry, sink);
                }
            }
        }
    }
}

/// Sets up one binned triangle of `job` (of `object`, in `frame`) into `sink`.
#[inline(always)]
fn set_up_entry<'a, P: Pixel, const MODEL: u8>(
    job: &PartJob,
    (object, frame): (&'a scene::Object, &'a ShadingFrame),
    [t, a, b, c]: Entry,
    sink: &mut ForwardSink<'a, '_, P, MODEL>,
) {
    let corners = [a as usize, b as usize, c as usize];
    if MODEL == model::ADAPTIVE {
        sink.mesh_triangle = Some(MeshTriangle { object, frame, corners });
    }
    set_up_triangle(job, t as usize, corners, sink);
}

/// Sets up and shades rows `rows` (first, end) of a strip-path frame into the strip's `depth`
/// (cleared where read) and `pixels` (filled with the background first), then (a mixed
/// frame) shades its per-pixel triangles' visible pixels; returns how many triangles it set
/// up whose first row is in the strip, and how many of those are shaded per pixel.
#[inline(always)]
fn forward_strip_body<P: Pixel, const MODEL: u8>(
    inputs: &ShadeInputs,
    frame: &StripFrame,
    (rows, width): ((i32, i32), usize),
    depth: &mut [f32],
    pixels: &mut [P],
    deferral: Option<Deferral<'_, P>>,
) -> (usize, usize) {
    pixels.fill(P::from_linear(inputs.background, inputs.srgb));
    let window = model::window(MODEL, false);
    let strip = rows.0 as usize / STRIP_ROWS;
    let mut deferral = deferral;
    if let Some(d) = &mut deferral {
        d.list.clear();
    }
    let mut sink = ForwardSink::<P, MODEL> {
        inputs,
        rows,
        width,
        depth,
        pixels,
        window,
        count: 0,
        per_pixel: 0,
        deferral,
        mesh_triangle: None,
    };
    walk_strip(frame, strip, window, &mut sink);
    let (count, per_pixel) = (sink.count, sink.per_pixel);
    if let Some(deferral) = sink.deferral.filter(|d| !d.list.triangles.is_empty()) {
        let list = &*deferral.list;
        // The second pass: each per-pixel triangle shaded where the first pass kept it.
        let listed = ShadeInputs {
            triangles: &list.triangles,
            attributes: CornerAttributes { data: &list.attributes, window },
            planes: &list.planes,
            ..*inputs
        };
        (deferral.pass)(&listed, (rows, &list.kept), width, sink.depth, sink.pixels);
    }
    (count, per_pixel)
}

crate::with_avx2! {
    /// Sets up and shades one strip of a strip-path frame ([`forward_strip_body`]), with AVX2
    /// where the CPU has it.
    #[inline(never)]
    pub fn forward_strip[P: Pixel, const MODEL: u8][P, MODEL](
        inputs: &ShadeInputs,
        frame: &StripFrame,
        target: ((i32, i32), usize),
        depth: &mut [f32],
        pixels: &mut [P],
        deferral: Option<Deferral<'_, P>>,
    ) -> (usize, usize) => forward_strip_body
}

/// A strip kernel: one instantiation of [`forward_strip`].
pub(crate) type StripKernel<P> = fn(
    &ShadeInputs,
    &StripFrame,
    ((i32, i32), usize),
    &mut [f32],
    &mut [P],
    Option<Deferral<'_, P>>,
) -> (usize, usize);
