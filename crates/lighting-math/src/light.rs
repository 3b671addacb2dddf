//! The four light types of the lesson: ambient, point, directional and spot.

use crate::error::{check_color, check_finite, Parameter, ParameterError};
use crate::{normalize, Real, Vector3};

/// The attenuation coefficients `[kc, kl, kq]` of `1 / (kc + kl·d + kq·d²)`.
///
/// Valid when all three are finite and `≥ 0` and at least one is `> 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attenuation<S: Real = f32> {
    /// `kc`: constant coefficient.
    pub kc: S,
    /// `kl`: linear coefficient.
    pub kl: S,
    /// `kq`: quadratic coefficient.
    pub kq: S,
}

impl<S: Real> Attenuation<S> {
    /// No attenuation: `kc = 1, kl = kq = 0`.
    pub const NONE: Self = Self { kc: S::ONE, kl: S::ZERO, kq: S::ZERO };

    /// Builds coefficients, rejecting NaN, negative values and all zeros.
    ///
    /// ```
    /// let lesson = ilumina_lighting_math::Attenuation::new(0.0001_f32, 0.03, 0.01).unwrap();
    /// assert!(ilumina_lighting_math::Attenuation::new(0.0_f32, 0.0, 0.0).is_err());
    /// # let _ = lesson;
    /// ```
    pub fn new(kc: S, kl: S, kq: S) -> Result<Self, ParameterError> {
        let attenuation = Self { kc, kl, kq };
        attenuation.validate()?;
        Ok(attenuation)
    }

    /// Checks the coefficients; [`Attenuation::new`] calls it.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let all = [self.kc, self.kl, self.kq];
        if all.iter().any(|k| !k.is_finite()) {
            return Err(ParameterError::new(Parameter::Attenuation, "must be finite (got NaN or infinity)"));
        }
        if all.iter().any(|&k| k < S::ZERO) {
            return Err(ParameterError::new(Parameter::Attenuation, "coefficients must not be negative"));
        }
        if all.iter().all(|&k| k == S::ZERO) {
            return Err(ParameterError::new(Parameter::Attenuation, "coefficients must not all be zero"));
        }
        Ok(())
    }

    /// Whether `f_att = 1` at every distance (`kc = 1`, `kl = kq = 0`).
    #[must_use]
    pub fn is_trivial(&self) -> bool {
        self.kc == S::ONE && self.kl == S::ZERO && self.kq == S::ZERO
    }

    /// The same coefficients in another precision.
    #[must_use]
    pub fn convert<T: Real>(&self) -> Attenuation<T> {
        let c = |x: S| T::from_f64(x.to_f64());
        Attenuation { kc: c(self.kc), kl: c(self.kl), kq: c(self.kq) }
    }
}

impl<S: Real> Default for Attenuation<S> {
    fn default() -> Self {
        Self::NONE
    }
}

/// A light's three colors, named: `La` (ambient), `Ld` (diffuse), `Ls` (specular).
///
/// The default is the scene file's: no ambient, white diffuse and specular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightColors<V: Vector3 = glam::Vec3> {
    /// `La`: the light's own ambient color (never attenuated).
    pub la: V,
    /// `Ld`: its diffuse color.
    pub ld: V,
    /// `Ls`: its specular color.
    pub ls: V,
}

impl<V: Vector3> Default for LightColors<V> {
    fn default() -> Self {
        Self { la: V::ZERO, ld: V::ONE, ls: V::ONE }
    }
}

impl<V: Vector3> LightColors<V> {
    /// The same color in all three.
    #[must_use]
    pub fn all(color: V) -> Self {
        Self { la: color, ld: color, ls: color }
    }

    /// `color` as `Ld` and `Ls`, no ambient.
    #[must_use]
    pub fn direct(color: V) -> Self {
        Self { la: V::ZERO, ld: color, ls: color }
    }

    /// Checks the three: finite and never negative.
    fn checked(self) -> Result<Self, ParameterError> {
        Ok(Self {
            la: check_color(self.la, Parameter::La)?,
            ld: check_color(self.ld, Parameter::Ld)?,
            ls: check_color(self.ls, Parameter::Ls)?,
        })
    }
}

/// Ambient light: adds `Ka ⊙ La` everywhere, never attenuated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientLight<V: Vector3 = glam::Vec3> {
    /// `La`.
    pub la: V,
}

impl<V: Vector3> AmbientLight<V> {
    /// Builds an ambient light, rejecting a negative or non-finite `la`.
    pub fn new(la: V) -> Result<Self, ParameterError> {
        Ok(Self { la: check_color(la, Parameter::La)? })
    }

    /// Checks `la` (finite, never negative), as [`AmbientLight::new`] does.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_color(self.la, Parameter::La).map(|_| ())
    }
}

/// A point light: emits in all directions from `position`, attenuated with distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight<V: Vector3 = glam::Vec3> {
    /// `P`: where the light is, in world space.
    pub position: V,
    /// `La`: this light's ambient color (never attenuated).
    pub la: V,
    /// `Ld`: diffuse color.
    pub ld: V,
    /// `Ls`: specular color.
    pub ls: V,
    /// `kc`, `kl`, `kq`.
    pub attenuation: Attenuation<V::Scalar>,
}

impl<V: Vector3> PointLight<V> {
    /// Builds a point light, validating every parameter.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::{Attenuation, LightColors, PointLight};
    /// let lesson = PointLight::new(
    ///     Vec3::new(-5.0, -5.0, 5.0),
    ///     LightColors::all(Vec3::ONE),
    ///     Attenuation::new(0.0001, 0.03, 0.01).unwrap(),
    /// )
    /// .unwrap();
    /// assert_eq!(lesson.position.x, -5.0);
    /// ```
    pub fn new(
        position: V,
        colors: LightColors<V>,
        attenuation: Attenuation<V::Scalar>,
    ) -> Result<Self, ParameterError> {
        attenuation.validate()?;
        let colors = colors.checked()?;
        Ok(Self {
            position: check_finite(position, Parameter::Position)?,
            la: colors.la,
            ld: colors.ld,
            ls: colors.ls,
            attenuation,
        })
    }

    /// A white point light at `position`: `La = 0`, `Ld = Ls = 1`, not attenuated
    /// ([`Attenuation::NONE`]). Checked by [`validated`](Self::validated), not here.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::{LightColors, PointLight};
    /// // The lesson's light, as the equation reads: P, La = Ld = Ls = 1, kc kl kq.
    /// let lesson = PointLight::at(Vec3::new(-5.0, -5.0, 5.0))
    ///     .with_colors(LightColors::all(Vec3::ONE))
    ///     .attenuated(0.0001, 0.03, 0.01)
    ///     .validated()?;
    /// assert_eq!(lesson.attenuation.kl, 0.03);
    /// assert!(PointLight::at(Vec3::ZERO).attenuated(0.0, 0.0, 0.0).validated().is_err());
    /// # Ok::<(), ilumina_lighting_math::ParameterError>(())
    /// ```
    #[must_use]
    pub fn at(position: V) -> Self {
        let LightColors { la, ld, ls } = LightColors::default();
        Self { position, la, ld, ls, attenuation: Attenuation::NONE }
    }

    /// The same light with `La`, `Ld` and `Ls` from `colors`.
    #[must_use]
    pub fn with_colors(self, colors: LightColors<V>) -> Self {
        Self { la: colors.la, ld: colors.ld, ls: colors.ls, ..self }
    }

    /// The same light attenuated by `1 / (kc + kl·d + kq·d²)`.
    #[must_use]
    pub fn attenuated(self, kc: V::Scalar, kl: V::Scalar, kq: V::Scalar) -> Self {
        Self { attenuation: Attenuation { kc, kl, kq }, ..self }
    }

    /// Checks every field, as [`PointLight::new`] does.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_finite(self.position, Parameter::Position)?;
        self.attenuation.validate()?;
        LightColors { la: self.la, ld: self.ld, ls: self.ls }.checked().map(|_| ())
    }

    /// The light itself once [`validate`](Self::validate) accepts it.
    pub fn validated(self) -> Result<Self, ParameterError> {
        self.validate().map(|()| self)
    }
}

/// A directional light: parallel rays travelling along `direction` (like the sun).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight<V: Vector3 = glam::Vec3> {
    /// Unit vector: where the light travels (so `l = −direction`).
    pub direction: V,
    /// `La`.
    pub la: V,
    /// `Ld`.
    pub ld: V,
    /// `Ls`.
    pub ls: V,
}

impl<V: Vector3> DirectionalLight<V> {
    /// Builds a directional light; `direction` is normalized and must not be zero.
    pub fn new(direction: V, colors: LightColors<V>) -> Result<Self, ParameterError> {
        let colors = colors.checked()?;
        Ok(Self { direction: unit_direction(direction)?, la: colors.la, ld: colors.ld, ls: colors.ls })
    }

    /// A white light travelling along `direction` (any length: [`validated`](Self::validated)
    /// normalizes it): `La = 0`, `Ld = Ls = 1`.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::DirectionalLight;
    /// let sun = DirectionalLight::along(Vec3::new(0.0, 0.0, -2.0)).validated()?;
    /// assert_eq!(sun.direction, Vec3::NEG_Z);
    /// # Ok::<(), ilumina_lighting_math::ParameterError>(())
    /// ```
    #[must_use]
    pub fn along(direction: V) -> Self {
        let LightColors { la, ld, ls } = LightColors::default();
        Self { direction, la, ld, ls }
    }

    /// The same light with `La`, `Ld` and `Ls` from `colors`.
    #[must_use]
    pub fn with_colors(self, colors: LightColors<V>) -> Self {
        Self { la: colors.la, ld: colors.ld, ls: colors.ls, ..self }
    }

    /// Checks every field: finite colours never negative, a unit `direction`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_unit(self.direction)?;
        LightColors { la: self.la, ld: self.ld, ls: self.ls }.checked().map(|_| ())
    }

    /// The light with its direction normalized, once its fields are valid.
    pub fn validated(self) -> Result<Self, ParameterError> {
        let light = Self { direction: unit_direction(self.direction)?, ..self };
        light.validate().map(|()| light)
    }
}

/// The cone of a spot light, kept as cosines so that [`spot_factor`](crate::spot_factor)
/// needs no trigonometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotCone<S: Real = f32> {
    /// `cos(cutoff)`: outside this the spot gives nothing.
    pub cos_cutoff: S,
    /// `cos(inner)`: inside this the ramp is 1.
    pub cos_inner: S,
    /// The falloff exponent `max(cosθ, 0)^exponent`.
    pub exponent: S,
}

impl<S: Real> SpotCone<S> {
    /// Builds a cone from half-angles in degrees: `0 < inner ≤ cutoff ≤ 90`, `exponent ≥ 0`.
    pub fn from_degrees(cutoff: S, inner: S, exponent: S) -> Result<Self, ParameterError> {
        let cone = Self::from_degrees_unchecked(cutoff, inner, exponent);
        cone.validate()?;
        Ok(cone)
    }

    /// The cone of these half-angles without the check: an angle outside `(0°, 90°]` is kept
    /// as a NaN cosine, which [`SpotCone::validate`] refuses naming the angle.
    fn from_degrees_unchecked(cutoff: S, inner: S, exponent: S) -> Self {
        let cosine = |degrees: S| {
            if degrees > S::ZERO && degrees <= S::from_f64(90.0) {
                (degrees * S::from_f64(core::f64::consts::PI / 180.0)).cos()
            } else {
                S::from_f64(f64::NAN)
            }
        };
        Self { cos_cutoff: cosine(cutoff), cos_inner: cosine(inner), exponent }
    }

    /// Checks the cosines: `0 ≤ cos_cutoff ≤ cos_inner ≤ 1` (so `0 < inner ≤ cutoff ≤ 90°`;
    /// a cosine down to `−1e-6`, the rounding of `cos 90°`, counts as 0)
    /// and a finite `exponent ≥ 0`.
    pub fn validate(&self) -> Result<(), ParameterError> {
        // cos 90° rounds to −4.4e-8 in f32 (and −6e-17 in f64): a 90° cone is in the domain.
        let in_unit = |c: S| c.is_finite() && c >= S::from_f64(-1e-6) && c <= S::ONE;
        if !in_unit(self.cos_cutoff) {
            return Err(ParameterError::new(Parameter::Cutoff, "must be in (0°, 90°]"));
        }
        if !in_unit(self.cos_inner) {
            return Err(ParameterError::new(Parameter::Inner, "must be in (0°, cutoff]"));
        }
        if self.cos_inner < self.cos_cutoff {
            return Err(ParameterError::new(Parameter::Inner, "must not be larger than cutoff"));
        }
        if !self.exponent.is_finite() || self.exponent < S::ZERO {
            return Err(ParameterError::new(Parameter::Exponent, "must be finite and not negative"));
        }
        Ok(())
    }

    /// The same cone in another precision.
    #[must_use]
    pub fn convert<T: Real>(&self) -> SpotCone<T> {
        let c = |x: S| T::from_f64(x.to_f64());
        SpotCone { cos_cutoff: c(self.cos_cutoff), cos_inner: c(self.cos_inner), exponent: c(self.exponent) }
    }
}

/// A spot light: a point light restricted to a cone around `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight<V: Vector3 = glam::Vec3> {
    /// `P`: where the light is.
    pub position: V,
    /// Unit vector `s`: the cone's axis, where the light points.
    pub direction: V,
    /// `La`.
    pub la: V,
    /// `Ld`.
    pub ld: V,
    /// `Ls`.
    pub ls: V,
    /// `kc`, `kl`, `kq`.
    pub attenuation: Attenuation<V::Scalar>,
    /// The cone (cosines of `cutoff` and `inner`, and the exponent).
    pub cone: SpotCone<V::Scalar>,
}

impl<V: Vector3> SpotLight<V> {
    /// Builds a spot light at `position` pointing along `direction`, with its `cone`
    /// ([`SpotCone::from_degrees`]).
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::{Attenuation, LightColors, SpotCone, SpotLight};
    /// let torch = SpotLight::new(
    ///     Vec3::new(0.0, 0.0, 3.0),
    ///     Vec3::NEG_Z,
    ///     LightColors::direct(Vec3::ONE),
    ///     Attenuation::NONE,
    ///     SpotCone::from_degrees(30.0, 20.0, 2.0).unwrap(),
    /// )
    /// .unwrap();
    /// assert_eq!(torch.direction, Vec3::NEG_Z);
    /// ```
    pub fn new(
        position: V,
        direction: V,
        colors: LightColors<V>,
        attenuation: Attenuation<V::Scalar>,
        cone: SpotCone<V::Scalar>,
    ) -> Result<Self, ParameterError> {
        attenuation.validate()?;
        let colors = colors.checked()?;
        Ok(Self {
            position: check_finite(position, Parameter::Position)?,
            direction: unit_direction(direction)?,
            la: colors.la,
            ld: colors.ld,
            ls: colors.ls,
            attenuation,
            cone,
        })
    }

    /// A white spot light at `position` pointing along `direction` (any length:
    /// [`validated`](Self::validated) normalizes it), not attenuated, with a hard-edged 45°
    /// cone. Checked by [`validated`](Self::validated), not here.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::Vec3;
    /// use ilumina_lighting_math::SpotLight;
    /// let torch = SpotLight::at(Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z)
    ///     .with_cone_degrees(30.0, 20.0, 2.0)
    ///     .attenuated(1.0, 0.1, 0.0)
    ///     .validated()?;
    /// assert!((torch.cone.cos_cutoff - 30f32.to_radians().cos()).abs() < 1e-6);
    /// // A cone past 90° is refused, naming the cutoff.
    /// let wide = SpotLight::at(Vec3::ZERO, Vec3::NEG_Z).with_cone_degrees(120.0, 120.0, 0.0);
    /// assert_eq!(wide.validated().unwrap_err().parameter, ilumina_lighting_math::Parameter::Cutoff);
    /// # Ok::<(), ilumina_lighting_math::ParameterError>(())
    /// ```
    #[must_use]
    pub fn at(position: V, direction: V) -> Self {
        let LightColors { la, ld, ls } = LightColors::default();
        let s = |x: f64| V::Scalar::from_f64(x);
        let cos_45 = s(core::f64::consts::FRAC_1_SQRT_2);
        let cone = SpotCone { cos_cutoff: cos_45, cos_inner: cos_45, exponent: s(0.0) };
        Self { position, direction, la, ld, ls, attenuation: Attenuation::NONE, cone }
    }

    /// The same light with `La`, `Ld` and `Ls` from `colors`.
    #[must_use]
    pub fn with_colors(self, colors: LightColors<V>) -> Self {
        Self { la: colors.la, ld: colors.ld, ls: colors.ls, ..self }
    }

    /// The same light attenuated by `1 / (kc + kl·d + kq·d²)`.
    #[must_use]
    pub fn attenuated(self, kc: V::Scalar, kl: V::Scalar, kq: V::Scalar) -> Self {
        Self { attenuation: Attenuation { kc, kl, kq }, ..self }
    }

    /// The same light with `cone`.
    #[must_use]
    pub fn with_cone(self, cone: SpotCone<V::Scalar>) -> Self {
        Self { cone, ..self }
    }

    /// The same light with the cone of half-angles `cutoff` and `inner` (degrees) and falloff
    /// `exponent`, as [`SpotCone::from_degrees`]; an angle outside `(0°, 90°]` is kept as a
    /// NaN cosine, so that [`validated`](Self::validated) names it.
    #[must_use]
    pub fn with_cone_degrees(self, cutoff: V::Scalar, inner: V::Scalar, exponent: V::Scalar) -> Self {
        self.with_cone(SpotCone::from_degrees_unchecked(cutoff, inner, exponent))
    }

    /// Checks every field: as [`SpotLight::new`] does, with a unit `direction` and a valid
    /// cone ([`SpotCone::validate`]).
    pub fn validate(&self) -> Result<(), ParameterError> {
        check_finite(self.position, Parameter::Position)?;
        check_unit(self.direction)?;
        self.attenuation.validate()?;
        self.cone.validate()?;
        LightColors { la: self.la, ld: self.ld, ls: self.ls }.checked().map(|_| ())
    }

    /// The light with its direction normalized, once its fields are valid.
    pub fn validated(self) -> Result<Self, ParameterError> {
        let light = Self { direction: unit_direction(self.direction)?, ..self };
        light.validate().map(|()| light)
    }
}

/// A direction kept in a public field must be of unit length: the terms take `l = −direction`
/// without normalizing it again. Rounding of a normalized f32 vector is far inside the slack.
fn check_unit<V: Vector3>(direction: V) -> Result<(), ParameterError> {
    check_finite(direction, Parameter::Direction)?;
    let length = crate::length(direction);
    if (length - V::Scalar::ONE).abs() > V::Scalar::from_f64(1e-3) {
        return Err(ParameterError::new(
            Parameter::Direction,
            "must be a unit vector (normalize it, or use validated)",
        ));
    }
    Ok(())
}

fn unit_direction<V: Vector3>(direction: V) -> Result<V, ParameterError> {
    check_finite(direction, Parameter::Direction)?;
    normalize(direction).ok_or(ParameterError::new(Parameter::Direction, "must not be the zero vector"))
}

/// Any of the four light types.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light<V: Vector3 = glam::Vec3> {
    /// See [`AmbientLight`].
    Ambient(AmbientLight<V>),
    /// See [`PointLight`].
    Point(PointLight<V>),
    /// See [`DirectionalLight`].
    Directional(DirectionalLight<V>),
    /// See [`SpotLight`].
    Spot(SpotLight<V>),
}

impl<V: Vector3> Light<V> {
    /// Checks the light's fields (see each type's `validate`).
    pub fn validate(&self) -> Result<(), ParameterError> {
        match self {
            Light::Ambient(l) => l.validate(),
            Light::Point(l) => l.validate(),
            Light::Directional(l) => l.validate(),
            Light::Spot(l) => l.validate(),
        }
    }

    /// `La` of the light (its ambient color).
    #[must_use]
    pub fn la(&self) -> V {
        match self {
            Light::Ambient(l) => l.la,
            Light::Point(l) => l.la,
            Light::Directional(l) => l.la,
            Light::Spot(l) => l.la,
        }
    }

    /// `Ls` of the light (zero for an ambient light).
    #[must_use]
    pub fn ls(&self) -> V {
        match self {
            Light::Ambient(_) => V::ZERO,
            Light::Point(l) => l.ls,
            Light::Directional(l) => l.ls,
            Light::Spot(l) => l.ls,
        }
    }

    /// The light moved into the frame centred on `origin`: a point or spot light's position
    /// minus `origin`, formed in f64 and rounded once, so that a renderer shading relative to
    /// the eye (far from the world origin) keeps the light's position exact. Directions and
    /// colors are unchanged.
    ///
    /// ```
    /// use ilumina_lighting_math::glam::{DVec3, Vec3};
    /// use ilumina_lighting_math::{Attenuation, Light, LightColors, PointLight};
    /// let light: Light =
    ///     PointLight::new(Vec3::new(1e7, 0.0, 1.0), LightColors::default(), Attenuation::default())
    ///         .unwrap()
    ///         .into();
    /// let Light::Point(moved) = light.relative_to(DVec3::new(1e7, 0.0, 0.0)) else { unreachable!() };
    /// assert_eq!(moved.position, Vec3::Z);
    /// ```
    #[must_use]
    pub fn relative_to(&self, origin: glam::DVec3) -> Light<V> {
        let shift = |p: V| -> V {
            let [x, y, z] = p.to_array().map(Real::to_f64);
            let moved = glam::DVec3::new(x, y, z) - origin;
            V::new(V::Scalar::from_f64(moved.x), V::Scalar::from_f64(moved.y), V::Scalar::from_f64(moved.z))
        };
        self.map_geometry(shift, |d| d)
    }

    /// The light with its position mapped by `position` and its direction by `direction`
    /// (for a model matrix, say); colors, attenuation and the cone are unchanged, and an
    /// ambient light is returned as it is.
    #[must_use]
    pub fn map_geometry(&self, position: impl Fn(V) -> V, direction: impl Fn(V) -> V) -> Light<V> {
        match *self {
            Light::Point(mut p) => {
                p.position = position(p.position);
                Light::Point(p)
            }
            Light::Spot(mut s) => {
                s.position = position(s.position);
                s.direction = direction(s.direction);
                Light::Spot(s)
            }
            Light::Directional(mut d) => {
                d.direction = direction(d.direction);
                Light::Directional(d)
            }
            ambient => ambient,
        }
    }

    /// The same light in another precision.
    #[must_use]
    pub fn convert<W: Vector3>(&self) -> Light<W> {
        use crate::convert as c;
        match *self {
            Light::Ambient(l) => Light::Ambient(AmbientLight { la: c(l.la) }),
            Light::Point(l) => Light::Point(PointLight {
                position: c(l.position),
                la: c(l.la),
                ld: c(l.ld),
                ls: c(l.ls),
                attenuation: l.attenuation.convert(),
            }),
            Light::Directional(l) => Light::Directional(DirectionalLight {
                direction: c(l.direction),
                la: c(l.la),
                ld: c(l.ld),
                ls: c(l.ls),
            }),
            Light::Spot(l) => Light::Spot(SpotLight {
                position: c(l.position),
                direction: c(l.direction),
                la: c(l.la),
                ld: c(l.ld),
                ls: c(l.ls),
                attenuation: l.attenuation.convert(),
                cone: l.cone.convert(),
            }),
        }
    }
}

impl<V: Vector3> From<AmbientLight<V>> for Light<V> {
    fn from(l: AmbientLight<V>) -> Self {
        Light::Ambient(l)
    }
}
impl<V: Vector3> From<PointLight<V>> for Light<V> {
    fn from(l: PointLight<V>) -> Self {
        Light::Point(l)
    }
}
impl<V: Vector3> From<DirectionalLight<V>> for Light<V> {
    fn from(l: DirectionalLight<V>) -> Self {
        Light::Directional(l)
    }
}
impl<V: Vector3> From<SpotLight<V>> for Light<V> {
    fn from(l: SpotLight<V>) -> Self {
        Light::Spot(l)
    }
}
