//! Lengths and normalization that stay finite at the extremes (lengths from
//! `1e-30` to `1e30` in `f32`, where `v·v` would underflow or overflow).

use crate::{Real, Vector3};

/// The length of `v`, without overflow or underflow of `v·v`.
///
/// Returns `0` for the zero vector and is exact to a few ulps for any finite `v`.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// // 1e30² overflows f32, the length does not:
/// assert_eq!(ilumina_lighting_math::length(Vec3::new(1e30, 0.0, 0.0)), 1e30);
/// assert_eq!(ilumina_lighting_math::length(Vec3::new(3e-30, 4e-30, 0.0)), 5e-30);
/// ```
#[inline]
#[must_use]
pub fn length<V: Vector3>(v: V) -> V::Scalar {
    let squared = v.dot(v);
    if squared > V::Scalar::SAFE_MIN_SQUARED && squared < V::Scalar::SAFE_MAX_SQUARED {
        return squared.sqrt();
    }
    let largest = v.max_abs_component();
    if largest == V::Scalar::ZERO || !largest.is_finite() {
        return largest;
    }
    let scaled = v / largest;
    largest * scaled.dot(scaled).sqrt()
}

/// `v / ‖v‖`, or `None` where `v` is zero or not finite.
///
/// Works for every finite non-zero `v`, however short or long.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// let n = ilumina_lighting_math::normalize(Vec3::new(0.0, 0.0, 1e-30)).unwrap();
/// assert_eq!(n, Vec3::Z);
/// assert!(ilumina_lighting_math::normalize(Vec3::ZERO).is_none());
/// ```
#[inline]
#[must_use]
pub fn normalize<V: Vector3>(v: V) -> Option<V> {
    let squared = v.dot(v);
    if squared > V::Scalar::SAFE_MIN_SQUARED && squared < V::Scalar::SAFE_MAX_SQUARED {
        return Some(v * (V::Scalar::ONE / squared.sqrt()));
    }
    let largest = v.max_abs_component();
    if !(largest > V::Scalar::ZERO) || !largest.is_finite() {
        return None;
    }
    let scaled = v / largest;
    Some(scaled / scaled.dot(scaled).sqrt())
}

/// [`normalize`] and [`length`] at once: `(v/‖v‖, ‖v‖)`, or `None` for zero or non-finite `v`.
#[inline]
#[must_use]
pub fn normalize_and_length<V: Vector3>(v: V) -> Option<(V, V::Scalar)> {
    let squared = v.dot(v);
    if squared > V::Scalar::SAFE_MIN_SQUARED && squared < V::Scalar::SAFE_MAX_SQUARED {
        let len = squared.sqrt();
        return Some((v * (V::Scalar::ONE / len), len));
    }
    let largest = v.max_abs_component();
    if !(largest > V::Scalar::ZERO) || !largest.is_finite() {
        return None;
    }
    let scaled = v / largest;
    let scaled_len = scaled.dot(scaled).sqrt();
    Some((scaled / scaled_len, largest * scaled_len))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3};

    #[test]
    fn length_of_extreme_vectors_in_f32() {
        assert_eq!(length(Vec3::ZERO), 0.0);
        assert_eq!(length(Vec3::new(3.0, 4.0, 0.0)), 5.0);
        // 1e30 squared is 1e60 > f32::MAX: the scaled path must be taken.
        approx::assert_relative_eq!(length(Vec3::new(1e30, 1e30, 0.0)), 1.414_213_6e30, max_relative = 1e-6);
        // 1e-30 squared is 1e-60, below f32's smallest subnormal.
        approx::assert_relative_eq!(length(Vec3::new(0.0, 3e-30, 4e-30)), 5e-30, max_relative = 1e-6);
        // subnormal components
        approx::assert_relative_eq!(length(Vec3::new(1e-40, 0.0, 0.0)), 1e-40, max_relative = 1e-3);
    }

    #[test]
    fn normalize_extremes() {
        for scale in [1e-30_f32, 1e-20, 1.0, 1e20, 1e30, 1e38] {
            let n = normalize(Vec3::new(1.0, 2.0, 2.0) * scale).unwrap();
            approx::assert_relative_eq!(n, Vec3::new(1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0), max_relative = 1e-6);
        }
        for scale in [1e-300_f64, 1.0, 1e300] {
            let n = normalize(DVec3::new(1.0, 2.0, 2.0) * scale).unwrap();
            approx::assert_relative_eq!(n, DVec3::new(1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0), max_relative = 1e-14);
        }
        assert!(normalize(Vec3::ZERO).is_none());
        assert!(normalize(Vec3::new(f32::NAN, 0.0, 0.0)).is_none());
        assert!(normalize(Vec3::new(f32::INFINITY, 0.0, 0.0)).is_none());
    }

    #[test]
    fn normalize_and_length_agree_with_the_parts() {
        let v = Vec3::new(1e-35, -2e-35, 2e-35);
        let (n, l) = normalize_and_length(v).unwrap();
        assert_eq!(Some(n), normalize(v));
        assert_eq!(l, length(v));
    }
}
