//! The images both renderers produce: the linear float [`Framebuffer`], the 8-bit
//! [`Rgba8Framebuffer`], and their output as PNG or EXR ([`ImageFormat`]).
//!
//! Their pixels are kept with their size (`pixels.len() == width × height`): they are built
//! by constructors and resized by [`Framebuffer::resize`], never assembled field by field.

use std::path::Path;

use glam::Vec3;

/// Which file format [`Framebuffer::save`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ImageFormat {
    /// 8-bit RGB PNG: clamped and quantised as [`lighting_math::quantize_8bit`].
    Png,
    /// 32-bit float RGB OpenEXR: linear and unclamped.
    Exr,
}

impl ImageFormat {
    /// The format a path's extension names (`.png`, `.exr`), if any.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "png" => Some(Self::Png),
            "exr" => Some(Self::Exr),
            _ => None,
        }
    }
}

/// A linear RGB image, row 0 at the top, values unclamped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Framebuffer {
    width: u32,
    height: u32,
    pixels: Vec<Vec3>,
}

impl Framebuffer {
    /// A framebuffer filled with `color`.
    #[must_use]
    pub fn new(width: u32, height: u32, color: Vec3) -> Self {
        Self { width, height, pixels: vec![color; width as usize * height as usize] }
    }

    /// A framebuffer of `pixels` (row-major, top row first), if there are `width × height`.
    #[must_use]
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<Vec3>) -> Option<Self> {
        (pixels.len() as u64 == width as u64 * height as u64).then_some(Self { width, height, pixels })
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, row-major, top row first.
    #[must_use]
    pub fn pixels(&self) -> &[Vec3] {
        &self.pixels
    }

    /// The pixels, to write (the size stays).
    pub fn pixels_mut(&mut self) -> &mut [Vec3] {
        &mut self.pixels
    }

    /// Gives the framebuffer the size `width × height`, new pixels `fill` (no allocation
    /// when the size is unchanged), and returns its pixels.
    pub fn resize(&mut self, width: u32, height: u32, fill: Vec3) -> &mut [Vec3] {
        self.width = width;
        self.height = height;
        self.pixels.resize(width as usize * height as usize, fill);
        &mut self.pixels
    }

    /// The pixel at column `x`, row `y`.
    #[inline]
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// 8-bit RGB: each channel clamped and quantised ([`lighting_math::quantize_8bit`]),
    /// after the sRGB transfer function if `srgb`.
    #[must_use]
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
    #[must_use]
    pub fn downsample_2x2(&self) -> Framebuffer {
        let mut out = Framebuffer::default();
        self.downsample_2x2_into(&mut out);
        out
    }

    /// [`Framebuffer::downsample_2x2`] into an existing framebuffer (no allocation when sized).
    pub fn downsample_2x2_into(&self, out: &mut Framebuffer) {
        let (w, h) = (self.width / 2, self.height / 2);
        let stride = self.width as usize;
        let pixels = out.resize(w, h, Vec3::ZERO);
        for y in 0..h as usize {
            for x in 0..w as usize {
                let i = 2 * y * stride + 2 * x;
                // Each quarter first: the same sum (a power of two scales exactly), and four
                // samples near f32::MAX do not overflow to infinity.
                let sum = self.pixels[i] * 0.25
                    + self.pixels[i + 1] * 0.25
                    + self.pixels[i + stride] * 0.25
                    + self.pixels[i + stride + 1] * 0.25;
                pixels[y * w as usize + x] = sum;
            }
        }
    }

    /// Makes every channel finite, as the lighting saturates ([defined at the extremes](lighting_math#defined-at-the-extremes)):
    /// `+∞` and NaN (which only sums and differences of values near `f32::MAX` produce) become
    /// `f32::MAX`, and `−∞` or a negative value 0. A frame with nothing to change is only read.
    pub fn saturate(&mut self) {
        if self.pixels.iter().all(|p| p.is_finite() && p.min_element() >= 0.0) {
            return;
        }
        for p in &mut self.pixels {
            for c in [&mut p.x, &mut p.y, &mut p.z] {
                *c = if c.is_nan() { f32::MAX } else { c.clamp(0.0, f32::MAX) };
            }
        }
    }

    /// Writes the image in `format` to `path` (directly: callers that must not clobber a
    /// file on failure write beside it and rename, as the `render` command does).
    pub fn save(&self, path: &Path, format: ImageFormat, srgb: bool) -> Result<(), image::ImageError> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
        self.write_to(&mut file, format, srgb)?;
        std::io::Write::flush(&mut file)?;
        Ok(())
    }

    /// Encodes the image in `format` into `writer`.
    pub fn write_to<W: std::io::Write + std::io::Seek>(
        &self,
        writer: &mut W,
        format: ImageFormat,
        srgb: bool,
    ) -> Result<(), image::ImageError> {
        match format {
            ImageFormat::Png => self.to_rgb8(srgb).write_to(writer, image::ImageFormat::Png),
            ImageFormat::Exr => {
                let floats: Vec<f32> = self.pixels.iter().flat_map(|p| p.to_array()).collect();
                let image = image::Rgb32FImage::from_raw(self.width, self.height, floats).unwrap_or_default();
                image.write_to(writer, image::ImageFormat::OpenExr)
            }
        }
    }
}

/// An 8-bit RGBA image (alpha 255), row 0 at the top, quantized as [`Framebuffer::to_rgb8`]
/// does.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rgba8Framebuffer {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 4]>,
}

impl Rgba8Framebuffer {
    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, row-major, top row first.
    #[must_use]
    pub fn pixels(&self) -> &[[u8; 4]] {
        &self.pixels
    }

    /// Gives the image the size `width × height`, new pixels `fill` (no allocation when the
    /// size is unchanged), and returns its pixels.
    pub fn resize(&mut self, width: u32, height: u32, fill: [u8; 4]) -> &mut [[u8; 4]] {
        self.width = width;
        self.height = height;
        self.pixels.resize(width as usize * height as usize, fill);
        &mut self.pixels
    }

    /// The image without alpha, for saving as PNG.
    #[must_use]
    pub fn to_rgb8(&self) -> image::RgbImage {
        let bytes = self.pixels.iter().flat_map(|p| [p[0], p[1], p[2]]).collect();
        image::RgbImage::from_raw(self.width, self.height, bytes).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_and_srgb() {
        let fb = Framebuffer::from_pixels(3, 1, vec![Vec3::splat(0.5), Vec3::splat(2.0), Vec3::splat(-1.0)])
            .unwrap();
        let linear = fb.to_rgb8(false);
        assert_eq!(linear.as_raw(), &[128, 128, 128, 255, 255, 255, 0, 0, 0]);
        let srgb = fb.to_rgb8(true);
        // srgb(0.5) = 0.7353569 → floor(187.52 + 0.5) = 188
        assert_eq!(srgb.get_pixel(0, 0)[0], 188);
    }

    #[test]
    fn huge_values_saturate_instead_of_overflowing() {
        let big = Vec3::splat(3e38);
        let mut image = Framebuffer::from_pixels(2, 2, vec![big; 4]).unwrap();
        assert_eq!(image.downsample_2x2().get(0, 0), big);
        image.pixels_mut()[0] = Vec3::new(f32::INFINITY, f32::NAN, f32::NEG_INFINITY);
        image.pixels_mut()[1] = Vec3::new(-1.0, 0.5, 2.0);
        image.saturate();
        assert_eq!(image.get(0, 0), Vec3::new(f32::MAX, f32::MAX, 0.0));
        assert_eq!(image.get(1, 0), Vec3::new(0.0, 0.5, 2.0));
        assert_eq!(image.get(0, 1), big);
    }

    #[test]
    fn downsample_averages() {
        let fb = Framebuffer::from_pixels(2, 2, vec![Vec3::ZERO, Vec3::ONE, Vec3::ONE, Vec3::ZERO]).unwrap();
        assert_eq!(fb.downsample_2x2().pixels(), &[Vec3::splat(0.5)]);
    }

    #[test]
    fn the_size_and_the_pixels_stay_together() {
        assert!(Framebuffer::from_pixels(2, 2, vec![Vec3::ZERO; 3]).is_none());
        let mut fb = Framebuffer::new(2, 2, Vec3::ONE);
        assert_eq!(fb.resize(3, 1, Vec3::ZERO).len(), 3);
        assert_eq!((fb.width(), fb.height(), fb.pixels().len()), (3, 1, 3));
    }
}
