//! The whole equation: [`shade`] over a slice of lights.

use crate::{
    attenuation, diffuse, direction_to_eye, direction_to_light, normalize, specular, spot_factor, Light,
    Material, Real, SpecularModel, Vector3,
};

/// `Σ Ka ⊙ La` over all lights: the ambient part, never attenuated.
#[inline]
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

/// The lit colour `I` of [the equation](crate#the-lighting-equation) at `point`.
///
/// `normal` need not be unit length (it is normalized; a zero or non-finite normal
/// gives ambient only), `eye` is the eye position `e`, `color` is `C`.
///
/// ```
/// use glam::Vec3;
/// use ilumina_lighting_math::{shade, AmbientLight, Light, Material, SpecularModel};
/// let material = Material::new(Vec3::splat(0.5), Vec3::ONE, Vec3::ZERO, 1.0).unwrap();
/// let lights = [Light::Ambient(AmbientLight::new(Vec3::splat(0.2)).unwrap())];
/// let i = shade(&material, &lights, SpecularModel::Phong, Vec3::ZERO, Vec3::Z, Vec3::Z * 5.0, Vec3::ONE);
/// assert_eq!(i, Vec3::splat(0.1));
/// ```
pub fn shade<V: Vector3>(
    material: &Material<V>,
    lights: &[Light<V>],
    model: SpecularModel,
    point: V,
    normal: V,
    eye: V,
    color: V,
) -> V {
    let ambient = ambient_term(material, lights);
    let Some(normal) = normalize(normal) else {
        return (color * ambient).saturate();
    };
    let to_eye = direction_to_eye(eye, point, normal);
    let mut sum = ambient;
    for light in lights {
        // Saturating: finite input gives a finite colour (see "Defined at the extremes").
        sum = (sum + light_contribution(light, material, model, point, normal, to_eye)).saturate();
    }
    (color * sum).saturate()
}

/// Where `shade` treats a point as unlit apart from ambient: helper for renderers
/// that must agree with [`shade`] on degenerate normals.
#[inline]
pub fn is_degenerate_normal<V: Vector3>(normal: V) -> bool {
    normalize(normal).is_none()
}
