//! The point of the layering: at sampled interior pixels, recover the surface point and
//! normal by casting the pixel's ray against the mesh in f64, evaluate lighting-math's
//! `shade` there (f64), and compare with the CPU render's linear framebuffer.
//! Phong within 1e-4; Gouraud and flat against the interpolation of lighting-math's vertex
//! or face values, also within 1e-4.

use glam::DVec3;
use ilumina_tests::{cast, load, pixel_ray, Hit};
use lighting_math::SurfacePoint;
use lighting_math::{convert, Light, Material};
use scene::{FlatSource, Scene, Shading};

/// The f64 reference color of a hit under `scene.shading`.
fn reference(scene: &Scene, hit: &Hit) -> DVec3 {
    let object = &scene.objects[hit.object];
    let mesh = &object.mesh;
    let model = object.model.as_dmat4();
    let normal_matrix = mesh::normal_matrix(object.model).as_dmat3();
    let lights: Vec<Light<DVec3>> = scene.lights.iter().map(Light::convert).collect();
    let part = object.parts.iter().find(|p| p.indices.contains(&(3 * hit.triangle))).unwrap();
    let material: Material<DVec3> = part.material.convert();
    let eye = scene.camera.eye.as_dvec3();
    let corners = mesh.triangle(hit.triangle);
    let position = |v: usize| model.transform_point3(mesh.positions[v].as_dvec3());
    let normal =
        |v: usize| (normal_matrix * mesh.normals.as_ref().unwrap()[v].as_dvec3()).normalize_or_zero();
    let color = |v: usize| mesh.colors.as_ref().map_or(object.color, |c| c[v]).as_dvec3();
    let shade = |p: DVec3, n: DVec3, c: DVec3| {
        lighting_math::shade(&material, &lights, scene.specular, SurfacePoint::new(p, n, c), eye)
    };
    let w = hit.weights;
    let mix = |f: &dyn Fn(usize) -> DVec3| f(corners[0]) * w[0] + f(corners[1]) * w[1] + f(corners[2]) * w[2];
    // A texture multiplies the lit color in every model, sampled at the interpolated uv.
    let texel = match (&part.texture, &mesh.uvs) {
        (Some(texture), Some(uvs)) => {
            let uv = uvs[corners[0]].as_dvec2() * w[0]
                + uvs[corners[1]].as_dvec2() * w[1]
                + uvs[corners[2]].as_dvec2() * w[2];
            texture.sample_bilinear(uv.as_vec2()).as_dvec3()
        }
        _ => DVec3::ONE,
    };
    texel
        * match (scene.shading, scene.flat_source) {
            (Shading::Phong | Shading::Adaptive, _) => shade(mix(&position), mix(&normal), mix(&color)),
            (Shading::Gouraud, _) => mix(&|v| shade(position(v), normal(v), color(v))),
            (Shading::Flat, FlatSource::Provoking) => {
                shade(position(corners[2]), normal(corners[2]), color(corners[2]))
            }
            (Shading::Flat, FlatSource::Centroid) => {
                let [a, b, c] = corners.map(position);
                let mut n = (b - a).cross(c - a);
                if n.dot(normal(corners[0]) + normal(corners[1]) + normal(corners[2])) < 0.0 {
                    n = -n;
                }
                let mean = (color(corners[0]) + color(corners[1]) + color(corners[2])) / 3.0;
                shade((a + b + c) / 3.0, n, mean)
            }
            (other, _) => panic!("no reference for {other:?}"),
        }
}

#[test]
fn the_lessons_textured_dice() {
    let mut scene = load("examples/scenes/ex_lighting_texture2.toml");
    // The lesson's axes are unlit lines, not the equation.
    scene.lines.clear();
    scene.output.width = 120;
    scene.output.height = 120;
    all_models(&mut scene, "dice", 3);
}

/// Renders and compares every `step`-th pixel whose hit is not within `margin` (barycentric)
/// of an edge. Returns (pixels compared, largest error).
fn check(scene: &Scene, step: u32, margin: f64, tolerance: f64) -> (usize, f64) {
    check_at(scene, shading_cpu::Precision::F32, step, margin, tolerance)
}

/// [`check`] with the renderer's lighting in `precision`.
fn check_at(
    scene: &Scene,
    precision: shading_cpu::Precision,
    step: u32,
    margin: f64,
    tolerance: f64,
) -> (usize, f64) {
    let mut renderer =
        shading_cpu::Renderer::with_options(shading_cpu::RenderOptions::default().with_precision(precision))
            .unwrap();
    let image = renderer.render(scene).unwrap();
    let (mut compared, mut worst) = (0, 0.0f64);
    for y in (step / 2..scene.output.height).step_by(step as usize) {
        for x in (step / 2..scene.output.width).step_by(step as usize) {
            let (origin, direction) = pixel_ray(scene, x, y);
            let got: DVec3 = convert(image.get(x, y));
            match cast(scene, origin, direction) {
                None => {
                    assert_eq!(image.get(x, y), scene.output.background, "({x}, {y}) should be background")
                }
                Some(hit) if hit.weights.iter().all(|&w| w > margin) => {
                    let expected = reference(scene, &hit);
                    let error = (got - expected).abs().max_element();
                    assert!(
                        error <= tolerance,
                        "{:?} at ({x}, {y}): got {got:?}, lighting-math {expected:?}, error {error:e}",
                        scene.shading
                    );
                    worst = worst.max(error);
                    compared += 1;
                }
                Some(_) => {}
            }
        }
    }
    (compared, worst)
}

fn all_models(scene: &mut Scene, label: &str, step: u32) {
    for (shading, flat_source) in [
        (Shading::Phong, FlatSource::Centroid),
        (Shading::Gouraud, FlatSource::Centroid),
        (Shading::Flat, FlatSource::Centroid),
        (Shading::Flat, FlatSource::Provoking),
    ] {
        scene.shading = shading;
        scene.flat_source = flat_source;
        let (compared, worst) = check(scene, step, 0.02, 1e-4);
        println!("{label} {shading:?} {flat_source:?}: {compared} pixels, worst error {worst:.2e}");
        assert!(compared > 50, "{label}: only {compared} pixels compared");
    }
}

#[test]
fn plane_facing_the_camera_under_all_light_types() {
    let mut scene = scene::parse_scene(
        r#"
        [output]
        width = 96
        height = 96
        [camera]
        eye = [0.2, -0.3, 3.0]
        [[lights]]
        type = "ambient"
        color = [0.1, 0.1, 0.1]
        [[lights]]
        type = "point"
        position = [0.5, 0.5, 1.0]
        attenuation = [0.5, 0.2, 0.3]
        [[lights]]
        type = "directional"
        direction = [0.3, 0.2, -1.0]
        diffuse = [0.3, 0.2, 0.1]
        specular = [0.2, 0.2, 0.2]
        [[lights]]
        type = "spot"
        position = [-0.4, 0.0, 1.5]
        direction = [0.0, 0.0, -1.0]
        cutoff = 35.0
        inner = 20.0
        exponent = 3.0
        diffuse = [0.2, 0.6, 0.9]
        [[objects]]
        mesh = "plane"
        segments = 6
        scale = 1.2
        [objects.material]
        ambient = [0.5, 0.5, 0.5]
        diffuse = [0.8, 0.7, 0.6]
        specular = [0.6, 0.6, 0.6]
        shininess = 25.0
        "#,
        std::path::Path::new("plane.toml"),
    )
    .unwrap();
    all_models(&mut scene, "plane", 3);
    scene.specular = lighting_math::SpecularModel::BlinnPhong;
    all_models(&mut scene, "plane (blinn-phong)", 5);
}

#[test]
fn sphere_with_point_light() {
    let mut scene = load("tests/scenes/sphere_point.toml");
    scene.output.width = 128;
    scene.output.height = 96;
    all_models(&mut scene, "sphere", 4);
}

#[test]
fn the_lessons_cube() {
    let mut scene = load("examples/scenes/ex_lighting.toml");
    // The lesson's axes are unlit lines, not the equation.
    scene.lines.clear();
    scene.output.width = 120;
    scene.output.height = 120;
    all_models(&mut scene, "cube", 3);
}

#[test]
fn rainbow_cube_vertex_colors() {
    let mut scene = load("tests/scenes/rainbow_cube.toml");
    scene.output.width = 100;
    scene.output.height = 100;
    all_models(&mut scene, "rainbow", 3);
}

#[test]
fn f64_lighting_is_closer_to_lighting_math_than_f32() {
    let mut scene = load("examples/scenes/bench/sphere.toml");
    scene.output.width = 160;
    scene.output.height = 90;
    for shading in [Shading::Phong, Shading::Gouraud, Shading::Flat] {
        scene.shading = shading;
        let (_, f32_worst) = check_at(&scene, shading_cpu::Precision::F32, 2, 0.02, 1e-4);
        let (compared, f64_worst) = check_at(&scene, shading_cpu::Precision::F64, 2, 0.02, 1e-4);
        println!("{shading:?}: f32 worst {f32_worst:.2e}, f64 worst {f64_worst:.2e} over {compared} pixels");
        assert!(compared > 500);
        // What remains in f64 is the vertex data's own f32 rounding (the flat centroid's face
        // normal is a cross product of f32 positions).
        let bound = if shading == Shading::Flat { 1e-5 } else { 1e-6 };
        assert!(
            f64_worst <= bound && f64_worst < f32_worst,
            "{shading:?}: f64 {f64_worst:e} vs f32 {f32_worst:e}"
        );
    }
}
