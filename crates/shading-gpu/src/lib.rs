//! # ilumina-shading-gpu
//!
//! A wgpu renderer for ilumina scenes: the same scenes, shading models and lighting as
//! `shading-cpu` (which it does not depend on), and the same [`scene::Framebuffer`] out. The WGSL lives in the
//! workspace's `shaders/` folder: `lighting.wgsl` implements the terms of
//! [lighting-math's equation](lighting_math#the-lighting-equation) with its behaviour at the
//! extremes (WGSL's `pow(0, 0)` and `normalize(vec3(0))` are guarded), `shade.wgsl` the sum
//! over the scene's lights, `render.wgsl` the flat, Gouraud and Phong stages and
//! `compare.wgsl` a compute entry point for testing against lighting-math.
//!
//! Pipelines are specialised per scene with WGSL `override` constants (light counts per type,
//! specular on or off, Blinn-Phong, attenuation, texture, shading model, wireframe) and
//! cached by [`PipelineKey`]; [`GpuRenderer::generic`] switches to one pipeline that reads
//! the counts at run time and evaluates every term, for comparison.
//!
//! ```no_run
//! use ilumina_shading_gpu::prelude::*;
//!
//! let scene = Scene::builder()
//!     .size(320, 240)
//!     .light(PointLight::at(Vec3::new(-5.0, -5.0, 5.0)))
//!     .object(Object::new(mesh::primitives::cube(Vec3::ONE), Material::default(), Mat4::IDENTITY))
//!     .build()?;
//! let mut gpu = GpuRenderer::new()?; // GpuError::NoAdapter without a GPU or lavapipe
//! let image = gpu.render(&scene)?;
//! # let _ = image;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Headless by default (render to a texture, read back with 256-byte row alignment); a
//! windowed program uses [`GpuRenderer::with_context`], [`GpuRenderer::prepare`] and
//! [`GpuRenderer::encode`] into its surface's texture.
// A pure function or a constructor whose result is dropped is a bug: the lints keep them marked.
#![warn(clippy::must_use_candidate, clippy::return_self_not_must_use)]

mod compare;
mod context;
mod frame;
mod layout;
mod pipelines;
mod prepare;
mod renderer;
pub mod shaders;
mod targets;

/// What a program that renders on the GPU needs, in one `use ilumina_shading_gpu::prelude::*;`:
/// the scene crate's [prelude](scene::prelude) and the renderer's types.
pub mod prelude {
    pub use crate::scene::prelude::*;
    pub use crate::{GpuError, GpuRenderer, GpuScene};
}

pub use compare::ShadeCase;
pub use context::{check_limit, GpuContext, GpuError};
pub use pipelines::PipelineKey;
pub use prepare::{memory_estimate, GpuScene, GPU_DRAW_BYTES};
pub use renderer::GpuRenderer;
pub use targets::{COLOR_FORMAT, DEPTH_FORMAT};

/// The scene crate this renderer reads (ilumina-scene), re-exported so that a user needs one
/// dependency and both agree on its version.
pub use scene;

/// glam, whose vectors and matrices the whole API takes (the scene crate's), one path deep.
pub use scene::glam;

/// The environment variable that turns "skipped: no adapter" into a test failure (CI sets it).
pub const REQUIRE_ADAPTER_VARIABLE: &str = "ILUMINA_REQUIRE_GPU";

/// For tests: a renderer, or `None` after printing "skipped: no adapter" loudly, or a panic
/// when [`REQUIRE_ADAPTER_VARIABLE`] is set (so CI cannot skip the GPU tests). Public for the
/// workspace's cross-crate tests only, so hidden from the documented API.
#[doc(hidden)]
#[must_use]
pub fn renderer_for_tests() -> Option<GpuRenderer> {
    match GpuRenderer::new() {
        Ok(renderer) => {
            eprintln!("GPU tests on {}", renderer.context().describe());
            Some(renderer)
        }
        Err(error) => {
            if std::env::var_os(REQUIRE_ADAPTER_VARIABLE).is_some_and(|v| v != "0" && !v.is_empty()) {
                panic!("{REQUIRE_ADAPTER_VARIABLE} is set but the GPU renderer is unavailable: {error}");
            }
            eprintln!("\n*** skipped: no adapter ({error}) ***\n");
            None
        }
    }
}

/// The README's examples, compiled and run as doctests (the README is the package's front page).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
