//! Decoded textures and bilinear sampling with repeat.

use std::path::Path;
use std::sync::Arc;

use glam::{Vec2, Vec3};

use crate::MeshError;

/// An RGB texture decoded to linear floats (`byte / 255`, as the lesson's OpenGL reads it).
///
/// Row 0 is the image's top row, which is where `v = 0` samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major texels, top row first.
    pub texels: Arc<Vec<Vec3>>,
    /// Where it was read from, if a file.
    pub source: Option<std::path::PathBuf>,
}

impl Texture {
    /// Builds a texture from texels (row-major, top row first).
    pub fn new(width: u32, height: u32, texels: Vec<Vec3>) -> Result<Self, MeshError> {
        if width == 0 || height == 0 || texels.len() != width as usize * height as usize {
            return Err(MeshError::element(
                "texture",
                format!("{} texels do not make a {width}×{height} image", texels.len()),
            ));
        }
        Ok(Self { width, height, texels: Arc::new(texels), source: None })
    }

    /// Reads and decodes an image file (PNG or JPEG).
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let bytes =
            std::fs::read(path).map_err(|e| MeshError::file(path, format!("cannot read texture: {e}")))?;
        let mut texture = Self::decode(&bytes).map_err(|e| e.in_file(path))?;
        texture.source = Some(path.to_path_buf());
        Ok(texture)
    }

    /// Decodes an image held in memory.
    pub fn decode(bytes: &[u8]) -> Result<Self, MeshError> {
        let image = image::load_from_memory(bytes)
            .map_err(|e| MeshError::element("texture", format!("not a readable image: {e}")))?;
        Self::from_rgb8(image.to_rgb8())
    }

    /// Converts an 8-bit RGB image.
    pub fn from_rgb8(image: image::RgbImage) -> Result<Self, MeshError> {
        let (width, height) = image.dimensions();
        let texels = image
            .pixels()
            .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) * (1.0 / 255.0))
            .collect();
        Self::new(width, height, texels)
    }

    /// The texel at integer coordinates, wrapping (repeat).
    #[inline]
    pub fn texel(&self, x: i64, y: i64) -> Vec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        self.texels[y * self.width as usize + x]
    }

    /// Bilinear sample at `uv` with repeat wrapping; texel centres at `(i + 0.5) / size`.
    ///
    /// A non-finite `uv` samples texel (0, 0).
    #[inline]
    pub fn sample_bilinear(&self, uv: Vec2) -> Vec3 {
        if !uv.is_finite() {
            return self.texels[0];
        }
        // Wrap first, in f64, so that huge coordinates keep their fraction.
        let u = (uv.x as f64).rem_euclid(1.0) * self.width as f64 - 0.5;
        let v = (uv.y as f64).rem_euclid(1.0) * self.height as f64 - 0.5;
        let (x0, y0) = (u.floor(), v.floor());
        let (fx, fy) = ((u - x0) as f32, (v - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), fx);
        let bottom = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker() -> Texture {
        // 2×2: top row black, white; bottom row red, green
        Texture::new(2, 2, vec![Vec3::ZERO, Vec3::ONE, Vec3::X, Vec3::Y]).unwrap()
    }

    #[test]
    fn texel_centres_sample_exactly() {
        let t = checker();
        assert_eq!(t.sample_bilinear(Vec2::new(0.25, 0.25)), Vec3::ZERO);
        assert_eq!(t.sample_bilinear(Vec2::new(0.75, 0.25)), Vec3::ONE);
        assert_eq!(t.sample_bilinear(Vec2::new(0.25, 0.75)), Vec3::X);
        assert_eq!(t.sample_bilinear(Vec2::new(0.75, 0.75)), Vec3::Y);
    }

    #[test]
    fn bilinear_midpoint_and_repeat() {
        let t = checker();
        // midway between the two top texels: (0 + 1)/2
        assert_eq!(t.sample_bilinear(Vec2::new(0.5, 0.25)), Vec3::splat(0.5));
        // u = 0 lies between texel 1 (wrapped) and texel 0
        assert_eq!(t.sample_bilinear(Vec2::new(0.0, 0.25)), Vec3::splat(0.5));
        // repeat: u + 3 samples the same
        assert_eq!(t.sample_bilinear(Vec2::new(3.25, -0.75)), t.sample_bilinear(Vec2::new(0.25, 0.25)));
        assert_eq!(t.sample_bilinear(Vec2::new(f32::NAN, 0.0)), Vec3::ZERO);
    }

    #[test]
    fn not_an_image_is_an_error() {
        let e = Texture::decode(b"definitely not a png").unwrap_err();
        assert!(e.message.contains("not a readable image"), "{e}");
    }
}
