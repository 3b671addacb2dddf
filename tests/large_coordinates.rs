//! A small object far from the world origin (1e6–1e7) must render as it does at the origin:
//! shading is relative to the object's centre (positions, lights and the eye shifted there in
//! f64; `scene::Object::shading_origin`), so the f32 cancellation in `P − p` and `e − p` does not occur. The shifts are powers of two,
//! so every input of the shifted scene is exact in f32 and only the renderers' arithmetic differs.

use ilumina_tests::compare;
use scene::Choice;
use scene::Shading;

fn scene_at(offset: f32) -> scene::Scene {
    let text = format!(
        "[output]\nwidth = 160\nheight = 120\nbackground = [0.0, 0.0, 0.0]\n\
         [camera]\neye = [{o}, {o}, 4.0]\ntarget = [{o}, {o}, 0.0]\n\
         [[lights]]\ntype = \"ambient\"\ncolor = [0.1, 0.1, 0.1]\n\
         [[lights]]\ntype = \"point\"\nposition = [{l}, {l}, 3.0]\nattenuation = [1.0, 0.0, 0.02]\n\
         [[lights]]\ntype = \"spot\"\nposition = [{o}, {o}, 3.0]\ndirection = [0.1, 0.0, -1.0]\ncutoff = 12.0\ninner = 8.0\ndiffuse = [0.3, 0.6, 0.3]\n\
         [[objects]]\nmesh = \"sphere\"\nsegments = 48\nrings = 24\ntranslate = [{o}, {o}, 0.0]\n\
         [objects.material]\nambient = [0.3, 0.3, 0.3]\ndiffuse = [0.8, 0.3, 0.3]\nspecular = [1.0, 1.0, 1.0]\nshininess = 80.0\n",
        o = offset,
        l = offset + 2.0,
    );
    scene::parse_scene(&text, std::path::Path::new("far.toml")).unwrap()
}

/// Renders the scene at the origin and shifted, with both backends where available.
fn check(offset: f32) {
    let mut gpu = shading_gpu::renderer_for_tests();
    for shading in Shading::ALL {
        let (mut near, mut far) = (scene_at(0.0), scene_at(offset));
        near.shading = shading;
        far.shading = shading;
        let reference = shading_cpu::render(&near).unwrap().to_rgb8(false);
        let cpu = shading_cpu::render(&far).unwrap().to_rgb8(false);
        let c = compare(&format!("far_cpu_{offset}_{}", shading.name()), &cpu, &reference, 2, 0.995)
            .unwrap_or_else(|e| panic!("{e}"));
        println!(
            "CPU at {offset:e}, {}: {:.3}% within 2/255, max {}",
            shading.name(),
            100.0 * c.share(),
            c.max
        );
        if let Some(gpu) = gpu.as_mut() {
            let image = gpu.render(&far).unwrap().to_rgb8(false);
            let c = compare(&format!("far_gpu_{offset}_{}", shading.name()), &image, &reference, 2, 0.995)
                .unwrap_or_else(|e| panic!("{e}"));
            println!(
                "GPU at {offset:e}, {}: {:.3}% within 2/255, max {}",
                shading.name(),
                100.0 * c.share(),
                c.max
            );
        }
    }
}

#[test]
fn a_small_object_at_a_million_renders_as_at_the_origin() {
    check(1_048_576.0); // 2^20 ≈ 1.05e6: f32 spacing there is 0.125
}

#[test]
fn a_small_object_at_ten_million_renders_as_at_the_origin() {
    check(8_388_608.0); // 2^23 ≈ 8.4e6: f32 spacing there is 1.0, the sphere's radius
}
