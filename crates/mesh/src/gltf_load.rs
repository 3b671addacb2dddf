//! glTF 2.0 loading (`.gltf` with external or base64 buffers, `.glb`): node transforms,
//! indexed or not, normals (computed where absent), base colour and its texture, and
//! `KHR_lights_punctual` lights.
//!
//! # How glTF maps onto the lesson's model
//!
//! | glTF | ilumina |
//! |---|---|
//! | `pbrMetallicRoughness.baseColorFactor` (rgb) | `Kd`, and `Ka = Kd` (ambient light tints the base colour) |
//! | `baseColorTexture` | the texture, multiplying the lit colour |
//! | roughness `r`, metallic `m` | `Ks = 0.04 + 0.96·m` grey scaled by `(1 − r)`, `α = 2/max(r, 0.05)⁴ − 2` (the usual Blinn-Phong equivalent of a GGX lobe), clamped to `[1, 1e6]` |
//! | point light, intensity `I` (cd), colour `c` | `PointLight` with `Ld = Ls = c·I`, `La = 0`, attenuation `(kc, kl, kq) = (1, 0, 1)`: inverse-square, with `kc = 1` keeping it finite at the light |
//! | spot light, `innerConeAngle`, `outerConeAngle` (rad) | `SpotLight` with `cutoff = outer`, `inner = max(inner, 0.01°)` in degrees (clamped to `cutoff`), exponent 0, attenuation as a point light |
//! | directional light, intensity `I` (lux) | `DirectionalLight` with `Ld = Ls = c·I`, direction the node's `−z` |
//! | light `range` | ignored (the lesson's attenuation has no cut-off; a warning says so) |
//!
//! Positions and directions of lights come from their node's world transform.

use std::path::Path;

use glam::{Mat4, Vec2, Vec3};
use gltf::khr_lights_punctual::Kind;
use gltf::mesh::Mode;
use lighting_math::{Attenuation, DirectionalLight, Light, PointLight, SpotLight};

use crate::{FileMaterial, Loaded, Mesh, MeshError, NormalOptions, SubMesh, Texture};

fn gltf_error(path: &Path, error: gltf::Error) -> MeshError {
    match error {
        gltf::Error::Validation(list) => {
            let parts: Vec<String> = list.iter().map(|(p, e)| format!("{p}: {e}")).collect();
            MeshError::file(path, format!("invalid glTF: {}", parts.join("; ")))
        }
        gltf::Error::Io(e) => MeshError::file(path, format!("cannot read a referenced file: {e}")),
        gltf::Error::Deserialize(e) => MeshError::line(path, e.line(), format!("JSON error: {e}")),
        gltf::Error::Binary(e) => MeshError::file(path, format!("not a valid GLB: {e:?}")),
        gltf::Error::BufferLength { buffer, expected, actual } => MeshError {
            file: Some(path.to_path_buf()),
            location: crate::Location::Element(format!("buffers[{buffer}]")),
            message: format!("holds {actual} bytes but byteLength is {expected}"),
        },
        gltf::Error::MissingBlob => {
            MeshError::file(path, "the GLB has no binary chunk but a buffer needs it")
        }
        other => MeshError::file(path, other.to_string()),
    }
}

/// The JSON of a `.gltf` file, or of a `.glb`'s first chunk, if it can be found.
fn json_of(bytes: &[u8]) -> Option<&[u8]> {
    if bytes.starts_with(b"glTF") {
        let length = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
        bytes.get(20..20usize.checked_add(length)?)
    } else {
        Some(bytes)
    }
}

/// Checks what gltf-json 1.4.1's validation indexes without checking (a fuzzer found it
/// panicking): every primitive's `POSITION` accessor must exist.
fn precheck(path: &Path, bytes: &[u8]) -> Result<(), MeshError> {
    let Some(json) = json_of(bytes) else { return Ok(()) };
    let Ok(value) = serde_json::from_slice::<serde_json::Value>(json) else { return Ok(()) };
    let accessors = value.get("accessors").and_then(|a| a.as_array()).map_or(0, Vec::len);
    let meshes = value.get("meshes").and_then(|m| m.as_array()).cloned().unwrap_or_default();
    for (m, mesh) in meshes.iter().enumerate() {
        let primitives = mesh.get("primitives").and_then(|p| p.as_array()).cloned().unwrap_or_default();
        for (p, primitive) in primitives.iter().enumerate() {
            if let Some(index) = primitive.pointer("/attributes/POSITION").and_then(|v| v.as_u64()) {
                if index as usize >= accessors {
                    return Err(MeshError {
                        file: Some(path.to_path_buf()),
                        location: crate::Location::Element(format!(
                            "meshes[{m}].primitives[{p}].attributes.POSITION"
                        )),
                        message: format!("accessor {index} does not exist (the file has {accessors})"),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Loads a `.gltf` or `.glb` file: every mesh of the default scene (or of all root nodes)
/// with its node transform baked in, its materials and its punctual lights.
pub fn load_gltf(path: &Path) -> Result<Loaded, MeshError> {
    let bytes = std::fs::read(path).map_err(|e| MeshError::file(path, format!("cannot read: {e}")))?;
    precheck(path, &bytes)?;
    // Belt and braces: a panic inside the gltf crate on some other malformed input becomes an
    // error naming the file (the fuzzer's regression files keep the known ones checked).
    std::panic::catch_unwind(|| load_gltf_bytes(path, &bytes))
        .unwrap_or_else(|_| Err(MeshError::file(path, "the glTF parser failed on this malformed file")))
}

fn load_gltf_bytes(path: &Path, bytes: &[u8]) -> Result<Loaded, MeshError> {
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(bytes).map_err(|e| gltf_error(path, e))?;
    let base = path.parent();
    let document = &document;
    let buffers = gltf::import_buffers(document, base, blob).map_err(|e| gltf_error(path, e))?;
    let mut warnings = Vec::new();

    // Images: decode each; an unreadable one is a warning (the material renders untextured).
    let textures: Vec<Option<Texture>> = document
        .images()
        .map(|image| {
            let decoded = gltf::image::Data::from_source(image.source(), base, &buffers)
                .map_err(|e| e.to_string())
                .and_then(|data| image_to_texture(&data).map_err(|e| e.to_string()));
            decoded
                .map_err(|e| {
                    warnings.push(format!(
                        "{}: images[{}]: {e}; rendering untextured",
                        path.display(),
                        image.index()
                    ))
                })
                .ok()
        })
        .collect();

    let mut loaded = Loaded { mesh: Mesh::default(), lights: Vec::new(), warnings };
    // Material slots: glTF materials by index, plus one for the default material.
    let mut material_slot: std::collections::HashMap<Option<usize>, usize> = Default::default();

    let roots: Vec<gltf::Node> = match document.default_scene().or_else(|| document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => document.nodes().collect(),
    };
    let mut stack: Vec<(gltf::Node, Mat4, usize)> =
        roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 64 {
            return Err(MeshError::element(
                format!("nodes[{}]", node.index()),
                "node hierarchy deeper than 64",
            )
            .in_file(path));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(light) = node.light() {
            loaded.lights.push(convert_light(&light, world, &mut loaded.warnings).map_err(|e| {
                MeshError::element(format!("KHR_lights_punctual.lights[{}]", light.index()), e.to_string())
                    .in_file(path)
            })?);
        }
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let element = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
                let Some(mut part) = read_primitive(&primitive, &buffers, &element, &mut loaded.warnings)
                    .map_err(|e| e.in_file(path))?
                else {
                    continue;
                };
                part.transform(world);
                if world.determinant() < 0.0 {
                    // A mirroring transform reverses the winding.
                    for t in 0..part.triangle_count() {
                        part.indices.swap(3 * t + 1, 3 * t + 2);
                    }
                }
                let gltf_material = primitive.material();
                let slot = *material_slot.entry(gltf_material.index()).or_insert_with(|| {
                    loaded.mesh.materials.push(convert_material(&gltf_material, &textures));
                    loaded.mesh.materials.len() - 1
                });
                let start = loaded.mesh.indices.len();
                let mut single = part;
                single.submeshes.clear();
                single.materials.clear();
                let base_vertex = loaded.mesh.positions.len() as u32;
                loaded.mesh.append_vertices(&single);
                loaded.mesh.indices.extend(single.indices.iter().map(|i| i + base_vertex));
                loaded.mesh.submeshes.push(SubMesh {
                    name: mesh.name().unwrap_or("").to_string(),
                    indices: start..loaded.mesh.indices.len(),
                    material: Some(slot),
                });
            }
        }
        for child in node.children() {
            stack.push((child, world, depth + 1));
        }
    }
    if loaded.mesh.indices.is_empty() && loaded.lights.is_empty() {
        return Err(MeshError::file(path, "no triangles and no lights in the scene"));
    }
    loaded.mesh.validate().map_err(|e| e.in_file(path))?;
    Ok(loaded)
}

fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
    element: &str,
    warnings: &mut Vec<String>,
) -> Result<Option<Mesh>, MeshError> {
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let error = |what: &str| MeshError::element(element, what.to_string());
    let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
        return Err(error("has no POSITION attribute"));
    };
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| {
            error(&format!("accessors[{}] (POSITION) lies outside its buffer", position_accessor.index()))
        })?
        .map(Vec3::from_array)
        .collect();
    let n = positions.len();
    if n != position_accessor.count() {
        return Err(error(&format!(
            "accessors[{}] (POSITION) is shorter than its count",
            position_accessor.index()
        )));
    }
    // An attribute the primitive declares must be readable in full: a `None` from the reader
    // means its accessor lies outside its buffer.
    let declared = |semantic: gltf::Semantic, name: &str, read: Option<usize>| -> Result<(), MeshError> {
        match (primitive.get(&semantic), read) {
            (None, _) => Ok(()),
            (Some(accessor), None) => {
                Err(error(&format!("accessors[{}] ({name}) lies outside its buffer", accessor.index())))
            }
            (Some(accessor), Some(len)) if len != accessor.count() || len != n => Err(error(&format!(
                "accessors[{}] ({name}) has {len} entries for {n} positions",
                accessor.index()
            ))),
            _ => Ok(()),
        }
    };
    let normals: Option<Vec<Vec3>> = reader.read_normals().map(|it| it.map(Vec3::from_array).collect());
    declared(gltf::Semantic::Normals, "NORMAL", normals.as_ref().map(Vec::len))?;
    let uvs: Option<Vec<Vec2>> =
        reader.read_tex_coords(0).map(|t| t.into_f32().map(Vec2::from_array).collect());
    declared(gltf::Semantic::TexCoords(0), "TEXCOORD_0", uvs.as_ref().map(Vec::len))?;
    let colors: Option<Vec<Vec3>> =
        reader.read_colors(0).map(|c| c.into_rgb_f32().map(Vec3::from_array).collect());
    declared(gltf::Semantic::Colors(0), "COLOR_0", colors.as_ref().map(Vec::len))?;
    let sequence: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None if primitive.indices().is_some() => {
            return Err(error("its indices accessor lies outside its buffer"))
        }
        None => (0..n as u32).collect(),
    };
    if let Some(accessor) = primitive.indices() {
        if sequence.len() != accessor.count() {
            return Err(error(&format!(
                "accessors[{}] (indices) is shorter than its count",
                accessor.index()
            )));
        }
    }
    if let Some(bad) = sequence.iter().position(|&i| i as usize >= n) {
        return Err(error(&format!("index {bad} refers to vertex {} of {n}", sequence[bad])));
    }
    let indices: Vec<u32> = match primitive.mode() {
        Mode::Triangles => sequence.chunks_exact(3).flatten().copied().collect(),
        Mode::TriangleStrip => (2..sequence.len())
            .flat_map(|i| {
                if i % 2 == 0 {
                    [sequence[i - 2], sequence[i - 1], sequence[i]]
                } else {
                    [sequence[i - 1], sequence[i - 2], sequence[i]]
                }
            })
            .collect(),
        Mode::TriangleFan => {
            (2..sequence.len()).flat_map(|i| [sequence[0], sequence[i - 1], sequence[i]]).collect()
        }
        other => {
            warnings.push(format!("{element}: mode {other:?} is not triangles; skipped"));
            return Ok(None);
        }
    };
    let mut mesh = Mesh { positions, normals, uvs, colors, indices, ..Mesh::default() };
    mesh.validate().map_err(|e| MeshError::element(element, e.to_string()))?;
    if mesh.normals.is_none() {
        mesh = crate::smooth_normals(&mesh, &NormalOptions::default());
    }
    Ok(Some(mesh))
}

fn image_to_texture(data: &gltf::image::Data) -> Result<Texture, MeshError> {
    use gltf::image::Format;
    let (w, h) = (data.width, data.height);
    let channels = match data.format {
        Format::R8 => 1,
        Format::R8G8 => 2,
        Format::R8G8B8 => 3,
        Format::R8G8B8A8 => 4,
        other => return Err(MeshError::element("image", format!("pixel format {other:?} is not supported"))),
    };
    let texels: Vec<[u8; 3]> = data
        .pixels
        .chunks_exact(channels)
        .map(|p| if channels <= 2 { [p[0]; 3] } else { [p[0], p[1], p[2]] })
        .collect();
    Texture::new(w, h, texels)
}

fn convert_material(material: &gltf::Material, textures: &[Option<Texture>]) -> FileMaterial {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let kd = Vec3::new(r, g, b).max(Vec3::ZERO);
    let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let ks = Vec3::splat((0.04 + 0.96 * metallic) * (1.0 - roughness));
    let shininess = (2.0 / roughness.max(0.05).powi(4) - 2.0).clamp(1.0, 1e6);
    let texture = pbr
        .base_color_texture()
        .and_then(|info| textures.get(info.texture().source().index()).cloned().flatten());
    FileMaterial {
        name: material.name().unwrap_or("default").to_string(),
        material: lighting_math::Material { ka: kd, kd, ks, shininess },
        texture,
    }
}

fn convert_light(
    light: &gltf::khr_lights_punctual::Light,
    world: Mat4,
    warnings: &mut Vec<String>,
) -> Result<Light, lighting_math::ParameterError> {
    let colour = Vec3::from_array(light.color()) * light.intensity();
    if light.range().is_some() {
        warnings.push(format!("light {}: `range` is ignored", light.index()));
    }
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z);
    let inverse_square = Attenuation::new(1.0, 0.0, 1.0)?;
    Ok(match light.kind() {
        Kind::Point => PointLight::new(position, Vec3::ZERO, colour, colour, inverse_square)?.into(),
        Kind::Directional => DirectionalLight::new(direction, Vec3::ZERO, colour, colour)?.into(),
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            let cutoff = outer_cone_angle.to_degrees().clamp(0.01, 90.0);
            let inner = inner_cone_angle.to_degrees().clamp(0.01, cutoff);
            SpotLight::new(
                position,
                direction,
                Vec3::ZERO,
                colour,
                colour,
                inverse_square,
                cutoff,
                inner,
                0.0,
            )?
            .into()
        }
    })
}
