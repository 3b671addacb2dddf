//! Homogeneous clipping (Sutherland–Hodgman) against the near and far planes and a guard
//! band around the viewport, so that triangles behind the eye or huge on screen stay exact.

use glam::DVec4;

/// Attributes carried per vertex through clipping (the longest layout is Phong's 11).
pub const MAX_ATTRIBUTES: usize = 14;

/// A vertex in clip space with its attributes.
///
/// The position is `f64`: a huge triangle (a ground plane of two triangles, say) clipped in
/// `f32` would move its clipped edges by `ulp(1e6) ≈ 0.06` clip units, pixels on screen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position.
    pub clip: DVec4,
    /// Attributes, interpolated linearly in clip space (which is perspective-correct).
    pub attributes: [f32; MAX_ATTRIBUTES],
}

/// How far outside the viewport, in multiples of `w`, geometry is kept unclipped.
/// Screen coordinates then stay within `±(GUARD_BAND + 1)/2` viewports, which keeps the
/// rasterizer's fixed-point arithmetic exact.
pub const GUARD_BAND: f64 = 4.0;

/// The signed distances of a vertex to the six planes (inside where `≥ 0`).
#[inline]
fn distances(v: DVec4) -> [f64; 6] {
    let g = GUARD_BAND * v.w;
    [v.z + v.w, v.w - v.z, g - v.x, g + v.x, g - v.y, g + v.y]
}

/// Which of the six planes a vertex is outside of (not at a distance `≥ 0`, NaN included):
/// bit `k` for plane `k`. The vertex stage computes it once per vertex, for [`classify`].
#[inline(always)]
pub fn outcode(v: DVec4) -> u8 {
    let d = distances(v);
    let mut code = 0;
    for (k, d) in d.iter().enumerate() {
        code |= (!(*d >= 0.0) as u8) << k;
    }
    code
}

/// Whether a triangle, its corners' [`outcode`]s given, needs clipping (`Some(false)`:
/// entirely inside; `None`: entirely outside one plane, so it can be dropped).
#[inline(always)]
pub fn classify(a: u8, b: u8, c: u8) -> Option<bool> {
    if a & b & c != 0 {
        None
    } else {
        Some(a | b | c != 0)
    }
}

/// Clips a triangle into a convex polygon (at most 9 vertices), written to `out`.
/// Returns the vertex count (0 when nothing is left).
pub fn clip_triangle(triangle: [ClipVertex; 3], out: &mut [ClipVertex; 9]) -> usize {
    let mut a = [ClipVertex::default(); 9];
    let mut b = [ClipVertex::default(); 9];
    a[..3].copy_from_slice(&triangle);
    let mut count = 3;
    for plane in 0..6 {
        let mut next = 0;
        for i in 0..count {
            let (p, q) = (a[i], a[(i + 1) % count]);
            let (dp, dq) = (distances(p.clip)[plane], distances(q.clip)[plane]);
            if dp >= 0.0 {
                b[next] = p;
                next += 1;
            }
            if (dp >= 0.0) != (dq >= 0.0) && next < 9 {
                let t = dp / (dp - dq);
                let mut v =
                    ClipVertex { clip: p.clip + (q.clip - p.clip) * t, attributes: [0.0; MAX_ATTRIBUTES] };
                let t32 = t as f32;
                for k in 0..MAX_ATTRIBUTES {
                    v.attributes[k] = p.attributes[k] + (q.attributes[k] - p.attributes[k]) * t32;
                }
                b[next] = v;
                next += 1;
            }
        }
        count = next;
        a = b;
        if count < 3 {
            return 0;
        }
    }
    out[..count].copy_from_slice(&a[..count]);
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64, w: f64) -> ClipVertex {
        let mut attributes = [0.0; MAX_ATTRIBUTES];
        attributes[0] = x as f32;
        ClipVertex { clip: DVec4::new(x, y, z, w), attributes }
    }

    #[test]
    fn inside_triangles_are_untouched() {
        let t = [v(0.0, 0.0, 0.0, 1.0), v(0.5, 0.0, 0.0, 1.0), v(0.0, 0.5, 0.0, 1.0)];
        assert_eq!(classify(outcode(t[0].clip), outcode(t[1].clip), outcode(t[2].clip)), Some(false));
        let mut out = [ClipVertex::default(); 9];
        assert_eq!(clip_triangle(t, &mut out), 3);
    }

    #[test]
    fn behind_the_eye_is_dropped_and_straddling_is_cut() {
        // All three behind the near plane (z < −w).
        let behind = [v(0.0, 0.0, -2.0, 1.0), v(1.0, 0.0, -3.0, 1.0), v(0.0, 1.0, -2.5, 1.0)];
        assert_eq!(classify(outcode(behind[0].clip), outcode(behind[1].clip), outcode(behind[2].clip)), None);
        // One vertex behind: a quad remains, every vertex on or inside the near plane.
        let straddle = [v(0.0, 0.0, 0.0, 1.0), v(0.5, 0.0, 0.0, 1.0), v(0.0, 0.0, -3.0, 1.0)];
        let mut out = [ClipVertex::default(); 9];
        let n = clip_triangle(straddle, &mut out);
        assert_eq!(n, 4);
        for p in &out[..n] {
            assert!(p.clip.z + p.clip.w >= -1e-6);
            // attribute 0 equals x: interpolated with the same weight
            assert!((p.attributes[0] as f64 - p.clip.x).abs() < 1e-6);
        }
    }

    #[test]
    fn outcodes_classify_as_the_planes_one_by_one() {
        // Corners on, inside and outside each plane, at w of both signs and NaN: the outcodes
        // give what testing the three corners against each plane in turn gives.
        let values = [-5.0, -1.0, -0.0, 0.0, 0.5, 1.0, 4.0, 5.0, f64::NAN];
        let mut corners = Vec::new();
        for &x in &values {
            for &z in &values {
                for &w in &[-1.0, 0.0, 1.0, 1.25] {
                    corners.push(DVec4::new(x, 0.5 * x - z, z, w));
                }
            }
        }
        let by_planes = |a: DVec4, b: DVec4, c: DVec4| {
            let (da, db, dc) = (distances(a), distances(b), distances(c));
            let mut needs = false;
            for k in 0..6 {
                let inside = [da[k] >= 0.0, db[k] >= 0.0, dc[k] >= 0.0];
                if inside.iter().all(|&i| !i) {
                    return None;
                }
                needs |= inside.iter().any(|&i| !i);
            }
            Some(needs)
        };
        let mut kinds = [0; 3];
        for (i, &a) in corners.iter().enumerate() {
            for &b in corners.iter().skip(i % 7).step_by(7) {
                for &c in corners.iter().skip(i % 11).step_by(11) {
                    let expected = by_planes(a, b, c);
                    assert_eq!(classify(outcode(a), outcode(b), outcode(c)), expected, "{a} {b} {c}");
                    kinds[expected.map_or(0, |needs| 1 + needs as usize)] += 1;
                }
            }
        }
        assert!(kinds.iter().all(|&k| k > 100), "{kinds:?}");
    }

    #[test]
    fn huge_triangles_are_cut_to_the_guard_band() {
        let huge = [v(-1e6, -1e6, 0.0, 1.0), v(1e6, -1e6, 0.0, 1.0), v(0.0, 1e6, 0.0, 1.0)];
        let mut out = [ClipVertex::default(); 9];
        let n = clip_triangle(huge, &mut out);
        assert!(n >= 3);
        for p in &out[..n] {
            assert!(p.clip.x.abs() <= GUARD_BAND * p.clip.w + 1e-8);
            assert!(p.clip.y.abs() <= GUARD_BAND * p.clip.w + 1e-8);
        }
        // The triangle contains the whole guard box: the polygon is exactly its four corners.
        assert_eq!(n, 4);
        for p in &out[..n] {
            assert!((p.clip.x.abs() - GUARD_BAND).abs() < 1e-8 && (p.clip.y.abs() - GUARD_BAND).abs() < 1e-8);
        }
        // A huge triangle whose edge from (−1e6, 0.3) to (1e6, 0.7) crosses the viewport: the
        // clipped points on that edge stay on it to 1e-9 (in f32 they would be off by ~0.06).
        let slanted = [v(-1e6, 0.3, 0.0, 1.0), v(1e6, 0.7, 0.0, 1.0), v(0.0, -1e6, 0.0, 1.0)];
        let n = clip_triangle(slanted, &mut out);
        let on_edge = |p: DVec4| (p.y - (0.5 + 0.2 * p.x / 1e6)).abs() < 1e-9;
        let count = out[..n].iter().filter(|p| p.clip.y > 0.0 && on_edge(p.clip)).count();
        assert_eq!(count, 2, "{:?}", &out[..n].iter().map(|p| p.clip).collect::<Vec<_>>());
    }
}
