//! The whole equation: [`shade`] over a slice of lights.

use crate::{
    attenuation, diffuse, direction_to_eye, direction_to_light, normalize, specular, spot_factor, Light,
    Material, Real, SpecularModel, Vector3,
};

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
    let (to_light, factor, ld, ls) = match light {
        Light::Ambient(_) => return V::ZERO,
        Light::Point(p) => {
            let (l, d) = direction_to_light(p.position, point, normal);
            (l, attenuation(d, &p.attenuation), p.ld, p.ls)
        }
        Light::Directional(dl) => (-dl.direction, V::Scalar::ONE, dl.ld, dl.ls),
        Light::Spot(s) => {
            let (l, d) = direction_to_light(s.position, point, normal);
            let cos_theta = -l.dot(s.direction);
            let spot = spot_factor(cos_theta, &s.cone);
            if spot == V::Scalar::ZERO {
                return V::ZERO;
            }
            (l, attenuation(d, &s.attenuation) * spot, s.ld, s.ls)
        }
    };
    ((diffuse(normal, to_light, material.kd, ld)
        + specular(model, normal, to_light, to_eye, material.ks, ls, material.shininess))
    .saturate()
        * factor)
        .saturate()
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
}

/// The lit color `I` of [the equation](crate#the-lighting-equation) at `surface`, seen
/// from the eye position `eye`.
///
/// ```
/// use glam::Vec3;
/// use ilumina_lighting_math::{shade, AmbientLight, Light, Material, SpecularModel, SurfacePoint};
/// let material = Material::new(Vec3::splat(0.5), Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
/// let lights = [Light::Ambient(AmbientLight::new(Vec3::splat(0.2)).unwrap())];
/// let surface = SurfacePoint::new(Vec3::ZERO, Vec3::Z, Vec3::ONE);
/// let i = shade(&material, &lights, SpecularModel::Phong, surface, Vec3::Z * 5.0);
/// assert_eq!(i, Vec3::splat(0.1));
/// ```
#[must_use]
pub fn shade<V: Vector3>(
    material: &Material<V>,
    lights: &[Light<V>],
    model: SpecularModel,
    surface: SurfacePoint<V>,
    eye: V,
) -> V {
    let SurfacePoint { position: point, normal, color } = surface;
    let ambient = ambient_term(material, lights);
    let Some(normal) = normalize(normal) else {
        return (color * ambient).saturate();
    };
    let to_eye = direction_to_eye(eye, point, normal);
    let mut sum = ambient;
    for light in lights {
        // Saturating: finite input gives a finite color (see "Defined at the extremes").
        sum = (sum + light_contribution(light, material, model, point, normal, to_eye)).saturate();
    }
    (color * sum).saturate()
}

/// Where `shade` treats a point as unlit apart from ambient: helper for renderers
/// that must agree with [`shade`] on degenerate normals.
#[inline]
#[must_use]
pub fn is_degenerate_normal<V: Vector3>(normal: V) -> bool {
    normalize(normal).is_none()
}
