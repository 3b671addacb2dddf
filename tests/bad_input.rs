//! Rows of the README's bad-input table not covered beside the loaders: each bad input gets
//! a clear error naming the file and the field, line or element, and never a panic.

use std::path::Path;

use ilumina_tests::root;

fn scene_error(text: &str, options: &scene::LoadOptions) -> String {
    scene::parse_scene_with(text, Path::new("scene.toml"), options).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn a_directory_is_not_a_scene_file() {
    let e = scene::load_scene(&root().join("tests")).unwrap_err().to_string();
    assert!(e.contains("is a directory, not a regular file"), "{e}");
}

#[test]
fn a_primitive_over_the_memory_budget_is_refused_before_it_is_built() {
    let e = scene_error(
        "[[objects]]\nmesh = \"sphere\"\nsegments = 4096\nrings = 4096\n",
        &scene::LoadOptions::default(),
    );
    assert!(
        e.contains("objects[0].segments") && e.contains("33554432 triangles") && e.contains("memory budget"),
        "{e}"
    );
}

#[test]
fn the_memory_budget_is_configurable() {
    let small = scene::LoadOptions { memory_budget: 1 << 20 };
    let e = scene_error("[output]\nwidth = 600\nheight = 600\n", &small);
    assert!(e.contains("output") && e.contains("needs about 10 MiB, over the memory budget of 1 MiB"), "{e}");
    assert!(scene::parse_scene_with(
        "[output]\nwidth = 600\nheight = 600\n",
        Path::new("s.toml"),
        &scene::LoadOptions::default()
    )
    .is_ok());
}

#[test]
fn a_position_accessor_that_does_not_exist() {
    // gltf-json 1.4.1 indexes this without checking (the fuzzer found it panic).
    let dir = std::env::temp_dir().join(format!("ilumina-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.gltf");
    std::fs::write(
        &path,
        r#"{"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {"POSITION": 7}}]}], "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]}"#,
    )
    .unwrap();
    let e = mesh::load(&path).unwrap_err().to_string();
    assert!(e.contains("meshes[0].primitives[0].attributes.POSITION: accessor 7 does not exist"), "{e}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_mesh_with_nan_positions_is_refused_by_element() {
    let mut m = mesh::primitives::cube(glam::Vec3::ONE);
    m.positions[5].y = f32::NAN;
    let e = m.validate().unwrap_err().to_string();
    assert!(e.starts_with("position 5: is not finite"), "{e}");
    let mut m = mesh::primitives::cube(glam::Vec3::ONE);
    m.indices[7] = 1000;
    assert!(m.validate().unwrap_err().to_string().starts_with("index 7 (triangle 2): refers to vertex 1000"));
}

#[test]
fn identical_input_gives_identical_png_bytes() {
    let scene = ilumina_tests::load("tests/scenes/files_all_lights.toml");
    let png = |threads: usize| {
        let image = shading_cpu::Renderer::with_threads(threads).unwrap().render(&scene).unwrap();
        let mut bytes = Vec::new();
        image
            .to_rgb8(false)
            .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
            .unwrap();
        bytes
    };
    let one = png(1);
    assert_eq!(one, png(2));
    assert_eq!(one, png(1));
}

#[test]
fn a_mesh_file_over_the_budget_is_refused_before_it_is_read() {
    // The bunny (2.4 MB) under a 10 MiB budget: up to 401k triangles, about 76 MiB.
    let small = scene::LoadOptions { memory_budget: 10 << 20 };
    let text = "[output]\nwidth = 64\nheight = 64\n[[objects]]\nmesh = \"../assets/obj/stanford-bunny/stanford-bunny.obj\"\n";
    let e = scene::parse_scene_with(text, &root().join("tests/scenes/x.toml"), &small)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("objects[0].mesh") && e.contains("over the memory budget of 10 MiB"), "{e}");
    assert!(scene::parse_scene_with(
        text,
        &root().join("tests/scenes/x.toml"),
        &scene::LoadOptions::default()
    )
    .is_ok());
}

#[test]
fn an_absurd_size_fails_with_a_message_about_memory() {
    let e = scene_error("[output]\nwidth = 100000\nheight = 100000\n", &scene::LoadOptions::default());
    assert!(e.contains("exceeds the largest side") && e.contains("MiB of memory"), "{e}");
}
