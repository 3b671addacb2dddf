//! The material: the reflection coefficients `Ka`, `Kd`, `Ks` and the shininess `α`.

use crate::error::{check_color, Parameter, ParameterError};
use crate::{Real, Vector3};

/// A Phong material: `ka`, `kd`, `ks` (per R, G, B) and `shininess` (`α`).
///
/// See [the equation](crate#the-lighting-equation) for where each term enters.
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
        let material = Self { ka, kd, ks, shininess };
        material.validate()?;
        Ok(material)
    }

    /// The material itself once [`validate`](Self::validate) accepts it: build it with named
    /// fields, so that `ka`, `kd` and `ks` cannot be swapped.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::Material;
    /// let red = Material { ka: Vec3::splat(0.2), kd: Vec3::new(0.9, 0.5, 0.5), ks: Vec3::ONE, shininess: 100.0 }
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

    /// The same material in another precision.
    #[must_use]
    pub fn convert<W: Vector3>(&self) -> Material<W> {
        Material {
            ka: crate::convert(self.ka),
            kd: crate::convert(self.kd),
            ks: crate::convert(self.ks),
            shininess: W::Scalar::from_f64(self.shininess.to_f64()),
        }
    }
}

impl<V: Vector3> Default for Material<V> {
    /// The lesson's material: `Ka = 0.2`, `Kd = (0.9, 0.5, 0.5)`, `Ks = 1`, `α = 100`.
    fn default() -> Self {
        let s = |x: f64| V::Scalar::from_f64(x);
        Self { ka: V::splat(s(0.2)), kd: V::new(s(0.9), s(0.5), s(0.5)), ks: V::ONE, shininess: s(100.0) }
    }
}
