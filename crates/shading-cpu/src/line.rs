//! One-pixel lines as OpenGL draws them (the lesson's axes, and wireframe edges): the
//! diamond-exit rule.
//!
//! A line from `a` to `b` (window coordinates, pixel centres at `+0.5`, row 0 at the top)
//! covers, in each column it crosses (each row, for a line steeper than 45°), the pixel the
//! line passes through at the column's centre. Its two end pixels follow OpenGL's
//! diamond-exit rule: a pixel is drawn when the segment leaves the diamond
//! `|x − xc| + |y − yc| < ½` around its centre. So the start pixel is drawn when `a` lies in
//! its diamond or the segment crosses the pixel's centre line inside it, and the end pixel is
//! drawn when `b` lies outside its diamond and the segment crossed the centre line inside it
//! before ending; lines that share an end never both draw it. Along the line, attributes are
//! interpolated by the major coordinate (`x` for a line flatter than 45°), as Mesa does.
//!
//! [`draw_lines`] draws the scene's lines with it: clipped to the near and far planes, depth-tested
//! against the triangles, colors interpolated perspective-correctly.

use std::ops::Range;

use glam::{DMat4, DVec4, Vec3};

use crate::Pixel;

/// Calls `pixel(column, row, t)` for every pixel the segment `a → b` covers, within columns
/// `0..width` and rows `rows`; `t` is the screen-space position along the segment (0 at `a`,
/// 1 at `b`) of the pixel centre's major coordinate, for interpolation.
pub fn line_pixels(
    a: [f64; 2],
    b: [f64; 2],
    width: i32,
    rows: Range<i32>,
    mut pixel: impl FnMut(i32, i32, f64),
) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    if !(dx.is_finite() && dy.is_finite()) || (dx == 0.0 && dy == 0.0) {
        return;
    }
    // Work in (major, minor) coordinates: the major axis is the one the line moves more along.
    let x_major = dx.abs() >= dy.abs();
    let (major, minor) = if x_major { (0, 1) } else { (1, 0) };
    let (a_major, a_minor, b_major) = (a[major], a[minor], b[major]);
    let d_major = b_major - a_major;
    let slope = (b[minor] - a_minor) / d_major;
    let step = if d_major > 0.0 { 1i64 } else { -1 };
    // The line's minor coordinate at the centre of major cell `cell`.
    let minor_at = |cell: f64| a_minor + (cell + 0.5 - a_major) * slope;
    // Whether the line crosses cell `(cell, minor_cell)`'s centre line inside that cell.
    let crosses = |cell: f64, minor_cell: f64| {
        let m = minor_at(cell);
        m > minor_cell && m < minor_cell + 1.0
    };
    let in_diamond = |p: [f64; 2]| {
        let (cx, cy) = (p[0].floor() + 0.5, p[1].floor() + 0.5);
        (p[0] - cx).abs() + (p[1] - cy).abs() < 0.5
    };
    let (start_cell, end_cell) = (a_major.floor(), b_major.floor());
    // Ahead: the start cell's centre comes after `a` along the direction of travel.
    let centre_ahead = (start_cell + 0.5 - a_major) * step as f64 > 0.0;
    let draw_start = in_diamond(a) || (centre_ahead && crosses(start_cell, a[minor].floor()));
    let centre_behind = (end_cell + 0.5 - b_major) * (step as f64) < 0.0;
    let draw_end = !in_diamond(b) && centre_behind && crosses(end_cell, b[minor].floor());
    let first = start_cell as i64 + if draw_start { 0 } else { step };
    let last = end_cell as i64 - if draw_end { 0 } else { step };
    if (last - first) * step < 0 {
        return;
    }
    // Clamp the walk to the cells that can be on screen.
    let (low, high) =
        if x_major { (0i64, width as i64 - 1) } else { (rows.start as i64, rows.end as i64 - 1) };
    let (mut from, mut to) = (first.min(last).max(low), first.max(last).min(high));
    if from > to {
        return;
    }
    if step < 0 {
        std::mem::swap(&mut from, &mut to);
    }
    let mut cell = from;
    loop {
        let centre = cell as f64 + 0.5;
        let m = minor_at(cell as f64);
        // The pixel whose centre lies within half a pixel of the line, the upper (left) one
        // on a tie, as the top-left fill rule of the line's parallelogram gives.
        let minor_cell = (m.ceil() - 1.0) as i64;
        let (column, row) = if x_major { (cell, minor_cell) } else { (minor_cell, cell) };
        if column >= 0 && column < width as i64 && row >= rows.start as i64 && row < rows.end as i64 {
            pixel(column as i32, row as i32, (centre - a_major) / d_major);
        }
        if cell == to {
            break;
        }
        cell += step;
    }
}

/// Draws unlit lines (clipped to the near and far planes) as OpenGL does
/// ([`line_pixels`]), their colors interpolated perspective-correctly, depth-tested against
/// the triangles ("less"), in submission order.
pub(crate) fn draw_lines<P: Pixel>(
    lines: &[scene::Line],
    view_projection: DMat4,
    width: u32,
    height: u32,
    srgb: bool,
    depth: &mut [f32],
    colors: &mut [P],
) {
    for line in lines {
        let Some(((a, color_a), (b, color_b))) = clip_line(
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
                // Perspective-correct: interpolate color / w and 1 / w.
                let s = t * wb / ((1.0 - t) * wa + t * wb);
                depth[index] = z as f32;
                colors[index] = P::from_linear(color_a.lerp(color_b, s as f32), srgb);
            }
        });
    }
}

/// Clips a segment in clip space to the near and far planes, carrying a color along.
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pixels(a: [f64; 2], b: [f64; 2]) -> Vec<(i32, i32)> {
        let mut out = Vec::new();
        line_pixels(a, b, 64, 0..64, |x, y, _| out.push((x, y)));
        out
    }

    #[test]
    fn a_horizontal_line_covers_the_columns_whose_centres_it_passes() {
        // From the centre of (2, 5) to the centre of (6, 5): the start is in its diamond
        // (drawn), the end too (not drawn).
        assert_eq!(pixels([2.5, 5.5], [6.5, 5.5]), vec![(2, 5), (3, 5), (4, 5), (5, 5)]);
        // Reversed: (6, 5) drawn, (2, 5) not.
        assert_eq!(pixels([6.5, 5.5], [2.5, 5.5]), vec![(6, 5), (5, 5), (4, 5), (3, 5)]);
    }

    #[test]
    fn lines_joined_end_to_start_draw_the_shared_pixel_once() {
        let mut all = pixels([2.5, 5.5], [10.3, 9.1]);
        all.extend(pixels([10.3, 9.1], [14.7, 1.2]));
        let mut unique = all.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), all.len(), "{all:?}");
    }

    #[test]
    fn steep_lines_step_by_rows_and_t_runs_from_0_to_1() {
        let mut seen = Vec::new();
        line_pixels([4.2, 1.5], [6.0, 11.5], 64, 0..64, |x, y, t| seen.push((x, y, t)));
        let rows: Vec<i32> = seen.iter().map(|s| s.1).collect();
        assert_eq!(rows, (1..11).collect::<Vec<_>>());
        assert!(seen.iter().all(|s| (0.0..1.0).contains(&s.2)));
        assert!(seen.windows(2).all(|w| w[0].2 < w[1].2 && w[0].0 <= w[1].0));
    }

    #[test]
    fn the_walk_is_clipped_to_the_viewport_and_rows() {
        let mut count = 0;
        line_pixels([-1e9, 3.5], [1e9, 3.5], 64, 0..64, |x, _, _| {
            assert!((0..64).contains(&x));
            count += 1;
        });
        assert_eq!(count, 64);
        let mut rows = Vec::new();
        line_pixels([3.5, -50.0], [3.5, 500.0], 64, 16..32, |_, y, _| rows.push(y));
        assert_eq!(rows, (16..32).collect::<Vec<_>>());
        line_pixels([f64::NAN, 0.0], [1.0, 1.0], 64, 0..64, |_, _, _| panic!("NaN drew"));
    }

    #[test]
    fn a_line_between_pixel_rows_takes_the_upper_one() {
        // y = 5.0 exactly: the centres of rows 4 and 5 are both half a pixel away.
        assert!(pixels([0.5, 5.0], [8.5, 5.0]).iter().all(|&(_, y)| y == 4));
    }
}
