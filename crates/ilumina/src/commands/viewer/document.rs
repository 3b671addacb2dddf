//! The edited document: one scene the viewer opened, as its file's tables (what the panel
//! edits) and the scene loaded from them, and how the viewer opens one (the lesson's cubes, a
//! scene file, a model file).

use std::path::{Path, PathBuf};

use scene::file::SceneFile;
use scene::{Choice, Scene, SceneError, Shading};

use crate::Failure;

/// One scene the viewer opened: its file's tables (what the panel edits) and the scene loaded
/// from them (meshes and textures, read once), with the edits applied in `live`.
#[derive(Clone, Debug)]
pub struct Document {
    /// What the title calls it.
    pub name: String,
    /// The scene file it came from (errors name it; its folder anchors relative paths).
    pub path: PathBuf,
    /// The file's tables, as edited.
    pub file: SceneFile,
    /// The scene as loaded from the unedited file.
    loaded: Scene,
    /// How many of `loaded.lights` are the file's (the rest come from mesh files).
    file_lights: usize,
    /// `loaded` with the edits of `file` applied.
    pub live: Scene,
    /// Why the last edit could not be applied (the live scene keeps the last good values).
    pub error: Option<String>,
}

impl Document {
    /// A document of scene-file `text` read from (or anchored at) `path`.
    pub fn parse(name: String, text: &str, path: &Path) -> Result<Document, SceneError> {
        let file = SceneFile::parse(text, path)?;
        Self::from_file(name, file, path)
    }

    /// A document of the parsed `file` at `path`, loaded.
    pub fn from_file(name: String, file: SceneFile, path: &Path) -> Result<Document, SceneError> {
        let mut loaded = scene::parse_scene(&file.to_toml(), path)?;
        loaded.source = Some(path.to_path_buf());
        let file_lights = file.lights.len();
        Ok(Document {
            name,
            path: path.to_path_buf(),
            live: loaded.clone(),
            loaded,
            file_lights,
            file,
            error: None,
        })
    }

    /// Applies the edited tables (lights, objects' materials and models) to the live scene,
    /// each resolved by the loader's rules; an error leaves the live scene as it was.
    pub fn refresh(&mut self) {
        match self.resolve() {
            Ok(scene) => {
                self.live = scene;
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn resolve(&self) -> Result<Scene, SceneError> {
        let mut scene = self.loaded.clone();
        let path = &self.path;
        let mut lights = Vec::with_capacity(self.file.lights.len());
        for (i, light) in self.file.lights.iter().enumerate() {
            lights.push(light.resolve(path, &format!("lights[{i}]"))?);
        }
        lights.extend_from_slice(&self.loaded.lights[self.file_lights.min(self.loaded.lights.len())..]);
        scene.lights = lights;
        for (i, (object, raw)) in scene.objects.iter_mut().zip(&self.file.objects).enumerate() {
            object.shading = match raw.shading.as_deref() {
                None => None,
                Some(name) => Some(Shading::parse(name).ok_or_else(|| {
                    SceneError::at(path, format!("objects[{i}].shading"), format!("`{name}` is not a model"))
                })?),
            };
            if let Some(material) = &raw.material {
                for part in &mut object.parts {
                    part.material = material.apply(part.material, path, &format!("objects[{i}].material"))?;
                }
            }
        }
        Ok(scene)
    }

    /// The folder relative paths of the file are read from.
    pub(super) fn folder(&self) -> PathBuf {
        self.path.parent().map(Path::to_path_buf).unwrap_or_default()
    }
}

/// The lesson's five cubes (`ex_lighting.py`'s keys 1–5) as documents of the example scene
/// file: the red, green, blue and yellow cube, and the cube with rainbow normals.
pub fn lesson_documents() -> Result<Vec<Document>, Failure> {
    let path = crate::lesson::example_scene_path("ex_lighting.toml");
    let text =
        std::fs::read_to_string(&path).map_err(|e| Failure::other(format!("{}: {e}", path.display())))?;
    let base = SceneFile::parse(&text, &path).map_err(|e| Failure::bad_input(e.to_string()))?;
    let colors = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 0.0]];
    crate::lesson_cubes::SHAPES
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut file = base.clone();
            let object = &mut file.objects[0];
            match colors.get(i) {
                Some(&color) => object.color = Some(color),
                None => {
                    object.mesh = "lesson-rainbow-cube".to_string();
                    object.color = None;
                }
            }
            Document::from_file(name.to_string(), file, &path).map_err(|e| Failure::bad_input(e.to_string()))
        })
        .collect()
}

/// A scene file, or a model file framed and lit (`scene::model`), as a document.
pub fn load(path: &Path) -> Result<Document, Failure> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let bad = |e: SceneError| Failure::bad_input(e.to_string());
    if scene::is_model_file(path) {
        let model = scene::load_model(path).map_err(bad)?;
        let anchor =
            std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()).with_extension("scene.toml");
        let file = SceneFile::parse(&model.text, &anchor).map_err(bad)?;
        let mut document = Document::from_file(name, file, &anchor).map_err(bad)?;
        document.live.source = Some(path.to_path_buf());
        return Ok(document);
    }
    // Read as the loader reads it: a regular file, no more of it than the budget allows.
    let budget = mesh::Budget::new(scene::DEFAULT_MEMORY_BUDGET);
    let bytes = mesh::input::read_input(path, &budget, "scene file")
        .map_err(|e| Failure::bad_input(format!("{}: {}", path.display(), e.message)))?;
    let text = String::from_utf8(bytes)
        .map_err(|_| Failure::bad_input(format!("{}: the scene file is not UTF-8 text", path.display())))?;
    Document::parse(name, &text, path).map_err(bad)
}

/// The documents the viewer opens: the lesson's cubes, or the scene or model file at `path`.
pub(super) fn open(path: &Path) -> Result<Vec<Document>, Failure> {
    Ok(vec![load(path)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lessons_documents_are_the_lessons_scenes() {
        let lesson = crate::lesson_cubes::scenes(crate::lesson::Style::Lesson).unwrap();
        for (document, (name, scene)) in lesson_documents().unwrap().iter().zip(lesson) {
            assert_eq!(document.name, name);
            let (mut a, mut b) = (document.live.clone(), scene);
            (a.inputs, b.inputs, a.source, b.source) = (vec![], vec![], None, None);
            // ex_lighting swaps the rainbow cube's mesh in code: the name says the original one.
            b.objects[0].name.clone_from(&a.objects[0].name);
            assert_eq!(a, b, "{name}");
        }
    }
}
