//! OBJ + MTL loading: triangulated, one index per vertex, MTL materials (through tobj's MTL
//! reader) and `map_Kd`/`map_Ke` textures, sub-meshes per object, normals computed where
//! absent.
//!
//! The text is parsed by our own reader, in parallel ([`obj_text`]): it first counts the
//! file's triangles so that the [`Budget`] refuses a file too large before anything is
//! allocated for it, then parses every chunk of lines with the rules of [`check_obj`], so that
//! a malformed file is reported with its line number. The library and texture names the
//! file gives are resolved by the [`ModelFolder`]: nothing outside the OBJ's own folder is
//! read.

use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::{Vec2, Vec3};

use crate::input::{escape_control, read_input, Budget, ModelFolder};
use crate::obj_text;
use crate::{FileMaterial, Loaded, Mesh, MeshError, NormalOptions, SubMesh, Texture, Weighting};

/// What [`check_obj`] finds: the material libraries by line and the counts the budget needs.
#[derive(Clone, Debug, Default)]
pub struct ObjSummary {
    /// `(line, name)` of each distinct `mtllib` (a library named again is read once).
    pub libraries: Vec<(usize, String)>,
    /// Face corners (each a vertex the load may create).
    pub corners: u64,
    /// Triangles after fan triangulation.
    pub triangles: u64,
    /// Parts the load may start: one, and one more for each `o`, `g` and `usemtl` line.
    pub parts: u64,
}

/// The most memory loading an OBJ takes per face corner, besides its text: the parsed
/// corners and the index map, a vertex with every attribute, the normals computed where the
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

/// Checks an OBJ text line by line with the loader's rules: numbers parse and are finite
/// (`v` 3, 4 or 6 of them, `vt` 2 or 3, `vn` 3), every face has at least three vertices,
/// every index refers to a `v`/`vt`/`vn` that comes before it, and either every `v` or none
/// has a color. A comment runs from `#` to the line's end; a byte-order mark before the
/// first line is not part of it; fields are separated by ASCII whitespace.
///
/// The scan stops at the first line where what the file has asked for so far (its corners
/// and parts, and `budget`'s cost per triangle) no longer fits what `budget` has left, with
/// an error naming that line: a huge file is refused as soon as it is known to be too large.
/// [`load_obj_with`] checks the same rules in parallel, and runs this scan to name the line
/// where a file does not fit.
pub fn check_obj(path: &Path, text: &str, budget: &Budget) -> Result<ObjSummary, MeshError> {
    let mut summary = ObjSummary { parts: 1, ..ObjSummary::default() };
    let mut seen = obj_text::Seen::default();
    let mut colored: Option<(bool, usize)> = None;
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
    for (number, raw) in obj_text::lines(text).enumerate() {
        let line_no = number + 1;
        let line = obj_text::content(raw, number == 0);
        let mut fields = line.split_ascii_whitespace();
        let Some(keyword) = fields.next() else { continue };
        let error = |message: String| MeshError::line(path, line_no, message);
        match keyword {
            "v" => {
                let (_, color) = obj_text::parse_position(fields).map_err(error)?;
                let has_color = color.is_some();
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
                seen.v += 1;
            }
            "vt" => {
                obj_text::floats(fields, 2, 3, "vt").map_err(error)?;
                seen.vt += 1;
            }
            "vn" => {
                obj_text::floats(fields, 3, 3, "vn").map_err(error)?;
                seen.vn += 1;
            }
            "f" | "l" => {
                let least = if keyword == "f" { 3 } else { 2 };
                let mut count = 0u64;
                for corner in fields {
                    count += 1;
                    obj_text::parse_corner(corner, &seen).map_err(error)?;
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
                if seen_libraries.insert(name.to_string()) {
                    summary.libraries.push((line_no, name.to_string()));
                }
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
///
/// The text is parsed in parallel, one chunk of lines a thread (see
/// [`std::thread::available_parallelism`]), with the rules of [`check_obj`].
pub fn load_obj_with(path: &Path, budget: &Budget) -> Result<Loaded, MeshError> {
    let started = Instant::now();
    let bytes = read_input(path, budget, "OBJ file")?;
    let read = started.elapsed();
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
    let parsed = parse_text(path, &text, budget);
    drop(text);
    budget.release(copy);
    budget.release(length);
    let (parsed, working) = parsed?;
    let loaded = build(path, parsed, budget);
    budget.release(working);
    let (mut loaded, normals) = loaded?;
    budget.reserve_for(path, loaded.mesh.bytes(), "the mesh")?;
    let total = started.elapsed();
    loaded.times = crate::LoadTimes { read, parse: total.saturating_sub(read + normals), normals };
    Ok(loaded)
}

/// An OBJ's text as parsed: the file's vertex data, its triangles by chunk, where the parts
/// begin and the libraries it names.
struct ParsedText {
    positions: Vec<Vec3>,
    colors: Option<Vec<Vec3>>,
    uvs: Vec<Vec2>,
    normals: Vec<Vec3>,
    chunks: Vec<obj_text::Chunk>,
    /// `(line, name)` of each distinct `mtllib`.
    libraries: Vec<(usize, String)>,
}

/// Parses the text in parallel (see [`obj_text`]), within `budget`; returns what it reserved
/// for the load's working memory besides.
fn parse_text(path: &Path, text: &str, budget: &Budget) -> Result<(ParsedText, u64), MeshError> {
    // A chunk a thread, four times over (lines are not all alike); small files in one.
    let pieces = if text.len() < (1 << 20) { 1 } else { 4 * crate::parallel::threads() };
    parse_text_in(path, text, budget, pieces)
}

/// [`parse_text`] in about `pieces` chunks.
fn parse_text_in(
    path: &Path,
    text: &str,
    budget: &Budget,
    pieces: usize,
) -> Result<(ParsedText, u64), MeshError> {
    let chunks = obj_text::cut(text, pieces);
    let counts = crate::parallel::each(&chunks, |i, chunk| obj_text::count_chunk(chunk, i == 0));
    let summary = ObjSummary {
        libraries: Vec::new(),
        corners: counts.iter().map(|c| c.corners).sum(),
        triangles: counts.iter().map(|c| c.triangles).sum(),
        parts: 1 + counts.iter().map(|c| c.parts).sum::<u64>(),
    };
    let working = summary.bytes();
    let rendering = summary.triangles.saturating_mul(budget.triangle_cost());
    if working.saturating_add(rendering) > budget.remaining() {
        // The line at which the budget runs out (or an earlier bad line), as the sequential
        // check finds it.
        check_obj(path, text, budget)?;
    }
    budget.reserve_for(
        path,
        working.saturating_add(rendering),
        format!("loading and rendering its {} triangles", summary.triangles),
    )?;
    // Where each chunk starts: its first line and the lines before it.
    let mut starts = Vec::with_capacity(chunks.len());
    let mut first_position = None;
    let (mut line, mut seen) = (1usize, obj_text::Seen::default());
    for c in &counts {
        if first_position.is_none() {
            first_position = c.first_position.map(|(local, colored)| (line + local, colored));
        }
        starts.push((line, seen));
        line += c.lines;
        seen = obj_text::Seen { v: seen.v + c.seen.v, vt: seen.vt + c.seen.vt, vn: seen.vn + c.seen.vn };
    }
    let parsed = crate::parallel::each(&chunks, |i, chunk| {
        let (line, seen) = starts[i];
        let start = obj_text::Start { line, seen, file_start: i == 0, first_position };
        obj_text::parse_chunk(chunk, start, &counts[i])
    });
    let refuse = |e: MeshError| {
        budget.release(working);
        Err(e)
    };
    if let Some((line, message)) = parsed.iter().find_map(|c| c.error.clone()) {
        return refuse(MeshError::line(path, line, message));
    }
    let mut libraries: Vec<(usize, String)> = Vec::new();
    for (line, name) in parsed.iter().flat_map(|c| c.libraries.iter()) {
        // Named again: read once.
        if !libraries.iter().any(|(_, n)| n == name) {
            libraries.push((*line, name.clone()));
        }
    }
    let gather = |part: fn(&obj_text::Chunk) -> usize| parsed.iter().map(part).sum::<usize>();
    let mut positions = Vec::with_capacity(gather(|c| c.positions.len()));
    let mut colors = Vec::with_capacity(gather(|c| c.colors.len()));
    let mut uvs = Vec::with_capacity(gather(|c| c.uvs.len()));
    let mut normals = Vec::with_capacity(gather(|c| c.normals.len()));
    let mut chunks = parsed;
    for c in &mut chunks {
        positions.append(&mut c.positions);
        colors.append(&mut c.colors);
        uvs.append(&mut c.uvs);
        normals.append(&mut c.normals);
    }
    let colors = first_position.is_some_and(|(_, colored)| colored).then_some(colors);
    Ok((ParsedText { positions, colors, uvs, normals, chunks, libraries }, working))
}

/// A material library as read: its path, text and the line of each `newmtl`.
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

/// The materials of an OBJ's libraries, in the order it names them (a later material of the
/// same name takes its name), with the libraries read and the warnings of those left out.
struct Materials {
    materials: Vec<tobj::Material>,
    by_name: std::collections::HashMap<String, usize>,
    files: Vec<Library>,
    warnings: Vec<String>,
    /// Materials counted against the budget while the mesh is built.
    counted: u64,
}

/// Reads the libraries (each file once, however many names lead to it), parsing each with
/// tobj's MTL reader. A library that cannot be used is a warning.
fn read_libraries(folder: &ModelFolder, names: &[String], budget: &Budget) -> Materials {
    let mut out = Materials {
        materials: Vec::new(),
        by_name: std::collections::HashMap::new(),
        files: Vec::new(),
        warnings: Vec::new(),
        counted: 0,
    };
    let mut read_files = std::collections::HashSet::new();
    for name in names {
        let (file, resolved) = match folder.open(name) {
            Ok(opened) => opened,
            Err(e) => {
                out.warnings.push(format!(
                    "material library `{}` {e}; rendering without its materials",
                    escape_control(name)
                ));
                continue;
            }
        };
        if let Some(identity) = file_identity(&file) {
            if !read_files.insert(identity) {
                continue;
            }
        }
        let bytes = match crate::input::read_opened(file, &resolved, budget, "material library") {
            Ok(bytes) => bytes,
            Err(e) => {
                out.warnings.push(format!("{e}; rendering without its materials"));
                continue;
            }
        };
        let length = bytes.len() as u64;
        let text = String::from_utf8_lossy(&bytes).into_owned();
        drop(bytes);
        budget.release(length);
        let text = text.strip_prefix('\u{feff}').map(str::to_string).unwrap_or(text);
        // tobj panics on a color with fewer than three numbers: refused first.
        if let Some(line) = short_color(&text) {
            out.warnings.push(format!(
                "{}:{line}: a color needs three numbers; its materials are not used",
                resolved.display()
            ));
            out.files.push(Library { path: resolved, text });
            continue;
        }
        match tobj::load_mtl_buf(&mut std::io::Cursor::new(text.as_bytes())) {
            Ok((materials, map)) => {
                // Materials stay with the mesh: counted, and the load refused past the budget.
                let count = materials.len() as u64;
                match budget.reserve(
                    count.saturating_mul(OBJ_BYTES_PER_PART),
                    format!("the {count} materials of {}", resolved.display()),
                ) {
                    Ok(()) => {
                        out.counted += count;
                        let offset = out.materials.len();
                        out.materials.extend(materials);
                        out.by_name.extend(map.into_iter().map(|(name, i)| (name, i + offset)));
                    }
                    Err(e) => {
                        out.warnings.push(format!("{}: {e}; its materials are not used", resolved.display()))
                    }
                }
            }
            Err(e) => {
                let line = failing_line(&text, |t| {
                    tobj::load_mtl_buf(&mut std::io::Cursor::new(t.as_bytes())).is_ok()
                });
                let at = line.map_or(String::new(), |l| format!(":{l}"));
                out.warnings.push(format!("{}{at}: {e}; its materials are not used", resolved.display()));
            }
        }
        out.files.push(Library { path: resolved, text });
    }
    out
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

/// A part of the file: triangles `start..end` (counted over the chunks in order), its name
/// and material, as a sequential reader splits them: a new `o`/`g` name or a different
/// material starts a part where the current one has triangles.
struct PartRange {
    name: String,
    material: Option<usize>,
    start: usize,
    end: usize,
}

fn part_ranges(
    chunks: &[obj_text::Chunk],
    by_name: &std::collections::HashMap<String, usize>,
) -> Vec<PartRange> {
    let mut parts = Vec::new();
    let mut current = PartRange { name: "unnamed_object".into(), material: None, start: 0, end: 0 };
    let mut before = 0;
    for chunk in chunks {
        for event in &chunk.events {
            let at = before + event.at;
            match &event.kind {
                obj_text::EventKind::Name(name) => {
                    if at > current.start {
                        let next =
                            PartRange { name: name.clone(), material: current.material, start: at, end: at };
                        parts.push(PartRange { end: at, ..std::mem::replace(&mut current, next) });
                    } else {
                        current.name = name.clone();
                    }
                }
                obj_text::EventKind::Material(name) => {
                    let material = by_name.get(name).copied();
                    if material != current.material && at > current.start {
                        let next = PartRange { name: current.name.clone(), material, start: at, end: at };
                        parts.push(PartRange { end: at, ..std::mem::replace(&mut current, next) });
                    } else {
                        current.material = material;
                    }
                }
            }
        }
        before += chunk.triangles.len();
    }
    parts.push(PartRange { end: before, ..current });
    parts
}

/// A part's corners made vertices: one per distinct (`v`, `vt`, `vn`), in the order they first
/// appear; uvs and normals where every corner has them.
struct Vertices {
    /// Per `v` of the file: the part it was last used in, and the first of its vertices
    /// there (the rest are chained in `next`).
    stamp: Vec<u32>,
    head: Vec<u32>,
}

impl Vertices {
    fn new(positions: usize) -> Self {
        Self { stamp: vec![u32::MAX; positions], head: vec![obj_text::NONE; positions] }
    }

    fn part(
        &mut self,
        id: u32,
        file: &ParsedText,
        triangles: impl Iterator<Item = [obj_text::Corner; 3]>,
    ) -> Mesh {
        use obj_text::NONE;
        let mut keys: Vec<obj_text::Corner> = Vec::new();
        let mut next: Vec<u32> = Vec::new();
        let mut indices = Vec::new();
        for triangle in triangles {
            for corner in triangle {
                let v = corner[0] as usize;
                if self.stamp[v] != id {
                    self.stamp[v] = id;
                    self.head[v] = NONE;
                }
                let mut vertex = self.head[v];
                // Compared field by field (an array compare calls memcmp).
                while vertex != NONE && {
                    let key = &keys[vertex as usize];
                    key[0] != corner[0] || key[1] != corner[1] || key[2] != corner[2]
                } {
                    vertex = next[vertex as usize];
                }
                if vertex == NONE {
                    vertex = keys.len() as u32;
                    keys.push(corner);
                    next.push(self.head[v]);
                    self.head[v] = vertex;
                }
                indices.push(vertex);
            }
        }
        drop(next);
        let all = |k: usize| !keys.is_empty() && keys.iter().all(|c| c[k] != NONE);
        Mesh {
            positions: keys.iter().map(|c| file.positions[c[0] as usize]).collect(),
            uvs: all(1).then(|| keys.iter().map(|c| file.uvs[c[1] as usize]).collect()),
            normals: all(2).then(|| keys.iter().map(|c| file.normals[c[2] as usize]).collect()),
            colors: file
                .colors
                .as_ref()
                .filter(|_| !keys.is_empty())
                .map(|colors| keys.iter().map(|c| colors[c[0] as usize]).collect()),
            indices,
            ..Mesh::default()
        }
    }
}

/// The triangles `start..end` counted over the chunks in order.
fn triangles_of(
    chunks: &[obj_text::Chunk],
    start: usize,
    end: usize,
) -> impl Iterator<Item = [obj_text::Corner; 3]> + '_ {
    let mut before = 0;
    chunks.iter().flat_map(move |chunk| {
        let (low, high) = (start.max(before), end.min(before + chunk.triangles.len()));
        let local =
            if low < high { &chunk.triangles[low - before..high - before] } else { &chunk.triangles[..0] };
        before += chunk.triangles.len();
        local.iter().copied()
    })
}

/// The mesh from the parsed text and its libraries, with the warnings of what was left out
/// and the time the normals it computed took.
fn build(
    path: &Path,
    parsed: ParsedText,
    budget: &Budget,
) -> Result<(Loaded, std::time::Duration), MeshError> {
    let folder = ModelFolder::of(path);
    let mut files = vec![path.to_path_buf()];
    // Every library must lie inside the OBJ's folder: refused with its line before anything is
    // read.
    let mut libraries = Vec::new();
    for (line, name) in &parsed.libraries {
        folder.resolve(name).map_err(|reason| {
            MeshError::line(path, *line, format!("mtllib `{}` {reason}", escape_control(name)))
        })?;
        libraries.push(name.clone());
    }
    let found = read_libraries(&folder, &libraries, budget);
    let result = build_mesh(path, &folder, &libraries, &parsed, &found, budget, &mut files);
    // The materials' count moves to the mesh's own bytes once it is built.
    budget.release(found.counted.saturating_mul(OBJ_BYTES_PER_PART));
    let (mesh, mut warnings, normals) = result?;
    let mut all = found.warnings;
    all.append(&mut warnings);
    Ok((Loaded { mesh, lights: Vec::new(), warnings: all, files, ..Loaded::default() }, normals))
}

fn build_mesh(
    path: &Path,
    folder: &ModelFolder,
    libraries: &[String],
    parsed: &ParsedText,
    found: &Materials,
    budget: &Budget,
    files: &mut Vec<PathBuf>,
) -> Result<(Mesh, Vec<String>, std::time::Duration), MeshError> {
    let mut warnings = Vec::new();
    files.extend(found.files.iter().map(|l| l.path.clone()));
    let mut mesh = Mesh::default();
    for m in &found.materials {
        let material = convert_material(m).map_err(|e| {
            // The library and line that define it, where it is found.
            let defined = found.files.iter().find_map(|l| l.line_of(&m.name).map(|line| (l, line)));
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
    let mut vertices = Vertices::new(parsed.positions.len());
    let mut normals_time = std::time::Duration::ZERO;
    for (id, part) in part_ranges(&parsed.chunks, &found.by_name).into_iter().enumerate() {
        let mut part_mesh =
            vertices.part(id as u32, parsed, triangles_of(&parsed.chunks, part.start, part.end));
        let material = part.material.filter(|&id| id < mesh.materials.len());
        if part_mesh.normals.is_none() && !part_mesh.indices.is_empty() {
            let started = Instant::now();
            part_mesh = crate::smooth_normals(
                &part_mesh,
                &NormalOptions {
                    weighting: Weighting::Angle,
                    crease_angle_degrees: None,
                    weld_tolerance: Some(0.0),
                },
            );
            normals_time += started.elapsed();
        }
        let start = mesh.indices.len();
        if mesh.positions.is_empty() && mesh.indices.is_empty() {
            // The first part: moved, not copied.
            mesh.positions = part_mesh.positions;
            mesh.normals = part_mesh.normals;
            mesh.uvs = part_mesh.uvs;
            mesh.colors = part_mesh.colors;
            mesh.indices = part_mesh.indices;
        } else {
            let base = mesh.positions.len() as u32;
            mesh.append_vertices(&part_mesh);
            mesh.indices.extend(part_mesh.indices.iter().map(|i| i + base));
        }
        mesh.submeshes.push(SubMesh { name: part.name, indices: start..mesh.indices.len(), material });
    }
    if mesh.indices.is_empty() {
        return Err(MeshError::file(path, "no triangles (no `f` lines with 3 or more vertices)"));
    }
    mesh.validate().map_err(|e| e.in_file(path))?;
    Ok((mesh, warnings, normals_time))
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
        check_obj(Path::new("test.obj"), text, &Budget::default())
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
    }

    #[test]
    fn a_library_named_again_is_read_once() {
        let summary = check("mtllib m.mtl\nmtllib m.mtl # again\nmtllib other.mtl\nmtllib m.mtl\n").unwrap();
        assert_eq!(summary.libraries, vec![(1, "m.mtl".to_string()), (3, "other.mtl".to_string())]);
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
        let e = check_obj(Path::new("test.obj"), &text, &budget).unwrap_err();
        let crate::Location::Line(line) = e.location else { panic!("{e}") };
        assert!(line < 300, "refused at line {line}: {e}");
        assert!(e.message.contains("memory budget"), "{e}");
        // One face of many corners is refused while its line is read.
        let mut fan = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
        fan.push_str(&" 1 2 3".repeat(100_000));
        let e = check_obj(Path::new("fan.obj"), &fan, &Budget::new(1 << 20)).unwrap_err();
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

    /// A random valid OBJ text: positions (with colors or w, or neither), uvs, normals, faces of
    /// 3 to 6 corners in every index form (negative ones too), `o`/`g`/`usemtl` lines, comments,
    /// blank lines, tabs and CRLF line ends.
    fn random_obj(seed: u64) -> String {
        let mut random = crate::Random(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
        let mut below = |n: usize| ((random.next_f32() * n as f32) as usize).min(n.saturating_sub(1));
        let colored = below(2) == 0;
        let end = if below(3) == 0 { "\r\n" } else { "\n" };
        let mut text = String::new();
        if below(4) == 0 {
            text.push('\u{feff}');
        }
        let (mut v, mut vt, mut vn) = (0usize, 0usize, 0usize);
        for _ in 0..(20 + below(200)) {
            let number = |r: usize| format!("{:.3}", r as f32 / 7.0 - 3.0);
            match below(10) {
                0..=2 => {
                    let (x, y, z) = (number(below(50)), number(below(50)), number(below(50)));
                    if colored {
                        text.push_str(&format!("v {x} {y} {z} 0.5 {:.3} 1{end}", below(9) as f32 / 8.0));
                    } else if below(5) == 0 {
                        text.push_str(&format!("v\t{x} {y}  {z} 2.0{end}"));
                    } else {
                        text.push_str(&format!("v {x} {y} {z}{end}"));
                    }
                    v += 1;
                }
                3 => {
                    text.push_str(&format!("vt {} {}{end}", number(below(20)), number(below(20))));
                    vt += 1;
                }
                4 => {
                    text.push_str(&format!(
                        "vn {} {} 1 # a normal{end}",
                        number(below(20)),
                        number(below(20))
                    ));
                    vn += 1;
                }
                5..=7 if v > 0 => {
                    // One form for the whole face, so that a part's vertices agree.
                    let form = below(4);
                    text.push('f');
                    for _ in 0..(3 + below(4)) {
                        let index = |count: usize, below: &mut dyn FnMut(usize) -> usize| {
                            let k = below(count);
                            if below(3) == 0 {
                                format!("-{}", count - k)
                            } else {
                                format!("{}", k + 1)
                            }
                        };
                        let p = index(v, &mut below);
                        let corner = match form {
                            1 if vt > 0 => format!("{p}/{}", index(vt, &mut below)),
                            2 if vn > 0 => format!("{p}//{}", index(vn, &mut below)),
                            3 if vt > 0 && vn > 0 => {
                                format!("{p}/{}/{}", index(vt, &mut below), index(vn, &mut below))
                            }
                            _ => p,
                        };
                        text.push(' ');
                        text.push_str(&corner);
                    }
                    text.push_str(end);
                }
                8 => text.push_str(["o part", "g", "usemtl red", "# f 1 2 3", "", "g group two"][below(6)]),
                _ => text.push_str(end),
            }
            if !text.ends_with('\n') {
                text.push_str(end);
            }
        }
        text
    }

    /// What tobj reads of the same text, without our comments and byte-order mark.
    fn tobj_models(text: &str) -> Vec<tobj::Model> {
        let plain: String = text
            .trim_start_matches('\u{feff}')
            .split_inclusive('\n')
            .map(|l| match l.find('#') {
                Some(hash) => format!("{}\n", &l[..hash]),
                None => l.to_string(),
            })
            .collect();
        let options = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        tobj::load_obj_buf(&mut std::io::Cursor::new(plain.as_bytes()), &options, |_| {
            Ok((Vec::new(), Default::default()))
        })
        .expect("tobj reads the text")
        .0
    }

    fn load_in_pieces(text: &str, pieces: usize) -> Result<Mesh, MeshError> {
        let path = Path::new("random.obj");
        let budget = Budget::default();
        let (parsed, working) = parse_text_in(path, text, &budget, pieces)?;
        let built = build(path, parsed, &budget);
        budget.release(working);
        Ok(built?.0.mesh)
    }

    #[test]
    fn the_parallel_reader_reads_what_tobj_reads_in_any_number_of_chunks() {
        let mut compared = 0;
        for seed in 0..120 {
            let text = random_obj(seed);
            let models: Vec<tobj::Model> =
                tobj_models(&text).into_iter().filter(|m| !m.mesh.indices.is_empty()).collect();
            let whole = match load_in_pieces(&text, 1) {
                Ok(mesh) => mesh,
                Err(e) => {
                    assert!(models.is_empty(), "seed {seed}: {e}");
                    continue;
                }
            };
            for pieces in [2, 3, 7, 50] {
                let mesh = load_in_pieces(&text, pieces).unwrap();
                assert_eq!(mesh.positions, whole.positions, "seed {seed}, {pieces} pieces");
                assert_eq!(mesh.indices, whole.indices, "seed {seed}, {pieces} pieces");
                assert_eq!(mesh.submeshes, whole.submeshes, "seed {seed}, {pieces} pieces");
            }
            let parts: Vec<&SubMesh> = whole.submeshes.iter().filter(|s| !s.indices.is_empty()).collect();
            assert_eq!(parts.len(), models.len(), "seed {seed}");
            for (part, model) in parts.iter().zip(&models) {
                let m = &model.mesh;
                let indices = &whole.indices[part.indices.clone()];
                let base = indices.iter().min().copied().unwrap_or(0);
                assert_eq!(part.name, model.name, "seed {seed}");
                assert_eq!(indices.iter().map(|i| i - base).collect::<Vec<_>>(), m.indices, "seed {seed}");
                let count = m.positions.len() / 3;
                let range = base as usize..base as usize + count;
                let flat = |v: &[Vec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>();
                assert_eq!(flat(&whole.positions[range.clone()]), m.positions, "seed {seed}");
                if m.texcoords.len() == 2 * count {
                    let uvs = &whole.uvs.as_ref().expect("uvs")[range.clone()];
                    let flipped: Vec<Vec2> =
                        m.texcoords.chunks(2).map(|c| Vec2::new(c[0], 1.0 - c[1])).collect();
                    assert_eq!(uvs, flipped, "seed {seed}");
                }
                if m.normals.len() == 3 * count {
                    assert_eq!(
                        flat(&whole.normals.as_ref().expect("normals")[range.clone()]),
                        m.normals,
                        "seed {seed}"
                    );
                }
                if !m.vertex_color.is_empty() {
                    assert_eq!(
                        flat(&whole.colors.as_ref().expect("colors")[range]),
                        m.vertex_color,
                        "seed {seed}"
                    );
                }
                compared += 1;
            }
        }
        assert!(compared > 120, "only {compared} parts compared");
    }

    #[test]
    fn a_bad_line_is_found_by_every_number_of_chunks_as_check_obj_finds_it() {
        let spoilers = [
            "v 1 2",
            "f 1 2",
            "vt x 0",
            "f 0 1 2",
            "v 0 0 0 1 1 1",
            "f 1/1/1/1 1 1",
            "usemtl",
            "vn 1 1 1e39",
            "f 99999 1 1",
        ];
        for seed in 0..60 {
            let text = random_obj(seed);
            let lines: Vec<&str> = text.split_inclusive('\n').collect();
            let at = (seed as usize * 7) % lines.len();
            let spoiled: String = lines[..at]
                .iter()
                .copied()
                .chain(std::iter::once(&*format!("{}\n", spoilers[seed as usize % spoilers.len()])))
                .chain(lines[at..].iter().copied())
                .collect();
            let expected = check_obj(Path::new("random.obj"), &spoiled, &Budget::default()).map(|_| ());
            for pieces in [1, 2, 5, 40] {
                let got = load_in_pieces(&spoiled, pieces).map(|_| ());
                match (&expected, &got) {
                    (Err(e), Err(g)) => {
                        assert_eq!(e.to_string(), g.to_string(), "seed {seed}, {pieces} pieces")
                    }
                    // A valid text may still have no triangles: then both agree it parses.
                    (Ok(()), _) => assert!(got.is_ok() || got.unwrap_err().message.contains("no triangles")),
                    (Err(e), Ok(())) => panic!("seed {seed}, {pieces} pieces: read, but check_obj says {e}"),
                }
            }
        }
    }
}
