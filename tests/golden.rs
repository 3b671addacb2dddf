//! ilumina's CPU renders against golden images made by Mesa's llvmpipe (the gl-oracle,
//! `scripts/make_goldens.sh`): an independent implementation of the same equation and the
//! same rasterization rules. ≥ 99.5% of pixels within 2/255, or a diff image is written.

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
        let [name, scene_path, shading, flat, size, specular] = fields[..] else {
            panic!("bad line: {line}")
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
            Ok(c) => println!("{name}: {:.3}% within 2/255, max {}", 100.0 * c.share(), c.max),
            Err(message) => failures.push(message),
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} goldens listed");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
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
