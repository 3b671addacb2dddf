//! The error a constructor returns when a parameter is outside its domain.

use core::fmt;

use crate::Real;

/// A parameter outside the domain of [SPEC §1](crate#defined-at-the-extremes).
///
/// `parameter` names the field (`"attenuation"`, `"shininess"`, `"kd"`, …) so that
/// a scene loader can prefix it with its own key path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParameterError {
    /// The parameter's name, as the constructor spells it.
    pub parameter: &'static str,
    /// What is wrong with it.
    pub problem: &'static str,
}

impl ParameterError {
    /// Builds an error for `parameter`.
    pub const fn new(parameter: &'static str, problem: &'static str) -> Self {
        Self { parameter, problem }
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` {}", self.parameter, self.problem)
    }
}

impl core::error::Error for ParameterError {}

/// Checks a colour-like vector: finite and never negative.
pub(crate) fn check_colour<V: crate::Vector3>(
    value: V,
    parameter: &'static str,
) -> Result<V, ParameterError> {
    if !value.is_finite() {
        return Err(ParameterError::new(parameter, "must be finite (got NaN or infinity)"));
    }
    if value.min_component() < V::Scalar::ZERO {
        return Err(ParameterError::new(parameter, "must not be negative"));
    }
    Ok(value)
}

/// Checks that a vector is finite.
pub(crate) fn check_finite<V: crate::Vector3>(
    value: V,
    parameter: &'static str,
) -> Result<V, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::new(parameter, "must be finite (got NaN or infinity)"))
    }
}
