//! Loading: a scene file read within the budget, TOML → [`SceneFile`](crate::file::SceneFile)
//! → validated [`Scene`], every rule of the [schema](crate::schema) checked with an error naming the file and key
//! path. The parts live beside it: `budget.rs`, `syntax.rs`, `context.rs`, `resolve.rs`.

use std::path::{Path, PathBuf};

use mesh::Budget;

use crate::budget::{budget_of, DEFAULT_MEMORY_BUDGET, TOML_BYTES_PER_BYTE};
use crate::context::Context;
use crate::file::SceneFile;
use crate::resolve::resolve_scene;
use crate::syntax::syntax_error;
use crate::{Scene, SceneError};

/// How a scene is loaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// The most memory loading and rendering the scene may take, in bytes: a running total
    /// ([`mesh::Budget`]) of the file's text while it is parsed, the framebuffer at the
    /// sample resolution, depth and triangle ids, every mesh and texture as it is read, and
    /// [`TRIANGLE_BYTES`](crate::TRIANGLE_BYTES) per triangle to render. What would exceed it is refused, with the
    /// estimate in the message, before it is allocated.
    pub memory_budget: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { memory_budget: DEFAULT_MEMORY_BUDGET }
    }
}

/// Parses a scene from TOML text; `file` names it in errors and anchors relative paths.
pub fn parse_scene(text: &str, file: &Path) -> Result<Scene, SceneError> {
    parse_scene_with(text, file, &LoadOptions::default())
}

/// [`parse_scene`] with options (the memory budget).
pub fn parse_scene_with(text: &str, file: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    parse_within(text, file, budget_of(options), None)
}

/// [`parse_scene_with`] for a model's scene: the mesh named `spelled` is read from `model`.
pub(crate) fn parse_model_scene(
    text: &str,
    file: &Path,
    options: &LoadOptions,
    (spelled, model): (&str, &Path),
) -> Result<Scene, SceneError> {
    parse_within(text, file, budget_of(options), Some((spelled.to_string(), model.to_path_buf())))
}

/// Parses `text` drawing from `budget` (the parse's own memory is released after it).
fn parse_within(
    text: &str,
    file: &Path,
    budget: Budget,
    model: Option<(String, PathBuf)>,
) -> Result<Scene, SceneError> {
    let parsing = (text.len() as u64).saturating_mul(TOML_BYTES_PER_BYTE);
    budget
        .reserve(parsing, "parsing the scene file")
        .map_err(|e| SceneError::in_file(file, e.to_string()))?;
    let raw: Result<SceneFile, _> = toml::from_str(text);
    budget.release(parsing);
    let raw = raw.map_err(|e| syntax_error(text, file, e))?;
    let directory = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let context = Context { file, directory, budget, inputs: Default::default(), model };
    let mut scene = resolve_scene(&context, raw)?;
    // The renderers' own check, on what was resolved: a loaded scene always passes it.
    scene.validate_within(context.budget.limit()).map_err(|e| invalid(file, e))?;
    scene.inputs.extend(context.inputs.into_inner());
    Ok(scene)
}

/// A failed [`Scene::validate`] as a load error at the field's key.
pub(crate) fn invalid(file: &Path, error: crate::InvalidScene) -> SceneError {
    SceneError::at(file, error.field(), error.problem())
}

/// Loads a scene file (and the meshes and textures it names, relative to it).
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, &LoadOptions::default())
}

/// [`load_scene`] with options (the memory budget). The scene file must be a regular file
/// (not a FIFO or a device), read no further than the budget allows.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    let budget = budget_of(options);
    let bytes = mesh::input::read_input(path, &budget, "scene file")
        .map_err(|e| SceneError::in_file(path, e.message))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        SceneError::in_file(
            path,
            format!("the scene file is not UTF-8 text (invalid byte at offset {offset})"),
        )
    })?;
    // An editor's byte-order mark is not part of the first line.
    let result = parse_within(text.strip_prefix('\u{feff}').unwrap_or(&text), path, budget, None);
    drop(text);
    let mut scene = result?;
    scene.source = Some(path.to_path_buf());
    scene.inputs.insert(0, path.to_path_buf());
    Ok(scene)
}
