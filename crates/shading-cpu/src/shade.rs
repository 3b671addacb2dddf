//! The pixel-shading pass: one lit color per covered pixel of the visibility buffer,
//! with kernels specialised (const generics) to what the scene needs.
//!
//! Each row is walked as runs of pixels covered by the same triangle; a run is shaded
//! [`LANES`] pixels at a time in structure-of-arrays form ([`crate::lanes`]), with the
//! perspective-correct weights of [`Triangle::weights_at`]. On x86-64 the kernel is
//! compiled twice, for SSE2 and for AVX2, and the AVX2 one runs where the CPU has it.

use glam::{Vec2, Vec3};
use mesh::Texture;

use scene::TextureFilter;

use crate::assemble::{CornerAttributes, Corners};
use crate::light_lanes::{shade_lanes_on, Lanes, Mask, Power, Vec3Lanes, LANES};
use crate::model::{self, AttributeWindow};
use crate::raster::{LaneRow, Span, Triangle};
use crate::simd::blend_f32;
use crate::vertex::{layout, ShadingFrame};
use crate::wide::{F32x8, Isa};
use crate::Pixel;
use lighting_math::{PerPixelRegions, SurfacePoint, Terms};

/// Everything the shading pass of one frame reads.
pub struct ShadeInputs<'a> {
    /// Set-up triangles, indexed by the visibility buffer.
    pub triangles: &'a [Triangle],
    /// Their corners' attributes.
    pub attributes: CornerAttributes<'a>,
    /// Each triangle's plane, for objects shaded from the eye (empty where none is).
    pub planes: &'a [[f32; 4]],
    /// The scene (for the parts' materials and textures).
    pub scene: &'a scene::Scene,
    /// `(object, part)` of each [`Triangle::part`].
    pub parts: &'a [(u32, u32)],
    /// [`Power`] of each part's shininess, by part id.
    pub powers: &'a [Power],
    /// Each object's shading frame: its lights and eye, relative to its centre.
    pub frames: &'a [ShadingFrame],
    /// The view rays of the target's pixels (for objects shaded from the eye).
    pub rays: PixelRays,
    /// What the lights and materials need (the f64 kernel dispatches on it per pixel).
    pub summary: lighting_math::LightSummary,
    /// Phong or Blinn-Phong.
    pub specular: lighting_math::SpecularModel,
    /// The clear color, written where no triangle covers a pixel.
    pub background: Vec3,
    /// Whether 8-bit targets are sRGB-encoded.
    pub srgb: bool,
    /// A frame of several models, or an adaptive one: each triangle's
    /// [`Triangle::per_pixel`] says whether it is shaded per pixel.
    pub mixed: bool,
}

/// The view rays of the target's pixels in f32: see [`scene::Camera::pixel_rays`].
#[derive(Clone, Copy, Debug, Default)]
pub struct PixelRays {
    /// The direction through the top-left corner.
    pub start: Vec3,
    /// Its change per pixel to the right.
    pub across: Vec3,
    /// Its change per pixel down.
    pub down: Vec3,
}

impl From<scene::PixelRays> for PixelRays {
    fn from(r: scene::PixelRays) -> Self {
        Self { start: r.start.as_vec3(), across: r.across.as_vec3(), down: r.down.as_vec3() }
    }
}

/// For an object shaded from the eye: each lane's position rebuilt as the point where its
/// pixel's view ray meets its triangle's plane (`p = t·r`, `t = d / (n·r)`), exact to f32's
/// precision of the distance to the eye, where interpolating across a triangle much larger
/// than that distance would cancel. `count` lanes from pixel `(x, y)`, of triangle `id` or
/// of the triangles `ids` lists per lane.
#[inline]
fn rebuild_positions(
    rays: &PixelRays,
    planes: &[[f32; 4]],
    (id, ids): (u32, Option<&[u32]>),
    count: usize,
    (x, y): (i32, i32),
    position: &mut Vec3Lanes,
) {
    for i in 0..count {
        let plane = &planes[ids.map_or(id, |ids| ids[i]) as usize];
        if let Some(p) = rebuilt_position(rays, plane, (x + i as i32, y)) {
            position.set(i, p);
        }
    }
}

/// [`rebuild_positions`] of one pixel `(x, y)`: `None` where its ray lies in the plane.
#[inline(always)]
fn rebuilt_position(rays: &PixelRays, plane: &[f32; 4], (x, y): (i32, i32)) -> Option<Vec3> {
    let row = rays.start + rays.down * (y as f32 + 0.5);
    let normal = Vec3::new(plane[0], plane[1], plane[2]);
    let ray = row + rays.across * (x as f32 + 0.5);
    let along = normal.dot(ray);
    // A ray in the plane (or a plane not formed) keeps the interpolated position.
    if along.abs() > 1e-6 * ray.length() {
        Some(ray * (plane[3] / along))
    } else {
        None
    }
}

/// The perspective-correct weights of lanes `x..x + LANES` of row `y` (as
/// [`Triangle::weights_at`], operation for operation).
#[inline(always)]
fn weights_lanes(t: &Triangle, x: i32, y: i32) -> [Lanes; 3] {
    let dy = y as f32 + 0.5 - t.origin[1];
    // Structure of arrays, lane-inner: every loop below is one vector operation.
    let mut dx = [0.0; LANES];
    for i in 0..LANES {
        dx[i] = (x as f32 + LANE_INDEX[i]) + 0.5 - t.origin[0];
    }
    let mut p = [[0.0; LANES]; 3];
    for k in 0..3 {
        let (a, b, c, inv_w) = (t.weight_a[k], t.weight_b[k] * dy, t.weight_c[k], t.inv_w[k]);
        for i in 0..LANES {
            p[k][i] = (a * dx[i] + b + c) * inv_w;
        }
    }
    let mut w = [[0.0; LANES]; 3];
    for i in 0..LANES {
        let s = 1.0 / (p[0][i] + p[1][i] + p[2][i]);
        for k in 0..3 {
            w[k][i] = p[k][i] * s;
        }
    }
    w
}

/// Attribute `at..at + 3` interpolated in every lane.
#[inline(always)]
fn interpolate3(corners: &Corners, w: &[Lanes; 3], at: usize) -> Vec3Lanes {
    interpolate_values(&corner_values(corners, at), w)
}

/// Attribute `at..at + 3` of the three corners (spelled out: `array::map` is not inlined).
#[inline(always)]
fn corner_values(corners: &Corners, at: usize) -> [Vec3; 3] {
    [corners.vec3(0, at), corners.vec3(1, at), corners.vec3(2, at)]
}

/// Three corner values interpolated in every lane.
#[inline(always)]
fn interpolate_values(&[a0, a1, a2]: &[Vec3; 3], w: &[Lanes; 3]) -> Vec3Lanes {
    let mut out = Vec3Lanes::default();
    for i in 0..LANES {
        out.x[i] = a0.x * w[0][i] + a1.x * w[1][i] + a2.x * w[2][i];
        out.y[i] = a0.y * w[0][i] + a1.y * w[1][i] + a2.y * w[2][i];
        out.z[i] = a0.z * w[0][i] + a1.z * w[1][i] + a2.z * w[2][i];
    }
    out
}

/// The interpolated inputs of one chunk of lanes.
#[derive(Default)]
struct Attributes {
    position: Vec3Lanes,
    normal: Vec3Lanes,
    /// Phong: the surface color; Gouraud and flat: the lit color.
    color: Vec3Lanes,
    uv: [Lanes; 2],
}

/// A color in every lane.
#[inline(always)]
fn splat(c: Vec3) -> Vec3Lanes {
    Vec3Lanes { x: [c.x; LANES], y: [c.y; LANES], z: [c.z; LANES] }
}

/// The attributes of lanes `x..x + LANES` of row `y`, all covered by triangle `t`: the
/// weights and the interpolation run lane-parallel.
#[inline(always)]
fn uniform_attributes<const MODEL: u8>(
    t: &Triangle,
    corners: &Corners,
    texture: bool,
    x: i32,
    y: i32,
) -> Attributes {
    if MODEL == model::FLAT && !texture {
        return Attributes { color: splat(t.flat_color), ..Attributes::default() };
    }
    attributes_at::<MODEL>(t, corners, &weights_lanes(t, x, y), texture)
}

/// The attributes of triangle `t` at weights `w` in every lane ([`uniform_attributes`]).
#[inline(always)]
fn attributes_at<const MODEL: u8>(
    t: &Triangle,
    corners: &Corners,
    w: &[Lanes; 3],
    texture: bool,
) -> Attributes {
    let interpolated = MODEL == model::GOURAUD || (MODEL == model::ADAPTIVE && !t.per_pixel);
    let mut a = Attributes::default();
    match MODEL {
        model::FLAT => a.color = splat(t.flat_color),
        _ if interpolated => a.color = interpolate3(corners, w, layout::COLOR),
        _ => {
            a.position = interpolate3(corners, w, layout::POSITION);
            a.normal = interpolate3(corners, w, layout::NORMAL);
            a.color = interpolate3(corners, w, layout::COLOR);
        }
    }
    if texture {
        for i in 0..LANES {
            let uv = interpolate2(corners, &[w[0][i], w[1][i], w[2][i]], layout::UV);
            a.uv[0][i] = uv.x;
            a.uv[1][i] = uv.y;
        }
    }
    a
}

/// The most triangles a chunk of lanes may hold and still be interpolated lane-parallel
/// ([`blended_attributes`]); a chunk of more is gathered lane by lane.
const BLENDED_TRIANGLES: usize = 3;

/// The attributes of lanes `x..x + ids.len()` of row `y`, of up to [`BLENDED_TRIANGLES`]
/// triangles: each triangle's interpolated lane-parallel across all lanes (its planes
/// extrapolated past its edges), then kept in its own lanes. The same values as
/// [`gathered_attributes`], bit for bit, without a division a lane. `None`: more triangles.
#[inline(always)]
fn blended_attributes<const MODEL: u8>(
    triangles: &[Triangle],
    (attributes, window): (&CornerAttributes, AttributeWindow),
    ids: &[u32],
    texture: bool,
    x: i32,
    y: i32,
) -> Option<Attributes> {
    let mut distinct = [u32::MAX; BLENDED_TRIANGLES];
    let mut count = 0;
    for &id in ids {
        if !distinct[..count].contains(&id) {
            *distinct.get_mut(count)? = id;
            count += 1;
        }
    }
    // Unused lanes repeat lane 0's triangle, as the gathered ones do.
    let mut lanes = [ids[0]; LANES];
    lanes[..ids.len()].copy_from_slice(ids);
    // No closure: one is compiled apart, without the AVX2 of the kernel it runs in.
    let (first, corners) = (distinct[0], attributes.of(distinct[0], window));
    let mut a = uniform_attributes::<MODEL>(&triangles[first as usize], &corners, texture, x, y);
    for &id in &distinct[1..count] {
        let corners = attributes.of(id, window);
        let b = uniform_attributes::<MODEL>(&triangles[id as usize], &corners, texture, x, y);
        let mut mask: Mask = [0; LANES];
        for i in 0..LANES {
            mask[i] = if lanes[i] == id { u32::MAX } else { 0 };
        }
        for (a, b) in [(&mut a.position, &b.position), (&mut a.normal, &b.normal), (&mut a.color, &b.color)] {
            a.x = blend_f32(&mask, &b.x, &a.x);
            a.y = blend_f32(&mask, &b.y, &a.y);
            a.z = blend_f32(&mask, &b.z, &a.z);
        }
        for k in 0..2 {
            a.uv[k] = blend_f32(&mask, &b.uv[k], &a.uv[k]);
        }
    }
    Some(a)
}

/// The attributes of lanes `x..x + ids.len()` of row `y`, each from its own triangle.
#[inline(always)]
fn gathered_attributes<const MODEL: u8>(
    triangles: &[Triangle],
    (attributes, window): (&CornerAttributes, AttributeWindow),
    ids: &[u32],
    edges: &[u8],
    texture: bool,
    x: i32,
    y: i32,
) -> Attributes {
    let mut a = Attributes::default();
    for (i, &id) in ids.iter().enumerate() {
        let t = &triangles[id as usize];
        if MODEL == model::FLAT && !texture {
            a.color.set(i, t.flat_color);
            continue;
        }
        let c = attributes.of(id, window);
        let w = match edges.get(i) {
            Some(&edge) => t.weights_on_edge(edge, x + i as i32, y),
            None => t.weights_at(x + i as i32, y),
        };
        let interpolated = MODEL == model::GOURAUD || (MODEL == model::ADAPTIVE && !t.per_pixel);
        match MODEL {
            model::FLAT => a.color.set(i, t.flat_color),
            _ if interpolated => a.color.set(i, mix3(&c, &w, layout::COLOR)),
            _ => {
                a.position.set(i, mix3(&c, &w, layout::POSITION));
                a.normal.set(i, mix3(&c, &w, layout::NORMAL));
                a.color.set(i, mix3(&c, &w, layout::COLOR));
            }
        }
        if texture {
            let uv = interpolate2(&c, &w, layout::UV);
            a.uv[0][i] = uv.x;
            a.uv[1][i] = uv.y;
        }
    }
    // Unused lanes repeat lane 0, so that they shade something harmless.
    for i in ids.len()..LANES {
        a.position.set(i, a.position.get(0));
        a.normal.set(i, a.normal.get(0));
        a.color.set(i, a.color.get(0));
    }
    a
}

/// The texture at `uv`, pixel `(x, y)` of triangle `t`: bilinear, or trilinear with the level
/// of detail from the change of `uv` to the next pixel along the row and down the column
/// (as a GPU's derivatives give it).
#[inline]
fn sample_texture(
    texture: &Texture,
    trilinear: bool,
    (t, corners): (&Triangle, &Corners),
    uv: Vec2,
    x: i32,
    y: i32,
) -> Vec3 {
    if !trilinear {
        return texture.sample_bilinear(uv);
    }
    let uv_at = |x: i32, y: i32| interpolate2(corners, &t.weights_at(x, y), layout::UV);
    let lod = texture.level_of_detail(uv_at(x + 1, y) - uv, uv_at(x, y + 1) - uv);
    texture.sample_trilinear(uv, lod)
}

/// Attribute `at..at + 3` at weights `w`.
#[inline(always)]
fn mix3(corners: &Corners, w: &[f32; 3], at: usize) -> Vec3 {
    corners.vec3(0, at) * w[0] + corners.vec3(1, at) * w[1] + corners.vec3(2, at) * w[2]
}

/// Attribute `at..at + 2` at weights `w`.
#[inline(always)]
fn interpolate2(corners: &Corners, w: &[f32; 3], at: usize) -> Vec2 {
    corners.vec2(0, at) * w[0] + corners.vec2(1, at) * w[1] + corners.vec2(2, at) * w[2]
}

/// Shades the band's pixels: `ids` and `pixels` are the band's rows, starting at row
/// `band_start`, `width` pixels each. Uncovered pixels (`u32::MAX`) get the background;
/// no triangle covers the columns outside `columns`, so those are filled without a look.
///
/// A row is cut into chunks of up to [`LANES`] consecutive covered pixels of one part (one
/// material); a chunk covered by one triangle interpolates lane-parallel, a chunk of several
/// (small triangles) gathers each lane's attributes from its own triangle.
#[inline(always)]
fn shade_band_body<
    I: Isa,
    P: Pixel,
    const MODEL: u8,
    const TEXTURE: bool,
    const SPECULAR: bool,
    const ATTENUATION: bool,
    const BLINN: bool,
>(
    isa: I,
    inputs: &ShadeInputs,
    band_start: i32,
    width: usize,
    columns: (usize, usize),
    ids: &[u32],
    edges: &[u8],
    pixels: &mut [P],
) {
    let background = P::from_linear(inputs.background, inputs.srgb);
    let triangles = inputs.triangles;
    let wireframe = !edges.is_empty();
    let window = model::window(MODEL, TEXTURE);
    for (row, (ids, pixels)) in ids.chunks_exact(width).zip(pixels.chunks_exact_mut(width)).enumerate() {
        let y = band_start + row as i32;
        let edges = if wireframe { &edges[row * width..(row + 1) * width] } else { &[] };
        let (first, last) = (columns.0.min(width), columns.1.min(width));
        pixels[..first].fill(background);
        pixels[last.max(first)..].fill(background);
        let mut start = first;
        while start < last {
            let id = ids[start];
            let mut end = start + 1;
            if id == u32::MAX {
                // Skip uncovered pixels a block at a time.
                while end + LANES <= last && ids[end..end + LANES].iter().all(|&i| i == u32::MAX) {
                    end += LANES;
                }
                while end < last && ids[end] == u32::MAX {
                    end += 1;
                }
                pixels[start..end].fill(background);
                start = end;
                continue;
            }
            let (part_id, per_pixel) = (triangles[id as usize].part, triangles[id as usize].per_pixel);
            // Wireframe pixels are evaluated on their edge, each on its own.
            let mut uniform = !wireframe;
            while end < last && end - start < LANES {
                let next = ids[end];
                let other = |next: u32| {
                    let t = &triangles[next as usize];
                    t.part != part_id || (MODEL == model::ADAPTIVE && t.per_pixel != per_pixel)
                };
                if next == u32::MAX || (next != id && other(next)) {
                    break;
                }
                uniform &= next == id;
                end += 1;
            }
            let (o, p) = inputs.parts[part_id as usize];
            let part = &inputs.scene.objects[o as usize].parts[p as usize];
            let texture = if TEXTURE { part.texture.as_ref() } else { None };
            let glow = if TEXTURE { part.emission_texture.as_ref() } else { None };
            // E where the kernel adds it after the texture (else it is in the lit colors).
            let emission_after = TEXTURE && !model::folds_emission(part);
            let sampled = texture.is_some() || glow.is_some();
            let x = start as i32;
            let mut a = if uniform {
                let corners = inputs.attributes.of(id, window);
                uniform_attributes::<MODEL>(&triangles[id as usize], &corners, sampled, x, y)
            } else {
                let edges = if wireframe { &edges[start..end] } else { &[] };
                let ids = &ids[start..end];
                let attributes = (&inputs.attributes, window);
                let blended = if wireframe {
                    None
                } else {
                    blended_attributes::<MODEL>(triangles, attributes, ids, sampled, x, y)
                };
                blended.unwrap_or_else(|| {
                    gathered_attributes::<MODEL>(triangles, attributes, ids, edges, sampled, x, y)
                })
            };
            let count = end - start;
            let mut lit = a.color;
            if MODEL == model::PHONG || (MODEL == model::ADAPTIVE && per_pixel) {
                let frame = &inputs.frames[o as usize];
                if frame.at_eye && !wireframe {
                    let lanes = (!uniform).then(|| &ids[start..end]);
                    rebuild_positions(
                        &inputs.rays,
                        inputs.planes,
                        (id, lanes),
                        end - start,
                        (x, y),
                        &mut a.position,
                    );
                }
                let emission = if emission_after { Vec3::ZERO } else { part.material.emission };
                shade_lanes_on::<I, SPECULAR, ATTENUATION, BLINN>(
                    isa,
                    &frame.lights,
                    (&part.material, emission),
                    inputs.powers[part_id as usize],
                    frame.view,
                    &a.position,
                    &a.normal,
                    &a.color,
                    count,
                    &mut lit,
                );
            }
            if let Some(texture) = texture {
                let trilinear = inputs.scene.texture_filter == TextureFilter::Trilinear;
                for i in 0..count {
                    let uv = Vec2::new(a.uv[0][i], a.uv[1][i]);
                    let id = if uniform { id } else { ids[start + i] };
                    let corners = (&triangles[id as usize], &inputs.attributes.of(id, window));
                    let texel = sample_texture(texture, trilinear, corners, uv, x + i as i32, y);
                    lit.set(i, lit.get(i) * texel);
                }
            }
            if emission_after {
                let emission = part.material.emission;
                let trilinear = inputs.scene.texture_filter == TextureFilter::Trilinear;
                for i in 0..count {
                    let glow = match glow {
                        Some(glow) => {
                            let uv = Vec2::new(a.uv[0][i], a.uv[1][i]);
                            let id = if uniform { id } else { ids[start + i] };
                            let corners = (&triangles[id as usize], &inputs.attributes.of(id, window));
                            emission * sample_texture(glow, trilinear, corners, uv, x + i as i32, y)
                        }
                        None => emission,
                    };
                    lit.set(i, (lit.get(i) + glow).min(Vec3::splat(f32::MAX)));
                }
            }
            P::store(&lit, inputs.srgb, &mut pixels[start..end]);
            start = end;
        }
    }
}

/// Depth-tests and shades triangle `t` (its corners' lit `colors`, unread for flat) in the
/// rows `band_start..band_end` of a strip as it is rasterized: flat, untextured Gouraud and a
/// mixed frame's first pass (the same depths and weights as the deferred pass, and "less"
/// keeps the first of equal depths in both).
#[inline(always)]
pub(crate) fn forward_triangle<P: Pixel, const MODEL: u8>(
    inputs: &ShadeInputs,
    (t, colors): (&Triangle, &[Vec3; 3]),
    band: (i32, i32),
    width: usize,
    depth: &mut [f32],
    pixels: &mut [P],
) {
    let mut lanes = ForwardLanes::<P, MODEL> { inputs, t, colors, depth, pixels };
    for_each_lane_group(t, band, width, &mut lanes, None);
}

/// [`forward_triangle`] of a triangle that a second pass shades again: its spans also kept,
/// after those of the triangles before it, in `kept` (which that pass walks).
#[inline(always)]
fn forward_kept<P: Pixel, const MODEL: u8>(
    inputs: &ShadeInputs,
    (t, colors): (&Triangle, &[Vec3; 3]),
    band: (i32, i32),
    width: usize,
    depth: &mut [f32],
    pixels: &mut [P],
    kept: &mut KeptSpans,
) {
    let mut lanes = ForwardLanes::<P, MODEL> { inputs, t, colors, depth, pixels };
    let rows = (t.y1.min(band.1) - t.y0.max(band.0)).max(0) as usize;
    if t.fits_lanes() || kept.spans.len() + rows > kept.most {
        for_each_lane_group(t, band, width, &mut lanes, None);
        kept.ranges.push(None);
        return;
    }
    // (Within MOST_KEPT_SPANS: the indices fit u32.)
    let start = kept.spans.len() as u32;
    for_each_lane_group(t, band, width, &mut lanes, Some(&mut kept.spans));
    kept.ranges.push(Some((start, kept.spans.len() as u32)));
}

crate::with_avx2! {
    /// [`forward_triangle`], with AVX2 where the CPU has it, as a function of its own: a mixed
    /// strip's first pass calls it for Gouraud (inlined into the mixed kernel, its loop lost
    /// registers to the rest of that kernel; Gouraud's own strips keep it inlined, where a call
    /// per triangle costs more than it gains).
    #[inline(never)]
    pub(crate) fn forward_triangle_apart[P: Pixel, const MODEL: u8][P, MODEL](
        inputs: &ShadeInputs,
        triangle: (&Triangle, &[Vec3; 3]),
        band: (i32, i32),
        width: usize,
        depth: &mut [f32],
        pixels: &mut [P],
    ) => forward_triangle
}

crate::with_avx2! {
    /// [`forward_kept`], with AVX2 where the CPU has it, as a function of its own (as
    /// [`forward_triangle_apart`]): a mixed strip's first pass over its per-pixel triangles.
    #[inline(never)]
    pub(crate) fn forward_kept_apart[P: Pixel, const MODEL: u8][P, MODEL](
        inputs: &ShadeInputs,
        triangle: (&Triangle, &[Vec3; 3]),
        band: (i32, i32),
        width: usize,
        depth: &mut [f32],
        pixels: &mut [P],
        kept: &mut KeptSpans,
    ) => forward_kept
}

/// What is done with each group of a triangle's lanes ([`for_each_lane_group`]; a trait with
/// an inlined method, not a closure: a closure is compiled apart, without the AVX2 of the
/// kernel it runs in).
trait LaneGroup {
    /// Handles the [`LANES`] pixels of `row`, columns from `x`.
    fn lanes(&mut self, row: &LaneRow, x: i32);

    /// Handles lanes `k..k + LANES` of `span` (those past its end uncovered): its
    /// [`span_lanes`] as a [`LaneRow`], unless the group reads the span directly.
    #[inline(always)]
    fn span_lanes(&mut self, span: &Span, k: usize) {
        self.lanes(&span_lanes(span, k), span.x + k as i32);
    }
}

/// The first pass's lanes ([`forward_lanes`]).
struct ForwardLanes<'a, 'b, P, const MODEL: u8> {
    inputs: &'a ShadeInputs<'b>,
    t: &'a Triangle,
    colors: &'a [Vec3; 3],
    depth: &'a mut [f32],
    pixels: &'a mut [P],
}

impl<P: Pixel, const MODEL: u8> LaneGroup for ForwardLanes<'_, '_, P, MODEL> {
    #[inline(always)]
    fn lanes(&mut self, row: &LaneRow, x: i32) {
        forward_lanes::<P, MODEL>(self.inputs, (self.t, self.colors), row, x, self.depth, self.pixels)
    }
}

/// The lit colors a triangle's interpolated lanes read: its corners' `COLOR`, or (shaded per
/// pixel in some regions) `LIT`; read once per triangle, not in every group of lanes (a mixed
/// frame's corner window depends on the triangle, so each group would index it afresh).
#[inline(always)]
pub(crate) fn lit_corners<const MODEL: u8>(t: &Triangle, corners: &Corners) -> [Vec3; 3] {
    match MODEL {
        model::FLAT => [Vec3::ZERO; 3],
        // Shaded per pixel everywhere: the second pass shades every pixel it keeps.
        model::ADAPTIVE if t.per_pixel && t.regions.is_all() => [Vec3::ZERO; 3],
        model::ADAPTIVE if t.per_pixel => corner_values(corners, layout::LIT),
        _ => corner_values(corners, layout::COLOR),
    }
}

/// Calls `group.lanes(row, x)` for each group of [`LANES`] pixels (columns from `x`) of
/// triangle `t`'s rows `band_start..band_end`, its covered lanes and depths in `row`; and,
/// where it solves the rows' spans (a triangle that does not fit lanes), appends each to
/// `kept`, where given, for a second pass over the same rows ([`for_each_kept_group`]).
#[inline(always)]
fn for_each_lane_group(
    t: &Triangle,
    (band_start, band_end): (i32, i32),
    width: usize,
    group: &mut impl LaneGroup,
    mut kept: Option<&mut Vec<Span>>,
) {
    if t.fits_lanes() {
        // A small triangle: each row's lanes tested against the edges, no span solved.
        for row in t.lane_rows(band_start, band_end, width) {
            group.lanes(&row, t.x0);
        }
        return;
    }
    for span in t.spans(band_start, band_end, width) {
        if let Some(kept) = &mut kept {
            kept.push(span);
        }
        span_groups(&span, group);
    }
}

/// [`for_each_lane_group`] of a triangle whose spans a first pass kept (`kept`, those of
/// rows `band_start..band_end`): the same groups, no row solved again; or, where it kept
/// none (a triangle that fits lanes, or one past [`MOST_KEPT_SPANS`]), solved as the first
/// pass did.
#[inline(always)]
fn for_each_kept_group(
    t: &Triangle,
    band: (i32, i32),
    width: usize,
    kept: Option<&[Span]>,
    group: &mut impl LaneGroup,
) {
    match kept {
        Some(spans) => {
            for span in spans {
                span_groups(span, group);
            }
        }
        None => for_each_lane_group(t, band, width, group, None),
    }
}

/// Calls `group.span_lanes` for each group of [`LANES`] pixels of `span`.
#[inline(always)]
fn span_groups(span: &Span, group: &mut impl LaneGroup) {
    for k in (0..span.count).step_by(LANES) {
        group.span_lanes(span, k);
    }
}

/// The most spans a strip's list keeps (1 MiB of them, per thread): the triangles past it
/// have their rows solved again by the second pass, so that no input (many tall per-pixel
/// triangles over one strip) makes the list outgrow the triangles' memory budget.
pub(crate) const MOST_KEPT_SPANS: usize = 1 << 15;

/// The spans a strip's first pass solved for each triangle of its second pass: none for a
/// triangle that fits lanes (its rows cost no division to find again), nor past
/// [`MOST_KEPT_SPANS`].
pub(crate) struct KeptSpans {
    /// Every kept triangle's spans, in the list's order.
    spans: Vec<Span>,
    /// Where each triangle's spans lie in `spans`, if it kept them.
    ranges: Vec<Option<(u32, u32)>>,
    /// The most spans kept ([`MOST_KEPT_SPANS`]).
    most: usize,
}

impl Default for KeptSpans {
    fn default() -> Self {
        Self { spans: Vec::new(), ranges: Vec::new(), most: MOST_KEPT_SPANS }
    }
}

impl KeptSpans {
    /// Empties the spans (keeping their capacity).
    pub(crate) fn clear(&mut self) {
        self.spans.clear();
        self.ranges.clear();
    }

    /// Keeps at most `most` spans from now on (the tests' smaller limits).
    #[cfg(test)]
    pub(crate) fn limit(&mut self, most: usize) {
        self.most = most;
    }

    /// Triangle `id`'s spans, if it kept them.
    #[inline(always)]
    fn of(&self, id: usize) -> Option<&[Span]> {
        self.ranges[id].map(|(start, end)| &self.spans[start as usize..end as usize])
    }
}

/// Lanes `k..k + LANES` of `span`, those past its end uncovered.
#[inline(always)]
fn span_lanes(span: &Span, k: usize) -> LaneRow {
    let n = LANES.min(span.count - k);
    let mut row = LaneRow { y: span.y, first: span.first + k, covered: [0; LANES], z: [0.0; LANES] };
    for i in 0..LANES {
        row.covered[i] = if i < n { u32::MAX } else { 0 };
        // (k + i) as a float, built from exact small-integer floats (a usize → f32
        // conversion per lane does not vectorize).
        row.z[i] = span.z_start + (k as f32 + LANE_INDEX[i]) * span.z_step;
    }
    row
}

/// Depth-tests and shades the [`LANES`] pixels of `row` (columns from `x`) of triangle `t`
/// in a band's `depth` and `pixels`: whole lanes where the band has them (the uncovered ones
/// fail and are written back unchanged: fixed-size loads and stores, where a copy of fewer
/// pixels would call `memmove`), padded with depth −∞ at the band's end.
#[inline(always)]
fn forward_lanes<P: Pixel, const MODEL: u8>(
    inputs: &ShadeInputs,
    (t, colors): (&Triangle, &[Vec3; 3]),
    row: &LaneRow,
    x: i32,
    depth: &mut [f32],
    pixels: &mut [P],
) {
    let first = row.first;
    let mut mask: Mask = [0; LANES];
    if first + LANES <= depth.len() {
        let depth: &mut [f32; LANES] = (&mut depth[first..first + LANES]).try_into().unwrap();
        depth_test_row(row, depth, &mut mask);
    } else {
        let n = depth.len() - first;
        let mut d = [f32::NEG_INFINITY; LANES];
        d[..n].copy_from_slice(&depth[first..]);
        depth_test_row(row, &mut d, &mut mask);
        depth[first..].copy_from_slice(&d[..n]);
    }
    // A mixed frame's triangle shaded per pixel everywhere (the first pass gives Gouraud's
    // kernel only those as `per_pixel`): its depth only, since the second pass shades every
    // pixel it keeps.
    if crate::simd::sign_bits(&mask) == 0 || (MODEL == model::GOURAUD && t.per_pixel) {
        return;
    }
    let color = if MODEL == model::FLAT {
        splat(t.flat_color)
    } else {
        interpolate_values(colors, &weights_lanes(t, x, row.y))
    };
    let stored = LANES.min(pixels.len() - first);
    P::store_masked(&color, inputs.srgb, &mask, &mut pixels[first..first + stored]);
}

/// A mixed frame's second pass over a strip: shades, per pixel, each listed triangle
/// (`inputs.triangles`, shaded per pixel in all or some of its regions) wherever it is what
/// the first pass kept (its depth is the buffer's) and the pixel lies in a per-pixel region,
/// over the first pass's interpolated colour. So no pixel is shaded per pixel twice, nor one
/// that is hidden. (Of exactly equal depths, the first pass kept the first triangle and this
/// one shades the last: a tie of coplanar surfaces, as the frame list's deferred pass does.)
/// The same weights, attributes and equation as the frame list's deferred pass, so the same
/// colour bit for bit.
#[inline(always)]
fn shade_visible_body<I: Isa, P: Pixel, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    isa: I,
    inputs: &ShadeInputs,
    (band, kept): ((i32, i32), &KeptSpans),
    width: usize,
    depth: &[f32],
    pixels: &mut [P],
) {
    let window = model::window(model::ADAPTIVE, false);
    let zero = F32x8::splat(isa, 0.0);
    for (id, t) in inputs.triangles.iter().enumerate() {
        let (o, p) = inputs.parts[t.part as usize];
        let frame = &inputs.frames[o as usize];
        let mut lanes = VisibleLanes::<I, P, SPECULAR, ATTENUATION, BLINN> {
            isa,
            inputs,
            t,
            corners: {
                let corners = inputs.attributes.of(id as u32, window);
                let values = |at| corner_values(&corners, at);
                [values(layout::POSITION), values(layout::NORMAL), values(layout::COLOR)]
            },
            material: &inputs.scene.objects[o as usize].parts[p as usize].material,
            frame,
            power: inputs.powers[t.part as usize],
            plane: inputs.planes.get(id).filter(|_| frame.at_eye).copied(),
            partial: !t.regions.is_all(),
            depth,
            pixels,
            pending: Pending { weights: [zero; 3], index: zero, len: 0 },
            band_start: band.0,
            width,
        };
        for_each_kept_group(t, band, width, kept.of(id), &mut lanes);
        let Pending { weights, index, len } = lanes.pending;
        if len > 0 {
            // Lanes past `len` repeat lane 0: shaded, harmlessly, and not stored.
            let first = (1 << len) - 1;
            lanes.shade_pending(weights.map(|w| w.kept(first)), index, len);
        }
    }
}

crate::with_avx2! {
    /// A mixed strip's second pass ([`VisiblePass`]), with AVX2 where the CPU has it.
    #[inline(never)]
    pub(crate) fn shade_visible[
        P: Pixel,
        const SPECULAR: bool,
        const ATTENUATION: bool,
        const BLINN: bool,
    ][P, SPECULAR, ATTENUATION, BLINN](
        inputs: &ShadeInputs,
        rows: ((i32, i32), &KeptSpans),
        width: usize,
        depth: &[f32],
        pixels: &mut [P],
    ) => shade_visible_body(isa)
}

/// A mixed strip's second pass: one instantiation of [`shade_visible`] for the terms the
/// scene needs. The arguments: inputs (the strip's per-pixel triangles), the strip's rows
/// (first, end) and the spans its first pass kept of them, the width, and the strip's depth
/// and pixels.
pub(crate) type VisiblePass<P> = fn(&ShadeInputs, ((i32, i32), &KeptSpans), usize, &[f32], &mut [P]);

/// The second pass's lanes ([`shade_visible`]).
struct VisibleLanes<'a, 'b, I: Isa, P, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool> {
    /// The instruction set of the equation.
    isa: I,
    inputs: &'a ShadeInputs<'b>,
    t: &'a Triangle,
    /// Its corners' positions, normals and colours.
    corners: [[Vec3; 3]; 3],
    material: &'a lighting_math::Material,
    frame: &'a ShadingFrame,
    power: Power,
    /// Its plane, where its object is shaded from the eye ([`rebuild_positions`]).
    plane: Option<[f32; 4]>,
    /// Whether it interpolates some regions.
    partial: bool,
    depth: &'a [f32],
    pixels: &'a mut [P],
    /// Its visible per-pixel pixels not shaded yet.
    pending: Pending<I>,
    /// The strip's first row and its width (a pixel's place from its index).
    band_start: i32,
    width: usize,
}

/// The pixels of one triangle that the second pass has found visible and per pixel, gathered
/// across its rows until they fill the [`LANES`] of one call of the equation: a row's group
/// of lanes holds fewer (4.8 of 8 under the bench's narrow spot), its ends and the regions
/// the triangle interpolates left out. Held in registers: stored to memory and read back at
/// once as vectors, a queue stalls on store forwarding.
#[derive(Clone, Copy)]
struct Pending<I: Isa> {
    /// Each pixel's weights, as [`weights_wide`] gave them in its row, in lanes `0..len`.
    weights: [F32x8<I>; 3],
    /// Its index in the strip's buffers, as the bits of the lanes `0..len`.
    index: F32x8<I>,
    /// How many are waiting (below [`LANES`] between groups).
    len: usize,
}

impl<I: Isa, P: Pixel, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>
    VisibleLanes<'_, '_, I, P, SPECULAR, ATTENUATION, BLINN>
{
    /// Shades the first `count` (`1..=LANES`) of the pixels of weights `w` and buffer
    /// indices `index` (as bits), the lanes past `count` valid values that are not stored.
    #[inline(always)]
    fn shade_pending(&mut self, w: [F32x8<I>; 3], index: F32x8<I>, count: usize) {
        let index = index.to_array().map(f32::to_bits);
        let [position, normal, color] = &self.corners;
        let mut a = Attributes {
            position: interpolate_wide(position, &w),
            normal: interpolate_wide(normal, &w),
            color: interpolate_wide(color, &w),
            ..Attributes::default()
        };
        if let Some(plane) = &self.plane {
            for i in 0..count {
                // The pixel's column and row, from its index in the strip's buffers.
                let (index, width) = (index[i] as usize, self.width);
                let at = ((index % width) as i32, self.band_start + (index / width) as i32);
                if let Some(p) = rebuilt_position(&self.inputs.rays, plane, at) {
                    a.position.set(i, p);
                }
            }
            for i in count..LANES {
                a.position.set(i, a.position.get(0));
            }
        }
        let mut lit = Vec3Lanes::default();
        shade_lanes_on::<I, SPECULAR, ATTENUATION, BLINN>(
            self.isa,
            &self.frame.lights,
            (self.material, self.material.emission),
            self.power,
            self.frame.view,
            &a.position,
            &a.normal,
            &a.color,
            count,
            &mut lit,
        );
        P::store_at(&lit, self.inputs.srgb, &index[..count], self.pixels);
    }
}

/// [`weights_lanes`] on vectors of the instruction set `isa`, operation for operation.
#[inline(always)]
fn weights_wide<I: Isa>(isa: I, t: &Triangle, x: i32, y: i32) -> [F32x8<I>; 3] {
    let splat = |v| F32x8::splat(isa, v);
    let dy = y as f32 + 0.5 - t.origin[1];
    let dx = ((splat(x as f32) + F32x8::load(isa, &LANE_INDEX)) + splat(0.5)) - splat(t.origin[0]);
    let p = |k: usize| {
        ((splat(t.weight_a[k]) * dx + splat(t.weight_b[k] * dy)) + splat(t.weight_c[k])) * splat(t.inv_w[k])
    };
    let (p0, p1, p2) = (p(0), p(1), p(2));
    let s = splat(1.0) / ((p0 + p1) + p2);
    [p0 * s, p1 * s, p2 * s]
}

/// [`interpolate_values`] of weights in vectors, operation for operation.
#[inline(always)]
fn interpolate_wide<I: Isa>(&[a0, a1, a2]: &[Vec3; 3], w: &[F32x8<I>; 3]) -> Vec3Lanes {
    let isa = w[0].isa();
    let component = |c0: f32, c1: f32, c2: f32| {
        let splat = |v| F32x8::splat(isa, v);
        ((splat(c0) * w[0] + splat(c1) * w[1]) + splat(c2) * w[2]).to_array()
    };
    Vec3Lanes {
        x: component(a0.x, a1.x, a2.x),
        y: component(a0.y, a1.y, a2.y),
        z: component(a0.z, a1.z, a2.z),
    }
}

impl<I: Isa, P: Pixel, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool> LaneGroup
    for VisibleLanes<'_, '_, I, P, SPECULAR, ATTENUATION, BLINN>
{
    #[inline(always)]
    fn lanes(&mut self, row: &LaneRow, x: i32) {
        let d = self.depth_lanes(row.first);
        let mut mask: Mask = [0; LANES];
        for i in 0..LANES {
            mask[i] = if row.z[i] == d[i] { row.covered[i] } else { 0 };
        }
        self.visible(crate::simd::sign_bits(&mask), row.first, x, row.y);
    }

    #[inline(always)]
    fn span_lanes(&mut self, span: &Span, k: usize) {
        // [`span_lanes`]'s depths, operation for operation, on vectors: no row built.
        let (isa, first) = (self.isa, span.first + k);
        let splat = |v| F32x8::splat(isa, v);
        let z = splat(span.z_start) + (splat(k as f32) + F32x8::load(isa, &LANE_INDEX)) * splat(span.z_step);
        let covered = (1u32 << LANES.min(span.count - k)) - 1;
        let bits = z.eq(F32x8::load(isa, &self.depth_lanes(first))).bits() & covered;
        self.visible(bits, first, span.x + k as i32, span.y);
    }
}

impl<I: Isa, P: Pixel, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>
    VisibleLanes<'_, '_, I, P, SPECULAR, ATTENUATION, BLINN>
{
    /// The depths of the [`LANES`] pixels from index `first`, −∞ past the band's end.
    #[inline(always)]
    fn depth_lanes(&self, first: usize) -> [f32; LANES] {
        let depth = self.depth;
        // Fixed-size where the band has whole lanes (a copy of fewer calls `memmove`).
        match depth.get(first..first + LANES) {
            Some(d) => d.try_into().unwrap(),
            None => {
                let mut d = [f32::NEG_INFINITY; LANES];
                d[..depth.len() - first].copy_from_slice(&depth[first..]);
                d
            }
        }
    }

    /// Queues the lanes of `bits` (those where the triangle is what the first pass kept) of
    /// the [`LANES`] pixels from index `first` (column `x`, row `y`) that lie in its
    /// per-pixel regions, and shades the queue's first [`LANES`] when it has them.
    #[inline(always)]
    fn visible(&mut self, mut bits: u32, first: usize, x: i32, y: i32) {
        let (isa, t) = (self.isa, self.t);
        if bits == 0 {
            return;
        }
        let w = weights_wide(isa, t, x, y);
        if self.partial {
            bits &= crate::simd::sign_bits(&regions_lanes(t.regions, &w.map(F32x8::to_array)));
            if bits == 0 {
                return;
            }
        }
        // The kept lanes go after the queue's, in registers: rotated up by its length, the
        // queue's own lanes blended in below, and the ones past lane 7 starting the next
        // queue. No branch on the mask, nothing stored.
        let Pending { weights, index, len } = self.pending;
        let indices: [f32; LANES] = std::array::from_fn(|i| f32::from_bits(first as u32 + i as u32));
        let moved = |v: F32x8<I>| v.kept_at(bits, len);
        let (new_weights, new_index) = (w.map(moved), moved(F32x8::load(isa, &indices)));
        let queued = F32x8::load(isa, &LANE_INDEX).lt(F32x8::splat(isa, len as f32));
        let joined = |old: F32x8<I>, new: F32x8<I>| queued.select(old, new);
        let full_weights = [0, 1, 2].map(|k| joined(weights[k], new_weights[k]));
        let full_index = joined(index, new_index);
        let len = len + bits.count_ones() as usize;
        if len >= LANES {
            self.shade_pending(full_weights, full_index, LANES);
            self.pending = Pending { weights: new_weights, index: new_index, len: len - LANES };
        } else {
            self.pending = Pending { weights: full_weights, index: full_index, len };
        }
    }
}

/// Per lane, whether its point (weights `w`, in the triangle's set-up order) lies in one of
/// `regions` ([`PerPixelRegions::index_at`]): all bits set where it does.
#[inline(always)]
fn regions_lanes(regions: PerPixelRegions, w: &[Lanes; 3]) -> Mask {
    let bits = regions.bits();
    let (low, high) = (bits as u32, (bits >> 32) as u32);
    let mut out = [0; LANES];
    for i in 0..LANES {
        let index = PerPixelRegions::index_at(w[1][i], w[2][i]);
        let word = if index < 32 { low } else { high };
        out[i] = 0u32.wrapping_sub((word >> (index & 31)) & 1);
    }
    out
}

/// Each lane's index as a float.
const LANE_INDEX: Lanes = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];

/// Depth test "less" of a [`LaneRow`]'s covered lanes, in place; `mask` says which passed.
#[inline(always)]
fn depth_test_row(row: &LaneRow, depth: &mut [f32; LANES], mask: &mut Mask) {
    *mask = crate::simd::depth_test_less(&row.z, &row.covered, depth);
}

/// A shading kernel: one instantiation of the band shader.
/// The arguments: inputs, the band's first row, the width, the columns any triangle reaches,
/// the band's visibility buffer, its wireframe edges (empty unless wireframe: which edge of
/// its triangle each pixel belongs to) and its pixels.
pub type Kernel<P> = fn(&ShadeInputs, i32, usize, (usize, usize), &[u32], &[u8], &mut [P]);

crate::with_avx2! {
    /// Shades one band (see [`Kernel`]), with AVX2 where the CPU has it.
    #[inline(never)]
    pub fn shade_band[
        P: Pixel,
        const MODEL: u8,
        const TEXTURE: bool,
        const SPECULAR: bool,
        const ATTENUATION: bool,
        const BLINN: bool,
    ][P, MODEL, TEXTURE, SPECULAR, ATTENUATION, BLINN](
        inputs: &ShadeInputs,
        band_start: i32,
        width: usize,
        columns: (usize, usize),
        ids: &[u32],
        edges: &[u8],
        pixels: &mut [P],
    ) => shade_band_body(isa)
}

/// The Phong pass in f64 ([`Precision::F64`]): per covered pixel, the weights and the
/// attributes in f64, then [`LightSet::shade`] on `DVec3`. Scalar: it is the accuracy
/// reference of the trade-off study, not a fast path.
pub fn shade_band_f64<P: Pixel>(
    inputs: &ShadeInputs,
    band_start: i32,
    width: usize,
    columns: (usize, usize),
    ids: &[u32],
    edges: &[u8],
    pixels: &mut [P],
) {
    let background = P::from_linear(inputs.background, inputs.srgb);
    // Outside `columns` the ids are not this band's (rasterization neither clears nor writes
    // them there): those pixels are background, unread.
    let (first, last) = (columns.0.min(width), columns.1.min(width));
    for (row, (ids, pixels)) in ids.chunks_exact(width).zip(pixels.chunks_exact_mut(width)).enumerate() {
        let y = band_start + row as i32;
        for (x, (&id, pixel)) in ids.iter().zip(pixels.iter_mut()).enumerate() {
            if id == u32::MAX || x < first || x >= last {
                *pixel = background;
                continue;
            }
            let t = &inputs.triangles[id as usize];
            let corners = inputs.attributes.of(id, inputs.attributes.window);
            let (px, py) = match edges.get(row * width + x) {
                // Wireframe: on the edge, as the f32 kernels (in f32 there too).
                Some(&edge) => {
                    let (px, py) = t.edge_point(edge, x as i32, y);
                    (px as f64, py as f64)
                }
                None => (x as f64 + 0.5, y as f64 + 0.5),
            };
            let (dx, dy) = (px - t.origin[0] as f64, py - t.origin[1] as f64);
            let l = [0, 1, 2]
                .map(|k| t.weight_a[k] as f64 * dx + t.weight_b[k] as f64 * dy + t.weight_c[k] as f64);
            let p = [0, 1, 2].map(|k| l[k] * t.inv_w[k] as f64);
            let s = 1.0 / (p[0] + p[1] + p[2]);
            let w = p.map(|p| p * s);
            let mix = |at: usize| {
                let a = |k: usize| corners.vec3(k, at).as_dvec3();
                a(0) * w[0] + a(1) * w[1] + a(2) * w[2]
            };
            let (o, part) = inputs.parts[t.part as usize];
            let part = &inputs.scene.objects[o as usize].parts[part as usize];
            let frame = &inputs.frames[o as usize];
            let mut lit = if inputs.mixed && !t.per_pixel {
                mix(layout::COLOR).as_vec3().min(Vec3::splat(f32::MAX))
            } else {
                frame
                    .lights64
                    .shade(
                        Terms::of(&inputs.summary, inputs.specular),
                        &model::lit_material(part).convert(),
                        SurfacePoint::new(mix(layout::POSITION), mix(layout::NORMAL), mix(layout::COLOR)),
                        frame.view64,
                    )
                    .as_vec3()
                    .min(Vec3::splat(f32::MAX))
            };
            if let Some(texture) = &part.texture {
                let uv = |k: usize| corners.vec2(k, layout::UV).as_dvec2();
                let uv = uv(0) * w[0] + uv(1) * w[1] + uv(2) * w[2];
                let trilinear = inputs.scene.texture_filter == TextureFilter::Trilinear;
                lit *= sample_texture(texture, trilinear, (t, &corners), uv.as_vec2(), x as i32, y);
            }
            if !model::folds_emission(part) {
                let uv = |k: usize| corners.vec2(k, layout::UV).as_dvec2();
                let uv = (uv(0) * w[0] + uv(1) * w[1] + uv(2) * w[2]).as_vec2();
                let trilinear = inputs.scene.texture_filter == TextureFilter::Trilinear;
                let glow = part.emission_texture.as_ref().map_or(Vec3::ONE, |glow| {
                    sample_texture(glow, trilinear, (t, &corners), uv, x as i32, y)
                });
                lit = (lit + part.material.emission * glow).min(Vec3::splat(f32::MAX));
            }
            *pixel = P::from_linear(lit, inputs.srgb);
        }
    }
}
