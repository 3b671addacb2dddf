//! The lighting equation over [`LANES`] pixels at once, in structure-of-arrays form.
//!
//! This is [`LightSet::shade_with`] rewritten on eight-lane vectors (`wide.rs`: one AVX2
//! register where the CPU has AVX2, two SSE2 halves elsewhere, the same bits on both): no
//! branch depends on a lane, a light's type is its loop, and the specular power is
//! [`Power`], chosen once per material. The equation is
//! [lighting-math's](lighting_math#the-lighting-equation); a lane whose vectors leave the
//! range where the plain normalization is exact (a normal or light vector of squared length
//! outside `(1e-30, 1e30)`, a NaN, the light or the eye at the point, a half vector of zero
//! length) is shaded again by [`LightSet::shade_with`] itself, so the [extremes](lighting_math#defined-at-the-extremes)
//! give exactly lighting-math's answer.

use glam::Vec3;
use lighting_math::SurfacePoint;
use lighting_math::{Eye, LightSet, Material, Vector3, ATTENUATION_FLOOR};

use crate::wide::{Baseline, F32x8, Isa, Mask8};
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
        self.apply_wide(F32x8::load(Baseline, x)).to_array()
    }

    /// [`Power::apply`] on a vector of any instruction set.
    #[inline(always)]
    pub(crate) fn apply_wide<I: Isa>(self, x: F32x8<I>) -> F32x8<I> {
        match self {
            Self::One => x.splat_like(1.0),
            Self::Integer(k) => {
                // The common exponents with their multiplications unrolled (the loop's
                // tests and shifts cost more than its multiplications), the same ones in the
                // same order, so the same bits.
                macro_rules! unrolled {
                    ($($n:literal)*) => {
                        match k {
                            $($n => square_and_multiply(x, $n),)*
                            _ => square_and_multiply(x, k),
                        }
                    };
                }
                unrolled!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 20 24 25 30 32 40 50 60 64 100 128)
            }
            Self::Real(alpha) => {
                let powers = x.to_array().map(|x| if x > 0.0 { x.powf(alpha) } else { 0.0 });
                F32x8::load(x.isa(), &powers)
            }
        }
    }
}

/// `x^k` by square-and-multiply (`k ≥ 1`): the powers `x^(2^j)` of the set bits of `k`
/// multiplied from the lowest, starting from 1.
#[inline(always)]
fn square_and_multiply<I: Isa>(x: F32x8<I>, k: u32) -> F32x8<I> {
    let mut result = x.splat_like(1.0);
    let mut base = x;
    let mut k = k;
    loop {
        if k & 1 == 1 {
            result = result * base;
        }
        k >>= 1;
        if k == 0 {
            break;
        }
        base = base * base;
    }
    result
}

/// A vector per lane, in registers of the instruction set `I` (the kernel's working form of
/// [`Vec3Lanes`]).
#[derive(Clone, Copy)]
struct Vec3x8<I: Isa> {
    x: F32x8<I>,
    y: F32x8<I>,
    z: F32x8<I>,
}

impl<I: Isa> Vec3x8<I> {
    /// The lanes of `v`.
    #[inline(always)]
    fn load(isa: I, v: &Vec3Lanes) -> Self {
        Self { x: F32x8::load(isa, &v.x), y: F32x8::load(isa, &v.y), z: F32x8::load(isa, &v.z) }
    }

    /// `v` in every lane.
    #[inline(always)]
    fn splat(isa: I, v: Vec3) -> Self {
        Self { x: F32x8::splat(isa, v.x), y: F32x8::splat(isa, v.y), z: F32x8::splat(isa, v.z) }
    }

    /// The lanes as arrays.
    #[inline(always)]
    fn store(self) -> Vec3Lanes {
        Vec3Lanes { x: self.x.to_array(), y: self.y.to_array(), z: self.z.to_array() }
    }

    /// `a · b` per lane, summed x, y, z in that order.
    #[inline(always)]
    fn dot(self, other: Self) -> F32x8<I> {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// `point − self` per lane.
    #[inline(always)]
    fn toward(self, point: Vec3) -> Self {
        let isa = self.x.isa();
        Self {
            x: F32x8::splat(isa, point.x) - self.x,
            y: F32x8::splat(isa, point.y) - self.y,
            z: F32x8::splat(isa, point.z) - self.z,
        }
    }
}

/// Squared lengths where `v · (1/‖v‖)` is what [`lighting_math::normalize`] computes.
const SAFE_MIN_SQUARED: f32 = 1.0e-30;
const SAFE_MAX_SQUARED: f32 = 1.0e30;

/// Normalizes each lane, returning the lengths; lanes outside the plain range are flagged
/// in `exceptional` (and get a harmless unit-length placeholder).
#[inline(always)]
fn normalize<I: Isa>(v: &mut Vec3x8<I>, exceptional: &mut Mask8<I>) -> F32x8<I> {
    let squared = v.dot(*v);
    let splat = |x| squared.splat_like(x);
    let plain = squared.gt(splat(SAFE_MIN_SQUARED)) & squared.lt(splat(SAFE_MAX_SQUARED));
    let squared = plain.select(squared, splat(1.0));
    *exceptional = exceptional.or_not(plain);
    let length = squared.sqrt();
    let inverse = splat(1.0) / length;
    *v = Vec3x8 { x: v.x * inverse, y: v.y * inverse, z: v.z * inverse };
    length
}

/// One light's contribution in every lane: `Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S`, times
/// `factor` (attenuation and spot), added into `sum`.
#[inline(always)]
fn add_direct<I: Isa, const SPECULAR: bool, const BLINN: bool>(
    sum: &mut Vec3x8<I>,
    (n, l, v): (&Vec3x8<I>, &Vec3x8<I>, &Vec3x8<I>),
    (kd_ld, ks_ls): (Vec3, Vec3),
    power: Power,
    factor: Option<F32x8<I>>,
    exceptional: &mut Mask8<I>,
) {
    let splat = |x| n.x.splat_like(x);
    let zero = splat(0.0);
    let n_dot_l = n.dot(*l);
    let mut specular = zero;
    if SPECULAR {
        let cosine = if BLINN {
            let h = Vec3x8 { x: l.x + v.x, y: l.y + v.y, z: l.z + v.z };
            let squared = h.dot(h);
            let plain = squared.gt(splat(SAFE_MIN_SQUARED));
            let squared = plain.select(squared, splat(1.0));
            *exceptional = exceptional.or_not(plain);
            let inverse = splat(1.0) / squared.sqrt();
            n.x * (h.x * inverse) + n.y * (h.y * inverse) + n.z * (h.z * inverse)
        } else {
            let twice = splat(2.0) * n_dot_l;
            let r = Vec3x8 { x: n.x * twice - l.x, y: n.y * twice - l.y, z: n.z * twice - l.z };
            v.dot(r)
        };
        specular = power.apply_wide(cosine.max(zero));
    }
    let lit = n_dot_l.gt(zero);
    let d = lit.select(n_dot_l, zero);
    let mut color = Vec3x8 { x: splat(kd_ld.x) * d, y: splat(kd_ld.y) * d, z: splat(kd_ld.z) * d };
    if SPECULAR {
        let s = lit.select(specular, zero);
        color = Vec3x8 {
            x: color.x + splat(ks_ls.x) * s,
            y: color.y + splat(ks_ls.y) * s,
            z: color.z + splat(ks_ls.z) * s,
        };
    }
    // Saturating, as lighting-math: finite terms never make an infinity or a NaN.
    let m = splat(f32::MAX);
    let scaled = |c: F32x8<I>| match factor {
        Some(f) => (c.min(m) * f).min(m),
        // `× 1` is exact, and `c.min(m)` is never a NaN.
        None => c.min(m),
    };
    *sum = Vec3x8 {
        x: (sum.x + scaled(color.x)).min(m),
        y: (sum.y + scaled(color.y)).min(m),
        z: (sum.z + scaled(color.z)).min(m),
    };
}

/// `1 / max(kc + kl·d + kq·d², 1e-6)` per lane (`d` finite, below `1e15`).
#[inline(always)]
fn attenuation<I: Isa>(distance: F32x8<I>, k: &lighting_math::Attenuation) -> F32x8<I> {
    let splat = |x| distance.splat_like(x);
    let d = distance;
    let mut denominator = splat(k.kc);
    if k.kl > 0.0 {
        denominator = denominator + splat(k.kl) * d;
    }
    if k.kq > 0.0 {
        denominator = denominator + splat(k.kq) * d * d;
    }
    splat(1.0) / denominator.max(splat(ATTENUATION_FLOOR as f32))
}

/// The unit vectors from the lanes' points `p` to a light at `position`, and the distances.
#[inline(always)]
fn to_light<I: Isa>(position: Vec3, p: &Vec3x8<I>, exceptional: &mut Mask8<I>) -> (Vec3x8<I>, F32x8<I>) {
    let mut l = p.toward(position);
    let d = normalize(&mut l, exceptional);
    (l, d)
}

crate::with_avx2! {
    /// Shades `count` lanes (`count ≤ LANES`): writes `C ⊙ (ambient + Σ direct)` for point
    /// `p`, normal `n` (any length) and surface color `c` into `out`, with the eye at `eye`,
    /// on AVX2 where the CPU has it. `power` must be `Power::new(material.shininess)`.
    #[inline(never)]
    pub fn shade_lanes[const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool][SPECULAR, ATTENUATION, BLINN](
        lights: &LightSet,
        lit: (&Material, Vec3),
        power: Power,
        eye: Eye,
        p: &Vec3Lanes,
        normal: &Vec3Lanes,
        c: &Vec3Lanes,
        count: usize,
        out: &mut Vec3Lanes,
    ) => shade_lanes_on(isa)
}

/// [`shade_lanes`] on the instruction set `isa`, for the kernels that run on it.
#[inline(always)]
pub(crate) fn shade_lanes_on<I: Isa, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    isa: I,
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
    let splat = |x| F32x8::splat(isa, x);
    let mut exceptional = Mask8::none(isa);
    let point = Vec3x8::load(isa, p);
    let mut n = Vec3x8::load(isa, normal);
    normalize(&mut n, &mut exceptional);
    let mut v = n;
    if SPECULAR {
        match eye {
            Eye::At(eye) => {
                v = point.toward(eye);
                normalize(&mut v, &mut exceptional);
            }
            // The infinite viewer: one v (n where the camera gives none).
            Eye::Toward(toward) if toward != Vec3::ZERO => v = Vec3x8::splat(isa, toward),
            Eye::Toward(_) => {}
        }
    }
    let mut sum = Vec3x8::splat(isa, lights.ambient(material));
    let colors = |ld: Vec3, ls: Vec3| ((material.kd * ld).saturate(), (material.ks * ls).saturate());
    for light in &lights.points {
        let (l, d) = to_light(light.position, &point, &mut exceptional);
        let f = if ATTENUATION { Some(attenuation(d, &light.attenuation)) } else { None };
        let vectors = (&n, &l, &v);
        add_direct::<I, SPECULAR, BLINN>(
            &mut sum,
            vectors,
            colors(light.ld, light.ls),
            power,
            f,
            &mut exceptional,
        );
    }
    for light in &lights.directionals {
        let l = Vec3x8::splat(isa, -light.direction);
        let vectors = (&n, &l, &v);
        add_direct::<I, SPECULAR, BLINN>(
            &mut sum,
            vectors,
            colors(light.ld, light.ls),
            power,
            None,
            &mut exceptional,
        );
    }
    for light in &lights.spots {
        let (l, d) = to_light(light.position, &point, &mut exceptional);
        let cone = &light.cone;
        // cosθ = −l·s, and max(cosθ, 0) for the falloff's power.
        let cosine = -l.dot(Vec3x8::splat(isa, light.direction));
        let within = cosine.ge(splat(cone.cos_cutoff));
        // No lane inside the cone: the light adds exactly nothing (a zero factor times
        // saturated terms), so its terms are skipped.
        if !within.any() {
            continue;
        }
        let falloff = Power::new(cone.exponent).apply_wide(cosine.max(splat(0.0)));
        let factor = if ATTENUATION { attenuation(d, &light.attenuation) } else { splat(1.0) };
        let spot = if cone.cos_inner > cone.cos_cutoff {
            let ramp = (cosine - splat(cone.cos_cutoff)) / splat(cone.cos_inner - cone.cos_cutoff);
            // Clamped to [0, 1] (a NaN only in an exceptional lane, shaded again).
            ramp.min(splat(1.0)).max(splat(0.0)) * falloff
        } else {
            falloff
        };
        let spot = within.select(spot, splat(0.0));
        let inside = spot.gt(splat(0.0));
        // (Nor where the falloff is zero in every lane.)
        if !inside.any() {
            continue;
        }
        let factor = inside.select(factor * spot, splat(0.0));
        let vectors = (&n, &l, &v);
        let colors = colors(light.ld, light.ls);
        add_direct::<I, SPECULAR, BLINN>(&mut sum, vectors, colors, power, Some(factor), &mut exceptional);
    }
    // Every lane at once (those past `count` are not used), then the rare exceptional ones.
    // `I = E + C ⊙ Σ`: E is `emission` (zero where the kernel adds it after a texture).
    let (c_lanes, m) = (Vec3x8::load(isa, c), splat(f32::MAX));
    let e = Vec3x8::splat(isa, emission);
    *out = Vec3x8 {
        x: (e.x + (c_lanes.x * sum.x).min(m)).min(m),
        y: (e.y + (c_lanes.y * sum.y).min(m)).min(m),
        z: (e.z + (c_lanes.z * sum.z).min(m)).min(m),
    }
    .store();
    let exceptional = exceptional.bits();
    if exceptional != 0 {
        let material = Material { emission, ..*material };
        for i in 0..count {
            if exceptional >> i & 1 != 0 {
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

    /// [`shade_lanes_on`] of all lanes on `isa`.
    fn shade_on<I: Isa, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
        isa: I,
        (lights, material, power, eye, [p, n, c]): (&LightSet, &Material, Power, Eye, [&Vec3Lanes; 3]),
    ) -> Vec3Lanes {
        let mut out = Vec3Lanes::default();
        let lit = (material, material.emission);
        shade_lanes_on::<I, SPECULAR, ATTENUATION, BLINN>(
            isa, lights, lit, power, eye, p, n, c, LANES, &mut out,
        );
        out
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
            // Each instruction set gives the same bits (what the one chosen at run time gave).
            let inputs = (&lights, &material, power, eye, [&p, &n, &c]);
            let bits = |v: Vec3| v.to_array().map(f32::to_bits);
            let same = |a: &Vec3Lanes| (0..LANES).all(|i| bits(a.get(i)) == bits(out.get(i)));
            assert!(
                same(&shade_on::<_, SPECULAR, ATTENUATION, BLINN>(Baseline, inputs)),
                "seed {seed}: baseline"
            );
            #[cfg(target_arch = "x86_64")]
            if let Some(isa) = crate::wide::Avx2::detect() {
                assert!(same(&shade_on::<_, SPECULAR, ATTENUATION, BLINN>(isa, inputs)), "seed {seed}: AVX2");
            }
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
    fn every_integer_power_is_square_and_multiply_bit_for_bit() {
        // The unrolled exponents and the loop: the same multiplications in the same order.
        let x = [0.0, 1e-3, 0.25, 0.5, 0.9, 0.999_9, 1.0, 0.75];
        for k in 1..=1024 {
            let got = Power::Integer(k).apply(&x);
            for i in 0..LANES {
                let (mut result, mut base, mut bits) = (1.0f32, x[i], k);
                while bits > 0 {
                    if bits & 1 == 1 {
                        result *= base;
                    }
                    base *= base;
                    bits >>= 1;
                }
                assert_eq!(got[i].to_bits(), result.to_bits(), "{}^{k}", x[i]);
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
