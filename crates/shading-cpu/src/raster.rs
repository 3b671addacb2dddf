//! Triangle setup and rasterization into a visibility buffer (depth + triangle id).
//!
//! Vertices snap to 24.8 fixed point; edge functions are exact `i64`s evaluated at pixel
//! centres `(x + 0.5, y + 0.5)` (row 0 at the top). The top-left fill rule decides pixels
//! exactly on an edge, so triangles sharing an edge never both cover a pixel and never
//! leave a gap. Depth test "less".

use glam::Vec3;
use lighting_math::PerPixelRegions;

use crate::clip::MAX_ATTRIBUTES;
use crate::light_lanes::{Lanes, Mask, LANES};
use crate::line::line_pixels;
use crate::simd::{blend, depth_test_less, inside_edges, sign_bits};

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

/// A set-up triangle: edge functions, bounding box, and what shading needs (its corners'
/// attributes are kept beside it, in [`crate::assemble::SetUp::attributes`]).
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
    /// The unsnapped screen positions of the three vertices (wireframe), in this triangle's
    /// vertex order (see `swapped`).
    pub screen: [[f32; 2]; 3],
    /// Whether setup swapped vertices 1 and 2 to make the triangle clockwise on screen: the
    /// submitted order is then 0, 2, 1.
    pub swapped: bool,
    /// Which edges wireframe draws, by bit: 1 for vertex 0 → 1, 2 for 1 → 2, 4 for 2 → 0 of
    /// the submitted order (an edge made by clipping a triangle into a fan is not drawn).
    pub edges: u8,
    /// Whether the triangle is shaded per pixel (Phong; in a mixed or adaptive frame, as
    /// decided per triangle), else its corner colors are interpolated.
    pub per_pixel: bool,
    /// Where a triangle shaded per pixel is (in this triangle's vertex order; all of it but
    /// for an adaptive one whose other regions interpolate the lit corners of
    /// [`LIT`](crate::vertex::layout::LIT)), none where it is not.
    pub regions: PerPixelRegions,
    /// Whether it [fits the lanes](Triangle::fits_lanes).
    pub narrow: bool,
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

/// A screen coordinate in fixed point: `c · 2^SUBPIXEL_BITS` rounded half away from zero,
/// as `f32::round` (which calls libm) does; in f64 the sum is exact and the cast truncates.
#[inline(always)]
pub(crate) fn snap(c: f32) -> i64 {
    let c = (c * ONE as f32) as f64;
    (c + 0.5f64.copysign(c)) as i64
}

/// The pixels `first..end` (of `size`) whose centres lie in the snapped range `min..=max`.
#[inline(always)]
pub(crate) fn pixels_between(min: i64, max: i64, size: u32) -> (i32, i32) {
    // Pixel x is a candidate when its centre x·256 + 128 lies in [min, max].
    let first = ((min - HALF + ONE - 1).div_euclid(ONE)) as i32;
    let end = ((max - HALF).div_euclid(ONE)) as i32 + 1;
    (first.max(0), end.min(size as i32))
}

/// Twice the signed area of the triangle `p`, its corners relative to corner 0, and corner 0.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn planes(p: [(f64, f64); 3]) -> (f64, [(f64, f64); 3], (f64, f64)) {
    let (ox, oy) = p[0];
    let q = p.map(|(x, y)| (x - ox, y - oy));
    let area = (q[1].0 - q[0].0) * (q[2].1 - q[0].1) - (q[1].1 - q[0].1) * (q[2].0 - q[0].0);
    (area, q, (ox, oy))
}

/// Twice the signed area of the snapped corners `x`, `y` ([`snap`]), with y pointing down:
/// negative for counter-clockwise in NDC.
#[inline(always)]
fn snapped_area(x: [i64; 3], y: [i64; 3]) -> i64 {
    (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0])
}

/// Whether [`setup`] drops a triangle of signed `area` ([`snapped_area`]) for its area or
/// its facing.
#[inline(always)]
fn dropped_by_area(area: i64, cull: CullFace) -> bool {
    area == 0 || (area > 0 && cull == CullFace::Back) || (area < 0 && cull == CullFace::Front)
}

/// Whether [`setup`] will drop the triangle whose corners snap to `snapped` (as
/// `VertexScratch::snapped` holds them) for its area or its facing: known before any of its
/// attributes are read.
#[inline(always)]
pub(crate) fn dropped_before_setup(snapped: [[i32; 2]; 3], cull: CullFace) -> bool {
    let x = [snapped[0][0] as i64, snapped[1][0] as i64, snapped[2][0] as i64];
    let y = [snapped[0][1] as i64, snapped[1][1] as i64, snapped[2][1] as i64];
    dropped_by_area(snapped_area(x, y), cull)
}

/// Sets up a triangle for a `width × height` viewport. Returns `None` for a triangle with
/// no area, one covering no pixel centre's bounding box, or a face that `cull` drops.
/// Front faces are counter-clockwise in normalized device coordinates, as in OpenGL.
#[inline(always)]
pub fn setup(mut v: [ScreenVertex; 3], width: u32, height: u32, cull: CullFace) -> Option<Triangle> {
    let mut x = [snap(v[0].x), snap(v[1].x), snap(v[2].x)];
    let mut y = [snap(v[0].y), snap(v[1].y), snap(v[2].y)];
    let area = snapped_area(x, y);
    if dropped_by_area(area, cull) {
        return None;
    }
    let swapped = area < 0;
    if swapped {
        v.swap(1, 2);
        x.swap(1, 2);
        y.swap(1, 2);
    }
    let area = area.abs();
    let (min_x, max_x) = (x[0].min(x[1]).min(x[2]), x[0].max(x[1]).max(x[2]));
    let (min_y, max_y) = (y[0].min(y[1]).min(y[2]), y[0].max(y[1]).max(y[2]));
    let (x0, x1) = pixels_between(min_x, max_x, width);
    let (y0, y1) = pixels_between(min_y, max_y, height);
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
    let exact = [0, 1, 2].map(|k| (v[k].x as f64, v[k].y as f64));
    let (mut exact_area, mut q, mut origin) = planes(exact);
    if !(exact_area > 1e-9 * (area as f64 / (ONE * ONE) as f64).max(1e-12)) {
        (exact_area, q, origin) =
            planes([0, 1, 2].map(|k| (x[k] as f64 / ONE as f64, y[k] as f64 / ONE as f64)));
    }
    t.origin = [origin.0 as f32, origin.1 as f32];
    // One division (the weights are rounded to f32 from f64 products).
    let inv_area = 1.0 / exact_area;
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
        t.weight_a[k] = (-ey * inv_area) as f32;
        t.weight_b[k] = (ex * inv_area) as f32;
        t.weight_c[k] = ((ey * qi.0 - ex * qi.1) * inv_area) as f32;
        t.depth[k] = v[k].z;
        t.inv_w[k] = v[k].inv_w;
    }
    // Every pixel centre rasterized lies in the snapped box (w × h), so each edge function
    // there, (v_j − v_i) × (p − v_i) (less the fill-rule bias), is at most 2·w·h in size, and
    // so are its steps across the box: within 2^30, an i32 holds them.
    t.narrow = x1 - x0 <= LANES as i32 && (max_x - min_x) * (max_y - min_y) < 1 << 29;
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
#[derive(Clone, Copy)]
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

/// One row of a triangle at most [`LANES`] pixels wide ([`Triangle::lane_rows`]): the
/// [`LANES`] columns from the triangle's first column `x0`, which of them it covers, and the
/// depth at each (the same bits as [`Span`] gives).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneRow {
    /// The row.
    pub y: i32,
    /// Index of column `x0` in the band's buffers.
    pub first: usize,
    /// `u32::MAX` in the covered lanes, 0 in the others.
    pub covered: Mask,
    /// Depth at each covered lane's pixel centre.
    pub z: Lanes,
}

/// The iterator of [`Triangle::lane_rows`].
pub struct LaneRows<'a> {
    /// The rows and steps, as the span walk has them.
    spans: Spans<'a>,
    /// The edge functions at `(x0, y)`'s centre, stepped by `edge_b · ONE` per row (in i32:
    /// see [`Triangle::fits_lanes`]; a lane past the triangle's columns may wrap, and is not
    /// covered).
    e: [i32; 3],
    /// Per edge, the change from one row to the next (`edge_b · ONE`).
    row_step: [i32; 3],
    /// Per edge, the change from lane 0 to lane i (`i · step_k`), the same for every row.
    offsets: [[i32; LANES]; 3],
    /// Per edge, the change from one column to the next (`step_k`).
    step: [i32; 3],
    /// `u32::MAX` in the lanes within the triangle's columns, 0 in the others.
    within: Mask,
}

impl Iterator for LaneRows<'_> {
    type Item = LaneRow;

    #[inline(always)]
    fn next(&mut self) -> Option<LaneRow> {
        let Spans { triangle: t, y_end, band_start, width, dz, z_step, .. } = self.spans;
        let (offsets, within) = (&self.offsets, &self.within);
        while self.spans.y < y_end {
            let (y, e) = (self.spans.y, self.e);
            self.spans.y += 1;
            for k in 0..3 {
                self.e[k] = self.e[k].wrapping_add(self.row_step[k]);
            }
            // Lane i (column x0 + i) is covered when every e_k + i·step_k ≥ 0: the
            // inequalities `Spans` solves by division, tested lane by lane.
            let covered = inside_edges(e, offsets, within);
            let lanes = sign_bits(&covered);
            if lanes == 0 {
                continue;
            }
            // Depth from the first covered lane, as the span starting there has it (the same
            // edge values as the span's, exact in i32 in a covered lane: `offsets[k][low]`,
            // from a scalar multiply rather than a lane picked out of a vector).
            let low = lanes.trailing_zeros() as i32;
            let at_low = |k: usize| e[k].wrapping_add(low.wrapping_mul(self.step[k]));
            let (e1, e2) = (at_low(1), at_low(2));
            let z_start = (t.depth[0] as f64 + e1 as f64 * dz[0] + e2 as f64 * dz[1]) as f32;
            let mut z = [0.0; LANES];
            for i in 0..LANES {
                // `low as f32` is `LANE_INDEX[low]`, exactly.
                z[i] = z_start + (LANE_INDEX[i] - low as f32) * z_step;
            }
            let row = (y - band_start) as usize * width;
            return Some(LaneRow { y, first: row + t.x0 as usize, covered, z });
        }
        None
    }
}

/// Each lane's index as a float.
const LANE_INDEX: Lanes = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];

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

/// Depth test "less" of one [`LaneRow`], writing `id` where it passes: whole lanes where the
/// band has them (the uncovered ones fail and are written back unchanged), else lane by lane.
#[inline(always)]
fn depth_test_lanes(id: u32, row: &LaneRow, depth: &mut [f32], ids: &mut [u32]) {
    let first = row.first;
    if first + LANES <= depth.len() {
        let depth: &mut [f32; LANES] = (&mut depth[first..first + LANES]).try_into().unwrap();
        let ids: &mut [u32; LANES] = (&mut ids[first..first + LANES]).try_into().unwrap();
        let passed = depth_test_less(&row.z, &row.covered, depth);
        *ids = blend(&passed, &[id; LANES], ids);
    } else {
        for i in 0..LANES.min(depth.len() - first) {
            if row.covered[i] != 0 && row.z[i] < depth[first + i] {
                depth[first + i] = row.z[i];
                ids[first + i] = id;
            }
        }
    }
}

/// Rasterizes the triangles `bin` lists (indices into `triangles`), in order, into a band's
/// `depth` and `ids` (rows `band_start..band_end`, `width` pixels each).
#[inline(always)]
fn rasterize_bin_body(
    triangles: &[Triangle],
    bin: &[u32],
    (band_start, band_end): (i32, i32),
    width: usize,
    depth: &mut [f32],
    ids: &mut [u32],
) {
    for (i, &id) in bin.iter().enumerate() {
        if let Some(&ahead) = bin.get(i + PREFETCH_AHEAD) {
            prefetch(&triangles[ahead as usize]);
        }
        triangles[id as usize].rasterize(id, band_start, band_end, width, depth, ids);
    }
}

crate::with_avx2! {
    /// [`rasterize_bin_body`], with AVX2 where the CPU has it.
    pub fn rasterize_bin[][](
        triangles: &[Triangle],
        bin: &[u32],
        band: (i32, i32),
        width: usize,
        depth: &mut [f32],
        ids: &mut [u32],
    ) => rasterize_bin_body
}

/// How many triangles of a bin ahead [`prefetch`] asks for: a triangle's lines arrive
/// from memory while the ones before it are rasterized (bins index triangles all over the
/// frame's list, which no hardware prefetcher follows).
pub const PREFETCH_AHEAD: usize = 4;

/// Asks the CPU to bring `triangle`'s cache lines in (a hint, no effect on results).
#[inline(always)]
pub fn prefetch(triangle: &Triangle) {
    crate::simd::prefetch_lines(triangle);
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
    #[inline(always)]
    pub fn rasterize(
        &self,
        id: u32,
        band_start: i32,
        band_end: i32,
        width: usize,
        depth: &mut [f32],
        ids: &mut [u32],
    ) {
        if self.fits_lanes() {
            for row in self.lane_rows(band_start, band_end, width) {
                depth_test_lanes(id, &row, depth, ids);
            }
            return;
        }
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

    /// Whether the triangle is at most [`LANES`] pixels wide and its edge functions over its
    /// box fit an i32 (as set up, [`Triangle::narrow`]): [`Triangle::lane_rows`] then
    /// rasterizes it without solving spans, eight lanes of i32 at once.
    #[inline(always)]
    pub fn fits_lanes(&self) -> bool {
        self.narrow
    }

    /// Rows `band_start..band_end` of a triangle that [`fits_lanes`](Triangle::fits_lanes),
    /// as [`LaneRow`]s: the pixels and depths [`Triangle::spans`] gives, found by testing the
    /// edge functions in every lane (no division).
    #[inline(always)]
    pub fn lane_rows(&self, band_start: i32, band_end: i32, width: usize) -> LaneRows<'_> {
        let spans = self.spans(band_start, band_end, width);
        debug_assert!(self.fits_lanes());
        let columns = (self.x1 - self.x0) as i64;
        // `i · step_k` in i32 (wrapping): the low 32 bits of the i64 product, as exact in
        // every lane within the columns (see `fits_lanes`); an i64 multiply per lane does not
        // vectorize.
        let step = spans.step.map(|s| s as i32);
        let mut offsets = [[0; LANES]; 3];
        let mut within = [0; LANES];
        for i in 0..LANES {
            for k in 0..3 {
                offsets[k][i] = (i as i32).wrapping_mul(step[k]);
            }
            within[i] = if (i as i64) < columns { u32::MAX } else { 0 };
        }
        let e = self.edges_at(self.x0, spans.y).map(|e| e as i32);
        let row_step = self.edge_b.map(|b| (b * ONE) as i32);
        LaneRows { e, row_step, spans, offsets, step, within }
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
        // scene::TRIANGLE_BYTES counts the set-up triangle twice (its slot in the frame's list
        // and room for a clipped triangle's extra pieces, copied from the chunk's list) plus its
        // vertices and bins: it must grow with the struct.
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
    fn snapping_rounds_half_away_from_zero_as_f32_round() {
        // Ties (k + 0.5 sub-pixels) both ways, the floats just below them, and large values.
        let ties = (-3000..3000).map(|k| (k as f32 + 0.5) / ONE as f32);
        let below = ties.clone().map(|c| f32::from_bits(c.to_bits() - 1));
        let large = [8388607.5f32, 1e9, -1e9, 0.0, -0.0, f32::MAX, f32::NAN];
        for c in ties.chain(below).chain(large) {
            assert_eq!(snap(c), (c * ONE as f32).round() as i64, "{c}");
        }
    }

    /// Rasterizes `t` (which fits the lanes) in rows `start..end` of a `width`-wide band
    /// through the lane path and through the spans; panics unless both write the same ids and
    /// depth bits.
    fn assert_lanes_match_spans(t: &Triangle, (start, end): (i32, i32), width: usize, what: &str) {
        assert!(t.fits_lanes());
        let rows = (end - start) as usize * width;
        let (mut depth_lanes, mut ids_lanes) = (vec![0.75f32; rows], vec![u32::MAX; rows]);
        t.rasterize(1, start, end, width, &mut depth_lanes, &mut ids_lanes);
        let (mut depth_spans, mut ids_spans) = (vec![0.75f32; rows], vec![u32::MAX; rows]);
        for span in t.spans(start, end, width) {
            let range = span.first..span.first + span.count;
            depth_test_span(
                1,
                span.z_start,
                span.z_step,
                &mut depth_spans[range.clone()],
                &mut ids_spans[range],
            );
        }
        assert_eq!(ids_lanes, ids_spans, "{what}");
        let bits = |d: &[f32]| d.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&depth_lanes), bits(&depth_spans), "{what}");
    }

    #[test]
    fn a_face_dropped_before_setup_is_one_setup_drops() {
        // Random triangles (some degenerate: corners snapped onto each other, or in a line),
        // each way round, for every cull mode: where the early test drops a face, setup drops
        // it too; where setup keeps one, the early test keeps it; and facing alone decides.
        let mut random = crate::test_numbers(0x51f1_5eed_0dd5_cafe);
        let (width, height) = (64u32, 48u32);
        let mut dropped = [0; 3];
        for n in 0..6000 {
            let mut tri = [0, 1, 2].map(|_| vertex(random() * 80.0 - 8.0, random() * 64.0 - 8.0));
            match n % 5 {
                0 => tri[2] = tri[0],
                1 => (tri[2].x, tri[2].y) = (2.0 * tri[1].x - tri[0].x, 2.0 * tri[1].y - tri[0].y),
                _ => {}
            }
            let snapped = tri.map(|v| [snap(v.x) as i32, snap(v.y) as i32]);
            for (c, cull) in [CullFace::None, CullFace::Back, CullFace::Front].into_iter().enumerate() {
                let early = dropped_before_setup(snapped, cull);
                let kept = setup(tri, width, height, cull).is_some();
                assert!(!(early && kept), "{tri:?} {cull:?}: dropped early, kept by setup");
                dropped[c] += early as usize;
            }
        }
        // Without culling only the faces without area; with it, about half besides.
        assert!(
            dropped[0] > 1000 && dropped[1] > dropped[0] + 1500 && dropped[2] > dropped[0] + 1500,
            "{dropped:?}"
        );
    }

    #[test]
    fn lane_rows_give_the_pixels_and_depths_of_spans() {
        // Small triangles at random sub-pixel positions, depths and windings, some crossing
        // the band's edges and the image's right edge: the lane path (no division) must
        // write the same depth bits and ids as the span path, which solves each row.
        let mut random = crate::test_numbers(0x9e37_79b9_7f4a_7c15);
        let (width, height) = (21usize, 19usize);
        let mut compared = 0;
        for _ in 0..4000 {
            let (cx, cy) = (random() * 24.0 - 1.5, random() * 22.0 - 1.5);
            let tri = [0, 1, 2].map(|_| ScreenVertex {
                x: cx + random() * 8.5 - 4.0,
                y: cy + random() * 8.5 - 4.0,
                z: random(),
                inv_w: 1.0,
                ..ScreenVertex::default()
            });
            let Some(t) = setup(tri, width as u32, height as u32, CullFace::None) else { continue };
            if !t.fits_lanes() {
                continue;
            }
            for rows in [(0, height as i32), (3, 11)] {
                assert_lanes_match_spans(&t, rows, width, &format!("{tri:?}"));
                compared += 1;
            }
        }
        assert!(compared > 3000, "only {compared} small triangles compared");
    }

    #[test]
    fn tall_thin_triangles_fit_the_lanes_only_while_their_edges_fit_an_i32() {
        // Slivers 3 to 8 pixels wide and up to 16,000 rows tall: the lane path computes edge
        // functions in i32, so it takes those whose values stay in range (and gives the spans'
        // pixels and depths there), and leaves the tallest to the spans.
        let (width, height) = (12u32, 16_000u32);
        let (mut narrow, mut wide) = (0, 0);
        for (i, tall) in [10.0f32, 100.0, 400.0, 900.0, 2000.0, 8000.0, 15_990.0].into_iter().enumerate() {
            for across in [3.3f32, 5.7, 7.9] {
                let x = 1.25 + i as f32 * 0.125;
                let corners = [(x, 2.5), (x + across, 3.0 + tall * 0.5), (x + 0.5, 3.0 + tall)];
                let tri = corners.map(|(x, y)| ScreenVertex {
                    x,
                    y,
                    z: 0.25 + y / 40_000.0,
                    inv_w: 1.0,
                    ..ScreenVertex::default()
                });
                let t = setup(tri, width, height, CullFace::None).unwrap();
                // (Boxes up to about 2^29 fixed-point units² fit: some 900 rows at 8 pixels.)
                if tall <= 400.0 {
                    assert!(t.fits_lanes(), "{tall} {across}");
                }
                if tall >= 8000.0 {
                    assert!(!t.fits_lanes(), "{tall} {across}");
                }
                if !t.fits_lanes() {
                    wide += 1;
                    continue;
                }
                narrow += 1;
                let end = t.y1.min(height as i32);
                assert_lanes_match_spans(&t, (t.y0, end), width as usize, &format!("{tall} {across}"));
            }
        }
        assert!(narrow >= 9 && wide >= 6, "{narrow} narrow, {wide} wide");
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
