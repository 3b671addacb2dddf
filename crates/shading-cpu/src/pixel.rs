//! [`Pixel`]: what the shading pass can write, a linear float or an 8-bit RGBA pixel of the
//! scene crate's [`Framebuffer`](scene::Framebuffer) and
//! [`Rgba8Framebuffer`](scene::Rgba8Framebuffer).

use glam::Vec3;

use crate::light_lanes::{Mask, Vec3Lanes, LANES};

/// A pixel type the renderer writes: linear float ([`Vec3`]) or 8-bit RGBA (`[u8; 4]`).
pub trait Pixel: Copy + Send + Sync + 'static {
    /// The pixel for linear color `c` (`srgb`: encode it, for 8-bit targets).
    fn from_linear(c: Vec3, srgb: bool) -> Self;
    /// Stores the first `out.len()` (at most [`LANES`]) lanes of `lanes`.
    fn store(lanes: &Vec3Lanes, srgb: bool, out: &mut [Self]);
    /// Stores lane `i` where `mask[i]` is set, for the first `out.len()` lanes.
    fn store_masked(lanes: &Vec3Lanes, srgb: bool, mask: &Mask, out: &mut [Self]);
    /// Stores lane `i` at `out[indices[i]]`, for the first `indices.len()` (at most
    /// [`LANES`]) lanes; an index past `out` is skipped.
    fn store_at(lanes: &Vec3Lanes, srgb: bool, indices: &[u32], out: &mut [Self]);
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

    #[inline(always)]
    fn store_at(lanes: &Vec3Lanes, _srgb: bool, indices: &[u32], out: &mut [Self]) {
        for (i, &k) in indices.iter().enumerate() {
            if let Some(out) = out.get_mut(k as usize) {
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
    fn store_at(lanes: &Vec3Lanes, srgb: bool, indices: &[u32], out: &mut [Self]) {
        if srgb {
            for (i, &k) in indices.iter().enumerate() {
                if let Some(out) = out.get_mut(k as usize) {
                    *out = Self::from_linear(lanes.get(i), true);
                }
            }
            return;
        }
        for (&k, packed) in indices.iter().zip(pack(lanes)) {
            if let Some(out) = out.get_mut(k as usize) {
                *out = packed.to_le_bytes();
            }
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
        // A whole chunk of lanes (all but a row's last pixels): fixed-size loads, blends and
        // stores, where a loop over a slice's length stays scalar.
        // (A bitwise blend: a select here becomes a load from one of two addresses per lane.)
        if let Ok(out) = <&mut [Self; LANES]>::try_from(&mut *out) {
            *out = crate::simd::blend(mask, &packed, &out.map(u32::from_le_bytes)).map(u32::to_le_bytes);
            return;
        }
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
