//! The one table of what runs a frame: its path (strip by strip, or through a visibility
//! buffer) and its kernels, picked from the frame's shading model, precision, attributes
//! (texture or not), wireframe and the lighting terms the scene needs. Only those terms are
//! compiled into a kernel (const generics), so a scene without spots or specular runs code
//! without them.

use lighting_math::Terms;
use scene::Shading;

use crate::model::{ADAPTIVE, FLAT, GOURAUD, PHONG};
use crate::shade::{shade_band, shade_band_f64, shade_visible, Kernel, VisiblePass};
use crate::strip::{forward_strip, StripKernel};
use crate::vertex::Precision;
use crate::Pixel;

/// What picks a frame's path and kernels.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameKey {
    /// The scene's model, or [`Shading::Adaptive`] where objects differ (each triangle then
    /// says how it is shaded).
    pub model: Shading,
    /// The arithmetic of the equation.
    pub precision: Precision,
    /// Whether any part has a texture.
    pub textured: bool,
    /// Whether triangles are drawn as their edges.
    pub wireframe: bool,
    /// The terms of the equation the kernels compile in.
    pub terms: Terms,
    /// Whether the strip path may be taken (else every frame goes through the visibility
    /// buffer: the renderer's tests compare the two).
    pub strips: bool,
}

/// The two ways a frame reaches its pixels.
pub(crate) enum FramePath<P> {
    /// Strip by strip (`strip.rs`): flat, Gouraud and (in f32) adaptive or mixed frames,
    /// without a texture or wireframe. The setup stage only bins the mesh triangles by strip;
    /// each strip sets its triangles up and shades them as it rasterizes, keeping no triangle
    /// list; a mixed frame's strip keeps its per-pixel triangles for `per_pixel`.
    Strips {
        /// The strip kernel.
        kernel: StripKernel<P>,
        /// A mixed frame's second pass over each strip's per-pixel triangles.
        per_pixel: Option<VisiblePass<P>>,
    },
    /// Through a visibility buffer: triangles set up and binned by band (`assemble.rs`), each
    /// band rasterized into triangle ids and `deferred` shading each covered pixel once.
    VisibilityBuffer {
        /// The per-pixel pass over the ids.
        deferred: Kernel<P>,
    },
}

impl<P> FramePath<P> {
    /// Whether the frame is drawn strip by strip.
    pub fn is_strips(&self) -> bool {
        matches!(self, FramePath::Strips { .. })
    }
}

/// The path and kernels of a frame of `key`.
pub(crate) fn frame_path<P: Pixel>(key: &FrameKey) -> FramePath<P> {
    let FrameKey { model, precision, textured, wireframe, terms, strips } = *key;
    match (model, textured, wireframe) {
        (Shading::Flat, false, false) if strips => {
            FramePath::Strips { kernel: forward_strip::<P, FLAT>, per_pixel: None }
        }
        (Shading::Gouraud, false, false) if strips => {
            FramePath::Strips { kernel: forward_strip::<P, GOURAUD>, per_pixel: None }
        }
        // The f64 kernel shades every pixel itself.
        (Shading::Adaptive, false, false) if strips && precision == Precision::F32 => {
            FramePath::Strips { kernel: forward_strip::<P, ADAPTIVE>, per_pixel: Some(visible_pass(terms)) }
        }
        _ => FramePath::VisibilityBuffer { deferred: deferred_kernel(precision, model, textured, terms) },
    }
}

/// A mixed strip's second pass for the terms the scene needs.
fn visible_pass<P: Pixel>(terms: Terms) -> VisiblePass<P> {
    match (terms.specular, terms.attenuation, terms.blinn) {
        (false, false, _) => shade_visible::<P, false, false, false>,
        (false, true, _) => shade_visible::<P, false, true, false>,
        (true, false, false) => shade_visible::<P, true, false, false>,
        (true, true, false) => shade_visible::<P, true, true, false>,
        (true, false, true) => shade_visible::<P, true, false, true>,
        (true, true, true) => shade_visible::<P, true, true, true>,
    }
}

/// The per-pixel pass for a precision, a model, texturing and the terms the scene needs.
fn deferred_kernel<P: Pixel>(precision: Precision, model: Shading, texture: bool, terms: Terms) -> Kernel<P> {
    macro_rules! pick {
        ($m:expr, $t:expr) => {
            match (terms.specular, terms.attenuation, terms.blinn) {
                (false, false, _) => shade_band::<P, $m, $t, false, false, false>,
                (false, true, _) => shade_band::<P, $m, $t, false, true, false>,
                (true, false, false) => shade_band::<P, $m, $t, true, false, false>,
                (true, true, false) => shade_band::<P, $m, $t, true, true, false>,
                (true, false, true) => shade_band::<P, $m, $t, true, false, true>,
                (true, true, true) => shade_band::<P, $m, $t, true, true, true>,
            }
        };
    }
    if precision == Precision::F64 && model.is_per_pixel() {
        return shade_band_f64::<P>;
    }
    match (model, texture) {
        // Flat and Gouraud evaluate no equation per pixel: no terms to specialise.
        (Shading::Flat, false) => shade_band::<P, FLAT, false, false, false, false>,
        (Shading::Flat, true) => shade_band::<P, FLAT, true, false, false, false>,
        (Shading::Gouraud, false) => shade_band::<P, GOURAUD, false, false, false, false>,
        (Shading::Gouraud, true) => shade_band::<P, GOURAUD, true, false, false, false>,
        (Shading::Adaptive, false) => pick!(ADAPTIVE, false),
        (Shading::Adaptive, true) => pick!(ADAPTIVE, true),
        // Phong (and a model this crate does not know yet).
        (_, false) => pick!(PHONG, false),
        (_, true) => pick!(PHONG, true),
    }
}
