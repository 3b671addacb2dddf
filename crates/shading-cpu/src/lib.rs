//! # ilumina-shading-cpu
//!
//! A software rasterizer for ilumina scenes, shading with [`lighting_math`] (the equation is
//! [documented there](lighting_math#the-lighting-equation)), in each of
//! [the shading models](scene::schema#the-shading-models): flat (centroid or provoking vertex),
//! Gouraud, Phong and adaptive.
//!
//! The pipeline, one private module per stage (the sources under `src/` are the reference):
//! `vertex` (world transform with the normal matrix, per-vertex or per-face lighting), `clip`
//! (near, far and guard-band clipping in homogeneous coordinates), `cull`, `assemble`
//! (triangles set up and binned by band), `raster` (24.8 fixed-point edge functions, pixel
//! centres at +0.5, top-left fill rule, depth "less"), `shade` (one kernel per combination of
//! model, texture, specular, attenuation and Blinn-Phong, compiled for SSE2 and AVX2, with
//! `light_lanes`, the equation over 8 pixels at once), `strip` (flat and Gouraud set up and
//! shaded strip by strip, no triangle list kept), `kernels` (the one table that picks a
//! frame's path and kernels from what the scene needs) and `renderer` (bands of rows in
//! parallel with rayon, bit-identical for any thread count; the hidden back faces of closed
//! meshes skipped). The target is linear f32 ([`Framebuffer`]) or 8-bit
//! ([`Rgba8Framebuffer`]). All interpolation is perspective-correct.
//!
//! The lesson's cube, built in code and rendered (the scene is validated: a width of 0 or a
//! size past the memory budget is an error, not a panic):
//!
//! ```
//! use ilumina_shading_cpu::prelude::*;
//!
//! let light = PointLight::at(Vec3::new(-5.0, -5.0, 5.0))
//!     .with_colors(LightColors::all(Vec3::ONE))
//!     .attenuated(0.0001, 0.03, 0.01)
//!     .validated()?;
//! let material = Material { ka: Vec3::splat(0.2), kd: Vec3::new(0.9, 0.5, 0.5), ..Material::default() };
//! let builder = Scene::builder()
//!     .camera(Camera::looking_at(Vec3::new(2.1, 2.1, 2.0), Vec3::ZERO).with_up(Vec3::Z))
//!     .light(light)
//!     .object(Object::new(mesh::primitives::cube(Vec3::X), material, Mat4::IDENTITY)) // C = (1, 0, 0)
//!     .shading(Shading::Phong);
//! let scene = builder.clone().size(64, 64).build()?;
//! let image = render(&scene)?;
//! let centre = image.get(32, 32);
//! assert!(centre.x > centre.y && centre != scene.output.background); // red, and drawn
//!
//! assert!(builder.clone().size(0, 64).build().is_err());
//! let mut huge = scene.clone();
//! huge.output.width = 30_000;
//! huge.output.height = 30_000;
//! assert!(matches!(render(&huge), Err(RenderError::Scene(InvalidScene::Size(_)))));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
// A pure function or a constructor whose result is dropped is a bug: the lints keep them marked.
#![warn(clippy::must_use_candidate, clippy::return_self_not_must_use)]

// The stages in the order data flows through them (docs/ARCHITECTURE.md), one line each;
// the leaves they share last.
// Vertex: world positions and normals, per-vertex or per-face lighting.
pub(crate) mod vertex;
// Clip: near, far and guard band, in homogeneous coordinates.
pub(crate) mod clip;
// Cull: the back faces a closed mesh hides.
mod cull;
// Assemble and bin: triangles set up, in submission order, binned by band.
mod assemble;
// Rasterize: fixed-point edge functions, the fill rule, depth.
pub(crate) mod raster;
// Shade: the visibility buffer's deferred kernels and the per-triangle forward kernels.
pub(crate) mod shade;
// The equation over eight pixels at once (public for the workspace's stability tests only).
#[doc(hidden)]
pub mod light_lanes;
// The strip path: flat and Gouraud set up and shaded strip by strip.
mod strip;
// Lines (axes, wireframe edges), drawn after the triangles.
pub(crate) mod line;
// Store: a pixel of either target.
mod pixel;
// The kernel table: which path and kernels run a frame.
mod kernels;
// The frame: the stages in order, bands or strips in parallel, buffers kept between frames.
pub(crate) mod renderer;
// Leaf: what each shading model needs of the stages.
mod model;
// Leaf: the vector instructions, and the lane types.
mod simd;
// Leaf: eight lanes as one vector, on the instruction set chosen at run time.
mod wide;

pub use assemble::BAND_ROWS;
pub use pixel::Pixel;
pub use renderer::{drawn_as, render, RenderError, RenderOptions, Renderer, StageTimes, ADAPTIVE_MIN_PIXELS};
pub use scene::{Framebuffer, ImageFormat, Rgba8Framebuffer};
pub use vertex::Precision;

/// The scene crate this renderer reads (ilumina-scene), re-exported so that a user needs one
/// dependency and both agree on its version.
pub use scene;

/// glam, whose vectors and matrices the whole API takes (the scene crate's), one path deep.
pub use scene::glam;

/// What a program that renders on the CPU needs, in one `use ilumina_shading_cpu::prelude::*;`:
/// the scene crate's [prelude](scene::prelude) and the renderer's types.
pub mod prelude {
    pub use crate::scene::prelude::*;
    pub use crate::{render, Precision, RenderError, RenderOptions, Renderer, Rgba8Framebuffer};
}

/// The most render threads a [`Renderer`] starts ([`RenderOptions::threads`] is clamped to it).
pub const MAX_THREADS: usize = 256;

/// Numbers in `[0, 1)` from `seed` (xorshift64), the same on every run: the unit tests'
/// random triangles.
#[cfg(test)]
pub(crate) fn test_numbers(mut seed: u64) -> impl FnMut() -> f32 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The README's examples, compiled and run as doctests (the README is the package's front page).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
