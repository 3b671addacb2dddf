//! OBJ + MTL loading (through `tobj`): triangulated, one index per vertex, MTL materials
//! and `map_Kd` textures, sub-meshes per object, normals computed where absent.
//!
//! Before `tobj` parses the file, [`check_obj`] scans it line by line, so that a malformed
//! file is reported with its line number (tobj's own errors name no line).

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::{FileMaterial, Loaded, Mesh, MeshError, NormalOptions, SubMesh, Texture, Weighting};

/// Parses `n` finite floats after the keyword; `minimum` are required.
fn floats(fields: &[&str], minimum: usize, what: &str) -> Result<Vec<f32>, String> {
    if fields.len() < minimum {
        return Err(format!("`{what}` needs {minimum} numbers, found {}", fields.len()));
    }
    fields
        .iter()
        .map(|f| match f.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(format!("`{what}` has a non-finite number `{f}`")),
            Err(_) => Err(format!("`{what}` has `{f}`, which is not a number")),
        })
        .collect()
}

/// Checks an OBJ text line by line: numbers parse and are finite, every face has at least
/// three vertices and every index refers to an existing `v`/`vt`/`vn`. Returns the `mtllib`
/// names it found.
pub fn check_obj(path: &Path, text: &str) -> Result<Vec<String>, MeshError> {
    // First pass: count the elements (OBJ allows references forward in the file).
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => v += 1,
            Some("vt") => vt += 1,
            Some("vn") => vn += 1,
            _ => {}
        }
    }
    let mut libraries = Vec::new();
    let (mut v_seen, mut vt_seen, mut vn_seen) = (0i64, 0i64, 0i64);
    for (number, raw) in text.lines().enumerate() {
        let line_no = number + 1;
        let line = raw.split('#').next().unwrap_or("");
        let fields: Vec<&str> = line.split_whitespace().collect();
        let Some((&keyword, rest)) = fields.split_first() else { continue };
        let error = |message: String| MeshError::line(path, line_no, message);
        match keyword {
            "v" => {
                floats(rest, 3, "v").map_err(error)?;
                v_seen += 1;
            }
            "vt" => {
                floats(rest, 1, "vt").map_err(error)?;
                vt_seen += 1;
            }
            "vn" => {
                floats(rest, 3, "vn").map_err(error)?;
                vn_seen += 1;
            }
            "f" => {
                if rest.len() < 3 {
                    return Err(error(format!("a face needs at least 3 vertices, found {}", rest.len())));
                }
                for corner in rest {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 || parts[0].is_empty() {
                        return Err(error(format!(
                            "`{corner}` is not a face vertex (v, v/vt, v//vn or v/vt/vn)"
                        )));
                    }
                    let limits = [("v", v, v_seen), ("vt", vt, vt_seen), ("vn", vn, vn_seen)];
                    for (k, part) in parts.iter().enumerate() {
                        if part.is_empty() {
                            continue;
                        }
                        let (name, total, seen) = limits[k];
                        let index: i64 = part
                            .parse()
                            .map_err(|_| error(format!("`{part}` in `{corner}` is not an index")))?;
                        let resolved = if index < 0 { seen + index } else { index - 1 };
                        if index == 0 || resolved < 0 || resolved >= total {
                            return Err(error(format!(
                                "{name} index {index} is out of range (the file has {total} `{name}` lines)"
                            )));
                        }
                    }
                }
            }
            "mtllib" => {
                let name = line.trim_start()[keyword.len()..].trim();
                if !name.is_empty() {
                    libraries.push(name.to_string());
                }
            }
            _ => {}
        }
    }
    Ok(libraries)
}

/// A texture path from an MTL file made usable: `\` to `/`, a leading `./` or `.\` dropped.
fn clean_texture_name(name: &str) -> PathBuf {
    let unified = name.trim().replace('\\', "/");
    let trimmed = unified.trim_start_matches("./");
    PathBuf::from(trimmed)
}

/// Loads an OBJ file (and its MTL libraries and `map_Kd` textures).
///
/// Missing MTL files or textures are warnings in [`Loaded::warnings`]; a malformed OBJ
/// is an error naming the file and line.
pub fn load_obj(path: &Path) -> Result<Loaded, MeshError> {
    let bytes = std::fs::read(path).map_err(|e| MeshError::file(path, format!("cannot read: {e}")))?;
    let text = String::from_utf8_lossy(&bytes);
    let libraries = check_obj(path, &text)?;
    let directory = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let options =
        tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let missing_libraries = std::cell::RefCell::new(Vec::new());
    let mut reader = std::io::Cursor::new(text.as_bytes());
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |mtl| {
        let mtl_path = directory.join(mtl);
        match std::fs::read(&mtl_path) {
            Ok(bytes) => tobj::load_mtl_buf(&mut std::io::Cursor::new(bytes)),
            Err(e) => {
                missing_libraries
                    .borrow_mut()
                    .push(format!("{}: cannot read material library: {e}", mtl_path.display()));
                Ok((Vec::new(), Default::default()))
            }
        }
    })
    .map_err(|e| MeshError::file(path, format!("OBJ parse error: {e}")))?;
    let mut warnings = missing_libraries.into_inner();
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!("{}: material library: {e}", path.display()));
        Vec::new()
    });

    let mut mesh = Mesh::default();
    for (i, m) in materials.iter().enumerate() {
        let material = convert_material(m)
            .map_err(|e| MeshError::element(format!("material `{}`", m.name), e.to_string()).in_file(path))?;
        let texture = m.diffuse_texture.as_ref().and_then(|name| {
            let name = clean_texture_name(name);
            // map_Kd is relative to the MTL file; try each library's folder, then the OBJ's.
            let candidates: Vec<PathBuf> = libraries
                .iter()
                .filter_map(|lib| directory.join(lib).parent().map(|d| d.join(&name)))
                .chain(std::iter::once(directory.join(&name)))
                .collect();
            let found = candidates.iter().find(|c| c.is_file());
            match found.map(|p| Texture::load(p, &crate::Budget::default())) {
                Some(Ok(t)) => Some(t),
                Some(Err(e)) => {
                    warnings.push(format!("material {i} `{}`: {e}; rendering untextured", m.name));
                    None
                }
                None => {
                    warnings.push(format!(
                        "material `{}`: texture `{}` not found; rendering untextured",
                        m.name,
                        name.display()
                    ));
                    None
                }
            }
        });
        mesh.materials.push(FileMaterial { name: m.name.clone(), material, texture });
    }
    for model in &models {
        let part = convert_model(model);
        let material = model.mesh.material_id.filter(|&id| id < mesh.materials.len());
        let start = mesh.indices.len();
        let mut part_mesh = part;
        if part_mesh.normals.is_none() {
            part_mesh = crate::smooth_normals(
                &part_mesh,
                &NormalOptions {
                    weighting: Weighting::Angle,
                    crease_angle_degrees: None,
                    weld_tolerance: Some(0.0),
                },
            );
        }
        let base = mesh.positions.len() as u32;
        mesh.append_vertices(&part_mesh);
        mesh.indices.extend(part_mesh.indices.iter().map(|i| i + base));
        mesh.submeshes.push(SubMesh {
            name: model.name.clone(),
            indices: start..mesh.indices.len(),
            material,
        });
    }
    if mesh.indices.is_empty() {
        return Err(MeshError::file(path, "no triangles (no `f` lines with 3 or more vertices)"));
    }
    mesh.validate().map_err(|e| e.in_file(path))?;
    Ok(Loaded { mesh, lights: Vec::new(), warnings })
}

fn convert_model(model: &tobj::Model) -> Mesh {
    let m = &model.mesh;
    let vec3s = |v: &[f32]| v.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect::<Vec<_>>();
    let n = m.positions.len() / 3;
    Mesh {
        positions: vec3s(&m.positions),
        normals: (m.normals.len() == 3 * n && n > 0).then(|| vec3s(&m.normals)),
        // OBJ's v points up; ilumina's v = 0 is the image's top row.
        uvs: (m.texcoords.len() == 2 * n && n > 0)
            .then(|| m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], 1.0 - c[1])).collect()),
        colors: (m.vertex_color.len() == 3 * n && n > 0).then(|| vec3s(&m.vertex_color)),
        indices: m.indices.clone(),
        ..Mesh::default()
    }
}

/// MTL `Ka Kd Ks Ns` to a material; absent keys take the MTL defaults
/// (`Ka` 0.2, `Kd` 0.8, `Ks` 0, `Ns` 0).
fn convert_material(m: &tobj::Material) -> Result<lighting_math::Material, lighting_math::ParameterError> {
    let v = |c: Option<[f32; 3]>, default: f32| c.map(Vec3::from_array).unwrap_or(Vec3::splat(default));
    lighting_math::Material::new(
        v(m.ambient, 0.2),
        v(m.diffuse, 0.8),
        v(m.specular, 0.0),
        m.shininess.unwrap_or(0.0).min(lighting_math::MAX_SHININESS as f32),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<Vec<String>, MeshError> {
        check_obj(Path::new("test.obj"), text)
    }

    #[test]
    fn index_out_of_range_names_the_line() {
        let e = check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap_err();
        assert_eq!(e.location, crate::Location::Line(4));
        assert_eq!(e.to_string(), "test.obj:4: v index 4 is out of range (the file has 3 `v` lines)");
    }

    #[test]
    fn bad_numbers_name_the_line() {
        let e = check("v 0 0 0\nv 1 zero 0\n").unwrap_err();
        assert_eq!(e.location, crate::Location::Line(2));
        assert!(e.message.contains("not a number"), "{e}");
        let e = check("v 0 0 nan\n").unwrap_err();
        assert!(e.message.contains("non-finite"), "{e}");
        let e = check("v 0 0\n").unwrap_err();
        assert!(e.message.contains("needs 3 numbers"), "{e}");
    }

    #[test]
    fn faces_need_three_vertices_and_valid_syntax() {
        assert!(check("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err().message.contains("at least 3"));
        assert!(check("v 0 0 0\nf 1/2/3/4 1 1\n").is_err());
        assert!(check("v 0 0 0\nf 0 1 1\n").is_err());
        assert!(check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2 3\n").unwrap_err().message.contains("vn index 1"));
    }

    #[test]
    fn negative_indices_and_comments() {
        let libs = check("# c\nmtllib my lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0 # tail\nf -3 -2 -1\n").unwrap();
        assert_eq!(libs, vec!["my lib.mtl".to_string()]);
        assert!(check("v 0 0 0\nf -2 -1 -1\n").is_err());
    }

    #[test]
    fn texture_names_are_cleaned() {
        assert_eq!(clean_texture_name(".\\textures\\wood.png"), PathBuf::from("textures/wood.png"));
        assert_eq!(clean_texture_name("  this has spaces.jpg "), PathBuf::from("this has spaces.jpg"));
    }
}
