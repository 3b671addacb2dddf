//! Decoded textures: 8-bit RGB texels, bilinear sampling with repeat (the lesson's
//! `GL_LINEAR`, `GL_REPEAT`) and, on request, trilinear sampling over a mip chain
//! (`GL_LINEAR_MIPMAP_LINEAR`).

use std::path::Path;
use std::sync::{Arc, OnceLock};

use glam::{Vec2, Vec3};

use crate::input::{read_input, Budget};
use crate::MeshError;

/// One level of a texture: 8-bit RGB texels, row-major, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MipLevel {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width × height` texels.
    pub texels: Vec<[u8; 3]>,
}

impl MipLevel {
    /// The texel at integer coordinates, wrapping (repeat), as linear floats (`byte / 255`).
    #[inline]
    fn texel(&self, x: i64, y: i64) -> Vec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        let [r, g, b] = self.texels[y * self.width as usize + x];
        Vec3::new(r as f32, g as f32, b as f32) * (1.0 / 255.0)
    }

    /// Bilinear sample with repeat; texel centres at `(i + 0.5) / size`.
    #[inline]
    fn bilinear(&self, uv: Vec2) -> Vec3 {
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

    /// The next smaller level: each texel the mean of (up to) a 2×2 block, rounded.
    fn half(&self) -> MipLevel {
        let (width, height) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                let mut sum = [0u32; 3];
                let mut n = 0;
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let (sx, sy) = ((2 * x + dx).min(self.width - 1), (2 * y + dy).min(self.height - 1));
                    let t = self.texels[(sy * self.width + sx) as usize];
                    for c in 0..3 {
                        sum[c] += t[c] as u32;
                    }
                    n += 1;
                }
                texels.push(sum.map(|s| ((s + n / 2) / n) as u8));
            }
        }
        MipLevel { width, height, texels }
    }
}

/// An RGB texture: 8-bit texels (3 bytes each), read as linear floats `byte / 255`, as the
/// lesson's OpenGL reads them. Row 0 is the image's top row, which is where `v = 0` samples.
///
/// Its mip chain is built on first use by [`Texture::sample_trilinear`] or
/// [`Texture::levels`] and shared by the clones.
#[derive(Clone, Debug)]
pub struct Texture {
    base: Arc<MipLevel>,
    smaller: Arc<OnceLock<Vec<MipLevel>>>,
    /// Where it was read from, if a file.
    pub source: Option<std::path::PathBuf>,
}

impl PartialEq for Texture {
    fn eq(&self, other: &Self) -> bool {
        self.base == other.base && self.source == other.source
    }
}

/// How large an image may be before it is decoded: each side at most this.
pub const MAX_TEXTURE_SIDE: u32 = 32_768;

impl Texture {
    /// Whether `other` is a clone of this texture (the same decoded image in memory), which a
    /// renderer may upload once: cheaper than comparing texels.
    #[must_use]
    pub fn same_image(&self, other: &Texture) -> bool {
        Arc::ptr_eq(&self.base, &other.base)
    }

    /// Builds a texture from 8-bit texels (row-major, top row first).
    pub fn new(width: u32, height: u32, texels: Vec<[u8; 3]>) -> Result<Self, MeshError> {
        if width == 0 || height == 0 || texels.len() as u64 != width as u64 * height as u64 {
            return Err(MeshError::element(
                "texture",
                format!("{} texels do not make a {width}×{height} image", texels.len()),
            ));
        }
        Ok(Self {
            base: Arc::new(MipLevel { width, height, texels }),
            smaller: Arc::new(OnceLock::new()),
            source: None,
        })
    }

    /// Builds a texture from linear colors in `[0, 1]`, rounded to 8 bits.
    pub fn from_linear(width: u32, height: u32, colors: &[Vec3]) -> Result<Self, MeshError> {
        let byte = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
        Self::new(width, height, colors.iter().map(|c| [byte(c.x), byte(c.y), byte(c.z)]).collect())
    }

    /// Width in texels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.base.width
    }

    /// Height in texels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.base.height
    }

    /// The texels of level 0.
    #[must_use]
    pub fn texels(&self) -> &[[u8; 3]] {
        &self.base.texels
    }

    /// The memory a texture of this size takes, in bytes, with its mip chain (4/3 of the
    /// texels) if `mipmapped`.
    #[must_use]
    pub fn bytes_for(width: u32, height: u32, mipmapped: bool) -> u64 {
        let texels = width as u64 * height as u64 * 3;
        if mipmapped {
            texels + texels / 3 + 64
        } else {
            texels
        }
    }

    /// Reads and decodes an image file (PNG or JPEG) within `budget`: the file must be a
    /// regular file, and its dimensions are read and counted before it is decoded.
    pub fn load(path: &Path, budget: &Budget) -> Result<Self, MeshError> {
        let bytes = read_input(path, budget, "texture")?;
        let length = bytes.len() as u64;
        let decoded = Self::decode(&bytes, budget).map_err(|e| e.in_file(path));
        drop(bytes);
        budget.release(length);
        let mut texture = decoded?;
        texture.source = Some(path.to_path_buf());
        Ok(texture)
    }

    /// Decodes an image held in memory within `budget`: its header is read first, and an
    /// image whose texels (with their mip chain) do not fit is refused before decoding; the
    /// decoder's own allocations are capped too. Without the crate's `textures` feature, every
    /// image is refused with an error that says so (loaders then go on untextured).
    #[cfg(not(feature = "textures"))]
    pub fn decode(_bytes: &[u8], _budget: &Budget) -> Result<Self, MeshError> {
        Err(MeshError::element(
            "texture",
            "images are not decoded by this build (ilumina-mesh's `textures` feature is off)",
        ))
    }

    /// Decodes an image held in memory within `budget`: its header is read first, and an
    /// image whose texels (with their mip chain) do not fit is refused before decoding; the
    /// decoder's own allocations are capped too.
    #[cfg(feature = "textures")]
    pub fn decode(bytes: &[u8], budget: &Budget) -> Result<Self, MeshError> {
        let not_readable =
            |e: image::ImageError| MeshError::element("texture", format!("not a readable image: {e}"));
        let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| MeshError::element("texture", format!("not a readable image: {e}")))?;
        let (width, height) = reader.into_dimensions().map_err(not_readable)?;
        if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(MeshError::element(
                "texture",
                format!("{width}×{height} is not a usable image size (each side 1 to {MAX_TEXTURE_SIDE})"),
            ));
        }
        let keep = Self::bytes_for(width, height, true);
        // While decoding: the decoder's buffer (up to 16 bytes a texel, 16-bit RGBA) and ours.
        let decoding = width as u64 * height as u64 * 16;
        let what = format!("a {width}×{height} texture");
        budget.reserve(keep, &what).map_err(|e| MeshError::element("texture", e.to_string()))?;
        let transient = budget.reserve(decoding, format!("decoding {what}"));
        if let Err(e) = transient {
            budget.release(keep);
            return Err(MeshError::element("texture", e.to_string()));
        }
        reader = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| MeshError::element("texture", format!("not a readable image: {e}")))?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_TEXTURE_SIDE);
        limits.max_image_height = Some(MAX_TEXTURE_SIDE);
        limits.max_alloc = Some(decoding);
        reader.limits(limits);
        let decoded = reader.decode().map_err(not_readable);
        budget.release(decoding);
        let image = decoded.inspect_err(|_| budget.release(keep))?;
        Self::from_rgb8(image.to_rgb8())
    }

    /// Converts an 8-bit RGB image (the `textures` feature).
    #[cfg(feature = "textures")]
    pub fn from_rgb8(image: image::RgbImage) -> Result<Self, MeshError> {
        let (width, height) = image.dimensions();
        let texels = image.pixels().map(|p| p.0).collect();
        Self::new(width, height, texels)
    }

    /// The texel at integer coordinates of level 0, wrapping (repeat).
    #[inline]
    #[must_use]
    pub fn texel(&self, x: i64, y: i64) -> Vec3 {
        self.base.texel(x, y)
    }

    /// Bilinear sample at `uv` with repeat wrapping; texel centres at `(i + 0.5) / size`.
    ///
    /// A non-finite `uv` samples texel (0, 0).
    #[inline]
    #[must_use]
    pub fn sample_bilinear(&self, uv: Vec2) -> Vec3 {
        if !uv.is_finite() {
            return self.texel(0, 0);
        }
        self.base.bilinear(uv)
    }

    /// Every level, largest first: level 0 and its mip chain down to 1×1 (built on first
    /// use). Each level halves the one before (rounding down, at least 1), each texel the
    /// rounded mean of a 2×2 block.
    pub fn levels(&self) -> impl Iterator<Item = &MipLevel> {
        std::iter::once(&*self.base).chain(self.smaller_levels().iter())
    }

    /// Levels 1 and smaller.
    fn smaller_levels(&self) -> &[MipLevel] {
        self.smaller.get_or_init(|| {
            let mut levels: Vec<MipLevel> = Vec::new();
            loop {
                let last = levels.last().unwrap_or(&self.base);
                if last.width == 1 && last.height == 1 {
                    return levels;
                }
                let next = last.half();
                levels.push(next);
            }
        })
    }

    /// The level of detail for a pixel whose texture coordinates change by `du_dx` along a
    /// row and `du_dy` down a column: `log2` of the larger footprint in texels.
    #[inline]
    #[must_use]
    pub fn level_of_detail(&self, du_dx: Vec2, du_dy: Vec2) -> f32 {
        let size = Vec2::new(self.width() as f32, self.height() as f32);
        let footprint = (du_dx * size).length().max((du_dy * size).length());
        if footprint.is_finite() && footprint > 0.0 {
            footprint.log2()
        } else {
            0.0
        }
    }

    /// Trilinear sample (`GL_LINEAR_MIPMAP_LINEAR`): bilinear in the two levels around
    /// `level_of_detail`, blended; at or below 0 (magnification), bilinear in level 0.
    #[inline]
    #[must_use]
    pub fn sample_trilinear(&self, uv: Vec2, level_of_detail: f32) -> Vec3 {
        if !uv.is_finite() {
            return self.texel(0, 0);
        }
        if !(level_of_detail > 0.0) {
            return self.base.bilinear(uv);
        }
        let smaller = self.smaller_levels();
        let level = |i: usize| if i == 0 { &*self.base } else { &smaller[i - 1] };
        let lod = level_of_detail.min(smaller.len() as f32);
        let low = lod.floor() as usize;
        let fraction = lod - low as f32;
        let a = level(low).bilinear(uv);
        if fraction == 0.0 {
            return a;
        }
        a.lerp(level((low + 1).min(smaller.len())).bilinear(uv), fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker() -> Texture {
        // 2×2: top row black, white; bottom row red, green
        Texture::new(2, 2, vec![[0, 0, 0], [255, 255, 255], [255, 0, 0], [0, 255, 0]]).unwrap()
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
    fn the_mip_chain_halves_down_to_one_texel() {
        let t = Texture::new(5, 3, vec![[200, 100, 0]; 15]).unwrap();
        let sizes: Vec<(u32, u32)> = t.levels().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(5, 3), (2, 1), (1, 1)]);
        // A uniform image stays uniform at every level.
        assert!(t.levels().all(|l| l.texels.iter().all(|&c| c == [200, 100, 0])));
        // The checker averages to its mean at the top.
        let top = checker().levels().last().unwrap().texels[0];
        assert_eq!(top, [128, 128, 64]);
    }

    #[test]
    fn trilinear_blends_levels_by_the_footprint() {
        let t = checker();
        let uv = Vec2::new(0.25, 0.25);
        // One texel per pixel or less: level 0, as bilinear.
        assert_eq!(t.sample_trilinear(uv, t.level_of_detail(Vec2::new(0.5, 0.0), Vec2::ZERO)), Vec3::ZERO);
        // Two texels per pixel: level 1 (the 1×1 mean).
        let mean = t.levels().last().unwrap().texels[0].map(|c| c as f32 / 255.0);
        assert_eq!(t.sample_trilinear(uv, 1.0), Vec3::from_array(mean));
        // Half way: the average of both.
        let half = t.sample_trilinear(uv, 0.5);
        assert!((half - Vec3::from_array(mean) * 0.5).abs().max_element() < 1e-6, "{half}");
        assert_eq!(t.level_of_detail(Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.5)), 1.0);
    }

    #[test]
    #[cfg(feature = "textures")]
    fn not_an_image_is_an_error() {
        let e = Texture::decode(b"definitely not a png", &Budget::default()).unwrap_err();
        assert!(e.message.contains("not a readable image"), "{e}");
    }

    #[test]
    #[cfg(not(feature = "textures"))]
    fn without_the_textures_feature_an_image_is_refused_by_name() {
        let e = Texture::decode(b"\x89PNG", &Budget::default()).unwrap_err();
        assert!(e.message.contains("`textures` feature"), "{e}");
    }

    #[test]
    #[cfg(feature = "textures")]
    fn an_image_too_large_for_the_budget_is_refused_before_decoding() {
        // A valid PNG header declaring 20000×20000, with no pixel data at all.
        let mut png = Vec::new();
        let encoder = image::codecs::png::PngEncoder::new(&mut png);
        use image::ImageEncoder;
        encoder.write_image(&[0u8; 3 * 64 * 64], 64, 64, image::ExtendedColorType::Rgb8).unwrap();
        // Patch the IHDR's width and height (bytes 16..24) to 20000 (CRC left stale: the
        // header is refused by size before the decoder checks it).
        png[16..20].copy_from_slice(&20000u32.to_be_bytes());
        png[20..24].copy_from_slice(&20000u32.to_be_bytes());
        let budget = Budget::new(50 << 20);
        let e = Texture::decode(&png, &budget).unwrap_err();
        assert_eq!(budget.used(), 0);
        assert!(e.message.contains("20000×20000") || e.message.contains("not a readable image"), "{e}");
    }
}
