//! Every value a caller can put in a public field of a scene is checked by the renderer:
//! an error naming the field, never a panic or an abort, and the caller's framebuffer kept.

use ilumina_shading_cpu::prelude::*;
use std::sync::Arc;

fn cube_scene() -> Scene {
    Scene::builder()
        .size(48, 32)
        .camera(Camera::looking_at(Vec3::new(2.1, 2.1, 2.0), Vec3::ZERO).with_up(Vec3::Z))
        .light(PointLight::at(Vec3::new(-5.0, -5.0, 5.0)).attenuated(0.0001, 0.03, 0.01))
        .object(Object::new(mesh::primitives::cube(Vec3::X), Material::default(), Mat4::IDENTITY))
        .build()
        .unwrap()
}

/// Each case breaks one public field; the renderer must name it.
fn broken_scenes() -> Vec<(&'static str, Scene)> {
    let good = cube_scene();
    let with = |change: &dyn Fn(&mut Scene)| {
        let mut scene = good.clone();
        change(&mut scene);
        scene
    };
    vec![
        ("output", with(&|s| s.output.width = 0)),
        ("output", with(&|s| s.output.height = 0)),
        // 30,000² pixels: 27 GiB of buffers, refused before any allocation.
        ("output", with(&|s| (s.output.width, s.output.height) = (30_000, 30_000))),
        ("output", with(&|s| (s.output.width, s.output.height) = (u32::MAX, u32::MAX))),
        ("output.samples", with(&|s| s.output.samples = 0)),
        ("camera.eye", with(&|s| s.camera.eye.x = f32::NAN)),
        ("camera.near", with(&|s| s.camera.near = 0.0)),
        ("camera.fov_y", with(&|s| s.camera.fov_y_degrees = f32::INFINITY)),
        ("error_budget", with(&|s| s.error_budget = -1.0)),
        ("lights[0].position", with(&|s| s.lights[0] = PointLight::at(Vec3::INFINITY).into())),
        (
            "lights[0].diffuse",
            with(&|s| {
                s.lights[0] = PointLight::at(Vec3::Z).with_colors(LightColors::direct(-Vec3::ONE)).into()
            }),
        ),
        (
            "lights[0].direction",
            with(&|s| {
                s.lights[0] =
                    DirectionalLight { direction: Vec3::ZERO, ..DirectionalLight::along(Vec3::Z) }.into()
            }),
        ),
        (
            "lights[0].cutoff",
            with(&|s| {
                s.lights[0] = SpotLight::at(Vec3::Z, Vec3::NEG_Z).with_cone_degrees(0.0, 0.0, 1.0).into()
            }),
        ),
        ("objects[0].mesh", with(&|s| s.objects[0].mesh = Arc::new(Mesh::new(Vec::new(), Vec::new())))),
        ("objects[0].mesh", with(&|s| Arc::make_mut(&mut s.objects[0].mesh).indices[4] = 1_000_000)),
        (
            "objects[0].mesh",
            with(&|s| Arc::make_mut(&mut s.objects[0].mesh).indices.pop().map(drop).unwrap_or(())),
        ),
        ("objects[0].mesh", with(&|s| Arc::make_mut(&mut s.objects[0].mesh).positions[3].z = f32::NAN)),
        ("objects[0].mesh", with(&|s| Arc::make_mut(&mut s.objects[0].mesh).uvs = Some(vec![]))),
        ("objects[0].model", with(&|s| s.objects[0].model = Mat4::ZERO)),
        ("objects[0].color", with(&|s| s.objects[0].color = Vec3::NAN)),
        ("objects[0].parts[0].indices", with(&|s| s.objects[0].parts[0].indices = 0..usize::MAX)),
        (
            "objects[0].parts[0].material.shininess",
            with(&|s| s.objects[0].parts[0].material.shininess = f32::NAN),
        ),
    ]
}

#[test]
fn a_broken_field_is_an_error_naming_it_and_the_output_is_kept() {
    let mut renderer = Renderer::new();
    let good = cube_scene();
    let mut kept = renderer.render(&good).unwrap();
    let before = kept.clone();
    let mut kept_bytes = Rgba8Framebuffer::default();
    renderer.render_rgba8_into(&good, &mut kept_bytes).unwrap();
    let bytes_before = kept_bytes.clone();
    for (field, scene) in broken_scenes() {
        for samples in [1, 4] {
            let mut scene = scene.clone();
            if field != "output.samples" {
                scene.output.samples = samples;
            }
            let error = renderer.render_into(&scene, &mut kept).unwrap_err();
            let RenderError::Scene(invalid) = &error else { panic!("{field}: {error}") };
            assert_eq!(invalid.field(), field, "{error}");
            assert!(error.to_string().contains(field), "{error}");
            assert!(renderer.render_rgba8_into(&scene, &mut kept_bytes).is_err(), "{field}");
            assert!(render(&scene).is_err(), "{field}");
        }
    }
    assert!(kept == before && kept_bytes == bytes_before, "a refused render changed the caller's image");
    // The renderer is still good afterwards.
    assert_eq!(renderer.render(&good).unwrap(), before);
}

#[test]
fn the_memory_budget_is_the_options_one() {
    let scene = cube_scene();
    let needed = scene::framebuffer_bytes(48, 32, 1) + scene::triangle_bytes(12);
    let mut tight = Renderer::with_options(RenderOptions::default().with_memory_budget(needed)).unwrap();
    assert!(tight.render(&scene).is_ok());
    tight.set_options(RenderOptions::default().with_memory_budget(needed - 1)).unwrap();
    let error = tight.render(&scene).unwrap_err();
    assert!(matches!(error, RenderError::Scene(InvalidScene::Size(_))), "{error}");
}

#[test]
fn an_object_built_in_code_renders_as_the_loaded_one() {
    // The lesson's cube from the scene file and from code: the same pixels.
    let text = "[output]\nwidth = 48\nheight = 32\n[camera]\neye = [2.1, 2.1, 2.0]\nup = [0.0, 0.0, 1.0]\n\
                [[lights]]\ntype = \"point\"\nposition = [-5.0, -5.0, 5.0]\nattenuation = [0.0001, 0.03, 0.01]\n\
                [[objects]]\nmesh = \"cube\"\ncolor = [1.0, 0.0, 0.0]\n";
    let loaded = parse_scene(text, "inline.toml".as_ref()).unwrap();
    let mut built = cube_scene();
    let uncolored = Mesh { colors: None, ..mesh::primitives::cube(Vec3::ONE) };
    built.objects[0] = Object::new(uncolored, Material::default(), Mat4::IDENTITY).with_color(Vec3::X);
    let loaded_object = &loaded.objects[0];
    assert_eq!(
        (loaded_object.closed, loaded_object.bounds),
        (built.objects[0].closed, built.objects[0].bounds)
    );
    let a = render(&loaded).unwrap();
    let b = render(&built).unwrap();
    let differ =
        a.pixels().iter().zip(b.pixels()).filter(|(x, y)| (**x - **y).abs().max_element() > 1e-6).count();
    assert_eq!(differ, 0);
}
