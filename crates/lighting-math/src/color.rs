//! Color output helpers: clamping, the contract's 8-bit quantisation, sRGB.

use crate::{Real, Vector3};

/// Clamps each channel into `[0, 1]`; NaN becomes `0`.
#[inline]
#[must_use]
pub fn clamp_color<V: Vector3>(color: V) -> V {
    let [r, g, b] = color.to_array();
    let one = V::Scalar::ONE;
    let zero = V::Scalar::ZERO;
    V::new(r.clamp_to(zero, one), g.clamp_to(zero, one), b.clamp_to(zero, one))
}

/// `floor(255·clamp(c, 0, 1) + 0.5)`: one channel to 8 bits, as the contract stores it.
///
/// ```
/// use ilumina_lighting_math::quantize_8bit;
/// assert_eq!(quantize_8bit(0.5_f32), 128); // 127.5 + 0.5 = 128
/// assert_eq!(quantize_8bit(2.0_f32), 255);
/// assert_eq!(quantize_8bit(-1.0_f64), 0);
/// assert_eq!(quantize_8bit(f32::NAN), 0);
/// ```
#[inline]
#[must_use]
pub fn quantize_8bit<S: Real>(channel: S) -> u8 {
    let c = channel.clamp_to(S::ZERO, S::ONE);
    let scaled = (c * S::from_f64(255.0) + S::from_f64(0.5)).floor();
    scaled.to_f64() as u8
}

/// The sRGB transfer function (linear → encoded), for one channel in `[0, 1]`.
///
/// ```
/// assert_eq!(ilumina_lighting_math::srgb_encode(0.0_f64), 0.0);
/// assert!((ilumina_lighting_math::srgb_encode(0.5_f64) - 0.735356983).abs() < 1e-8);
/// ```
#[inline]
#[must_use]
pub fn srgb_encode<S: Real>(linear: S) -> S {
    let c = linear.clamp_to(S::ZERO, S::ONE);
    if c <= S::from_f64(0.003_130_8) {
        c * S::from_f64(12.92)
    } else {
        S::from_f64(1.055) * c.powf(S::from_f64(1.0 / 2.4)) - S::from_f64(0.055)
    }
}

/// The inverse sRGB transfer function (encoded → linear), for one channel in `[0, 1]`.
#[inline]
#[must_use]
pub fn srgb_decode<S: Real>(encoded: S) -> S {
    let c = encoded.clamp_to(S::ZERO, S::ONE);
    if c <= S::from_f64(0.040_45) {
        c / S::from_f64(12.92)
    } else {
        ((c + S::from_f64(0.055)) / S::from_f64(1.055)).powf(S::from_f64(2.4))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_follows_the_contract() {
        // floor(255·c + 0.5) for c = k/255 round-trips exactly
        for k in 0..=255u8 {
            assert_eq!(quantize_8bit(k as f32 / 255.0), k);
            assert_eq!(quantize_8bit(k as f64 / 255.0), k);
        }
        // half-way: 0.5/255 → floor(0.5 + 0.5) = 1
        assert_eq!(quantize_8bit(0.5_f64 / 255.0), 1);
        assert_eq!(quantize_8bit(0.49_f64 / 255.0), 0);
        assert_eq!(quantize_8bit(f64::INFINITY), 255);
    }

    #[test]
    fn srgb_round_trips() {
        for k in 0..=100 {
            let c = k as f64 / 100.0;
            assert!((srgb_decode(srgb_encode(c)) - c).abs() < 1e-12);
        }
        // the linear segment and the curve meet at 0.0031308
        let below = srgb_encode(0.003_130_8_f64);
        assert!((below - 0.040_45).abs() < 1e-4);
    }

    #[test]
    fn clamp_color_handles_nan() {
        let c = clamp_color(glam::Vec3::new(f32::NAN, 2.0, -1.0));
        assert_eq!(c, glam::Vec3::new(0.0, 1.0, 0.0));
    }
}
