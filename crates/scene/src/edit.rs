//! Editing a scene file: its text parsed into a [`SceneFile`] without loading anything, the
//! tables a user edits live (lights, materials) resolved one at a time by the loader's own
//! rules, and the file written back as TOML that loads to the same values, bit for bit.
//!
//! A tool that lets a user change a scene (the viewer's panel) keeps the [`SceneFile`] as the
//! state it edits, applies each change to the loaded [`Scene`] through these functions, and
//! saves [`SceneFile::to_toml`]: numbers are written as the shortest decimal that reads back
//! to the same value, so the saved file renders what the tool showed.

use std::path::Path;

use lighting_math::{Light, Material};
use mesh::Budget;

use crate::budget::TOML_BYTES_PER_BYTE;
use crate::context::Context;
use crate::file::{LightFile, MaterialFile, SceneFile};
use crate::syntax::syntax_error;
use crate::SceneError;

/// The primitive meshes' names (`mesh = "sphere"`): any other `mesh` is a file's path.
pub const PRIMITIVES: &[&str] = &[
    "cube",
    "rainbow-cube",
    "dice",
    "lesson-cube",
    "lesson-rainbow-cube",
    "lesson-dice",
    "sphere",
    "icosphere",
    "plane",
    "torus",
];

/// A context for resolving single tables of `file` (nothing is read, so no budget is needed).
fn context(file: &Path) -> Context<'_> {
    Context {
        file,
        directory: file.parent().map(Path::to_path_buf).unwrap_or_default(),
        budget: Budget::new(u64::MAX),
        inputs: Default::default(),
        model: None,
    }
}

impl SceneFile {
    /// Parses scene-file text (syntax and key names only: nothing is loaded or validated
    /// beyond the schema); `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<SceneFile, SceneError> {
        let parsing = (text.len() as u64).saturating_mul(TOML_BYTES_PER_BYTE);
        if parsing > crate::DEFAULT_MEMORY_BUDGET {
            return Err(SceneError::in_file(file, "the scene file is over the memory budget"));
        }
        toml::from_str(text).map_err(|e| syntax_error(text, file, e))
    }

    /// The file as TOML text: keys in the schema's order, absent keys left out, numbers as
    /// the shortest decimal that reads back to the same value.
    #[must_use]
    pub fn to_toml(&self) -> String {
        // Every field is a string, number, boolean, array or table: serialization cannot fail.
        toml::to_string(self).unwrap_or_default()
    }

    /// The same file with every relative path (meshes that are not [`PRIMITIVES`], textures)
    /// made absolute against `folder`, so that it can be saved anywhere.
    #[must_use]
    pub fn anchored(&self, folder: &Path) -> SceneFile {
        let mut file = self.clone();
        let absolute = |name: &str| -> String {
            let path = Path::new(name);
            if path.is_absolute() {
                return name.to_string();
            }
            let joined = folder.join(path);
            std::path::absolute(&joined).unwrap_or(joined).to_string_lossy().into_owned()
        };
        for object in &mut file.objects {
            if !PRIMITIVES.contains(&object.mesh.as_str()) {
                object.mesh = absolute(&object.mesh);
            }
            if let Some(texture) = &object.texture {
                object.texture = Some(absolute(texture));
            }
        }
        file
    }
}

impl LightFile {
    /// The light this table describes, checked as the loader checks `key` (`lights[2]`) of
    /// `file`.
    pub fn resolve(&self, file: &Path, key: &str) -> Result<Light, SceneError> {
        crate::resolve::resolve_light(&context(file), key, self)
    }
}

impl MaterialFile {
    /// `base` with these overrides applied and the result checked, as the loader does for
    /// `key` (`objects[0].material`) of `file`.
    pub fn apply(&self, base: Material, file: &Path, key: &str) -> Result<Material, SceneError> {
        crate::resolve::apply_overrides(&context(file), key, base, self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    const TEXT: &str = r#"
shading = "phong"
specular = "blinn-phong"
axes = 4.0

[output]
width = 64
height = 48
srgb = true

[camera]
eye = [2.1213203, 2.1213203, 2.0]
up = [0.0, 0.0, 1.0]

[[lights]]
type = "spot"
position = [0.1, -5.0, 5.0]
direction = [0.0, 1.0, -1.0]
attenuation = [0.0001, 0.03, 0.01]
cutoff = 30.0
inner = 20.0
exponent = 2.0

[[lights]]
type = "ambient"
color = [0.3, 0.2, 0.1]

[[objects]]
mesh = "lesson-cube"
color = [1.0, 0.0, 0.0]
rotate = [0.0, 0.0, 1.0, 33.3]

[objects.material]
ambient = [0.2, 0.2, 0.2]
shininess = 100.0
"#;

    #[test]
    fn written_text_loads_to_the_same_scene() {
        let path = Path::new("edited.toml");
        let file = SceneFile::parse(TEXT, path).unwrap();
        let written = file.to_toml();
        assert_eq!(SceneFile::parse(&written, path).unwrap(), file, "{written}");
        assert_eq!(crate::parse_scene(&written, path).unwrap(), crate::parse_scene(TEXT, path).unwrap());
    }

    #[test]
    fn tables_resolve_as_the_loader_resolves_them() {
        let path = Path::new("edited.toml");
        let file = SceneFile::parse(TEXT, path).unwrap();
        let scene = crate::parse_scene(TEXT, path).unwrap();
        for (i, light) in file.lights.iter().enumerate() {
            assert_eq!(light.resolve(path, &format!("lights[{i}]")).unwrap(), scene.lights[i]);
        }
        let overrides = file.objects[0].material.clone().unwrap();
        let base = Material::default();
        let material = overrides.apply(base, path, "objects[0].material").unwrap();
        assert_eq!(material.ka, glam::Vec3::splat(0.2));
        assert_eq!(material.shininess, 100.0);
        // Errors name the file and key, as the loader's do.
        let mut bad = file.lights[0].clone();
        bad.attenuation = Some([0.0, 0.0, 0.0]);
        let error = bad.resolve(path, "lights[0]").unwrap_err();
        assert_eq!(
            error.to_string(),
            "edited.toml: lights[0].attenuation: coefficients must not all be zero"
        );
        let bad = MaterialFile { shininess: Some(-1.0), ..Default::default() };
        assert!(bad.apply(base, path, "objects[0].material").unwrap_err().to_string().contains("shininess"));
    }

    #[test]
    fn anchoring_makes_file_paths_absolute_and_keeps_primitives() {
        let text =
            "[[objects]]\nmesh = \"meshes/bunny.obj\"\ntexture = \"t.png\"\n[[objects]]\nmesh = \"sphere\"\n";
        let file = SceneFile::parse(text, Path::new("x.toml")).unwrap().anchored(Path::new("/data/scenes"));
        assert_eq!(PathBuf::from(&file.objects[0].mesh), PathBuf::from("/data/scenes/meshes/bunny.obj"));
        assert_eq!(file.objects[0].texture.as_deref(), Some("/data/scenes/t.png"));
        assert_eq!(file.objects[1].mesh, "sphere");
    }

    #[test]
    fn every_primitive_name_loads() {
        for name in PRIMITIVES {
            let text = format!("[[objects]]\nmesh = \"{name}\"\n");
            assert!(crate::parse_scene(&text, Path::new("p.toml")).is_ok(), "{name}");
        }
        assert!(crate::parse_scene("[[objects]]\nmesh = \"nonexistent-primitive\"\n", Path::new("p.toml"))
            .is_err());
    }
}
