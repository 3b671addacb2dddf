//! # scene
//!
//! ilumina's scene file (TOML, SPEC §3) and the loaded [`Scene`] that both renderers share:
//! camera, output, lights (as [`lighting_math`] lights), objects (a primitive or an
//! OBJ/glTF file, with transform, colour, texture, normals mode and material overrides),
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

mod error;
pub mod file;
mod framebuffer;
mod load;
mod scene;

pub use error::{ErrorKind, SceneError};
pub use framebuffer::{Framebuffer, ImageFormat, Rgba8Framebuffer};
pub use load::{
    check_budget, framebuffer_bytes, load_scene, load_scene_with, parse_scene, parse_scene_with,
    triangle_bytes, LoadOptions, SizeError, DEFAULT_MEMORY_BUDGET, MAX_DIMENSION, TOML_BYTES_PER_BYTE,
    TRIANGLE_BYTES,
};
pub use scene::{
    axes, Camera, Cull, FlatSource, Line, Object, Output, Part, Scene, SceneNeeds, Shading, TextureFilter,
};
