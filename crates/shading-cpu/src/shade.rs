//! The pixel-shading pass: one lit colour per covered pixel of the visibility buffer,
//! with kernels specialised (const generics) to what the scene needs.

use glam::{Vec2, Vec3};
use lighting_math::LightSet;

use crate::raster::Triangle;
use crate::vertex::layout;

/// Everything the shading pass of one frame reads.
pub struct ShadeInputs<'a> {
    /// Set-up triangles, indexed by the visibility buffer.
    pub triangles: &'a [Triangle],
    /// The scene (for the parts' materials and textures).
    pub scene: &'a scene::Scene,
    /// `(object, part)` of each [`Triangle::part`].
    pub parts: &'a [(u32, u32)],
    /// Lights sorted by type.
    pub lights: &'a LightSet,
    /// The eye position.
    pub eye: Vec3,
    /// The clear colour, written where no triangle covers a pixel.
    pub background: Vec3,
}

/// Which model a kernel implements.
pub mod model {
    /// Flat: the triangle's colour.
    pub const FLAT: u8 = 0;
    /// Gouraud: the interpolated vertex colour.
    pub const GOURAUD: u8 = 1;
    /// Phong: the equation per pixel.
    pub const PHONG: u8 = 2;
}

#[inline(always)]
fn interpolate3(t: &Triangle, w: &[f32; 3], at: usize) -> Vec3 {
    let a = |k: usize| Vec3::new(t.attributes[k][at], t.attributes[k][at + 1], t.attributes[k][at + 2]);
    a(0) * w[0] + a(1) * w[1] + a(2) * w[2]
}

#[inline(always)]
fn interpolate2(t: &Triangle, w: &[f32; 3], at: usize) -> Vec2 {
    let a = |k: usize| Vec2::new(t.attributes[k][at], t.attributes[k][at + 1]);
    a(0) * w[0] + a(1) * w[1] + a(2) * w[2]
}

/// Shades the band's pixels: `ids` and `colours` are the band's rows, starting at row
/// `band_start`, `width` pixels each. Uncovered pixels (`u32::MAX`) get the background.
#[inline(never)]
pub fn shade_band<
    const MODEL: u8,
    const TEXTURE: bool,
    const SPECULAR: bool,
    const ATTENUATION: bool,
    const BLINN: bool,
>(
    inputs: &ShadeInputs,
    band_start: i32,
    width: usize,
    ids: &[u32],
    colours: &mut [Vec3],
) {
    for (row, (ids, colours)) in ids.chunks_exact(width).zip(colours.chunks_exact_mut(width)).enumerate() {
        let y = band_start + row as i32;
        for (x, (&id, colour)) in ids.iter().zip(colours.iter_mut()).enumerate() {
            if id == u32::MAX {
                *colour = inputs.background;
                continue;
            }
            *colour = shade_pixel::<MODEL, TEXTURE, SPECULAR, ATTENUATION, BLINN>(inputs, id, x as i32, y);
        }
    }
}

/// The lit colour of one covered pixel.
#[inline(always)]
fn shade_pixel<
    const MODEL: u8,
    const TEXTURE: bool,
    const SPECULAR: bool,
    const ATTENUATION: bool,
    const BLINN: bool,
>(
    inputs: &ShadeInputs,
    id: u32,
    x: i32,
    y: i32,
) -> Vec3 {
    let t = &inputs.triangles[id as usize];
    let needs_weights = MODEL != model::FLAT || TEXTURE;
    let w = if needs_weights { t.weights_at(x, y) } else { [0.0; 3] };
    let (o, p) = inputs.parts[t.part as usize];
    let part = &inputs.scene.objects[o as usize].parts[p as usize];
    let mut lit = match MODEL {
        model::FLAT => t.flat_colour,
        model::GOURAUD => interpolate3(t, &w, layout::COLOUR),
        _ => {
            let p = interpolate3(t, &w, layout::POSITION);
            let n = interpolate3(t, &w, layout::NORMAL);
            let c = interpolate3(t, &w, layout::COLOUR);
            inputs.lights.shade_with::<SPECULAR, ATTENUATION, BLINN>(&part.material, p, n, inputs.eye, c)
        }
    };
    if TEXTURE {
        if let Some(texture) = &part.texture {
            lit *= texture.sample_bilinear(interpolate2(t, &w, layout::UV));
        }
    }
    lit
}

/// A shading kernel: one instantiation of [`shade_band`].
pub type Kernel = fn(&ShadeInputs, i32, usize, &[u32], &mut [Vec3]);

/// Picks the kernel for a model, texturing and the light summary: only the terms the scene
/// needs are compiled into it.
pub fn select_kernel(model: u8, texture: bool, specular: bool, attenuation: bool, blinn: bool) -> Kernel {
    macro_rules! pick {
        ($m:expr, $t:expr) => {
            match (specular, attenuation, blinn) {
                (false, false, _) => shade_band::<$m, $t, false, false, false>,
                (false, true, _) => shade_band::<$m, $t, false, true, false>,
                (true, false, false) => shade_band::<$m, $t, true, false, false>,
                (true, true, false) => shade_band::<$m, $t, true, true, false>,
                (true, false, true) => shade_band::<$m, $t, true, false, true>,
                (true, true, true) => shade_band::<$m, $t, true, true, true>,
            }
        };
    }
    match (model, texture) {
        (model::FLAT, false) => shade_band::<{ model::FLAT }, false, false, false, false>,
        (model::FLAT, true) => shade_band::<{ model::FLAT }, true, false, false, false>,
        (model::GOURAUD, false) => shade_band::<{ model::GOURAUD }, false, false, false, false>,
        (model::GOURAUD, true) => shade_band::<{ model::GOURAUD }, true, false, false, false>,
        (_, false) => pick!({ model::PHONG }, false),
        (_, true) => pick!({ model::PHONG }, true),
    }
}
