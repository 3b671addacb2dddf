//! Property tests over the documented domain (see the crate docs): finiteness,
//! non-negativity, the f32-vs-f64 bound, and monotonicity.

use glam::{DVec3, Vec3};
use ilumina_lighting_math::*;
use proptest::prelude::*;

fn color() -> impl Strategy<Value = DVec3> {
    (0.0..10.0_f64, 0.0..10.0_f64, 0.0..10.0_f64).prop_map(|(r, g, b)| DVec3::new(r, g, b))
}
fn position() -> impl Strategy<Value = DVec3> {
    (-100.0..100.0_f64, -100.0..100.0_f64, -100.0..100.0_f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}
fn direction() -> impl Strategy<Value = DVec3> {
    position().prop_filter("non-zero", |d| d.length() > 1e-3)
}
fn shininess() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), 0.0..1.0_f64, 1.0..200.0_f64, 200.0..1e6_f64, Just(1e6)]
}
fn attenuation_coefficients() -> impl Strategy<Value = Attenuation<f64>> {
    (0.0..10.0_f64, 0.0..10.0_f64, 0.0..10.0_f64, 0..8u8).prop_map(|(kc, kl, kq, zeros)| {
        // Exercise exact zeros too (kc = 0 is the interesting one).
        let kc = if zeros & 1 != 0 { 0.0 } else { kc };
        let kl = if zeros & 2 != 0 { 0.0 } else { kl };
        let kq = if zeros & 4 != 0 { 0.0 } else { kq };
        Attenuation::new(kc, kl, kq).unwrap_or(Attenuation::NONE)
    })
}
fn material() -> impl Strategy<Value = Material<DVec3>> {
    (color(), color(), color(), shininess()).prop_map(|(ka, kd, ks, a)| Material::new(ka, kd, ks, a).unwrap())
}
fn light() -> impl Strategy<Value = Light<DVec3>> {
    prop_oneof![
        color().prop_map(|la| AmbientLight::new(la).unwrap().into()),
        (position(), color(), color(), color(), attenuation_coefficients()).prop_map(|(p, la, ld, ls, k)| {
            PointLight::new(p, LightColors { la, ld, ls }, k).unwrap().into()
        }),
        (direction(), color(), color(), color()).prop_map(|(d, la, ld, ls)| DirectionalLight::new(
            d,
            LightColors { la, ld, ls }
        )
        .unwrap()
        .into()),
        (
            position(),
            direction(),
            color(),
            color(),
            color(),
            attenuation_coefficients(),
            0.01..90.0_f64,
            0.0..1.0_f64,
            0.0..50.0_f64
        )
            .prop_map(|(p, d, la, ld, ls, k, cutoff, inner_share, e)| {
                let inner = (cutoff * inner_share).max(0.005);
                SpotLight::new(
                    p,
                    d,
                    LightColors { la, ld, ls },
                    k,
                    SpotCone::from_degrees(cutoff, inner, e).unwrap(),
                )
                .unwrap()
                .into()
            }),
    ]
}
fn model() -> impl Strategy<Value = SpecularModel> {
    prop_oneof![Just(SpecularModel::Phong), Just(SpecularModel::BlinnPhong)]
}

/// The documented f32 bound: |I32 − I64| ≤ 2e-4·(1 + α)·(1 + |I64|) per channel.
fn f32_bound(alpha: f64, reference: f64) -> f64 {
    2e-4 * (1.0 + alpha) * (1.0 + reference.abs())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn shade_is_finite_and_non_negative(
        m in material(), lights in proptest::collection::vec(light(), 0..6),
        p in position(), n in position(), e in position(), c in color(), model in model(),
    ) {
        let i = shade(&m, &lights, model, SurfacePoint::new(p, n, c), e);
        prop_assert!(i.is_finite(), "{i:?}");
        prop_assert!(i.min_element() >= 0.0, "{i:?}");
        let m32 = m.convert::<Vec3>();
        let l32: Vec<Light<Vec3>> = lights.iter().map(Light::convert).collect();
        let i32 = shade(&m32, &l32, model, SurfacePoint::new(convert(p), convert(n), convert(c)), convert::<_, Vec3>(e));
        prop_assert!(i32.is_finite(), "{i32:?}");
        prop_assert!(i32.min_element() >= 0.0, "{i32:?}");
    }

    #[test]
    fn f32_within_the_documented_bound_of_f64(
        m in material(), lights in proptest::collection::vec(light(), 1..4),
        p in position(), n in direction(), e in position(), model in model(),
    ) {
        // Keep the points apart from the lights and eye so that directions are well defined
        // in f32 (at 1e-7 distances the direction itself is only known to f32 precision).
        let i64 = shade(&m, &lights, model, SurfacePoint::new(p, n, DVec3::ONE), e);
        let m32 = m.convert::<Vec3>();
        let l32: Vec<Light<Vec3>> = lights.iter().map(Light::convert).collect();
        // Use the f32-rounded inputs for the reference too: the bound is on the arithmetic.
        let p32: Vec3 = convert(p);
        let n32: Vec3 = convert(n);
        let e32: Vec3 = convert(e);
        let m64r = m32.convert::<DVec3>();
        let l64r: Vec<Light<DVec3>> = l32.iter().map(Light::convert).collect();
        let reference = shade(&m64r, &l64r, model, SurfacePoint::new(convert(p32), convert(n32), DVec3::ONE), convert::<_, DVec3>(e32));
        let i32 = shade(&m32, &l32, model, SurfacePoint::new(p32, n32, Vec3::ONE), e32);
        let got: DVec3 = convert(i32);
        for k in 0..3 {
            let bound = f32_bound(m.shininess, reference[k]);
            prop_assert!((got[k] - reference[k]).abs() <= bound,
                "channel {k}: f32 {} vs f64 {} (bound {bound}); unrounded f64 {}", got[k], reference[k], i64[k]);
        }
    }

    #[test]
    fn farther_is_never_brighter(
        k in attenuation_coefficients(), d in 0.0..1e6_f64, extra in 0.0..1e6_f64,
    ) {
        prop_assert!(attenuation(d + extra, &k) <= attenuation(d, &k));
        let k32 = k.convert::<f32>();
        prop_assert!(attenuation((d + extra) as f32, &k32) <= attenuation(d as f32, &k32));
    }

    #[test]
    fn larger_cutoff_is_never_darker(
        cos_theta in -1.0..1.0_f64, cutoff in 0.01..90.0_f64, more in 0.0..90.0_f64, exponent in 0.0..20.0_f64,
    ) {
        let wider = (cutoff + more).min(90.0);
        let narrow = SpotCone::from_degrees(cutoff, cutoff, exponent).unwrap();
        let wide = SpotCone::from_degrees(wider, wider, exponent).unwrap();
        prop_assert!(spot_factor(cos_theta, &wide) >= spot_factor(cos_theta, &narrow));
        let (n32, w32) = (narrow.convert::<f32>(), wide.convert::<f32>());
        prop_assert!(spot_factor(cos_theta as f32, &w32) >= spot_factor(cos_theta as f32, &n32));
    }

    #[test]
    fn light_set_equals_shade(
        m in material(), lights in proptest::collection::vec(light(), 0..6),
        p in position(), n in position(), e in position(), c in color(), model in model(),
    ) {
        let reference = shade(&m, &lights, model, SurfacePoint::new(p, n, c), e);
        let summary = LightSummary::of(&lights, &[m]);
        let fast = LightSet::new(&lights).shade(Terms::of(&summary, model), &m, SurfacePoint::new(p, n, c), e);
        for k in 0..3 {
            prop_assert!((fast[k] - reference[k]).abs() <= 1e-9 * (1.0 + reference[k].abs()), "{fast:?} vs {reference:?}");
        }
    }

    #[test]
    fn terms_are_finite_for_any_distance(
        k in attenuation_coefficients(), exponent in -30.0..38.0_f32,
    ) {
        let d = 10f32.powf(exponent);
        let f = attenuation(d, &k.convert::<f32>());
        prop_assert!(f.is_finite() && f >= 0.0 && f <= 1.0 / ATTENUATION_FLOOR as f32 * 1.0001);
    }
}

fn degrees() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(90.0),
        Just(90.0001),
        Just(-30.0),
        Just(f64::NAN),
        -10.0..100.0_f64,
        0.0..90.0_f64
    ]
}

proptest! {
    /// The named-parts builders build what the positional constructors build, and accept and
    /// refuse the same values (the cone's degrees included).
    #[test]
    fn builders_agree_with_constructors(
        p in position(), d in direction(), la in color(), ld in color(), ls in color(),
        kc in -1.0..10.0_f64, kl in 0.0..10.0_f64, kq in 0.0..10.0_f64,
        cutoff in degrees(), inner in degrees(), exponent in -1.0..50.0_f64,
    ) {
        let colors = LightColors { la, ld, ls };
        let point = PointLight::new(p, colors, Attenuation { kc, kl, kq }).and_then(|l| Attenuation::new(kc, kl, kq).map(|_| l));
        let built = PointLight::at(p).with_colors(colors).attenuated(kc, kl, kq).validated();
        prop_assert_eq!(point, built);
        let cone = SpotCone::from_degrees(cutoff, inner, exponent);
        let spot = cone.and_then(|cone| SpotLight::new(p, d, colors, Attenuation::NONE, cone));
        let built = SpotLight::at(p, d).with_colors(colors).with_cone_degrees(cutoff, inner, exponent).validated();
        prop_assert_eq!(spot.is_ok(), built.is_ok(), "{:?} vs {:?}", spot, built);
        if let (Ok(spot), Ok(built)) = (spot, built) {
            prop_assert!((spot.cone.cos_cutoff - built.cone.cos_cutoff).abs() < 1e-12);
            prop_assert!((spot.direction - built.direction).length() < 1e-12);
            prop_assert!(Light::from(spot).validate().is_ok());
        }
        let sun = DirectionalLight::new(d, colors);
        prop_assert_eq!(sun, DirectionalLight::along(d).with_colors(colors).validated());
    }

    /// A light's `validate` refuses a non-unit direction in its public field, and a colour
    /// pushed out of the domain.
    #[test]
    fn validate_checks_public_fields(d in direction(), scale in 1.01..100.0_f64, la in color()) {
        let mut sun = DirectionalLight::along(d).validated().unwrap();
        prop_assert!(sun.validate().is_ok());
        sun.direction *= scale;
        prop_assert_eq!(sun.validate().unwrap_err().parameter, Parameter::Direction);
        let mut lamp = PointLight::at(DVec3::ZERO).with_colors(LightColors::all(la)).validated().unwrap();
        lamp.ld = -lamp.ld - DVec3::ONE;
        prop_assert_eq!(Light::from(lamp).validate().unwrap_err().parameter, Parameter::Ld);
    }
}

fn eye() -> impl Strategy<Value = Eye<DVec3>> {
    prop_oneof![
        position().prop_map(Eye::At),
        (position(), position()).prop_map(|(e, t)| Eye::infinite(e, t)),
        Just(Eye::Toward(DVec3::ZERO)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    /// Emission is added once, unlit, unattenuated and not multiplied by `C`: `I(E) = E + I(0)`
    /// for every light set, point and eye, f32 and f64 finite and non-negative.
    #[test]
    fn emission_is_added_once(
        m in material(), emission in color(), lights in proptest::collection::vec(light(), 0..6),
        p in position(), n in position(), eye in eye(), c in color(), model in model(),
    ) {
        let glowing = Material { emission, ..m };
        let surface = SurfacePoint::new(p, n, c);
        let lit = shade(&glowing, &lights, model, surface, eye);
        let unlit = shade(&m, &lights, model, surface, eye);
        for k in 0..3 {
            prop_assert!((lit[k] - (emission[k] + unlit[k])).abs() <= 1e-12 * (1.0 + lit[k]), "{lit:?} vs {unlit:?}");
        }
        // No light at all: E alone.
        prop_assert_eq!(shade(&glowing, &[], model, surface, eye), emission);
        let summary = LightSummary::of(&lights, &[glowing]);
        let fast = LightSet::new(&lights).shade(Terms::of(&summary, model), &glowing, surface, eye);
        for k in 0..3 {
            prop_assert!((fast[k] - lit[k]).abs() <= 1e-9 * (1.0 + lit[k]), "{fast:?} vs {lit:?}");
        }
        let g32 = glowing.convert::<Vec3>();
        let l32: Vec<Light<Vec3>> = lights.iter().map(Light::convert).collect();
        let s32 = SurfacePoint::new(convert(p), convert(n), convert(c));
        let i32 = shade(&g32, &l32, model, s32, eye.convert::<Vec3>());
        prop_assert!(i32.is_finite() && i32.min_element() >= 0.0, "{i32:?}");
    }

    /// The infinite viewer is a local eye one unit from `p` along `v`, everywhere; without a
    /// view axis (`eye = target`) it is the eye at `p` (`v = n`).
    #[test]
    fn infinite_viewer_is_one_direction_everywhere(
        m in material(), lights in proptest::collection::vec(light(), 0..6),
        p in position(), n in direction(), e in position(), t in position(), c in color(), model in model(),
    ) {
        let surface = SurfacePoint::new(p, n, c);
        let infinite = Eye::infinite(e, t);
        let v = match infinite { Eye::Toward(v) => v, Eye::At(_) => unreachable!() };
        let as_local = if v == DVec3::ZERO { p } else { p + v };
        let a = shade(&m, &lights, model, surface, infinite);
        let b = shade(&m, &lights, model, surface, as_local);
        prop_assert!(a.is_finite());
        for k in 0..3 {
            let tolerance = 1e-9 * (1.0 + m.shininess) * (1.0 + b[k].abs());
            prop_assert!((a[k] - b[k]).abs() <= tolerance, "{a:?} vs {b:?}");
        }
        let i32 = shade(&m.convert::<Vec3>(), &lights.iter().map(Light::convert).collect::<Vec<Light<Vec3>>>(), model,
            SurfacePoint::new(convert(p), convert(n), convert(c)), infinite.convert::<Vec3>());
        prop_assert!(i32.is_finite() && i32.min_element() >= 0.0, "{i32:?}");
    }

    /// A back face of a two-sided material is lit as a front face whose normal is negated;
    /// one-sided materials and front faces keep their normals.
    #[test]
    fn two_sided_back_faces_are_lit_with_the_negated_normal(
        m in material(), lights in proptest::collection::vec(light(), 0..6),
        p in position(), n in position(), e in position(), c in color(), model in model(), back in any::<bool>(),
    ) {
        let two_sided = Material { two_sided: true, ..m };
        let facing = two_sided.facing_normal(n, back);
        prop_assert_eq!(facing, if back { -n } else { n });
        prop_assert_eq!(m.facing_normal(n, back), n);
        let lit = shade(&two_sided, &lights, model, SurfacePoint::new(p, facing, c), e);
        let flipped = shade(&m, &lights, model, SurfacePoint::new(p, if back { -n } else { n }, c), e);
        prop_assert_eq!(lit, flipped);
    }
}
