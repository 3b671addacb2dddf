//! The same scene renders bit-identically with 1 and 2 threads, and on every run.

use ilumina_tests::load;
use scene::Shading;
use shading_cpu::Renderer;

fn bits(image: &shading_cpu::Framebuffer) -> Vec<u32> {
    image.pixels().iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect()
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    for (path, size) in [
        ("examples/scenes/ex_lighting.toml", (200, 200)),
        ("tests/scenes/sphere_point.toml", (320, 240)),
        ("tests/scenes/plane_spot.toml", (320, 240)),
        // 69,451 triangles: 34 setup chunks of 2048, concatenated in order.
        ("examples/scenes/bench/bunny.toml", (240, 135)),
    ] {
        let mut scene = load(path);
        scene.output.width = size.0;
        scene.output.height = size.1;
        for shading in Shading::ALL {
            scene.shading = shading;
            let one = Renderer::with_threads(1).unwrap().render(&scene).unwrap();
            let two = Renderer::with_threads(2).unwrap().render(&scene).unwrap();
            let three = Renderer::with_threads(3).unwrap().render(&scene).unwrap();
            assert!(bits(&one) == bits(&two), "{path} {shading:?}: 1 vs 2 threads differ");
            assert!(bits(&one) == bits(&three), "{path} {shading:?}: 1 vs 3 threads differ");
            // A reused renderer gives the same frame again.
            let mut renderer = Renderer::with_threads(2).unwrap();
            let first = renderer.render(&scene).unwrap();
            let second = renderer.render(&scene).unwrap();
            assert!(bits(&first) == bits(&second), "{path} {shading:?}: second frame differs");
            assert!(bits(&first) == bits(&one));
        }
    }
}
