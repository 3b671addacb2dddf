//! How far Gouraud shading can be from Phong shading on one triangle: an upper bound on
//! `|I_gouraud(p) − I_phong(p)|` over the triangle, from which the `adaptive` model decides
//! per triangle whether per-vertex interpolation is good enough ([`gouraud_error_bound`];
//! [`refined_gouraud_error_bound`] sharpens it by subdividing the triangle, and
//! [`gouraud_within`], the renderers' decision, takes the cheapest of the two that settles it;
//! [`gouraud_regions`] says where on a triangle it does not, sub-triangle by sub-triangle, and
//! [`subdivided_regions`] where, of those, interpolating `F` at the sub-triangle's own corners
//! is).
//!
//! ## The setting
//!
//! Both models see a triangle with corners `p₀, p₁, p₂`, vertex normals `n₀, n₁, n₂` (unit or
//! zero) and surface colours `C₀, C₁, C₂`, and interpolate with the same (perspective-correct)
//! barycentric weights `bᵢ` of the surface point `p = Σ bᵢ pᵢ`:
//!
//! - Gouraud: `G(p) = Σ bᵢ F(pᵢ)`, the lit colours of the corners interpolated;
//! - Phong: `F(p) = C(p) ⊙ I(p, normalize(m(p)))`, with `m(p) = Σ bᵢ nᵢ` and `C(p) = Σ bᵢ Cᵢ`.
//!
//! At the corners the two agree, so `G − F` is the error of linear interpolation of `F`
//! over the triangle. A texture multiplies both by the same sample in `[0, 1]`, and the
//! 8-bit output clamps both: neither can make the difference larger.
//!
//! ## The bound
//!
//! Where `F` is smooth (its gradient Lipschitz) over the triangle, Taylor's theorem around
//! `p` and `Σ bᵢ (pᵢ − p) = 0` give, for any centre `c`,
//!
//! ```text
//! |G(p) − F(p)| ≤ ½ · M₂ · Σ bᵢ |pᵢ − p|²  ≤  ½ · M₂ · R²,   R = maxᵢ |pᵢ − c|,
//! ```
//!
//! where `M₂` bounds the second derivative of `F` along any unit direction in the
//! triangle's plane, anywhere on it (`Σ bᵢ|pᵢ − p|² = Σ bᵢ|pᵢ − c|² − |p − c|²`). This module
//! takes `c` at the centroid and bounds `M₂` by the chain and product rules from bounds on
//! each factor's value, slope and curvature over the triangle (a "jet": sup of `|f|`,
//! `|f′|`, `|f″|`), light by light (the terms add, so do their errors):
//!
//! | factor | slope | curvature | assumes |
//! |---|---|---|---|
//! | `n = m/‖m‖` | `g/m₋` | `(2/√3)·g²/m₋²` | `m₋ = minᵢ nᵢ·n(c) > 0`; `g` the largest change of `m` per unit length |
//! | `l` (point, spot) | `1/d₋` | `(2/√3)/d₋²` | the light at least `d₋ = ‖P − c‖ − R > 0` from the triangle |
//! | `v` | `1/e₋` | `(2/√3)/e₋²` | the eye at least `e₋ = ‖e − c‖ − R > 0` away |
//! | `f_att = 1/q(d)` | `q′(d₊)/q(d₋)²` | `2q′(d₊)²/q(d₋)³ + (2kq + q′(d₊)/d₋)/q(d₋)²` | `q(d₋) ≥` the floor |
//! | `x^α` | `α·x^(α−1)·x′` | `α|α−1|·x^(α−2)·x′² + α·x^(α−1)·x″` | `x > 0`, or `α ≥ 2` (C¹ across 0) |
//!
//! (`(2/√3)` is the largest curvature of a normalized linear function per unit slope: for
//! `u` linear, `|(u/‖u‖)″|² = (4a²b² + b⁴)/‖u‖⁴` with `a`, `b` the parts of `u′` along and
//! across `u`, at most `4/3 · ‖u′‖⁴/‖u‖⁴`.) `n·l`, `cosθ = −l·s` and the specular cosine
//! `v·r` (or `n·h`) get their ranges over the triangle from their corner values and their
//! own curvature bound (`x(p) ≤ maxᵢ x(pᵢ) + ½ κ R²`), so a highlight between the corners is
//! seen. Where a factor is not smooth on the triangle (the terminator `n·l = 0` crosses it,
//! a spot's edge or ramp ends cross it, `α < 2` near `x = 0`, the light or the eye on it, a
//! normal that cancels), the light falls back to the range bound: both `G(p)` and `F(p)` lie
//! in `[0, sup F]`, so their difference is at most `sup F`.
//!
//! Emission, two-sided lighting and the infinite viewer: `E` is the same at every corner and
//! pixel, so it cancels from `G − F` and the bound ignores it; a back face of a two-sided
//! material is lit with its negated normals, and the caller passes those (the bound depends on
//! the normals it is given, nothing else); under the infinite viewer `v` is constant (a jet of
//! no slope and no curvature, the same `v` at every corner), so every specular term's jet is
//! at most what the local viewer's is.
//!
//! Colour channels use the largest of `Kd ⊙ Ld`, `Ks ⊙ Ls` and `C`, and the colour's
//! gradient as a vector (`(C·T)″ = C·T″ + 2C′·T′`). Everything is computed in `f64`.
//!
//! The bound holds for exact arithmetic. A renderer's own rounding comes on top:
//! [`gouraud_suffices`] keeps [`ROUNDING_RESERVE`] of the budget for it.

use alloc::vec::Vec;
use glam::DVec3;

use crate::{Eye, LightSet, Material, PerPixelRegions, Real, SpecularModel, ATTENUATION_FLOOR};

/// The default error budget of the `adaptive` model: one 8-bit step, `1/255`, in linear units.
pub const DEFAULT_ERROR_BUDGET: f32 = 1.0 / 255.0;

/// The share of the budget kept for the renderers' `f32` rounding (which the bound does not
/// cover): Gouraud is chosen where the bound is at most `(1 − 1/8)` of the budget.
pub const ROUNDING_RESERVE: f32 = 1.0 / 8.0;

/// `2/√3`: the largest curvature of `u/‖u‖` per `‖u′‖²/‖u‖²` for a linear `u`.
const NORMALIZE_CURVATURE: f64 = 1.154_700_538_379_251_5;

/// One triangle as both shading models see it, in the frame the lights and the eye are in.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadedTriangle {
    /// The corners `pᵢ`.
    pub positions: [glam::Vec3; 3],
    /// The vertex normals `nᵢ`, unit or zero (a zero normal is lit by ambient only).
    pub normals: [glam::Vec3; 3],
    /// The surface colours `Cᵢ` (vertex colours, or the object's colour three times).
    pub colors: [glam::Vec3; 3],
}

/// Whether Gouraud is within `budget` of Phong on a triangle whose
/// [`gouraud_error_bound`] is `bound`: `bound ≤ (1 −` [`ROUNDING_RESERVE`]`) · budget`.
#[inline]
#[must_use]
pub fn gouraud_suffices(bound: f32, budget: f32) -> bool {
    bound <= budget * (1.0 - ROUNDING_RESERVE)
}

/// An upper bound on `|Gouraud − Phong|` over `triangle` (linear units, every channel), lit
/// by `lights` with `material` and the `specular` model, seen from `eye` (a position, or an
/// infinite viewer's [`Eye`]; see the
/// [module docs](self) for the derivation). `f32::INFINITY` where nothing finite can be said
/// (a degenerate triangle, a non-finite input).
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// use ilumina_lighting_math::*;
/// let lights = LightSet::new(&[DirectionalLight::new(Vec3::NEG_Z, LightColors::direct(Vec3::ONE))?.into()]);
/// let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0)?;
/// // A flat triangle facing a directional light: the colour is constant, Gouraud is exact.
/// let flat = ShadedTriangle {
///     positions: [Vec3::ZERO, Vec3::X, Vec3::Y],
///     normals: [Vec3::Z; 3],
///     colors: [Vec3::ONE; 3],
/// };
/// let bound = gouraud_error_bound(&flat, &material, &lights, SpecularModel::Phong, Vec3::Z * 5.0);
/// assert_eq!(bound, 0.0);
/// # Ok::<(), ParameterError>(())
/// ```
#[must_use]
pub fn gouraud_error_bound(
    triangle: &ShadedTriangle,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: impl Into<Eye>,
) -> f32 {
    let eye: Eye<DVec3> = eye.into().convert();
    let corners = Corners::of(triangle);
    to_f32(analytic_bound(&corners, material, lights, specular, eye))
}

/// A bound as `f32`: NaN (no finite statement) becomes infinity.
fn to_f32(bound: f64) -> f32 {
    if bound.is_nan() {
        f32::INFINITY
    } else {
        bound as f32
    }
}

/// A triangle's corners in `f64`: positions, Phong's interpolated normals `m` (any length:
/// a sub-triangle's corners inside a triangle carry `m` there) and colours.
#[derive(Clone, Copy, Debug)]
struct Corners {
    positions: [DVec3; 3],
    normals: [DVec3; 3],
    colors: [DVec3; 3],
}

impl Corners {
    fn of(t: &ShadedTriangle) -> Corners {
        Corners {
            positions: t.positions.map(|p| p.as_dvec3()),
            normals: t.normals.map(|n| n.as_dvec3()),
            colors: t.colors.map(|c| c.as_dvec3()),
        }
    }

    /// The sub-triangle with corners at `vertices` of the grid of `k` segments an edge.
    fn sub(&self, k: u32, vertices: [(u32, u32); 3]) -> Corners {
        let [a, b, c] = vertices.map(|(i, j)| self.at(Grid::weights(k, i, j)));
        Corners { positions: [a.0, b.0, c.0], normals: [a.1, b.1, c.1], colors: [a.2, b.2, c.2] }
    }

    /// The point of barycentric weights `b`: every attribute interpolated.
    fn at(&self, b: [f64; 3]) -> (DVec3, DVec3, DVec3) {
        let mix = |v: &[DVec3; 3]| v[0] * b[0] + v[1] * b[1] + v[2] * b[2];
        (mix(&self.positions), mix(&self.normals), mix(&self.colors))
    }
}

/// The bound of the [module docs](self) on one triangle, in `f64` (NaN or infinity where
/// nothing finite can be said).
fn analytic_bound(
    corners: &Corners,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: Eye<DVec3>,
) -> f64 {
    let Some(geometry) = Geometry::new(corners, eye) else {
        return f64::INFINITY;
    };
    let kd = material.kd.as_dvec3();
    let ks = material.ks.as_dvec3();
    let shininess = material.shininess as f64;
    let has_specular = ks.max_element() > 0.0;
    // Each light's bound, from where it is seen and its `Kd ⊙ Ld`, `Ks ⊙ Ls`.
    let bound = |source, ld: glam::Vec3, ls: glam::Vec3| {
        let colors = (kd * ld.as_dvec3(), ks * ls.as_dvec3());
        geometry.light_bound(source, colors, specular, shininess, has_specular)
    };
    let mut total = 0.0;
    for light in &lights.points {
        let source = Source::positional(&geometry, light.position.as_dvec3(), &light.attenuation, None);
        total += bound(source, light.ld, light.ls);
    }
    for light in &lights.directionals {
        total += bound(Source::directional(-light.direction.as_dvec3()), light.ld, light.ls);
    }
    for light in &lights.spots {
        let cone = Some((light.direction.as_dvec3(), light.cone.convert::<f64>()));
        let source = Source::positional(&geometry, light.position.as_dvec3(), &light.attenuation, cone);
        total += bound(source, light.ld, light.ls);
    }
    total
}

/// The analytic bound sharpened by subdividing the triangle `levels` times (`k = 2^levels`
/// segments an edge, `k²` sub-triangles). `G_k`, the interpolation of Phong's `F` at the
/// grid's points, splits the difference in two, on each sub-triangle `Tⱼ`:
///
/// ```text
/// |G − F| ≤ |G − G_k| + |G_k − F| ≤ max over Tⱼ's corners |G − F|  +  B(Tⱼ)   on Tⱼ
/// ```
///
/// `G − G_k` is linear on each sub-triangle (both are), so it is largest at one of its
/// corners, grid points where `G_k = F` and the difference is computed exactly
/// (lighting-math's [`shade`](crate::shade), in `f64`); `G_k − F` is the sub-triangle's own
/// interpolation error, which [`gouraud_error_bound`]'s analytic bound `B` covers with a
/// radius `k` times smaller (the error shrinks as `R²`) and sups over a smaller piece. The
/// bound is the largest over the sub-triangles, and never above the analytic bound of the
/// whole triangle (the smaller of the two is returned); `levels = 0` is that bound.
#[must_use]
pub fn refined_gouraud_error_bound(
    triangle: &ShadedTriangle,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: impl Into<Eye>,
    levels: u32,
) -> f32 {
    let eye: Eye<DVec3> = eye.into().convert();
    let corners = Corners::of(triangle);
    let whole = analytic_bound(&corners, material, lights, specular, eye);
    if levels == 0 {
        return to_f32(whole);
    }
    let exact = Exact::new(&corners, material, lights, specular, eye);
    let grid = Grid::new(&exact, levels.min(6));
    let refined = grid.bound(material, lights, specular, f64::INFINITY);
    to_f32(if refined < whole { refined } else { whole })
}

/// Whether Gouraud is within `budget` of Phong on `triangle`, as the `adaptive` model decides:
/// [`gouraud_suffices`] of the cheapest bound that settles it. The analytic bound first
/// (one per triangle); where it does not suffice, at one, two and three levels of
/// subdivision ([`refined_gouraud_error_bound`]): the exact difference at the grid's points (above the
/// budget: per pixel, no bound can say otherwise), then the sub-triangles' bounds, stopping at
/// the first over the budget. Most triangles are settled by the first step; only those near
/// the budget pay for the others.
#[must_use]
pub fn gouraud_within(
    triangle: &ShadedTriangle,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: impl Into<Eye>,
    budget: f32,
) -> bool {
    let search = Search { material, lights, specular, budget };
    search.past_two_levels(&Corners::of(triangle), eye.into().convert(), true, |grid| {
        // A difference seen at a grid point: Gouraud is not within the budget there.
        search.suffices(grid.largest()) && search.regions(grid, true).is_none()
    })
}

/// Where on `triangle` Gouraud may not be within `budget` of Phong, sub-triangle by
/// sub-triangle ([`PerPixelRegions`]): none where [`gouraud_within`] keeps Gouraud, else each
/// of the 64 sub-triangles of three levels whose bound in [`refined_gouraud_error_bound`]
/// (its corners' exact difference plus its analytic bound) does not suffice, nor its parent's
/// of two levels (the 16 parents are bounded first, and only the children of those that do
/// not suffice). That bound is
/// of `|G − F|` on the sub-triangle with `G` the *whole* triangle's interpolation, so a
/// renderer may interpolate the triangle's lit corners wherever the regions say so, and
/// shade only the rest per pixel. `gouraud_regions(…).is_none()` is `gouraud_within(…)`.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// use ilumina_lighting_math::*;
/// // Lit from a directional light with one normal: Gouraud is exact everywhere.
/// let lights = LightSet::new(&[DirectionalLight::new(Vec3::NEG_Z, LightColors::direct(Vec3::ONE))?.into()]);
/// let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, 1.0)?;
/// let flat = ShadedTriangle {
///     positions: [Vec3::ZERO, Vec3::X, Vec3::Y],
///     normals: [Vec3::Z; 3],
///     colors: [Vec3::ONE; 3],
/// };
/// let eye = Vec3::Z * 5.0;
/// let regions = gouraud_regions(&flat, &material, &lights, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET);
/// assert!(regions.is_none());
/// // A point light on the triangle: nothing finite can be said, per pixel everywhere.
/// let on = LightSet::new(&[PointLight::new(Vec3::new(0.2, 0.2, 0.0), LightColors::direct(Vec3::ONE), Attenuation::NONE)?.into()]);
/// let regions = gouraud_regions(&flat, &material, &on, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET);
/// assert!(regions.is_all() && regions.per_pixel_at(0.3, 0.3));
/// # Ok::<(), ParameterError>(())
/// ```
#[must_use]
pub fn gouraud_regions(
    triangle: &ShadedTriangle,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: impl Into<Eye>,
    budget: f32,
) -> PerPixelRegions {
    let search = Search { material, lights, specular, budget };
    search.past_two_levels(&Corners::of(triangle), eye.into().convert(), PerPixelRegions::NONE, |grid| {
        search.regions(grid, false)
    })
}

/// Of a triangle's [`gouraud_regions`], those where Phong's `F` sampled at the
/// sub-triangle's own three corners and interpolated is within `budget` of `F`: the
/// sub-triangle's analytic bound alone ([`gouraud_error_bound`]'s, on the sub-triangle) suffices,
/// because its corners are now exact. A renderer lights the triangle's
/// [grid points](PerPixelRegions::grid_point) once and interpolates them there
/// ([`PerPixelRegions::cell_at`]), instead of evaluating the equation at every pixel; only the
/// rest of the triangle's regions is shaded per pixel.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// use ilumina_lighting_math::*;
/// // A tight highlight on a triangle of a unit sphere: per pixel everywhere on the whole
/// // triangle's corners, but its sub-triangles may interpolate their own lit corners in part.
/// let light = PointLight::new(Vec3::new(0.3, 0.3, 2.0), LightColors::all(Vec3::ONE), Attenuation::NONE)?;
/// let lights = LightSet::new(&[light.into()]);
/// let material = Material::new(Vec3::ZERO, Vec3::splat(0.5), Vec3::ONE, 60.0)?;
/// let corners = [Vec3::new(-0.1, -0.1, 1.0), Vec3::new(0.1, -0.1, 1.0), Vec3::new(0.0, 0.1, 1.0)];
/// let positions = corners.map(Vec3::normalize);
/// let triangle = ShadedTriangle { positions, normals: positions, colors: [Vec3::ONE; 3] };
/// let (eye, budget) = (Vec3::new(0.0, 0.0, 4.0), DEFAULT_ERROR_BUDGET);
/// let regions = gouraud_regions(&triangle, &material, &lights, SpecularModel::Phong, eye, budget);
/// let subdivided = subdivided_regions(&triangle, &material, &lights, SpecularModel::Phong, eye, budget);
/// assert!(regions.is_all() && subdivided.count() > 16 && !subdivided.is_all());
/// assert_eq!(subdivided.bits() & !regions.bits(), 0);
/// # Ok::<(), ParameterError>(())
/// ```
#[must_use]
pub fn subdivided_regions(
    triangle: &ShadedTriangle,
    material: &Material,
    lights: &LightSet,
    specular: SpecularModel,
    eye: impl Into<Eye>,
    budget: f32,
) -> PerPixelRegions {
    let eye: Eye = eye.into();
    let regions = gouraud_regions(triangle, material, lights, specular, eye, budget);
    if regions.is_none() {
        return regions;
    }
    let eye: Eye<DVec3> = eye.convert();
    let search = Search { material, lights, specular, budget };
    let corners = Corners::of(triangle);
    let k = PerPixelRegions::SEGMENTS;
    let mut subdivided = PerPixelRegions::NONE;
    for (i, j, beside) in Grid::cells(k) {
        let index = PerPixelRegions::index_of(i, j, beside);
        if !regions.contains(index) {
            continue;
        }
        let sub = corners.sub(k, Grid::vertices(i, j, beside, 1));
        if search.suffices(analytic_bound(&sub, material, lights, specular, eye)) {
            subdivided = subdivided.with(index);
        }
    }
    subdivided
}

/// The staged search of [`gouraud_within`] past the analytic bound.
struct Search<'a> {
    material: &'a Material,
    lights: &'a LightSet,
    specular: SpecularModel,
    budget: f32,
}

impl Search<'_> {
    /// Whether `bound` keeps Gouraud ([`gouraud_suffices`]; NaN does not).
    fn suffices(&self, bound: f64) -> bool {
        !bound.is_nan() && gouraud_suffices(to_f32(bound), self.budget)
    }

    /// The stages both decisions share: `settled` where the analytic bound or the grids of one
    /// and two levels keep Gouraud on the whole triangle, else `rest` of its three-level grid.
    fn past_two_levels<R>(
        &self,
        corners: &Corners,
        eye: Eye<DVec3>,
        settled: R,
        rest: impl FnOnce(&Grid) -> R,
    ) -> R {
        let (material, lights, specular) = (self.material, self.lights, self.specular);
        if self.suffices(analytic_bound(corners, material, lights, specular, eye)) {
            return settled;
        }
        let exact = Exact::new(corners, material, lights, specular, eye);
        if self.settles(&exact, 2) {
            return settled;
        }
        rest(&Grid::new(&exact, 3))
    }

    /// Whether the grids of one to `levels` levels settle Gouraud: at each, the exact
    /// difference at the grid's points (above the budget: no bound can keep Gouraud), then the
    /// sub-triangles' bounds, stopping at the first over the budget.
    fn settles(&self, exact: &Exact, levels: u32) -> bool {
        let (material, lights, specular) = (self.material, self.lights, self.specular);
        // What `gouraud_suffices` accepts, in f64 (a sub-triangle past it ends the search).
        let limit = f64::from(self.budget) * (1.0 - f64::from(ROUNDING_RESERVE));
        for levels in 1..=levels {
            let grid = Grid::new(exact, levels);
            if !self.suffices(grid.largest()) {
                return false;
            }
            if self.suffices(grid.bound(material, lights, specular, limit)) {
                return true;
            }
        }
        false
    }

    /// The regions of the third level's `grid` (`2^3` segments an edge) whose bound does not
    /// suffice, found from the second level down: a second-level sub-triangle whose own bound
    /// suffices keeps Gouraud on all of it (the bound holds at any level), so only the four
    /// children of the others are bounded. `first`: stop at the first region found.
    fn regions(&self, grid: &Grid, first: bool) -> PerPixelRegions {
        let (material, lights, specular) = (self.material, self.lights, self.specular);
        let mut regions = PerPixelRegions::NONE;
        // The second level's sub-triangles, on the third level's grid (every other point).
        for (i, j, beside) in Grid::cells(4) {
            let parent = Grid::vertices(2 * i, 2 * j, beside, 2);
            if self.suffices(grid.sub_bound(parent, material, lights, specular)) {
                continue;
            }
            // Its four children: three at its corners, and the one between them,
            // which points the other way.
            let children = if beside {
                [
                    (2 * i + 1, 2 * j, true),
                    (2 * i + 1, 2 * j + 1, true),
                    (2 * i, 2 * j + 1, true),
                    (2 * i + 1, 2 * j + 1, false),
                ]
            } else {
                [
                    (2 * i, 2 * j, false),
                    (2 * i + 1, 2 * j, false),
                    (2 * i, 2 * j + 1, false),
                    (2 * i, 2 * j, true),
                ]
            };
            for (ci, cj, flipped) in children {
                let vertices = Grid::vertices(ci, cj, flipped, 1);
                if !self.suffices(grid.sub_bound(vertices, material, lights, specular)) {
                    regions = regions.with(PerPixelRegions::index_of(ci, cj, flipped));
                    if first {
                        return regions;
                    }
                }
            }
        }
        regions
    }
}

/// A triangle's grid of `2^levels` segments an edge: `|G − F|` at each point, exactly.
struct Grid<'a> {
    exact: &'a Exact<'a>,
    k: u32,
    /// `|G − F|` (largest channel) at point `(i, j)`, row by row (`i` then `j ≤ k − i`).
    differences: Vec<f64>,
}

impl<'a> Grid<'a> {
    fn new(exact: &'a Exact<'a>, levels: u32) -> Self {
        let k = 1u32 << levels;
        let mut differences = Vec::with_capacity(((k + 1) * (k + 2) / 2) as usize);
        for i in 0..=k {
            for j in 0..=k - i {
                let corner = (i == 0 && j == 0) || i == k || j == k;
                differences.push(if corner { 0.0 } else { exact.difference(Self::weights(k, i, j)) });
            }
        }
        Grid { exact, k, differences }
    }

    fn weights(k: u32, i: u32, j: u32) -> [f64; 3] {
        [f64::from(k - i - j), f64::from(i), f64::from(j)].map(|x| x / f64::from(k))
    }

    fn at(&self, i: u32, j: u32) -> f64 {
        // Rows before `i` hold (k + 1) + k + … + (k − i + 2) points.
        let row = (i * (2 * self.k + 3 - i) / 2) as usize;
        self.differences[row + j as usize]
    }

    /// The largest difference at a grid point (NaN if any is).
    fn largest(&self) -> f64 {
        self.differences.iter().fold(0.0, |m: f64, &d| if d <= m { m } else { d })
    }

    /// The sub-triangles of a grid of `k` segments an edge, row by row, as `(i, j, beside)`:
    /// the one pointing away from corner 0 at `(i, j)`, then (but at a row's end) the one
    /// beside it.
    fn cells(k: u32) -> impl Iterator<Item = (u32, u32, bool)> {
        (0..k).flat_map(move |i| {
            (0..k - i)
                .flat_map(move |j| [(i, j, false), (i, j, true)])
                .filter(move |&(_, j, beside)| !beside || i + j + 1 < k)
        })
    }

    /// The sub-triangle at `(i, j)` of the grid, `size` points an edge: the one pointing away
    /// from corner 0, or the one `beside` it, as its corners' grid points.
    fn vertices(i: u32, j: u32, beside: bool, size: u32) -> [(u32, u32); 3] {
        if beside {
            [(i + size, j), (i + size, j + size), (i, j + size)]
        } else {
            [(i, j), (i + size, j), (i, j + size)]
        }
    }

    /// One sub-triangle's bound on `|G − F|`: its corners' largest difference plus its own
    /// analytic bound (NaN where nothing finite can be said).
    fn sub_bound(
        &self,
        vertices: [(u32, u32); 3],
        material: &Material,
        lights: &LightSet,
        specular: SpecularModel,
    ) -> f64 {
        let (k, corners, eye) = (self.k, self.exact.corners, self.exact.eye);
        let sub = corners.sub(k, vertices);
        // NaN carries on.
        let at_corners =
            vertices.iter().fold(0.0, |m: f64, &(i, j)| if self.at(i, j) <= m { m } else { self.at(i, j) });
        at_corners + analytic_bound(&sub, material, lights, specular, eye)
    }

    /// The largest, over the sub-triangles, of their corners' largest difference plus their
    /// analytic bound; the search ends at the first above `limit` (returned).
    fn bound(&self, material: &Material, lights: &LightSet, specular: SpecularModel, limit: f64) -> f64 {
        let (k, mut largest) = (self.k, 0.0f64);
        for (i, j, beside) in Self::cells(k) {
            let bound = self.sub_bound(Self::vertices(i, j, beside, 1), material, lights, specular);
            if !(bound <= largest) {
                largest = if bound.is_nan() { f64::INFINITY } else { bound };
            }
            if largest > limit {
                return largest;
            }
        }
        largest
    }
}

/// The most lights [`Exact`] holds without allocating.
const EXACT_LIGHTS: usize = 16;

/// Phong and Gouraud evaluated exactly (`f64`, lighting-math's equation) on a triangle.
struct Exact<'a> {
    corners: &'a Corners,
    material: Material<DVec3>,
    /// The lights in `f64`, the ambient sum first: on the stack up to [`EXACT_LIGHTS`].
    few: [crate::Light<DVec3>; EXACT_LIGHTS],
    many: Vec<crate::Light<DVec3>>,
    count: usize,
    specular: SpecularModel,
    eye: Eye<DVec3>,
    /// `F` at the three corners, which Gouraud interpolates.
    lit: [DVec3; 3],
}

impl<'a> Exact<'a> {
    fn new(
        corners: &'a Corners,
        material: &Material,
        lights: &LightSet,
        specular: SpecularModel,
        eye: Eye<DVec3>,
    ) -> Self {
        let ambient = crate::Light::from(crate::AmbientLight { la: lights.la });
        let all = core::iter::once(ambient)
            .chain(lights.points.iter().map(|&l| l.into()))
            .chain(lights.directionals.iter().map(|&l| l.into()))
            .chain(lights.spots.iter().map(|&l| l.into()))
            .map(|l: crate::Light| l.convert::<DVec3>());
        let count = 1 + lights.points.len() + lights.directionals.len() + lights.spots.len();
        let unlit = crate::Light::from(crate::AmbientLight { la: DVec3::ZERO });
        let mut exact = Exact {
            corners,
            material: material.convert(),
            few: [unlit; EXACT_LIGHTS],
            many: Vec::new(),
            count,
            specular,
            eye,
            lit: [DVec3::ZERO; 3],
        };
        if count <= EXACT_LIGHTS {
            for (slot, light) in exact.few.iter_mut().zip(all) {
                *slot = light;
            }
        } else {
            exact.many = all.collect();
        }
        exact.lit = [0, 1, 2].map(|k| {
            let mut b = [0.0; 3];
            b[k] = 1.0;
            exact.phong(b)
        });
        exact
    }

    /// Phong's `F` at barycentric weights `b`.
    fn phong(&self, b: [f64; 3]) -> DVec3 {
        let (position, normal, color) = self.corners.at(b);
        let lights = if self.count <= EXACT_LIGHTS { &self.few[..self.count] } else { &self.many[..] };
        crate::shade(
            &self.material,
            lights,
            self.specular,
            crate::SurfacePoint { position, normal, color },
            self.eye,
        )
    }

    /// `|G − F|` (the largest channel) at barycentric weights `b`.
    fn difference(&self, b: [f64; 3]) -> f64 {
        let gouraud = self.lit[0] * b[0] + self.lit[1] * b[1] + self.lit[2] * b[2];
        (gouraud - self.phong(b)).abs().max_element()
    }
}

/// Bounds over the triangle on a function's size, slope and curvature: `sup |f|`,
/// `sup |f′|`, `sup |f″|` along any unit direction in the triangle's plane.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Jet {
    value: f64,
    slope: f64,
    curve: f64,
}

impl Jet {
    const ONE: Jet = Jet { value: 1.0, slope: 0.0, curve: 0.0 };
    const ZERO: Jet = Jet { value: 0.0, slope: 0.0, curve: 0.0 };

    /// The product rule: `(fg)″ = f″g + 2f′g′ + fg″`.
    fn times(self, other: Jet) -> Jet {
        Jet {
            value: self.value * other.value,
            slope: self.slope * other.value + self.value * other.slope,
            curve: self.curve * other.value + 2.0 * self.slope * other.slope + self.value * other.curve,
        }
    }

    fn plus(self, other: Jet) -> Jet {
        Jet {
            value: self.value + other.value,
            slope: self.slope + other.slope,
            curve: self.curve + other.curve,
        }
    }

    fn scaled(self, k: f64) -> Jet {
        Jet { value: self.value * k, slope: self.slope * k, curve: self.curve * k }
    }

    /// A unit vector `u/‖u‖` from bounds on `u`'s slope and curvature and `‖u‖ ≥ length`.
    fn normalized(slope: f64, curve: f64, length: f64) -> Jet {
        Jet {
            value: 1.0,
            slope: slope / length,
            curve: curve / length + NORMALIZE_CURVATURE * slope * slope / (length * length),
        }
    }

    /// `a·b` of two unit vectors' jets (`|a·b| ≤ 1`).
    fn dot(a: Jet, b: Jet) -> Jet {
        Jet { value: 1.0, slope: a.slope + b.slope, curve: a.curve + 2.0 * a.slope * b.slope + b.curve }
    }
}

/// A scalar over the triangle: its jet and its range `[low, high]`, and where it is the
/// cosine `a·b` of two unit vectors, their jets.
#[derive(Clone, Copy, Debug)]
struct Scalar {
    jet: Jet,
    low: f64,
    high: f64,
    unit_factors: Option<(Jet, Jet)>,
}

impl Scalar {
    /// The range from the corner values and the curvature: interpolation is off by at most
    /// `½ κ R²`, and linear interpolation of the corners stays within their range.
    fn from_corners(corners: [f64; 3], jet: Jet, radius_squared: f64, clamp: (f64, f64)) -> Scalar {
        let slack = 0.5 * jet.curve * radius_squared;
        let low = corners[0].min(corners[1]).min(corners[2]) - slack;
        let high = corners[0].max(corners[1]).max(corners[2]) + slack;
        Scalar { jet, low: low.max(clamp.0), high: high.min(clamp.1), unit_factors: None }
    }

    /// The cosine `a·b` of two unit vectors with jets `a` and `b`, from its corner values.
    fn cosine(corners: [f64; 3], (a, b): (Jet, Jet), radius_squared: f64) -> Scalar {
        let scalar = Scalar::from_corners(corners, Jet::dot(a, b), radius_squared, (-1.0, 1.0));
        Scalar { unit_factors: Some((a, b)), ..scalar }
    }

    /// `x^α` of a cosine `x = a·b`, `α ≥ 2`, on `[low, high]`, `high > 0`. For unit vectors
    /// `a′ ⊥ a` and `b′ ⊥ b`, so `|x′| ≤ (|a′| + |b′|)·√(1 − x²)` and `|x″| ≤ x(|a′|² + |b′|²)
    /// + 2|a′||b′| + √(1 − x²)(|a″| + |b″|)`: the lobe `x^(α−2)(1 − x²)`, largest at
    /// `x² = (α − 2)/α`, replaces `x^(α−2)·sup|x′|²`, about `α/2` times smaller near a highlight.
    fn lobe_power(self, exponent: f64, (a, b): (Jet, Jet)) -> Jet {
        let (low, high) = (self.low.max(0.0), self.high);
        let peak = Real::sqrt((exponent - 2.0) / exponent).clamp(low, high);
        let lobe = Real::powf(peak, exponent - 2.0) * (1.0 - peak * peak);
        let below = Real::powf(high, exponent - 2.0);
        let (value, first) = (below * high * high, below * high);
        // sup x^(α−1)·√(1 − x²) ≤ √(sup x^(α−2)(1 − x²) · sup x^α).
        let tilted = Real::sqrt(lobe * value);
        let speed = a.slope + b.slope;
        let curve = exponent * (exponent - 1.0) * speed * speed * lobe
            + exponent
                * (value * (a.slope * a.slope + b.slope * b.slope)
                    + first * 2.0 * a.slope * b.slope
                    + tilted * (a.curve + b.curve));
        Jet { value, slope: exponent * speed * tilted, curve }
    }

    /// `max(x, 0)^α` (with `x^0 = 1`): `None` where it is not smooth enough on the range.
    fn power(self, exponent: f64) -> Option<Jet> {
        if exponent == 0.0 {
            return Some(Jet::ONE);
        }
        if !(self.high > 0.0) {
            return Some(Jet::ZERO);
        }
        if self.low <= 0.0 && exponent < 2.0 {
            return None;
        }
        if let (Some(factors), true) = (self.unit_factors, exponent >= 2.0) {
            return Some(self.lobe_power(exponent, factors));
        }
        let low = self.low.max(0.0);
        // sup x^(α−2), x^(α−1), x^α over [low, high]: one power, then products.
        let (first, second, value) = if exponent >= 2.0 {
            let second = Real::powf(self.high, exponent - 2.0);
            (second * self.high, second, second * self.high * self.high)
        } else {
            let sup = |k: f64| if k >= 0.0 { Real::powf(self.high, k) } else { Real::powf(low, k) };
            (sup(exponent - 1.0), sup(exponent - 2.0), Real::powf(self.high, exponent))
        };
        let x = self.jet;
        Some(Jet {
            value,
            slope: exponent * first * x.slope,
            curve: exponent * (exponent - 1.0).abs() * second * x.slope * x.slope
                + exponent * first * x.curve,
        })
    }
}

/// The triangle's geometry, its interpolated normal and the view, as the bound needs them.
struct Geometry {
    positions: [DVec3; 3],
    centroid: DVec3,
    /// `R²`: the largest squared distance from the centroid to a corner.
    radius_squared: f64,
    radius: f64,
    /// The unit normals at the corners and at the centroid (Phong's).
    normals: [DVec3; 3],
    normal: Jet,
    /// `C`: the largest channel, and the slope of the colour as a vector.
    color: Jet,
    eye: Eye<DVec3>,
    view: Jet,
}

impl Geometry {
    fn new(t: &Corners, eye: Eye<DVec3>) -> Option<Geometry> {
        let (p, n, c) = (t.positions, t.normals, t.colors);
        let eye_finite = match eye {
            Eye::At(e) | Eye::Toward(e) => e.is_finite(),
        };
        let finite = p.iter().chain(&n).chain(&c).all(|v| v.is_finite()) && eye_finite;
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let area_squared = e1.cross(e2).length_squared();
        if !finite || !(area_squared > 1e-24 * e1.length_squared() * e2.length_squared()) {
            return None;
        }
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        let radius_squared = p.iter().map(|q| (*q - centroid).length_squared()).fold(0.0, f64::max);
        let radius = Real::sqrt(radius_squared);
        // Phong's normal: m = Σ bᵢ nᵢ, ‖m‖ ≥ m·n(c) ≥ minᵢ nᵢ·n(c) (linear, least at a corner).
        let mean = (n[0] + n[1] + n[2]) / 3.0;
        let axis = mean.try_normalize()?;
        let least = n.iter().map(|q| q.dot(axis)).fold(f64::INFINITY, f64::min);
        if !(least > 1e-9) {
            return None;
        }
        let normal_slope = largest_change(e1, e2, [n[1] - n[0], n[2] - n[0]]);
        let normal = Jet::normalized(normal_slope, 0.0, least);
        // The unit normals at the corners (a sub-triangle's are `m`, shorter; a zero normal's
        // corner is caught by `least` above).
        let normals = n.map(|q| q.normalize_or_zero());
        let color_max = c.iter().map(|q| q.max_element()).fold(0.0, f64::max);
        let color_slope = if c[0] == c[1] && c[1] == c[2] {
            0.0
        } else {
            largest_change(e1, e2, [c[1] - c[0], c[2] - c[0]])
        };
        let color = Jet { value: color_max, slope: color_slope, curve: 0.0 };
        let view = match eye {
            // The same v everywhere: no slope, no curvature. (Without a view axis v = n,
            // which the bound does not model.)
            Eye::Toward(v) if v == DVec3::ZERO => return None,
            Eye::Toward(_) => Jet::ONE,
            Eye::At(eye) => {
                let eye_distance = (eye - centroid).length() - radius;
                if eye_distance > 0.0 {
                    Jet::normalized(1.0, 0.0, eye_distance)
                } else {
                    Jet { value: 1.0, slope: f64::INFINITY, curve: f64::INFINITY }
                }
            }
        };
        Some(Geometry { positions: p, centroid, radius_squared, radius, normals, normal, color, eye, view })
    }

    /// The error bound of one light with `Kd ⊙ Ld` and `Ks ⊙ Ls` as `colors`.
    fn light_bound(
        &self,
        source: Option<Source>,
        (diffuse, specular_color): (DVec3, DVec3),
        model: SpecularModel,
        shininess: f64,
        has_specular: bool,
    ) -> f64 {
        let Some(source) = source else {
            return f64::INFINITY;
        };
        let (kd_ld, ks_ls) =
            (diffuse.max_element(), if has_specular { specular_color.max_element() } else { 0.0 });
        if source.factor.value == 0.0 || kd_ld + ks_ls == 0.0 {
            return 0.0;
        }
        // The range bound, for where a factor is not smooth: 0 ≤ G, F ≤ sup F.
        let range =
            |n_dot_l: f64| self.color.value * source.factor.value * (kd_ld * n_dot_l.clamp(0.0, 1.0) + ks_ls);
        if !source.smooth {
            return range(1.0);
        }
        let to_light = |k: usize| source.direction_at(self.positions[k]);
        let lights = [to_light(0), to_light(1), to_light(2)];
        let n_dot_l_jet = Jet::dot(self.normal, source.direction);
        let n_dot_l = Scalar::from_corners(
            [0, 1, 2].map(|k| self.normals[k].dot(lights[k])),
            n_dot_l_jet,
            self.radius_squared,
            (-1.0, 1.0),
        );
        if n_dot_l.high <= 0.0 {
            // Behind the surface everywhere: no diffuse, no specular, in either model.
            return 0.0;
        }
        if n_dot_l.low <= 0.0 {
            return range(n_dot_l.high);
        }
        let diffuse_jet = Jet { value: n_dot_l.high, ..n_dot_l_jet };
        let mut term = diffuse_jet.scaled(kd_ld);
        if ks_ls > 0.0 {
            let Some(cosine) = self.specular_cosine(&source, &lights, model) else {
                return range(n_dot_l.high);
            };
            let Some(highlight) = cosine.power(shininess) else {
                return range(n_dot_l.high);
            };
            term = term.plus(highlight.scaled(ks_ls));
        }
        let lit = source.factor.times(term);
        let with_color = self.color.times(lit);
        0.5 * with_color.curve * self.radius_squared
    }

    /// `v` at `p` (zero where the eye is at `p`: the bound is infinite there anyway).
    fn view_at(&self, p: DVec3) -> DVec3 {
        match self.eye {
            Eye::At(eye) => (eye - p).normalize_or_zero(),
            Eye::Toward(v) => v,
        }
    }

    /// The specular cosine `v·r` (Phong) or `n·h` (Blinn-Phong) over the triangle.
    fn specular_cosine(&self, source: &Source, lights: &[DVec3; 3], model: SpecularModel) -> Option<Scalar> {
        let views = self.positions.map(|p| self.view_at(p));
        let (n, l, v) = (self.normal, source.direction, self.view);
        match model {
            SpecularModel::Phong => {
                // r = R(n)·l with R(n) = 2nnᵀ − I, orthogonal; for n′ ⊥ n,
                // |R′l| = 2|n′(n·l) + n(n′·l)| ≤ 2|n′|, so |r′| ≤ 2|n′| + |l′| and
                // |r″| ≤ |R″l| + 2|R′l′| + |l″| ≤ 4|n″| + 4|n′|² + 4|n′||l′| + |l″|.
                let r = Jet {
                    value: 1.0,
                    slope: 2.0 * n.slope + l.slope,
                    curve: 4.0 * n.curve + 4.0 * n.slope * n.slope + 4.0 * n.slope * l.slope + l.curve,
                };
                let corners = [0, 1, 2].map(|k| {
                    let (nk, lk) = (self.normals[k], lights[k]);
                    views[k].dot(nk * (2.0 * nk.dot(lk)) - lk)
                });
                Some(Scalar::cosine(corners, (v, r), self.radius_squared))
            }
            SpecularModel::BlinnPhong => {
                // h = (l + v)/‖l + v‖, ‖l + v‖ at least its centroid value less its slope · R.
                let at_centroid = (source.direction_at(self.centroid) + self.view_at(self.centroid)).length();
                let slope = l.slope + v.slope;
                let shortest = at_centroid - slope * self.radius;
                if !(shortest > 1e-9) {
                    return None;
                }
                let h = Jet::normalized(slope, l.curve + v.curve, shortest);
                let corners = [0, 1, 2].map(|k| {
                    let h = (lights[k] + views[k]).normalize_or_zero();
                    self.normals[k].dot(h)
                });
                Some(Scalar::cosine(corners, (n, h), self.radius_squared))
            }
        }
    }
}

/// One light as the triangle sees it: the direction to it and the factor `f_att · f_spot`.
struct Source {
    /// `l`'s jet.
    direction: Jet,
    /// `f_att · f_spot`'s jet.
    factor: Jet,
    /// Whether the factor is smooth on the triangle (else only its size is bounded).
    smooth: bool,
    /// The light's position, `None` for a directional light (`l` then constant).
    position: Option<DVec3>,
    /// `l` of a directional light.
    constant: DVec3,
}

impl Source {
    fn directional(to_light: DVec3) -> Option<Source> {
        Some(Source {
            direction: Jet::ONE,
            factor: Jet::ONE,
            smooth: true,
            position: None,
            constant: to_light,
        })
    }

    /// A point light at `position`, or a spot light with its axis and `cone`; `None` where
    /// the light touches the triangle (nothing finite bounds it there).
    fn positional(
        geometry: &Geometry,
        position: DVec3,
        attenuation: &crate::Attenuation,
        cone: Option<(DVec3, crate::SpotCone<f64>)>,
    ) -> Option<Source> {
        let center = (position - geometry.centroid).length();
        let (near, far) = (center - geometry.radius, center + geometry.radius);
        if !(near > 0.0) || !far.is_finite() {
            return None;
        }
        let direction = Jet::normalized(1.0, 0.0, near);
        let (kc, kl, kq) = (attenuation.kc as f64, attenuation.kl as f64, attenuation.kq as f64);
        let denominator = |d: f64| kc + kl * d + kq * d * d;
        let mut smooth = true;
        let attenuation_jet = if kl == 0.0 && kq == 0.0 {
            Jet { value: 1.0 / kc.max(ATTENUATION_FLOOR), slope: 0.0, curve: 0.0 }
        } else {
            let (q, rate) = (denominator(near), kl + 2.0 * kq * far);
            // Below the floor the attenuation is clamped: a kink.
            smooth &= q > ATTENUATION_FLOOR;
            let q = q.max(ATTENUATION_FLOOR);
            Jet {
                value: 1.0 / q,
                slope: rate / (q * q),
                curve: 2.0 * rate * rate / (q * q * q) + (2.0 * kq + rate / near) / (q * q),
            }
        };
        let mut source = Source {
            direction,
            factor: attenuation_jet,
            smooth,
            position: Some(position),
            constant: DVec3::ZERO,
        };
        if let Some((axis, cone)) = cone {
            source.apply_cone(geometry, axis, &cone);
        }
        Some(source)
    }

    /// Multiplies in a spot's `f_spot = ramp · cosθ^exponent`, `cosθ = −l·s`.
    fn apply_cone(&mut self, geometry: &Geometry, axis: DVec3, cone: &crate::SpotCone<f64>) {
        let corners = geometry.positions.map(|p| -self.direction_at(p).dot(axis));
        let jet = Jet { value: 1.0, slope: self.direction.slope, curve: self.direction.curve };
        // cosθ = (−l)·s, with s fixed.
        let cosine = Scalar::cosine(corners, (self.direction, Jet::ONE), geometry.radius_squared);
        let (outer, inner) = (cone.cos_cutoff, cone.cos_inner);
        if cosine.high < outer {
            // Outside the cone everywhere: both models give nothing.
            self.factor = Jet::ZERO;
            return;
        }
        let hard = !(inner > outer);
        let crosses = |edge: f64| cosine.low <= edge && edge <= cosine.high;
        let ramp = if hard {
            if cosine.low < outer {
                self.smooth = false;
            }
            Jet::ONE
        } else if crosses(outer) || crosses(inner) {
            self.smooth = false;
            Jet::ONE
        } else if cosine.low > inner {
            Jet::ONE
        } else {
            let width = inner - outer;
            Jet {
                value: ((cosine.high - outer) / width).min(1.0),
                slope: jet.slope / width,
                curve: jet.curve / width,
            }
        };
        let falloff = match cosine.power(cone.exponent) {
            Some(falloff) => falloff,
            None => {
                self.smooth = false;
                Jet::ONE
            }
        };
        self.factor = self.factor.times(ramp).times(falloff);
    }

    /// `l` at `point`.
    fn direction_at(&self, point: DVec3) -> DVec3 {
        match self.position {
            Some(position) => (position - point).normalize_or_zero(),
            None => self.constant,
        }
    }
}

/// The largest change per unit length, along the plane of the edges `e1`, `e2`, of a linear
/// function whose changes along them are `changes`: `sqrt(λ_max)` of the 2×2 problem
/// `H x = λ G x` (`G` the edges' Gram matrix, `H` the changes').
fn largest_change(e1: DVec3, e2: DVec3, changes: [DVec3; 2]) -> f64 {
    let (g11, g12, g22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (h11, h12, h22) =
        (changes[0].dot(changes[0]), changes[0].dot(changes[1]), changes[1].dot(changes[1]));
    let a = g11 * g22 - g12 * g12;
    let b = h11 * g22 + h22 * g11 - 2.0 * h12 * g12;
    let c = h11 * h22 - h12 * h12;
    let discriminant = (b * b - 4.0 * a * c).max(0.0);
    let largest = (b + Real::sqrt(discriminant)) / (2.0 * a);
    Real::sqrt(largest.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_change_of_a_linear_function_is_its_gradient_length() {
        // f = 3x + 4y on the plane z = 0: gradient length 5, whatever the edges.
        let (e1, e2) = (DVec3::new(1.0, 0.2, 0.0), DVec3::new(-0.3, 2.0, 0.0));
        let f = |e: DVec3| DVec3::new(3.0 * e.x + 4.0 * e.y, 0.0, 0.0);
        assert!((largest_change(e1, e2, [f(e1), f(e2)]) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn normalize_curvature_is_the_largest_of_four_thirds() {
        assert!((NORMALIZE_CURVATURE * NORMALIZE_CURVATURE - 4.0 / 3.0).abs() < 1e-15);
    }
}
