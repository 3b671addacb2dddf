//! ilumina's CPU renders against golden images made by Mesa's llvmpipe (the gl-oracle,
//! `scripts/make_goldens.sh`): an independent implementation of the same equation and the
//! same rasterization rules. ≥ 99.5% of pixels within 2/255, or a diff image is written. The
//! cases of the fixed-function model (emission, two-sided lighting, the infinite viewer) are
//! also held to a mean difference below 0.6/255; per vertex they are compared with OpenGL's
//! own fixed-function lighting (the oracle's `fixed` mode).

use ilumina_tests::{compare, load, root};
use scene::Choice;
use scene::{FlatSource, Shading};

#[test]
fn cpu_matches_llvmpipe_goldens() {
    let list = std::fs::read_to_string(root().join("tests/golden/list.txt")).unwrap();
    let mut failures = Vec::new();
    let mut checked = 0;
    for line in list.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let (name, scene_path, shading, flat, size, specular) = match fields[..] {
            [name, scene, shading, flat, size, specular]
            | [name, scene, shading, flat, size, specular, _] => (name, scene, shading, flat, size, specular),
            _ => panic!("bad line: {line}"),
        };
        let mut scene = load(scene_path);
        scene.shading = Shading::parse(shading).unwrap();
        scene.flat_source = if flat == "provoking" { FlatSource::Provoking } else { FlatSource::Centroid };
        let (w, h) = size.split_once('x').unwrap();
        scene.output.width = w.parse().unwrap();
        scene.output.height = h.parse().unwrap();
        if specular == "blinn-phong" {
            scene.specular = lighting_math::SpecularModel::BlinnPhong;
        }
        let image = shading_cpu::render(&scene).unwrap().to_rgb8(false);
        let golden = image::open(root().join(format!("tests/golden/{name}.png"))).unwrap().to_rgb8();
        match compare(name, &image, &golden, 2, 0.995) {
            Ok(c) => {
                let mean = mean_difference(&image, &golden);
                println!("{name}: {:.3}% within 2/255, max {}, mean {mean:.3}/255", 100.0 * c.share(), c.max);
                if scene_path.contains("/fixed_") && !(mean < 0.6) {
                    failures.push(format!("{name}: mean difference {mean:.3}/255, not below 0.6/255"));
                }
            }
            Err(message) => failures.push(message),
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} goldens listed");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The mean over pixels of the largest channel difference, in 8-bit steps.
fn mean_difference(a: &image::RgbImage, b: &image::RgbImage) -> f64 {
    let total: u64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0) as u64)
        .sum();
    total as f64 / a.pixels().len().max(1) as f64
}

#[test]
fn the_comparison_fails_on_a_different_image_and_writes_a_diff() {
    let golden = image::open(root().join("tests/golden/cube_phong.png")).unwrap().to_rgb8();
    let mut altered = golden.clone();
    for p in altered.pixels_mut().take(2000) {
        p[0] = p[0].wrapping_add(40);
    }
    let error = compare("self_test_altered", &altered, &golden, 2, 0.995).unwrap_err();
    assert!(error.contains("diff image"), "{error}");
    assert!(ilumina_tests::failure_dir().join("self_test_altered.png").exists());
    std::fs::remove_file(ilumina_tests::failure_dir().join("self_test_altered.png")).ok();
}

/// The fixed-function goldens see each feature: the same scene without it (no emission,
/// one-sided, the local viewer) is far from Mesa's image.
#[test]
fn the_fixed_function_goldens_fail_without_their_feature() {
    type Remove = fn(&mut scene::Scene);
    let cases: [(&str, &str, Remove); 3] = [
        ("emission_phong", "tests/scenes/fixed_emission.toml", |s| {
            s.objects
                .iter_mut()
                .flat_map(|o| &mut o.parts)
                .for_each(|p| p.material.emission = glam::Vec3::ZERO)
        }),
        ("two_sided_phong", "tests/scenes/fixed_two_sided.toml", |s| {
            s.objects.iter_mut().flat_map(|o| &mut o.parts).for_each(|p| p.material.two_sided = false)
        }),
        ("infinite_phong", "tests/scenes/fixed_infinite.toml", |s| s.viewer = scene::Viewer::Local),
    ];
    for (name, path, remove) in cases {
        let mut scene = load(path);
        (scene.output.width, scene.output.height) = (160, 120);
        remove(&mut scene);
        let image = shading_cpu::render(&scene).unwrap().to_rgb8(false);
        let golden = image::open(root().join(format!("tests/golden/{name}.png"))).unwrap().to_rgb8();
        let mean = mean_difference(&image, &golden);
        let close = compare(&format!("{name}_without"), &image, &golden, 2, 0.995).is_ok() && mean < 0.6;
        assert!(!close, "{name}: the scene without its feature still matches (mean {mean:.3}/255)");
        std::fs::remove_file(ilumina_tests::failure_dir().join(format!("{name}_without.png"))).ok();
    }
}
