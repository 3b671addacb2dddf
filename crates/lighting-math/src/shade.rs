//! The whole equation: [`shade`] over a slice of lights.

use crate::one_light;
use crate::{normalize, Eye, Light, Material, SpecularModel, Vector3};

/// `Σ Ka ⊙ La` over all lights: the ambient part, never attenuated.
#[inline]
#[must_use]
pub fn ambient_term<V: Vector3>(material: &Material<V>, lights: &[Light<V>]) -> V {
    let mut la = V::ZERO;
    for light in lights {
        la = (la + light.la()).saturate();
    }
    (material.ka * la).saturate()
}

/// `f_att · f_spot · (Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S)` for one light, at `point`
/// with unit `normal` and unit `to_eye` (`v`). Ambient lights give zero here.
#[inline]
#[must_use]
pub fn light_contribution<V: Vector3>(
    light: &Light<V>,
    material: &Material<V>,
    model: SpecularModel,
    point: V,
    normal: V,
    to_eye: V,
) -> V {
    match model {
        SpecularModel::Phong => {
            one_light::any_light::<V, true, true, false>(light, material, point, normal, to_eye)
        }
        SpecularModel::BlinnPhong => {
            one_light::any_light::<V, true, true, true>(light, material, point, normal, to_eye)
        }
    }
}

/// A point of a surface being lit: where it is, which way it faces (any length: it is
/// normalized; a zero or non-finite normal gives ambient only) and its color `C`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint<V: Vector3 = glam::Vec3> {
    /// `p`.
    pub position: V,
    /// `n`, any length.
    pub normal: V,
    /// `C`: the vertex color, texture sample or object color (`(1, 1, 1)` when none).
    pub color: V,
}

impl<V: Vector3> SurfacePoint<V> {
    /// The point at `position` facing `normal`, of color `color`.
    #[must_use]
    pub fn new(position: V, normal: V, color: V) -> Self {
        Self { position, normal, color }
    }

    /// A white point (`C = (1, 1, 1)`: no vertex colour or texture) at `position` facing
    /// `normal`.
    #[must_use]
    pub fn at(position: V, normal: V) -> Self {
        Self { position, normal, color: V::ONE }
    }

    /// The same point of colour `color`.
    #[must_use]
    pub fn with_color(self, color: V) -> Self {
        Self { color, ..self }
    }
}

/// The lit color `I` of [the equation](crate#the-lighting-equation) at `surface`, seen
/// from `eye`: an eye position (the local viewer), or an [`Eye`] (an
/// [infinite viewer](crate#emission-two-sided-lighting-and-the-infinite-viewer) too). The
/// material's emission `E` is added once, after `C` multiplies the rest.
///
/// ```
/// use ilumina_lighting_math::glam::Vec3;
/// use ilumina_lighting_math::{shade, AmbientLight, Light, Material, SpecularModel, SurfacePoint};
/// let material = Material::new(Vec3::splat(0.5), Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
/// let lights = [Light::Ambient(AmbientLight::new(Vec3::splat(0.2)).unwrap())];
/// let surface = SurfacePoint::at(Vec3::ZERO, Vec3::Z);
/// let i = shade(&material, &lights, SpecularModel::Phong, surface, Vec3::Z * 5.0);
/// assert_eq!(i, Vec3::splat(0.1));
/// ```
#[must_use]
pub fn shade<V: Vector3>(
    material: &Material<V>,
    lights: &[Light<V>],
    model: SpecularModel,
    surface: SurfacePoint<V>,
    eye: impl Into<Eye<V>>,
) -> V {
    let SurfacePoint { position: point, normal, color } = surface;
    let ambient = ambient_term(material, lights);
    let Some(normal) = normalize(normal) else {
        return (material.emission + color * ambient).saturate();
    };
    let to_eye = eye.into().direction_from(point, normal);
    let mut sum = ambient;
    for light in lights {
        // Saturating: finite input gives a finite color (see "Defined at the extremes").
        sum = (sum + light_contribution(light, material, model, point, normal, to_eye)).saturate();
    }
    (material.emission + (color * sum).saturate()).saturate()
}

/// Where `shade` treats a point as unlit apart from ambient: helper for renderers
/// that must agree with [`shade`] on degenerate normals.
#[inline]
#[must_use]
pub fn is_degenerate_normal<V: Vector3>(normal: V) -> bool {
    normalize(normal).is_none()
}
