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

/// Parses the numbers after the keyword: at least `minimum`, at most `maximum`, finite. Reads
/// at most `maximum + 1` fields, however long the line.
fn floats<'a>(
    fields: impl Iterator<Item = &'a str>,
    minimum: usize,
    maximum: usize,
    what: &str,
) -> Result<Vec<f32>, String> {
    let fields: Vec<&str> = fields.take(maximum + 1).collect();
    if fields.len() < minimum {
        return Err(format!("`{what}` needs {minimum} numbers, found {}", fields.len()));
    }
    if fields.len() > maximum {
        return Err(format!("`{what}` takes at most {maximum} numbers, found more"));
    }
    fields
        .iter()
        .map(|f| match f.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => match f.parse::<f64>() {
                Ok(x) if x.is_finite() => Err(format!(
                    "`{what}` has `{}`, beyond the range of a 32-bit float (±3.4e38)",
                    escape_control(f)
                )),
                _ => Err(format!("`{what}` has a non-finite number `{}`", escape_control(f))),
            },
            Err(_) => Err(format!("`{what}` has `{}`, which is not a number", escape_control(f))),
        })
        .collect()
}

/// What [`check_obj`] finds: the material libraries by line, the counts the budget needs, and
/// the text as tobj should read it.
#[derive(Clone, Debug, Default)]
pub struct ObjSummary {
    /// `(line, name)` of each distinct `mtllib` (a library named again is read once).
    pub libraries: Vec<(usize, String)>,
    /// Face corners (each a vertex tobj may create).
    pub corners: u64,
    /// Triangles after fan triangulation.
    pub triangles: u64,
    /// Parts tobj may start: one, and one more for each `o`, `g` and `usemtl` line.
    pub parts: u64,
    /// The text as tobj reads it: comments (tobj takes a `#` after a vertex for a fourth
    /// number), a byte-order mark and repeated `mtllib` lines blanked with spaces, so that
    /// line numbers and lengths stay.
    pub text: String,
}

/// The most memory loading an OBJ takes per face corner, besides its text: tobj's face list
/// and index map, a vertex with every attribute, our copy, the normals computed where the
/// file has none (measured: a 6-million-corner fan peaks below 270).
pub const OBJ_BYTES_PER_CORNER: u64 = 300;

pub use crate::input::OBJ_BYTES_PER_PART;

impl ObjSummary {
    /// The most memory loading the file can take besides its text, in bytes.
    #[must_use]
    pub fn bytes(&self) -> u64 {
        self.corners
            .saturating_mul(OBJ_BYTES_PER_CORNER)
            .saturating_add(self.parts.saturating_mul(OBJ_BYTES_PER_PART))
    }
}

/// Checks an OBJ text line by line with tobj's rules: numbers parse and are finite (`v` 3, 4
/// or 6 of them, `vt` 2 or 3, `vn` 3), every face has at least three vertices, every index
/// refers to a `v`/`vt`/`vn` that comes before it, and either every `v` or none has a color.
///
/// The scan stops at the first line where what the file has asked for so far (its corners
/// and parts, and `budget`'s cost per triangle) no longer fits what `budget` has left, with
/// an error naming that line: a huge file is refused as soon as it is known to be too large.
pub fn check_obj(path: &Path, text: String, budget: &Budget) -> Result<ObjSummary, MeshError> {
    let mut summary = ObjSummary { parts: 1, ..ObjSummary::default() };
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    let mut colored: Option<(bool, usize)> = None;
    // Byte ranges to blank before tobj reads the text.
    let mut blank: Vec<std::ops::Range<usize>> = Vec::new();
    let mut seen_libraries = std::collections::HashSet::new();
    let available = budget.remaining();
    // What the faces and parts so far need, with `extra` corners of a face still being read
    // (a one-line fan of millions of corners is refused while it is read).
    let fits = |summary: &ObjSummary, extra: u64, line_no: usize| -> Result<(), MeshError> {
        let triangles = summary.triangles + extra.saturating_sub(2);
        let needed = summary
            .bytes()
            .saturating_add(extra.saturating_mul(OBJ_BYTES_PER_CORNER))
            .saturating_add(triangles.saturating_mul(budget.triangle_cost()));
        if needed <= available {
            return Ok(());
        }
        Err(MeshError::line(
            path,
            line_no,
            format!(
                "the file's faces up to this line already need about {} to load and render, over the memory budget of {} ({} left)",
                crate::input::mebibytes(needed),
                crate::input::mebibytes(budget.limit()),
                crate::input::mebibytes(available)
            ),
        ))
    };
    let mut offset = 0usize;
    for (number, raw_with_end) in text.split_inclusive('\n').enumerate() {
        let line_start = offset;
        offset += raw_with_end.len();
        let raw = raw_with_end.trim_end_matches(['\n', '\r']);
        // A byte-order mark (an editor's) before the first line is not part of it.
        let mark = if number == 0 { raw.len() - raw.trim_start_matches('\u{feff}').len() } else { 0 };
        if mark > 0 {
            blank.push(0..mark);
        }
        let raw = &raw[mark..];
        let raw_start = line_start + mark;
        let line_no = number + 1;
        let line = match raw.find('#') {
            Some(hash) => {
                blank.push(raw_start + hash..raw_start + raw.len());
                &raw[..hash]
            }
            None => raw,
        };
        let mut fields = line.split_whitespace();
        let Some(keyword) = fields.next() else { continue };
        let error = |message: String| MeshError::line(path, line_no, message);
        match keyword {
            "v" => {
                let numbers = floats(fields, 3, 6, "v").map_err(error)?;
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
                floats(fields, 2, 3, "vt").map_err(error)?;
                vt += 1;
            }
            "vn" => {
                floats(fields, 3, 3, "vn").map_err(error)?;
                vn += 1;
            }
            "f" | "l" => {
                let least = if keyword == "f" { 3 } else { 2 };
                let mut count = 0u64;
                for corner in fields {
                    count += 1;
                    let mut parts = corner.split('/');
                    let seen = [("v", v), ("vt", vt), ("vn", vn)];
                    let mut k = 0;
                    for part in parts.by_ref().take(3) {
                        if k == 0 && part.is_empty() {
                            break;
                        }
                        if !part.is_empty() {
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
                        k += 1;
                    }
                    if k == 0 || parts.next().is_some() {
                        return Err(error(format!(
                            "`{}` is not a face vertex (v, v/vt, v//vn or v/vt/vn)",
                            escape_control(corner)
                        )));
                    }
                    if keyword == "f" && count % 65_536 == 0 {
                        fits(&summary, count, line_no)?;
                    }
                }
                if count < least {
                    return Err(error(format!(
                        "{} needs at least {least} vertices, found {count}",
                        if keyword == "f" { "a face" } else { "a line" },
                    )));
                }
                if keyword == "f" {
                    summary.corners += count;
                    summary.triangles += count - 2;
                    fits(&summary, 0, line_no)?;
                }
            }
            "o" | "g" | "usemtl" => {
                if keyword == "usemtl" && fields.next().is_none() {
                    return Err(error("`usemtl` needs a material name".into()));
                }
                summary.parts += 1;
                fits(&summary, 0, line_no)?;
            }
            "mtllib" => {
                let name = line.trim_start()[keyword.len()..].trim();
                if name.is_empty() {
                    return Err(error("`mtllib` needs a file name".into()));
                }
                // Named again: read once (tobj would read and append it again).
                if seen_libraries.insert(name.to_string()) {
                    summary.libraries.push((line_no, name.to_string()));
                } else {
                    blank.push(raw_start..raw_start + raw.len());
                }
            }
            _ => {}
        }
    }
    drop(seen_libraries);
    let mut bytes = text.into_bytes();
    for range in blank {
        bytes[range].fill(b' ');
    }
    // Whole characters were blanked (from an ASCII `#` or a line start to the line's end, or
    // the 3 bytes of the byte-order mark): still UTF-8.
    summary.text = String::from_utf8(bytes)
        .map_err(|_| MeshError::file(path, "is not UTF-8 once its comments are removed"))?;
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
    // UTF-8 as it is, without a copy; anything else read lossily (a copy, counted).
    let (text, copy) = match String::from_utf8(bytes) {
        Ok(text) => (text, 0),
        Err(e) => {
            budget
                .reserve_for(path, length, "its text (not UTF-8)")
                .inspect_err(|_| budget.release(length))?;
            (String::from_utf8_lossy(e.as_bytes()).into_owned(), length)
        }
    };
    let summary = check_obj(path, text, budget);
    budget.release(copy);
    let summary = summary.inspect_err(|_| budget.release(length))?;
    let working = summary.bytes();
    let rendering = summary.triangles.saturating_mul(budget.triangle_cost());
    budget
        .reserve_for(
            path,
            working.saturating_add(rendering),
            format!("loading and rendering its {} triangles", summary.triangles),
        )
        .inspect_err(|_| budget.release(length))?;
    let loaded = parse(path, &summary, budget);
    drop(summary);
    budget.release(working);
    budget.release(length);
    let loaded = loaded?;
    budget.reserve_for(path, loaded.mesh.bytes(), "the mesh")?;
    Ok(loaded)
}

/// A material library read for tobj: its path, text and the line of each `newmtl`.
struct Library {
    path: PathBuf,
    text: String,
}

impl Library {
    /// The 1-based line of `newmtl NAME` in the library.
    fn line_of(&self, name: &str) -> Option<usize> {
        self.text
            .lines()
            .position(|l| {
                let l = l.trim();
                l.strip_prefix("newmtl").is_some_and(|rest| rest.trim() == name)
            })
            .map(|i| i + 1)
    }
}

fn parse(path: &Path, summary: &ObjSummary, budget: &Budget) -> Result<Loaded, MeshError> {
    let folder = ModelFolder::of(path);
    let mut files = vec![path.to_path_buf()];
    // Every library must lie inside the OBJ's folder: refused with its line before anything is
    // read (the callback below opens it beneath the folder).
    let mut libraries = Vec::new();
    for (line, name) in &summary.libraries {
        folder.resolve(name).map_err(|reason| {
            MeshError::line(path, *line, format!("mtllib `{}` {reason}", escape_control(name)))
        })?;
        libraries.push(name.clone());
    }
    // tobj's material callback is a `Fn`: what it finds goes through cells.
    let library_files = std::cell::RefCell::new(Vec::<Library>::new());
    let library_warnings = std::cell::RefCell::new(Vec::new());
    // Each file read once, however many names lead to it (`m.mtl`, `./m.mtl`, a link).
    let read_files = std::cell::RefCell::new(std::collections::HashSet::new());
    let materials_counted = std::cell::Cell::new(0u64);
    let mut reader = std::io::Cursor::new(summary.text.as_bytes());
    let parsed = tobj::load_obj_buf(&mut reader, &TOBJ_OPTIONS, |mtl| {
        let name = mtl.to_string_lossy();
        let empty = || Ok((Vec::new(), Default::default()));
        if !libraries.iter().any(|n| *n == name) {
            return empty();
        }
        let (file, resolved) = match folder.open(&name) {
            Ok(opened) => opened,
            Err(e) => {
                library_warnings.borrow_mut().push(format!(
                    "material library `{}` {e}; rendering without its materials",
                    escape_control(&name)
                ));
                return empty();
            }
        };
        if let Some(identity) = file_identity(&file) {
            if !read_files.borrow_mut().insert(identity) {
                return empty();
            }
        }
        match crate::input::read_opened(file, &resolved, budget, "material library") {
            Ok(bytes) => {
                let length = bytes.len() as u64;
                let text = String::from_utf8_lossy(&bytes).into_owned();
                drop(bytes);
                let text = text.strip_prefix('\u{feff}').map(str::to_string).unwrap_or(text);
                // tobj panics on a color with fewer than three numbers: refused first.
                let result = match short_color(&text) {
                    Some(line) => {
                        library_warnings.borrow_mut().push(format!(
                            "{}:{line}: a color needs three numbers; its materials are not used",
                            resolved.display()
                        ));
                        budget.release(length);
                        library_files.borrow_mut().push(Library { path: resolved, text });
                        return empty();
                    }
                    None => tobj::load_mtl_buf(&mut std::io::Cursor::new(text.as_bytes())),
                };
                budget.release(length);
                let result = match result {
                    Ok((materials, map)) => {
                        // Materials stay with the mesh: counted, and the load refused past the budget.
                        let count = materials.len() as u64;
                        match budget.reserve(
                            count.saturating_mul(OBJ_BYTES_PER_PART),
                            format!("the {count} materials of {}", resolved.display()),
                        ) {
                            Ok(()) => {
                                materials_counted.set(materials_counted.get() + count);
                                Ok((materials, map))
                            }
                            Err(e) => {
                                library_warnings
                                    .borrow_mut()
                                    .push(format!("{}: {e}; its materials are not used", resolved.display()));
                                empty()
                            }
                        }
                    }
                    Err(e) => {
                        let line = failing_line(&text, |t| {
                            tobj::load_mtl_buf(&mut std::io::Cursor::new(t.as_bytes())).is_ok()
                        });
                        let at = line.map_or(String::new(), |l| format!(":{l}"));
                        library_warnings
                            .borrow_mut()
                            .push(format!("{}{at}: {e}; its materials are not used", resolved.display()));
                        empty()
                    }
                };
                library_files.borrow_mut().push(Library { path: resolved, text });
                result
            }
            Err(e) => {
                library_warnings.borrow_mut().push(format!("{e}; rendering without its materials"));
                empty()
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
    });
    let parsed = parsed.map(|(models, materials)| {
        (models, materials, library_files.into_inner(), library_warnings.into_inner())
    });
    let result = build(path, &folder, &libraries, parsed, budget, &mut files);
    // The materials' count moves to the mesh's own bytes once it is built.
    budget.release(materials_counted.get().saturating_mul(OBJ_BYTES_PER_PART));
    result.map(|(mesh, warnings)| Loaded { mesh, lights: Vec::new(), warnings, files })
}

/// The 1-based line of the first `Ka`, `Kd`, `Ks` or `Ke` with fewer than three values, as
/// tobj splits an MTL line (tobj unwraps them: the fuzzer found the panic).
fn short_color(text: &str) -> Option<usize> {
    text.lines()
        .position(|line| {
            let mut words = line.split_whitespace();
            matches!(words.next(), Some("Ka" | "Kd" | "Ks" | "Ke")) && words.take(3).count() < 3
        })
        .map(|i| i + 1)
}

/// The device and inode of an open file, to read each file once.
fn file_identity(file: &std::fs::File) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        file.metadata().ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        None
    }
}

type Parsed = (Vec<tobj::Model>, Result<Vec<tobj::Material>, tobj::LoadError>, Vec<Library>, Vec<String>);

/// The mesh from tobj's models and materials, with the warnings of what was left out.
fn build(
    path: &Path,
    folder: &ModelFolder,
    libraries: &[String],
    parsed: Result<Parsed, MeshError>,
    budget: &Budget,
    files: &mut Vec<PathBuf>,
) -> Result<(Mesh, Vec<String>), MeshError> {
    let (models, materials, library_files, mut warnings) = parsed?;
    files.extend(library_files.iter().map(|l| l.path.clone()));
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!("{}: material library: {e}", path.display()));
        Vec::new()
    });
    let mut mesh = Mesh::default();
    for m in &materials {
        let material = convert_material(m).map_err(|e| {
            // The library and line that define it, where it is found.
            let defined = library_files.iter().find_map(|l| l.line_of(&m.name).map(|line| (l, line)));
            match defined {
                Some((library, line)) => MeshError::line(
                    &library.path,
                    line,
                    format!("material `{}`: {e}", escape_control(&m.name)),
                ),
                None => MeshError::element(format!("material `{}`", escape_control(&m.name)), e.to_string())
                    .in_file(path),
            }
        })?;
        let mut texture_of = |name: Option<&String>| {
            let texture = find_texture(folder, libraries, name?, budget);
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
        };
        let texture = texture_of(m.diffuse_texture.as_ref());
        let emission_texture = texture_of(m.unknown_param.get("map_Ke"));
        mesh.materials.push(FileMaterial { name: m.name.clone(), material, texture, emission_texture });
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
    Ok((mesh, warnings))
}

/// A `map_Kd` texture: relative to its material library's folder, then to the OBJ's, inside
/// the OBJ's folder. The error says why none was used.
fn find_texture(
    folder: &ModelFolder,
    libraries: &[String],
    name: &str,
    budget: &Budget,
) -> Result<(Texture, PathBuf), String> {
    let name = clean_texture_name(texture_file_name(name));
    let shown = escape_control(&name).into_owned();
    let candidates: Vec<String> = libraries
        .iter()
        .filter_map(|library| {
            let dir = Path::new(library).parent()?.to_str()?;
            (!dir.is_empty()).then(|| format!("{dir}/{name}"))
        })
        .chain(std::iter::once(name.clone()))
        .collect();
    let mut refused = None;
    for candidate in &candidates {
        match folder.read(candidate, budget, "texture") {
            Ok((bytes, path)) => {
                let length = bytes.len() as u64;
                let decoded = Texture::decode(&bytes, budget);
                drop(bytes);
                budget.release(length);
                return decoded
                    .map(|mut t| {
                        t.source = Some(path.clone());
                        (t, path)
                    })
                    .map_err(|e| format!("texture `{shown}`: {}", e.message));
            }
            Err(crate::input::FolderError::NotFound) => {}
            Err(crate::input::FolderError::Refused(reason)) => refused = Some(reason),
        }
    }
    Err(match refused {
        Some(reason) => format!("texture `{shown}` {reason}"),
        None => format!("texture `{shown}` not found"),
    })
}

/// The file name of an MTL texture statement's value, without its options (`-s 1 1 1`,
/// `-bm 0.5`, `-clamp on`, …: each option and its arguments as the MTL format defines them).
fn texture_file_name(value: &str) -> &str {
    let mut rest = value.trim_start();
    loop {
        let Some(option) = rest.strip_prefix('-') else { return rest.trim_end() };
        let (name, after) = option.split_once(char::is_whitespace).unwrap_or((option, ""));
        // (fewest, most) arguments; numbers past the fewest are taken while they parse.
        let (fewest, most) = match name {
            "blendu" | "blendv" | "cc" | "clamp" | "imfchan" | "type" | "texres" | "boost" | "bm" => (1, 1),
            "mm" => (2, 2),
            "o" | "s" | "t" => (1, 3),
            _ => return rest.trim_end(),
        };
        rest = after.trim_start();
        for k in 0..most {
            let (argument, after) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
            if argument.is_empty() || (k >= fewest && argument.parse::<f32>().is_err()) {
                break;
            }
            rest = after.trim_start();
        }
    }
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
    let material = lighting_math::Material::new(
        v(m.ambient, 0.2),
        v(m.diffuse, 0.8),
        v(m.specular, 0.0),
        m.shininess.unwrap_or(0.0).min(lighting_math::MAX_SHININESS as f32),
    )?;
    let emission = m.emissive.map_or(Vec3::ZERO, Vec3::from_array);
    lighting_math::Material { emission, ..material }.validated()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<ObjSummary, MeshError> {
        check_obj(Path::new("test.obj"), text.to_string(), &Budget::default())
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
    fn a_byte_order_mark_is_not_part_of_the_first_line() {
        let summary = check("\u{feff}v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(summary.triangles, 1);
        assert!(summary.text.starts_with("   v 0 0 0\n"), "{:?}", &summary.text[..12]);
    }

    #[test]
    fn a_library_named_again_is_read_once() {
        let summary = check("mtllib m.mtl\nmtllib m.mtl # again\nmtllib other.mtl\nmtllib m.mtl\n").unwrap();
        assert_eq!(summary.libraries, vec![(1, "m.mtl".to_string()), (3, "other.mtl".to_string())]);
        assert_eq!(summary.text.matches("mtllib").count(), 2);
        assert_eq!(summary.text.lines().count(), 4, "line numbers stay");
    }

    #[test]
    fn parts_count_against_the_budget_as_the_file_is_scanned() {
        let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
        for k in 0..2000 {
            text.push_str(&format!("o part{k}\nf 1 2 3\n"));
        }
        let summary = check(&text).unwrap();
        assert_eq!(summary.parts, 2001);
        let budget = Budget::new(100 * OBJ_BYTES_PER_PART);
        let e = check_obj(Path::new("test.obj"), text.clone(), &budget).unwrap_err();
        let crate::Location::Line(line) = e.location else { panic!("{e}") };
        assert!(line < 300, "refused at line {line}: {e}");
        assert!(e.message.contains("memory budget"), "{e}");
        // One face of many corners is refused while its line is read.
        let mut fan = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
        fan.push_str(&" 1 2 3".repeat(100_000));
        let e = check_obj(Path::new("fan.obj"), fan, &Budget::new(1 << 20)).unwrap_err();
        assert_eq!(e.location, crate::Location::Line(4));
    }

    #[test]
    fn a_short_color_is_found_before_tobj_reads_it() {
        assert_eq!(short_color("newmtl a\nKd 1 1 1\nKs 0 0\n"), Some(3));
        assert_eq!(short_color("newmtl a\n  Ka 0.2 0.2 0.2 # grey\nKe 1 1 1\n"), None);
        assert_eq!(short_color("Ke\n"), Some(1));
    }

    #[test]
    fn texture_options_are_not_part_of_the_file_name() {
        assert_eq!(texture_file_name("-s 1 1 1 tex.png"), "tex.png");
        assert_eq!(texture_file_name("-s 2 tex.png"), "tex.png");
        assert_eq!(texture_file_name("-clamp on -bm 0.5 -o 0 0 wood grain.jpg"), "wood grain.jpg");
        assert_eq!(texture_file_name("-mm 0 1 -imfchan r a.png"), "a.png");
        assert_eq!(texture_file_name("plain.png"), "plain.png");
        assert_eq!(texture_file_name("-odd.png"), "-odd.png");
    }

    #[test]
    fn texture_names_are_cleaned() {
        assert_eq!(clean_texture_name(".\\textures\\wood.png"), "textures/wood.png");
        assert_eq!(clean_texture_name("  this has spaces.jpg "), "this has spaces.jpg");
    }
}
