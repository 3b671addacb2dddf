//! The linear float framebuffer and its conversion to 8-bit PNG or float EXR, the 8-bit
//! framebuffer, and [`Pixel`]: what the shading pass can write.

use std::path::Path;

use glam::Vec3;

use crate::lanes::{Mask, Vec3Lanes, LANES};

/// A pixel type the renderer writes: linear float ([`Vec3`]) or 8-bit RGBA (`[u8; 4]`).
pub trait Pixel: Copy + Send + Sync + 'static {
    /// The pixel for linear colour `c` (`srgb`: encode it, for 8-bit targets).
    fn from_linear(c: Vec3, srgb: bool) -> Self;
    /// Stores the first `out.len()` (at most [`LANES`]) lanes of `lanes`.
    fn store(lanes: &Vec3Lanes, srgb: bool, out: &mut [Self]);
    /// Stores lane `i` where `mask[i]` is set, for the first `out.len()` lanes.
    fn store_masked(lanes: &Vec3Lanes, srgb: bool, mask: &Mask, out: &mut [Self]);
}

impl Pixel for Vec3 {
    #[inline(always)]
    fn from_linear(c: Vec3, _srgb: bool) -> Self {
        c
    }

    #[inline(always)]
    fn store(lanes: &Vec3Lanes, _srgb: bool, out: &mut [Self]) {
        for (i, out) in out.iter_mut().enumerate() {
            *out = lanes.get(i);
        }
    }

    #[inline(always)]
    fn store_masked(lanes: &Vec3Lanes, _srgb: bool, mask: &Mask, out: &mut [Self]) {
        for (i, out) in out.iter_mut().enumerate() {
            if mask[i] != 0 {
                *out = lanes.get(i);
            }
        }
    }
}

/// `floor(255·clamp(c, 0, 1) + 0.5)`, NaN to 0: [`lighting_math::quantize_8bit`] in a form
/// that vectorizes.
#[inline(always)]
fn quantize(c: f32) -> u8 {
    let c = if c > 0.0 { c.min(1.0) } else { 0.0 };
    (c * 255.0 + 0.5) as u8
}

/// Linear lanes quantized and packed as little-endian RGBA through 32-bit integers, which
/// vectorizes (bytes one by one do not).
#[inline(always)]
fn pack(lanes: &Vec3Lanes) -> [u32; LANES] {
    // floor(255·c + 0.5) is an integer in [0, 255]; adding 2²³ puts it in the low bits of
    // the float's mantissa (exactly), which a bit cast reads without a conversion.
    let level = |c: f32| {
        let c = if c > 0.0 { c.min(1.0) } else { 0.0 };
        ((c * 255.0 + 0.5).floor() + 8_388_608.0).to_bits() & 0xff
    };
    let mut packed = [0u32; LANES];
    for i in 0..LANES {
        packed[i] = level(lanes.x[i]) | level(lanes.y[i]) << 8 | level(lanes.z[i]) << 16 | 0xff00_0000;
    }
    packed
}

impl Pixel for [u8; 4] {
    #[inline(always)]
    fn from_linear(c: Vec3, srgb: bool) -> Self {
        let encode = |c: f32| if srgb { lighting_math::srgb_encode(c) } else { c };
        [quantize(encode(c.x)), quantize(encode(c.y)), quantize(encode(c.z)), 255]
    }

    #[inline(always)]
    fn store(lanes: &Vec3Lanes, srgb: bool, out: &mut [Self]) {
        if srgb {
            for (i, out) in out.iter_mut().enumerate() {
                *out = Self::from_linear(lanes.get(i), true);
            }
            return;
        }
        for (out, packed) in out.iter_mut().zip(pack(lanes)) {
            *out = packed.to_le_bytes();
        }
    }

    #[inline(always)]
    fn store_masked(lanes: &Vec3Lanes, srgb: bool, mask: &Mask, out: &mut [Self]) {
        if srgb {
            for (i, out) in out.iter_mut().enumerate() {
                if mask[i] != 0 {
                    *out = Self::from_linear(lanes.get(i), true);
                }
            }
            return;
        }
        let packed = pack(lanes);
        let mut old = [0u32; LANES];
        for (old, out) in old.iter_mut().zip(out.iter()) {
            *old = u32::from_le_bytes(*out);
        }
        let mut new = [0u32; LANES];
        for i in 0..LANES {
            new[i] = if mask[i] != 0 { packed[i] } else { old[i] };
        }
        for (out, new) in out.iter_mut().zip(new) {
            *out = new.to_le_bytes();
        }
    }
}

/// An 8-bit RGBA image (alpha 255), row 0 at the top: what [`crate::Renderer::render_rgba8_into`]
/// writes, quantized as [`Framebuffer::to_rgb8`] does, in the shading pass itself.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rgba8Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub pixels: Vec<[u8; 4]>,
}

impl Rgba8Framebuffer {
    /// The image without alpha, for saving as PNG.
    pub fn to_rgb8(&self) -> image::RgbImage {
        let bytes = self.pixels.iter().flat_map(|p| [p[0], p[1], p[2]]).collect();
        image::RgbImage::from_raw(self.width, self.height, bytes).unwrap_or_default()
    }
}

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
