//! egui's meshes rasterized on the CPU into a window's pixels (softbuffer's `0RGB` words): the
//! panel without a GPU round trip, where the only adapter is a CPU-emulated one or none.
//!
//! egui gives triangles with per-vertex colours (sRGB, premultiplied alpha) and texture
//! coordinates into its textures (the font atlas, images); a pixel is covered by a triangle
//! under the top-left rule (so the two triangles of a quad never both blend a pixel), its
//! colour is the interpolated vertex colour times the bilinear texel, blended "over" in the
//! gamma space egui paints in (as egui-wgpu does into a non-sRGB surface).

use std::collections::HashMap;

use egui::epaint::textures::TexturesDelta;
use egui::epaint::{ClippedPrimitive, ImageData, Primitive, TextureId};

/// One of egui's textures: premultiplied RGBA texels.
struct Texture {
    width: usize,
    height: usize,
    texels: Vec<[u8; 4]>,
}

impl Texture {
    /// The texel at `(u, v)` (normalized), bilinear, clamped at the edges.
    #[inline]
    fn sample(&self, u: f32, v: f32) -> [f32; 4] {
        let x = (u * self.width as f32 - 0.5).clamp(0.0, (self.width - 1) as f32);
        let y = (v * self.height as f32 - 0.5).clamp(0.0, (self.height - 1) as f32);
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let at = |x: usize, y: usize| self.texels[y * self.width + x];
        let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        let mut out = [0.0; 4];
        for k in 0..4 {
            let top = a[k] as f32 + (b[k] as f32 - a[k] as f32) * fx;
            let bottom = c[k] as f32 + (d[k] as f32 - c[k] as f32) * fx;
            out[k] = (top + (bottom - top) * fy) / 255.0;
        }
        out
    }
}

/// egui's textures and the rasterizer of its meshes.
#[derive(Default)]
pub(super) struct UiRasterizer {
    textures: HashMap<TextureId, Texture>,
}

/// A target: `width × height` `0RGB` words, row by row.
pub(super) struct Target<'a> {
    pub pixels: &'a mut [u32],
    pub width: usize,
    pub height: usize,
}

impl UiRasterizer {
    /// Applies egui's texture changes of a frame (before painting; `free` is applied after).
    pub fn update(&mut self, delta: &TexturesDelta) {
        for (id, delta) in delta.set.iter().flat_map(|(id, deltas)| deltas.iter().map(move |d| (id, d))) {
            let ImageData::Color(image) = &delta.image;
            let [width, height] = image.resolution();
            let texels = image.pixels().iter().map(|c| c.to_array()).collect::<Vec<_>>();
            match delta.pos {
                None => {
                    self.textures.insert(*id, Texture { width, height, texels });
                }
                Some([x, y]) => {
                    let Some(texture) = self.textures.get_mut(id) else { continue };
                    for row in 0..height.min(texture.height.saturating_sub(y)) {
                        let count = width.min(texture.width.saturating_sub(x));
                        let start = (y + row) * texture.width + x;
                        texture.texels[start..start + count]
                            .copy_from_slice(&texels[row * width..row * width + count]);
                    }
                }
            }
        }
    }

    /// Frees the textures egui let go of (after painting): the frame's changes are then done.
    pub fn free(&mut self, mut delta: TexturesDelta) {
        for id in &delta.free {
            self.textures.remove(id);
        }
        delta.clear();
    }

    /// Paints `primitives` (points, `pixels_per_point` to a pixel) over `target`.
    pub fn paint(&self, primitives: &[ClippedPrimitive], pixels_per_point: f32, target: &mut Target) {
        for primitive in primitives {
            let Primitive::Mesh(mesh) = &primitive.primitive else { continue };
            let Some(texture) = self.textures.get(&mesh.texture_id) else { continue };
            let clip = primitive.clip_rect;
            let clip = [
                (clip.min.x * pixels_per_point).round().max(0.0) as i32,
                (clip.min.y * pixels_per_point).round().max(0.0) as i32,
                ((clip.max.x * pixels_per_point).round() as i32).min(target.width as i32),
                ((clip.max.y * pixels_per_point).round() as i32).min(target.height as i32),
            ];
            if clip[0] >= clip[2] || clip[1] >= clip[3] {
                continue;
            }
            let corner = |i: u32| {
                mesh.vertices.get(i as usize).map(|v| Corner {
                    x: v.pos.x * pixels_per_point,
                    y: v.pos.y * pixels_per_point,
                    u: v.uv.x,
                    v: v.uv.y,
                    color: v.color.to_array().map(|c| c as f32 / 255.0),
                })
            };
            let triangles: Vec<[Corner; 3]> = mesh
                .indices
                .chunks_exact(3)
                .filter_map(|t| Some([corner(t[0])?, corner(t[1])?, corner(t[2])?]))
                .collect();
            let mut i = 0;
            while i < triangles.len() {
                // Most of egui's triangles come in pairs that make an axis-aligned rectangle
                // (fills, glyphs): those are filled as one rectangle, the same pixels.
                if let Some(rect) = triangles.get(i + 1).and_then(|next| Rect::of(&triangles[i], next)) {
                    rect.fill(texture, clip, target);
                    i += 2;
                    continue;
                }
                triangle(triangles[i], texture, clip, target);
                i += 1;
            }
        }
    }
}

/// A triangle's corner in pixels, with its texture coordinates and colour (0..1).
#[derive(Clone, Copy)]
struct Corner {
    x: f32,
    y: f32,
    u: f32,
    v: f32,
    color: [f32; 4],
}

/// An axis-aligned rectangle of one colour whose texture coordinates run along its sides.
struct Rect {
    /// Left, top, right, bottom, pixels.
    bounds: [f32; 4],
    /// Texture coordinates at the left, top, right and bottom.
    uv: [f32; 4],
    color: [f32; 4],
}

impl Rect {
    /// The rectangle two triangles make, where they do: six corners on four distinct
    /// positions at the corners of their bounding box, one colour, and texture coordinates
    /// that are a function of x (u) and y (v) alone.
    fn of(a: &[Corner; 3], b: &[Corner; 3]) -> Option<Rect> {
        let corners = a.iter().chain(b);
        let (mut x0, mut y0, mut x1, mut y1) =
            (f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY);
        for c in corners.clone() {
            (x0, y0, x1, y1) = (x0.min(c.x), y0.min(c.y), x1.max(c.x), y1.max(c.y));
        }
        if !(x1 > x0 && y1 > y0) {
            return None;
        }
        let color = a[0].color;
        let (mut u0, mut u1, mut v0, mut v1) = (None, None, None, None);
        for c in corners {
            if c.color != color || !(c.x == x0 || c.x == x1) || !(c.y == y0 || c.y == y1) {
                return None;
            }
            let (u, v) =
                (if c.x == x0 { &mut u0 } else { &mut u1 }, if c.y == y0 { &mut v0 } else { &mut v1 });
            if *u.get_or_insert(c.u) != c.u || *v.get_or_insert(c.v) != c.v {
                return None;
            }
        }
        // Two triangles of the rectangle, not one drawn twice: each covers half its area.
        let area = |t: &[Corner; 3]| {
            ((t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x)).abs()
        };
        let half = (x1 - x0) * (y1 - y0);
        if !((area(a) - half).abs() <= half * 1e-4 && (area(b) - half).abs() <= half * 1e-4) {
            return None;
        }
        Some(Rect { bounds: [x0, y0, x1, y1], uv: [u0?, v0?, u1?, v1?], color })
    }

    /// Fills the pixels whose centres lie in the rectangle (left and top edges in, right and
    /// bottom out: the triangles' top-left rule).
    fn fill(&self, texture: &Texture, clip: [i32; 4], target: &mut Target) {
        let [left, top, right, bottom] = self.bounds;
        let first = |edge: f32| (edge - 0.5).ceil() as i32;
        let (x0, x1) = (first(left).max(clip[0]), first(right).min(clip[2]));
        let (y0, y1) = (first(top).max(clip[1]), first(bottom).min(clip[3]));
        if x0 >= x1 || y0 >= y1 {
            return;
        }
        let [u0, v0, u1, v1] = self.uv;
        let solid = u0 == u1 && v0 == v1 && texture.sample(u0, v0) == [1.0; 4];
        let opaque = solid && self.color[3] >= 1.0;
        let packed = {
            let c = self.color.map(|c| (c * 255.0 + 0.5).clamp(0.0, 255.0) as u32);
            (c[0] << 16) | (c[1] << 8) | c[2]
        };
        let (du, dv) = ((u1 - u0) / (right - left), (v1 - v0) / (bottom - top));
        for y in y0..y1 {
            let row = &mut target.pixels[y as usize * target.width..][x0 as usize..x1 as usize];
            if opaque {
                row.fill(packed);
                continue;
            }
            let v = v0 + (y as f32 + 0.5 - top) * dv;
            for (i, pixel) in row.iter_mut().enumerate() {
                let source = if solid {
                    self.color
                } else {
                    let u = u0 + ((x0 + i as i32) as f32 + 0.5 - left) * du;
                    let texel = texture.sample(u, v);
                    [0, 1, 2, 3].map(|k| self.color[k] * texel[k])
                };
                *pixel = over(source, *pixel);
            }
        }
    }
}

/// Rasterizes one triangle into `target` within `clip` (`x0, y0, x1, y1`, pixels).
fn triangle(mut p: [Corner; 3], texture: &Texture, clip: [i32; 4], target: &mut Target) {
    // Twice the signed area, y down; made positive (clockwise on screen), as the 3D rasterizer.
    let mut area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    if area < 0.0 {
        p.swap(1, 2);
        area = -area;
    }
    let x0 = (p.iter().map(|c| c.x).fold(f32::INFINITY, f32::min).floor() as i32).max(clip[0]);
    let x1 = (p.iter().map(|c| c.x).fold(f32::NEG_INFINITY, f32::max).ceil() as i32).min(clip[2]);
    let y0 = (p.iter().map(|c| c.y).fold(f32::INFINITY, f32::min).floor() as i32).max(clip[1]);
    let y1 = (p.iter().map(|c| c.y).fold(f32::NEG_INFINITY, f32::max).ceil() as i32).min(clip[3]);
    if x0 >= x1 || y0 >= y1 {
        return;
    }
    // Edge k runs from corner k + 1 to corner k + 2: E_k(P) = dx·(Py − yi) − dy·(Px − xi) ≥ 0
    // inside; a pixel centre exactly on an edge belongs to its triangle only on a top or left
    // edge.
    let edges = [0, 1, 2].map(|k| {
        let (i, j) = (p[(k + 1) % 3], p[(k + 2) % 3]);
        let (dx, dy) = (j.x - i.x, j.y - i.y);
        let top_left = dy < 0.0 || (dy == 0.0 && dx > 0.0);
        (i.x, i.y, dx, dy, top_left)
    });
    let white = |c: &Corner| texture.sample(c.u, c.v) == [1.0; 4];
    // A solid fill (egui's shapes sample the atlas's white texel): one colour, no texture.
    let solid = p.iter().all(white) && p[0].color == p[1].color && p[1].color == p[2].color;
    let inverse_area = 1.0 / area;
    for y in y0..y1 {
        let py = y as f32 + 0.5;
        let row = &mut target.pixels[y as usize * target.width..(y as usize + 1) * target.width];
        for x in x0..x1 {
            let px = x as f32 + 0.5;
            let mut weights = [0.0f32; 3];
            let mut inside = true;
            for (k, &(xi, yi, dx, dy, top_left)) in edges.iter().enumerate() {
                let e = dx * (py - yi) - dy * (px - xi);
                inside &= e > 0.0 || (e == 0.0 && top_left);
                weights[k] = e * inverse_area;
            }
            if !inside {
                continue;
            }
            let source = if solid {
                p[0].color
            } else {
                let mix = |f: fn(&Corner) -> f32| {
                    weights[0] * f(&p[0]) + weights[1] * f(&p[1]) + weights[2] * f(&p[2])
                };
                let texel = texture.sample(mix(|c| c.u), mix(|c| c.v));
                let mut color = [0.0; 4];
                for (k, channel) in color.iter_mut().enumerate() {
                    let vertex =
                        weights[0] * p[0].color[k] + weights[1] * p[1].color[k] + weights[2] * p[2].color[k];
                    *channel = vertex * texel[k];
                }
                color
            };
            let pixel = &mut row[x as usize];
            *pixel = over(source, *pixel);
        }
    }
}

/// Premultiplied `source` over the `0RGB` word `destination`.
#[inline]
fn over(source: [f32; 4], destination: u32) -> u32 {
    let keep = 1.0 - source[3];
    let channel = |shift: u32, k: usize| {
        let d = ((destination >> shift) & 0xff) as f32 / 255.0;
        (((source[k] + d * keep) * 255.0 + 0.5).clamp(0.0, 255.0) as u32) << shift
    };
    channel(16, 0) | channel(8, 1) | channel(0, 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A white 1×1 texture (egui's solid fills sample such a texel) and a red square of two
    /// triangles, half transparent: every covered pixel blended once, none twice.
    #[test]
    fn a_quad_blends_each_pixel_once() {
        let mut raster = UiRasterizer::default();
        let image = egui::ColorImage::new([1, 1], vec![egui::Color32::WHITE]);
        let mut delta = TexturesDelta::default();
        delta.set.insert(
            TextureId::default(),
            [egui::epaint::ImageDelta::full(image, egui::TextureOptions::LINEAR)].into_iter().collect(),
        );
        raster.update(&delta);
        raster.free(delta);
        let mut mesh = egui::Mesh::default();
        let half_red = egui::Color32::from_rgba_premultiplied(128, 0, 0, 128);
        mesh.add_colored_rect(egui::Rect::from_min_max(egui::pos2(2.0, 2.0), egui::pos2(6.0, 6.0)), half_red);
        let primitive =
            ClippedPrimitive { clip_rect: egui::Rect::EVERYTHING, primitive: Primitive::Mesh(mesh) };
        let mut pixels = vec![0u32; 8 * 8];
        raster.paint(&[primitive], 1.0, &mut Target { pixels: &mut pixels, width: 8, height: 8 });
        for y in 0..8 {
            for x in 0..8 {
                let expected = if (2..6).contains(&x) && (2..6).contains(&y) { 128 << 16 } else { 0 };
                assert_eq!(pixels[y * 8 + x], expected, "({x}, {y})");
            }
        }
    }

    /// The rectangle path paints what its two triangles paint, pixel for pixel (a textured
    /// quad at a fractional position, as a glyph).
    #[test]
    fn rectangles_paint_what_their_triangles_paint() {
        let texels: Vec<[u8; 4]> = (0..16).map(|i| [i as u8 * 16, 255 - i as u8 * 16, 90, 200]).collect();
        let texture = Texture { width: 4, height: 4, texels };
        let corner = |x: f32, y: f32, u: f32, v: f32| Corner { x, y, u, v, color: [0.9, 0.8, 0.7, 1.0] };
        let (a, b, c, d) = (
            corner(1.3, 2.6, 0.0, 0.0),
            corner(9.7, 2.6, 1.0, 0.0),
            corner(9.7, 8.2, 1.0, 1.0),
            corner(1.3, 8.2, 0.0, 1.0),
        );
        let (first, second) = ([a, b, c], [a, c, d]);
        let clip = [0, 0, 12, 12];
        let mut by_triangles = vec![0x00102030u32; 144];
        let mut by_rect = by_triangles.clone();
        triangle(first, &texture, clip, &mut Target { pixels: &mut by_triangles, width: 12, height: 12 });
        triangle(second, &texture, clip, &mut Target { pixels: &mut by_triangles, width: 12, height: 12 });
        let rect = Rect::of(&first, &second).expect("a rectangle");
        rect.fill(&texture, clip, &mut Target { pixels: &mut by_rect, width: 12, height: 12 });
        for (i, (p, q)) in by_triangles.iter().zip(&by_rect).enumerate() {
            let close = (0..3).all(|k| ((p >> (8 * k)) & 0xff).abs_diff((q >> (8 * k)) & 0xff) <= 1);
            assert!(close, "pixel {i}: {p:06x} vs {q:06x}");
        }
        assert_ne!(by_rect, vec![0x00102030u32; 144]);
    }
}
