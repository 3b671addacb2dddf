//! # ilumina-lighting-math
//!
//! The Phong lighting model of classic local illumination, as pure functions and types:
//! the four light types (ambient, point, directional, spot), materials, the Phong and
//! Blinn-Phong specular terms, distance attenuation and spot cones. This crate is the
//! single source of truth of ilumina: the CPU and GPU renderers are tested against it.
//!
//! Everything is generic over the vector type, so the same code runs in `f32`
//! ([`glam::Vec3`], the default) and in `f64` ([`glam::DVec3`], the reference).
//!
//! ## The lighting equation
//!
//! At a surface point `p` with unit normal `n`, seen from the eye `e`, with material
//! (`Ka`, `Kd`, `Ks`, shininess `α`) and surface color `C` (vertex color, texture sample
//! or the object's color; `(1,1,1)` when none):
//!
//! ```text
//! I = E + C ⊙ ( Σ_lights Ka ⊙ La
//!             + Σ_lights f_att · f_spot · ( Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S ) )
//! ```
//!
//! `⊙` multiplies R, G and B separately (`*` between two vectors here). Per light:
//!
//! | symbol | meaning | function |
//! |---|---|---|
//! | `l` | unit vector from `p` to the light: `normalize(P − p)` (point, spot), `−normalize(direction)` (directional) | [`direction_to_light`] |
//! | `d` | `‖P − p‖` | [`length`] |
//! | `f_att` | `1 / (kc + kl·d + kq·d²)` for point and spot lights, `1` otherwise; `Ka ⊙ La` is never attenuated | [`attenuation`] |
//! | `v` | `normalize(e − p)`; the infinite viewer: `normalize(e − target)` everywhere | [`direction_to_eye`], [`Eye::direction_from`] |
//! | `S` (Phong) | `r = 2(n·l)n − l`, `S = max(v·r, 0)^α` | [`specular_factor`], [`reflect`] |
//! | `S` (Blinn-Phong) | `h = normalize(l + v)`, `S = max(n·h, 0)^α` | [`specular_factor`] |
//! | `f_spot` | `0` where `cosθ < cos(cutoff)`, else `ramp · max(cosθ, 0)^exponent`, `cosθ = dot(−l, s)`, `ramp = clamp((cosθ − cos(cutoff)) / (cos(inner) − cos(cutoff)), 0, 1)` and `1` when `inner = cutoff` | [`spot_factor`] |
//! | `Kd ⊙ Ld · max(n·l, 0)` | the diffuse term | [`diffuse`] |
//! | `Ks ⊙ Ls · S` | the specular term, zero wherever `n·l ≤ 0` | [`specular`] |
//! | `E` | the material's emission, added once: not attenuated, not multiplied by `C`, lit by no light | [`Material::emission`] |
//! | `I` | the whole sum | [`shade`], [`LightSet::shade_with`]; term by term: [`explain`] |
//!
//! `x^0 = 1` for every `x ≥ 0`, including `0` ([`power`]). Nothing is clamped here: an
//! 8-bit image clamps at output ([`quantize_8bit`]: `floor(255·c + 0.5)`), sRGB is optional
//! ([`srgb_encode`]).
//!
//! ## Emission, two-sided lighting and the infinite viewer
//!
//! The rest of OpenGL 1.x's fixed-function model, which real files carry (glTF, MTL). A
//! renderer that meets none of them in a scene runs none of their code.
//!
//! | part | OpenGL | rule | here |
//! |---|---|---|---|
//! | emission `E` | `GL_EMISSION` | `I = E + C ⊙ (…)`: added once, after the surface colour (and a texture sample, which is part of `C`) multiplies the rest | [`Material::emission`] |
//! | two-sided lighting | `GL_LIGHT_MODEL_TWO_SIDE` | a back face (clockwise on screen, OpenGL's `glFrontFace(GL_CCW)`) of a two-sided material is lit with `−n`: per vertex in Gouraud, per pixel in Phong, the negated face normal in flat | [`Material::two_sided`], [`Material::facing_normal`] |
//! | infinite viewer | `GL_LIGHT_MODEL_LOCAL_VIEWER = GL_FALSE` | `v = normalize(e − target)` at every point instead of `normalize(e − p)`; where `e = target`, `v = n` (the rule of the eye at `p`) | [`Viewer`], [`Eye`] |
//!
//! The [Gouraud error bound](interpolation) covers all three: `E` is the same at every
//! point, so interpolating it adds no error; a two-sided back face is bounded with the
//! negated normals it is lit with; and under the infinite viewer `v` is constant, so its
//! terms have no slope or curvature from `v` and the bound is tighter, never looser.
//!
//! ## Defined at the extremes
//!
//! Every function returns a finite color for every finite input in the domain:
//!
//! - a zero or non-finite normal gives ambient only ([`shade`]);
//! - `d = 0` (the light exactly at `p`) gives `l = n`; the denominator of `f_att` is never
//!   below [`ATTENUATION_FLOOR`] (`1e-6`), so `kc = 0` cannot divide by zero;
//! - the eye exactly at `p` gives `v = n`;
//! - `α` from `0` to `1e6` ([`MAX_SHININESS`]); `d` up to `1e30` and beyond: lengths are
//!   computed by [`length`] and [`normalize`] without forming an overflowing `d²`, and a zero
//!   attenuation coefficient is skipped so `0·∞` never appears;
//! - the sums and products saturate at the largest finite value ([`Vector3::saturate`]): a
//!   color of `3e38` lit by several lights, or `Kd ⊙ Ld` beyond `f32::MAX`, gives
//!   `f32::MAX`, never an infinity, and so never the NaN of `0 · ∞`;
//! - the infinite viewer with `e = target` (no view axis) gives `v = n`;
//! - constructors reject a NaN or infinite number, a negative color (an emission too), attenuation coefficients
//!   below zero or all zero, `shininess < 0`, `cutoff` outside `(0°, 90°]` and `inner > cutoff`
//!   with a [`ParameterError`] naming the parameter.
//!
//! ## The domain the tests cover, and the f32 bound
//!
//! The property tests draw colors in `[0, 10]`, positions in `[−100, 100]³`, attenuation
//! coefficients in `[0, 10]`, shininess in `[0, 1e6]` and cutoffs in `(0°, 90°]`. Over it the
//! `f32` result stays within `|I₃₂ − I₆₄| ≤ 2e-4 · (1 + α) · (1 + |I₆₄|)` channel by channel
//! (the `(1 + α)` is the condition number of `x^α`: an `f32` rounding of `v·r` is amplified
//! `α` times). See the crate README for the measured figures.
//!
//! ## Example: the lesson's light on the lesson's cube
//!
//! ```
//! use ilumina_lighting_math::glam::Vec3;
//! use ilumina_lighting_math::*;
//! let light = PointLight::new(
//!     Vec3::new(-5.0, -5.0, 5.0),
//!     LightColors::all(Vec3::ONE),
//!     Attenuation::new(0.0001, 0.03, 0.01)?,
//! )?;
//! let material = Material::new(Vec3::splat(0.2), Vec3::new(0.9, 0.5, 0.5), Vec3::ONE, 100.0)?;
//! let eye = Vec3::new(3.0 * std::f32::consts::FRAC_PI_4.sin(), 3.0 * std::f32::consts::FRAC_PI_4.cos(), 2.0);
//! // The centre of the top face (z = +0.5).
//! let top = SurfacePoint::new(Vec3::new(0.0, 0.0, 0.5), Vec3::Z, Vec3::ONE);
//! let i = shade(&material, &[light.into()], SpecularModel::Phong, top, eye);
//! assert!(i.x > i.y && i.is_finite());
//! # Ok::<(), ilumina_lighting_math::ParameterError>(())
//! ```
//!
//! ## Features
//!
//! `std` (default) uses the standard library's float functions; without it the crate is
//! `no_std` (it needs `alloc` for [`LightSet`]) and uses `libm`.
#![cfg_attr(not(feature = "std"), no_std)]
// A pure function or a constructor whose result is dropped is a bug: the lints keep them marked.
#![warn(clippy::must_use_candidate, clippy::return_self_not_must_use)]

extern crate alloc;

mod color;
mod error;
mod explain;
pub mod interpolation;
mod light;
mod light_set;
mod material;
mod one_light;
mod real;
mod regions;
mod shade;
mod terms;
mod vector;
mod viewer;

pub use color::{clamp_color, quantize_8bit, srgb_decode, srgb_encode};
pub use error::{Parameter, ParameterError};
pub use explain::{explain, Explanation, LightKind, LightTerm};
pub use interpolation::{
    gouraud_error_bound, gouraud_regions, gouraud_suffices, gouraud_within, refined_gouraud_error_bound,
    subdivided_regions, ShadedTriangle, DEFAULT_ERROR_BUDGET,
};
pub use light::{
    AmbientLight, Attenuation, DirectionalLight, Light, LightColors, PointLight, SpotCone, SpotLight,
};
pub use light_set::{LightSet, LightSummary, Terms};
pub use material::{Material, MAX_SHININESS};
pub use real::{convert, Real, Vector3};
pub use regions::{GridCell, PerPixelRegions};
pub use shade::{ambient_term, is_degenerate_normal, light_contribution, shade, SurfacePoint};

/// glam, whose vectors the whole API takes: depend on this crate alone and use `glam` from it.
pub use glam;
pub use terms::{
    attenuation, diffuse, direction_to_eye, direction_to_light, power, reflect, specular, specular_factor,
    spot_factor, SpecularModel, ATTENUATION_FLOOR,
};
pub use vector::{length, normalize, normalize_and_length};
pub use viewer::{Eye, Viewer};

/// What a program that lights points needs, in one `use ilumina_lighting_math::prelude::*;`:
/// the light and material types, [`shade`], and glam's `Vec3` and `DVec3`.
pub mod prelude {
    pub use crate::glam::{DVec3, Vec3};
    pub use crate::{
        shade, AmbientLight, Attenuation, DirectionalLight, Eye, Light, LightColors, Material,
        ParameterError, PointLight, SpecularModel, SpotCone, SpotLight, SurfacePoint, Viewer,
    };
}

/// The README's examples, compiled and run as doctests (the README is the package's front page).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
