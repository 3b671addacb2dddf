//! The lesson's own parameters at surface points of the unit cube, with the arithmetic
//! written out: light at (−5, −5, 5), La = Ld = Ls = 1, Ka = 0.2, Kd = (0.9, 0.5, 0.5),
//! Ks = 1, α = 100, attenuation (0.0001, 0.03, 0.01), eye at (3 sin π/4, 3 cos π/4, 2).

use approx::assert_relative_eq;
use glam::DVec3;
use ilumina_lighting_math::*;

fn lesson() -> (Material<DVec3>, Light<DVec3>, DVec3) {
    let material = Material::new(DVec3::splat(0.2), DVec3::new(0.9, 0.5, 0.5), DVec3::ONE, 100.0).unwrap();
    let light = PointLight::new(
        DVec3::new(-5.0, -5.0, 5.0),
        LightColors { la: DVec3::ONE, ld: DVec3::ONE, ls: DVec3::ONE },
        Attenuation::new(0.0001, 0.03, 0.01).unwrap(),
    )
    .unwrap();
    let theta = std::f64::consts::FRAC_PI_4;
    (material, light.into(), DVec3::new(3.0 * theta.sin(), 3.0 * theta.cos(), 2.0))
}

#[test]
fn top_face_centre() {
    let (material, light, eye) = lesson();
    let p = DVec3::new(0.0, 0.0, 0.5);
    let n = DVec3::Z;
    // P − p = (−5, −5, 4.5); d = √(25 + 25 + 20.25) = √70.25 = 8.381527307
    let (l, d) = direction_to_light(DVec3::new(-5.0, -5.0, 5.0), p, n);
    assert_relative_eq!(d, 70.25_f64.sqrt(), max_relative = 1e-15);
    // n·l = 4.5 / 8.381527307 = 0.536894988
    assert_relative_eq!(n.dot(l), 0.536_894_987_645, max_relative = 1e-11);
    // f_att = 1 / (0.0001 + 0.03·8.381527 + 0.01·70.25) = 1 / 0.954045819 = 1.048167687
    let k = Attenuation::new(0.0001, 0.03, 0.01).unwrap();
    assert_relative_eq!(attenuation(d, &k), 1.0 / (0.0001 + 0.03 * d + 0.7025), max_relative = 1e-15);
    assert_relative_eq!(attenuation(d, &k), 1.048_167_687_401, max_relative = 1e-11);
    // v = normalize((2.1213, 2.1213, 1.5)); r = 2(n·l)n − l; v·r = 0.994689416; S = v·r^100 = 0.587150823
    let v = direction_to_eye(eye, p, n);
    assert_relative_eq!(v.dot(reflect(l, n)), 0.994_689_415_735, max_relative = 1e-11);
    assert_relative_eq!(
        specular_factor(SpecularModel::Phong, n, l, v, 100.0),
        0.587_150_822_649,
        max_relative = 1e-10
    );
    // I = 0.2 + 1.048168·(Kd·0.536895 + 0.587151)
    //   R: 0.2 + 1.048168·(0.483206 + 0.587151) = 1.321912900
    //   G, B: 0.2 + 1.048168·(0.268447 + 0.587151) = 1.096810509
    let i = shade(&material, &[light], SpecularModel::Phong, SurfacePoint::new(p, n, DVec3::ONE), eye);
    assert_relative_eq!(
        i,
        DVec3::new(1.321_912_899_751, 1.096_810_508_720, 1.096_810_508_720),
        max_relative = 1e-10
    );
}

#[test]
fn face_turned_away_is_ambient_only() {
    let (material, light, eye) = lesson();
    // X+ face centre: n·l = −4.5·… < 0 (the light is at x = −5): no diffuse, no specular.
    let i = shade(
        &material,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(DVec3::new(0.5, 0.0, 0.0), DVec3::X, DVec3::ONE),
        eye,
    );
    assert_relative_eq!(i, DVec3::splat(0.2), max_relative = 1e-15);
}

#[test]
fn side_faces_lit_without_highlight() {
    let (material, light, eye) = lesson();
    // Y− face centre: n·l = 0.536895 > 0 but v·r = −0.3405 < 0: S = 0.
    // I = 0.2 + 1.048168·Kd·0.536895 → (0.706480380, 0.481377989, 0.481377989)
    let i = shade(
        &material,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(DVec3::new(0.0, -0.5, 0.0), -DVec3::Y, DVec3::ONE),
        eye,
    );
    assert_relative_eq!(
        i,
        DVec3::new(0.706_480_379_819, 0.481_377_988_788, 0.481_377_988_788),
        max_relative = 1e-10
    );
    // X− face at (−0.5, 0.25, 0.25): d = 8.388980868, n·l = 0.536417960, f_att = 1.046551198
    let i = shade(
        &material,
        &[light],
        SpecularModel::Phong,
        SurfacePoint::new(DVec3::new(-0.5, 0.25, 0.25), -DVec3::X, DVec3::ONE),
        eye,
    );
    assert_relative_eq!(
        i,
        DVec3::new(0.705_249_972_385, 0.480_694_429_103, 0.480_694_429_103),
        max_relative = 1e-10
    );
}

#[test]
fn f32_agrees_with_f64_on_the_lesson() {
    let (material, light, eye) = lesson();
    let p = DVec3::new(0.0, 0.0, 0.5);
    let i64 =
        shade(&material, &[light], SpecularModel::Phong, SurfacePoint::new(p, DVec3::Z, DVec3::ONE), eye);
    let i32 = shade(
        &material.convert::<glam::Vec3>(),
        &[light.convert()],
        SpecularModel::Phong,
        SurfacePoint::new(convert(p), glam::Vec3::Z, glam::Vec3::ONE),
        convert::<_, glam::Vec3>(eye),
    );
    let back: DVec3 = convert(i32);
    assert_relative_eq!(back, i64, max_relative = 1e-5);
}

#[test]
fn light_set_matches_shade() {
    let (material, light, eye) = lesson();
    let set = LightSet::new(&[light]);
    let summary = LightSummary::of(&[light], &[material]);
    assert!(summary.specular && summary.attenuation && summary.points == 1);
    for (p, n) in [
        (DVec3::new(0.0, 0.0, 0.5), DVec3::Z),
        (DVec3::new(0.0, -0.5, 0.0), -DVec3::Y),
        (DVec3::new(0.5, 0.1, -0.2), DVec3::X),
    ] {
        let reference =
            shade(&material, &[light], SpecularModel::Phong, SurfacePoint::new(p, n, DVec3::ONE), eye);
        let fast = set.shade(
            Terms::of(&summary, SpecularModel::Phong),
            &material,
            SurfacePoint::new(p, n, DVec3::ONE),
            eye,
        );
        assert_relative_eq!(fast, reference, max_relative = 1e-14);
    }
}
