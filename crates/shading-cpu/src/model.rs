//! What each shading model needs of the stages: the corner attributes its triangles keep,
//! whether its vertices are lit, and the `MODEL` constant its kernels are compiled for. The
//! stages ask here rather than match on [`Shading`] themselves; which kernels run a model is
//! the table in `kernels.rs`.

use scene::{FlatSource, Shading};

use crate::vertex::layout::{COLOR, POSITION, UV};

/// [`Shading::Flat`] as the kernels' `MODEL` parameter (stable Rust has no enum const
/// parameters): the triangle's color.
pub(crate) const FLAT: u8 = Shading::Flat as u8;
/// [`Shading::Gouraud`]: the interpolated vertex color.
pub(crate) const GOURAUD: u8 = Shading::Gouraud as u8;
/// [`Shading::Phong`]: the equation per pixel.
pub(crate) const PHONG: u8 = Shading::Phong as u8;
/// [`Shading::Adaptive`] (and frames of several models): per triangle, Phong or the
/// interpolated corner colors.
pub(crate) const ADAPTIVE: u8 = Shading::Adaptive as u8;

/// The corner attributes a kernel of `model` reads: a constant once the kernel is
/// instantiated, so that its attribute reads compile to fixed offsets.
#[inline(always)]
pub(crate) fn window(model: u8, textured: bool) -> AttributeWindow {
    let shading = match model {
        FLAT => Shading::Flat,
        GOURAUD => Shading::Gouraud,
        _ => Shading::Phong,
    };
    AttributeWindow::of(shading, textured)
}

/// Whether an object of `shading` is lit at its vertices before setup (Gouraud, adaptive's
/// interpolated triangles, flat from the provoking vertex).
pub(crate) fn lights_vertices(shading: Shading, flat_source: FlatSource) -> bool {
    matches!(
        (shading, flat_source),
        (Shading::Gouraud | Shading::Adaptive, _) | (Shading::Flat, FlatSource::Provoking)
    )
}

/// The attributes a frame keeps of each corner: `first..first + len` of the
/// [`layout`](crate::vertex::layout) (Phong: position, normal, color; Gouraud: the lit color;
/// flat: none; each with the texture coordinates where the scene has a texture).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct AttributeWindow {
    /// The first attribute kept.
    pub first: usize,
    /// How many are kept.
    pub len: usize,
}

impl AttributeWindow {
    /// The window `shading` reads, with the texture coordinates where `textured`.
    #[inline(always)]
    pub fn of(shading: Shading, textured: bool) -> Self {
        let first = match shading {
            Shading::Phong | Shading::Adaptive => POSITION,
            Shading::Gouraud => COLOR,
            Shading::Flat => UV,
        };
        let end = if textured { UV + 2 } else { UV };
        Self { first, len: end - first }
    }

    /// Floats per triangle (three corners).
    #[inline(always)]
    pub fn stride(self) -> usize {
        3 * self.len
    }
}
