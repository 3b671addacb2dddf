//! The error a constructor returns when a parameter is outside its domain.

use core::fmt;

use crate::Real;

/// The parameters the constructors check, by the lesson's names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Parameter {
    /// `La`, a light's ambient color.
    La,
    /// `Ld`, a light's diffuse color.
    Ld,
    /// `Ls`, a light's specular color.
    Ls,
    /// A light's position `P`.
    Position,
    /// A light's direction.
    Direction,
    /// The attenuation coefficients `kc`, `kl`, `kq`.
    Attenuation,
    /// A spot light's outer half-angle.
    Cutoff,
    /// A spot light's inner half-angle.
    Inner,
    /// A spot light's falloff exponent.
    Exponent,
    /// `Ka`.
    Ka,
    /// `Kd`.
    Kd,
    /// `Ks`.
    Ks,
    /// `α`.
    Shininess,
    /// `E`, a material's emission.
    Emission,
}

impl Parameter {
    /// The name as the code spells it (`la`, `attenuation`, `shininess`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Parameter::La => "la",
            Parameter::Ld => "ld",
            Parameter::Ls => "ls",
            Parameter::Position => "position",
            Parameter::Direction => "direction",
            Parameter::Attenuation => "attenuation",
            Parameter::Cutoff => "cutoff",
            Parameter::Inner => "inner",
            Parameter::Exponent => "exponent",
            Parameter::Ka => "ka",
            Parameter::Kd => "kd",
            Parameter::Ks => "ks",
            Parameter::Shininess => "shininess",
            Parameter::Emission => "emission",
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A parameter outside the domain of [the documented domain](crate#defined-at-the-extremes): which one,
/// so that a scene loader can name its own key for it, and what is wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParameterError {
    /// The parameter.
    pub parameter: Parameter,
    /// What is wrong with it.
    pub problem: &'static str,
}

impl ParameterError {
    /// Builds an error for `parameter`.
    #[must_use]
    pub const fn new(parameter: Parameter, problem: &'static str) -> Self {
        Self { parameter, problem }
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` {}", self.parameter, self.problem)
    }
}

impl core::error::Error for ParameterError {}

/// Checks a color-like vector: finite and never negative.
pub(crate) fn check_color<V: crate::Vector3>(value: V, parameter: Parameter) -> Result<V, ParameterError> {
    if !value.is_finite() {
        return Err(ParameterError::new(parameter, "must be finite (got NaN or infinity)"));
    }
    if value.min_component() < V::Scalar::ZERO {
        return Err(ParameterError::new(parameter, "must not be negative"));
    }
    Ok(value)
}

/// Checks that a vector is finite.
pub(crate) fn check_finite<V: crate::Vector3>(value: V, parameter: Parameter) -> Result<V, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::new(parameter, "must be finite (got NaN or infinity)"))
    }
}
