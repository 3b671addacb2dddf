//! Loading: TOML → [`SceneFile`] → validated [`Scene`], every SPEC §3 rule checked with an
//! error naming the file and key path.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};
use lighting_math::{
    AmbientLight, Attenuation, DirectionalLight, Light, Material, PointLight, SpecularModel, SpotLight,
};
use mesh::{Budget, Mesh, NormalOptions, Texture, Weighting};

use crate::file::{CameraFile, LightFile, MaterialFile, ObjectFile, OutputFile, ScaleFile, SceneFile};
use crate::{
    Camera, Cull, ErrorKind, FlatSource, Object, Output, Part, Scene, SceneError, Shading, TextureFilter,
};

/// The default memory budget for one render: 2 GiB.
pub const DEFAULT_MEMORY_BUDGET: u64 = mesh::DEFAULT_MEMORY_BUDGET;

/// The largest width or height accepted, whatever the budget.
pub const MAX_DIMENSION: u32 = 32_768;

/// The memory parsing a scene file takes, per byte of its text (serde's TOML tree and the
/// tables it is read into: a 50 MB file of lights peaks at 37 times its size).
pub const TOML_BYTES_PER_BYTE: u64 = 40;

/// The memory a render of `width × height` at `samples` per pixel needs, in bytes: the
/// float colour buffer, depth and triangle ids at the sample resolution, and the output.
pub fn framebuffer_bytes(width: u32, height: u32, samples: u32) -> u64 {
    let pixels = width as u64 * height as u64;
    pixels * samples as u64 * (12 + 4 + 4) + pixels * 12
}

/// The most memory one triangle takes to render, in bytes: the CPU renderer's set-up
/// triangle (336 bytes) twice (its per-chunk list and the frame's), its vertices' transformed
/// positions and normals, and its bins.
pub const TRIANGLE_BYTES: u64 = 750;

/// The memory triangles need while rendering, in bytes ([`TRIANGLE_BYTES`] each).
pub fn triangle_bytes(triangles: u64) -> u64 {
    triangles.saturating_mul(TRIANGLE_BYTES)
}

/// Why a render of some size cannot be made within the memory budget.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SizeError {
    /// A side of 0 pixels.
    NoPixels {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// A side larger than [`MAX_DIMENSION`].
    TooLarge {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The bytes it would need.
        needed: u64,
        /// The budget.
        budget: u64,
    },
    /// More memory than the budget.
    OverBudget {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// Samples per pixel.
        samples: u32,
        /// Triangles in the scene.
        triangles: u64,
        /// The bytes it would need.
        needed: u64,
        /// The budget.
        budget: u64,
    },
}

impl std::fmt::Display for SizeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SizeError::NoPixels { width, height } => write!(f, "size {width}x{height} has no pixels"),
            SizeError::TooLarge { width, height, needed, budget } => write!(
                f,
                "size {width}x{height} exceeds the largest side of {MAX_DIMENSION} pixels (it would need about {} MiB of memory; the budget is {} MiB)",
                needed >> 20,
                budget >> 20
            ),
            SizeError::OverBudget { width, height, samples, triangles, needed, budget } => write!(
                f,
                "a {width}x{height} render at {samples} sample(s) with {triangles} triangles needs about {} MiB, over the memory budget of {} MiB",
                needed >> 20,
                budget >> 20
            ),
        }
    }
}

impl std::error::Error for SizeError {}

/// Checks a render of this size, with `triangles` and `other` bytes (textures) besides,
/// against a memory budget.
pub fn check_budget(
    width: u32,
    height: u32,
    samples: u32,
    triangles: u64,
    budget: u64,
) -> Result<(), SizeError> {
    if width == 0 || height == 0 {
        return Err(SizeError::NoPixels { width, height });
    }
    let needed = framebuffer_bytes(width, height, samples).saturating_add(triangle_bytes(triangles));
    if width > MAX_DIMENSION || height > MAX_DIMENSION {
        return Err(SizeError::TooLarge { width, height, needed, budget });
    }
    if needed > budget {
        return Err(SizeError::OverBudget { width, height, samples, triangles, needed, budget });
    }
    Ok(())
}

/// How a scene is loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// The most memory loading and rendering the scene may take, in bytes: a running total
    /// ([`mesh::Budget`]) of the file's text while it is parsed, the framebuffer at the
    /// sample resolution, depth and triangle ids, every mesh and texture as it is read, and
    /// [`TRIANGLE_BYTES`] per triangle to render. What would exceed it is refused, with the
    /// estimate in the message, before it is allocated.
    pub memory_budget: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { memory_budget: DEFAULT_MEMORY_BUDGET }
    }
}

struct Context<'a> {
    file: &'a Path,
    directory: PathBuf,
    budget: Budget,
    /// Every file read so far.
    inputs: std::cell::RefCell<Vec<PathBuf>>,
}

impl Context<'_> {
    fn error(&self, key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::at(self.file, key, message)
    }

    /// Numbers narrowed to f32: NaN, infinities and values beyond f32's range are errors
    /// that say which.
    fn finite<const N: usize>(&self, key: &str, value: [f64; N]) -> Result<[f32; N], SceneError> {
        let mut out = [0.0f32; N];
        for (o, &x) in out.iter_mut().zip(&value) {
            if x.is_nan() {
                return Err(self.error(key, "must be finite (got NaN)"));
            }
            if x.is_infinite() {
                return Err(self.error(key, "must be finite (got infinity)"));
            }
            if x.abs() > f32::MAX as f64 {
                return Err(self.error(key, format!("{x:e} is beyond the range of a 32-bit float (±3.4e38)")));
            }
            *o = x as f32;
        }
        Ok(out)
    }

    fn vector(&self, key: &str, value: Option<[f64; 3]>, default: Vec3) -> Result<Vec3, SceneError> {
        value.map(|v| self.finite(key, v).map(Vec3::from_array)).unwrap_or(Ok(default))
    }

    fn colour(&self, key: &str, value: Option<[f64; 3]>, default: Vec3) -> Result<Vec3, SceneError> {
        let c = self.vector(key, value, default)?;
        if c.min_element() < 0.0 {
            return Err(self.error(key, "a colour must not be negative"));
        }
        Ok(c)
    }

    fn scalar(&self, key: &str, value: Option<f64>, default: f32) -> Result<f32, SceneError> {
        match value {
            Some(v) => self.finite(key, [v]).map(|[x]| x),
            None => Ok(default),
        }
    }

    fn resolve(&self, relative: &str) -> PathBuf {
        self.directory.join(relative)
    }

    /// Counts `bytes` for `what` at `key`, or refuses them (bad input: over the budget).
    fn reserve(&self, key: &str, bytes: u64, what: impl std::fmt::Display) -> Result<(), SceneError> {
        self.budget.reserve(bytes, what).map_err(|e| self.error(key, e.to_string()))
    }
}

/// Parses a scene from TOML text; `file` names it in errors and anchors relative paths.
pub fn parse_scene(text: &str, file: &Path) -> Result<Scene, SceneError> {
    parse_scene_with(text, file, &LoadOptions::default())
}

/// [`parse_scene`] with options (the memory budget).
pub fn parse_scene_with(text: &str, file: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    parse_within(text, file, budget_of(options))
}

/// The budget a load draws from: the options' limit, with each triangle's rendering counted
/// as the loaders read it.
fn budget_of(options: &LoadOptions) -> Budget {
    Budget::new(options.memory_budget).with_triangle_cost(TRIANGLE_BYTES)
}

fn parse_within(text: &str, file: &Path, budget: Budget) -> Result<Scene, SceneError> {
    let parsing = (text.len() as u64).saturating_mul(TOML_BYTES_PER_BYTE);
    budget.reserve(parsing, "parsing the scene file").map_err(|e| SceneError {
        file: file.to_path_buf(),
        key: None,
        position: None,
        message: e.to_string(),
        kind: ErrorKind::BadInput,
    })?;
    let raw: Result<SceneFile, _> = toml::from_str(text);
    budget.release(parsing);
    let raw = raw.map_err(|e| {
        let position = e.span().map(|span| line_column(text, span.start));
        let message = e.message().to_string();
        // serde's messages name the key for unknown fields and wrong types; give the path too.
        let key = e.span().and_then(|span| key_path_at(text, span.start));
        SceneError { file: file.to_path_buf(), key, position, message, kind: ErrorKind::BadInput }
    })?;
    let directory = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let context = Context { file, directory, budget, inputs: Default::default() };
    let mut scene = resolve_scene(&context, raw)?;
    scene.inputs.extend(context.inputs.into_inner());
    Ok(scene)
}

/// Loads a scene file (and the meshes and textures it names, relative to it).
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, &LoadOptions::default())
}

/// [`load_scene`] with options (the memory budget). The scene file must be a regular file
/// (not a FIFO or a device), read no further than the budget allows.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    let budget = budget_of(options);
    let bytes = mesh::input::read_input(path, &budget, "scene file").map_err(|e| SceneError {
        file: path.to_path_buf(),
        key: None,
        position: None,
        message: e.message,
        kind: ErrorKind::BadInput,
    })?;
    let length = bytes.len() as u64;
    let text = String::from_utf8(bytes).map_err(|e| SceneError {
        file: path.to_path_buf(),
        key: None,
        position: None,
        message: format!(
            "the scene file is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
        kind: ErrorKind::BadInput,
    })?;
    let result = parse_within(&text, path, budget);
    drop(text);
    let mut scene = result?;
    let _ = length;
    scene.source = Some(path.to_path_buf());
    scene.inputs.insert(0, path.to_path_buf());
    Ok(scene)
}

/// 1-based line and column of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The table path in force at a byte offset (`[[lights]]` → `lights[k]`), plus the key on
/// that line, for syntax-level errors.
fn key_path_at(text: &str, offset: usize) -> Option<String> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut key = None;
    let mut position = 0;
    for line in text.split_inclusive('\n') {
        let start = position;
        position += line.len();
        let trimmed = line.trim();
        if start > offset {
            break;
        }
        if let Some(name) = trimmed.strip_prefix("[[").and_then(|t| t.split("]]").next()) {
            let name = name.trim().to_string();
            let k = counts.entry(name.clone()).or_insert(0);
            // A nested array of tables indexes its parent's last element.
            table = format!("{}[{}]", name.replace('.', "[last]."), *k);
            *k += 1;
            key = None;
        } else if let Some(name) = trimmed.strip_prefix('[').and_then(|t| t.split(']').next()) {
            let name = name.trim();
            table = match name.rsplit_once('.') {
                Some((parent, child)) => match counts.get(parent) {
                    Some(k) => format!("{parent}[{}].{child}", k - 1),
                    None => name.to_string(),
                },
                None => name.to_string(),
            };
            key = None;
        } else if let Some((k, _)) = trimmed.split_once('=') {
            if position > offset {
                key = Some(k.trim().to_string());
            }
        }
    }
    match (table.is_empty(), key) {
        (true, None) => None,
        (true, Some(k)) => Some(k),
        (false, None) => Some(table),
        (false, Some(k)) => Some(format!("{table}.{k}")),
    }
}

fn resolve_scene(context: &Context, raw: SceneFile) -> Result<Scene, SceneError> {
    let mut scene = Scene { source: Some(context.file.to_path_buf()), ..Scene::default() };
    if let Some(s) = raw.shading {
        scene.shading = Shading::parse(&s).ok_or_else(|| {
            context.error("shading", format!("`{s}` is not one of \"flat\", \"gouraud\", \"phong\""))
        })?;
    }
    if let Some(s) = raw.specular {
        scene.specular = match s.as_str() {
            "phong" => SpecularModel::Phong,
            "blinn-phong" => SpecularModel::BlinnPhong,
            _ => {
                return Err(
                    context.error("specular", format!("`{s}` is not one of \"phong\", \"blinn-phong\""))
                )
            }
        };
    }
    if let Some(s) = raw.flat_source {
        scene.flat_source = match s.as_str() {
            "centroid" => FlatSource::Centroid,
            "provoking" => FlatSource::Provoking,
            _ => {
                return Err(
                    context.error("flat_source", format!("`{s}` is not one of \"centroid\", \"provoking\""))
                )
            }
        };
    }
    if let Some(s) = raw.cull {
        scene.cull = match s.as_str() {
            "none" => Cull::None,
            "back" => Cull::Back,
            _ => return Err(context.error("cull", format!("`{s}` is not one of \"none\", \"back\""))),
        };
    }
    if let Some(s) = raw.texture_filter {
        scene.texture_filter = match s.as_str() {
            "bilinear" => TextureFilter::Bilinear,
            "trilinear" => TextureFilter::Trilinear,
            _ => {
                return Err(context
                    .error("texture_filter", format!("`{s}` is not one of \"bilinear\", \"trilinear\"")))
            }
        };
    }
    scene.wireframe = raw.wireframe.unwrap_or(false);
    if let Some(length) = raw.axes {
        let length = context.scalar("axes", Some(length), 0.0)?;
        if !(length > 0.0) {
            return Err(context.error("axes", "the axes' length must be finite and greater than 0"));
        }
        scene.lines = crate::axes(length);
    }
    scene.output = resolve_output(context, raw.output.unwrap_or_default())?;
    // The framebuffer first: refuse an absurd size before loading any mesh.
    let (o, limit) = (&scene.output, context.budget.limit());
    check_budget(o.width, o.height, o.samples, 0, limit)
        .map_err(|e| context.error("output", e.to_string()))?;
    context.reserve("output", framebuffer_bytes(o.width, o.height, o.samples), "the framebuffer")?;
    scene.camera = resolve_camera(context, raw.camera.unwrap_or_default())?;
    for (i, light) in raw.lights.iter().enumerate() {
        scene.lights.push(resolve_light(context, &format!("lights[{i}]"), light)?);
    }
    for (i, object) in raw.objects.iter().enumerate() {
        let key = format!("objects[{i}]");
        let (object, lights, warnings) = resolve_object(context, &key, object)?;
        scene.objects.push(object);
        scene.lights.extend(lights);
        scene.warnings.extend(warnings);
    }
    Ok(scene)
}

fn resolve_output(context: &Context, raw: OutputFile) -> Result<Output, SceneError> {
    let defaults = Output::default();
    let width = raw.width.unwrap_or(defaults.width);
    let height = raw.height.unwrap_or(defaults.height);
    if width == 0 {
        return Err(context.error("output.width", "must be at least 1"));
    }
    if height == 0 {
        return Err(context.error("output.height", "must be at least 1"));
    }
    let samples = raw.samples.unwrap_or(1);
    if samples != 1 && samples != 4 {
        return Err(context.error("output.samples", format!("must be 1 or 4, got {samples}")));
    }
    Ok(Output {
        width,
        height,
        background: context.colour("output.background", raw.background, defaults.background)?,
        srgb: raw.srgb.unwrap_or(false),
        samples,
    })
}

fn resolve_camera(context: &Context, raw: CameraFile) -> Result<Camera, SceneError> {
    let d = Camera::default();
    let camera = Camera {
        eye: context.vector("camera.eye", raw.eye, d.eye)?,
        target: context.vector("camera.target", raw.target, d.target)?,
        up: context.vector("camera.up", raw.up, d.up)?,
        fov_y_degrees: context.scalar("camera.fov_y", raw.fov_y, d.fov_y_degrees)?,
        near: context.scalar("camera.near", raw.near, d.near)?,
        far: context.scalar("camera.far", raw.far, d.far)?,
    };
    if !(camera.fov_y_degrees > 0.0 && camera.fov_y_degrees < 180.0) {
        return Err(context.error("camera.fov_y", "must be in (0°, 180°)"));
    }
    if !(camera.near > 0.0) {
        return Err(context.error("camera.near", "must be greater than 0"));
    }
    if !(camera.far > camera.near) {
        return Err(context.error("camera.far", "must be greater than near"));
    }
    let forward = camera.target - camera.eye;
    if lighting_math::normalize(forward).is_none() {
        return Err(context.error("camera.target", "must differ from the eye"));
    }
    if lighting_math::normalize(forward.cross(camera.up)).is_none() {
        return Err(context.error("camera.up", "must not be zero or parallel to the view direction"));
    }
    Ok(camera)
}

fn resolve_light(context: &Context, key: &str, raw: &LightFile) -> Result<Light, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let kind = raw.kind.as_str();
    // Which keys each type accepts; the others are errors (a misspelt or misplaced key must
    // not be silently ignored).
    let allowed: &[&str] = match kind {
        "ambient" => &["color"],
        "point" => &["position", "ambient", "diffuse", "specular", "attenuation"],
        "directional" => &["direction", "ambient", "diffuse", "specular"],
        "spot" => &[
            "position",
            "direction",
            "ambient",
            "diffuse",
            "specular",
            "attenuation",
            "cutoff",
            "inner",
            "exponent",
        ],
        other => {
            return Err(context.error(
                k("type"),
                format!("`{other}` is not one of \"ambient\", \"point\", \"directional\", \"spot\""),
            ))
        }
    };
    let present = [
        ("color", raw.color.is_some()),
        ("position", raw.position.is_some()),
        ("direction", raw.direction.is_some()),
        ("ambient", raw.ambient.is_some()),
        ("diffuse", raw.diffuse.is_some()),
        ("specular", raw.specular.is_some()),
        ("attenuation", raw.attenuation.is_some()),
        ("cutoff", raw.cutoff.is_some()),
        ("inner", raw.inner.is_some()),
        ("exponent", raw.exponent.is_some()),
    ];
    for (name, is_present) in present {
        if is_present && !allowed.contains(&name) {
            return Err(context.error(k(name), format!("is not a key of a {kind} light")));
        }
    }
    let require = |name: &str, value: Option<[f64; 3]>| {
        value.ok_or_else(|| context.error(k(name), format!("is required for a {kind} light")))
    };
    // Map lighting-math's parameter names back to the scene's keys.
    let key_of = |parameter: &str| match parameter {
        "la" if kind == "ambient" => k("color"),
        "la" => k("ambient"),
        "ld" => k("diffuse"),
        "ls" => k("specular"),
        other => k(other),
    };
    let fail = |e: lighting_math::ParameterError| context.error(key_of(e.parameter), e.problem);
    let la = context.colour(&k("ambient"), raw.ambient, Vec3::ZERO)?;
    let ld = context.colour(&k("diffuse"), raw.diffuse, Vec3::ONE)?;
    let ls = context.colour(&k("specular"), raw.specular, Vec3::ONE)?;
    let attenuation = || -> Result<Attenuation, SceneError> {
        let [kc, kl, kq] = context.finite(&k("attenuation"), raw.attenuation.unwrap_or([1.0, 0.0, 0.0]))?;
        Attenuation::new(kc, kl, kq).map_err(fail)
    };
    Ok(match kind {
        "ambient" => {
            AmbientLight::new(context.colour(&k("color"), raw.color, Vec3::ONE)?).map_err(fail)?.into()
        }
        "point" => {
            let position =
                Vec3::from_array(context.finite(&k("position"), require("position", raw.position)?)?);
            PointLight::new(position, la, ld, ls, attenuation()?).map_err(fail)?.into()
        }
        "directional" => {
            let direction =
                Vec3::from_array(context.finite(&k("direction"), require("direction", raw.direction)?)?);
            DirectionalLight::new(direction, la, ld, ls).map_err(fail)?.into()
        }
        _ => {
            let position =
                Vec3::from_array(context.finite(&k("position"), require("position", raw.position)?)?);
            let direction =
                Vec3::from_array(context.finite(&k("direction"), require("direction", raw.direction)?)?);
            let cutoff =
                raw.cutoff.ok_or_else(|| context.error(k("cutoff"), "is required for a spot light"))?;
            let cutoff = context.scalar(&k("cutoff"), Some(cutoff), 0.0)?;
            let inner = context.scalar(&k("inner"), raw.inner, cutoff)?;
            let exponent = context.scalar(&k("exponent"), raw.exponent, 0.0)?;
            SpotLight::new(position, direction, la, ld, ls, attenuation()?, cutoff, inner, exponent)
                .map_err(fail)?
                .into()
        }
    })
}

/// The primitive a mesh name denotes, with its parameters checked.
fn primitive(context: &Context, key: &str, raw: &ObjectFile) -> Result<Option<Mesh>, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let parameters: [(&str, bool); 6] = [
        ("segments", raw.segments.is_some()),
        ("rings", raw.rings.is_some()),
        ("subdivisions", raw.subdivisions.is_some()),
        ("major_radius", raw.major_radius.is_some()),
        ("minor_radius", raw.minor_radius.is_some()),
        ("sides", raw.sides.is_some()),
    ];
    let allowed: &[&str] = match raw.mesh.as_str() {
        "cube" | "rainbow-cube" | "dice" | "lesson-cube" | "lesson-rainbow-cube" | "lesson-dice" => &[],
        "sphere" => &["segments", "rings"],
        "icosphere" => &["subdivisions"],
        "plane" => &["segments"],
        "torus" => &["segments", "sides", "major_radius", "minor_radius"],
        _ => {
            if let Some((name, _)) = parameters.iter().find(|(_, present)| *present) {
                return Err(context.error(k(name), "is a primitive parameter, but the mesh is a file"));
            }
            return Ok(None);
        }
    };
    for (name, present) in parameters {
        if present && !allowed.contains(&name) {
            return Err(context.error(k(name), format!("is not a parameter of the `{}` primitive", raw.mesh)));
        }
    }
    let count =
        |name: &str, value: Option<u32>, default: u32, low: u32, high: u32| -> Result<u32, SceneError> {
            let v = value.unwrap_or(default);
            if v < low || v > high {
                return Err(context.error(k(name), format!("must be in [{low}, {high}], got {v}")));
            }
            Ok(v)
        };
    // Refuse a primitive over the memory budget before building it.
    let count_of = |value: Option<u32>, default: u32| value.unwrap_or(default) as u64;
    let triangles = match raw.mesh.as_str() {
        "sphere" => 2 * count_of(raw.segments, 32) * count_of(raw.rings, 16),
        "plane" => 2 * count_of(raw.segments, 1).pow(2),
        "torus" => 2 * count_of(raw.segments, 48) * count_of(raw.sides, 24),
        "icosphere" => 20 * 4u64.pow(raw.subdivisions.unwrap_or(3).min(8)),
        _ => 12,
    };
    // The mesh (about 100 bytes a triangle: a vertex per two, with every attribute), and its
    // triangles to render.
    let key = if raw.mesh == "icosphere" { "subdivisions" } else { "segments" };
    let bytes = triangles.saturating_mul(100).saturating_add(triangle_bytes(triangles));
    context.reserve(&k(key), bytes, format!("the {} of {triangles} triangles", raw.mesh))?;
    Ok(Some(match raw.mesh.as_str() {
        // Without vertex colours, so that the object's `color` is its C.
        "cube" => Mesh { colors: None, ..mesh::primitives::cube(Vec3::ONE) },
        "rainbow-cube" => mesh::primitives::rainbow_cube(),
        "dice" => mesh::primitives::dice(),
        "lesson-cube" => Mesh { colors: None, ..mesh::lesson::color_normals_cube(Vec3::ONE) },
        "lesson-rainbow-cube" => mesh::lesson::rainbow_normals_cube(),
        "lesson-dice" => mesh::lesson::dice(),
        "sphere" => mesh::primitives::sphere(
            count("segments", raw.segments, 32, 3, 4096)?,
            count("rings", raw.rings, 16, 2, 4096)?,
        ),
        "icosphere" => mesh::primitives::icosphere(count("subdivisions", raw.subdivisions, 3, 0, 8)?),
        "plane" => mesh::primitives::plane(count("segments", raw.segments, 1, 1, 4096)?),
        _ => {
            let major = context.scalar(&k("major_radius"), raw.major_radius, 1.0)?;
            let minor = context.scalar(&k("minor_radius"), raw.minor_radius, 0.25)?;
            if !(major > 0.0) || !(minor > 0.0) {
                return Err(context.error(k("minor_radius"), "torus radii must be greater than 0"));
            }
            mesh::primitives::torus(
                major,
                minor,
                count("segments", raw.segments, 48, 3, 4096)?,
                count("sides", raw.sides, 24, 3, 4096)?,
            )
        }
    }))
}

fn resolve_object(
    context: &Context,
    key: &str,
    raw: &ObjectFile,
) -> Result<(Object, Vec<Light>, Vec<String>), SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let mut warnings = Vec::new();
    let (mut mesh, lights) = match primitive(context, key, raw)? {
        Some(mesh) => (mesh, Vec::new()),
        None => {
            let path = context.resolve(&raw.mesh);
            // The loader counts what it reads and allocates in the budget as it goes.
            let loaded = mesh::load_with(&path, &context.budget).map_err(|e| SceneError {
                file: context.file.to_path_buf(),
                key: Some(k("mesh")),
                position: None,
                message: e.to_string(),
                kind: ErrorKind::BadInput,
            })?;
            warnings.extend(loaded.warnings);
            context.inputs.borrow_mut().extend(loaded.files);
            (loaded.mesh, loaded.lights)
        }
    };
    // The scene's own texture must be an image (else bad input).
    let scene_texture = match &raw.texture {
        Some(name) => {
            let path = context.resolve(name);
            let texture = Texture::load(&path, &context.budget)
                .map_err(|e| context.error(k("texture"), e.to_string()))?;
            context.inputs.borrow_mut().push(path);
            Some(texture)
        }
        None => None,
    };
    let normals = raw.normals.as_deref().unwrap_or("file");
    mesh = match normals {
        "file" => {
            if mesh.normals.is_none() {
                mesh::smooth_normals(&mesh, &NormalOptions::default())
            } else {
                mesh
            }
        }
        "flat" => mesh::flatten(&mesh),
        "uniform" | "area" | "angle" => {
            let weighting = match normals {
                "uniform" => Weighting::Uniform,
                "area" => Weighting::Area,
                _ => Weighting::Angle,
            };
            mesh::smooth_normals(&mesh, &NormalOptions { weighting, ..NormalOptions::default() })
        }
        other => {
            return Err(context.error(
                k("normals"),
                format!("`{other}` is not one of \"file\", \"flat\", \"uniform\", \"area\", \"angle\""),
            ))
        }
    };
    let translate = context.vector(&k("translate"), raw.translate, Vec3::ZERO)?;
    let [ax, ay, az, angle] = context.finite(&k("rotate"), raw.rotate.unwrap_or([0.0, 0.0, 1.0, 0.0]))?;
    let rotation = if angle == 0.0 {
        Quat::IDENTITY
    } else {
        let axis = lighting_math::normalize(Vec3::new(ax, ay, az))
            .ok_or_else(|| context.error(k("rotate"), "the rotation axis must not be zero"))?;
        Quat::from_axis_angle(axis, angle.to_radians())
    };
    let scale = match raw.scale {
        None => Vec3::ONE,
        Some(ScaleFile::Uniform(s)) => Vec3::splat(context.scalar(&k("scale"), Some(s), 1.0)?),
        Some(ScaleFile::PerAxis(s)) => Vec3::from_array(context.finite(&k("scale"), s)?),
    };
    if scale.abs().min_element() == 0.0 {
        return Err(context.error(k("scale"), "must not be zero on any axis"));
    }
    let model = Mat4::from_scale_rotation_translation(scale, rotation, translate);
    let color = context.colour(&k("color"), raw.color, Vec3::ONE)?;
    let overrides = raw.material.clone().unwrap_or_default();
    let parts = mesh
        .submeshes_or_whole()
        .into_iter()
        .map(|sub| {
            let file_material = sub.material.map(|m| &mesh.materials[m]);
            let base = file_material.map(|m| m.material).unwrap_or_default();
            let material = apply_overrides(context, &k("material"), base, &overrides)?;
            let texture = scene_texture.clone().or_else(|| file_material.and_then(|m| m.texture.clone()));
            Ok(Part { indices: sub.indices, material, texture })
        })
        .collect::<Result<Vec<_>, SceneError>>()?;
    let lights = lights.into_iter().map(|l| transform_light(l, model)).collect();
    let closed = mesh::is_closed(&mesh) && mesh::signed_volume(&mesh) > 0.0;
    let bounds = mesh.bounds().unwrap_or_default();
    let object = Object {
        name: format!("{key} ({})", raw.mesh),
        mesh: Arc::new(mesh),
        model,
        color,
        parts,
        closed,
        bounds,
    };
    Ok((object, lights, warnings))
}

fn apply_overrides(
    context: &Context,
    key: &str,
    base: Material,
    overrides: &MaterialFile,
) -> Result<Material, SceneError> {
    let k = |name: &str| format!("{key}.{name}");
    let material = Material {
        ka: context.colour(&k("ambient"), overrides.ambient, base.ka)?,
        kd: context.colour(&k("diffuse"), overrides.diffuse, base.kd)?,
        ks: context.colour(&k("specular"), overrides.specular, base.ks)?,
        shininess: context.scalar(&k("shininess"), overrides.shininess, base.shininess)?,
    };
    material.validate().map_err(|e| {
        let name = match e.parameter {
            "ka" => "ambient",
            "kd" => "diffuse",
            "ks" => "specular",
            other => other,
        };
        context.error(k(name), e.problem)
    })?;
    Ok(material)
}

/// A mesh file's light moved by its object's model matrix.
fn transform_light(light: Light, model: Mat4) -> Light {
    let direction = |d: Vec3| lighting_math::normalize(model.transform_vector3(d)).unwrap_or(d);
    match light {
        Light::Point(mut p) => {
            p.position = model.transform_point3(p.position);
            Light::Point(p)
        }
        Light::Spot(mut s) => {
            s.position = model.transform_point3(s.position);
            s.direction = direction(s.direction);
            Light::Spot(s)
        }
        Light::Directional(mut d) => {
            d.direction = direction(d.direction);
            Light::Directional(d)
        }
        other => other,
    }
}
