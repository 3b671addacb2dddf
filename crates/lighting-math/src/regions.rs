//! Where on a triangle the `adaptive` model shades per pixel: one bit for each of the 64
//! sub-triangles of three levels of subdivision ([`PerPixelRegions`], which
//! [`gouraud_regions`](crate::gouraud_regions) computes).

use crate::Real;

/// Which of a triangle's [`PerPixelRegions::COUNT`] sub-triangles need per-pixel shading: the
/// triangle cut into [`PerPixelRegions::SEGMENTS`] segments an edge, the sub-triangles
/// numbered row by row from corner 0 (see [`PerPixelRegions::index_at`]), bit `k` set where
/// sub-triangle `k` is shaded per pixel. Elsewhere Gouraud's interpolation of the *whole*
/// triangle's corners is within the budget.
///
/// ```
/// use ilumina_lighting_math::PerPixelRegions;
/// // Only the sub-triangle at corner 0 needs per-pixel shading.
/// let regions = PerPixelRegions::from_bits(1);
/// assert!(regions.per_pixel_at(0.01, 0.01));
/// assert!(!regions.per_pixel_at(0.5, 0.25));
/// assert!(PerPixelRegions::NONE.is_none() && PerPixelRegions::ALL.is_all());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct PerPixelRegions {
    bits: u64,
}

impl PerPixelRegions {
    /// Segments an edge: three levels of subdivision.
    pub const SEGMENTS: u32 = 8;
    /// Sub-triangles: `SEGMENTS²`.
    pub const COUNT: u32 = Self::SEGMENTS * Self::SEGMENTS;
    /// Gouraud everywhere.
    pub const NONE: PerPixelRegions = PerPixelRegions { bits: 0 };
    /// Per pixel everywhere.
    pub const ALL: PerPixelRegions = PerPixelRegions { bits: u64::MAX };

    /// The regions of mask `bits` (bit `k`: sub-triangle `k` per pixel).
    #[must_use]
    pub const fn from_bits(bits: u64) -> Self {
        PerPixelRegions { bits }
    }

    /// The mask (bit `k`: sub-triangle `k` per pixel).
    #[must_use]
    pub const fn bits(self) -> u64 {
        self.bits
    }

    /// Whether no sub-triangle is shaded per pixel.
    #[must_use]
    pub const fn is_none(self) -> bool {
        self.bits == 0
    }

    /// Whether every sub-triangle is.
    #[must_use]
    pub const fn is_all(self) -> bool {
        self.bits == u64::MAX
    }

    /// How many sub-triangles are shaded per pixel (each is `1/64` of the triangle's area).
    #[must_use]
    pub const fn count(self) -> u32 {
        self.bits.count_ones()
    }

    /// Whether sub-triangle `index` (`< 64`) is shaded per pixel.
    #[must_use]
    pub const fn contains(self, index: u32) -> bool {
        index < Self::COUNT && (self.bits >> index) & 1 == 1
    }

    /// These regions with sub-triangle `index` (`< 64`) shaded per pixel.
    #[must_use]
    pub const fn with(self, index: u32) -> Self {
        if index < Self::COUNT {
            PerPixelRegions { bits: self.bits | 1 << index }
        } else {
            self
        }
    }

    /// The sub-triangle of the point with barycentric weights `b1`, `b2` of corners 1 and 2
    /// (and `1 − b1 − b2` of corner 0). With `i = ⌊8·b1⌋`, `j = ⌊8·b2⌋` (clamped into the
    /// triangle) and the fractional parts `fi`, `fj`: row `i` starts at index `i·(16 − i)`;
    /// in it, the sub-triangle pointing away from corner 0 (`fi + fj ≤ 1`) at `j` is `2j`, the
    /// one beside it `2j + 1`. A point on a shared edge may take either side (both regions'
    /// decisions hold there); a point outside the triangle takes the nearest row.
    #[must_use]
    #[inline]
    pub fn index_at(b1: f32, b2: f32) -> u32 {
        let (i, j, _, _, beside) = Self::locate(b1, b2);
        i * (16 - i) + 2 * j + beside as u32
    }

    /// `(i, j, fi, fj, beside)` of [`index_at`](Self::index_at), in float operations only (a
    /// lane loop of them vectorizes).
    #[inline(always)]
    fn locate(b1: f32, b2: f32) -> (u32, u32, f32, f32, bool) {
        let k = Self::SEGMENTS as f32;
        let (s, t) = (b1 * k, b2 * k);
        // `max` takes 0 over NaN, and the clamps keep `i + j ≤ 7`.
        let i = Real::floor(s).max(0.0).min(k - 1.0);
        let j = Real::floor(t).max(0.0).min(k - 1.0 - i);
        let (u, v) = (s - i, t - j);
        let beside = (u + v > 1.0) & (i + j < k - 1.0);
        // Small integers in floats: adding 2²³ puts them in the mantissa's low bits.
        let integer = |x: f32| (x + 8_388_608.0).to_bits() & 15;
        (integer(i), integer(j), u, v, beside)
    }

    /// The points of the grid the sub-triangles' corners lie on: `(i, j)` with `i + j ≤ 8`.
    pub const GRID_POINTS: u32 = (Self::SEGMENTS + 1) * (Self::SEGMENTS + 2) / 2;

    /// Grid point `(i, j)` (`i + j ≤ 8`, barycentric weights `(8 − i − j, i, j) / 8`), numbered
    /// row by row: row `i` starts at `i·(19 − i)/2`.
    #[must_use]
    #[inline]
    pub const fn grid_point(i: u32, j: u32) -> u32 {
        i * (2 * Self::SEGMENTS + 3 - i) / 2 + j
    }

    /// The sub-triangle of the point with barycentric weights `b1`, `b2` as [`index_at`]
    /// finds it, its corners' [grid points](Self::grid_point) and the point's weights on
    /// them (which sum to 1): what a renderer interpolates there in a
    /// [subdivided](crate::subdivided_regions) region.
    ///
    /// [`index_at`]: Self::index_at
    ///
    /// ```
    /// use ilumina_lighting_math::PerPixelRegions;
    /// // The centre of sub-triangle 0 (at corner 0): corners (0, 0), (1, 0) and (0, 1).
    /// let cell = PerPixelRegions::cell_at(1.0 / 24.0, 1.0 / 24.0);
    /// assert_eq!((cell.index, cell.points), (0, [0, 9, 1]));
    /// assert!(cell.weights.iter().all(|w| (w - 1.0 / 3.0).abs() < 1e-6));
    /// ```
    #[must_use]
    #[inline(always)]
    pub fn cell_at(b1: f32, b2: f32) -> GridCell {
        let (i, j, u, v, beside) = Self::locate(b1, b2);
        let index = i * (16 - i) + 2 * j + beside as u32;
        let (at, right, up) =
            (Self::grid_point(i, j), Self::grid_point(i + 1, j), Self::grid_point(i, j + 1));
        if beside {
            // Corners (i + 1, j), (i, j + 1), (i + 1, j + 1).
            GridCell {
                index,
                points: [right, up, Self::grid_point(i + 1, j + 1)],
                weights: [1.0 - v, 1.0 - u, u + v - 1.0],
            }
        } else {
            GridCell { index, points: [at, right, up], weights: [1.0 - u - v, u, v] }
        }
    }

    /// Whether the point with barycentric weights `b1`, `b2` of corners 1 and 2 is in a
    /// sub-triangle shaded per pixel ([`PerPixelRegions::index_at`]).
    #[must_use]
    #[inline]
    pub fn per_pixel_at(self, b1: f32, b2: f32) -> bool {
        self.contains(Self::index_at(b1, b2))
    }

    /// The same regions of the triangle with corners 1 and 2 exchanged (as a rasterizer
    /// does to make a triangle clockwise): sub-triangle `(i, j)` becomes `(j, i)`.
    #[must_use]
    #[inline]
    pub fn swapped(self) -> Self {
        if self.is_none() || self.is_all() {
            return self;
        }
        let (mut bits, mut out) = (self.bits, 0u64);
        while bits != 0 {
            out |= 1 << MIRROR[bits.trailing_zeros() as usize];
            bits &= bits - 1;
        }
        PerPixelRegions { bits: out }
    }

    /// Sub-triangle `(i, j)` (the one pointing away from corner 0, or the one `beside` it).
    pub(crate) const fn index_of(i: u32, j: u32, beside: bool) -> u32 {
        i * (2 * Self::SEGMENTS - i) + 2 * j + beside as u32
    }
}

/// Where a point lies on a triangle's grid of sub-triangles ([`PerPixelRegions::cell_at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridCell {
    /// Its sub-triangle ([`PerPixelRegions::index_at`]).
    pub index: u32,
    /// The sub-triangle's corners, as [grid points](PerPixelRegions::grid_point).
    pub points: [u32; 3],
    /// The point's weights on those corners.
    pub weights: [f32; 3],
}

/// Each sub-triangle's index once corners 1 and 2 are exchanged.
const MIRROR: [u8; 64] = {
    let k = PerPixelRegions::SEGMENTS;
    let mut mirror = [0u8; 64];
    let mut i = 0;
    while i < k {
        let mut j = 0;
        while j < k - i {
            mirror[PerPixelRegions::index_of(i, j, false) as usize] =
                PerPixelRegions::index_of(j, i, false) as u8;
            if i + j + 1 < k {
                mirror[PerPixelRegions::index_of(i, j, true) as usize] =
                    PerPixelRegions::index_of(j, i, true) as u8;
            }
            j += 1;
        }
        i += 1;
    }
    mirror
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sub_triangle_has_one_index_and_its_centre_finds_it() {
        let k = PerPixelRegions::SEGMENTS;
        let mut seen = 0u64;
        for i in 0..k {
            for j in 0..k - i {
                for beside in [false, true] {
                    if beside && i + j + 1 == k {
                        continue;
                    }
                    let index = PerPixelRegions::index_of(i, j, beside);
                    assert!(index < 64 && seen & 1 << index == 0, "{i} {j} {beside}");
                    seen |= 1 << index;
                    // The centroid of its corners.
                    let (di, dj) = if beside { (2.0, 2.0) } else { (1.0, 1.0) };
                    let b1 = (i as f32 + di / 3.0) / k as f32;
                    let b2 = (j as f32 + dj / 3.0) / k as f32;
                    assert_eq!(PerPixelRegions::index_at(b1, b2), index);
                }
            }
        }
        assert_eq!(seen, u64::MAX);
    }

    #[test]
    fn a_cell_is_its_sub_triangle_and_its_weights_give_the_point_back() {
        let k = PerPixelRegions::SEGMENTS;
        let point = |p: u32| {
            let i = (0..=k).rev().find(|&i| PerPixelRegions::grid_point(i, 0) <= p).unwrap();
            let j = p - PerPixelRegions::grid_point(i, 0);
            assert!(i + j <= k);
            (i as f32 / k as f32, j as f32 / k as f32)
        };
        assert_eq!(PerPixelRegions::grid_point(k, 0) + 1, PerPixelRegions::GRID_POINTS);
        for x in 0..=50 {
            for y in 0..=50 - x {
                let (b1, b2) = (x as f32 / 50.0, y as f32 / 50.0);
                let cell = PerPixelRegions::cell_at(b1, b2);
                assert_eq!(cell.index, PerPixelRegions::index_at(b1, b2));
                assert!(cell.weights.iter().all(|&w| (-1e-5..=1.0 + 1e-5).contains(&w)), "{cell:?}");
                assert!((cell.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
                let back = (0..3).fold((0.0, 0.0), |(s, t), c| {
                    let (i, j) = point(cell.points[c]);
                    (s + i * cell.weights[c], t + j * cell.weights[c])
                });
                assert!((back.0 - b1).abs() < 1e-5 && (back.1 - b2).abs() < 1e-5, "{b1} {b2}: {cell:?}");
            }
        }
    }

    #[test]
    fn points_outside_or_not_finite_still_find_a_sub_triangle() {
        for (b1, b2) in [(-0.1, 0.5), (1.2, -0.3), (0.6, 0.6), (f32::NAN, 0.2), (f32::INFINITY, 1.0)] {
            assert!(PerPixelRegions::index_at(b1, b2) < 64);
        }
    }

    #[test]
    fn swapping_corners_moves_each_region_to_its_mirror() {
        for bits in [1u64, 1 << 63, 0x0123_4567_89ab_cdef, u64::MAX, 0] {
            let regions = PerPixelRegions::from_bits(bits);
            assert_eq!(regions.swapped().swapped(), regions);
            assert_eq!(regions.swapped().count(), regions.count());
            for (b1, b2) in [(0.1, 0.3), (0.55, 0.05), (0.3, 0.6), (0.01, 0.9)] {
                assert_eq!(regions.per_pixel_at(b1, b2), regions.swapped().per_pixel_at(b2, b1));
            }
        }
    }
}
