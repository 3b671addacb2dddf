//! The adaptive model against the exact per-pixel image: on every covered pixel, in every
//! light type, with textures, vertex colors, both specular models and other budgets, it is
//! never further from Phong (lit in f64) than its `error_budget`; it shades only part of the
//! triangles per pixel; and objects of different models in one scene each look as their own
//! model does alone.

use glam::Vec3;
use ilumina_tests::load;
use scene::{Scene, Shading};
use shading_cpu::{Precision, RenderOptions, Renderer};

/// Lit colours are never negative: a pixel with a negative channel is uncovered.
const UNCOVERED: f32 = -1000.0;

/// The largest channel difference between the adaptive image (f32) and the exact per-pixel
/// one (Phong lit in f64) over covered pixels, and the share of triangles shaded per pixel.
fn adaptive_error(scene: &Scene) -> (f32, f64) {
    let mut scene = scene.clone();
    scene.output.background = Vec3::splat(UNCOVERED);
    scene.output.samples = 1;
    scene.shading = Shading::Adaptive;
    // Adaptive's own decisions, at this small size too (where the renderer would draw Phong).
    let options = RenderOptions::default().with_adaptive_fallback(false);
    let mut renderer = Renderer::with_options(options).unwrap();
    let adaptive = renderer.render(&scene).unwrap();
    let times = renderer.stage_times();
    let share = times.per_pixel as f64 / times.triangles.max(1) as f64;
    scene.shading = Shading::Phong;
    let mut exact = Renderer::with_options(RenderOptions::default().with_precision(Precision::F64)).unwrap();
    let reference = exact.render(&scene).unwrap();
    let mut largest: f32 = 0.0;
    for (a, r) in adaptive.pixels().iter().zip(reference.pixels()) {
        if a.min_element() < 0.0 || r.min_element() < 0.0 {
            continue;
        }
        largest = largest.max((*a - *r).abs().max_element());
    }
    (largest, share)
}

fn small(mut scene: Scene) -> Scene {
    scene.output.width = scene.output.width.min(320);
    scene.output.height = scene.output.height.min(240);
    scene
}

/// The trade-off study's sphere at `segments`, with its 8 lights or just ambient and one point.
fn sphere(segments: u32, eight_lights: bool) -> Scene {
    let mut scene = small(load("examples/scenes/tradeoff/sphere.toml"));
    let object = &mut scene.objects[0];
    let mesh = mesh::primitives::sphere(segments, segments / 2);
    object.parts[0].indices = 0..mesh.indices.len();
    object.bounds = mesh.bounds().unwrap();
    object.mesh = std::sync::Arc::new(mesh);
    if !eight_lights {
        scene.lights.truncate(2);
    }
    scene
}

#[test]
fn adaptive_stays_within_its_budget_of_the_exact_per_pixel_image() {
    let mut cases: Vec<(String, Scene)> = vec![
        ("sphere 64, 1 light".into(), sphere(64, false)),
        ("sphere 64, 8 lights".into(), sphere(64, true)),
        ("sphere 128, 8 lights".into(), sphere(128, true)),
        ("all light types, OBJ and glTF".into(), small(load("tests/scenes/files_all_lights.toml"))),
        ("spot on a plane".into(), small(load("tests/scenes/plane_spot.toml"))),
        ("point light close to a sphere".into(), small(load("tests/scenes/sphere_point.toml"))),
        ("textured dice".into(), small(load("examples/scenes/ex_lighting_texture2.toml"))),
        ("bunny".into(), small(load("examples/scenes/bench/bunny.toml"))),
    ];
    for (shape, scene) in ilumina::lesson_cubes::scenes(ilumina::lesson::Style::Ilumina).unwrap() {
        cases.push((format!("lesson {shape}"), small(scene)));
    }
    let mut blinn = sphere(64, true);
    blinn.specular = lighting_math::SpecularModel::BlinnPhong;
    cases.push(("sphere 64, 8 lights, Blinn-Phong".into(), blinn));
    let mut failures = Vec::new();
    for (name, mut scene) in cases {
        scene.lines.clear();
        for budget in [lighting_math::DEFAULT_ERROR_BUDGET, 0.02] {
            scene.error_budget = budget;
            let (error, share) = adaptive_error(&scene);
            println!(
                "{name}, budget {budget:.4}: max error {error:.2e}, {:.1}% of triangles per pixel",
                share * 100.0
            );
            if !(error <= budget) {
                failures.push(format!("{name}: error {error} above the budget {budget}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn adaptive_shades_per_pixel_only_where_the_bound_asks() {
    // One point light on a 64-segment sphere: the highlight and the terminator only.
    let scene = sphere(64, false);
    let (_, share) = adaptive_error(&scene);
    assert!(share > 0.01 && share < 0.3, "{share}");
    // A larger budget lets more triangles interpolate.
    let mut loose = scene.clone();
    loose.error_budget = 0.05;
    let (_, loose_share) = adaptive_error(&loose);
    assert!(loose_share < share, "{loose_share} vs {share}");
}

#[test]
fn objects_of_different_models_look_as_each_model_alone() {
    let text = r#"
        [output]
        width = 160
        height = 80
        [camera]
        eye = [0.0, 0.0, 6.0]
        [[lights]]
        type = "point"
        position = [2.0, 3.0, 4.0]
        [[objects]]
        mesh = "sphere"
        translate = [-1.2, 0.0, 0.0]
        shading = "flat"
        [[objects]]
        mesh = "sphere"
        translate = [1.2, 0.0, 0.0]
        shading = "gouraud"
    "#;
    let mixed = scene::parse_scene(text, std::path::Path::new("mixed.toml")).unwrap();
    assert!(!mixed.one_model());
    let image = shading_cpu::render(&mixed).unwrap().to_rgb8(false);
    for (model, half) in [(Shading::Flat, 0..80u32), (Shading::Gouraud, 80..160)] {
        let mut alone = mixed.clone();
        for object in &mut alone.objects {
            object.shading = Some(model);
        }
        alone.shading = model;
        let expected = shading_cpu::render(&alone).unwrap().to_rgb8(false);
        for y in 0..80 {
            for x in half.clone() {
                let (a, b) = (image.get_pixel(x, y).0, expected.get_pixel(x, y).0);
                let off = a.iter().zip(b).map(|(&a, b)| a.abs_diff(b)).max().unwrap();
                assert!(off <= 1, "{model:?} at ({x}, {y}): {a:?} vs {b:?}");
            }
        }
    }
}

#[test]
fn adaptive_draws_tiny_triangles_as_phong_which_costs_less_there() {
    // 640×480: a 384-segment sphere's triangles cover about a pixel each, a 32-segment one's
    // about 130.
    let at = |segments| {
        let mut scene = sphere(segments, false);
        (scene.output.width, scene.output.height) = (640, 480);
        scene.shading = Shading::Adaptive;
        scene
    };
    let (fine, coarse) = (at(384), at(32));
    let options = RenderOptions::default();
    assert_eq!(shading_cpu::drawn_as(&fine, &fine.objects[0], 480, &options), Shading::Phong);
    assert_eq!(shading_cpu::drawn_as(&coarse, &coarse.objects[0], 480, &options), Shading::Adaptive);
    let mut renderer = Renderer::new();
    let adaptive = renderer.render(&fine).unwrap();
    let times = renderer.stage_times();
    assert_eq!(times.per_pixel, times.triangles, "every triangle per pixel");
    let mut phong = fine.clone();
    phong.shading = Shading::Phong;
    assert!(adaptive.pixels() == Renderer::new().render(&phong).unwrap().pixels(), "the Phong image");
    // Off, the fine sphere is drawn adaptively; the coarse one always is.
    let off = RenderOptions::default().with_adaptive_fallback(false);
    let mut renderer = Renderer::with_options(off).unwrap();
    renderer.render(&fine).unwrap();
    assert!(renderer.stage_times().per_pixel < renderer.stage_times().triangles);
    let mut renderer = Renderer::new();
    renderer.render(&coarse).unwrap();
    assert!(renderer.stage_times().per_pixel < renderer.stage_times().triangles);
}

/// On the bench scenes of issue #30, what the analytic bound, the renderers' decision
/// (`gouraud_within`) and the true difference (a 231-point grid, f64) send per pixel, over the
/// front-facing triangles: the decision is never below the truth, never above the bound.
/// `cargo test -p ilumina-tests --test adaptive decisions -- --nocapture` prints the counts
/// (docs/results.md, "Adaptive after issue #30").
#[test]
fn decisions_on_the_bench_scenes_against_the_true_difference() {
    use glam::DVec3;
    for name in ["adaptive_highlight", "adaptive_spot"] {
        let scene = load(&format!("examples/scenes/bench/{name}.toml"));
        let object = &scene.objects[0];
        let mesh = &object.mesh;
        let lights: Vec<lighting_math::Light> =
            scene.lights.iter().map(|l| l.relative_to(DVec3::ZERO)).collect();
        let exact: Vec<lighting_math::Light<DVec3>> = lights.iter().map(|l| l.convert()).collect();
        let set = lighting_math::LightSet::new(&lights);
        let material = object.parts[0].material;
        let (eye, budget) = (scene.camera.eye, scene.error_budget);
        let (mut front, mut by_bound, mut by_decision, mut by_truth) = (0, 0, 0, 0);
        for t in 0..mesh.triangle_count() {
            let corners = mesh.triangle(t);
            let p = corners.map(|v| mesh.positions[v]);
            if (p[1] - p[0]).cross(p[2] - p[0]).dot(eye - (p[0] + p[1] + p[2]) / 3.0) <= 0.0 {
                continue;
            }
            front += 1;
            let normals = mesh.normals.as_ref().expect("normals");
            let triangle = lighting_math::ShadedTriangle {
                positions: p,
                normals: corners.map(|v| normals[v]),
                colors: [object.color; 3],
            };
            let bound = lighting_math::gouraud_error_bound(&triangle, &material, &set, scene.specular, eye);
            let within =
                lighting_math::gouraud_within(&triangle, &material, &set, scene.specular, eye, budget);
            let at = |b: [f64; 3]| {
                let mix =
                    |v: [Vec3; 3]| v[0].as_dvec3() * b[0] + v[1].as_dvec3() * b[1] + v[2].as_dvec3() * b[2];
                let point = lighting_math::SurfacePoint::new(
                    mix(triangle.positions),
                    mix(triangle.normals),
                    mix(triangle.colors),
                );
                lighting_math::shade(
                    &material.convert::<DVec3>(),
                    &exact,
                    scene.specular,
                    point,
                    eye.as_dvec3(),
                )
            };
            let lit = [at([1.0, 0.0, 0.0]), at([0.0, 1.0, 0.0]), at([0.0, 0.0, 1.0])];
            let mut largest: f64 = 0.0;
            for i in 0..=20 {
                for j in 0..=20 - i {
                    let b = [i as f64 / 20.0, j as f64 / 20.0, (20 - i - j) as f64 / 20.0];
                    let gouraud = lit[0] * b[0] + lit[1] * b[1] + lit[2] * b[2];
                    largest = largest.max((gouraud - at(b)).abs().max_element());
                }
            }
            let needs = !lighting_math::gouraud_suffices(largest as f32, budget);
            by_bound += usize::from(!lighting_math::gouraud_suffices(bound, budget));
            by_decision += usize::from(!within);
            by_truth += usize::from(needs);
            assert!(!(within && needs), "{name}: triangle {t} kept Gouraud at a difference of {largest}");
        }
        println!(
            "{name}: of {front} front-facing triangles, per pixel by the bound {by_bound}, by the decision {by_decision}, by the true difference {by_truth}"
        );
        assert!(by_truth <= by_decision && by_decision <= by_bound, "{name}");
    }
}
