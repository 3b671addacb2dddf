//! The GPU renderer against the CPU renderer, image by image: the lesson's scenes and lit
//! OBJ/glTF scenes of all four light types, in every shading model (adaptive, and objects of
//! different models in one scene, included). ≥ 99.5% of pixels within
//! 2/255, or a diff image is written. Skips loudly without an adapter (CI requires one).

use ilumina_tests::{compare, load};
use scene::Choice;
use scene::{FlatSource, Scene, Shading};

fn check(gpu: &mut shading_gpu::GpuRenderer, name: &str, scene: &Scene, failures: &mut Vec<String>) {
    let cpu = shading_cpu::render(scene).unwrap().to_rgb8(scene.output.srgb);
    let gpu_image = match gpu.render(scene) {
        Ok(image) => image.to_rgb8(scene.output.srgb),
        Err(e) => return failures.push(format!("{name}: {e}")),
    };
    match compare(&format!("gpu_{name}"), &gpu_image, &cpu, 2, 0.995) {
        Ok(c) => println!("{name}: {:.3}% within 2/255, max {}", 100.0 * c.share(), c.max),
        Err(message) => failures.push(message),
    }
}

#[test]
fn gpu_matches_cpu() {
    let Some(mut gpu) = shading_gpu::renderer_for_tests() else { return };
    let mut failures = Vec::new();
    let mut count = 0;
    let mut cases: Vec<(String, Scene)> = Vec::new();
    for (shape, scene) in ilumina::lesson_cubes::scenes(ilumina::lesson::Style::Lesson).unwrap() {
        cases.push((format!("ex_lighting_{shape}"), scene));
    }
    cases.push(("dice".into(), load("examples/scenes/ex_lighting_texture2.toml")));
    // ilumina's style: centroid flat, consistent winding, mipmapped (trilinear) textures, sRGB.
    cases
        .push(("dice_ilumina".into(), ilumina::lesson_dice::scene(ilumina::lesson::Style::Ilumina).unwrap()));
    let (_, rainbow) = ilumina::lesson_cubes::scenes(ilumina::lesson::Style::Ilumina).unwrap().remove(4);
    cases.push(("rainbow_ilumina".into(), rainbow));
    cases.push(("files_all_lights".into(), load("tests/scenes/files_all_lights.toml")));
    cases.push(("sphere".into(), load("tests/scenes/sphere_point.toml")));
    cases.push(("plane_spot".into(), load("tests/scenes/plane_spot.toml")));
    cases.push(("teapot".into(), load("examples/scenes/ex_normals.toml")));
    cases.push(("bunny".into(), load("examples/scenes/bench/bunny.toml")));
    for (name, mut scene) in cases {
        scene.output.width = scene.output.width.min(320);
        scene.output.height = scene.output.height.min(240);
        for shading in Shading::EVERY {
            scene.shading = shading;
            check(&mut gpu, &format!("{name}_{}", shading.name()), &scene, &mut failures);
            count += 1;
        }
        scene.shading = Shading::Flat;
        scene.flat_source = FlatSource::Provoking;
        check(&mut gpu, &format!("{name}_flat_provoking"), &scene, &mut failures);
        count += 1;
    }
    // Blinn-Phong, culling, 4 samples and wireframe on the all-lights scene.
    let mut scene = load("tests/scenes/files_all_lights.toml");
    scene.specular = lighting_math::SpecularModel::BlinnPhong;
    check(&mut gpu, "files_blinn", &scene, &mut failures);
    scene.cull = scene::Cull::Back;
    check(&mut gpu, "files_cull_back", &scene, &mut failures);
    scene.output.samples = 4;
    check(&mut gpu, "files_4_samples", &scene, &mut failures);
    scene.output.samples = 1;
    scene.wireframe = true;
    check(&mut gpu, "files_wireframe_cull_back", &scene, &mut failures);
    scene.cull = scene::Cull::None;
    check(&mut gpu, "files_wireframe", &scene, &mut failures);
    scene.shading = Shading::Adaptive;
    check(&mut gpu, "files_wireframe_adaptive", &scene, &mut failures);
    scene.wireframe = false;
    scene.specular = lighting_math::SpecularModel::BlinnPhong;
    check(&mut gpu, "files_adaptive_blinn", &scene, &mut failures);
    // Each object its own model: flat, Gouraud, Phong, adaptive in turn.
    let mut mixed = load("tests/scenes/files_all_lights.toml");
    for (i, object) in mixed.objects.iter_mut().enumerate() {
        object.shading = Some(Shading::EVERY[i % 4]);
    }
    check(&mut gpu, "files_mixed_models", &mixed, &mut failures);
    count += 8;
    assert!(failures.is_empty(), "{} of {count} differ:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn gpu_draws_the_unlit_axes() {
    let Some(mut gpu) = shading_gpu::renderer_for_tests() else { return };
    let mut scene = load("examples/scenes/ex_lighting.toml");
    scene.output.width = 200;
    scene.output.height = 200;
    scene.lines = scene::axes(1.5);
    let image = gpu.render(&scene).unwrap();
    // Each axis in its own hue (black at its negative end, full color at its positive end).
    for axis in 0..3 {
        let count = image.pixels().iter().filter(|p| (0..3).all(|k| (k == axis) == (p[k] > 0.0))).count();
        assert!(count >= 10, "axis {axis}: {count} pixels");
    }
    // And where the CPU draws them.
    let cpu = shading_cpu::render(&scene).unwrap();
    let comparison = ilumina_tests::compare("gpu_axes", &image.to_rgb8(false), &cpu.to_rgb8(false), 2, 0.995);
    assert!(comparison.is_ok(), "{comparison:?}");
}

#[test]
fn every_scene_file_renders_on_both_backends_alike() {
    let Some(mut gpu) = shading_gpu::renderer_for_tests() else { return };
    let mut failures = Vec::new();
    let mut count = 0;
    for dir in ["examples/scenes", "examples/scenes/bench", "tests/scenes"] {
        let mut files: Vec<_> = std::fs::read_dir(ilumina_tests::root().join(dir))
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for file in files {
            let mut scene = scene::load_scene(&file).unwrap_or_else(|e| panic!("{e}"));
            scene.output.width = scene.output.width.min(200);
            scene.output.height = scene.output.height.min(150);
            let name = file.file_stem().unwrap().to_string_lossy().into_owned();
            check(&mut gpu, &format!("file_{name}"), &scene, &mut failures);
            count += 1;
        }
    }
    assert!(count >= 12, "only {count} scene files");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Emission, two-sided lighting and the infinite viewer, alone and together, on both
/// backends in every shading model, filled, in wireframe and with 4 samples; and a textured
/// model whose emission texture multiplies `E` (the lamp) with the viewer of each kind.
#[test]
fn the_fixed_function_model_renders_alike() {
    let Some(mut gpu) = shading_gpu::renderer_for_tests() else { return };
    let mut failures = Vec::new();
    let lamp = "tests/assets/obj/emissive_cube/lamp.obj";
    let mut lamp_scene = scene::load_model(&ilumina_tests::root().join(lamp)).unwrap().scene;
    lamp_scene.objects[0].parts[0].material.two_sided = true;
    let scenes = [
        ("emission", load("tests/scenes/fixed_emission.toml")),
        ("two_sided", load("tests/scenes/fixed_two_sided.toml")),
        ("infinite", load("tests/scenes/fixed_infinite.toml")),
        ("all", load("tests/scenes/fixed_all.toml")),
        ("lamp", lamp_scene),
    ];
    for (name, base) in scenes {
        for shading in Shading::EVERY {
            for (variant, wireframe, samples) in [("", false, 1), ("_wire", true, 1), ("_x4", false, 4)] {
                for viewer in scene::Viewer::EVERY {
                    let mut s = base.clone();
                    (s.output.width, s.output.height, s.output.samples) = (160, 120, samples);
                    (s.shading, s.wireframe, s.flat_source) = (shading, wireframe, FlatSource::Centroid);
                    if name == "lamp" {
                        s.viewer = viewer;
                    } else if viewer != s.viewer {
                        continue;
                    }
                    check(
                        &mut gpu,
                        &format!("{name}_{}{variant}_{viewer}", shading.name()),
                        &s,
                        &mut failures,
                    );
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
