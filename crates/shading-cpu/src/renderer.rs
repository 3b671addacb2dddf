//! The frame, stage by stage: lights and parts gathered, vertex stage, then one of the two
//! paths of [`FramePath`] (chosen in `kernels.rs`), and the scene's lines (`line.rs`).
//!
//! - **Visibility buffer**: clipping, setup and binning into bands of rows (`assemble.rs`),
//!   then per band (in parallel) rasterization into triangle ids and shading (`shade.rs`).
//! - **Strips** (flat, Gouraud and f32 adaptive, untextured, filled; `strip.rs`): the setup
//!   stage only bins the mesh triangles by strip, and each strip sets its triangles up as it
//!   shades them (an adaptive strip defers its per-pixel triangles to the end of the strip).
//!
//! Each band (or strip) processes its triangles in submission order and none reads another's
//! pixels, so the image is bit-identical for any number of threads.

use std::sync::{Mutex, MutexGuard, PoisonError, TryLockError};

use glam::DMat4;
use lighting_math::Terms;
use rayon::prelude::*;
use scene::{Cull, Scene, SceneNeeds, Shading};

use crate::assemble::{
    assemble_part, Chunk, Decided, Decisions, PartJob, PartShading, SetUp, Target, BAND_ROWS,
};
use crate::cull::culling;
use crate::kernels::{frame_path, FrameKey, FramePath};
use crate::light_lanes::Power;
use crate::line::draw_lines;
use crate::model::{lights_vertices, AttributeWindow};
use crate::raster::{rasterize_bin, CullFace};
use crate::shade::ShadeInputs;
use crate::strip::{Deferral, PerPixelList, StripFrame, Strips, STRIP_ROWS};
use crate::vertex::{Lighting, Precision, ShadingFrame, VertexScratch};
use crate::{Framebuffer, Pixel, Rgba8Framebuffer};

/// The time each stage of a frame took: see [`Renderer::stage_times`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Lights and parts gathered, vertex stage, clipping, triangle setup and binning into
    /// bands (done in the setup's parallel chunks); in a strip-path frame (flat, Gouraud),
    /// the vertex stage and the binning into strips only.
    pub setup: std::time::Duration,
    /// Sizing the buffers.
    pub bin: std::time::Duration,
    /// Per band: clearing, rasterization, depth test and shading (and the 8-bit store); in
    /// a strip-path frame, per strip, the triangles' setup and clipping too.
    pub shade: std::time::Duration,
    /// The scene's lines.
    pub lines: std::time::Duration,
    /// Triangles set up (after culling and clipping).
    pub triangles: usize,
    /// Of those, how many are shaded per pixel (all of a Phong frame's; of an adaptive one's,
    /// those its bound does not let interpolate).
    pub per_pixel: usize,
}

/// How a [`Renderer`] renders; each field's default is [`RenderOptions::default`]'s.
///
/// ```
/// use ilumina_shading_cpu::{Precision, RenderOptions, Renderer};
/// let options = RenderOptions::default().with_threads(2).with_precision(Precision::F64);
/// let renderer = Renderer::with_options(options)?;
/// assert_eq!(renderer.options().threads, Some(2));
/// # Ok::<(), ilumina_shading_cpu::RenderError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Render threads: `None` (the default) renders on rayon's global pool, one thread per
    /// core; `Some(n)` on the renderer's own pool of `n` threads, `n` clamped to
    /// `1..=`[`MAX_THREADS`](crate::MAX_THREADS) (an OS asked for 100,000 threads takes
    /// minutes to refuse).
    pub threads: Option<usize>,
    /// The arithmetic of the lighting equation: [`Precision::F32`] by default.
    pub precision: Precision,
    /// Rasterize the hidden back faces of closed meshes too (culled where that changes no
    /// pixel: closed meshes seen from outside, never in wireframe): `false` by default; on,
    /// for comparison and tests. The image is the same either way.
    pub draw_hidden_faces: bool,
    /// The memory a frame may take, in bytes: each render checks the scene's size and
    /// triangles against it ([`Scene::validate_within`]): [`scene::DEFAULT_MEMORY_BUDGET`]
    /// (2 GiB) by default.
    pub memory_budget: u64,
    /// Draw an adaptive object as Phong where its triangles are so small on screen that
    /// Phong is the faster of the two (see [`ADAPTIVE_MIN_PIXELS`]): `true` by default. Phong
    /// is the reference adaptive approximates, so the image is at least as exact; off, an
    /// adaptive object is always drawn adaptively (for its decisions' own tests).
    pub adaptive_falls_back: bool,
}

/// Below this many pixels per triangle on average (estimated from an object's mean triangle
/// area at its distance, half of them facing away), an adaptive object is drawn as Phong:
/// per-triangle work (lighting the corners as well) then outweighs what interpolation saves.
/// Measured on the 2-core VM at 1920×1080 (docs/results.md, "Adaptive"): adaptive was 0.94×
/// Phong at about 10 pixels a triangle and 1.10× at 8.
pub const ADAPTIVE_MIN_PIXELS: f64 = 9.0;

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            threads: None,
            precision: Precision::default(),
            draw_hidden_faces: false,
            memory_budget: scene::DEFAULT_MEMORY_BUDGET,
            adaptive_falls_back: true,
        }
    }
}

impl RenderOptions {
    /// These options with adaptive objects of tiny triangles drawn as Phong or not (see
    /// [`RenderOptions::adaptive_falls_back`]).
    #[must_use]
    pub fn with_adaptive_fallback(self, falls_back: bool) -> Self {
        Self { adaptive_falls_back: falls_back, ..self }
    }

    /// These options with a memory budget of `bytes` (see [`RenderOptions::memory_budget`]).
    #[must_use]
    pub fn with_memory_budget(self, bytes: u64) -> Self {
        Self { memory_budget: bytes, ..self }
    }

    /// These options on a pool of their own of `threads` threads (see [`RenderOptions::threads`]).
    #[must_use]
    pub fn with_threads(self, threads: usize) -> Self {
        Self { threads: Some(threads.clamp(1, crate::MAX_THREADS)), ..self }
    }

    /// These options with the equation in `precision`.
    #[must_use]
    pub fn with_precision(self, precision: Precision) -> Self {
        Self { precision, ..self }
    }

    /// These options drawing (or not) the hidden back faces of closed meshes.
    #[must_use]
    pub fn with_hidden_faces(self, draw_hidden_faces: bool) -> Self {
        Self { draw_hidden_faces, ..self }
    }
}

/// Why a [`Renderer`] could not be made, or a scene not rendered.
#[derive(Debug)]
#[non_exhaustive]
pub enum RenderError {
    /// The scene has a field out of its domain, or does not fit the memory budget
    /// ([`Scene::validate_within`]): nothing was drawn.
    Scene(scene::InvalidScene),
    /// The operating system refused the threads of [`RenderOptions::threads`].
    Threads {
        /// How many were asked for (after clamping).
        threads: usize,
        /// The system's reason.
        reason: String,
    },
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Scene(invalid) => write!(f, "the scene cannot be rendered: {invalid}"),
            RenderError::Threads { threads, reason } => {
                write!(f, "could not start {threads} render threads: {reason}")
            }
        }
    }
}

impl std::error::Error for RenderError {}

/// A reusable CPU renderer: keeps its buffers between frames and, where its
/// [`RenderOptions`] ask, its own thread pool.
#[derive(Default)]
pub struct Renderer {
    options: RenderOptions,
    pool: Option<rayon::ThreadPool>,
    /// The frame's set-up triangles (and planes), reused between frames.
    set_up: SetUp,
    /// The frame's depth, where the lines or the wireframe read it after the bands (else
    /// empty: each band's depth is its thread's, in `scratch`).
    depth: Vec<f32>,
    /// Per pool thread (and one for the calling thread), one band's (or strip's) depth and
    /// triangle ids: a band rasterizes and shades them at once, so none outlives its band.
    scratch: Vec<Mutex<BandScratch>>,
    /// Wireframe: which edge of its triangle each pixel belongs to (empty otherwise).
    edges: Vec<u8>,
    samples: Framebuffer,
    /// The 4-sample frame averaged down, before quantization to 8 bits.
    resolved: Framebuffer,
    /// Each object's transformed (and lit) vertices, reused between frames.
    scratches: Vec<VertexScratch>,
    /// A frame's parts where it is drawn strip by strip ([`FramePath::Strips`]), reused
    /// between frames.
    strips: Strips,
    /// Whether this frame is drawn strip by strip.
    on_strips: bool,
    /// Every frame through the visibility buffer (for tests that compare the two paths).
    lists_only: bool,
    /// How many triangles the strips of a frame drawn strip by strip set up, and how many of
    /// those they shade per pixel.
    strip_triangles: (usize, usize),
    /// Per-chunk triangle lists, reused between frames.
    chunks: Vec<Chunk>,
    /// Each object's shading frame (reused between frames).
    frames: Vec<ShadingFrame>,
    /// Each adaptive object's per-triangle decisions (kept while the view and lights stay).
    decisions: Vec<Decisions>,
    /// Each object's model this frame: its scene model, or Phong for an adaptive object of
    /// triangles too small for adaptive to pay ([`RenderOptions::adaptive_falls_back`]).
    shadings: Vec<Shading>,
    /// Each object's mesh (by address and triangle count, as [`Decisions`] keys it) and its
    /// mean triangle area, for the fallback.
    mean_areas: Vec<((usize, usize), f64)>,
    /// `(object, part)` of each part id (reused between frames).
    parts: Vec<(u32, u32)>,
    /// The specular power of each part id (reused between frames).
    powers: Vec<Power>,
    /// The last frame's stage times.
    stage_times: StageTimes,
}

impl Renderer {
    /// A renderer with the default [`RenderOptions`]: f32, on rayon's global thread pool (one
    /// thread per core).
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// A renderer with `options` (and its own thread pool where they name a thread count).
    pub fn with_options(options: RenderOptions) -> Result<Self, RenderError> {
        let mut renderer = Self::default();
        renderer.set_options(options)?;
        Ok(renderer)
    }

    /// A renderer with its own pool of `threads` threads (1 renders on a single thread):
    /// [`Renderer::with_options`] with [`RenderOptions::with_threads`].
    pub fn with_threads(threads: usize) -> Result<Self, RenderError> {
        Self::with_options(RenderOptions::default().with_threads(threads))
    }

    /// The options this renderer renders with.
    #[must_use]
    pub fn options(&self) -> &RenderOptions {
        &self.options
    }

    /// Renders the next frames with `options`, keeping the buffers (and the thread pool,
    /// unless the thread count changes). On an error the renderer keeps its old options.
    pub fn set_options(&mut self, options: RenderOptions) -> Result<(), RenderError> {
        let threads = options.threads.map(|n| n.clamp(1, crate::MAX_THREADS));
        if threads != self.options.threads || (threads.is_some() && self.pool.is_none()) {
            self.pool = match threads {
                Some(threads) => Some(
                    rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .map_err(|e| RenderError::Threads { threads, reason: e.to_string() })?,
                ),
                None => None,
            };
        }
        self.options = RenderOptions { threads, ..options };
        Ok(())
    }

    /// Renders `scene` into a new framebuffer of `scene.output`'s size, once
    /// [`Scene::validate_within`] the options' memory budget accepts it.
    pub fn render(&mut self, scene: &Scene) -> Result<Framebuffer, RenderError> {
        let mut out = Framebuffer::default();
        self.render_into(scene, &mut out)?;
        Ok(out)
    }

    /// Renders `scene` into `out` (resized to `scene.output`'s size; no allocation when it
    /// already has that size and the scene is unchanged), once [`Scene::validate_within`]
    /// the options' memory budget accepts it; else `out` is left as it was.
    pub fn render_into(&mut self, scene: &Scene, out: &mut Framebuffer) -> Result<(), RenderError> {
        self.check(scene)?;
        self.render_valid_into(scene, out);
        Ok(())
    }

    fn check(&self, scene: &Scene) -> Result<(), RenderError> {
        scene.validate_within(self.options.memory_budget).map_err(RenderError::Scene)
    }

    fn render_valid_into(&mut self, scene: &Scene, out: &mut Framebuffer) {
        let factor = if scene.output.samples >= 4 { 2 } else { 1 };
        let (width, height) = (scene.output.width * factor, scene.output.height * factor);
        let pool = self.pool.take();
        // With one sample per pixel the frame renders straight into `out`; with four, into
        // the renderer's own buffer at twice the size, then averaged down.
        let mut samples = if factor == 2 { std::mem::take(&mut self.samples) } else { std::mem::take(out) };
        let target = samples.resize(width, height, scene.output.background);
        match &pool {
            Some(pool) => pool.install(|| self.frame(scene, width, height, target)),
            None => self.frame(scene, width, height, target),
        }
        self.pool = pool;
        if factor == 2 {
            samples.downsample_2x2_into(out);
            self.samples = samples;
        } else {
            *out = samples;
        }
        // Sums of huge vertex colours (Gouraud's plane, in f32 or f64) may leave finite input;
        // the output saturates as the lighting does.
        out.saturate();
    }

    /// Renders `scene` into an 8-bit image of `scene.output`'s size, quantizing (and
    /// sRGB-encoding where the scene asks) in the shading pass: the same bytes as
    /// [`Renderer::render_into`] followed by [`Framebuffer::to_rgb8`], with a quarter of
    /// the memory traffic. With 4 samples per pixel the average is taken in float first.
    /// The scene is validated as [`Renderer::render_into`] does.
    pub fn render_rgba8_into(
        &mut self,
        scene: &Scene,
        out: &mut Rgba8Framebuffer,
    ) -> Result<(), RenderError> {
        self.check(scene)?;
        let (width, height) = (scene.output.width, scene.output.height);
        let srgb = scene.output.srgb;
        if scene.output.samples >= 4 {
            let mut resolved = std::mem::take(&mut self.resolved);
            self.render_valid_into(scene, &mut resolved);
            let pixels = out.resize(width, height, [0, 0, 0, 255]);
            for (pixel, &c) in pixels.iter_mut().zip(resolved.pixels()) {
                *pixel = <[u8; 4]>::from_linear(c, srgb);
            }
            self.resolved = resolved;
            return Ok(());
        }
        let pool = self.pool.take();
        let target = out.resize(width, height, <[u8; 4]>::from_linear(scene.output.background, srgb));
        match &pool {
            Some(pool) => pool.install(|| self.frame(scene, width, height, target)),
            None => self.frame(scene, width, height, target),
        }
        self.pool = pool;
        Ok(())
    }

    /// Renders one frame into `target` (`width × height` pixels): the stages below, in order.
    fn frame<P: Pixel>(&mut self, scene: &Scene, width: u32, height: u32, target: &mut [P]) {
        let camera = &scene.camera;
        let view = camera.view_f64();
        let view_projection = camera.projection_f64(width, height) * view;
        let needs = scene.needs();
        // Texture coordinates are kept where a texture or an emission texture is sampled.
        let textured = needs.textures || needs.emission_textures;
        // The one specialisation of the frame: which terms the kernels compile in.
        let terms = Terms::of(&needs.lights, scene.specular);
        let mut clock = std::time::Instant::now();
        let mut lap = || {
            let now = std::time::Instant::now();
            let elapsed = now - clock;
            clock = now;
            elapsed
        };
        self.gather_lights_and_parts(scene);
        self.choose_models(scene, scene.output.height);
        // Adaptive, or objects of several models: each triangle says how it is shaded.
        let model = match self.shadings.first() {
            Some(&first) if self.shadings.iter().all(|&s| s == first) => first,
            Some(_) => Shading::Adaptive,
            None => scene.shading,
        };
        let key = FrameKey {
            model,
            precision: self.options.precision,
            textured,
            wireframe: scene.wireframe,
            terms,
            strips: !self.lists_only,
        };
        let path = frame_path::<P>(&key);
        self.on_strips = path.is_strips();
        let frame = Frame { view, view_projection, terms, textured, width, height, model };
        self.setup_triangles(scene, &frame);
        self.stage_times.setup = lap();
        self.size_buffers(width, height, !scene.lines.is_empty(), scene.wireframe);
        self.stage_times.bin = lap();
        self.shade_bands(scene, &needs, (&key, path), width, target);
        self.stage_times.shade = lap();
        draw_lines(&scene.lines, view_projection, width, height, scene.output.srgb, &mut self.depth, target);
        self.stage_times.lines = lap();
        (self.stage_times.triangles, self.stage_times.per_pixel) = if self.on_strips {
            self.strip_triangles
        } else {
            (self.set_up.count(), self.set_up.per_pixel())
        };
    }

    /// How long each stage of the last frame took (for profiling; a few clock reads a frame).
    #[must_use]
    pub fn stage_times(&self) -> StageTimes {
        self.stage_times
    }

    /// Each object's shading frame (lights and eye relative to the object's centre), and the
    /// table of parts with their specular powers. No allocation once the renderer has seen the
    /// scene: all keep their capacity between frames.
    fn gather_lights_and_parts(&mut self, scene: &Scene) {
        if self.frames.len() < scene.objects.len() {
            self.frames.resize_with(scene.objects.len(), ShadingFrame::default);
        }
        for (frame, object) in self.frames.iter_mut().zip(&scene.objects) {
            frame.center_on(scene, object, self.options.precision);
        }
        self.parts.clear();
        self.powers.clear();
        for (o, object) in scene.objects.iter().enumerate() {
            self.parts.extend((0..object.parts.len()).map(|p| (o as u32, p as u32)));
            self.powers.extend(object.parts.iter().map(|p| Power::new(p.material.shininess)));
        }
    }

    /// Each object's model this frame (see [`Renderer::shadings`]).
    fn choose_models(&mut self, scene: &Scene, height: u32) {
        self.shadings.clear();
        self.mean_areas.resize(scene.objects.len(), ((0, 0), 0.0));
        for (object, cached) in scene.objects.iter().zip(&mut self.mean_areas) {
            let mesh = (std::sync::Arc::as_ptr(&object.mesh) as usize, object.mesh.triangle_count());
            let shading = drawn_as_with(scene, object, height, &self.options, || {
                if cached.0 != mesh {
                    *cached = (mesh, mean_triangle_area(&object.mesh));
                }
                cached.1
            });
            self.shadings.push(shading);
        }
    }

    /// Vertex stage, clipping and setup of every part, in submission order.
    fn setup_triangles(&mut self, scene: &Scene, frame: &Frame) {
        let mixed = frame.model == Shading::Adaptive;
        // Per-pixel shading keeps each triangle's plane where an object is shaded from the eye.
        let keeps_planes = frame.model.is_per_pixel()
            && !scene.wireframe
            && self.frames[..scene.objects.len()].iter().any(|f| f.at_eye);
        let window = AttributeWindow::of(frame.model, frame.textured);
        self.set_up.start(window, keeps_planes, frame.height);
        self.strips.start(frame.height);
        let mut part_id = 0u32;
        if self.decisions.len() < scene.objects.len() {
            self.decisions.resize_with(scene.objects.len(), Decisions::default);
        }
        if self.scratches.len() < scene.objects.len() {
            self.scratches.resize_with(scene.objects.len(), VertexScratch::default);
        }
        for (o, (((object, shading_frame), decisions), scratch)) in scene
            .objects
            .iter()
            .zip(&self.frames)
            .zip(&mut self.decisions)
            .zip(&mut self.scratches)
            .enumerate()
        {
            let shading = self.shadings[o];
            if shading == Shading::Adaptive {
                decisions.refresh(scene, object, shading_frame);
            }
            let decisions =
                if shading == Shading::Adaptive { decisions.decided() } else { Decided::default() };
            let per_vertex = lights_vertices(shading, scene.flat_source);
            // Shading is relative to the object's centre (see `ShadingFrame`).
            let lighting =
                Lighting { frame: shading_frame, precision: self.options.precision, terms: frame.terms };
            let cull = match culling(scene, object, frame.view) {
                CullFace::Back if self.options.draw_hidden_faces && scene.cull != Cull::Back => {
                    CullFace::None
                }
                CullFace::Front if self.options.draw_hidden_faces => CullFace::None,
                cull => cull,
            };
            scratch.transform(
                object,
                frame.view_projection,
                shading_frame.origin,
                (frame.width, frame.height),
            );
            let model = PartShading { shading, mixed, budget: scene.error_budget, decisions };
            for (p, part) in object.parts.iter().enumerate() {
                if per_vertex {
                    let indices = &object.mesh.indices[part.indices.clone()];
                    scratch.light_part(object, indices, &crate::model::lit_material(part), &lighting);
                }
                let size = (frame.width, frame.height);
                if self.on_strips {
                    self.strips.add_part((o, object, scratch), (p, part_id), (shading, cull), size);
                } else {
                    let target = Target { width: frame.width, height: frame.height, cull, part: part_id };
                    let job = PartJob {
                        scene,
                        object,
                        part,
                        scratch,
                        lighting: &lighting,
                        target,
                        how: model,
                        window,
                    };
                    assemble_part(&job, &mut self.chunks, &mut self.set_up);
                }
                part_id += 1;
            }
        }
    }

    /// Sizes the frame's depth (where the lines or the wireframe read it after the bands),
    /// the edge buffer and each thread's band of depth and ids; they are cleared band by band
    /// while shading (in parallel, while the band is in cache). A strip-path frame keeps no
    /// ids (its kernels shade as they rasterize).
    fn size_buffers(&mut self, width: u32, height: u32, lines: bool, wireframe: bool) {
        let pixels = width as usize * height as usize;
        if lines || wireframe {
            self.depth.resize(pixels, 1.0);
        } else {
            self.depth = Vec::new();
        }
        let threads = rayon::current_num_threads() + 1;
        if self.scratch.len() < threads {
            self.scratch.resize_with(threads, Mutex::default);
        }
        let rows = if self.on_strips { STRIP_ROWS } else { BAND_ROWS };
        let band = width as usize * rows.min(height as usize);
        for scratch in &mut self.scratch {
            let scratch = scratch.get_mut().unwrap_or_else(PoisonError::into_inner);
            if self.depth.is_empty() && scratch.depth.len() < band {
                scratch.depth.resize(band, 1.0);
            }
            if !self.on_strips && scratch.ids.len() < band {
                scratch.ids.resize(band, u32::MAX);
            }
        }
        if wireframe {
            self.edges.resize(pixels, 0);
        } else {
            self.edges.clear();
        }
    }

    /// The frame's pixels along its [`FramePath`], in parallel: strip by strip (set up,
    /// rasterized and shaded at once), or band by band (rasterized into the visibility buffer,
    /// then shaded by the deferred kernel).
    fn shade_bands<P: Pixel>(
        &mut self,
        scene: &Scene,
        needs: &SceneNeeds,
        (key, path): (&FrameKey, FramePath<P>),
        width: u32,
        target: &mut [P],
    ) {
        let model = key.model;
        let inputs = ShadeInputs {
            triangles: self.set_up.triangles(),
            attributes: self.set_up.attributes(),
            planes: self.set_up.planes(),
            scene,
            parts: &self.parts,
            powers: &self.powers,
            frames: &self.frames,
            rays: scene.camera.pixel_rays(width, target.len() as u32 / width.max(1)).into(),
            summary: needs.lights,
            specular: scene.specular,
            background: scene.output.background,
            srgb: scene.output.srgb,
            mixed: model == Shading::Adaptive,
        };
        let row = width as usize;
        let (triangles, bins, wireframe) = (self.set_up.triangles(), self.set_up.bins(), scene.wireframe);
        let band_rows = row * BAND_ROWS;
        let (set_up, partial_clear) = (&self.set_up, !wireframe && scene.lines.is_empty());
        let kernel = match path {
            FramePath::VisibilityBuffer { deferred } => deferred,
            FramePath::Strips { kernel, per_pixel } => {
                let height = (target.len() / row.max(1)) as u32;
                let strip_frame = StripFrame {
                    scene,
                    strips: &self.strips,
                    scratches: &self.scratches,
                    frames: &self.frames,
                    mixed: model == Shading::Adaptive,
                    decisions: &self.decisions,
                    precision: self.options.precision,
                    terms: key.terms,
                    width,
                    height,
                };
                let strip_rows = row * STRIP_ROWS;
                let shade = |strip: usize, colors: &mut [P], depth: &mut [f32], list: &mut PerPixelList| {
                    let start = (strip * STRIP_ROWS) as i32;
                    let end = start + (colors.len() / row) as i32;
                    // Rasterization reads depth only across the columns the strip's triangles
                    // may reach; the lines read all of it.
                    let (low, high) = if partial_clear { self.strips.columns(strip) } else { (0, row) };
                    let clear = low.min(high)..high.min(row);
                    for depth in depth.chunks_exact_mut(row) {
                        depth[clear.clone()].fill(1.0);
                    }
                    let deferral = per_pixel.map(|pass| Deferral { list, pass });
                    kernel(&inputs, &strip_frame, ((start, end), row), depth, colors, deferral)
                };
                let sum = |a: (usize, usize), b: (usize, usize)| (a.0 + b.0, a.1 + b.1);
                let (strips, scratch) = (target.par_chunks_mut(strip_rows).enumerate(), &self.scratch);
                self.strip_triangles = if self.depth.is_empty() {
                    strips
                        .map(|(strip, colors)| {
                            with_band_scratch(scratch, colors.len(), |depth, _, list| {
                                shade(strip, colors, depth, list)
                            })
                        })
                        .reduce(|| (0, 0), sum)
                } else {
                    strips
                        .zip(self.depth.par_chunks_mut(strip_rows))
                        .map(|((strip, colors), depth)| {
                            with_band_scratch(scratch, colors.len(), |_, _, list| {
                                shade(strip, colors, depth, list)
                            })
                        })
                        .reduce(|| (0, 0), sum)
                };
                return;
            }
        };
        let shade = |band: usize, colors: &mut [P], depth: &mut [f32], ids: &mut [u32], edges: &mut [u8]| {
            let start = (band * BAND_ROWS) as i32;
            let end = start + (colors.len() / row) as i32;
            // Rasterization reads depth and ids only across the band's triangles' columns; the
            // lines and wireframe read all of depth.
            let (low, high) = if partial_clear { set_up.columns(band) } else { (0, row) };
            let clear = low.min(high)..high;
            for depth in depth.chunks_exact_mut(row) {
                depth[clear.clone()].fill(1.0);
            }
            // Colors need no clear: the shading pass writes every pixel.
            for ids in ids.chunks_exact_mut(row) {
                ids[clear.clone()].fill(u32::MAX);
            }
            if wireframe {
                for &t in &bins[band] {
                    triangles[t as usize].rasterize_edges(t, start, end, row, depth, ids, edges);
                }
            } else {
                rasterize_bin(triangles, &bins[band], (start, end), row, depth, ids);
            }
            kernel(&inputs, start, row, set_up.columns(band), ids, edges, colors);
        };
        let (bands, scratch) = (target.par_chunks_mut(band_rows).enumerate(), &self.scratch);
        if self.depth.is_empty() {
            bands.for_each(|(band, colors)| {
                with_band_scratch(scratch, colors.len(), |depth, ids, _| {
                    shade(band, colors, depth, ids, &mut [])
                })
            });
            return;
        }
        let bands = bands.zip(self.depth.par_chunks_mut(band_rows));
        let shade = |band: usize, colors: &mut [P], depth: &mut [f32], edges: &mut [u8]| {
            with_band_scratch(scratch, colors.len(), |_, ids, _| shade(band, colors, depth, ids, edges))
        };
        if wireframe {
            bands
                .zip(self.edges.par_chunks_mut(band_rows))
                .for_each(|(((band, colors), depth), edges)| shade(band, colors, depth, edges));
        } else {
            bands.for_each(|((band, colors), depth)| shade(band, colors, depth, &mut []));
        }
    }
}

/// The model the CPU renderer draws `object` of `scene` with, in an image `height` pixels
/// tall: the object's model, or Phong for an adaptive object whose triangles are too small
/// on screen for adaptive to pay (see [`RenderOptions::adaptive_falls_back`] and
/// [`ADAPTIVE_MIN_PIXELS`]).
#[must_use]
pub fn drawn_as(scene: &Scene, object: &scene::Object, height: u32, options: &RenderOptions) -> Shading {
    drawn_as_with(scene, object, height, options, || mean_triangle_area(&object.mesh))
}

/// [`drawn_as`] with the object's mean triangle area from `mean_area` (asked only for an
/// adaptive object that may fall back).
fn drawn_as_with(
    scene: &Scene,
    object: &scene::Object,
    height: u32,
    options: &RenderOptions,
    mean_area: impl FnOnce() -> f64,
) -> Shading {
    let shading = scene.shading_of(object);
    if shading != Shading::Adaptive || !options.adaptive_falls_back || scene.wireframe {
        return shading;
    }
    let camera = &scene.camera;
    // Pixels per unit length at unit distance.
    let focal = 0.5 * f64::from(height) / (0.5 * f64::from(camera.fov_y_degrees)).to_radians().tan();
    // Areas scale with the model's linear scale squared.
    let scale = object.model.as_dmat4().determinant().abs().cbrt();
    let distance = object.center().map_or(0.0, |c| (c - camera.eye.as_dvec3()).length());
    let pixels = mean_area() * scale * scale * (focal / distance).powi(2) * 0.5;
    if distance > 0.0 && pixels.is_finite() && pixels < ADAPTIVE_MIN_PIXELS {
        Shading::Phong
    } else {
        Shading::Adaptive
    }
}

/// A mesh's mean triangle area (0 without triangles).
fn mean_triangle_area(mesh: &mesh::Mesh) -> f64 {
    let count = mesh.triangle_count();
    let total: f64 = (0..count)
        .map(|t| {
            let [a, b, c] = mesh.triangle(t).map(|v| mesh.positions[v].as_dvec3());
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    if count == 0 {
        0.0
    } else {
        total / count as f64
    }
}

/// One thread's depth and triangle ids for one band or strip (see [`Renderer::scratch`]).
#[derive(Default)]
struct BandScratch {
    depth: Vec<f32>,
    ids: Vec<u32>,
    /// A mixed strip's per-pixel triangles.
    list: PerPixelList,
}

/// Runs `f` with the calling thread's band of depth and ids, `pixels` long each (empty where
/// the frame keeps none there: its depth is the frame's, or a strip-path frame's ids).
fn with_band_scratch<R>(
    scratch: &[Mutex<BandScratch>],
    pixels: usize,
    f: impl FnOnce(&mut [f32], &mut [u32], &mut PerPixelList) -> R,
) -> R {
    match thread_band_scratch(scratch) {
        Some(mut own) => {
            let BandScratch { depth, ids, list } = &mut *own;
            let (depth_len, ids_len) = (pixels.min(depth.len()), pixels.min(ids.len()));
            f(&mut depth[..depth_len], &mut ids[..ids_len], list)
        }
        // (Only were bands ever to nest.)
        None => f(&mut vec![1.0; pixels], &mut vec![u32::MAX; pixels], &mut PerPixelList::default()),
    }
}

/// The calling thread's band scratch (of `scratch`, one per pool thread and one for a thread
/// outside the pool). A band never waits on other work, so its thread's buffer is free; were
/// it not, the first free one is taken, and `None` if none is.
fn thread_band_scratch<T>(scratch: &[Mutex<T>]) -> Option<MutexGuard<'_, T>> {
    let own = rayon::current_thread_index().unwrap_or(usize::MAX).min(scratch.len().checked_sub(1)?);
    let free = |i: usize| match scratch[i].try_lock() {
        Ok(guard) => Some(guard),
        Err(TryLockError::Poisoned(poisoned)) => Some(poisoned.into_inner()),
        Err(TryLockError::WouldBlock) => None,
    };
    free(own).or_else(|| (0..scratch.len()).find_map(free))
}

/// What the stages of one frame share.
struct Frame {
    view: DMat4,
    view_projection: DMat4,
    terms: Terms,
    /// Whether any part has a texture (its corners then keep texture coordinates).
    textured: bool,
    width: u32,
    height: u32,
    /// The scene's model, or [`Shading::Adaptive`] where objects differ (each triangle then
    /// says how it is shaded).
    model: Shading,
}

/// Renders `scene` once on rayon's global pool, within the default memory budget
/// ([`Renderer::render`]).
pub fn render(scene: &Scene) -> Result<Framebuffer, RenderError> {
    Renderer::new().render(scene)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// Two objects, and a cube at `offscreen` along x (far off: a part with no triangle set up).
    fn scene(shading: &str, height: u32, offscreen: f32) -> Scene {
        let text = format!(
            "shading = \"{shading}\"\n[output]\nwidth = 80\nheight = {height}\n\
             [[lights]]\ntype = \"point\"\nposition = [2.0, 3.0, 4.0]\n\
             [[objects]]\nmesh = \"sphere\"\nsegments = 24\nrings = 12\ntranslate = [-0.6, 0.0, 0.0]\n\
             [[objects]]\nmesh = \"torus\"\ntranslate = [0.7, 0.2, -0.4]\nscale = 0.6\n\
             [[objects]]\nmesh = \"cube\"\ntranslate = [{offscreen}, 0.0, 0.0]\n"
        );
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/inline.toml");
        scene::parse_scene(&text, &base).unwrap()
    }

    #[test]
    fn a_band_takes_its_threads_scratch_or_the_first_free_one() {
        let ids: Vec<Mutex<Vec<u32>>> = (0..3).map(|i| Mutex::new(vec![i])).collect();
        // Outside a pool: the last buffer.
        assert_eq!(thread_band_scratch(&ids).map(|g| g[0]), Some(2));
        let held = ids[2].lock().unwrap();
        assert_eq!(thread_band_scratch(&ids).map(|g| g[0]), Some(0));
        let others = (ids[0].lock().unwrap(), ids[1].lock().unwrap());
        assert!(thread_band_scratch(&ids).is_none());
        drop((held, others));
        assert!(thread_band_scratch::<Vec<u32>>(&[]).is_none());
    }

    #[test]
    fn a_reused_renderer_keeps_each_frames_strips_and_nothing_of_the_last_frame() {
        // Frames of changing models and sizes, with and without lines, through one renderer:
        // each strip-path frame's strips hold exactly what a fresh renderer's hold, and the
        // image is the fresh one's.
        let mut reused = Renderer::with_threads(2).unwrap();
        for (shading, height, offscreen) in [
            ("gouraud", 60, 0.0),
            ("gouraud", 60, 100.0),
            ("phong", 60, 100.0),
            ("flat", 90, 0.0),
            ("gouraud", 45, 100.0),
            ("flat", 90, 100.0),
            ("phong", 45, 0.0),
            ("flat", 90, 0.0),
        ] {
            let mut scene = scene(shading, height, offscreen);
            // The lines read the whole depth buffer (a frame without them clears only the
            // columns its triangles reach).
            if offscreen == 0.0 {
                scene.lines = scene::axes(1.5);
            }
            let mut fresh = Renderer::with_threads(2).unwrap();
            let expected = fresh.render(&scene).unwrap();
            let image = reused.render(&scene).unwrap();
            assert!(image.pixels() == expected.pixels(), "{shading} {height}: the image differs");
            assert_eq!(reused.on_strips, shading != "phong", "{shading}");
            assert_eq!(reused.stage_times().triangles, fresh.stage_times().triangles);
            if shading != "phong" {
                let bins = reused.strips.bin_sizes();
                assert_eq!(bins, fresh.strips.bin_sizes(), "{shading} {height}");
                assert_eq!(bins.len(), (height as usize).div_ceil(STRIP_ROWS));
                let binned: usize = bins.iter().sum();
                assert!(binned >= reused.stage_times().triangles && reused.stage_times().triangles > 100);
            }
        }
    }

    #[test]
    fn tall_triangles_kept_once_are_still_drawn_in_submission_order() {
        // Small triangles and slivers tens of strips tall (kept once, in the wide lists) in
        // one plane facing the eye, each of its own color: every covered pixel has the same
        // depth, so the first triangle submitted wins it ("less"), and the strip-path frame
        // must set them up in submission order. The reference is the same frame shaded
        // through the frame's list of triangles (adaptive with an unlimited budget: every
        // triangle interpolated, as Gouraud).
        let mut random = crate::test_numbers(0x2545_f491_4f6c_dd1d);
        let (mut positions, mut colors) = (Vec::new(), Vec::new());
        for i in 0..600 {
            let (x, y) = (random() * 3.6 - 1.8, random() * 3.6 - 1.8);
            let (across, tall) = if i % 3 == 0 { (0.05, 1.0 + random() * 2.5) } else { (0.15, 0.15) };
            let color = glam::Vec3::new(random(), random(), random());
            for (dx, dy) in [(0.0, 0.0), (0.0, tall), (across, 0.3 * tall)] {
                positions.push(glam::Vec3::new(x + dx, y - dy + tall / 2.0, 0.0));
                colors.push(color);
            }
        }
        let indices = (0..positions.len() as u32).collect();
        let mut mesh = mesh::Mesh::new(positions, indices);
        mesh.colors = Some(colors);
        let text = "shading = \"gouraud\"\n[output]\nwidth = 200\nheight = 480\n\
                    [camera]\neye = [0.0, 0.0, 5.0]\n\
                    [[lights]]\ntype = \"ambient\"\ncolor = [1.0, 1.0, 1.0]\n\
                    [[objects]]\nmesh = \"cube\"\n";
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/inline.toml");
        let mut scene = scene::parse_scene(text, &base).unwrap();
        let object = &mut scene.objects[0];
        object.parts[0].indices = 0..mesh.indices.len();
        object.bounds = mesh.bounds().unwrap();
        object.mesh = std::sync::Arc::new(mesh);
        object.parts[0].material.ka = glam::Vec3::ONE;
        let mut immediate = Renderer::with_threads(2).unwrap();
        let image = immediate.render(&scene).unwrap();
        assert!(immediate.on_strips);
        let (wide, bins) = immediate.strips.entries();
        assert!(wide > 100, "{wide} wide triangles");
        assert!(bins + wide <= 2 * 600, "{bins} bin entries and {wide} wide for 600 triangles");
        scene.shading = Shading::Adaptive;
        scene.error_budget = f32::INFINITY;
        // Adaptive itself, though its triangles are small enough to fall back to Phong.
        let options = RenderOptions::default().with_threads(2).with_adaptive_fallback(false);
        let mut listed = Renderer::with_options(options).unwrap();
        listed.lists_only = true;
        let expected = listed.render(&scene).unwrap();
        assert!(!listed.on_strips && listed.stage_times().per_pixel == 0);
        let covered = expected.pixels().iter().filter(|&&p| p != scene.output.background).count();
        assert!(covered > 20_000, "{covered} pixels covered");
        assert!(image.pixels() == expected.pixels(), "the strip-path frame differs from the listed one");
        assert_eq!(immediate.stage_times().triangles, listed.stage_times().triangles);
    }

    #[test]
    fn mixed_strips_shade_their_per_pixel_triangles_as_the_frame_list_does() {
        // An adaptive sphere with a tight highlight that the near plane cuts (clipped pieces),
        // a flat torus and a Phong cube over an adaptive ground plane shaded from the eye (its
        // planes formed for the rebuilt positions), with and without lines. With a budget no
        // interpolation meets every adaptive triangle is shaded per pixel: the strips' second
        // pass must give the frame list's image bit for bit. At the default budget the strips
        // also interpolate the regions of a per-pixel triangle the bound allows (the list
        // shades all of such a triangle per pixel): within the budget of the list's image.
        // With an unlimited budget only the Phong cube is shaded per pixel, again bit for bit.
        // The cube and the sphere hide parts of the plane and of each other: a per-pixel
        // triangle's hidden pixels must keep what is in front of them.
        let text = "shading = \"adaptive\"\n[output]\nwidth = 160\nheight = 120\n\
                    [camera]\neye = [0.4, 0.6, 2.2]\ntarget = [0.0, 0.0, 0.0]\nnear = 1.3\n\
                    [[lights]]\ntype = \"ambient\"\ncolor = [0.2, 0.2, 0.2]\n\
                    [[lights]]\ntype = \"point\"\nposition = [1.0, 1.5, 2.0]\n\
                    [[objects]]\nmesh = \"sphere\"\nsegments = 24\nrings = 12\n\
                    [objects.material]\nspecular = [0.9, 0.9, 0.9]\nshininess = 120.0\n\
                    [[objects]]\nmesh = \"torus\"\nshading = \"flat\"\ntranslate = [0.45, 0.1, 0.7]\nscale = 0.3\n\
                    [[objects]]\nmesh = \"cube\"\nshading = \"phong\"\ntranslate = [-0.9, 0.0, -0.5]\nscale = 0.4\n\
                    [[objects]]\nmesh = \"plane\"\nsegments = 4\nrotate = [1.0, 0.0, 0.0, -90.0]\n\
                    translate = [0.0, -0.6, 0.0]\nscale = 20.0\n";
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/inline.toml");
        let mut scene = scene::parse_scene(text, &base).unwrap();
        let options = RenderOptions::default().with_threads(2).with_adaptive_fallback(false);
        for lines in [false, true] {
            scene.lines = if lines { scene::axes(1.5) } else { Vec::new() };
            for budget in [1e-12, lighting_math::DEFAULT_ERROR_BUDGET, f32::INFINITY] {
                scene.error_budget = budget;
                // The strips' buffers first hold another view's depths and lists: none may be read.
                let mut strips = Renderer::with_options(options).unwrap();
                let mut other = scene.clone();
                for eye in [[-0.9, 0.3, 2.0], [0.9, -0.2, 2.1]] {
                    other.camera.eye = glam::Vec3::from(eye);
                    strips.render(&other).unwrap();
                }
                let image = strips.render(&scene).unwrap();
                assert!(strips.on_strips);
                // Past its limit of kept spans, a strip solves the rest's rows again: the same
                // image, whether it keeps none, some or all.
                for most in [0, 40] {
                    let mut capped = Renderer::with_options(options).unwrap();
                    capped.render(&other).unwrap();
                    for scratch in &mut capped.scratch {
                        scratch.get_mut().unwrap().list.limit_kept_spans(most);
                    }
                    let again = capped.render(&scene).unwrap();
                    assert!(again.pixels() == image.pixels(), "{most} spans kept, budget {budget}");
                }
                let mut listed = Renderer::with_options(options).unwrap();
                listed.lists_only = true;
                let expected = listed.render(&scene).unwrap();
                assert!(!listed.on_strips);
                assert!(listed.frames.iter().any(|f| f.at_eye), "no object shaded from the eye");
                let (a, b) = (strips.stage_times(), listed.stage_times());
                assert_eq!(
                    (a.triangles, a.per_pixel),
                    (b.triangles, b.per_pixel),
                    "lines {lines}, budget {budget}"
                );
                let cube = 12;
                match budget.is_infinite() {
                    true => assert!(0 < a.per_pixel && a.per_pixel <= 2 * cube, "{} per pixel", a.per_pixel),
                    false => assert!(a.per_pixel > 100, "{} per pixel", a.per_pixel),
                }
                let largest = image
                    .pixels()
                    .iter()
                    .zip(expected.pixels())
                    .map(|(p, q)| (*p - *q).abs().max_element())
                    .fold(0.0, f32::max);
                if budget < 1e-9 || budget.is_infinite() {
                    assert!(image.pixels() == expected.pixels(), "lines {lines}: differs by {largest}");
                } else {
                    assert!(largest > 0.0, "lines {lines}: no region interpolated");
                    assert!(largest <= budget, "lines {lines}: {largest} over the budget");
                }
            }
        }
    }

    #[test]
    fn a_part_without_triangles_sets_up_nothing() {
        // The torus's part emptied: every model still draws the sphere, and the same pixels
        // as a scene without the torus.
        for shading in ["phong", "gouraud", "adaptive", "flat"] {
            let mut scene = scene(shading, 60, 100.0);
            scene.objects[1].parts[0].indices = 0..0;
            let image = Renderer::with_threads(2).unwrap().render(&scene).unwrap();
            scene.objects.remove(1);
            let expected = Renderer::with_threads(2).unwrap().render(&scene).unwrap();
            assert!(image.pixels() == expected.pixels(), "{shading}");
            assert!(image.pixels().iter().any(|&p| p != scene.output.background), "{shading}: nothing drawn");
        }
    }

    #[test]
    fn clipped_pieces_and_culled_holes_in_the_frame_list_draw_as_the_strips_do() {
        // A sphere of 9024 triangles (five setup chunks) that the near plane cuts (fans of
        // several pieces, the extras appended after the part's slots) and the far plane
        // through its back, its back faces culled (holes in the slots). The frame
        // list's frame (adaptive, unlimited budget: every triangle interpolated) must draw the
        // strip-path Gouraud frame's image (the strips set up on their own), its bins naming
        // every set-up triangle and no hole.
        let text = "shading = \"gouraud\"\ncull = \"back\"\n[output]\nwidth = 160\nheight = 120\n\
                    [camera]\neye = [0.5, 0.3, 2.9]\ntarget = [0.0, 0.0, 0.0]\nnear = 2.2\nfar = 3.5\n\
                    [[lights]]\ntype = \"point\"\nposition = [2.0, 3.0, 4.0]\n\
                    [[objects]]\nmesh = \"sphere\"\nsegments = 96\nrings = 48\n";
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/inline.toml");
        let mut scene = scene::parse_scene(text, &base).unwrap();
        let mut immediate = Renderer::with_threads(2).unwrap();
        let image = immediate.render(&scene).unwrap();
        assert!(immediate.on_strips);
        scene.shading = Shading::Adaptive;
        scene.error_budget = f32::INFINITY;
        // Adaptive itself, though its triangles are small enough to fall back to Phong.
        let options = RenderOptions::default().with_threads(2).with_adaptive_fallback(false);
        let mut listed = Renderer::with_options(options).unwrap();
        listed.lists_only = true;
        let expected = listed.render(&scene).unwrap();
        assert!(!listed.on_strips);
        let (set_up, slots) = (listed.stage_times().triangles, scene.objects[0].mesh.indices.len() / 3);
        let len = listed.set_up.triangles().len();
        assert!(len > slots, "no extra pieces: {len} slots used for {slots} triangles");
        assert!(set_up < slots, "no holes: {set_up} triangles set up of {slots}");
        let mut named = vec![false; len];
        for &t in listed.set_up.bins().iter().flatten() {
            named[t as usize] = true;
        }
        assert_eq!(
            named.iter().filter(|&&n| n).count(),
            set_up,
            "the bins name other than the set-up triangles"
        );
        assert!(named[slots..].iter().all(|&n| n), "an extra piece is named by no bin");
        assert!(image.pixels() == expected.pixels(), "the listed frame differs from the strip-path one");
        assert_eq!(immediate.stage_times().triangles, set_up);
    }
}
