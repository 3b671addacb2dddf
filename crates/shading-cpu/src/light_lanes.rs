//! The lighting equation over [`LANES`] pixels at once, in structure-of-arrays form.
//!
//! This is [`LightSet::shade_with`] rewritten lane by lane so that the compiler turns each
//! loop over lanes into SIMD instructions (SSE2 always, AVX2 where the shading pass detects
//! it at run time): no branch depends on a lane, a light's type is its loop, and the
//! specular power is [`Power`], chosen once per material. The equation is
//! [lighting-math's](lighting_math#the-lighting-equation); a lane whose vectors leave the
//! range where the plain normalization is exact (a normal or light vector of squared length
//! outside `(1e-30, 1e30)`, a NaN, the light or the eye at the point, a half vector of zero
//! length) is shaded again by [`LightSet::shade_with`] itself, so the [extremes](lighting_math#defined-at-the-extremes)
//! give exactly lighting-math's answer.

use glam::Vec3;
use lighting_math::SurfacePoint;
use lighting_math::{Eye, LightSet, Material, Vector3, ATTENUATION_FLOOR};

use crate::simd::{above, at_least, between, blend_f32, sign_bits};
// The lane types live with the lane helpers (a leaf module); the lighting is written on them.
pub use crate::simd::{Lanes, Mask, LANES};

/// A vector per lane, one array per component.
#[derive(Clone, Copy, Debug, Default)]
pub struct Vec3Lanes {
    /// The x components.
    pub x: Lanes,
    /// The y components.
    pub y: Lanes,
    /// The z components.
    pub z: Lanes,
}

impl Vec3Lanes {
    /// Lane `i` as a [`Vec3`].
    #[inline(always)]
    #[must_use]
    pub fn get(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Sets lane `i`.
    #[inline(always)]
    pub fn set(&mut self, i: usize, v: Vec3) {
        self.x[i] = v.x;
        self.y[i] = v.y;
        self.z[i] = v.z;
    }
}

/// The largest integer exponent [`Power::Integer`] takes by repeated squaring.
pub const MAX_INTEGER_POWER: f32 = 1024.0;

/// How `x^α` is computed for one exponent (`x ≥ 0`), as [`lighting_math::power`] defines it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Power {
    /// `α = 0`: `x^0 = 1`, also for `x = 0`.
    One,
    /// An integer `1 ≤ α ≤ 1024`: square-and-multiply, no `powf`. Its relative error,
    /// about `α·2⁻²⁴`, is that of rounding `x` itself to f32 raised to `α`.
    Integer(u32),
    /// Any other `α`: `powf` per lane.
    Real(f32),
}

impl Power {
    /// The power for exponent `α`.
    #[must_use]
    pub fn new(exponent: f32) -> Self {
        if exponent == 0.0 {
            Self::One
        } else if exponent.fract() == 0.0 && (1.0..=MAX_INTEGER_POWER).contains(&exponent) {
            Self::Integer(exponent as u32)
        } else {
            Self::Real(exponent)
        }
    }

    /// `x^α` in every lane (`x ≥ 0`; `0^α = 0` for `α > 0`).
    #[inline(always)]
    #[must_use]
    pub fn apply(self, x: &Lanes) -> Lanes {
        match self {
            Self::One => [1.0; LANES],
            Self::Integer(k) => {
                let mut result = [1.0; LANES];
                let mut base = *x;
                let mut k = k;
                loop {
                    if k & 1 == 1 {
                        for i in 0..LANES {
                            result[i] *= base[i];
                        }
                    }
                    k >>= 1;
                    if k == 0 {
                        break;
                    }
                    for i in 0..LANES {
                        base[i] *= base[i];
                    }
                }
                result
            }
            Self::Real(alpha) => x.map(|x| if x > 0.0 { x.powf(alpha) } else { 0.0 }),
        }
    }
}

/// Squared lengths where `v · (1/‖v‖)` is what [`lighting_math::normalize`] computes.
const SAFE_MIN_SQUARED: f32 = 1.0e-30;
const SAFE_MAX_SQUARED: f32 = 1.0e30;

/// Normalizes each lane, returning the lengths; lanes outside the plain range are flagged
/// in `exceptional` (and get a harmless unit-length placeholder).
#[inline(always)]
fn normalize(v: &mut Vec3Lanes, exceptional: &mut Mask) -> Lanes {
    let mut squared = [0.0; LANES];
    for i in 0..LANES {
        squared[i] = v.x[i] * v.x[i] + v.y[i] * v.y[i] + v.z[i] * v.z[i];
    }
    // (Masks from the SSE2 helpers: as `bool`s, each lane became a branch.)
    let plain = between(&squared, SAFE_MIN_SQUARED, SAFE_MAX_SQUARED);
    let squared = blend_f32(&plain, &squared, &[1.0; LANES]);
    let mut length = [0.0; LANES];
    for i in 0..LANES {
        exceptional[i] |= !plain[i];
        length[i] = squared[i].sqrt();
        let inverse = 1.0 / length[i];
        v.x[i] *= inverse;
        v.y[i] *= inverse;
        v.z[i] *= inverse;
    }
    length
}

/// One light's contribution in every lane: `Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S`, times
/// `factor` (attenuation and spot), added into `sum`.
#[inline(always)]
fn add_direct<const SPECULAR: bool, const BLINN: bool>(
    sum: &mut Vec3Lanes,
    n: &Vec3Lanes,
    l: &Vec3Lanes,
    v: &Vec3Lanes,
    kd_ld: Vec3,
    ks_ls: Vec3,
    power: Power,
    factor: Option<&Lanes>,
    exceptional: &mut Mask,
) {
    let mut n_dot_l = [0.0; LANES];
    for i in 0..LANES {
        n_dot_l[i] = n.x[i] * l.x[i] + n.y[i] * l.y[i] + n.z[i] * l.z[i];
    }
    let mut specular = [0.0; LANES];
    if SPECULAR {
        let mut cosine = [0.0; LANES];
        let mut h = Vec3Lanes::default();
        let mut squared = [0.0; LANES];
        if BLINN {
            for i in 0..LANES {
                (h.x[i], h.y[i], h.z[i]) = (l.x[i] + v.x[i], l.y[i] + v.y[i], l.z[i] + v.z[i]);
                squared[i] = h.x[i] * h.x[i] + h.y[i] * h.y[i] + h.z[i] * h.z[i];
            }
            let plain = above(&squared, SAFE_MIN_SQUARED);
            squared = blend_f32(&plain, &squared, &[1.0; LANES]);
            for i in 0..LANES {
                exceptional[i] |= !plain[i];
            }
        }
        for i in 0..LANES {
            let c = if BLINN {
                let inverse = 1.0 / squared[i].sqrt();
                n.x[i] * (h.x[i] * inverse) + n.y[i] * (h.y[i] * inverse) + n.z[i] * (h.z[i] * inverse)
            } else {
                let twice = 2.0 * n_dot_l[i];
                let (rx, ry, rz) =
                    (n.x[i] * twice - l.x[i], n.y[i] * twice - l.y[i], n.z[i] * twice - l.z[i]);
                v.x[i] * rx + v.y[i] * ry + v.z[i] * rz
            };
            cosine[i] = c.max(0.0);
        }
        specular = power.apply(&cosine);
    }
    for i in 0..LANES {
        let lit = n_dot_l[i] > 0.0;
        let d = if lit { n_dot_l[i] } else { 0.0 };
        let s = if lit { specular[i] } else { 0.0 };
        let f = match factor {
            Some(f) => f[i],
            None => 1.0,
        };
        let (mut r, mut g, mut b) = (kd_ld.x * d, kd_ld.y * d, kd_ld.z * d);
        if SPECULAR {
            r += ks_ls.x * s;
            g += ks_ls.y * s;
            b += ks_ls.z * s;
        }
        // Saturating, as lighting-math: finite terms never make an infinity or a NaN.
        let m = f32::MAX;
        sum.x[i] = (sum.x[i] + (r.min(m) * f).min(m)).min(m);
        sum.y[i] = (sum.y[i] + (g.min(m) * f).min(m)).min(m);
        sum.z[i] = (sum.z[i] + (b.min(m) * f).min(m)).min(m);
    }
}

/// `1 / max(kc + kl·d + kq·d², 1e-6)` per lane (`d` finite, below `1e15`).
#[inline(always)]
fn attenuation(distance: &Lanes, k: &lighting_math::Attenuation) -> Lanes {
    let floor = ATTENUATION_FLOOR as f32;
    let mut f = [0.0; LANES];
    for i in 0..LANES {
        let d = distance[i];
        let mut denominator = k.kc;
        if k.kl > 0.0 {
            denominator += k.kl * d;
        }
        if k.kq > 0.0 {
            denominator += k.kq * d * d;
        }
        f[i] = 1.0 / denominator.max(floor);
    }
    f
}

/// The unit vectors from the lanes' points `p` to a light at `position`, and the distances.
#[inline(always)]
fn to_light_body(position: Vec3, p: &Vec3Lanes, exceptional: &mut Mask) -> (Vec3Lanes, Lanes) {
    let mut l = Vec3Lanes::default();
    for i in 0..LANES {
        l.x[i] = position.x - p.x[i];
        l.y[i] = position.y - p.y[i];
        l.z[i] = position.z - p.z[i];
    }
    let d = normalize(&mut l, exceptional);
    (l, d)
}

crate::with_avx2! {
    /// [`to_light_body`], with AVX2 where the CPU has it: a function of its own (inlined into
    /// the kernels it makes them slower, sphere Phong +6%, spot +14%, by the registers it
    /// takes), but not compiled apart without AVX2 as a closure would be.
    #[inline(never)]
    fn to_light[][](position: Vec3, p: &Vec3Lanes, exceptional: &mut Mask) -> (Vec3Lanes, Lanes) => to_light_body
}

/// Shades `count` lanes (`count ≤ LANES`): writes `C ⊙ (ambient + Σ direct)` for point `p`,
/// normal `n` (any length) and surface color `c` into `out`, with the eye at `eye`.
/// `power` must be `Power::new(material.shininess)`.
#[inline(always)]
pub fn shade_lanes<const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    lights: &LightSet,
    (material, emission): (&Material, Vec3),
    power: Power,
    eye: Eye,
    p: &Vec3Lanes,
    normal: &Vec3Lanes,
    c: &Vec3Lanes,
    count: usize,
    out: &mut Vec3Lanes,
) {
    let mut exceptional: Mask = [0; LANES];
    let mut n = *normal;
    normalize(&mut n, &mut exceptional);
    let mut v = Vec3Lanes::default();
    if SPECULAR {
        match eye {
            Eye::At(eye) => {
                for i in 0..LANES {
                    v.x[i] = eye.x - p.x[i];
                    v.y[i] = eye.y - p.y[i];
                    v.z[i] = eye.z - p.z[i];
                }
                normalize(&mut v, &mut exceptional);
            }
            // The infinite viewer: one v (n where the camera gives none).
            Eye::Toward(toward) if toward != Vec3::ZERO => {
                v = Vec3Lanes { x: [toward.x; LANES], y: [toward.y; LANES], z: [toward.z; LANES] };
            }
            Eye::Toward(_) => v = n,
        }
    }
    let ambient = lights.ambient(material);
    let mut sum = Vec3Lanes { x: [ambient.x; LANES], y: [ambient.y; LANES], z: [ambient.z; LANES] };
    for light in &lights.points {
        let (l, d) = to_light(light.position, p, &mut exceptional);
        let f = if ATTENUATION { Some(attenuation(&d, &light.attenuation)) } else { None };
        let (kd_ld, ks_ls) = ((material.kd * light.ld).saturate(), (material.ks * light.ls).saturate());
        add_direct::<SPECULAR, BLINN>(
            &mut sum,
            &n,
            &l,
            &v,
            kd_ld,
            ks_ls,
            power,
            f.as_ref(),
            &mut exceptional,
        );
    }
    for light in &lights.directionals {
        let l = Vec3Lanes {
            x: [-light.direction.x; LANES],
            y: [-light.direction.y; LANES],
            z: [-light.direction.z; LANES],
        };
        let (kd_ld, ks_ls) = ((material.kd * light.ld).saturate(), (material.ks * light.ls).saturate());
        add_direct::<SPECULAR, BLINN>(&mut sum, &n, &l, &v, kd_ld, ks_ls, power, None, &mut exceptional);
    }
    for light in &lights.spots {
        let (l, d) = to_light(light.position, p, &mut exceptional);
        let cone = &light.cone;
        // cosθ = −l·s, and max(cosθ, 0) for the falloff's power.
        let mut cosine = [0.0; LANES];
        let mut positive = [0.0; LANES];
        for i in 0..LANES {
            cosine[i] =
                -(l.x[i] * light.direction.x + l.y[i] * light.direction.y + l.z[i] * light.direction.z);
            positive[i] = cosine[i].max(0.0);
        }
        let falloff = Power::new(cone.exponent).apply(&positive);
        let mut factor = if ATTENUATION { attenuation(&d, &light.attenuation) } else { [1.0; LANES] };
        let mut spot = [0.0; LANES];
        for i in 0..LANES {
            let c = cosine[i];
            let ramp = if cone.cos_inner > cone.cos_cutoff {
                ((c - cone.cos_cutoff) / (cone.cos_inner - cone.cos_cutoff)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            spot[i] = ramp * falloff[i];
        }
        let spot = blend_f32(&at_least(&cosine, cone.cos_cutoff), &spot, &[0.0; LANES]);
        let mut attenuated = [0.0; LANES];
        for i in 0..LANES {
            attenuated[i] = factor[i] * spot[i];
        }
        let inside = above(&spot, 0.0);
        // No lane inside the cone: the light adds exactly nothing (a zero factor times
        // saturated terms), so its terms are skipped.
        if sign_bits(&inside) == 0 {
            continue;
        }
        factor = blend_f32(&inside, &attenuated, &[0.0; LANES]);
        let (kd_ld, ks_ls) = ((material.kd * light.ld).saturate(), (material.ks * light.ls).saturate());
        add_direct::<SPECULAR, BLINN>(
            &mut sum,
            &n,
            &l,
            &v,
            kd_ld,
            ks_ls,
            power,
            Some(&factor),
            &mut exceptional,
        );
    }
    // Every lane at once (those past `count` are not used), then the rare exceptional ones.
    // `I = E + C ⊙ Σ`: E is `emission` (zero where the kernel adds it after a texture).
    for i in 0..LANES {
        out.x[i] = (emission.x + (c.x[i] * sum.x[i]).min(f32::MAX)).min(f32::MAX);
        out.y[i] = (emission.y + (c.y[i] * sum.y[i]).min(f32::MAX)).min(f32::MAX);
        out.z[i] = (emission.z + (c.z[i] * sum.z[i]).min(f32::MAX)).min(f32::MAX);
    }
    if sign_bits(&exceptional) != 0 {
        let material = Material { emission, ..*material };
        for i in 0..count {
            if exceptional[i] != 0 {
                let exact = lights.shade_with::<SPECULAR, ATTENUATION, BLINN>(
                    &material,
                    SurfacePoint::new(p.get(i), normal.get(i), c.get(i)),
                    eye,
                );
                out.set(i, exact);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lighting_math::{
        AmbientLight, Attenuation, DirectionalLight, Light, PointLight, SpotCone, SpotLight,
    };

    fn lights() -> LightSet {
        LightSet::new(&[
            Light::Ambient(AmbientLight::new(Vec3::splat(0.2)).unwrap()),
            Light::Point(PointLight {
                position: Vec3::new(2.0, 3.0, 4.0),
                attenuation: Attenuation::new(1.0, 0.1, 0.02).unwrap(),
                la: Vec3::ZERO,
                ld: Vec3::new(0.9, 0.8, 0.7),
                ls: Vec3::ONE,
            }),
            Light::Directional(DirectionalLight {
                direction: Vec3::new(-1.0, -1.0, -0.5).normalize(),
                la: Vec3::ZERO,
                ld: Vec3::splat(0.4),
                ls: Vec3::splat(0.5),
            }),
            spot_down(
                SpotCone::from_degrees(40.0, 25.0, 3.5).unwrap(),
                Attenuation::new(0.5, 0.0, 0.1).unwrap(),
                0.6,
                0.6,
            ),
        ])
    }

    /// A spot at `(0, 0, 3)` pointing down the z axis, of grey colours `ld`, `ls`.
    fn spot_down(cone: SpotCone, attenuation: Attenuation, ld: f32, ls: f32) -> Light {
        Light::Spot(SpotLight {
            position: Vec3::new(0.0, 0.0, 3.0),
            direction: Vec3::NEG_Z,
            cone,
            attenuation,
            la: Vec3::ZERO,
            ld: Vec3::splat(ld),
            ls: Vec3::splat(ls),
        })
    }

    fn material(shininess: f32) -> Material {
        let (ka, kd, ks) = (Vec3::splat(0.3), Vec3::new(0.8, 0.3, 0.2), Vec3::splat(0.7));
        // Odd exponents glow (emission), even ones do not.
        let emission = if shininess.fract() != 0.0 { Vec3::new(0.2, 0.1, 0.0) } else { Vec3::ZERO };
        Material { ka, kd, ks, shininess, emission, ..Material::default() }
    }

    /// Lanes against lighting-math on a grid of points, normals and exponents, including
    /// lanes that take the exceptional path.
    fn check<const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(shininess: f32) {
        let lights = lights();
        let material = material(shininess);
        let power = Power::new(shininess);
        let position = Vec3::new(0.0, 0.5, 5.0);
        // The local viewer, the infinite one, and the infinite one without a view axis.
        let eyes = [Eye::At(position), Eye::infinite(position, Vec3::ZERO), Eye::Toward(Vec3::ZERO)];
        for seed in 0..64 {
            let eye = eyes[seed % 3];
            let (mut p, mut n, mut c) = (Vec3Lanes::default(), Vec3Lanes::default(), Vec3Lanes::default());
            for i in 0..LANES {
                let t = (seed * LANES + i) as f32 * 0.37;
                p.set(i, Vec3::new(t.sin(), (t * 1.3).cos(), (t * 0.7).sin() * 0.5));
                n.set(i, Vec3::new((t * 2.1).cos(), (t * 0.9).sin(), 0.8 + 0.2 * t.cos()) * (1.0 + t));
                c.set(i, Vec3::new(1.0, 0.5 + 0.5 * t.sin().abs(), 0.25));
            }
            // Extremes: a zero normal, a tiny one, a huge one, the eye and a light at the point.
            if seed == 1 {
                n.set(0, Vec3::ZERO);
                n.set(1, Vec3::splat(1e-30));
                n.set(2, Vec3::splat(1e30));
                p.set(3, position);
                p.set(4, Vec3::new(2.0, 3.0, 4.0));
                n.set(5, Vec3::NAN);
            }
            let mut out = Vec3Lanes::default();
            shade_lanes::<SPECULAR, ATTENUATION, BLINN>(
                &lights,
                (&material, material.emission),
                power,
                eye,
                &p,
                &n,
                &c,
                LANES,
                &mut out,
            );
            for i in 0..LANES {
                let expected = lights.shade_with::<SPECULAR, ATTENUATION, BLINN>(
                    &material,
                    SurfacePoint::new(p.get(i), n.get(i), c.get(i)),
                    eye,
                );
                let got = out.get(i);
                let tolerance = 2e-6 * (1.0 + shininess) * (1.0 + expected.abs().max_element());
                assert!(
                    (got - expected).abs().max_element() <= tolerance || (got.is_nan() && expected.is_nan()),
                    "seed {seed} lane {i} α {shininess}: {got} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn lanes_match_lighting_math() {
        for shininess in [0.0, 1e-6, 1.0, 7.5, 32.0, 60.0, 1000.0, 1e4] {
            check::<true, true, false>(shininess);
            check::<true, true, true>(shininess);
            check::<true, false, false>(shininess);
            check::<false, true, false>(shininess);
            check::<false, false, false>(shininess);
        }
    }

    /// A narrow spot over groups of lanes all outside its cone (its terms skipped), all inside,
    /// and mixed: every lane as lighting-math shades it, and a group outside exactly as
    /// without the spot.
    #[test]
    fn a_spot_outside_every_lane_adds_exactly_nothing() {
        let ambient = Light::Ambient(AmbientLight::new(Vec3::splat(0.2)).unwrap());
        let cone = SpotCone::from_degrees(10.0, 10.0, 8.0).unwrap();
        let spot = spot_down(cone, Attenuation::new(1.0, 0.0, 0.1).unwrap(), 0.9, 0.7);
        let (with, without) = (LightSet::new(&[ambient, spot]), LightSet::new(&[ambient]));
        let material = material(30.0);
        let eye = Eye::At(Vec3::new(0.0, 0.0, 4.0));
        // Lane i at x = offset + step·i on the plane z = 0 (the cone's radius there: 0.53).
        for (offset, step, inside) in [(0.8, 0.1, 0), (-0.2, 0.05, LANES), (0.3, 0.05, 5)] {
            let (mut p, mut n, mut c) = (Vec3Lanes::default(), Vec3Lanes::default(), Vec3Lanes::default());
            for i in 0..LANES {
                p.set(i, Vec3::new(offset + step * i as f32, 0.1, 0.0));
                n.set(i, Vec3::new(0.1, 0.0, 1.0));
                c.set(i, Vec3::ONE);
            }
            let shade = |lights: &LightSet| {
                let mut out = Vec3Lanes::default();
                let lit = (&material, material.emission);
                shade_lanes::<true, true, false>(
                    lights,
                    lit,
                    Power::new(30.0),
                    eye,
                    &p,
                    &n,
                    &c,
                    LANES,
                    &mut out,
                );
                out
            };
            let out = shade(&with);
            let mut lit_lanes = 0;
            for i in 0..LANES {
                let point = SurfacePoint::new(p.get(i), n.get(i), c.get(i));
                let expected = with.shade_with::<true, true, false>(&material, point, eye);
                assert!(
                    (out.get(i) - expected).abs().max_element() <= 1e-5,
                    "lane {i}: {} vs {expected}",
                    out.get(i)
                );
                let unlit = without.shade_with::<true, true, false>(&material, point, eye);
                lit_lanes += usize::from(expected.x > unlit.x + 1e-3);
            }
            assert_eq!(lit_lanes, inside, "lanes inside the cone at offset {offset}");
            if inside == 0 {
                let alone = shade(&without);
                for i in 0..LANES {
                    assert_eq!(out.get(i).to_array(), alone.get(i).to_array());
                }
            }
        }
    }

    #[test]
    fn power_matches_the_contract() {
        let x = [0.0, 1e-3, 0.25, 0.5, 0.9, 0.999, 1.0, 0.75];
        for alpha in [0.0_f32, 1e-6, 1.0, 2.0, 3.0, 17.0, 60.0, 128.0, 1024.0, 1025.0, 1e6] {
            let got = Power::new(alpha).apply(&x);
            for i in 0..LANES {
                let expected = lighting_math::power(x[i], alpha);
                let tolerance = 1e-7 * (1.0 + alpha) * expected.max(f32::MIN_POSITIVE);
                assert!((got[i] - expected).abs() <= tolerance, "{}^{alpha}: {} vs {expected}", x[i], got[i]);
            }
        }
        assert_eq!(Power::new(60.0), Power::Integer(60));
        assert_eq!(Power::new(0.5), Power::Real(0.5));
        assert_eq!(Power::new(0.0), Power::One);
    }
}
