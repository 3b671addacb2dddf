//! Each item of SPEC §1 "Defined at the extremes", in f32 and f64.

use glam::{DVec3, Vec3};
use ilumina_lighting_math::*;

fn material() -> Material<Vec3> {
    Material::new(Vec3::splat(0.2), Vec3::new(0.9, 0.5, 0.5), Vec3::ONE, 100.0).unwrap()
}

fn point_light(position: Vec3, k: (f32, f32, f32)) -> Light<Vec3> {
    PointLight::new(position, LightColors::default(), Attenuation::new(k.0, k.1, k.2).unwrap())
        .unwrap()
        .into()
}

fn all_lights() -> Vec<Light<Vec3>> {
    vec![
        AmbientLight::new(Vec3::splat(0.1)).unwrap().into(),
        point_light(Vec3::new(0.0, 0.0, 2.0), (1.0, 0.1, 0.01)),
        DirectionalLight::new(Vec3::new(0.0, 0.0, -1.0), LightColors::default()).unwrap().into(),
        SpotLight::new(
            Vec3::new(0.0, 0.0, 3.0),
            -Vec3::Z,
            LightColors::default(),
            Attenuation::NONE,
            SpotCone::from_degrees(30.0, 20.0, 2.0).unwrap(),
        )
        .unwrap()
        .into(),
    ]
}

fn assert_finite(i: Vec3) {
    assert!(i.is_finite(), "not finite: {i:?}");
    assert!(i.min_element() >= 0.0, "negative: {i:?}");
}

#[test]
fn zero_normal_gives_ambient_only() {
    let m = material();
    let lights = all_lights();
    let ambient = ambient_term(&m, &lights);
    for normal in [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0), Vec3::new(f32::INFINITY, 0.0, 0.0)] {
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            let i =
                shade(&m, &lights, model, SurfacePoint::new(Vec3::ZERO, normal, Vec3::ONE), Vec3::Z * 5.0);
            assert_eq!(i, ambient, "normal {normal:?}");
        }
        let set = LightSet::new(&lights);
        let summary = LightSummary::of(&lights, &[m]);
        assert_eq!(
            set.shade(
                Terms::of(&summary, SpecularModel::Phong),
                &m,
                SurfacePoint::new(Vec3::ZERO, normal, Vec3::ONE),
                Vec3::Z
            ),
            ambient
        );
    }
    // f64 too
    let lights64: Vec<Light<DVec3>> = lights.iter().map(Light::convert).collect();
    let m64 = m.convert::<DVec3>();
    let i = shade(
        &m64,
        &lights64,
        SpecularModel::Phong,
        SurfacePoint::new(DVec3::ZERO, DVec3::ZERO, DVec3::ONE),
        DVec3::Z,
    );
    assert_eq!(i, ambient_term(&m64, &lights64));
}

#[test]
fn light_exactly_at_the_point_uses_l_equals_n() {
    let m = material();
    // kc = 0 and d = 0: the floor keeps f_att = 1e6, l = n, n·l = 1.
    let light = point_light(Vec3::new(1.0, 2.0, 3.0), (0.0, 1.0, 1.0));
    let i = shade(
        &m,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::new(1.0, 2.0, 3.0), Vec3::Z, Vec3::ONE),
        Vec3::new(1.0, 2.0, 8.0),
    );
    assert_finite(i);
    // diffuse: Kd·1·1e6 = 0.9e6; specular: v = n, r = n, S = 1: Ks·1e6 → R = 1.9e6
    approx::assert_relative_eq!(i.x, 1.9e6, max_relative = 1e-5);
}

#[test]
fn kc_zero_near_the_light_is_finite() {
    let m = material();
    for distance in [0.0_f32, 1e-30, 1e-7, 1e-3] {
        let light = point_light(Vec3::new(0.0, 0.0, distance), (0.0, 0.0, 1.0));
        let i = shade(
            &m,
            &[light],
            SpecularModel::Phong,
            SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
            Vec3::Z * 4.0,
        );
        assert_finite(i);
    }
}

#[test]
fn eye_exactly_at_the_point_uses_v_equals_n() {
    let m = material();
    let light = point_light(Vec3::new(0.0, 0.0, 2.0), (1.0, 0.0, 0.0));
    let i = shade(
        &m,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::ZERO,
    );
    // l = n = v = z: diffuse Kd, S = 1: (1.9, 1.5, 1.5)
    assert_eq!(i, Vec3::new(1.9, 1.5, 1.5));
    let b = shade(
        &m,
        &[light],
        SpecularModel::BlinnPhong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::ZERO,
    );
    assert_eq!(b, Vec3::new(1.9, 1.5, 1.5));
}

#[test]
fn shininess_across_its_range() {
    let lights = all_lights();
    for alpha in [0.0_f32, 1e-6, 1.0, 100.0, 1e4, 1e6] {
        let m = Material::new(Vec3::splat(0.2), Vec3::ONE, Vec3::ONE, alpha).unwrap();
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            for p in [Vec3::ZERO, Vec3::new(0.3, -0.2, 0.0), Vec3::new(5.0, 5.0, 0.0)] {
                assert_finite(shade(
                    &m,
                    &lights,
                    model,
                    SurfacePoint::new(p, Vec3::Z, Vec3::ONE),
                    Vec3::new(1.0, 0.0, 4.0),
                ));
            }
        }
    }
    // α = 0: S = 1 wherever n·l > 0, even where v·r ≤ 0.
    let flat = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ONE, 0.0).unwrap();
    let light = point_light(Vec3::new(1.0, 0.0, 1.0), (1.0, 0.0, 0.0));
    let i = shade(
        &flat,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::new(1.0, 0.0, 0.01),
    );
    approx::assert_relative_eq!(i, Vec3::ONE, max_relative = 1e-6);
    assert!(Material::new(Vec3::ONE, Vec3::ONE, Vec3::ONE, 1.1e6_f32).is_err());
}

#[test]
fn distance_up_to_1e30() {
    let m = material();
    for d in [1e10_f32, 1e20, 1e25, 1e30, 3e38] {
        for k in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)] {
            let light = point_light(Vec3::new(0.0, 0.0, d), k);
            let i = shade(
                &m,
                &[light],
                SpecularModel::Phong,
                SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
                Vec3::Z * 4.0,
            );
            assert_finite(i);
        }
    }
    // f64 at 1e30 with kq: d² = 1e60 fine, f_att = 1e-60.
    let far = PointLight::new(
        DVec3::new(0.0, 0.0, 1e30),
        LightColors { la: DVec3::ZERO, ld: DVec3::ONE, ls: DVec3::ZERO },
        Attenuation::new(0.0, 0.0, 1.0).unwrap(),
    )
    .unwrap();
    let m64 = Material::new(DVec3::ZERO, DVec3::ONE, DVec3::ZERO, 1.0).unwrap();
    let i = shade(
        &m64,
        &[far.into()],
        SpecularModel::Phong,
        SurfacePoint::new(DVec3::ZERO, DVec3::Z, DVec3::ONE),
        DVec3::Z,
    );
    approx::assert_relative_eq!(i.x, 1e-60, max_relative = 1e-12);
}

#[test]
fn normals_of_extreme_length() {
    let m = material();
    let lights = all_lights();
    let unit = shade(
        &m,
        &lights,
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::new(0.5, 0.0, 4.0),
    );
    for scale in [1e-30_f32, 1e-20, 1e20, 1e30] {
        let i = shade(
            &m,
            &lights,
            SpecularModel::Phong,
            SurfacePoint::new(Vec3::ZERO, Vec3::Z * scale, Vec3::ONE),
            Vec3::new(0.5, 0.0, 4.0),
        );
        approx::assert_relative_eq!(i, unit, max_relative = 1e-6);
    }
}

#[test]
fn out_of_domain_parameters_are_rejected_by_name() {
    let nan = f32::NAN;
    assert_eq!(
        Material::new(Vec3::new(-0.1, 0.0, 0.0), Vec3::ONE, Vec3::ONE, 1.0).unwrap_err().parameter.name(),
        "ka"
    );
    assert_eq!(
        Material::new(Vec3::ONE, Vec3::new(nan, 0.0, 0.0), Vec3::ONE, 1.0).unwrap_err().parameter.name(),
        "kd"
    );
    assert_eq!(
        Material::new(Vec3::ONE, Vec3::ONE, Vec3::splat(f32::INFINITY), 1.0).unwrap_err().parameter.name(),
        "ks"
    );
    assert_eq!(
        Material::new(Vec3::ONE, Vec3::ONE, Vec3::ONE, -1.0).unwrap_err().parameter.name(),
        "shininess"
    );
    assert_eq!(
        Material::new(Vec3::ONE, Vec3::ONE, Vec3::ONE, nan).unwrap_err().parameter.name(),
        "shininess"
    );
    assert_eq!(Attenuation::new(0.0_f32, 0.0, 0.0).unwrap_err().parameter.name(), "attenuation");
    assert_eq!(Attenuation::new(1.0_f32, -0.1, 0.0).unwrap_err().parameter.name(), "attenuation");
    assert_eq!(Attenuation::new(1.0_f32, nan, 0.0).unwrap_err().parameter.name(), "attenuation");
    assert_eq!(AmbientLight::new(Vec3::new(0.0, -1.0, 0.0)).unwrap_err().parameter.name(), "la");
    let k = Attenuation::NONE;
    assert_eq!(
        PointLight::new(Vec3::splat(nan), LightColors::default(), k).unwrap_err().parameter.name(),
        "position"
    );
    assert_eq!(
        PointLight::new(Vec3::ZERO, LightColors { la: Vec3::ZERO, ld: -Vec3::ONE, ls: Vec3::ONE }, k)
            .unwrap_err()
            .parameter
            .name(),
        "ld"
    );
    assert_eq!(
        PointLight::new(Vec3::ZERO, LightColors { la: Vec3::ZERO, ld: Vec3::ONE, ls: -Vec3::ONE }, k)
            .unwrap_err()
            .parameter
            .name(),
        "ls"
    );
    assert_eq!(
        DirectionalLight::new(Vec3::ZERO, LightColors::default()).unwrap_err().parameter.name(),
        "direction"
    );
    let spot = |cutoff: f32, inner: f32| {
        let cone = SpotCone::from_degrees(cutoff, inner, 0.0)?;
        SpotLight::new(Vec3::ZERO, -Vec3::Z, LightColors::default(), k, cone).map(|_| ())
    };
    assert_eq!(spot(0.0, 0.0).unwrap_err().parameter.name(), "cutoff");
    assert_eq!(spot(90.5, 10.0).unwrap_err().parameter.name(), "cutoff");
    assert_eq!(spot(30.0, 40.0).unwrap_err().parameter.name(), "inner");
    assert!(spot(90.0, 90.0).is_ok());
    let message = Attenuation::new(0.0_f32, 0.0, 0.0).unwrap_err().to_string();
    assert_eq!(message, "`attenuation` coefficients must not all be zero");
}

#[test]
fn grazing_and_tangent_light() {
    let m = material();
    // light in the tangent plane: n·l = 0 exactly → diffuse 0 and no highlight
    let tangent = point_light(Vec3::new(5.0, 0.0, 0.0), (1.0, 0.0, 0.0));
    let i = shade(
        &m,
        &[tangent],
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::new(-5.0, 0.0, 0.0),
    );
    assert_eq!(i, Vec3::ZERO);
    // 89.99°: a tiny positive n·l = cos(89.99°) = 1.745e-4
    let angle = 89.99_f64.to_radians();
    let grazing = point_light(Vec3::new(angle.sin() as f32, 0.0, angle.cos() as f32) * 10.0, (1.0, 0.0, 0.0));
    let i = shade(
        &m,
        &[grazing],
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE),
        Vec3::new(-1.0, 0.0, 1.0),
    );
    approx::assert_relative_eq!(i.y, 0.5 * 1.745_329e-4, max_relative = 1e-3);
}

#[test]
fn spot_edges_hard_and_soft() {
    let m = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
    let spot = |inner: f32| -> Light<Vec3> {
        SpotLight::new(
            Vec3::new(0.0, 0.0, 1.0),
            -Vec3::Z,
            LightColors { la: Vec3::ZERO, ld: Vec3::ONE, ls: Vec3::ZERO },
            Attenuation::NONE,
            SpotCone::from_degrees(45.0, inner, 0.0).unwrap(),
        )
        .unwrap()
        .into()
    };
    let at = |light: Light<Vec3>, x: f32| {
        shade(
            &m,
            &[light],
            SpecularModel::Phong,
            SurfacePoint::new(Vec3::new(x, 0.0, 0.0), Vec3::Z, Vec3::ONE),
            Vec3::Z,
        )
        .x
    };
    // x = 0.99 is at 44.7°, inside the 45° hard cone; x = 1.01 at 45.3° outside.
    assert!(at(spot(45.0), 0.99) > 0.5);
    assert_eq!(at(spot(45.0), 1.01), 0.0);
    // soft edge (inner 30°): at 44.7° the ramp is nearly 0.
    assert!(at(spot(30.0), 0.99) < 0.05);
}

#[test]
fn huge_finite_input_saturates_instead_of_overflowing() {
    let big = Vec3::splat(3e38);
    let material = Material::new(big, big, big, 1.0).unwrap();
    let light = |x: f32| -> Light {
        PointLight::new(
            Vec3::new(x, 0.0, 5.0),
            LightColors { la: big, ld: big, ls: big },
            Attenuation::new(1.0, 0.0, 0.0).unwrap(),
        )
        .unwrap()
        .into()
    };
    let mut lights = vec![AmbientLight::new(big).unwrap().into()];
    lights.extend((0..4).map(|i| light(i as f32)));
    for (point, normal, color) in [
        (Vec3::ZERO, Vec3::Z, big),
        (Vec3::ZERO, Vec3::Z, Vec3::ZERO),
        // A light in the tangent plane (n·l = 0) with Kd ⊙ Ld = ∞ would make 0 · ∞.
        (Vec3::new(0.0, 0.0, 5.0), Vec3::X, Vec3::ONE),
        (Vec3::ZERO, Vec3::ZERO, big),
    ] {
        for model in [SpecularModel::Phong, SpecularModel::BlinnPhong] {
            let i = shade(
                &material,
                &lights,
                model,
                SurfacePoint::new(point, normal, color),
                Vec3::new(0.0, 1.0, 10.0),
            );
            assert!(i.is_finite(), "{i} at {point} {normal} {color}");
            let set = LightSet::new(&lights);
            let summary = LightSummary::of(&lights, &[material]);
            let j = set.shade(
                Terms::of(&summary, model),
                &material,
                SurfacePoint::new(point, normal, color),
                Vec3::new(0.0, 1.0, 10.0),
            );
            assert!(j.is_finite(), "{j}");
        }
    }
    // Saturated: the largest finite value where the exact sum is larger.
    let i = shade(
        &material,
        &lights,
        SpecularModel::Phong,
        SurfacePoint::new(Vec3::ZERO, Vec3::Z, big),
        Vec3::new(0.0, 1.0, 10.0),
    );
    assert_eq!(i, Vec3::splat(f32::MAX));
}

/// The fixed-function parts at their extremes: an emission past `f32::MAX` in the sum
/// saturates, a negative or non-finite emission is refused by name, and the infinite viewer
/// without a view axis (`eye = target`) lights as the eye at `p` does (`v = n`).
#[test]
fn emission_and_the_infinite_viewer_at_the_extremes() {
    let glowing = Material { emission: Vec3::splat(f32::MAX), ..Material::default() };
    let light: Light = PointLight::at(Vec3::new(0.0, 0.0, 2.0)).validated().unwrap().into();
    let surface = SurfacePoint::at(Vec3::ZERO, Vec3::Z);
    let i = shade(&glowing, &[light], SpecularModel::Phong, surface, Vec3::Z * 3.0);
    assert!(i.is_finite() && i.x == f32::MAX, "{i:?}");
    for bad in [Vec3::new(-0.1, 0.0, 0.0), Vec3::splat(f32::NAN), Vec3::splat(f32::INFINITY)] {
        let error = Material { emission: bad, ..Material::default() }.validate().unwrap_err();
        assert_eq!(error.parameter, Parameter::Emission);
    }
    let no_axis = Eye::infinite(Vec3::ONE, Vec3::ONE);
    let m = Material::default();
    let at_p = shade(&m, &[light], SpecularModel::Phong, surface, Vec3::ZERO);
    assert_eq!(shade(&m, &[light], SpecularModel::Phong, surface, no_axis), at_p);
    assert_eq!(Viewer::Infinite.eye(Vec3::ONE, Vec3::ONE), no_axis);
}
