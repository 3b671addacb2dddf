//! OBJ + MTL loading (through `tobj`): triangulated, one index per vertex, MTL materials
//! and `map_Kd` textures, sub-meshes per object, normals computed where absent.
//!
//! Before `tobj` parses the file, [`check_obj`] scans it line by line with tobj's own rules,
//! so that a malformed file is reported with its line number (tobj's own errors name no
//! line), and counts the triangles so that the [`Budget`] refuses a file too large before
//! tobj allocates for it. Should tobj still refuse the file, the line is found by parsing
//! ever shorter prefixes (a bisection), so every error names its line. The library and
//! texture names the file gives are resolved by the [`ModelFolder`]: nothing outside the
//! OBJ's own folder is read.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::input::{escape_control, read_input, Budget, ModelFolder};
use crate::{FileMaterial, Loaded, Mesh, MeshError, NormalOptions, SubMesh, Texture, Weighting};

/// Parses the numbers after the keyword: at least `minimum`, at most `maximum`, finite.
fn floats(fields: &[&str], minimum: usize, maximum: usize, what: &str) -> Result<Vec<f32>, String> {
    if fields.len() < minimum {
        return Err(format!("`{what}` needs {minimum} numbers, found {}", fields.len()));
    }
    if fields.len() > maximum {
        return Err(format!("`{what}` takes at most {maximum} numbers, found {}", fields.len()));
    }
    fields
        .iter()
        .map(|f| match f.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => match f.parse::<f64>() {
                Ok(x) if x.is_finite() => {
                    Err(format!("`{what}` has `{f}`, beyond the range of a 32-bit float (±3.4e38)"))
                }
                _ => Err(format!("`{what}` has a non-finite number `{f}`")),
            },
            Err(_) => Err(format!("`{what}` has `{}`, which is not a number", escape_control(f))),
        })
        .collect()
}

/// What [`check_obj`] finds: the material libraries by line, the counts the budget needs, and
/// the text as tobj should read it.
#[derive(Clone, Debug, Default)]
pub struct ObjSummary {
    /// `(line, name)` of each `mtllib`.
    pub libraries: Vec<(usize, String)>,
    /// Face corners (each a vertex tobj may create).
    pub corners: u64,
    /// Triangles after fan triangulation.
    pub triangles: u64,
    /// The text with comments removed (tobj takes a `#` after a vertex for a fourth number).
    pub text: String,
}

/// The most memory loading an OBJ takes per face corner, besides its text: tobj's face list
/// and index map, a vertex with every attribute, our copy, the normals computed where the
/// file has none (measured: a 6-million-corner fan peaks below 270).
pub const OBJ_BYTES_PER_CORNER: u64 = 300;

impl ObjSummary {
    /// The most memory loading the file can take besides its text, in bytes.
    pub fn bytes(&self) -> u64 {
        self.corners.saturating_mul(OBJ_BYTES_PER_CORNER)
    }
}

/// Checks an OBJ text line by line with tobj's rules: numbers parse and are finite (`v` 3, 4
/// or 6 of them, `vt` 2 or 3, `vn` 3), every face has at least three vertices, every index
/// refers to a `v`/`vt`/`vn` that comes before it, and either every `v` or none has a color.
pub fn check_obj(path: &Path, text: &str) -> Result<ObjSummary, MeshError> {
    let mut summary = ObjSummary { text: String::with_capacity(text.len()), ..ObjSummary::default() };
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    let mut colored: Option<(bool, usize)> = None;
    for (number, raw) in text.lines().enumerate() {
        let line_no = number + 1;
        let line = raw.split('#').next().unwrap_or("");
        summary.text.push_str(line);
        summary.text.push('\n');
        let fields: Vec<&str> = line.split_whitespace().collect();
        let Some((&keyword, rest)) = fields.split_first() else { continue };
        let error = |message: String| MeshError::line(path, line_no, message);
        match keyword {
            "v" => {
                let numbers = floats(rest, 3, 6, "v").map_err(error)?;
                if numbers.len() == 5 {
                    return Err(error("`v` takes 3 numbers, 4 (with w) or 6 (with a color), found 5".into()));
                }
                if numbers.len() == 4 && numbers[3] == 0.0 {
                    return Err(error("`v` has w = 0".into()));
                }
                let has_color = numbers.len() == 6;
                match colored {
                    None => colored = Some((has_color, line_no)),
                    Some((first, first_line)) if first != has_color => {
                        return Err(error(format!(
                            "this `v` {} a color but the one on line {first_line} {}: all or none must",
                            if has_color { "has" } else { "has no" },
                            if first { "has" } else { "has not" }
                        )))
                    }
                    _ => {}
                }
                v += 1;
            }
            "vt" => {
                floats(rest, 2, 3, "vt").map_err(error)?;
                vt += 1;
            }
            "vn" => {
                floats(rest, 3, 3, "vn").map_err(error)?;
                vn += 1;
            }
            "f" | "l" => {
                let least = if keyword == "f" { 3 } else { 2 };
                if rest.len() < least {
                    return Err(error(format!(
                        "{} needs at least {least} vertices, found {}",
                        if keyword == "f" { "a face" } else { "a line" },
                        rest.len()
                    )));
                }
                for corner in rest {
                    let parts: Vec<&str> = corner.split('/').collect();
                    if parts.len() > 3 || parts[0].is_empty() {
                        return Err(error(format!(
                            "`{}` is not a face vertex (v, v/vt, v//vn or v/vt/vn)",
                            escape_control(corner)
                        )));
                    }
                    let seen = [("v", v), ("vt", vt), ("vn", vn)];
                    for (k, part) in parts.iter().enumerate() {
                        if part.is_empty() {
                            continue;
                        }
                        let (name, before) = seen[k];
                        let index: i64 = part.parse().map_err(|_| {
                            error(format!(
                                "`{}` in `{}` is not an index",
                                escape_control(part),
                                escape_control(corner)
                            ))
                        })?;
                        let resolved = if index < 0 { before + index } else { index - 1 };
                        if index == 0 || resolved < 0 || resolved >= before {
                            return Err(error(format!(
                                "{name} index {index} is out of range (the file has {before} `{name}` lines before this one)"
                            )));
                        }
                    }
                }
                if keyword == "f" {
                    summary.corners += rest.len() as u64;
                    summary.triangles += rest.len() as u64 - 2;
                }
            }
            "usemtl" if rest.is_empty() => return Err(error("`usemtl` needs a material name".into())),
            "mtllib" => {
                let name = line.trim_start()[keyword.len()..].trim();
                if name.is_empty() {
                    return Err(error("`mtllib` needs a file name".into()));
                }
                summary.libraries.push((line_no, name.to_string()));
            }
            _ => {}
        }
    }
    Ok(summary)
}

/// The 1-based line at which `parse` first fails on the prefixes of `text` (tobj stops at its
/// first bad line, so failing is monotonic in the prefix): a bisection over line ends.
fn failing_line(text: &str, parse: impl Fn(&str) -> bool) -> Option<usize> {
    let ends: Vec<usize> =
        text.match_indices('\n').map(|(i, _)| i + 1).chain(std::iter::once(text.len())).collect();
    if parse(text) {
        return None;
    }
    let (mut low, mut high) = (0usize, ends.len() - 1);
    // Invariant: the prefix through line `high` fails; through line `low - 1` it does not.
    while low < high {
        let middle = (low + high) / 2;
        if parse(&text[..ends[middle]]) {
            low = middle + 1;
        } else {
            high = middle;
        }
    }
    Some(high + 1)
}

const TOBJ_OPTIONS: tobj::LoadOptions =
    tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };

/// A texture path from an MTL file made usable: `\` to `/`, a leading `./` or `.\` dropped.
fn clean_texture_name(name: &str) -> String {
    let unified = name.trim().replace('\\', "/");
    unified.trim_start_matches("./").to_string()
}

/// Loads an OBJ file (and its MTL libraries and `map_Kd` textures) within the default budget.
pub fn load_obj(path: &Path) -> Result<Loaded, MeshError> {
    load_obj_with(path, &Budget::default())
}

/// Loads an OBJ file within `budget`.
///
/// A material library or texture outside the OBJ's folder is refused (an error for a
/// library, a warning for a texture); a missing one is a warning in [`Loaded::warnings`] and
/// the load goes on without it. A malformed OBJ is an error naming the file and line.
pub fn load_obj_with(path: &Path, budget: &Budget) -> Result<Loaded, MeshError> {
    let bytes = read_input(path, budget, "OBJ file")?;
    let length = bytes.len() as u64;
    let text = String::from_utf8_lossy(&bytes).into_owned();
    drop(bytes);
    let summary = check_obj(path, &text)?;
    drop(text);
    let working = summary.bytes();
    let rendering = summary.triangles.saturating_mul(budget.triangle_cost());
    budget.reserve_for(
        path,
        working.saturating_add(rendering),
        format!("loading and rendering its {} triangles", summary.triangles),
    )?;
    let loaded = parse(path, &summary, budget);
    budget.release(working);
    budget.release(length);
    let loaded = loaded?;
    budget.reserve_for(path, loaded.mesh.bytes(), "the mesh")?;
    Ok(loaded)
}

fn parse(path: &Path, summary: &ObjSummary, budget: &Budget) -> Result<Loaded, MeshError> {
    let folder = ModelFolder::of(path);
    let mut files = vec![path.to_path_buf()];
    // Every library must lie inside the OBJ's folder: refused before anything is read.
    let mut libraries = Vec::new();
    for (line, name) in &summary.libraries {
        let resolved = folder.resolve(name).map_err(|reason| {
            MeshError::line(path, *line, format!("mtllib `{}` {reason}", escape_control(name)))
        })?;
        libraries.push((name.clone(), resolved));
    }
    // tobj's material callback is a `Fn`: what it finds goes through cells.
    let library_files = std::cell::RefCell::new(Vec::new());
    let library_warnings = std::cell::RefCell::new(Vec::new());
    let mut reader = std::io::Cursor::new(summary.text.as_bytes());
    let (models, materials) = tobj::load_obj_buf(&mut reader, &TOBJ_OPTIONS, |mtl| {
        let name = mtl.to_string_lossy();
        let Some((_, resolved)) = libraries.iter().find(|(n, _)| *n == name) else {
            return Ok((Vec::new(), Default::default()));
        };
        match read_input(resolved, budget, "material library") {
            Ok(bytes) => {
                library_files.borrow_mut().push(resolved.clone());
                let length = bytes.len() as u64;
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let result = tobj::load_mtl_buf(&mut std::io::Cursor::new(text.as_bytes()));
                if let Err(e) = &result {
                    let line = failing_line(&text, |t| {
                        tobj::load_mtl_buf(&mut std::io::Cursor::new(t.as_bytes())).is_ok()
                    });
                    let at = line.map_or(String::new(), |l| format!(":{l}"));
                    library_warnings
                        .borrow_mut()
                        .push(format!("{}{at}: {e}; its materials are not used", resolved.display()));
                }
                budget.release(length);
                result.or_else(|_| Ok((Vec::new(), Default::default())))
            }
            Err(e) => {
                library_warnings.borrow_mut().push(format!("{e}; rendering without its materials"));
                Ok((Vec::new(), Default::default()))
            }
        }
    })
    .map_err(|e| {
        let line = failing_line(&summary.text, |t| {
            tobj::load_obj_buf(&mut std::io::Cursor::new(t.as_bytes()), &TOBJ_OPTIONS, |_| {
                Ok((Vec::new(), Default::default()))
            })
            .is_ok()
        });
        match line {
            Some(line) => MeshError::line(path, line, format!("OBJ parse error: {e}")),
            None => MeshError::file(path, format!("OBJ parse error: {e}")),
        }
    })?;
    files.extend(library_files.into_inner());
    let mut warnings = library_warnings.into_inner();
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!("{}: material library: {e}", path.display()));
        Vec::new()
    });

    let mut mesh = Mesh::default();
    for m in &materials {
        let material = convert_material(m).map_err(|e| {
            MeshError::element(format!("material `{}`", escape_control(&m.name)), e.to_string()).in_file(path)
        })?;
        let texture = m.diffuse_texture.as_ref().and_then(|name| {
            let texture = find_texture(&folder, &libraries, name, budget);
            match texture {
                Ok((t, file)) => {
                    files.push(file);
                    Some(t)
                }
                Err(problem) => {
                    warnings.push(format!(
                        "material `{}`: {problem}; rendering untextured",
                        escape_control(&m.name)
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
    Ok(Loaded { mesh, lights: Vec::new(), warnings, files })
}

/// A `map_Kd` texture: relative to its material library's folder, then to the OBJ's, inside
/// the OBJ's folder. The error says why none was used.
fn find_texture(
    folder: &ModelFolder,
    libraries: &[(String, PathBuf)],
    name: &str,
    budget: &Budget,
) -> Result<(Texture, PathBuf), String> {
    let name = clean_texture_name(name);
    let shown = escape_control(&name).into_owned();
    let candidates: Vec<String> = libraries
        .iter()
        .filter_map(|(library, _)| {
            let dir = Path::new(library).parent()?.to_str()?;
            (!dir.is_empty()).then(|| format!("{dir}/{name}"))
        })
        .chain(std::iter::once(name.clone()))
        .collect();
    let mut refused = None;
    for candidate in &candidates {
        match folder.resolve(candidate) {
            Ok(path) if path.is_file() => {
                return Texture::load(&path, budget)
                    .map(|t| (t, path))
                    .map_err(|e| format!("texture `{shown}`: {e}"))
            }
            Ok(_) => {}
            Err(reason) => refused = Some(reason),
        }
    }
    Err(match refused {
        Some(reason) => format!("texture `{shown}` {reason}"),
        None => format!("texture `{shown}` not found"),
    })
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

    fn check(text: &str) -> Result<ObjSummary, MeshError> {
        check_obj(Path::new("test.obj"), text)
    }

    #[test]
    fn index_out_of_range_names_the_line() {
        let e = check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap_err();
        assert_eq!(e.location, crate::Location::Line(4));
        assert_eq!(
            e.to_string(),
            "test.obj:4: v index 4 is out of range (the file has 3 `v` lines before this one)"
        );
    }

    #[test]
    fn forward_references_are_refused_as_tobj_does() {
        let e = check("v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n").unwrap_err();
        assert_eq!(e.location, crate::Location::Line(2));
    }

    #[test]
    fn bad_numbers_name_the_line() {
        let e = check("v 0 0 0\nv 1 zero 0\n").unwrap_err();
        assert_eq!(e.location, crate::Location::Line(2));
        assert!(e.message.contains("not a number"), "{e}");
        let e = check("v 0 0 nan\n").unwrap_err();
        assert!(e.message.contains("non-finite"), "{e}");
        let e = check("v 0 0 1e308\n").unwrap_err();
        assert!(e.message.contains("beyond the range of a 32-bit float"), "{e}");
        assert!(check("v 0 0\n").unwrap_err().message.contains("needs 3 numbers"));
        assert!(check("v 0 0 0 1 1\n").unwrap_err().message.contains("found 5"));
        assert!(check("v 0 0 0 0\n").unwrap_err().message.contains("w = 0"));
        assert!(check("vt 0.5\n").unwrap_err().message.contains("needs 2 numbers"));
        assert!(check("v 0 0 0 1 0 0\nv 1 0 0\n").unwrap_err().message.contains("all or none"));
    }

    #[test]
    fn faces_need_three_vertices_and_valid_syntax() {
        assert!(check("v 0 0 0\nv 1 0 0\nf 1 2\n").unwrap_err().message.contains("at least 3"));
        assert!(check("v 0 0 0\nf 1/2/3/4 1 1\n").is_err());
        assert!(check("v 0 0 0\nf 0 1 1\n").is_err());
        assert!(check("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2 3\n").unwrap_err().message.contains("vn index 1"));
        assert!(check("usemtl\n").unwrap_err().message.contains("material name"));
    }

    #[test]
    fn negative_indices_comments_and_counts() {
        let summary =
            check("# c\nmtllib my lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0 # tail\nf -3 -2 -1\n").unwrap();
        assert_eq!(summary.libraries, vec![(2, "my lib.mtl".to_string())]);
        assert_eq!((summary.corners, summary.triangles), (3, 1));
        // tobj reads the text without its comments.
        assert!(!summary.text.contains('#'));
        assert!(check("v 0 0 0\nf -2 -1 -1\n").is_err());
        let fan = check("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3 4\n").unwrap();
        assert_eq!((fan.corners, fan.triangles), (4, 2));
    }

    #[test]
    fn the_failing_line_is_found_by_bisection() {
        let text = "a\nb\nc\nBAD\nd\n";
        assert_eq!(failing_line(text, |t| !t.contains("BAD")), Some(4));
        assert_eq!(failing_line(text, |_| true), None);
        assert_eq!(failing_line("BAD", |t| !t.contains("BAD")), Some(1));
    }

    #[test]
    fn texture_names_are_cleaned() {
        assert_eq!(clean_texture_name(".\\textures\\wood.png"), "textures/wood.png");
        assert_eq!(clean_texture_name("  this has spaces.jpg "), "this has spaces.jpg");
    }
}
