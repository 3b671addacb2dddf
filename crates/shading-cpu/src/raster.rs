//! Triangle setup and rasterization into a visibility buffer (depth + triangle id).
//!
//! Vertices snap to 24.8 fixed point; edge functions are exact `i64`s evaluated at pixel
//! centres `(x + 0.5, y + 0.5)` (row 0 at the top). The top-left fill rule decides pixels
//! exactly on an edge, so triangles sharing an edge never both cover a pixel and never
//! leave a gap. Depth test "less".

use glam::Vec3;

use crate::clip::MAX_ATTRIBUTES;
use crate::line::line_pixels;

/// Sub-pixel precision: 8 bits (1/256 pixel), as GPUs commonly use.
pub const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;

/// A vertex after the perspective divide and viewport transform.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenVertex {
    /// Column in pixels (0 at the left edge).
    pub x: f32,
    /// Row in pixels (0 at the top edge).
    pub y: f32,
    /// Depth in `[0, 1]`.
    pub z: f32,
    /// `1 / w`, for perspective-correct interpolation.
    pub inv_w: f32,
    /// Attributes (not divided by `w`).
    pub attributes: [f32; MAX_ATTRIBUTES],
}

/// A set-up triangle: edge functions, bounding box, and what shading needs.
#[derive(Clone, Copy, Debug, Default)]
pub struct Triangle {
    /// `E_k(X, Y) = a_k·X + b_k·Y + c_k` in fixed point; `E_k` is the edge opposite vertex `k`,
    /// so `λ_k = E_k / area`. `c_k` includes the fill-rule bias.
    pub edge_a: [i64; 3],
    /// See `edge_a`.
    pub edge_b: [i64; 3],
    /// See `edge_a`.
    pub edge_c: [i64; 3],
    /// `1 / area` (twice the area, in fixed-point units²).
    pub inv_area: f32,
    /// Interpolation planes from the unsnapped vertices: `λ_k = a_k·dx + b_k·dy + c_k`
    /// with `(dx, dy)` the pixel centre minus vertex 0 (`origin`), in pixels. Coverage uses the
    /// snapped edges (watertight); the weights use the exact positions (accurate).
    pub weight_a: [f32; 3],
    /// See `weight_a`.
    pub weight_b: [f32; 3],
    /// See `weight_a`.
    pub weight_c: [f32; 3],
    /// Vertex 0's unsnapped screen position.
    pub origin: [f32; 2],
    /// Depth at the three vertices.
    pub depth: [f32; 3],
    /// `1 / w` at the three vertices.
    pub inv_w: [f32; 3],
    /// Per-vertex attributes.
    pub attributes: [[f32; MAX_ATTRIBUTES]; 3],
    /// The unsnapped screen positions of the three vertices (wireframe), in this triangle's
    /// vertex order (see `swapped`).
    pub screen: [[f32; 2]; 3],
    /// Whether setup swapped vertices 1 and 2 to make the triangle clockwise on screen: the
    /// submitted order is then 0, 2, 1.
    pub swapped: bool,
    /// Which edges wireframe draws, by bit: 1 for vertex 0 → 1, 2 for 1 → 2, 4 for 2 → 0 of
    /// the submitted order (an edge made by clipping a triangle into a fan is not drawn).
    pub edges: u8,
    /// Pixel bounding box: columns `x0..x1`, rows `y0..y1`, clamped to the viewport.
    pub x0: i32,
    /// See `x0`.
    pub y0: i32,
    /// See `x0`.
    pub x1: i32,
    /// See `x0`.
    pub y1: i32,
    /// Index of the part (material, texture) the triangle belongs to.
    pub part: u32,
    /// The lit color of a flat-shaded triangle.
    pub flat_color: Vec3,
}

/// Which faces [`setup`] drops.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CullFace {
    /// None.
    #[default]
    None,
    /// Back faces (clockwise in normalized device coordinates).
    Back,
    /// Front faces (counter-clockwise): the back faces of a mirrored object.
    Front,
}

/// Sets up a triangle for a `width × height` viewport. Returns `None` for a triangle with
/// no area, one covering no pixel centre's bounding box, or a face that `cull` drops.
/// Front faces are counter-clockwise in normalized device coordinates, as in OpenGL.
pub fn setup(mut v: [ScreenVertex; 3], width: u32, height: u32, cull: CullFace) -> Option<Triangle> {
    let fixed = |c: f32| -> i64 { (c * ONE as f32).round() as i64 };
    let mut x = [fixed(v[0].x), fixed(v[1].x), fixed(v[2].x)];
    let mut y = [fixed(v[0].y), fixed(v[1].y), fixed(v[2].y)];
    // Twice the signed area with y pointing down: negative for counter-clockwise in NDC.
    let area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if area == 0 {
        return None;
    }
    if area > 0 && cull == CullFace::Back {
        return None;
    }
    let swapped = area < 0;
    if swapped {
        if cull == CullFace::Front {
            return None;
        }
        v.swap(1, 2);
        x.swap(1, 2);
        y.swap(1, 2);
    }
    let area = area.abs();
    let (min_x, max_x) = (x[0].min(x[1]).min(x[2]), x[0].max(x[1]).max(x[2]));
    let (min_y, max_y) = (y[0].min(y[1]).min(y[2]), y[0].max(y[1]).max(y[2]));
    // Pixel x is a candidate when its centre x·256 + 128 lies in [min_x, max_x].
    let first = |min: i64| ((min - HALF + ONE - 1).div_euclid(ONE)) as i32;
    let last = |max: i64| ((max - HALF).div_euclid(ONE)) as i32 + 1;
    let x0 = first(min_x).max(0);
    let x1 = last(max_x).min(width as i32);
    let y0 = first(min_y).max(0);
    let y1 = last(max_y).min(height as i32);
    if x0 >= x1 || y0 >= y1 {
        return None;
    }
    let mut t = Triangle {
        inv_area: 1.0 / area as f32,
        x0,
        x1,
        y0,
        y1,
        screen: v.map(|v| [v.x, v.y]),
        swapped,
        edges: 7,
        ..Triangle::default()
    };
    // Interpolation planes in f64 from the unsnapped positions, relative to vertex 0; where
    // the unsnapped triangle is (nearly) degenerate or flipped, the snapped one is used.
    let exact = |k: usize| (v[k].x as f64, v[k].y as f64);
    let snapped = |k: usize| (x[k] as f64 / ONE as f64, y[k] as f64 / ONE as f64);
    let planes = |p: &dyn Fn(usize) -> (f64, f64)| {
        let (ox, oy) = p(0);
        let q = [0, 1, 2].map(|k| (p(k).0 - ox, p(k).1 - oy));
        let area = (q[1].0 - q[0].0) * (q[2].1 - q[0].1) - (q[1].1 - q[0].1) * (q[2].0 - q[0].0);
        (area, q, (ox, oy))
    };
    let (mut exact_area, mut q, mut origin) = planes(&exact);
    if !(exact_area > 1e-9 * (area as f64 / (ONE * ONE) as f64).max(1e-12)) {
        (exact_area, q, origin) = planes(&snapped);
    }
    t.origin = [origin.0 as f32, origin.1 as f32];
    for k in 0..3 {
        // Edge opposite vertex k runs from vertex i to vertex j.
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
        // E(P) = dx·(Py − y_i) − dy·(Px − x_i), positive inside.
        let a = -dy;
        let b = dx;
        let c = dy * x[i] - dx * y[i];
        // Top edge: horizontal with the inside below (dx > 0); left edge: going up (dy < 0).
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        t.edge_a[k] = a;
        t.edge_b[k] = b;
        t.edge_c[k] = if top_left { c } else { c - 1 };
        let (qi, qj) = (q[i], q[j]);
        // λ_k(d) = ((qj − qi) × (d − qi)) / area, with d relative to vertex 0.
        let (ex, ey) = (qj.0 - qi.0, qj.1 - qi.1);
        t.weight_a[k] = (-ey / exact_area) as f32;
        t.weight_b[k] = (ex / exact_area) as f32;
        t.weight_c[k] = ((ey * qi.0 - ex * qi.1) / exact_area) as f32;
        t.depth[k] = v[k].z;
        t.inv_w[k] = v[k].inv_w;
        t.attributes[k] = v[k].attributes;
    }
    Some(t)
}

/// One row's covered pixels of a triangle: columns `x..x + count` of row `y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// The row.
    pub y: i32,
    /// The first column.
    pub x: i32,
    /// Index of the first pixel in the band's buffers.
    pub first: usize,
    /// Number of pixels.
    pub count: usize,
    /// Depth at the first pixel's centre.
    pub z_start: f32,
    /// Depth step per pixel: pixel `k` of the span has depth `z_start + k·z_step`.
    pub z_step: f32,
}

/// The iterator of [`Triangle::spans`].
pub struct Spans<'a> {
    triangle: &'a Triangle,
    y: i32,
    y_end: i32,
    band_start: i32,
    width: usize,
    dz: [f64; 2],
    step: [i64; 3],
    z_step: f32,
}

impl Iterator for Spans<'_> {
    type Item = Span;

    #[inline(always)]
    fn next(&mut self) -> Option<Span> {
        let t = self.triangle;
        while self.y < self.y_end {
            let y = self.y;
            self.y += 1;
            let e = t.edges_at(t.x0, y);
            // The covered span of this row, solved from the three edge functions: pixel
            // x0 + i is inside edge k when e_k + i·step_k ≥ 0.
            let (mut low, mut high) = (0i64, (t.x1 - t.x0) as i64);
            for k in 0..3 {
                let (ek, sk) = (e[k], self.step[k]);
                if sk > 0 {
                    if ek < 0 {
                        low = low.max((-ek + sk - 1) / sk);
                    }
                } else if sk < 0 {
                    if ek < 0 {
                        high = 0;
                    } else {
                        high = high.min(ek / -sk + 1);
                    }
                } else if ek < 0 {
                    high = 0;
                }
            }
            if low >= high {
                continue;
            }
            let (e1, e2) = (e[1] + low * self.step[1], e[2] + low * self.step[2]);
            let z_start = (t.depth[0] as f64 + e1 as f64 * self.dz[0] + e2 as f64 * self.dz[1]) as f32;
            let x = t.x0 + low as i32;
            let row = (y - self.band_start) as usize * self.width;
            return Some(Span {
                y,
                x,
                first: row + x as usize,
                count: (high - low) as usize,
                z_start,
                z_step: self.z_step,
            });
        }
        None
    }
}

/// Depth test "less" along one span: pixel `k` has depth `z_start + k·z_step`. Written
/// without branches (a select per pixel) so that it vectorizes.
#[inline(always)]
fn depth_test_span_body(id: u32, z_start: f32, z_step: f32, depth: &mut [f32], ids: &mut [u32]) {
    for (k, (d, i)) in depth.iter_mut().zip(ids.iter_mut()).enumerate() {
        // Through i32, whose conversion to f32 vectorizes (usize's does not); exact, as
        // spans are far shorter than 2²⁴.
        let z = z_start + k as i32 as f32 * z_step;
        let nearer = z < *d;
        *d = if nearer { z } else { *d };
        *i = if nearer { id } else { *i };
    }
}

crate::with_avx2! {
    /// [`depth_test_span_body`], with AVX2 where the CPU has it.
    #[inline]
    fn depth_test_span[][](id: u32, z_start: f32, z_step: f32, depth: &mut [f32], ids: &mut [u32]) => depth_test_span_body
}

impl Triangle {
    /// The edge functions at pixel `(x, y)`'s centre.
    #[inline(always)]
    pub fn edges_at(&self, x: i32, y: i32) -> [i64; 3] {
        let px = x as i64 * ONE + HALF;
        let py = y as i64 * ONE + HALF;
        [0, 1, 2].map(|k| self.edge_a[k] * px + self.edge_b[k] * py + self.edge_c[k])
    }

    /// Perspective-correct barycentric weights at pixel `(x, y)`'s centre (they sum to 1),
    /// from the unsnapped vertex positions.
    #[inline(always)]
    pub fn weights_at(&self, x: i32, y: i32) -> [f32; 3] {
        self.weights_at_point(x as f32 + 0.5, y as f32 + 0.5)
    }

    /// Perspective-correct barycentric weights at the screen point `(px, py)`.
    #[inline(always)]
    pub fn weights_at_point(&self, px: f32, py: f32) -> [f32; 3] {
        let dx = px - self.origin[0];
        let dy = py - self.origin[1];
        let l = [0, 1, 2].map(|k| self.weight_a[k] * dx + self.weight_b[k] * dy + self.weight_c[k]);
        let p = [l[0] * self.inv_w[0], l[1] * self.inv_w[1], l[2] * self.inv_w[2]];
        let s = 1.0 / (p[0] + p[1] + p[2]);
        [p[0] * s, p[1] * s, p[2] * s]
    }

    /// The point of wireframe edge `edge` (0 for vertex 0 → 1 of the submitted order, 1 for
    /// 1 → 2, 2 for 2 → 0) at pixel `(x, y)`'s centre's major coordinate: where OpenGL
    /// evaluates a line's fragment, attributes varying along the line only.
    #[inline]
    pub fn edge_point(&self, edge: u8, x: i32, y: i32) -> (f32, f32) {
        let order = if self.swapped { [0, 2, 1] } else { [0, 1, 2] };
        let (a, b) = (self.screen[order[edge as usize % 3]], self.screen[order[(edge as usize + 1) % 3]]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let point = if dx.abs() >= dy.abs() {
            (cx, a[1] + (cx - a[0]) / dx * dy)
        } else {
            (a[0] + (cy - a[1]) / dy * dx, cy)
        };
        if point.0.is_finite() && point.1.is_finite() {
            point
        } else {
            (cx, cy)
        }
    }

    /// Weights at [`Triangle::edge_point`].
    #[inline]
    pub fn weights_on_edge(&self, edge: u8, x: i32, y: i32) -> [f32; 3] {
        let (px, py) = self.edge_point(edge, x, y);
        self.weights_at_point(px, py)
    }

    /// Rasterizes rows `band_start..band_end` into `depth` and `ids` (the band's rows,
    /// `width` pixels each), writing `id` where the triangle is nearer ("less").
    pub fn rasterize(
        &self,
        id: u32,
        band_start: i32,
        band_end: i32,
        width: usize,
        depth: &mut [f32],
        ids: &mut [u32],
    ) {
        for span in self.spans(band_start, band_end, width) {
            let range = span.first..span.first + span.count;
            depth_test_span(id, span.z_start, span.z_step, &mut depth[range.clone()], &mut ids[range]);
        }
    }

    /// The covered span of each row of `band_start..band_end` that has one (row-major
    /// indices into the band's `width`-pixel rows).
    #[inline(always)]
    pub fn spans(&self, band_start: i32, band_end: i32, width: usize) -> Spans<'_> {
        // Depth is affine in screen space: z = z0 + λ1 (z1 − z0) + λ2 (z2 − z0).
        let dz1 = (self.depth[1] - self.depth[0]) * self.inv_area;
        let dz2 = (self.depth[2] - self.depth[0]) * self.inv_area;
        let step = [self.edge_a[0] * ONE, self.edge_a[1] * ONE, self.edge_a[2] * ONE];
        Spans {
            triangle: self,
            y: self.y0.max(band_start),
            y_end: self.y1.min(band_end),
            band_start,
            width,
            dz: [dz1 as f64, dz2 as f64],
            step,
            z_step: (step[1] as f64 * dz1 as f64 + step[2] as f64 * dz2 as f64) as f32,
        }
    }

    /// Wireframe: the triangle's edges as OpenGL's one-pixel lines ([`line_pixels`]), in
    /// submitted order (0 → 1, 1 → 2, 2 → 0), depth interpolated along each, "less"; `edges`
    /// gets the edge of each pixel drawn (see [`Triangle::weights_on_edge`]).
    #[allow(clippy::too_many_arguments)]
    pub fn rasterize_edges(
        &self,
        id: u32,
        band_start: i32,
        band_end: i32,
        width: usize,
        depth: &mut [f32],
        ids: &mut [u32],
        edges: &mut [u8],
    ) {
        // Submitted vertex k is stored at `order[k]`.
        let order = if self.swapped { [0, 2, 1] } else { [0, 1, 2] };
        for edge in 0..3 {
            if self.edges & (1 << edge) == 0 {
                continue;
            }
            let (i, j) = (order[edge], order[(edge + 1) % 3]);
            let point = |k: usize| [self.screen[k][0] as f64, self.screen[k][1] as f64];
            let (a, b) = (point(i), point(j));
            // Depth along the edge from its lower end, so that the two triangles sharing an
            // edge (drawing it in opposite directions) get the same depth bit for bit and the
            // first one drawn keeps the pixel, as in OpenGL.
            let major = ((b[0] - a[0]).abs() < (b[1] - a[1]).abs()) as usize;
            let (low, high) =
                if (a[major], a[1 - major]) <= (b[major], b[1 - major]) { (i, j) } else { (j, i) };
            let (from, to) = (self.screen[low][major] as f64, self.screen[high][major] as f64);
            let (z_low, z_high) = (self.depth[low], self.depth[high]);
            line_pixels(a, b, width as i32, band_start..band_end, |x, y, _| {
                let centre = [x, y][major] as f64 + 0.5;
                let z = z_low + (z_high - z_low) * ((centre - from) / (to - from)) as f32;
                let index = (y - band_start) as usize * width + x as usize;
                if z < depth[index] {
                    depth[index] = z;
                    ids[index] = id;
                    edges[index] = edge as u8;
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_memory_budget_counts_a_triangle_as_it_is() {
        // scene::TRIANGLE_BYTES counts the set-up triangle twice (the chunk's list and the
        // frame's) plus its vertices and bins: it must grow with the struct.
        let triangle = std::mem::size_of::<Triangle>() as u64;
        assert!(2 * triangle + 64 <= scene::TRIANGLE_BYTES, "{triangle} bytes a triangle");
    }

    fn vertex(x: f32, y: f32) -> ScreenVertex {
        ScreenVertex { x, y, z: 0.5, inv_w: 1.0, ..ScreenVertex::default() }
    }

    /// Coverage count per pixel of a list of triangles.
    fn coverage(triangles: &[[ScreenVertex; 3]], width: u32, height: u32) -> Vec<u32> {
        let mut count = vec![0u32; (width * height) as usize];
        for tri in triangles {
            if let Some(t) = setup(*tri, width, height, CullFace::None) {
                let mut depth = vec![1.0; count.len()];
                let mut ids = vec![u32::MAX; count.len()];
                t.rasterize(0, 0, height as i32, width as usize, &mut depth, &mut ids);
                for (c, id) in count.iter_mut().zip(&ids) {
                    *c += (*id == 0) as u32;
                }
            }
        }
        count
    }

    #[test]
    fn shared_edges_cover_each_pixel_exactly_once() {
        // A fan of triangles around a centre, with edges through pixel centres (the hard
        // case for a fill rule): horizontal, vertical and diagonal edges in both directions.
        let centre = vertex(8.5, 8.5);
        let ring = [
            (2.5, 2.5),
            (8.5, 1.5),
            (14.5, 2.5),
            (15.5, 8.5),
            (14.5, 14.5),
            (8.5, 15.5),
            (2.5, 14.5),
            (1.5, 8.5),
        ];
        let mut fan = Vec::new();
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            fan.push([centre, vertex(a.0, a.1), vertex(b.0, b.1)]);
        }
        let count = coverage(&fan, 17, 17);
        assert!(count.iter().all(|&c| c <= 1), "a pixel was covered twice");
        // Every pixel strictly inside the octagon is covered once: its centre (8, 8) and
        // neighbours, and the whole row through the centre between the extreme vertices.
        for x in 2..15 {
            assert_eq!(count[8 * 17 + x], 1, "gap at ({x}, 8)");
            assert_eq!(count[x * 17 + 8], 1, "gap at (8, {x})");
        }
        // The same fan wound the other way covers the same pixels.
        let reversed: Vec<_> = fan.iter().map(|t| [t[0], t[2], t[1]]).collect();
        assert_eq!(coverage(&reversed, 17, 17), count);
    }

    #[test]
    fn a_grid_of_quads_tiles_without_gaps_or_overlaps() {
        // Quads split along alternating diagonals, corners off the pixel grid: every pixel
        // of the 32×32 area is covered exactly once.
        let mut triangles = Vec::new();
        let coords = [0.0, 3.3, 7.5, 8.0, 12.75, 16.1, 21.5, 24.0, 29.9, 32.0];
        for j in 0..coords.len() - 1 {
            for i in 0..coords.len() - 1 {
                let (a, b) = (vertex(coords[i], coords[j]), vertex(coords[i + 1], coords[j]));
                let (c, d) = (vertex(coords[i], coords[j + 1]), vertex(coords[i + 1], coords[j + 1]));
                if (i + j) % 2 == 0 {
                    triangles.push([a, b, d]);
                    triangles.push([a, d, c]);
                } else {
                    triangles.push([a, b, c]);
                    triangles.push([b, d, c]);
                }
            }
        }
        let count = coverage(&triangles, 32, 32);
        assert!(count.iter().all(|&c| c == 1), "{:?}", count.iter().enumerate().find(|(_, &c)| c != 1));
    }

    #[test]
    fn pixel_centres_on_an_edge_follow_the_top_left_rule() {
        // Square [2, 6]² split in two: pixel centres on x = 2.5... never exactly on edges
        // here, so use edges through centres: a triangle with a top edge at y = 2.5.
        let t = setup([vertex(1.5, 2.5), vertex(5.5, 2.5), vertex(1.5, 6.5)], 8, 8, CullFace::None).unwrap();
        let mut depth = vec![1.0; 64];
        let mut ids = vec![u32::MAX; 64];
        t.rasterize(7, 0, 8, 8, &mut depth, &mut ids);
        // Top edge y = 2.5 (centres of row 2) is included; left edge x = 1.5 (column 1) too.
        assert_eq!(ids[2 * 8 + 1], 7);
        assert_eq!(ids[2 * 8 + 4], 7);
        // The hypotenuse passes through centres (5.5, 2.5), (1.5, 6.5): a right edge, excluded.
        assert_eq!(ids[2 * 8 + 5], u32::MAX);
        assert_eq!(ids[6 * 8 + 1], u32::MAX);
    }

    #[test]
    fn depth_test_is_less() {
        let mut near = [vertex(0.0, 0.0), vertex(4.0, 0.0), vertex(0.0, 4.0)];
        for v in &mut near {
            v.z = 0.25;
        }
        let t = setup(near, 4, 4, CullFace::None).unwrap();
        let mut depth = vec![1.0; 16];
        let mut ids = vec![u32::MAX; 16];
        t.rasterize(1, 0, 4, 4, &mut depth, &mut ids);
        t.rasterize(2, 0, 4, 4, &mut depth, &mut ids); // equal depth: not less
        assert_eq!(ids[0], 1);
        assert_eq!(depth[0], 0.25);
    }

    #[test]
    fn back_faces_are_culled_on_request() {
        // Clockwise on screen (y down) = counter-clockwise in NDC = front.
        let front = [vertex(0.0, 0.0), vertex(0.0, 4.0), vertex(4.0, 0.0)];
        let back = [front[0], front[2], front[1]];
        assert!(setup(front, 8, 8, CullFace::Back).is_some());
        assert!(setup(back, 8, 8, CullFace::Back).is_none());
        assert!(setup(back, 8, 8, CullFace::None).is_some());
        assert!(setup(front, 8, 8, CullFace::Front).is_none());
        assert!(setup(back, 8, 8, CullFace::Front).is_some());
    }
}
