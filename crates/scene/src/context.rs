//! The reading context: the scene file being read, and the typed checks its values pass
//! (finite, in range, a known spelling, within the budget), each error naming its key path.

use std::path::{Path, PathBuf};

use glam::Vec3;
use mesh::Budget;

use crate::{Choice, SceneError};

/// Where the values being read come from (the file, its folder, the budget), and the
/// checks every value passes, each error naming its key.
pub(crate) struct Context<'a> {
    pub file: &'a Path,
    pub directory: PathBuf,
    pub budget: Budget,
    /// Every file read so far.
    pub inputs: std::cell::RefCell<Vec<PathBuf>>,
    /// A model given directly: the mesh name its scene text spells, and the model's own path
    /// (which may not be UTF-8, so the text cannot hold it).
    pub model: Option<(String, PathBuf)>,
}

impl Context<'_> {
    /// A bad value at `key` of this file.
    pub fn error(&self, key: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::at(self.file, key, message)
    }

    /// Numbers narrowed to f32: NaN, infinities and values beyond f32's range are errors
    /// that say which.
    pub fn finite<const N: usize>(&self, key: &str, value: [f64; N]) -> Result<[f32; N], SceneError> {
        let mut out = [0.0f32; N];
        for (o, &x) in out.iter_mut().zip(&value) {
            if x.is_nan() {
                return Err(self.error(key, "must be finite (got NaN)"));
            }
            if x.is_infinite() {
                return Err(self.error(key, "must be finite (got infinity)"));
            }
            if x.abs() > f32::MAX as f64 {
                return Err(self.error(key, format!("{x:e} is beyond the range of a 32-bit float (±3.4e38)")));
            }
            *o = x as f32;
        }
        Ok(out)
    }

    /// A 3-vector, `default` where the key is absent.
    pub fn vector(&self, key: &str, value: Option<[f64; 3]>, default: Vec3) -> Result<Vec3, SceneError> {
        value.map(|v| self.finite(key, v).map(Vec3::from_array)).unwrap_or(Ok(default))
    }

    /// A color: a vector with no negative channel.
    pub fn color(&self, key: &str, value: Option<[f64; 3]>, default: Vec3) -> Result<Vec3, SceneError> {
        let c = self.vector(key, value, default)?;
        if c.min_element() < 0.0 {
            return Err(self.error(key, "a color must not be negative"));
        }
        Ok(c)
    }

    /// A number, `default` where the key is absent.
    pub fn scalar(&self, key: &str, value: Option<f64>, default: f32) -> Result<f32, SceneError> {
        match value {
            Some(v) => self.finite(key, [v]).map(|[x]| x),
            None => Ok(default),
        }
    }

    /// A path of the file, relative to the scene file's folder.
    pub fn resolve(&self, relative: &str) -> PathBuf {
        if let Some((spelled, path)) = &self.model {
            if spelled == relative {
                return path.clone();
            }
        }
        self.directory.join(relative)
    }

    /// The value `text` spells at `key` (`default` where the key is absent).
    pub fn choice<T: Choice>(&self, key: &str, text: Option<&str>, default: T) -> Result<T, SceneError> {
        match text {
            None => Ok(default),
            Some(text) => T::parse(text)
                .ok_or_else(|| self.error(key, format!("`{text}` is not one of {}", T::spellings()))),
        }
    }

    /// Counts `bytes` for `what` at `key`, or refuses them (bad input: over the budget).
    pub fn reserve(&self, key: &str, bytes: u64, what: impl std::fmt::Display) -> Result<(), SceneError> {
        self.budget.reserve(bytes, what).map_err(|e| self.error(key, e.to_string()))
    }
}

/// The scene file's key for a lighting-math parameter (an ambient light's `La` is its `color`).
pub(crate) fn scene_key(parameter: lighting_math::Parameter, ambient_light: bool) -> &'static str {
    use lighting_math::Parameter as P;
    match parameter {
        P::La if ambient_light => "color",
        P::La | P::Ka => "ambient",
        P::Ld | P::Kd => "diffuse",
        P::Ls | P::Ks => "specular",
        P::Position => "position",
        P::Direction => "direction",
        P::Attenuation => "attenuation",
        P::Cutoff => "cutoff",
        P::Inner => "inner",
        P::Exponent => "exponent",
        P::Shininess => "shininess",
        P::Emission => "emission",
        // A parameter lighting-math adds later: its own name.
        _ => parameter.name(),
    }
}
