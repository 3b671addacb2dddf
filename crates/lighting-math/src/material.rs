//! The material: the reflection coefficients `Ka`, `Kd`, `Ks`, the shininess `α`, the
//! emission `E` and whether its back faces are lit as front faces (two-sided lighting).

use crate::error::{check_color, Parameter, ParameterError};
use crate::{Real, Vector3};

/// A Phong material: `ka`, `kd`, `ks` (per R, G, B), `shininess` (`α`), `emission` (`E`)
/// and `two_sided`.
///
/// See [the equation](crate#the-lighting-equation) for where each term enters, and
/// [the fixed-function model](crate#emission-two-sided-lighting-and-the-infinite-viewer) for `E` and
/// two-sided lighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material<V: Vector3 = glam::Vec3> {
    /// `Ka`: ambient reflection.
    pub ka: V,
    /// `Kd`: diffuse reflection.
    pub kd: V,
    /// `Ks`: specular reflection.
    pub ks: V,
    /// `α`: the specular exponent, `0 ≤ α ≤ 1e6`.
    pub shininess: V::Scalar,
    /// `E`: light the surface emits itself, added once, unlit and unattenuated (default 0).
    pub emission: V,
    /// Whether a back face is lit with its negated normal ([`Material::facing_normal`];
    /// default `false`: back faces keep their own normals).
    pub two_sided: bool,
}

/// The largest shininess the contract defines results for.
pub const MAX_SHININESS: f64 = 1.0e6;

impl<V: Vector3> Material<V> {
    /// Builds a material, rejecting negative or non-finite coefficients and
    /// a shininess outside `[0, 1e6]`.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::Material;
    /// let m = Material::new(Vec3::splat(0.2), Vec3::new(0.9, 0.5, 0.5), Vec3::ONE, 100.0).unwrap();
    /// assert_eq!(m.shininess, 100.0);
    /// assert_eq!(Material::new(Vec3::ONE, Vec3::ONE, Vec3::ONE, -1.0).unwrap_err().parameter, ilumina_lighting_math::Parameter::Shininess);
    /// ```
    pub fn new(ka: V, kd: V, ks: V, shininess: V::Scalar) -> Result<Self, ParameterError> {
        let material = Self { ka, kd, ks, shininess, ..Self::default() };
        material.validate()?;
        Ok(material)
    }

    /// The material itself once [`validate`](Self::validate) accepts it: build it with named
    /// fields, so that `ka`, `kd` and `ks` cannot be swapped.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::Material;
    /// let red = Material { ka: Vec3::splat(0.2), kd: Vec3::new(0.9, 0.5, 0.5), ..Material::default() }
    ///     .validated()?;
    /// let matte = Material { ks: Vec3::ZERO, ..Material::default() }.validated()?;
    /// assert!(red.has_specular() && !matte.has_specular());
    /// # Ok::<(), ilumina_lighting_math::ParameterError>(())
    /// ```
    pub fn validated(self) -> Result<Self, ParameterError> {
        self.validate().map(|()| self)
    }

    /// Checks every field against the domain; [`Material::new`] calls it.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_color(self.ka, Parameter::Ka)?;
        check_color(self.kd, Parameter::Kd)?;
        check_color(self.ks, Parameter::Ks)?;
        check_color(self.emission, Parameter::Emission)?;
        if !self.shininess.is_finite() {
            return Err(ParameterError::new(Parameter::Shininess, "must be finite (got NaN or infinity)"));
        }
        if self.shininess < V::Scalar::ZERO {
            return Err(ParameterError::new(Parameter::Shininess, "must not be negative"));
        }
        if self.shininess > V::Scalar::from_f64(MAX_SHININESS) {
            return Err(ParameterError::new(Parameter::Shininess, "must be at most 1e6"));
        }
        Ok(())
    }

    /// Whether the specular term can be non-zero (`Ks ≠ 0`).
    #[must_use]
    pub fn has_specular(&self) -> bool {
        self.ks.max_abs_component() > V::Scalar::ZERO
    }

    /// Whether the material emits light (`E ≠ 0`).
    #[must_use]
    pub fn has_emission(&self) -> bool {
        self.emission.max_abs_component() > V::Scalar::ZERO
    }

    /// The normal a face is lit with: `−normal` for a back face of a two-sided material
    /// (`GL_LIGHT_MODEL_TWO_SIDE`), else `normal` itself.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::Material;
    /// let leaf = Material { two_sided: true, ..Material::default() };
    /// assert_eq!(leaf.facing_normal(Vec3::Z, true), Vec3::NEG_Z);
    /// assert_eq!(leaf.facing_normal(Vec3::Z, false), Vec3::Z);
    /// assert_eq!(Material::default().facing_normal(Vec3::Z, true), Vec3::Z);
    /// ```
    #[inline]
    #[must_use]
    pub fn facing_normal(&self, normal: V, back_facing: bool) -> V {
        if self.two_sided && back_facing {
            -normal
        } else {
            normal
        }
    }

    /// The same material without its emission (`E = 0`): what a renderer lights a textured
    /// surface with before the texture multiplies it and `E` is added.
    #[must_use]
    pub fn without_emission(&self) -> Self {
        Self { emission: V::ZERO, ..*self }
    }

    /// The same material in another precision.
    #[must_use]
    pub fn convert<W: Vector3>(&self) -> Material<W> {
        Material {
            ka: crate::convert(self.ka),
            kd: crate::convert(self.kd),
            ks: crate::convert(self.ks),
            shininess: W::Scalar::from_f64(self.shininess.to_f64()),
            emission: crate::convert(self.emission),
            two_sided: self.two_sided,
        }
    }
}

impl<V: Vector3> Default for Material<V> {
    /// The lesson's material: `Ka = 0.2`, `Kd = (0.9, 0.5, 0.5)`, `Ks = 1`, `α = 100`; no
    /// emission, one-sided.
    fn default() -> Self {
        let s = |x: f64| V::Scalar::from_f64(x);
        Self {
            ka: V::splat(s(0.2)),
            kd: V::new(s(0.9), s(0.5), s(0.5)),
            ks: V::ONE,
            shininess: s(100.0),
            emission: V::ZERO,
            two_sided: false,
        }
    }
}
