//! Labelled contact sheets: a grid of rendered cells with column and row labels, drawn with
//! ab_glyph and the bundled DejaVu Sans (Bitstream Vera licence, `fonts/`).

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::{Rgb, RgbImage};

use crate::FONT;

/// Draws `text` with its top-left corner at `(x, y)`, `size` pixels tall, blending `color`.
pub fn draw_text(image: &mut RgbImage, text: &str, x: f32, y: f32, size: f32, color: [u8; 3]) {
    let Ok(font) = FontRef::try_from_slice(FONT) else { return };
    let scaled = font.as_scaled(PxScale::from(size));
    let mut caret = x;
    let baseline = y + scaled.ascent();
    let mut previous = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = previous {
            caret += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(size, ab_glyph::point(caret, baseline));
        caret += scaled.h_advance(id);
        previous = Some(id);
        if let Some(outlined) = font.outline_glyph(glyph) {
            let bounds = outlined.px_bounds();
            outlined.draw(|gx, gy, coverage| {
                let (px, py) = (bounds.min.x as i32 + gx as i32, bounds.min.y as i32 + gy as i32);
                if px >= 0 && py >= 0 && (px as u32) < image.width() && (py as u32) < image.height() {
                    let p = image.get_pixel_mut(px as u32, py as u32);
                    for k in 0..3 {
                        p[k] = (p[k] as f32 * (1.0 - coverage) + color[k] as f32 * coverage).round() as u8;
                    }
                }
            });
        }
    }
}

/// The width in pixels of `text` at `size`.
pub fn text_width(text: &str, size: f32) -> f32 {
    let Ok(font) = FontRef::try_from_slice(FONT) else { return 0.0 };
    let scaled = font.as_scaled(PxScale::from(size));
    text.chars().map(|c| scaled.h_advance(scaled.glyph_id(c))).sum()
}

/// A grid of equally sized cells with a title, column labels on top and row labels at the left.
pub fn contact_sheet(title: &str, columns: &[String], rows: &[String], cells: &[Vec<RgbImage>]) -> RgbImage {
    let (cell_w, cell_h) = cells.first().and_then(|r| r.first()).map_or((1, 1), |c| c.dimensions());
    let label = 22.0;
    let gap = 4;
    let left = rows.iter().map(|r| text_width(r, label) as u32).max().unwrap_or(0) + 16;
    let top = 2 * label as u32 + 24;
    let width = left + columns.len() as u32 * (cell_w + gap) + gap;
    let height = top + rows.len() as u32 * (cell_h + gap) + gap;
    let mut sheet = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
    draw_text(&mut sheet, title, 8.0, 6.0, label, [20, 20, 20]);
    for (c, name) in columns.iter().enumerate() {
        let x =
            left + c as u32 * (cell_w + gap) + (cell_w.saturating_sub(text_width(name, label) as u32)) / 2;
        draw_text(&mut sheet, name, x as f32, label + 14.0, label, [40, 40, 40]);
    }
    for (r, row) in cells.iter().enumerate() {
        let y = top + r as u32 * (cell_h + gap);
        if let Some(name) = rows.get(r) {
            draw_text(&mut sheet, name, 8.0, (y + cell_h / 2) as f32 - label / 2.0, label, [40, 40, 40]);
        }
        for (c, cell) in row.iter().enumerate() {
            let x = left + c as u32 * (cell_w + gap);
            image::imageops::overlay(&mut sheet, cell, x as i64, y as i64);
        }
    }
    sheet
}
