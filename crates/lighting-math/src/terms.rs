//! Each term of [the equation](crate#the-lighting-equation), usable on its own.

use crate::{normalize, normalize_and_length, Attenuation, Real, SpotCone, Vector3};

/// The floor under the attenuation denominator `kc + kl·d + kq·d²`, so that
/// `f_att ≤ 1e6` even with `kc = 0` and the light at the surface (`d → 0`).
pub const ATTENUATION_FLOOR: f64 = 1.0e-6;

/// `f_att = 1 / max(kc + kl·d + kq·d², 1e-6)`: the distance attenuation of a point or spot light.
///
/// Finite for every `d ≥ 0` up to `1e30` and beyond: a term whose coefficient is zero is
/// skipped (so `0·∞` never appears) and an infinite denominator gives `0`.
///
/// ```
/// use ilumina_lighting_math::{attenuation, Attenuation};
/// let k = Attenuation::new(1.0_f64, 0.5, 0.25).unwrap();
/// // 1 / (1 + 0.5·2 + 0.25·4) = 1/3
/// assert!((attenuation(2.0, &k) - 1.0 / 3.0).abs() < 1e-15);
/// assert_eq!(attenuation(1e30_f32, &Attenuation::new(0.0, 0.0, 1.0).unwrap()), 0.0);
/// ```
#[inline]
#[must_use]
pub fn attenuation<S: Real>(distance: S, k: &Attenuation<S>) -> S {
    let mut denominator = k.kc;
    if k.kl > S::ZERO {
        denominator += k.kl * distance;
    }
    if k.kq > S::ZERO {
        denominator += k.kq * distance * distance;
    }
    if denominator.is_nan() {
        return S::ZERO;
    }
    S::ONE / denominator.max(S::from_f64(ATTENUATION_FLOOR))
}

/// `x^α` as the contract defines it: `x^0 = 1` for every `x ≥ 0` (also `0^0`), and `0` for `x ≤ 0`, `α > 0`.
///
/// ```
/// assert_eq!(ilumina_lighting_math::power(0.0_f32, 0.0), 1.0);
/// assert_eq!(ilumina_lighting_math::power(0.0_f32, 1e-6), 0.0);
/// assert_eq!(ilumina_lighting_math::power(0.5_f64, 2.0), 0.25);
/// ```
#[inline]
#[must_use]
pub fn power<S: Real>(x: S, exponent: S) -> S {
    if exponent == S::ZERO {
        S::ONE
    } else if x > S::ZERO {
        x.powf(exponent)
    } else {
        S::ZERO
    }
}

/// `f_spot`: the spot factor for `cosθ = dot(−l, s)`.
///
/// `0` outside the cone (`cosθ < cos(cutoff)`); else `ramp · max(cosθ, 0)^exponent` with
/// `ramp = clamp((cosθ − cos(cutoff)) / (cos(inner) − cos(cutoff)), 0, 1)`, and `ramp = 1`
/// when `inner = cutoff` (a hard edge).
///
/// ```
/// use ilumina_lighting_math::{spot_factor, SpotCone};
/// let hard = SpotCone::from_degrees(30.0_f64, 30.0, 0.0).unwrap();
/// assert_eq!(spot_factor(1.0, &hard), 1.0);
/// assert_eq!(spot_factor((31.0_f64).to_radians().cos(), &hard), 0.0);
/// ```
#[inline]
#[must_use]
pub fn spot_factor<S: Real>(cos_theta: S, cone: &SpotCone<S>) -> S {
    if !(cos_theta >= cone.cos_cutoff) {
        return S::ZERO;
    }
    let ramp = if cone.cos_inner > cone.cos_cutoff {
        ((cos_theta - cone.cos_cutoff) / (cone.cos_inner - cone.cos_cutoff)).clamp_to(S::ZERO, S::ONE)
    } else {
        S::ONE
    };
    ramp * power(cos_theta.max(S::ZERO), cone.exponent)
}

/// `Kd ⊙ Ld · max(n·l, 0)`: the diffuse (Lambert) term, for unit `n` and `l`.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// let d = ilumina_lighting_math::diffuse(Vec3::Z, Vec3::Z, Vec3::new(0.9, 0.5, 0.5), Vec3::ONE);
/// assert_eq!(d, Vec3::new(0.9, 0.5, 0.5));
/// ```
#[inline]
#[must_use]
pub fn diffuse<V: Vector3>(normal: V, to_light: V, kd: V, ld: V) -> V {
    (kd * ld).saturate() * normal.dot(to_light).max(V::Scalar::ZERO)
}

/// `r = 2(n·l)n − l`: the mirror reflection of `l` about `n`.
#[inline]
#[must_use]
pub fn reflect<V: Vector3>(to_light: V, normal: V) -> V {
    normal * (V::Scalar::TWO * normal.dot(to_light)) - to_light
}

/// Which specular term `S` to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SpecularModel {
    /// `S = max(v·r, 0)^α` with `r = 2(n·l)n − l` (the lesson's).
    #[default]
    Phong,
    /// `S = max(n·h, 0)^α` with `h = normalize(l + v)`.
    BlinnPhong,
}

impl SpecularModel {
    /// Both, the lesson's first.
    pub const ALL: [SpecularModel; 2] = [SpecularModel::Phong, SpecularModel::BlinnPhong];

    /// The name a scene file and a command line use: `phong`, `blinn-phong`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            SpecularModel::Phong => "phong",
            SpecularModel::BlinnPhong => "blinn-phong",
        }
    }
}

impl core::fmt::Display for SpecularModel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The specular factor `S` (without `Ks ⊙ Ls`), for unit `n`, `l`, `v`: zero where `n·l ≤ 0`.
///
/// With Blinn-Phong and `l = −v` the half vector is undefined and `n·h` is taken as `0`.
#[inline]
#[must_use]
pub fn specular_factor<V: Vector3>(
    model: SpecularModel,
    normal: V,
    to_light: V,
    to_eye: V,
    shininess: V::Scalar,
) -> V::Scalar {
    let n_dot_l = normal.dot(to_light);
    if !(n_dot_l > V::Scalar::ZERO) {
        return V::Scalar::ZERO;
    }
    let cosine = match model {
        SpecularModel::Phong => to_eye.dot(normal * (V::Scalar::TWO * n_dot_l) - to_light),
        SpecularModel::BlinnPhong => match normalize(to_light + to_eye) {
            Some(half) => normal.dot(half),
            None => V::Scalar::ZERO,
        },
    };
    power(cosine.max(V::Scalar::ZERO), shininess)
}

/// `Ks ⊙ Ls · S`: the specular term, for unit `n`, `l`, `v`.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// use ilumina_lighting_math::{specular, SpecularModel};
/// // Light and eye both along the normal: r = n, v·r = 1, S = 1.
/// let s = specular(SpecularModel::Phong, Vec3::Z, Vec3::Z, Vec3::Z, Vec3::ONE, Vec3::ONE, 100.0);
/// assert_eq!(s, Vec3::ONE);
/// ```
#[inline]
#[must_use]
pub fn specular<V: Vector3>(
    model: SpecularModel,
    normal: V,
    to_light: V,
    to_eye: V,
    ks: V,
    ls: V,
    shininess: V::Scalar,
) -> V {
    (ks * ls).saturate() * specular_factor(model, normal, to_light, to_eye, shininess)
}

/// `(l, d)` for a light at `light_position` seen from `point`: `l = normalize(P − p)`,
/// `d = ‖P − p‖`; where `d = 0`, `l = n` (the contract's choice).
#[inline]
#[must_use]
pub fn direction_to_light<V: Vector3>(light_position: V, point: V, normal: V) -> (V, V::Scalar) {
    normalize_and_length(light_position - point).unwrap_or((normal, V::Scalar::ZERO))
}

/// `v = normalize(e − p)`; where the eye is at the point, `v = n`.
#[inline]
#[must_use]
pub fn direction_to_eye<V: Vector3>(eye: V, point: V, normal: V) -> V {
    normalize(eye - point).unwrap_or(normal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use glam::{DVec3, Vec3};

    #[test]
    fn attenuation_hand_values() {
        // The lesson: kc = 0.0001, kl = 0.03, kq = 0.01 at d = 10:
        // 0.0001 + 0.3 + 1.0 = 1.3001, f = 1/1.3001 = 0.769171602...
        let k = Attenuation::new(0.0001, 0.03, 0.01).unwrap();
        assert_relative_eq!(attenuation(10.0_f64, &k), 1.0 / 1.3001, max_relative = 1e-15);
        // d = 0: only kc remains: 1/0.0001 = 10000.
        assert_relative_eq!(attenuation(0.0_f64, &k), 10000.0, max_relative = 1e-12);
        assert_eq!(attenuation(5.0_f32, &Attenuation::NONE), 1.0);
    }

    #[test]
    fn attenuation_kc_zero_at_the_light_is_floored() {
        // kc = 0, d = 0: the denominator 0 is raised to the floor 1e-6, f = 1e6.
        let k = Attenuation::new(0.0_f32, 1.0, 0.0).unwrap();
        assert_eq!(attenuation(0.0, &k), 1.0e6);
        // d = 1e-7: 1e-7 < 1e-6, floored as well.
        assert_relative_eq!(attenuation(1.0e-7, &k), 1.0e6, max_relative = 1e-6);
        assert!(attenuation(0.0, &Attenuation::new(0.0_f64, 0.0, 1.0).unwrap()).is_finite());
    }

    #[test]
    fn attenuation_far_away_never_nan() {
        // d² = 1e60 overflows f32; kq = 0 must not meet 0·∞.
        let linear = Attenuation::new(1.0_f32, 1.0, 0.0).unwrap();
        let quadratic = Attenuation::new(1.0_f32, 0.0, 1.0).unwrap();
        assert_relative_eq!(attenuation(1e30, &linear), 1e-30, max_relative = 1e-5);
        assert_eq!(attenuation(1e30, &quadratic), 0.0);
        assert_eq!(attenuation(f32::MAX, &quadratic), 0.0);
        assert_relative_eq!(
            attenuation(1e30_f64, &Attenuation::new(1.0, 0.0, 1.0).unwrap()),
            1e-60,
            max_relative = 1e-12
        );
    }

    #[test]
    fn power_at_zero_exponent_is_one() {
        for x in [0.0_f64, 1e-300, 0.5, 1.0] {
            assert_eq!(power(x, 0.0), 1.0);
        }
        assert_eq!(power(0.0_f64, 1e6), 0.0);
        assert_eq!(power(1.0_f64, 1e6), 1.0);
        assert_relative_eq!(power(0.999_999_f64, 1e6), (-1.000_000_5_f64).exp(), max_relative = 1e-6);
    }

    #[test]
    fn spot_factor_hard_and_soft_edges() {
        // cutoff 60°, inner 30°: cos 60 = 0.5, cos 30 = 0.8660254.
        let soft = SpotCone::from_degrees(60.0_f64, 30.0, 0.0).unwrap();
        assert_eq!(spot_factor(1.0, &soft), 1.0);
        assert_eq!(spot_factor(0.9, &soft), 1.0);
        // cos 45° = 0.70710678: ramp = (0.70710678 − 0.5) / (0.8660254 − 0.5) = 0.5658
        let ramp = (0.5_f64.sqrt() - 0.5) / (0.75_f64.sqrt() - 0.5);
        assert_relative_eq!(spot_factor(0.5_f64.sqrt(), &soft), ramp, max_relative = 1e-12);
        assert_eq!(spot_factor(0.49, &soft), 0.0);
        // exponent 2 at cosθ = 0.9 inside the inner cone: 0.81
        let focused = SpotCone::from_degrees(60.0_f64, 30.0, 2.0).unwrap();
        assert_relative_eq!(spot_factor(0.9, &focused), 0.81, max_relative = 1e-12);
        // 90° cutoff: everything in front is lit, nothing behind
        let half_space = SpotCone::from_degrees(90.0_f32, 90.0, 0.0).unwrap();
        assert_eq!(spot_factor(1e-3, &half_space), 1.0);
        assert_eq!(spot_factor(-1e-3, &half_space), 0.0);
    }

    #[test]
    fn spot_cone_validation_names_the_parameter() {
        assert_eq!(SpotCone::from_degrees(0.0_f32, 0.0, 0.0).unwrap_err().parameter.name(), "cutoff");
        assert_eq!(SpotCone::from_degrees(91.0_f32, 10.0, 0.0).unwrap_err().parameter.name(), "cutoff");
        assert_eq!(SpotCone::from_degrees(f32::NAN, 10.0, 0.0).unwrap_err().parameter.name(), "cutoff");
        assert_eq!(SpotCone::from_degrees(30.0_f32, 31.0, 0.0).unwrap_err().parameter.name(), "inner");
        assert_eq!(SpotCone::from_degrees(30.0_f32, 20.0, -1.0).unwrap_err().parameter.name(), "exponent");
    }

    #[test]
    fn diffuse_hand_values() {
        // n = z, l at 60° from n: n·l = 0.5; Kd·Ld = (0.9, 0.5, 0.5)·(1, 1, 1) → (0.45, 0.25, 0.25)
        let l = DVec3::new((60.0_f64).to_radians().sin(), 0.0, 0.5);
        let d = diffuse(DVec3::Z, l, DVec3::new(0.9, 0.5, 0.5), DVec3::ONE);
        assert_relative_eq!(d, DVec3::new(0.45, 0.25, 0.25), max_relative = 1e-12);
        // behind the surface: nothing
        assert_eq!(diffuse(Vec3::Z, -Vec3::Z, Vec3::ONE, Vec3::ONE), Vec3::ZERO);
    }

    #[test]
    fn specular_hand_values() {
        // n = z, l = (sin 30°, 0, cos 30°); r = 2(n·l)n − l = (−sin 30°, 0, cos 30°).
        // With v = r: v·r = 1, S = 1. With v = n: v·r = cos 30° = 0.8660254, S = 0.866^2 = 0.75.
        let l = DVec3::new(0.5, 0.0, 0.75_f64.sqrt());
        let r = reflect(l, DVec3::Z);
        assert_relative_eq!(r, DVec3::new(-0.5, 0.0, 0.75_f64.sqrt()), max_relative = 1e-12);
        assert_relative_eq!(
            specular_factor(SpecularModel::Phong, DVec3::Z, l, r, 50.0),
            1.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            specular_factor(SpecularModel::Phong, DVec3::Z, l, DVec3::Z, 2.0),
            0.75,
            max_relative = 1e-12
        );
        // Blinn-Phong with v = n: h = normalize(l + n), n·h = cos 15° = 0.96592583; squared 0.9330127
        let blinn = specular_factor(SpecularModel::BlinnPhong, DVec3::Z, l, DVec3::Z, 2.0);
        assert_relative_eq!(blinn, (15.0_f64).to_radians().cos().powi(2), max_relative = 1e-12);
        // No highlight from a light behind the surface, even with α = 0.
        assert_eq!(specular_factor(SpecularModel::Phong, DVec3::Z, -l, DVec3::Z, 0.0), 0.0);
        // Blinn with l = −v (undefined h): 0, finite.
        let b = specular_factor(SpecularModel::BlinnPhong, Vec3::Z, Vec3::X, -Vec3::X, 10.0);
        assert_eq!(b, 0.0);
    }

    #[test]
    fn direction_to_light_at_the_light_is_the_normal() {
        let (l, d) = direction_to_light(Vec3::ONE, Vec3::ONE, Vec3::Y);
        assert_eq!((l, d), (Vec3::Y, 0.0));
        assert_eq!(direction_to_eye(Vec3::ONE, Vec3::ONE, Vec3::Y), Vec3::Y);
        let (l, d) = direction_to_light(Vec3::new(0.0, 0.0, 1e-7), Vec3::ZERO, Vec3::Y);
        assert_eq!(l, Vec3::Z);
        assert_relative_eq!(d, 1e-7, max_relative = 1e-6);
    }
}
