//! # ilumina-scene
//!
//! ilumina's scene file (TOML, [`schema`]) and the loaded [`Scene`] that both renderers share:
//! camera, output, lights (as [`lighting_math`] lights), objects (a primitive or an
//! OBJ/glTF file, with transform, color, texture, normals mode and material overrides),
//! and the shading, specular, flat-source and culling switches.
//!
//! Every rule is enforced at load with a [`SceneError`] that names the file and the key path
//! (`lights[2].attenuation`, `objects[0].material.shininess`), plus line and column for syntax
//! errors; unknown keys are errors. Paths resolve relative to the scene file. The lighting
//! quantities are those of [`lighting_math`'s equation](lighting_math#the-lighting-equation).
//!
//! ```
//! let scene = ilumina_scene::parse_scene(r#"
//!     shading = "gouraud"
//!     [[lights]]
//!     type = "point"
//!     position = [-5.0, -5.0, 5.0]
//!     attenuation = [0.0001, 0.03, 0.01]
//!     [[objects]]
//!     mesh = "cube"
//! "#, std::path::Path::new("inline.toml")).unwrap();
//! assert_eq!(scene.shading, ilumina_scene::Shading::Gouraud);
//! assert_eq!(scene.needs().lights.points, 1);
//!
//! let error = ilumina_scene::parse_scene("[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 1.0]\nattenuation = [0.0, 0.0, 0.0]\n",
//!     std::path::Path::new("bad.toml")).unwrap_err();
//! assert_eq!(error.to_string(), "bad.toml: lights[0].attenuation: coefficients must not all be zero");
//! ```
// A pure function or a constructor whose result is dropped is a bug: the lints keep them marked.
#![warn(clippy::must_use_candidate, clippy::return_self_not_must_use)]

mod budget;
mod build;
mod choices;
mod context;
mod edit;
mod error;
pub mod file;
mod framebuffer;
mod load;
pub mod model;
mod pick;
mod resolve;
#[doc = include_str!("../schema.md")]
pub mod schema {
    #[cfg(test)]
    mod tests;
}
mod scene;
mod syntax;
mod validate;

pub use budget::{
    check_budget, framebuffer_bytes, triangle_bytes, SizeError, DEFAULT_MEMORY_BUDGET, MAX_DIMENSION,
    TOML_BYTES_PER_BYTE, TRIANGLE_BYTES,
};
pub use build::SceneBuilder;
pub use choices::Choice;
pub use edit::PRIMITIVES;
pub use error::{ErrorKind, SceneError};
pub use framebuffer::{Framebuffer, ImageFormat, Rgba8Framebuffer};
/// glam, whose vectors and matrices the whole API takes: depend on this crate alone and use
/// `glam` from it.
pub use lighting_math::glam;
/// The viewer models (`viewer = "local" | "infinite"`) and the eye they give, lighting-math's.
pub use lighting_math::{Eye, Viewer};
pub use load::{load_scene, load_scene_with, parse_scene, parse_scene_with, LoadOptions};
pub use model::{is_model_file, load_model, load_model_with, ModelScene, ModelSettings, DEFAULT_RIG};
pub use pick::Pick;
pub use scene::{
    axes, Camera, Cull, FlatSource, Line, Normals, Object, Output, Part, PixelRays, Scene, SceneNeeds,
    Shading, ShadingOrigin, TextureFilter,
};
pub use validate::InvalidScene;
/// What a program that builds or loads scenes needs, in one `use ilumina_scene::prelude::*;`:
/// the scene's types and its builder, the loaders, the [`mesh`] crate, lighting-math's
/// [prelude](lighting_math::prelude) (lights, materials) and glam's `Mat4`, `Quat`, `Vec3`.
pub mod prelude {
    pub use crate::glam::{Mat4, Quat, Vec3};
    pub use crate::lighting_math::prelude::*;
    pub use crate::mesh::Mesh;
    pub use crate::{
        load_scene, mesh, parse_scene, Camera, Framebuffer, InvalidScene, Object, Output, Part, Scene,
        SceneBuilder, SceneError, Shading, Viewer,
    };
}

/// The crates whose types a scene holds (lights and materials; meshes and textures),
/// re-exported so that their versions always match.
pub use {lighting_math, mesh};

/// The README's examples, compiled and run as doctests (the README is the package's front page).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
