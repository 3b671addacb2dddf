//! Any pixel explained (`ilumina::probe`): the lesson's equation worked by hand at a pixel of
//! its cube, to 1e-6; and on each model and backend, the value the probe says the shading
//! model gives is the pixel the renderer drew, to 1/255.

use glam::DVec3;
use ilumina::probe::{probe, Rule};
use ilumina_tests::load;
use scene::{Choice, Scene, Shading};

/// The lesson's equation by hand (SPEC §1) for its one point light, written out term by term
/// without lighting-math: `I = C ⊙ (Ka ⊙ La + f_att · (Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S))`.
fn by_hand(scene: &Scene, p: DVec3, n: DVec3, c: DVec3) -> DVec3 {
    let lighting_math::Light::Point(light) = scene.lights[0] else {
        panic!("the lesson's light is a point light")
    };
    let m = scene.objects[0].parts[0].material;
    let (ka, kd, ks, alpha) = (m.ka.as_dvec3(), m.kd.as_dvec3(), m.ks.as_dvec3(), m.shininess as f64);
    let (la, ld, ls) = (light.la.as_dvec3(), light.ld.as_dvec3(), light.ls.as_dvec3());
    let position = light.position.as_dvec3();
    let (kc, kl, kq) =
        (light.attenuation.kc as f64, light.attenuation.kl as f64, light.attenuation.kq as f64);
    let n = n.normalize();
    let d = (position - p).length();
    let l = (position - p) / d;
    let f_att = 1.0 / (kc + kl * d + kq * d * d);
    let v = (scene.camera.eye.as_dvec3() - p).normalize();
    let n_dot_l = n.dot(l);
    let r = 2.0 * n_dot_l * n - l;
    let s = if n_dot_l > 0.0 { v.dot(r).max(0.0).powf(alpha) } else { 0.0 };
    c * (ka * la + f_att * (kd * ld * n_dot_l.max(0.0) + ks * ls * s))
}

#[test]
fn the_lessons_cube_matches_the_equation_by_hand() {
    let mut scene = load("examples/scenes/ex_lighting.toml");
    // Unsaturated, so that the drawn pixel says something too: the lesson's light, dimmed.
    if let lighting_math::Light::Point(light) = &mut scene.lights[0] {
        (light.la, light.ld, light.ls) =
            (glam::Vec3::splat(0.3), glam::Vec3::splat(0.5), glam::Vec3::splat(0.4));
    }
    scene.objects[0].color = glam::Vec3::new(1.0, 0.6, 0.3);
    let image = shading_cpu::render(&scene).unwrap().to_rgb8(false);
    let mut checked = 0;
    for (x, y) in [(300, 200), (250, 330), (380, 300), (300, 420), (200, 260)] {
        let Some(probe) = probe(&scene, x, y) else { continue };
        let e = &probe.per_pixel;
        let hand = by_hand(&scene, e.position, probe.pick.normal, probe.pick.color);
        assert!((e.total - hand).abs().max_element() < 1e-6, "({x}, {y}): {} vs {hand}", e.total);
        let drawn = image.get_pixel(x, y).0;
        let expected = probe.expected_bytes(false);
        assert!((0..3).all(|c| drawn[c].abs_diff(expected[c]) <= 1), "({x}, {y}): {drawn:?} vs {expected:?}");
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} pixels on the cube");
}

/// The pixels of a 9×9 grid whose centres lie well inside a triangle (the probe casts a ray;
/// near an edge the rasterizer's fill rule may give the pixel to the neighbour).
fn interior_probes(scene: &Scene) -> Vec<ilumina::probe::Probe> {
    let (w, h) = (scene.output.width, scene.output.height);
    let mut out = Vec::new();
    for j in 1..10 {
        for i in 1..10 {
            let (x, y) = (w * i / 10, h * j / 10);
            if let Some(p) = probe(scene, x, y) {
                if p.pick.weights.iter().all(|&b| b > 0.02) {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[test]
fn the_probe_gives_the_drawn_pixel_on_each_model_and_backend() {
    let mut gpu = shading_gpu::renderer_for_tests();
    let lamp = ilumina_tests::root().join("tests/assets/obj/emissive_cube/lamp.obj");
    let cases = [
        ("sphere", load("tests/scenes/sphere_point.toml")),
        ("two-sided", load("tests/scenes/fixed_two_sided.toml")),
        ("all", load("tests/scenes/fixed_all.toml")),
        ("lamp", scene::load_model(&lamp).unwrap().scene),
    ];
    let mut failures = Vec::new();
    let mut checked = 0;
    for (name, base) in cases {
        for shading in Shading::EVERY {
            let mut scene = base.clone();
            (scene.output.width, scene.output.height, scene.shading) = (160, 120, shading);
            let cpu = shading_cpu::render(&scene).unwrap().to_rgb8(false);
            let gpu_image = gpu.as_mut().map(|g| g.render(&scene).unwrap().to_rgb8(false));
            let probes = interior_probes(&scene);
            assert!(probes.len() >= 10, "{name}: {} probes", probes.len());
            for p in probes {
                let expected = p.expected_bytes(false);
                let (x, y) = p.pixel;
                for (backend, image) in [("cpu", Some(&cpu)), ("gpu", gpu_image.as_ref())] {
                    let Some(image) = image else { continue };
                    let drawn = image.get_pixel(x, y).0;
                    if !(0..3).all(|c| drawn[c].abs_diff(expected[c]) <= 1) {
                        failures.push(format!(
                            "{name} {} {backend} ({x}, {y}) [{:?}]: drawn {drawn:?}, probe {expected:?}",
                            shading.name(),
                            p.rule
                        ));
                    }
                    checked += 1;
                }
                if shading == Shading::Phong {
                    assert_eq!(p.rule, Rule::Phong);
                }
            }
        }
    }
    println!("{checked} pixels checked");
    assert!(failures.is_empty(), "{} of {checked}:\n{}", failures.len(), failures.join("\n"));
}
