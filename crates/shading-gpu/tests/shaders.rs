//! Every file in `shaders/` parses and validates with naga, alone where it stands alone and
//! in the modules it is composed into; a failure prints naga's own message (file, line, snippet).

use ilumina_shading_gpu::shaders;
use naga::valid::{Capabilities, ValidationFlags, Validator};

/// Parses and validates `source`, or returns naga's message naming `path`.
fn validate(path: &str, source: &str) -> Result<naga::Module, String> {
    let module =
        naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string_with_path(source, path))?;
    Validator::new(ValidationFlags::all(), Capabilities::all())
        .validate(&module)
        .map_err(|e| e.emit_to_string_with_path(source, path))?;
    Ok(module)
}

#[test]
fn every_module_validates() {
    let mut failures = Vec::new();
    for (name, files) in shaders::MODULES {
        let source = files.concat();
        let label = format!("{name} module ({} files of shaders/)", files.len());
        if let Err(message) = validate(&label, &source) {
            failures.push(message);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_file_is_part_of_a_module() {
    let on_disk: Vec<String> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    for file in &on_disk {
        let (_, source) = shaders::FILES
            .iter()
            .find(|(path, _)| path.ends_with(file.as_str()))
            .unwrap_or_else(|| panic!("shaders/{file} is not listed in ilumina_shading_gpu::shaders::FILES"));
        assert!(
            shaders::MODULES.iter().any(|(_, parts)| parts.contains(source)),
            "shaders/{file} is in no module"
        );
    }
    // The lighting file stands alone (no bindings), so it validates by itself.
    validate("shaders/lighting.wgsl", shaders::LIGHTING).unwrap();
}

#[test]
fn entry_points_and_overrides_are_there() {
    let render = validate("render", &shaders::render_source()).unwrap();
    let entries: Vec<&str> = render.entry_points.iter().map(|e| e.name.as_str()).collect();
    assert!(entries.contains(&"vs_main") && entries.contains(&"fs_main"), "{entries:?}");
    let overrides: Vec<&str> = render.overrides.iter().filter_map(|(_, o)| o.name.as_deref()).collect();
    for name in [
        "POINT_COUNT",
        "SPOT_COUNT",
        "DIRECTIONAL_COUNT",
        "SPECULAR",
        "BLINN",
        "ATTENUATION",
        "GENERIC",
        "SHADING",
        "TEXTURED",
    ] {
        assert!(overrides.contains(&name), "override {name} missing: {overrides:?}");
    }
    let compare = validate("compare", &shaders::compare_source()).unwrap();
    assert!(compare.entry_points.iter().any(|e| e.name == "cs_main"));
}

#[test]
fn a_broken_shader_is_reported_with_file_and_line() {
    let broken = "fn f() -> f32 {\n    return 1.0 +;\n}\n";
    let message = validate("shaders/broken.wgsl", broken).unwrap_err();
    assert!(message.contains("shaders/broken.wgsl:2:"), "{message}");
    let invalid = "fn f() -> f32 {\n    return vec3<f32>(1.0);\n}\n";
    let message = validate("shaders/invalid.wgsl", invalid).unwrap_err();
    assert!(message.contains("shaders/invalid.wgsl"), "{message}");
}
