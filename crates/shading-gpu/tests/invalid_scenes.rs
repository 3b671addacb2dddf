//! The GPU renderer checks the scene it is given as the CPU one does: an error naming the
//! field before anything is uploaded, never a panic or a wgpu validation error.

use ilumina_shading_gpu::prelude::*;

#[test]
fn a_broken_field_is_an_error_naming_it() {
    let Some(mut gpu) = ilumina_shading_gpu::renderer_for_tests() else { return };
    let good = Scene::builder()
        .size(32, 24)
        .light(PointLight::at(Vec3::new(-5.0, -5.0, 5.0)))
        .object(Object::new(mesh::primitives::cube(Vec3::X), Material::default(), Mat4::IDENTITY))
        .build()
        .unwrap();
    assert!(gpu.render(&good).is_ok());
    type BreakIt<'a> = &'a dyn Fn(&mut Scene);
    let cases: [(&str, BreakIt); 5] = [
        ("output", &|s| s.output.width = 0),
        ("output", &|s| (s.output.width, s.output.height) = (30_000, 30_000)),
        ("camera.up", &|s| s.camera.up = Vec3::ZERO),
        ("lights[0].position", &|s| s.lights[0] = PointLight::at(Vec3::NAN).into()),
        ("objects[0].mesh", &|s| {
            s.objects[0].mesh = std::sync::Arc::new(Mesh::new(vec![Vec3::ZERO], vec![0, 0, 7]))
        }),
    ];
    for (field, break_it) in cases {
        let mut scene = good.clone();
        break_it(&mut scene);
        match gpu.prepare(&scene) {
            Err(GpuError::Scene(invalid)) => assert_eq!(invalid.field(), field),
            Err(other) => panic!("{field}: {other}"),
            Ok(_) => panic!("{field}: accepted"),
        }
    }
    // The memory budget is the renderer's.
    gpu.set_memory_budget(1000);
    assert!(matches!(gpu.prepare(&good), Err(GpuError::Scene(InvalidScene::Size(_)))));
}
