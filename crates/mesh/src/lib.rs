//! # ilumina-mesh
//!
//! Triangle meshes for lighting: the [`Mesh`] type with validation, normals
//! ([`face_normals`], [`flatten`], [`vertex_normals`] with [`Weighting`] uniform, area or
//! angle, crease splitting and welding in [`smooth_normals`], the [`normal_matrix`]),
//! winding checks ([`inconsistent_faces`], [`orient_consistently`]), [`primitives`]
//! (the lesson's cubes and dice, spheres, plane, torus), the [`lesson`]'s own shapes vertex for
//! vertex, and loading of OBJ+MTL
//! ([`load_obj`]) and glTF 2.0 ([`load_gltf`], with `KHR_lights_punctual` lights as
//! [`lighting_math`] lights).
//!
//! The lighting quantities (normals, materials) are those of
//! [`lighting_math`'s equation](lighting_math#the-lighting-equation). No GPU crate is used.
//!
//! Every loader returns a [`MeshError`] naming the file and the line (OBJ) or element
//! (glTF: mesh, primitive, accessor) instead of panicking.
//!
//! ```
//! let sphere = ilumina_mesh::primitives::sphere(32, 16);
//! // Averaged over welded positions (the seam and the poles join), angle-weighted:
//! let smooth = ilumina_mesh::smooth_normals(&sphere, &ilumina_mesh::NormalOptions::default());
//! let error = ilumina_mesh::normal_error(&smooth.positions, smooth.normals.as_ref().unwrap(), |p| p);
//! assert!(error.max_degrees < 1.0);
//! ```
// A pure function or a constructor whose result is dropped is a bug: the lints keep them marked.
#![warn(clippy::must_use_candidate, clippy::return_self_not_must_use)]

mod accuracy;
mod error;
#[cfg(feature = "gltf")]
mod gltf_load;
pub mod input;
pub mod lesson;
mod mesh;
mod normals;
#[cfg(feature = "obj")]
mod obj;
#[cfg(feature = "obj")]
mod obj_text;
mod parallel;
pub mod primitives;
mod texture;
mod winding;

use std::path::Path;

pub use accuracy::{irregular_sphere, normal_error, NormalError, Random};
pub use error::{Location, MeshError};
#[cfg(feature = "gltf")]
pub use gltf_load::{caught_panics, load_gltf, load_gltf_with};
pub use input::{Budget, ModelFolder, OverBudget, DEFAULT_MEMORY_BUDGET, OBJ_BYTES_PER_PART};
pub use mesh::{FileMaterial, Mesh, SubMesh};
pub use normals::{
    centroid_face, face_normal, face_normals, flatten, normal_matrix, smooth_normals, triangle_plane,
    vertex_normals, weld_positions, NormalOptions, Weighting,
};
#[cfg(feature = "obj")]
pub use obj::{check_obj, load_obj, load_obj_with, ObjSummary, OBJ_BYTES_PER_CORNER};
pub use texture::{MipLevel, Texture, MAX_TEXTURE_SIDE};
pub use winding::{inconsistent_faces, is_closed, orient_consistently, signed_volume, CLOSED_TOLERANCE};

/// What a program that builds or loads meshes needs, in one `use ilumina_mesh::prelude::*;`:
/// [`Mesh`], the [`primitives`], [`load`], [`Texture`], the errors, and glam's vectors.
pub mod prelude {
    pub use crate::glam::{Mat4, Vec2, Vec3};
    pub use crate::{load, primitives, Mesh, MeshError, SubMesh, Texture};
}

/// glam, whose vectors and matrices the whole API takes: depend on this crate alone and use
/// `glam` from it.
pub use glam;
/// image, whose `RgbImage` [`Texture::from_rgb8`] takes (the `textures` feature).
#[cfg(feature = "textures")]
pub use image;
/// lighting-math, whose lights and materials a loaded model carries.
pub use lighting_math;

/// What a mesh file gives: the mesh (with sub-meshes and materials), its lights, and
/// warnings (a missing texture or material library: the load goes on without it).
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    /// The triangles, with every node transform applied.
    pub mesh: Mesh,
    /// Lights the file carries (glTF `KHR_lights_punctual`).
    pub lights: Vec<lighting_math::Light>,
    /// Problems that did not stop the load.
    pub warnings: Vec<String>,
    /// Every file the load read: the mesh file, its material libraries, buffers and textures.
    pub files: Vec<std::path::PathBuf>,
    /// How long the load took, by stage.
    pub times: LoadTimes,
}

/// How long a load took, by stage (the time-to-picture table of the performance notes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadTimes {
    /// Reading the model file into memory.
    pub read: std::time::Duration,
    /// Everything else but the normals: parsing, the files it names (material libraries,
    /// buffers, textures, read and decoded), building the mesh.
    pub parse: std::time::Duration,
    /// Computing the normals an OBJ lacks (a glTF's are part of `parse`).
    pub normals: std::time::Duration,
}

/// Loads a mesh file by its extension: `.obj`, `.gltf` or `.glb`, within the default
/// memory budget.
pub fn load(path: &Path) -> Result<Loaded, MeshError> {
    load_with(path, &Budget::default())
}

/// [`load`] within `budget`, which counts everything the load allocates (see [`input`]).
#[cfg_attr(not(any(feature = "obj", feature = "gltf")), allow(unused_variables))]
pub fn load_with(path: &Path, budget: &Budget) -> Result<Loaded, MeshError> {
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match extension.as_deref() {
        #[cfg(feature = "obj")]
        Some("obj") => load_obj_with(path, budget),
        #[cfg(feature = "gltf")]
        Some("gltf") | Some("glb") => load_gltf_with(path, budget),
        #[cfg(not(feature = "obj"))]
        Some("obj") => Err(MeshError::file(
            path,
            "OBJ files are not read by this build (ilumina-mesh's `obj` feature is off)",
        )),
        #[cfg(not(feature = "gltf"))]
        Some("gltf") | Some("glb") => Err(MeshError::file(
            path,
            "glTF files are not read by this build (ilumina-mesh's `gltf` feature is off)",
        )),
        _ => Err(MeshError::file(path, "unknown mesh format (expected .obj, .gltf or .glb)")),
    }
}

/// The README's examples, compiled and run as doctests (the README is the package's front page).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
