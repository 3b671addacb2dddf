//! Every asset under this package's `tests/assets` loads; every hand-made broken file gives an
//! error that names the file and the line or element, never a panic. (The large scanned meshes
//! are the workspace's, checked by its `tests/large_assets.rs`.)
#![cfg(all(feature = "obj", feature = "gltf", feature = "textures"))]

use std::path::{Path, PathBuf};

use ilumina_mesh::{load, Location};

fn asset(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets").join(relative)
}

/// (path, triangles the shared assets' README lists)
const ASSETS: [(&str, usize); 8] = [
    ("obj/suzanne/suzanne.obj", 968),
    ("obj/cornell_box/cornell_box.obj", 36),
    ("obj/textured_cube/cube.obj", 12),
    ("gltf/Box/Box.gltf", 12),
    ("gltf/Box/Box.glb", 12),
    ("gltf/BoxTextured/BoxTextured.gltf", 12),
    ("gltf/BoxTextured/BoxTextured.glb", 12),
    ("gltf/CornellBox/CornellBox.glb", 36),
];

#[test]
fn every_shared_asset_loads_with_its_triangle_count() {
    for (path, triangles) in ASSETS {
        let loaded = load(&asset(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(loaded.mesh.triangle_count(), triangles, "{path}");
        loaded.mesh.validate().unwrap();
        let normals = loaded.mesh.normals.as_ref().expect("normals are computed when absent");
        assert!(normals.iter().all(|n| n.is_finite()), "{path}");
    }
}

#[test]
fn gltf_lights_become_lighting_math_lights() {
    let loaded = load(&asset("gltf/lights/easy-gltf_cube_lights.glb")).unwrap();
    assert_eq!(loaded.mesh.triangle_count(), 12);
    let mut kinds: Vec<&str> = loaded
        .lights
        .iter()
        .map(|l| match l {
            lighting_math::Light::Point(_) => "point",
            lighting_math::Light::Directional(_) => "directional",
            lighting_math::Light::Spot(_) => "spot",
            lighting_math::Light::Ambient(_) => "ambient",
        })
        .collect();
    kinds.sort();
    assert_eq!(kinds, ["directional", "point", "spot"]);
    let spot = loaded
        .lights
        .iter()
        .find_map(|l| if let lighting_math::Light::Spot(s) = l { Some(*s) } else { None })
        .unwrap();
    // inner 0.334 rad = 19.14°, outer 0.393 rad = 22.52°
    assert!((spot.cone.cos_cutoff - 0.393f32.cos()).abs() < 1e-3, "{:?}", spot.cone);
    assert!((spot.cone.cos_inner - 0.334f32.cos()).abs() < 1e-3, "{:?}", spot.cone);
    let cubes = load(&asset("gltf/lights/bevy_Cubes.glb")).unwrap();
    assert_eq!(cubes.mesh.triangle_count(), 36);
    assert_eq!(cubes.lights.len(), 1);
}

#[test]
fn textures_are_found_and_missing_ones_warn() {
    let cube = load(&asset("obj/textured_cube/cube.obj")).unwrap();
    let texture = cube.mesh.materials.iter().find_map(|m| m.texture.as_ref()).expect("wood.jpeg");
    assert!(texture.width() > 0 && texture.height() > 0);
    assert!(cube.mesh.uvs.is_some());
    let boxed = load(&asset("gltf/BoxTextured/BoxTextured.glb")).unwrap();
    assert!(boxed.mesh.materials.iter().any(|m| m.texture.is_some()));
    // The Cornell box names textures that do not exist: warnings, still loads.
    let cornell = load(&asset("obj/cornell_box/cornell_box.obj")).unwrap();
    assert!(cornell.warnings.iter().any(|w| w.contains("not found")), "{:?}", cornell.warnings);
    assert_eq!(cornell.mesh.submeshes.len(), 8);
    assert!(cornell.mesh.materials.len() >= 5);
}

#[test]
fn obj_vt_is_flipped_so_v_zero_is_the_top_row() {
    // One triangle with vt (0,1): the image's top-left in OBJ's convention → v = 0 here.
    let dir = std::env::temp_dir().join(format!("ilumina-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("uv.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 1\nvt 1 1\nvt 0 0\nf 1/1 2/2 3/3\n").unwrap();
    let loaded = load(&path).unwrap();
    let uvs = loaded.mesh.uvs.unwrap();
    assert_eq!(uvs[0], glam::Vec2::new(0.0, 0.0));
    assert_eq!(uvs[2], glam::Vec2::new(0.0, 1.0));
    std::fs::remove_dir_all(dir).ok();
}

fn error_of(relative: &str) -> ilumina_mesh::MeshError {
    match load(&asset(relative)) {
        Ok(_) => panic!("{relative} loaded but is broken"),
        Err(e) => {
            assert!(e.file.as_ref().unwrap().ends_with(Path::new(relative).file_name().unwrap()), "{e}");
            e
        }
    }
}

#[test]
fn broken_obj_files_name_the_line() {
    let e = error_of("broken/index_out_of_range.obj");
    assert_eq!(e.location, Location::Line(4), "{e}");
    assert!(e.to_string().contains("index_out_of_range.obj:4: v index 7 is out of range"), "{e}");
    assert_eq!(error_of("broken/truncated.obj").location, Location::Line(4));
    let e = error_of("broken/nan_position.obj");
    assert_eq!(e.location, Location::Line(2), "{e}");
    assert!(e.message.contains("non-finite"));
}

#[test]
fn broken_gltf_files_name_the_element() {
    let e = error_of("broken/truncated.gltf");
    assert!(e.message.contains("JSON"), "{e}");
    let e = error_of("broken/missing_buffer.gltf");
    assert!(e.message.contains("cannot read"), "{e}");
    let e = error_of("broken/short_buffer.gltf");
    assert!(e.to_string().contains("buffers[0]") && e.message.contains("byteLength"), "{e}");
    let e = error_of("broken/wrong_magic.glb");
    assert!(e.message.contains("GLB") || e.message.contains("JSON"), "{e}");
    let e = error_of("broken/wrong_length.glb");
    assert!(e.message.contains("GLB") || e.message.contains("length"), "{e}");
    let e = error_of("broken/accessor_too_long.gltf");
    let text = e.to_string();
    assert!(text.contains("meshes[0].primitives[0]") || text.contains("accessors[1]"), "{e}");
}

#[test]
fn missing_file_and_unknown_extension() {
    let e = load(Path::new("/no/such/file.obj")).unwrap_err();
    assert!(e.to_string().starts_with("/no/such/file.obj: cannot read"), "{e}");
    let e = load(Path::new("mesh.stl")).unwrap_err();
    assert!(e.message.contains("unknown mesh format"));
}

/// Emission and two-sidedness as the files carry them: MTL `Ke` and `map_Ke`; glTF
/// `emissiveFactor` × `KHR_materials_emissive_strength` and `doubleSided`.
#[test]
fn emission_and_two_sidedness_come_from_the_files() {
    let lamp = load(&asset("obj/emissive_cube/lamp.obj")).unwrap();
    let material = &lamp.mesh.materials[0];
    assert_eq!(material.material.emission, glam::Vec3::new(0.8, 0.6, 0.2));
    let glow = material.emission_texture.as_ref().expect("glow.png");
    assert_eq!((glow.width(), glow.height()), (8, 8));
    assert!(material.texture.is_none() && !material.material.two_sided);
    let cornell = load(&asset("gltf/CornellBox/CornellBox.glb")).unwrap();
    let light = cornell.mesh.materials.iter().find(|m| m.name == "Emitter_Light_temp").unwrap();
    assert_eq!(light.material.emission, glam::Vec3::splat(100.0));
    assert!(cornell.mesh.materials.iter().all(|m| m.material.two_sided));
    assert!(cornell.mesh.materials.iter().filter(|m| m.material.has_emission()).count() == 1);
    // A box without either: none.
    let plain = load(&asset("gltf/Box/Box.glb")).unwrap();
    assert!(plain.mesh.materials.iter().all(|m| !m.material.has_emission() && !m.material.two_sided));
}

/// Only the images the classic model samples are read and decoded: a material's base colour
/// and emission. Its normal map here is not even a PNG, and is neither read nor warned about.
#[test]
fn only_base_colour_and_emission_images_are_decoded() {
    let dir = std::env::temp_dir().join(format!("ilumina-gltf-images-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(asset("obj/emissive_cube/glow.png"), dir.join("colour.png")).unwrap();
    std::fs::copy(asset("obj/emissive_cube/glow.png"), dir.join("glow.png")).unwrap();
    std::fs::write(dir.join("normals.png"), b"not a PNG at all").unwrap();
    let gltf = r#"{
      "asset": {"version": "2.0"},
      "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
      "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                     "emissiveTexture": {"index": 2}, "emissiveFactor": [1, 1, 1],
                     "normalTexture": {"index": 1}}],
      "textures": [{"source": 0}, {"source": 1}, {"source": 2}],
      "images": [{"uri": "colour.png"}, {"uri": "normals.png"}, {"uri": "glow.png"}],
      "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
      "bufferViews": [{"buffer": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [0, 0, 0], "max": [1, 1, 0]}]
    }"#;
    let path = dir.join("maps.gltf");
    std::fs::write(&path, gltf).unwrap();
    let loaded = load(&path).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let material = &loaded.mesh.materials[0];
    assert!(material.texture.is_some() && material.emission_texture.is_some());
    assert!(!loaded.files.iter().any(|f| f.ends_with("normals.png")), "{:?}", loaded.files);
    std::fs::remove_dir_all(&dir).ok();
}
