//! Every SPEC §3 rule gives an error naming the file and key path.

use std::path::Path;

use ilumina_scene::{parse_scene, Shading};

fn error(text: &str) -> String {
    match parse_scene(text, Path::new("scene.toml")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const POINT: &str = "[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 3.0]\n";

#[test]
fn defaults_are_the_spec_defaults() {
    let s = parse_scene("", Path::new("empty.toml")).unwrap();
    assert_eq!(s.shading, Shading::Phong);
    assert_eq!((s.output.width, s.output.height, s.output.samples), (600, 600, 1));
    assert_eq!(s.output.background, glam::Vec3::splat(0.85));
    assert_eq!(s.camera.eye, glam::Vec3::new(0.0, 0.0, 5.0));
    assert_eq!((s.camera.fov_y_degrees, s.camera.near, s.camera.far), (45.0, 0.1, 100.0));
    let s = parse_scene("[[objects]]\nmesh = \"sphere\"\n", Path::new("s.toml")).unwrap();
    assert_eq!(s.objects[0].mesh.triangle_count(), 2 * 32 * 15);
    assert_eq!(s.objects[0].parts[0].material, lighting_math::Material::default());
}

#[test]
fn syntax_errors_give_line_and_column() {
    let e = error("shading = \"phong\"\n[output]\nwidth = = 3\n");
    assert!(e.starts_with("scene.toml:3:"), "{e}");
}

#[test]
fn unknown_keys_are_errors() {
    let e = error("shadng = \"flat\"\n");
    assert!(e.contains("unknown field `shadng`"), "{e}");
    assert!(e.starts_with("scene.toml:1:"), "{e}");
    let e = error(&format!("{POINT}atenuation = [1.0, 0.0, 0.0]\n"));
    assert!(e.contains("unknown field `atenuation`") && e.contains("lights[0]"), "{e}");
    let e = error("[[objects]]\nmesh = \"cube\"\n[objects.material]\nshinyness = 3.0\n");
    assert!(e.contains("unknown field `shinyness`") && e.contains("objects[0].material"), "{e}");
    let e = error("[[lights]]\ntype = \"ambient\"\nposition = [0.0, 0.0, 0.0]\n");
    assert_eq!(e, "scene.toml: lights[0].position: is not a key of a ambient light");
    let e = error("[[objects]]\nmesh = \"cube\"\nsegments = 4\n");
    assert_eq!(e, "scene.toml: objects[0].segments: is not a parameter of the `cube` primitive");
}

#[test]
fn wrong_types_name_the_key() {
    let e = error("[output]\nwidth = \"wide\"\n");
    assert!(e.contains("output.width") && e.contains("invalid type"), "{e}");
    let e = error("[camera]\neye = [1.0, 2.0]\n");
    assert!(e.contains("camera.eye"), "{e}");
}

#[test]
fn out_of_domain_numbers_name_the_field() {
    let cases = [
        (format!("{POINT}attenuation = [0.0, 0.0, 0.0]\n"), "lights[0].attenuation: coefficients must not all be zero"),
        (format!("{POINT}attenuation = [1.0, -0.1, 0.0]\n"), "lights[0].attenuation: coefficients must not be negative"),
        (format!("{POINT}diffuse = [1.0, -1.0, 0.0]\n"), "lights[0].diffuse: a color must not be negative"),
        (format!("{POINT}specular = [nan, 0.0, 0.0]\n"), "lights[0].specular: must be finite (got NaN)"),
        ("[[lights]]\ntype = \"point\"\nposition = [inf, 0.0, 0.0]\n".to_string(), "lights[0].position: must be finite"),
        ("[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 1.0]\ndirection = [0.0, 0.0, -1.0]\ncutoff = 95.0\n".to_string(), "lights[0].cutoff: must be in (0°, 90°]"),
        ("[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 1.0]\ndirection = [0.0, 0.0, -1.0]\ncutoff = 0.0\n".to_string(), "lights[0].cutoff: must be in (0°, 90°]"),
        ("[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 1.0]\ndirection = [0.0, 0.0, -1.0]\ncutoff = 20.0\ninner = 30.0\n".to_string(), "lights[0].inner: must not be larger than cutoff"),
        ("[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 1.0]\ndirection = [0.0, 0.0, -1.0]\n".to_string(), "lights[0].cutoff: is required for a spot light"),
        ("[[lights]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n".to_string(), "lights[0].direction: must not be the zero vector"),
        ("[[lights]]\ntype = \"ambient\"\ncolor = [-1.0, 0.0, 0.0]\n".to_string(), "lights[0].color: a color must not be negative"),
        ("[[lights]]\ntype = \"laser\"\n".to_string(), "lights[0].type: `laser` is not one of"),
        ("[[objects]]\nmesh = \"cube\"\n[objects.material]\nshininess = -1.0\n".to_string(), "objects[0].material.shininess: must not be negative"),
        ("[[objects]]\nmesh = \"cube\"\n[objects.material]\ndiffuse = [0.5, nan, 0.5]\n".to_string(), "objects[0].material.diffuse: must be finite"),
        ("[[objects]]\nmesh = \"cube\"\ncolor = [2.0, -2.0, 0.0]\n".to_string(), "objects[0].color: a color must not be negative"),
        ("[[objects]]\nmesh = \"cube\"\nscale = 0.0\n".to_string(), "objects[0].scale: must not be zero"),
        ("[[objects]]\nmesh = \"cube\"\nrotate = [0.0, 0.0, 0.0, 30.0]\n".to_string(), "objects[0].rotate: the rotation axis must not be zero"),
        ("[[objects]]\nmesh = \"cube\"\nnormals = \"smooth\"\n".to_string(), "objects[0].normals: `smooth` is not one of"),
        ("[output]\nsamples = 2\n".to_string(), "output.samples: must be 1 or 4, got 2"),
        ("[output]\nwidth = 0\n".to_string(), "output.width: must be at least 1"),
        ("[camera]\nnear = 0.0\n".to_string(), "camera.near: must be greater than 0"),
        ("[camera]\nfar = 0.05\n".to_string(), "camera.far: must be greater than near"),
        ("[camera]\neye = [0.0, 0.0, 0.0]\n".to_string(), "camera.target: must differ from the eye"),
        ("[camera]\nup = [0.0, 0.0, 1.0]\n".to_string(), "camera.up: must not be zero or parallel"),
        ("shading = \"smooth\"\n".to_string(), "shading: `smooth` is not one of"),
        ("[output]\nwidth = 100000\nheight = 100000\n".to_string(), "output: size 100000x100000 exceeds"),
        ("[output]\nwidth = 30000\nheight = 30000\nsamples = 4\n".to_string(), "over the memory budget"),
    ];
    for (text, expected) in cases {
        let e = error(&text);
        assert!(e.contains(expected), "expected `{expected}` in `{e}`");
        assert!(e.starts_with("scene.toml: "), "{e}");
    }
}

#[test]
fn missing_files_are_bad_input() {
    let e = error("[[objects]]\nmesh = \"no_such_mesh.obj\"\n");
    assert!(e.contains("objects[0].mesh") && e.contains("no_such_mesh.obj: cannot read"), "{e}");
    let e = error("[[objects]]\nmesh = \"cube\"\ntexture = \"no_such.png\"\n");
    assert!(e.contains("objects[0].texture") && e.contains("cannot read the texture"), "{e}");
    let e = ilumina_scene::load_scene(Path::new("/no/such/scene.toml")).unwrap_err();
    assert!(e.to_string().starts_with("/no/such/scene.toml: cannot read the scene file"), "{e}");
}

#[test]
fn paths_resolve_relative_to_the_scene_file() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets");
    let file = assets.join("scene.toml");
    let s = parse_scene(
        "[[objects]]\nmesh = \"obj/textured_cube/cube.obj\"\n[[objects]]\nmesh = \"dice\"\ntexture = \"textures/grafica/dice.jpg\"\n",
        &file,
    )
    .unwrap();
    assert!(s.objects[0].parts.iter().any(|p| p.texture.is_some()));
    assert_eq!(s.objects[1].parts[0].texture.as_ref().unwrap().width(), 300);
    assert!(s.needs().textures);
    // The scene's own texture must be an image.
    let e = parse_scene("[[objects]]\nmesh = \"cube\"\ntexture = \"obj/textured_cube/cube.obj\"\n", &file)
        .unwrap_err();
    assert!(e.to_string().contains("not a readable image"), "{e}");
}

#[test]
fn gltf_lights_join_the_scene_moved_by_the_object() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets");
    let s = parse_scene(
        "[[objects]]\nmesh = \"gltf/lights/bevy_Cubes.glb\"\ntranslate = [10.0, 0.0, 0.0]\n",
        &assets.join("scene.toml"),
    )
    .unwrap();
    assert_eq!(s.lights.len(), 1);
    let alone = mesh::load(&assets.join("gltf/lights/bevy_Cubes.glb")).unwrap();
    match (s.lights[0], alone.lights[0]) {
        (lighting_math::Light::Point(moved), lighting_math::Light::Point(original)) => {
            assert!((moved.position - (original.position + glam::Vec3::X * 10.0)).length() < 1e-4);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn material_overrides_apply_field_by_field() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets");
    let s = parse_scene(
        "[[objects]]\nmesh = \"obj/cornell_box/cornell_box.obj\"\n[objects.material]\nshininess = 7.0\n",
        &assets.join("scene.toml"),
    )
    .unwrap();
    let parts = &s.objects[0].parts;
    assert!(parts.iter().all(|p| p.material.shininess == 7.0));
    // Kd still comes from the MTL: the parts differ.
    assert!(parts.iter().any(|p| p.material.kd != parts[0].material.kd));
    assert!(!s.warnings.is_empty());
}

#[test]
fn adaptive_shading_its_budget_and_per_object_models() {
    let s = parse_scene("shading = \"adaptive\"\n", Path::new("s.toml")).unwrap();
    assert_eq!(s.shading, Shading::Adaptive);
    assert_eq!(s.error_budget, lighting_math::DEFAULT_ERROR_BUDGET);
    let s = parse_scene("shading = \"adaptive\"\nerror_budget = 0.02\n", Path::new("s.toml")).unwrap();
    assert_eq!(s.error_budget, 0.02);
    for bad in ["-0.01", "0.0", "nan", "inf"] {
        let e = error(&format!("error_budget = {bad}\n"));
        assert!(e.contains("error_budget"), "{bad}: {e}");
    }
    let text = "[[objects]]\nmesh = \"cube\"\nshading = \"flat\"\n[[objects]]\nmesh = \"sphere\"\n";
    let s = parse_scene(text, Path::new("s.toml")).unwrap();
    assert_eq!((s.shading_of(&s.objects[0]), s.shading_of(&s.objects[1])), (Shading::Flat, Shading::Phong));
    assert!(!s.one_model());
    let e = error("[[objects]]\nmesh = \"cube\"\nshading = \"phongg\"\n");
    assert!(e.contains("objects[0].shading") && e.contains("\"adaptive\""), "{e}");
}

/// SPEC §3's fixed-function keys: `emission`, `two_sided` and `viewer`, their defaults,
/// and an error naming the key for each bad value.
#[test]
fn emission_two_sided_and_viewer() {
    let s = parse_scene(
        "viewer = \"infinite\"\n[[objects]]\nmesh = \"plane\"\n[objects.material]\nemission = [0.5, 0.25, 0.0]\ntwo_sided = true\n",
        Path::new("s.toml"),
    )
    .unwrap();
    assert_eq!(s.viewer, ilumina_scene::Viewer::Infinite);
    let material = s.objects[0].parts[0].material;
    assert_eq!(material.emission, glam::Vec3::new(0.5, 0.25, 0.0));
    assert!(material.two_sided);
    assert!(s.needs().emission && s.needs().two_sided);
    let defaults = parse_scene("[[objects]]\nmesh = \"plane\"\n", Path::new("s.toml")).unwrap();
    assert_eq!(defaults.viewer, ilumina_scene::Viewer::Local);
    assert!(!defaults.needs().emission && !defaults.needs().two_sided);
    let object = "[[objects]]\nmesh = \"plane\"\n[objects.material]\n";
    let e = error(&format!("{object}emission = [-0.1, 0.0, 0.0]\n"));
    assert!(e.contains("objects[0].material.emission") && e.contains("negative"), "{e}");
    let e = error(&format!("{object}emission = [nan, 0.0, 0.0]\n"));
    assert!(e.contains("objects[0].material.emission"), "{e}");
    let e = error(&format!("{object}emission = [1e39, 0.0, 0.0]\n"));
    assert!(e.contains("objects[0].material.emission"), "{e}");
    let e = error(&format!("{object}two_sided = \"yes\"\n"));
    assert!(e.starts_with("scene.toml:4:") && e.contains("two_sided") && e.contains("boolean"), "{e}");
    let e = error("viewer = \"orthographic\"\n");
    assert!(e.contains("viewer") && e.contains("\"local\", \"infinite\""), "{e}");
}
