//! Lights sorted by type, and [`LightSummary`]: what a scene needs, so a renderer runs
//! only the terms that can be non-zero.

use alloc::vec::Vec;

use crate::one_light;
use crate::{
    normalize, DirectionalLight, Eye, Light, Material, PointLight, Real, SpecularModel, SpotLight,
    SurfacePoint, Vector3,
};

/// The terms of the equation a renderer compiles in (its specialisation): the specular
/// term, attenuation, and Blinn-Phong instead of Phong. [`LightSet::shade_with`], the CPU
/// renderer's kernels and the GPU's pipelines are chosen by it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Terms {
    /// Whether the specular term is evaluated.
    pub specular: bool,
    /// Whether attenuation is evaluated.
    pub attenuation: bool,
    /// Blinn-Phong (`n·h`) instead of Phong (`v·r`).
    pub blinn: bool,
}

impl Terms {
    /// What a scene of this light summary needs, with the specular `model`.
    #[must_use]
    pub fn of(summary: &LightSummary, model: SpecularModel) -> Self {
        Self {
            specular: summary.specular,
            attenuation: summary.attenuation,
            blinn: model == SpecularModel::BlinnPhong,
        }
    }

    /// Every term (a generic renderer's), with the specular `model`.
    #[must_use]
    pub fn all(model: SpecularModel) -> Self {
        Self { specular: true, attenuation: true, blinn: model == SpecularModel::BlinnPhong }
    }
}

/// What a light set and its materials need: renderers pick a kernel with it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightSummary {
    /// Number of ambient lights.
    pub ambient: usize,
    /// Number of point lights.
    pub points: usize,
    /// Number of directional lights.
    pub directionals: usize,
    /// Number of spot lights.
    pub spots: usize,
    /// Whether any specular term can be non-zero (some `Ls ≠ 0` and some `Ks ≠ 0`).
    pub specular: bool,
    /// Whether some point or spot light has non-trivial attenuation.
    pub attenuation: bool,
}

impl LightSummary {
    /// Summarises `lights` lit onto `materials`.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::{AmbientLight, Light, LightSummary, Material};
    /// let lights = [Light::Ambient(AmbientLight::new(Vec3::ONE).unwrap())];
    /// let summary = LightSummary::of(&lights, &[Material::default()]);
    /// assert!(!summary.specular && summary.spots == 0 && !summary.any_direct());
    /// ```
    #[must_use]
    pub fn of<V: Vector3>(lights: &[Light<V>], materials: &[Material<V>]) -> Self {
        Self::of_materials(lights, materials.iter())
    }

    /// [`LightSummary::of`] over any sequence of materials (no collection needed).
    #[must_use]
    pub fn of_materials<'a, V: Vector3>(
        lights: &[Light<V>],
        materials: impl IntoIterator<Item = &'a Material<V>>,
    ) -> Self {
        let mut summary = Self::default();
        let mut any_ls = false;
        for light in lights {
            match light {
                Light::Ambient(_) => summary.ambient += 1,
                Light::Point(p) => {
                    summary.points += 1;
                    summary.attenuation |= !p.attenuation.is_trivial();
                }
                Light::Directional(_) => summary.directionals += 1,
                Light::Spot(s) => {
                    summary.spots += 1;
                    summary.attenuation |= !s.attenuation.is_trivial();
                }
            }
            any_ls |= light.ls().max_abs_component() > V::Scalar::ZERO;
        }
        summary.specular = any_ls && materials.into_iter().any(Material::has_specular);
        summary
    }

    /// Whether any light other than ambient is present.
    #[must_use]
    pub fn any_direct(&self) -> bool {
        self.points + self.directionals + self.spots > 0
    }

    /// Number of non-ambient lights.
    #[must_use]
    pub fn direct_lights(&self) -> usize {
        self.points + self.directionals + self.spots
    }
}

/// Lights sorted by type, with the ambient colors summed: the form renderers shade with.
///
/// [`LightSet::shade_with`] is [`shade`](crate::shade) with the specular and attenuation
/// terms switched at compile time, and gives the same value (tested).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSet<V: Vector3 = glam::Vec3> {
    /// `Σ La` over every light.
    pub la: V,
    /// The point lights.
    pub points: Vec<PointLight<V>>,
    /// The directional lights.
    pub directionals: Vec<DirectionalLight<V>>,
    /// The spot lights.
    pub spots: Vec<SpotLight<V>>,
}

impl<V: Vector3> LightSet<V> {
    /// Sorts `lights` by type.
    #[must_use]
    pub fn new(lights: &[Light<V>]) -> Self {
        let mut set = Self { la: V::ZERO, points: Vec::new(), directionals: Vec::new(), spots: Vec::new() };
        set.rebuild(lights.iter().copied());
        set
    }

    /// Refills the set from `lights`, keeping its allocations (no allocation once the set has
    /// held as many lights of each type).
    pub fn rebuild(&mut self, lights: impl IntoIterator<Item = Light<V>>) {
        self.la = V::ZERO;
        self.points.clear();
        self.directionals.clear();
        self.spots.clear();
        for light in lights {
            self.la = (self.la + light.la()).saturate();
            match light {
                Light::Ambient(_) => {}
                Light::Point(p) => self.points.push(p),
                Light::Directional(d) => self.directionals.push(d),
                Light::Spot(s) => self.spots.push(s),
            }
        }
    }

    /// `Ka ⊙ Σ La`.
    #[inline]
    #[must_use]
    pub fn ambient(&self, material: &Material<V>) -> V {
        (material.ka * self.la).saturate()
    }

    /// The equation with terms chosen at compile time.
    ///
    /// - `SPECULAR = false` drops `Ks ⊙ Ls · S` (valid when [`LightSummary::specular`] is false);
    /// - `ATTENUATION = false` takes `f_att = 1` (valid when [`LightSummary::attenuation`] is false);
    /// - `BLINN` picks [`SpecularModel::BlinnPhong`] over Phong.
    ///
    /// `normal` need not be unit; `eye` is the eye position or an [`Eye`]. The emission `E`
    /// is added as in [`shade`](crate::shade).
    #[inline(always)]
    #[must_use]
    pub fn shade_with<const SPECULAR: bool, const ATTENUATION: bool, const BLINN: bool>(
        &self,
        material: &Material<V>,
        surface: SurfacePoint<V>,
        eye: impl Into<Eye<V>>,
    ) -> V {
        let SurfacePoint { position: point, normal, color } = surface;
        let ambient = (material.ka * self.la).saturate();
        let Some(n) = normalize(normal) else {
            return (material.emission + color * ambient).saturate();
        };
        let v = if SPECULAR { eye.into().direction_from(point, n) } else { n };
        let mut sum = ambient;
        for light in &self.points {
            sum = (sum
                + one_light::point_light::<V, SPECULAR, ATTENUATION, BLINN>(light, material, point, n, v))
            .saturate();
        }
        for light in &self.directionals {
            sum =
                (sum + one_light::directional_light::<V, SPECULAR, BLINN>(light, material, n, v)).saturate();
        }
        for light in &self.spots {
            if let Some(lit) =
                one_light::spot_light::<V, SPECULAR, ATTENUATION, BLINN>(light, material, point, n, v)
            {
                sum = (sum + lit).saturate();
            }
        }
        (material.emission + (color * sum).saturate()).saturate()
    }

    /// [`LightSet::shade_with`] with the terms picked at run time.
    #[must_use]
    pub fn shade(
        &self,
        terms: Terms,
        material: &Material<V>,
        surface: SurfacePoint<V>,
        eye: impl Into<Eye<V>>,
    ) -> V {
        let eye = eye.into();
        match (terms.specular, terms.attenuation, terms.blinn) {
            (false, false, _) => self.shade_with::<false, false, false>(material, surface, eye),
            (false, true, _) => self.shade_with::<false, true, false>(material, surface, eye),
            (true, false, false) => self.shade_with::<true, false, false>(material, surface, eye),
            (true, true, false) => self.shade_with::<true, true, false>(material, surface, eye),
            (true, false, true) => self.shade_with::<true, false, true>(material, surface, eye),
            (true, true, true) => self.shade_with::<true, true, true>(material, surface, eye),
        }
    }
}
