//! The frame: vertex stage, clipping, setup, binning into bands of rows, then per band
//! (in parallel) rasterization into the visibility buffer and shading.
//!
//! Each band processes its triangles in submission order and no band reads another's
//! pixels, so the image is bit-identical for any number of threads.

use glam::{DMat4, DVec4, Vec3};
use lighting_math::{LightSet, SpecularModel};
use rayon::prelude::*;
use scene::{Cull, Scene, Shading};

use crate::clip::{classify, clip_triangle, ClipVertex};
use crate::lanes::Power;
use crate::line::line_pixels;
use crate::raster::{setup, CullFace, ScreenVertex, Triangle};
use crate::shade::{model, select_forward_kernel, select_kernel, ShadeInputs};
use crate::vertex::{triangle_vertices, Lighting, Precision, VertexScratch};
use crate::{Framebuffer, Pixel, Rgba8Framebuffer};

/// Rows per band: the unit of parallel work.
pub const BAND_ROWS: usize = 16;

/// A reusable CPU renderer: keeps its buffers between frames and, optionally, its own
/// thread pool.
#[derive(Default)]
pub struct Renderer {
    /// Rasterize the hidden back faces of closed meshes too (see [`culling`]): off by
    /// default; on, for comparison and tests.
    pub draw_hidden_faces: bool,
    /// f32 (default) or f64 lighting.
    pub precision: Precision,
    pool: Option<rayon::ThreadPool>,
    triangles: Vec<Triangle>,
    bins: Vec<Vec<u32>>,
    depth: Vec<f32>,
    ids: Vec<u32>,
    /// Wireframe: which edge of its triangle each pixel belongs to (empty otherwise).
    edges: Vec<u8>,
    samples: Framebuffer,
    /// The 4-sample frame averaged down, before quantization to 8 bits.
    resolved: Framebuffer,
    scratch: VertexScratch,
    /// Per-chunk triangle lists, reused between frames.
    chunks: Vec<Vec<Triangle>>,
    /// The scene's lights, camera-relative, sorted by type (reused between frames).
    lights: LightSet,
    /// The same in f64 (for [`Precision::F64`]).
    lights64: LightSet<glam::DVec3>,
    /// `(object, part)` of each part id (reused between frames).
    parts: Vec<(u32, u32)>,
    /// The specular power of each part id (reused between frames).
    powers: Vec<Power>,
}

/// Triangles per chunk of the parallel setup.
const SETUP_CHUNK: usize = 2048;

impl Renderer {
    /// A renderer on rayon's global thread pool (one thread per core).
    pub fn new() -> Self {
        Self::default()
    }

    /// A renderer with its own pool of `threads` threads (1 renders on a single thread).
    pub fn with_threads(threads: usize) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build()?;
        Ok(Self { pool: Some(pool), ..Self::default() })
    }

    /// Renders `scene` into a new framebuffer of `scene.output`'s size.
    pub fn render(&mut self, scene: &Scene) -> Framebuffer {
        let mut out = Framebuffer::default();
        self.render_into(scene, &mut out);
        out
    }

    /// Renders `scene` into `out` (resized to `scene.output`'s size; no allocation when it
    /// already has that size and the scene is unchanged).
    pub fn render_into(&mut self, scene: &Scene, out: &mut Framebuffer) {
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
    }

    /// Renders `scene` into an 8-bit image of `scene.output`'s size, quantizing (and
    /// sRGB-encoding where the scene asks) in the shading pass: the same bytes as
    /// [`Renderer::render_into`] followed by [`Framebuffer::to_rgb8`], with a quarter of
    /// the memory traffic. With 4 samples per pixel the average is taken in float first.
    pub fn render_rgba8_into(&mut self, scene: &Scene, out: &mut Rgba8Framebuffer) {
        let (width, height) = (scene.output.width, scene.output.height);
        let srgb = scene.output.srgb;
        if scene.output.samples >= 4 {
            let mut resolved = std::mem::take(&mut self.resolved);
            self.render_into(scene, &mut resolved);
            let pixels = out.resize(width, height, [0, 0, 0, 255]);
            for (pixel, &c) in pixels.iter_mut().zip(resolved.pixels()) {
                *pixel = <[u8; 4]>::from_linear(c, srgb);
            }
            self.resolved = resolved;
            return;
        }
        let pool = self.pool.take();
        let target = out.resize(width, height, <[u8; 4]>::from_linear(scene.output.background, srgb));
        match &pool {
            Some(pool) => pool.install(|| self.frame(scene, width, height, target)),
            None => self.frame(scene, width, height, target),
        }
        self.pool = pool;
    }

    /// Renders one frame into `target` (`width × height` pixels).
    fn frame<P: Pixel>(&mut self, scene: &Scene, width: u32, height: u32, target: &mut [P]) {
        let camera = &scene.camera;
        let view = camera.view_f64();
        let view_projection = camera.projection_f64(width, height) * view;
        // Shading is camera-relative: the eye is the origin, positions and lights are shifted by
        // it in f64, so a small object far from the world origin keeps f32 precision.
        let origin = camera.eye.as_dvec3();
        // No allocation here once the renderer has seen the scene: the light set and the part
        // table keep their capacity between frames.
        self.lights.rebuild(scene.lights.iter().map(|l| l.relative_to(origin)));
        let needs = scene.needs();
        self.parts.clear();
        self.powers.clear();
        for (o, object) in scene.objects.iter().enumerate() {
            self.parts.extend((0..object.parts.len()).map(|p| (o as u32, p as u32)));
            self.powers.extend(object.parts.iter().map(|p| Power::new(p.material.shininess)));
        }
        if self.precision == Precision::F64 {
            self.lights64
                .rebuild(scene.lights.iter().map(|l| l.convert::<glam::DVec3>().relative_to(origin)));
        }
        let lights = &self.lights;
        let lighting = Lighting {
            lights,
            lights64: &self.lights64,
            precision: self.precision,
            summary: &needs.lights,
            specular: scene.specular,
            eye: Vec3::ZERO,
        };

        // Vertex stage, clipping and setup, in submission order.
        self.triangles.clear();
        let mut part_id = 0u32;
        for object in &scene.objects {
            let cull = match culling(scene, object, view) {
                CullFace::Back if self.draw_hidden_faces && scene.cull != Cull::Back => CullFace::None,
                CullFace::Front if self.draw_hidden_faces => CullFace::None,
                cull => cull,
            };
            self.scratch.transform(object, view_projection, origin);
            for part in &object.parts {
                let per_vertex = matches!(
                    (scene.shading, scene.flat_source),
                    (Shading::Gouraud, _) | (Shading::Flat, scene::FlatSource::Provoking)
                );
                if per_vertex {
                    self.scratch.light_part(
                        object,
                        &object.mesh.indices[part.indices.clone()],
                        &part.material,
                        &lighting,
                    );
                }
                // Clip and set up in parallel chunks, concatenated in submission order (so the
                // image is the same for any number of threads).
                let first = part.indices.start / 3;
                let count = part.indices.end / 3 - first;
                let chunks = count.div_ceil(SETUP_CHUNK);
                if self.chunks.len() < chunks {
                    self.chunks.resize_with(chunks, Vec::new);
                }
                let scratch = &self.scratch;
                let (shading, flat_source) = (scene.shading, scene.flat_source);
                self.chunks[..chunks].par_iter_mut().enumerate().for_each(|(c, out)| {
                    out.clear();
                    let start = first + c * SETUP_CHUNK;
                    for t in start..(start + SETUP_CHUNK).min(first + count) {
                        let corners = object.mesh.triangle(t);
                        let (vertices, flat) = triangle_vertices(
                            object,
                            scratch,
                            corners,
                            &part.material,
                            shading,
                            flat_source,
                            &lighting,
                        );
                        emit(out, vertices, flat, part_id, width, height, cull);
                    }
                });
                for out in &self.chunks[..chunks] {
                    self.triangles.extend_from_slice(out);
                }
                part_id += 1;
            }
        }

        // Binning by bands of rows.
        let bands = (height as usize).div_ceil(BAND_ROWS);
        self.bins.resize_with(bands, Vec::new);
        for bin in &mut self.bins {
            bin.clear();
        }
        for (i, t) in self.triangles.iter().enumerate() {
            for band in t.y0 as usize / BAND_ROWS..=(t.y1 as usize - 1) / BAND_ROWS {
                self.bins[band].push(i as u32);
            }
        }

        // Sized here, cleared band by band below (in parallel, while the band is in cache).
        let pixels = width as usize * height as usize;
        self.depth.resize(pixels, 1.0);
        self.ids.resize(pixels, u32::MAX);
        if scene.wireframe {
            self.edges.resize(pixels, 0);
        } else {
            self.edges.clear();
        }
        let srgb = scene.output.srgb;

        let shading_model = match scene.shading {
            Shading::Flat => model::FLAT,
            Shading::Gouraud => model::GOURAUD,
            Shading::Phong => model::PHONG,
        };
        let kernel = select_kernel::<P>(
            self.precision,
            shading_model,
            needs.textures,
            needs.lights.specular,
            needs.lights.attenuation,
            scene.specular == SpecularModel::BlinnPhong,
        );
        let forward =
            if scene.wireframe { None } else { select_forward_kernel::<P>(shading_model, needs.textures) };
        let inputs = ShadeInputs {
            triangles: &self.triangles,
            scene,
            parts: &self.parts,
            powers: &self.powers,
            lights,
            lights64: &self.lights64,
            summary: needs.lights,
            specular: scene.specular,
            eye: Vec3::ZERO,
            background: scene.output.background,
            srgb,
        };
        let row = width as usize;
        let (triangles, bins, wireframe) = (&self.triangles, &self.bins, scene.wireframe);
        let band_rows = row * BAND_ROWS;
        let shade = |band: usize, colours: &mut [P], depth: &mut [f32], ids: &mut [u32], edges: &mut [u8]| {
            let start = (band * BAND_ROWS) as i32;
            let end = start + (colours.len() / row) as i32;
            depth.fill(1.0);
            if let Some(forward) = forward {
                forward(&inputs, &bins[band], start, end, row, depth, colours);
                return;
            }
            // Colours need no clear: the shading pass writes every pixel.
            ids.fill(u32::MAX);
            let mut columns = (row, 0);
            for &t in &bins[band] {
                let triangle = &triangles[t as usize];
                if wireframe {
                    triangle.rasterize_edges(t, start, end, row, depth, ids, edges);
                } else {
                    triangle.rasterize(t, start, end, row, depth, ids);
                }
                columns = (columns.0.min(triangle.x0 as usize), columns.1.max(triangle.x1 as usize));
            }
            kernel(&inputs, start, row, columns, ids, edges, colours);
        };
        let bands = target.par_chunks_mut(band_rows).zip(self.depth.par_chunks_mut(band_rows));
        let bands = bands.zip(self.ids.par_chunks_mut(band_rows)).enumerate();
        if wireframe {
            bands
                .zip(self.edges.par_chunks_mut(band_rows))
                .for_each(|((band, ((colours, depth), ids)), edges)| shade(band, colours, depth, ids, edges));
        } else {
            bands.for_each(|(band, ((colours, depth), ids))| shade(band, colours, depth, ids, &mut []));
        }
        draw_lines(&scene.lines, view_projection, width, height, srgb, &mut self.depth, target);
    }
}

/// Draws unlit lines (clipped to the near and far planes) as OpenGL does
/// ([`line_pixels`]), their colours interpolated perspective-correctly, depth-tested against
/// the triangles ("less"), in submission order.
fn draw_lines<P: Pixel>(
    lines: &[scene::Line],
    view_projection: DMat4,
    width: u32,
    height: u32,
    srgb: bool,
    depth: &mut [f32],
    colours: &mut [P],
) {
    for line in lines {
        let Some(((a, colour_a), (b, colour_b))) = clip_line(
            (view_projection * line.start.as_dvec3().extend(1.0), line.start_color),
            (view_projection * line.end.as_dvec3().extend(1.0), line.end_color),
        ) else {
            continue;
        };
        let screen = |p: DVec4| {
            let n = p.truncate() / p.w;
            ([(n.x + 1.0) * 0.5 * width as f64, (1.0 - n.y) * 0.5 * height as f64], n.z * 0.5 + 0.5)
        };
        let ((pa, za), (pb, zb)) = (screen(a), screen(b));
        let (wa, wb) = (1.0 / a.w, 1.0 / b.w);
        line_pixels(pa, pb, width as i32, 0..height as i32, |x, y, t| {
            let z = za + (zb - za) * t;
            let index = y as usize * width as usize + x as usize;
            if (0.0..=1.0).contains(&z) && (z as f32) < depth[index] {
                // Perspective-correct: interpolate colour / w and 1 / w.
                let s = t * wb / ((1.0 - t) * wa + t * wb);
                depth[index] = z as f32;
                colours[index] = P::from_linear(colour_a.lerp(colour_b, s as f32), srgb);
            }
        });
    }
}

/// Clips a segment in clip space to the near and far planes, carrying a colour along.
fn clip_line(mut a: (DVec4, Vec3), mut b: (DVec4, Vec3)) -> Option<((DVec4, Vec3), (DVec4, Vec3))> {
    for distance in [|p: DVec4| p.z + p.w, |p: DVec4| p.w - p.z] {
        let (da, db) = (distance(a.0), distance(b.0));
        if da < 0.0 && db < 0.0 {
            return None;
        }
        let cut = |p: (DVec4, Vec3), q: (DVec4, Vec3), dp: f64, dq: f64| {
            let t = dp / (dp - dq);
            (p.0 + (q.0 - p.0) * t, p.1.lerp(q.1, t as f32))
        };
        if da < 0.0 {
            a = cut(a, b, da, db);
        } else if db < 0.0 {
            b = cut(b, a, db, da);
        }
    }
    Some((a, b))
}

/// Which faces of `object` the frame skips: back faces where the scene culls them; and,
/// where it does not, the back faces of a closed mesh ([`scene::Object::closed`]) seen from
/// outside its bounding box with the box wholly beyond the near plane. Those are hidden
/// behind the mesh's own front faces (every ray from the eye enters the mesh before it
/// leaves), so skipping them changes no pixel but halves the rasterization; a mirroring
/// model matrix turns them into counter-clockwise ones. Never in wireframe, where hidden
/// edges show.
pub fn culling(scene: &Scene, object: &scene::Object, view: DMat4) -> CullFace {
    if scene.cull == Cull::Back {
        return CullFace::Back;
    }
    if scene.wireframe || !object.closed {
        return CullFace::None;
    }
    let model = object.model.as_dmat4();
    let determinant = model.determinant();
    if !(determinant.abs() > 0.0) || !determinant.is_finite() {
        return CullFace::None;
    }
    let (low, high) = (object.bounds.0.as_dvec3(), object.bounds.1.as_dvec3());
    let corners = (0..8).map(|i| {
        let pick = |bit: usize, l: f64, h: f64| if i & bit == 0 { l } else { h };
        model.transform_point3(glam::DVec3::new(
            pick(1, low.x, high.x),
            pick(2, low.y, high.y),
            pick(4, low.z, high.z),
        ))
    });
    let (mut world_low, mut world_high) = (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY);
    let near = scene.camera.near as f64;
    for corner in corners {
        world_low = world_low.min(corner);
        world_high = world_high.max(corner);
        // View space looks down −z: the corner must lie beyond the near plane.
        if !(-view.transform_point3(corner).z > near * (1.0 + 1e-6)) {
            return CullFace::None;
        }
    }
    let margin = (world_high - world_low).length() * 1e-6;
    let eye = scene.camera.eye.as_dvec3();
    let inside = eye.cmpge(world_low - margin).all() && eye.cmple(world_high + margin).all();
    if inside || !(world_high - world_low).is_finite() {
        return CullFace::None;
    }
    if determinant > 0.0 {
        CullFace::Back
    } else {
        CullFace::Front
    }
}

/// Clips (where needed), projects and sets up one triangle, appending the result.
fn emit(
    out: &mut Vec<Triangle>,
    vertices: [ClipVertex; 3],
    flat: Vec3,
    part: u32,
    width: u32,
    height: u32,
    cull: CullFace,
) {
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
            t.flat_colour = flat;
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
}

/// Renders `scene` once on rayon's global pool.
pub fn render(scene: &Scene) -> Framebuffer {
    Renderer::new().render(scene)
}
