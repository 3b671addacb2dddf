//! The equation at one point, term by term: every vector and factor of
//! [the equation](crate#the-lighting-equation) as [`shade`](crate::shade) computes them, for a
//! student checking a hand computation (ilumina's `render --probe` and the viewer's click).

use alloc::vec::Vec;

use crate::{
    attenuation, direction_to_light, normalize, power, spot_factor, Eye, Light, Material, Real,
    SpecularModel, SurfacePoint, Vector3,
};

/// Which kind of light a [`LightTerm`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum LightKind {
    /// An ambient light: `La` only.
    Ambient,
    /// A point light.
    Point,
    /// A directional light.
    Directional,
    /// A spot light.
    Spot,
}

impl LightKind {
    /// `ambient`, `point`, `directional` or `spot`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            LightKind::Ambient => "ambient",
            LightKind::Point => "point",
            LightKind::Directional => "directional",
            LightKind::Spot => "spot",
        }
    }
}

/// One light's part of the equation at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerm<V: Vector3 = glam::DVec3> {
    /// The light's kind.
    pub kind: LightKind,
    /// `l`, unit, towards the light (zero for an ambient light).
    pub l: V,
    /// `r = 2(n·l)n − l` (Phong) or `h = normalize(l + v)` (Blinn-Phong); zero for an ambient
    /// light.
    pub reflected: V,
    /// `n·l`.
    pub n_dot_l: V::Scalar,
    /// `d = ‖P − p‖` (zero for directional and ambient lights).
    pub distance: V::Scalar,
    /// `f_att` (`1` for directional and ambient lights).
    pub f_att: V::Scalar,
    /// `f_spot` (`1` for lights other than spots).
    pub f_spot: V::Scalar,
    /// The specular factor `S`: `max(v·r, 0)^α` or `max(n·h, 0)^α`, zero where `n·l ≤ 0`.
    pub specular_factor: V::Scalar,
    /// `Ka ⊙ La` of this light.
    pub ambient: V,
    /// `f_att · f_spot · Kd ⊙ Ld · max(n·l, 0)`.
    pub diffuse: V,
    /// `f_att · f_spot · Ks ⊙ Ls · S`.
    pub specular: V,
}

/// The equation at one point, term by term ([`explain`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Explanation<V: Vector3 = glam::DVec3> {
    /// `p`.
    pub position: V,
    /// `n`, unit (zero where the normal is degenerate: ambient only).
    pub normal: V,
    /// `v`, unit.
    pub v: V,
    /// `C`.
    pub color: V,
    /// `E`.
    pub emission: V,
    /// Each light's terms, in the order given.
    pub lights: Vec<LightTerm<V>>,
    /// `Σ Ka ⊙ La`.
    pub ambient: V,
    /// `Σ` of the lights' diffuse terms.
    pub diffuse: V,
    /// `Σ` of the lights' specular terms.
    pub specular: V,
    /// `I = E + C ⊙ (ambient + diffuse + specular)`, as [`shade`](crate::shade) gives it.
    pub total: V,
}

/// The equation of [`shade`](crate::shade) at `surface`, every vector and factor kept: the
/// same arithmetic (`total` equals `shade`'s result), meant to run in `f64`.
///
/// ```
/// use ilumina_lighting_math::glam::DVec3;
/// use ilumina_lighting_math::*;
/// let light: Light<DVec3> = PointLight::at(DVec3::new(0.0, 0.0, 2.0)).validated()?.into();
/// let material = Material::<DVec3> { ka: DVec3::ZERO, kd: DVec3::ONE, ks: DVec3::ZERO, ..Default::default() };
/// let e = explain(&material, &[light], SpecularModel::Phong, SurfacePoint::at(DVec3::ZERO, DVec3::Z), DVec3::Z * 5.0);
/// assert_eq!(e.lights[0].n_dot_l, 1.0);
/// assert_eq!(e.lights[0].distance, 2.0);
/// assert_eq!(e.total, DVec3::ONE);
/// # Ok::<(), ParameterError>(())
/// ```
#[must_use]
pub fn explain<V: Vector3>(
    material: &Material<V>,
    lights: &[Light<V>],
    model: SpecularModel,
    surface: SurfacePoint<V>,
    eye: impl Into<Eye<V>>,
) -> Explanation<V> {
    let SurfacePoint { position: p, normal, color } = surface;
    let zero = V::Scalar::ZERO;
    let normal = normalize(normal);
    let n = normal.unwrap_or(V::ZERO);
    let v = eye.into().direction_from(p, n);
    let mut out = Explanation {
        position: p,
        normal: n,
        v,
        color,
        emission: material.emission,
        lights: Vec::with_capacity(lights.len()),
        ambient: V::ZERO,
        diffuse: V::ZERO,
        specular: V::ZERO,
        total: V::ZERO,
    };
    let mut la = V::ZERO;
    for light in lights {
        la = (la + light.la()).saturate();
        let mut term = LightTerm {
            kind: LightKind::Ambient,
            l: V::ZERO,
            reflected: V::ZERO,
            n_dot_l: zero,
            distance: zero,
            f_att: V::Scalar::ONE,
            f_spot: V::Scalar::ONE,
            specular_factor: zero,
            ambient: (material.ka * light.la()).saturate(),
            diffuse: V::ZERO,
            specular: V::ZERO,
        };
        let (ld, ls) = match light {
            Light::Ambient(_) => {
                out.lights.push(term);
                continue;
            }
            Light::Point(point) => {
                term.kind = LightKind::Point;
                let (l, d) = direction_to_light(point.position, p, n);
                (term.l, term.distance, term.f_att) = (l, d, attenuation(d, &point.attenuation));
                (point.ld, point.ls)
            }
            Light::Directional(directional) => {
                term.kind = LightKind::Directional;
                term.l = -directional.direction;
                (directional.ld, directional.ls)
            }
            Light::Spot(spot) => {
                term.kind = LightKind::Spot;
                let (l, d) = direction_to_light(spot.position, p, n);
                (term.l, term.distance, term.f_att) = (l, d, attenuation(d, &spot.attenuation));
                term.f_spot = spot_factor(-l.dot(spot.direction), &spot.cone);
                (spot.ld, spot.ls)
            }
        };
        if normal.is_some() {
            let l = term.l;
            term.n_dot_l = n.dot(l);
            term.reflected = match model {
                SpecularModel::Phong => n * (V::Scalar::TWO * term.n_dot_l) - l,
                SpecularModel::BlinnPhong => normalize(l + v).unwrap_or(V::ZERO),
            };
            if term.n_dot_l > zero {
                let cosine = match model {
                    SpecularModel::Phong => v.dot(term.reflected),
                    SpecularModel::BlinnPhong => n.dot(term.reflected),
                };
                term.specular_factor = power(cosine.max(zero), material.shininess);
                let factor = term.f_att * term.f_spot;
                term.diffuse = ((material.kd * ld).saturate() * term.n_dot_l * factor).saturate();
                term.specular = ((material.ks * ls).saturate() * term.specular_factor * factor).saturate();
            }
        }
        out.diffuse = (out.diffuse + term.diffuse).saturate();
        out.specular = (out.specular + term.specular).saturate();
        out.lights.push(term);
    }
    out.ambient = (material.ka * la).saturate();
    let sum = (out.ambient + out.diffuse + out.specular).saturate();
    out.total = (material.emission + (color * sum).saturate()).saturate();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AmbientLight, Attenuation, DirectionalLight, LightColors, PointLight, SpotCone, SpotLight};
    use glam::DVec3;

    #[test]
    fn the_explanation_sums_to_shade() {
        let lights: [Light<DVec3>; 4] = [
            AmbientLight::new(DVec3::splat(0.2)).unwrap().into(),
            PointLight::new(
                DVec3::new(-5.0, -5.0, 5.0),
                LightColors::all(DVec3::ONE),
                Attenuation::new(0.0001, 0.03, 0.01).unwrap(),
            )
            .unwrap()
            .into(),
            DirectionalLight::new(DVec3::new(0.3, -1.0, -0.5), LightColors::direct(DVec3::splat(0.4)))
                .unwrap()
                .into(),
            SpotLight::new(
                DVec3::new(0.0, 0.0, 3.0),
                DVec3::NEG_Z,
                LightColors::direct(DVec3::splat(0.6)),
                Attenuation::<f64>::new(1.0, 0.0, 0.0).unwrap(),
                SpotCone::from_degrees(40.0, 25.0, 3.5).unwrap(),
            )
            .unwrap()
            .into(),
        ];
        let material = Material { emission: DVec3::new(0.1, 0.0, 0.05), ..Material::default() };
        for model in SpecularModel::ALL {
            for (p, n) in [
                (DVec3::new(0.1, -0.2, 0.5), DVec3::new(0.2, -0.1, 1.0)),
                (DVec3::new(0.5, 0.5, -0.5), DVec3::new(1.0, 1.0, -1.0)),
                (DVec3::ZERO, DVec3::ZERO),
            ] {
                let surface = SurfacePoint::new(p, n, DVec3::new(1.0, 0.8, 0.6));
                let eye = DVec3::new(2.1, 2.1, 2.0);
                let e = explain(&material, &lights, model, surface, eye);
                let reference = crate::shade(&material, &lights, model, surface, eye);
                assert!((e.total - reference).abs().max_element() < 1e-12, "{e:?} vs {reference}");
                assert_eq!(e.lights.len(), 4);
                assert_eq!(e.lights[0].kind, LightKind::Ambient);
            }
        }
    }
}
