//! One light's term of the sum, `f_att · f_spot · (Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S)`
//! (the [equation](crate#the-lighting-equation)), with the specular term, attenuation and
//! Blinn-Phong chosen at compile time: the one scalar evaluation that both
//! [`shade`](crate::shade) and [`LightSet::shade_with`](crate::LightSet::shade_with) sum, so
//! every scalar path of the renderers lights with the same arithmetic.

use crate::{
    attenuation, direction_to_light, normalize, power, spot_factor, DirectionalLight, Light, Material,
    PointLight, Real, SpotLight, Vector3,
};

/// `Kd ⊙ Ld · max(n·l, 0) + Ks ⊙ Ls · S` with the specular model fixed at compile time.
#[inline(always)]
fn direct<V: Vector3, const SPECULAR: bool, const BLINN: bool>(
    material: &Material<V>,
    n: V,
    l: V,
    v: V,
    ld: V,
    ls: V,
) -> V {
    let zero = V::Scalar::ZERO;
    let n_dot_l = n.dot(l);
    if !(n_dot_l > zero) {
        return V::ZERO;
    }
    let diffuse = (material.kd * ld).saturate() * n_dot_l;
    if !SPECULAR {
        return diffuse;
    }
    let cosine = if BLINN {
        match normalize(l + v) {
            Some(h) => n.dot(h),
            None => zero,
        }
    } else {
        v.dot(n * (V::Scalar::TWO * n_dot_l) - l)
    };
    (diffuse + (material.ks * ls).saturate() * power(cosine.max(zero), material.shininess)).saturate()
}

/// A point light's term at `point` (unit normal `n`, unit `v`).
#[inline(always)]
pub(crate) fn point_light<V: Vector3, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    light: &PointLight<V>,
    material: &Material<V>,
    point: V,
    n: V,
    v: V,
) -> V {
    let (l, d) = direction_to_light(light.position, point, n);
    let f = if ATTENUATION { attenuation(d, &light.attenuation) } else { V::Scalar::ONE };
    (direct::<V, SPECULAR, BLINN>(material, n, l, v, light.ld, light.ls) * f).saturate()
}

/// A directional light's term (never attenuated).
#[inline(always)]
pub(crate) fn directional_light<V: Vector3, const SPECULAR: bool, const BLINN: bool>(
    light: &DirectionalLight<V>,
    material: &Material<V>,
    n: V,
    v: V,
) -> V {
    direct::<V, SPECULAR, BLINN>(material, n, -light.direction, v, light.ld, light.ls)
}

/// A spot light's term, or `None` outside its cone (`f_spot = 0`).
#[inline(always)]
pub(crate) fn spot_light<V: Vector3, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    light: &SpotLight<V>,
    material: &Material<V>,
    point: V,
    n: V,
    v: V,
) -> Option<V> {
    let (l, d) = direction_to_light(light.position, point, n);
    let spot = spot_factor(-l.dot(light.direction), &light.cone);
    if !(spot > V::Scalar::ZERO) {
        return None;
    }
    let f = if ATTENUATION { attenuation(d, &light.attenuation) } else { V::Scalar::ONE };
    Some((direct::<V, SPECULAR, BLINN>(material, n, l, v, light.ld, light.ls) * (f * spot)).saturate())
}

/// Any light's term (zero for an ambient light, whose `La` the ambient term sums).
#[inline(always)]
pub(crate) fn any_light<V: Vector3, const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
    light: &Light<V>,
    material: &Material<V>,
    point: V,
    n: V,
    v: V,
) -> V {
    match light {
        Light::Ambient(_) => V::ZERO,
        Light::Point(p) => point_light::<V, SPECULAR, ATTENUATION, BLINN>(p, material, point, n, v),
        Light::Directional(d) => directional_light::<V, SPECULAR, BLINN>(d, material, n, v),
        Light::Spot(s) => {
            spot_light::<V, SPECULAR, ATTENUATION, BLINN>(s, material, point, n, v).unwrap_or(V::ZERO)
        }
    }
}
