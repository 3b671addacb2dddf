//! glTF 2.0 loading (`.gltf` with external or base64 buffers, `.glb`): node transforms,
//! indexed or not, normals (computed where absent), base color and its texture, and
//! `KHR_lights_punctual` lights.
//!
//! # How glTF maps onto the lesson's model
//!
//! | glTF | ilumina |
//! |---|---|
//! | `pbrMetallicRoughness.baseColorFactor` (rgb) | `Kd`, and `Ka = Kd` (ambient light tints the base color) |
//! | `baseColorTexture` | the texture, multiplying the lit color |
//! | roughness `r`, metallic `m` | `Ks = 0.04 + 0.96·m` grey scaled by `(1 − r)`, `α = 2/max(r, 0.05)⁴ − 2` (the usual Blinn-Phong equivalent of a GGX lobe), clamped to `[1, 1e6]` |
//! | point light, intensity `I` (cd), color `c` | `PointLight` with `Ld = Ls = c·I`, `La = 0`, attenuation `(kc, kl, kq) = (1, 0, 1)`: inverse-square, with `kc = 1` keeping it finite at the light |
//! | spot light, `innerConeAngle`, `outerConeAngle` (rad) | `SpotLight` with `cutoff = outer`, `inner = max(inner, 0.01°)` in degrees (clamped to `cutoff`), exponent 0, attenuation as a point light |
//! | directional light, intensity `I` (lux) | `DirectionalLight` with `Ld = Ls = c·I`, direction the node's `−z` |
//! | light `range` | ignored (the lesson's attenuation has no cut-off; a warning says so) |
//!
//! Positions and directions of lights come from their node's world transform.
//!
//! # Reading a file written by an attacker
//!
//! Buffers and images are read by this loader, not by the gltf crate: a URI must be a
//! `data:` URI or a path inside the file's own folder ([`ModelFolder`]); every accessor read
//! is checked first (its type, its view and stride inside its buffer, a sparse accessor's
//! parts) and its memory counted in the [`Budget`] before it is read; the node hierarchy must
//! be the strict trees glTF requires (a node reached twice, through two parents or a cycle,
//! is an error naming it, so shared children cannot multiply the work); and image sizes are
//! counted before they are decoded.

use std::cell::Cell;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::khr_lights_punctual::Kind;
use gltf::mesh::Mode;
use lighting_math::{Attenuation, DirectionalLight, Light, PointLight, SpotLight};

use crate::input::{escape_control, read_input, Budget, ModelFolder};
use crate::{FileMaterial, Loaded, Mesh, MeshError, NormalOptions, SubMesh, Texture};
use lighting_math::{LightColors, SpotCone};

/// The memory parsing the JSON takes, per byte of it (a generous estimate of serde's tree).
const JSON_BYTES_PER_BYTE: u64 = 16;

fn gltf_error(path: &Path, error: gltf::Error) -> MeshError {
    match error {
        gltf::Error::Validation(list) => {
            let parts: Vec<String> = list.iter().map(|(p, e)| format!("{p}: {e}")).collect();
            MeshError::file(path, format!("invalid glTF: {}", parts.join("; ")))
        }
        gltf::Error::Deserialize(e) => MeshError::line(path, e.line(), format!("JSON error: {e}")),
        gltf::Error::Binary(e) => MeshError::file(path, format!("not a valid GLB: {e:?}")),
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

/// Checks what gltf 1.4 reads without checking (the fuzzer found both panicking): a GLB's
/// length field, and (gltf-json 1.4.1's validation) every primitive's `POSITION` accessor.
fn precheck(path: &Path, bytes: &[u8]) -> Result<(), MeshError> {
    // gltf 1.4's GLB reader subtracts the header's size from its length field unchecked (an
    // overflow the fuzzer found): a length shorter than the 12-byte header is refused first.
    if bytes.starts_with(b"glTF") {
        if let Some(length) = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])) {
            if length < 12 {
                return Err(MeshError::file(
                    path,
                    format!(
                        "not a valid GLB: its length field says {length} bytes, less than its 12-byte header"
                    ),
                ));
            }
        }
    }
    let Some(json) = json_of(bytes) else { return Ok(()) };
    // As lenient as gltf-json, which skips what it ignores without checking its UTF-8.
    let text = String::from_utf8_lossy(json);
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else { return Ok(()) };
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

thread_local! {
    /// Whether this thread is inside the gltf crate under `catch_unwind` (its panic is
    /// reported as an error, not printed).
    static CATCHING: Cell<bool> = const { Cell::new(false) };
}

/// Installs, once, a panic hook that stays silent for panics [`load_gltf_with`] catches and
/// passes every other panic to the hook before it.
fn silence_caught_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !CATCHING.with(Cell::get) {
                previous(info);
            }
        }));
    });
}

/// How many panics inside the gltf crate [`load_gltf_with`] has caught (and turned into
/// errors) in this process: the fuzzer counts each as a finding.
pub fn caught_panics() -> usize {
    CAUGHT.load(std::sync::atomic::Ordering::Relaxed)
}

static CAUGHT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Loads a `.gltf` or `.glb` file within the default budget.
pub fn load_gltf(path: &Path) -> Result<Loaded, MeshError> {
    load_gltf_with(path, &Budget::default())
}

/// Loads a `.gltf` or `.glb` file within `budget`: every mesh of the default scene (or of
/// all root nodes) with its node transform baked in, its materials and its punctual lights.
pub fn load_gltf_with(path: &Path, budget: &Budget) -> Result<Loaded, MeshError> {
    let started = std::time::Instant::now();
    let bytes = read_input(path, budget, "glTF file")?;
    let read = started.elapsed();
    let length = bytes.len() as u64;
    precheck(path, &bytes)?;
    let parsing = json_of(&bytes).map_or(0, |j| j.len() as u64).saturating_mul(JSON_BYTES_PER_BYTE);
    budget.reserve_for(path, parsing, "parsing its JSON")?;
    // Belt and braces: a panic inside the gltf crate on some other malformed input becomes an
    // error naming the file, and prints nothing (the fuzzer's regression files keep the known
    // ones checked).
    silence_caught_panics();
    CATCHING.with(|c| c.set(true));
    let result =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load_gltf_bytes(path, bytes, budget)));
    CATCHING.with(|c| c.set(false));
    budget.release(parsing);
    budget.release(length);
    let mut loaded = result.unwrap_or_else(|_| {
        CAUGHT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        Err(MeshError::file(path, "the glTF parser failed on this malformed file"))
    })?;
    loaded.times =
        crate::LoadTimes { read, parse: started.elapsed().saturating_sub(read), ..Default::default() };
    Ok(loaded)
}

/// A URI of the file, percent-decoded, resolved inside its folder (or a `data:` URI decoded)
/// and read within the budget.
fn read_uri(
    folder: &ModelFolder,
    element: &str,
    uri: &str,
    budget: &Budget,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<u8>, String> {
    if let Some(data) = uri.strip_prefix("data:") {
        let (header, payload) = data.split_once(',').ok_or("is a `data:` URI without a comma")?;
        if !header.ends_with(";base64") {
            return Err("is a `data:` URI that is not base64".into());
        }
        budget
            .reserve(payload.len() as u64 / 4 * 3 + 3, format!("{element}'s data"))
            .map_err(|e| e.to_string())?;
        return base64::decode(payload).map_err(|e| format!("is a `data:` URI with bad base64: {e}"));
    }
    let decoded = percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| "is not valid UTF-8 once percent-decoded".to_string())?;
    let (bytes, file) = folder
        .read(&decoded, budget, "referenced file")
        .map_err(|reason| format!("`{}` {reason}", escape_control(&decoded)))?;
    files.push(file);
    Ok(bytes)
}

/// Every buffer's bytes: the GLB's binary chunk, a `data:` URI, or a file in the folder, each
/// at least its `byteLength` long.
fn load_buffers(
    path: &Path,
    folder: &ModelFolder,
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    budget: &Budget,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<Vec<u8>>, MeshError> {
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let element = format!("buffers[{}]", buffer.index());
        let error = |message: String| MeshError::element(element.clone(), message).in_file(path);
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| error("the GLB has no binary chunk but this buffer needs it".into()))?,
            gltf::buffer::Source::Uri(uri) => {
                read_uri(folder, &element, uri, budget, files).map_err(|m| error(format!("uri {m}")))?
            }
        };
        if data.len() < buffer.length() {
            return Err(error(format!("its data is shorter than its byteLength ({})", buffer.length())));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// The encoded bytes of an image: a buffer view (inside its buffer) or a URI.
/// The images a material's base colour or emission texture samples: what the classic model
/// reads of a glTF material.
fn sampled_images(document: &gltf::Document) -> std::collections::BTreeSet<usize> {
    let image = |info: Option<gltf::texture::Info>| info.map(|i| i.texture().source().index());
    document
        .materials()
        .flat_map(|m| [image(m.pbr_metallic_roughness().base_color_texture()), image(m.emissive_texture())])
        .flatten()
        .collect()
}

/// Decodes each image of `sources` (`None`: not read), the work shared by up to one thread a
/// core; each result in its image's place.
fn decode_in_parallel(
    sources: &[Option<std::borrow::Cow<[u8]>>],
    budget: &Budget,
) -> Vec<Option<Result<Texture, String>>> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(sources.len().max(1));
    let mut out: Vec<Option<Result<Texture, String>>> = sources.iter().map(|_| None).collect();
    let decode = |bytes: &[u8]| Texture::decode(bytes, budget).map_err(|e| e.message);
    if threads <= 1 || sources.iter().flatten().count() <= 1 {
        for (slot, source) in out.iter_mut().zip(sources) {
            *slot = source.as_deref().map(decode);
        }
        return out;
    }
    let per_thread = sources.len().div_ceil(threads);
    std::thread::scope(|scope| {
        for (slots, chunk) in out.chunks_mut(per_thread).zip(sources.chunks(per_thread)) {
            scope.spawn(move || {
                for (slot, source) in slots.iter_mut().zip(chunk) {
                    *slot = source.as_deref().map(decode);
                }
            });
        }
    });
    out
}

fn image_bytes<'a>(
    folder: &ModelFolder,
    image: &gltf::Image,
    buffers: &'a [Vec<u8>],
    budget: &Budget,
    files: &mut Vec<PathBuf>,
) -> Result<std::borrow::Cow<'a, [u8]>, String> {
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let range = view_range(&view, buffers).ok_or("its bufferView lies outside its buffer")?;
            Ok(std::borrow::Cow::Borrowed(&buffers[view.buffer().index()][range]))
        }
        gltf::image::Source::Uri { uri, .. } => {
            let element = format!("images[{}]", image.index());
            read_uri(folder, &element, uri, budget, files)
                .map(std::borrow::Cow::Owned)
                .map_err(|m| format!("uri {m}"))
        }
    }
}

/// The byte range of a buffer view in its buffer, if it lies inside it.
fn view_range(view: &gltf::buffer::View, buffers: &[Vec<u8>]) -> Option<std::ops::Range<usize>> {
    let buffer = buffers.get(view.buffer().index())?;
    let end = view.offset().checked_add(view.length())?;
    (end <= buffer.len()).then_some(view.offset()..end)
}

/// What a semantic may hold (glTF 2.0 §3.7.2.1), for the accessor check.
#[derive(Clone, Copy)]
enum Expect {
    /// `VEC3` of `FLOAT`.
    FloatVec3,
    /// `VEC2` of `FLOAT`, normalized `UNSIGNED_BYTE` or `UNSIGNED_SHORT`.
    TexCoord,
    /// `VEC3` or `VEC4` of `FLOAT`, normalized `UNSIGNED_BYTE` or `UNSIGNED_SHORT`.
    Color,
    /// `SCALAR` of `UNSIGNED_BYTE`, `UNSIGNED_SHORT` or `UNSIGNED_INT`.
    Index,
}

/// Checks an accessor before the gltf crate reads it (its reader assumes all of this and
/// panics or overflows otherwise) and counts what reading it will allocate: `out_bytes` per
/// element of the converted output.
fn check_accessor(
    accessor: &gltf::Accessor,
    name: &str,
    expect: Expect,
    out_bytes: u64,
    buffers: &[Vec<u8>],
    budget: &Budget,
) -> Result<(), String> {
    let what = format!("accessors[{}] ({name})", accessor.index());
    let (kind, dimensions) = (accessor.data_type(), accessor.dimensions());
    let normalized_small = matches!(kind, DataType::U8 | DataType::U16) && accessor.normalized();
    let type_ok = match expect {
        Expect::FloatVec3 => kind == DataType::F32 && dimensions == Dimensions::Vec3,
        Expect::TexCoord => (kind == DataType::F32 || normalized_small) && dimensions == Dimensions::Vec2,
        Expect::Color => {
            (kind == DataType::F32 || normalized_small)
                && matches!(dimensions, Dimensions::Vec3 | Dimensions::Vec4)
        }
        Expect::Index => {
            matches!(kind, DataType::U8 | DataType::U16 | DataType::U32) && dimensions == Dimensions::Scalar
        }
    };
    if !type_ok {
        return Err(format!("{what} has components {kind:?} × {dimensions:?}, which {name} cannot be"));
    }
    let count = accessor.count();
    if count == 0 {
        return Err(format!("{what} has count 0"));
    }
    let size = accessor.size();
    let fits = |view: &gltf::buffer::View, offset: usize, count: usize, size: usize, label: &str| {
        let range = view_range(view, buffers)
            .ok_or_else(|| format!("{what}: the bufferView of its {label} lies outside its buffer"))?;
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!(
                "{what}: byteStride {stride} is less than its {label}'s element size {size}"
            ));
        }
        let end = stride
            .checked_mul(count - 1)
            .and_then(|s| s.checked_add(offset))
            .and_then(|s| s.checked_add(size))
            .filter(|&end| end <= range.len());
        match end {
            Some(_) => Ok(()),
            None => Err(format!("{what}: its {label} lies outside its bufferView")),
        }
    };
    if let Some(view) = accessor.view() {
        fits(&view, accessor.offset(), count, size, "elements")?;
    } else if accessor.sparse().is_none() {
        return Err(format!("{what} has neither a bufferView nor sparse values"));
    }
    if let Some(sparse) = accessor.sparse() {
        let n = sparse.count();
        if n == 0 || n > count {
            return Err(format!("{what}: its sparse count {n} is not in 1..={count}"));
        }
        let indices = sparse.indices();
        fits(&indices.view(), indices.offset(), n, indices.index_type().size(), "sparse indices")?;
        let values = sparse.values();
        fits(&values.view(), values.offset(), n, size, "sparse values")?;
    }
    // The memory reading it takes (the values read, and the mesh they go into), before
    // anything is read: a sparse accessor without a view is `count` elements all the same.
    budget
        .reserve(out_bytes.saturating_mul(count as u64).saturating_mul(2), format!("reading {what}"))
        .map_err(|e| e.to_string())
}

fn load_gltf_bytes(path: &Path, bytes: Vec<u8>, budget: &Budget) -> Result<Loaded, MeshError> {
    let gltf::Gltf { document, blob } = gltf::Gltf::from_slice(&bytes).map_err(|e| gltf_error(path, e))?;
    drop(bytes);
    // glTF 2.x only: a major version this loader does not know may mean anything.
    let version = &document.as_json().asset.version;
    let major = version.split('.').next().and_then(|m| m.parse::<u32>().ok());
    if major != Some(2) {
        return Err(MeshError::element(
            "asset.version",
            format!(
                "`{}` is not a glTF 2.x version (this loader reads glTF 2.0)",
                crate::input::shown(version)
            ),
        )
        .in_file(path));
    }
    let folder = ModelFolder::of(path);
    let document = &document;
    let mut files = vec![path.to_path_buf()];
    let buffers = load_buffers(path, &folder, document, blob, budget, &mut files)?;
    let mut warnings = Vec::new();

    // Images: only those the classic model samples (a material's base colour and emission;
    // not its normal, metal-roughness or occlusion maps), read in order, then decoded in
    // parallel. An unreadable one is a warning (the material renders untextured).
    let used = sampled_images(document);
    let mut sources: Vec<Option<std::borrow::Cow<[u8]>>> = Vec::new();
    for image in document.images() {
        if !used.contains(&image.index()) {
            sources.push(None);
            continue;
        }
        // gltf's `Image::source` unwraps these: an image with a bufferView must give its
        // mimeType, one without must give a uri.
        let json = &document.as_json().images[image.index()];
        let missing = match (&json.buffer_view, &json.mime_type, &json.uri) {
            (Some(_), None, _) => Some("has a bufferView but no mimeType"),
            (None, _, None) => Some("has neither a uri nor a bufferView"),
            _ => None,
        };
        if let Some(problem) = missing {
            warnings.push(format!(
                "{}: images[{}]: {problem}; rendering untextured",
                path.display(),
                image.index()
            ));
            sources.push(None);
            continue;
        }
        match image_bytes(&folder, &image, &buffers, budget, &mut files) {
            Ok(bytes) => sources.push(Some(bytes)),
            Err(e) => {
                warnings.push(format!(
                    "{}: images[{}]: {}; rendering untextured",
                    path.display(),
                    image.index(),
                    escape_control(&e)
                ));
                sources.push(None);
            }
        }
    }
    let decoded = decode_in_parallel(&sources, budget);
    let mut textures: Vec<Option<Texture>> = Vec::with_capacity(decoded.len());
    for (index, result) in decoded.into_iter().enumerate() {
        textures.push(match result {
            Some(Ok(texture)) => Some(texture),
            Some(Err(e)) => {
                warnings.push(format!(
                    "{}: images[{}]: {}; rendering untextured",
                    path.display(),
                    index,
                    escape_control(&e)
                ));
                None
            }
            None => None,
        });
    }

    let mut loaded = Loaded { mesh: Mesh::default(), lights: Vec::new(), warnings, ..Loaded::default() };
    // Material slots: glTF materials by index, plus one for the default material.
    let mut material_slot: std::collections::HashMap<Option<usize>, usize> = Default::default();

    let roots: Vec<gltf::Node> = match document.default_scene().or_else(|| document.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => document.nodes().collect(),
    };
    let mut stack: Vec<(gltf::Node, Mat4, usize)> =
        roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    // glTF's hierarchy is a disjoint union of strict trees: each node is reached once.
    let mut visited = vec![false; document.nodes().len()];
    while let Some((node, parent, depth)) = stack.pop() {
        let node_element = || format!("nodes[{}]", node.index());
        if depth > 64 {
            return Err(MeshError::element(node_element(), "node hierarchy deeper than 64").in_file(path));
        }
        match visited.get_mut(node.index()) {
            Some(seen) if !*seen => *seen = true,
            _ => {
                return Err(MeshError::element(
                    node_element(),
                    "is reached twice (a child of two nodes, a root that is also a child, or a cycle): glTF nodes form trees",
                )
                .in_file(path))
            }
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if !world.is_finite() {
            return Err(MeshError::element(
                node_element(),
                "its transform (matrix, or translation, rotation and scale), with its parents', is not finite",
            )
            .in_file(path));
        }
        if let Some(light) = node.light() {
            loaded.lights.push(convert_light(&light, world, &mut loaded.warnings).map_err(|e| {
                MeshError::element(format!("KHR_lights_punctual.lights[{}]", light.index()), e.to_string())
                    .in_file(path)
            })?);
        }
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let element = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
                let Some(mut part) =
                    read_primitive(&primitive, &buffers, &element, budget, &mut loaded.warnings)
                        .map_err(|e| e.in_file(path))?
                else {
                    continue;
                };
                part.transform(world);
                if !part.positions.iter().all(|p| p.is_finite()) {
                    return Err(MeshError::element(
                        node_element(),
                        format!("its transform takes {element}'s vertices beyond the range of 32-bit floats"),
                    )
                    .in_file(path));
                }
                // Each instance of a primitive is a part the renderers keep.
                budget.reserve_for(
                    path,
                    crate::input::OBJ_BYTES_PER_PART,
                    format!("{element} in {}", node_element()),
                )?;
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
                let base_vertex = loaded.mesh.positions.len() as u32;
                loaded.mesh.append_vertices(&part);
                loaded.mesh.indices.extend(part.indices.iter().map(|i| i + base_vertex));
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
    loaded.files = files;
    Ok(loaded)
}

fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    element: &str,
    budget: &Budget,
    warnings: &mut Vec<String>,
) -> Result<Option<Mesh>, MeshError> {
    let error = |what: String| MeshError::element(element, what);
    let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
        return Err(error("has no POSITION attribute".into()));
    };
    // Every accessor this primitive reads, checked (and counted) before any is read.
    check_accessor(&position_accessor, "POSITION", Expect::FloatVec3, 12, buffers, budget).map_err(error)?;
    let n = position_accessor.count();
    let attributes = [
        (gltf::Semantic::Normals, "NORMAL", Expect::FloatVec3, 12),
        (gltf::Semantic::TexCoords(0), "TEXCOORD_0", Expect::TexCoord, 8),
        (gltf::Semantic::Colors(0), "COLOR_0", Expect::Color, 12),
    ];
    for (semantic, name, expect, bytes) in &attributes {
        if let Some(accessor) = primitive.get(semantic) {
            check_accessor(&accessor, name, *expect, *bytes, buffers, budget).map_err(error)?;
            if accessor.count() != n {
                return Err(error(format!(
                    "accessors[{}] ({name}) has {} entries for {n} positions",
                    accessor.index(),
                    accessor.count()
                )));
            }
        }
    }
    let corners = match primitive.indices() {
        Some(accessor) => {
            check_accessor(&accessor, "indices", Expect::Index, 4, buffers, budget).map_err(error)?;
            accessor.count()
        }
        None => {
            budget.reserve(n as u64 * 4, format!("{element}'s indices")).map_err(|e| error(e.to_string()))?;
            n
        }
    };
    // Rendering its triangles (at most one per corner, for a strip or a fan).
    let triangles = corners as u64;
    budget
        .reserve(triangles.saturating_mul(budget.triangle_cost()), format!("rendering {element}'s triangles"))
        .map_err(|e| error(e.to_string()))?;
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d[..]));
    let unreadable = |name: &str, index: usize| error(format!("accessors[{index}] ({name}) cannot be read"));
    let positions: Vec<Vec3> = reader
        .read_positions()
        .ok_or_else(|| unreadable("POSITION", position_accessor.index()))?
        .map(Vec3::from_array)
        .collect();
    if positions.len() != n {
        return Err(error(format!(
            "accessors[{}] (POSITION) is shorter than its count",
            position_accessor.index()
        )));
    }
    let normals: Option<Vec<Vec3>> = reader.read_normals().map(|it| it.map(Vec3::from_array).collect());
    let uvs: Option<Vec<Vec2>> =
        reader.read_tex_coords(0).map(|t| t.into_f32().map(Vec2::from_array).collect());
    let colors: Option<Vec<Vec3>> =
        reader.read_colors(0).map(|c| c.into_rgb_f32().map(Vec3::from_array).collect());
    for (semantic, name, read) in [
        (gltf::Semantic::Normals, "NORMAL", normals.as_ref().map(Vec::len)),
        (gltf::Semantic::TexCoords(0), "TEXCOORD_0", uvs.as_ref().map(Vec::len)),
        (gltf::Semantic::Colors(0), "COLOR_0", colors.as_ref().map(Vec::len)),
    ] {
        if let Some(accessor) = primitive.get(&semantic) {
            if read != Some(n) {
                return Err(unreadable(name, accessor.index()));
            }
        }
    }
    let sequence: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None if primitive.indices().is_some() => return Err(error("its indices cannot be read".into())),
        None => (0..n as u32).collect(),
    };
    if let Some(accessor) = primitive.indices() {
        if sequence.len() != accessor.count() {
            return Err(error(format!(
                "accessors[{}] (indices) is shorter than its count",
                accessor.index()
            )));
        }
    }
    if let Some(bad) = sequence.iter().position(|&i| i as usize >= n) {
        return Err(error(format!("index {bad} refers to vertex {} of {n}", sequence[bad])));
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

fn convert_material(material: &gltf::Material, textures: &[Option<Texture>]) -> FileMaterial {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let kd = Vec3::new(r, g, b).max(Vec3::ZERO);
    let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let ks = Vec3::splat((0.04 + 0.96 * metallic) * (1.0 - roughness));
    let shininess = (2.0 / roughness.max(0.05).powi(4) - 2.0).clamp(1.0, 1e6);
    let texture_of = |info: Option<gltf::texture::Info>| {
        info.and_then(|info| textures.get(info.texture().source().index()).cloned().flatten())
    };
    // E = emissiveFactor × KHR_materials_emissive_strength (× emissiveTexture, per pixel),
    // kept finite and non-negative (a factor past f32 is the largest finite one).
    let strength = material.emissive_strength().unwrap_or(1.0);
    let emission =
        (Vec3::from_array(material.emissive_factor()) * strength).max(Vec3::ZERO).min(Vec3::splat(f32::MAX));
    FileMaterial {
        name: material.name().unwrap_or("default").to_string(),
        material: lighting_math::Material {
            ka: kd,
            kd,
            ks,
            shininess,
            emission,
            two_sided: material.double_sided(),
        },
        texture: texture_of(pbr.base_color_texture()),
        emission_texture: texture_of(material.emissive_texture()),
    }
}

fn convert_light(
    light: &gltf::khr_lights_punctual::Light,
    world: Mat4,
    warnings: &mut Vec<String>,
) -> Result<Light, lighting_math::ParameterError> {
    let color = Vec3::from_array(light.color()) * light.intensity();
    if light.range().is_some() {
        warnings.push(format!("light {}: `range` is ignored", light.index()));
    }
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z);
    let inverse_square = Attenuation::new(1.0, 0.0, 1.0)?;
    Ok(match light.kind() {
        Kind::Point => {
            PointLight::new(position, LightColors { la: Vec3::ZERO, ld: color, ls: color }, inverse_square)?
                .into()
        }
        Kind::Directional => {
            DirectionalLight::new(direction, LightColors { la: Vec3::ZERO, ld: color, ls: color })?.into()
        }
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            // glTF's domain (0 ≤ inner < outer ≤ π/2), as the scene file's `cutoff` and
            // `inner`: a cone outside it is refused, not bent into it.
            let outer_ok = outer_cone_angle > 0.0 && outer_cone_angle <= std::f32::consts::FRAC_PI_2 + 1e-6;
            if !outer_ok {
                return Err(lighting_math::ParameterError::new(
                    lighting_math::Parameter::Cutoff,
                    "(glTF spot.outerConeAngle) must lie in (0, π/2] radians",
                ));
            }
            if !(0.0..=outer_cone_angle).contains(&inner_cone_angle) {
                return Err(lighting_math::ParameterError::new(
                    lighting_math::Parameter::Inner,
                    "(glTF spot.innerConeAngle) must lie in [0, outerConeAngle] radians",
                ));
            }
            let cutoff = outer_cone_angle.to_degrees().clamp(0.01, 90.0);
            let inner = inner_cone_angle.to_degrees().clamp(0.01, cutoff);
            SpotLight::new(
                position,
                direction,
                LightColors { la: Vec3::ZERO, ld: color, ls: color },
                inverse_square,
                SpotCone::from_degrees(cutoff, inner, 0.0)?,
            )?
            .into()
        }
    })
}
