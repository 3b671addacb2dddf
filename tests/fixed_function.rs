//! Real files that carry the rest of OpenGL's fixed-function model: the Cornell box of glTF
//! (`KHR_materials_emissive_strength` on its ceiling light, every material `doubleSided`).

use glam::Vec3;
use ilumina_tests::root;

/// The brightest and the mean of a region of an 8-bit image (`x0..x1`, `y0..y1`).
fn region(image: &image::RgbImage, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> (u8, f64) {
    let mut brightest = 0;
    let mut sum = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = image.get_pixel(x, y);
            brightest = brightest.max(p[0].min(p[1]).min(p[2]));
            sum += (p[0] as f64 + p[1] as f64 + p[2] as f64) / 3.0;
        }
    }
    (brightest, sum / ((x1 - x0) * (y1 - y0)) as f64)
}

#[test]
fn the_cornell_box_shows_its_light_and_its_outer_walls() {
    let path = root().join("tests/assets/gltf/CornellBox/CornellBox.glb");
    let mut scene = scene::load_model(&path).unwrap().scene;
    (scene.output.width, scene.output.height) = (320, 240);
    // The model's own framing (from front, right and above): the ceiling seen from above is
    // lit with its negated (outward) normal, not black.
    let framed = shading_cpu::render(&scene).unwrap().to_rgb8(false);
    let (_, top) = region(&framed, (150, 200), (58, 66));
    assert!(top > 40.0, "the ceiling's top is dark: mean {top:.1}");
    let mut one_sided = scene.clone();
    one_sided.objects.iter_mut().flat_map(|o| &mut o.parts).for_each(|p| p.material.two_sided = false);
    let (_, top_one_sided) =
        region(&shading_cpu::render(&one_sided).unwrap().to_rgb8(false), (150, 200), (58, 66));
    // One-sided, it is lit with its inward normal, away from the light: ambient only.
    assert!(top > top_one_sided + 15.0, "two-sided {top:.1}, one-sided {top_one_sided:.1}");
    // From the open front, level with the box: the ceiling light glows white (E = 100).
    scene.camera.eye = Vec3::new(-278.0, 274.4, 1100.0);
    scene.camera.target = Vec3::new(-278.0, 274.4, -279.6);
    scene.camera.near = 10.0;
    let front = shading_cpu::render(&scene).unwrap().to_rgb8(false);
    let (brightest, _) = region(&front, (140, 180), (55, 70));
    assert_eq!(brightest, 255, "the ceiling light does not glow");
    let mut dark = scene.clone();
    dark.objects.iter_mut().flat_map(|o| &mut o.parts).for_each(|p| p.material.emission = Vec3::ZERO);
    let (unlit, _) = region(&shading_cpu::render(&dark).unwrap().to_rgb8(false), (140, 180), (55, 70));
    assert!(unlit < 128, "without emission the light is {unlit}");
}
