//! What each shading model needs of the stages: the `MODEL` constant its kernels are compiled
//! for, the corner attributes its triangles keep, whether its vertices are lit, and the corner
//! colors it interpolates. The stages ask here rather than match on [`Shading`] themselves;
//! which path and kernels run a model is the table in `kernels.rs`. A model this crate does
//! not know yet ([`Shading`] is `#[non_exhaustive]`) is drawn as Phong.

use glam::{Vec2, Vec3};
use lighting_math::{Material, PerPixelRegions, SurfacePoint};
use scene::{FlatSource, Object, Part, Shading};

use crate::clip::{ClipVertex, MAX_ATTRIBUTES};
use crate::vertex::layout::{self, COLOR, LIT, POSITION, UV};
use crate::vertex::{surface_color, Lighting, VertexScratch};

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
        ADAPTIVE => Shading::Adaptive,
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

/// Whether a part's emission `E` is part of its lit colors (vertices, faces, pixels): where
/// no texture multiplies the lit color and no emission texture `E`. Elsewhere the textured
/// kernel adds `E` (times its texture) after the texture has multiplied the rest.
#[inline]
pub(crate) fn folds_emission(part: &Part) -> bool {
    part.texture.is_none() && part.emission_texture.is_none()
}

/// The material a part's vertices, faces and pixels are lit with: its own, without `E`
/// where the kernel adds `E` after the texture ([`folds_emission`]).
#[inline]
pub(crate) fn lit_material(part: &Part) -> Material {
    if folds_emission(part) {
        part.material
    } else {
        part.material.without_emission()
    }
}

/// The lit vertex colors of a triangle's side: the back ones of a two-sided part's back face.
#[inline(always)]
pub(crate) fn lit_colors(scratch: &VertexScratch, back: bool) -> &[Vec3] {
    if back {
        &scratch.lit_back
    } else {
        &scratch.lit
    }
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
            Shading::Gouraud => COLOR,
            Shading::Flat => UV,
            // Phong, adaptive.
            _ => POSITION,
        };
        let end = match shading {
            // Every attribute, the texture coordinates kept (unused) where not textured.
            Shading::Adaptive => LIT + 3,
            _ if textured => UV + 2,
            _ => UV,
        };
        Self { first, len: end - first }
    }

    /// Floats per triangle (three corners).
    #[inline(always)]
    pub fn stride(self) -> usize {
        3 * self.len
    }
}

/// Asks the CPU to bring in what [`triangle_vertices`] reads of vertex `v` for `shading`
/// (a hint, no effect on results).
#[inline(always)]
pub(crate) fn prefetch_vertex(scratch: &VertexScratch, v: usize, shading: Shading) {
    if let (Some(clip), Some(screen), Some(outcode)) =
        (scratch.clip.get(v), scratch.screen.get(v), scratch.outcodes.get(v))
    {
        crate::simd::prefetch_lines(clip);
        crate::simd::prefetch_lines(screen);
        crate::simd::prefetch_lines(outcode);
    }
    match shading {
        Shading::Gouraud => {
            if let Some(lit) = scratch.lit.get(v) {
                crate::simd::prefetch_lines(lit);
            }
        }
        Shading::Flat => {}
        // Phong, adaptive.
        _ => {
            if let (Some(world), Some(normal)) = (scratch.world.get(v), scratch.normals.get(v)) {
                crate::simd::prefetch_lines(world);
                crate::simd::prefetch_lines(normal);
            }
            if shading == Shading::Adaptive {
                if let Some(lit) = scratch.lit.get(v) {
                    crate::simd::prefetch_lines(lit);
                }
            }
        }
    }
}

/// The three clip vertices of a triangle, with the attributes `shading` needs (adaptive: as
/// Phong; [`interpolation`] says whether its lit colors replace the surface colors). `back`:
/// a back face of a two-sided part, lit with its negated normals.
#[inline(always)]
pub(crate) fn triangle_vertices(
    object: &Object,
    scratch: &VertexScratch,
    corners: [usize; 3],
    shading: Shading,
    back: bool,
) -> [ClipVertex; 3] {
    // The side's lit colors and the normals' sign, once for the three corners.
    let (lit, sign) = if back { (&scratch.lit_back, -1.0) } else { (&scratch.lit, 1.0) };
    let uvs = object.mesh.uvs.as_deref();
    let mut out = [ClipVertex::default(); 3];
    for (k, &v) in corners.iter().enumerate() {
        let mut a = [0.0f32; MAX_ATTRIBUTES];
        match shading {
            Shading::Gouraud => {
                a[layout::COLOR..layout::COLOR + 3].copy_from_slice(&lit[v].to_array());
            }
            Shading::Flat => {}
            // Phong, adaptive.
            _ => {
                a[layout::POSITION..layout::POSITION + 3].copy_from_slice(&scratch.world[v].to_array());
                a[layout::NORMAL..layout::NORMAL + 3]
                    .copy_from_slice(&(scratch.normals[v] * sign).to_array());
                a[layout::COLOR..layout::COLOR + 3].copy_from_slice(&surface_color(object, v).to_array());
            }
        }
        if let Some(uvs) = uvs {
            let uv: Vec2 = uvs[v];
            a[layout::UV] = uv.x;
            a[layout::UV + 1] = uv.y;
        }
        out[k] = ClipVertex { clip: scratch.clip[v], attributes: a };
    }
    out
}

/// A flat-shaded triangle's color (zero for the other models): its provoking vertex's lit
/// color, or the equation at its centroid (`back`: with the negated face normal).
pub(crate) fn flat_color(
    object: &Object,
    scratch: &VertexScratch,
    (corners, back): ([usize; 3], bool),
    material: &Material,
    (shading, flat_source): (Shading, FlatSource),
    lighting: &Lighting,
) -> Vec3 {
    match (shading, flat_source) {
        (Shading::Flat, FlatSource::Provoking) => {
            // OpenGL's provoking vertex is the last one.
            lit_colors(scratch, back)[corners[2]]
        }
        (Shading::Flat, FlatSource::Centroid) => {
            let normals = object.mesh.normals.is_some().then(|| corners.map(|v| scratch.normals[v]));
            let (centroid, normal) = mesh::centroid_face(corners.map(|v| scratch.world[v]), normals);
            let normal = if back { -normal } else { normal };
            let color = corners.iter().map(|&v| surface_color(object, v)).sum::<Vec3>() / 3.0;
            lighting.shade(material, SurfacePoint::new(centroid, normal, color))
        }
        _ => Vec3::ZERO,
    }
}

/// How a triangle of a frame of several models (or an adaptive one) is shaded: the corner
/// colors it interpolates (`None`: none, it is shaded per pixel everywhere) and where it is
/// shaded per pixel instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interpolation {
    /// The lit corner colors, where some of the triangle interpolates them.
    pub lit: Option<[Vec3; 3]>,
    /// Where it is shaded per pixel (in the mesh's corner order).
    pub regions: PerPixelRegions,
}

impl Interpolation {
    /// Per pixel everywhere.
    pub const PER_PIXEL: Interpolation = Interpolation { lit: None, regions: PerPixelRegions::ALL };

    /// Interpolated everywhere.
    pub fn everywhere(lit: [Vec3; 3]) -> Self {
        Interpolation { lit: Some(lit), regions: PerPixelRegions::NONE }
    }
}

/// How a triangle of an object drawn with `shading` in a frame of several models (or an
/// adaptive one) is shaded: Gouraud's lit corners, a flat triangle's one color three times,
/// and for [`Shading::Adaptive`] the lit corners wherever [`lighting_math::gouraud_regions`]
/// keeps Gouraud within `budget`; Phong everywhere per pixel.
#[allow(clippy::too_many_arguments)]
pub(crate) fn interpolation(
    object: &Object,
    scratch: &VertexScratch,
    (corners, back): ([usize; 3], bool),
    material: &Material,
    (shading, flat_source): (Shading, FlatSource),
    specular: lighting_math::SpecularModel,
    budget: f32,
    lighting: &Lighting,
) -> Interpolation {
    match shading {
        Shading::Gouraud => Interpolation::everywhere(corners.map(|v| lit_colors(scratch, back)[v])),
        Shading::Flat => {
            let color =
                flat_color(object, scratch, (corners, back), material, (shading, flat_source), lighting);
            Interpolation::everywhere([color; 3])
        }
        Shading::Adaptive => {
            // Bounded with the normals the triangle is lit with (negated on a two-sided back face).
            let triangle = lighting_math::ShadedTriangle {
                positions: corners.map(|v| scratch.world[v]),
                normals: corners.map(|v| material.facing_normal(scratch.normals[v], back)),
                colors: corners.map(|v| surface_color(object, v)),
            };
            let frame = lighting.frame;
            let regions = lighting_math::gouraud_regions(
                &triangle,
                material,
                &frame.lights,
                specular,
                frame.view,
                budget,
            );
            let lit = (!regions.is_all()).then(|| corners.map(|v| lit_colors(scratch, back)[v]));
            Interpolation { lit, regions }
        }
        // Phong.
        _ => Interpolation::PER_PIXEL,
    }
}
