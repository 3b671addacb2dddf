//! The linear float framebuffer and its conversion to 8-bit PNG or float EXR.

use std::path::Path;

use glam::Vec3;

/// A linear RGB image, row 0 at the top, values unclamped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub pixels: Vec<Vec3>,
}

/// Which file format [`Framebuffer::save`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    /// 8-bit RGB PNG: clamped and quantised as [`lighting_math::quantize_8bit`].
    Png,
    /// 32-bit float RGB OpenEXR: linear and unclamped.
    Exr,
}

impl ImageFormat {
    /// The format a path's extension names (`.png`, `.exr`), if any.
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Self::Png),
            "exr" => Some(Self::Exr),
            _ => None,
        }
    }
}

impl Framebuffer {
    /// A framebuffer filled with `colour`.
    pub fn new(width: u32, height: u32, colour: Vec3) -> Self {
        Self { width, height, pixels: vec![colour; width as usize * height as usize] }
    }

    /// The pixel at column `x`, row `y`.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// 8-bit RGB: each channel clamped to `[0, 1]`, optionally sRGB-encoded, stored as
    /// `floor(255·c + 0.5)` (SPEC §1).
    pub fn to_rgb8(&self, srgb: bool) -> image::RgbImage {
        let mut bytes = Vec::with_capacity(self.pixels.len() * 3);
        for p in &self.pixels {
            for c in p.to_array() {
                let c = if srgb { lighting_math::srgb_encode(c) } else { c };
                bytes.push(lighting_math::quantize_8bit(c));
            }
        }
        image::RgbImage::from_raw(self.width, self.height, bytes).unwrap_or_default()
    }

    /// The 2×2 box average (for 4 samples per pixel rendered at twice the size).
    pub fn downsample_2x2(&self) -> Framebuffer {
        let (w, h) = (self.width / 2, self.height / 2);
        let mut out = Framebuffer::new(w, h, Vec3::ZERO);
        self.downsample_2x2_into(&mut out);
        out
    }

    /// [`Framebuffer::downsample_2x2`] into an existing framebuffer (no allocation when sized).
    pub fn downsample_2x2_into(&self, out: &mut Framebuffer) {
        let (w, h) = (self.width / 2, self.height / 2);
        out.width = w;
        out.height = h;
        out.pixels.resize(w as usize * h as usize, Vec3::ZERO);
        let stride = self.width as usize;
        for y in 0..h as usize {
            for x in 0..w as usize {
                let i = 2 * y * stride + 2 * x;
                let sum = self.pixels[i]
                    + self.pixels[i + 1]
                    + self.pixels[i + stride]
                    + self.pixels[i + stride + 1];
                out.pixels[y * w as usize + x] = sum * 0.25;
            }
        }
    }

    /// Writes the image in `format` to `path` (directly: callers that must not clobber a
    /// file on failure write beside it and rename, as the `render` command does).
    pub fn save(&self, path: &Path, format: ImageFormat, srgb: bool) -> Result<(), image::ImageError> {
        match format {
            ImageFormat::Png => self.to_rgb8(srgb).save_with_format(path, image::ImageFormat::Png),
            ImageFormat::Exr => {
                let floats: Vec<f32> = self.pixels.iter().flat_map(|p| p.to_array()).collect();
                let image = image::Rgb32FImage::from_raw(self.width, self.height, floats).unwrap_or_default();
                image.save_with_format(path, image::ImageFormat::OpenExr)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_and_srgb() {
        let fb = Framebuffer {
            width: 3,
            height: 1,
            pixels: vec![Vec3::splat(0.5), Vec3::splat(2.0), Vec3::splat(-1.0)],
        };
        let linear = fb.to_rgb8(false);
        assert_eq!(linear.as_raw(), &[128, 128, 128, 255, 255, 255, 0, 0, 0]);
        let srgb = fb.to_rgb8(true);
        // srgb(0.5) = 0.7353569 → floor(187.52 + 0.5) = 188
        assert_eq!(srgb.get_pixel(0, 0)[0], 188);
    }

    #[test]
    fn downsample_averages() {
        let fb =
            Framebuffer { width: 2, height: 2, pixels: vec![Vec3::ZERO, Vec3::ONE, Vec3::ONE, Vec3::ZERO] };
        assert_eq!(fb.downsample_2x2().pixels, vec![Vec3::splat(0.5)]);
    }
}
