//! Where `v` comes from: the local viewer (`v = normalize(e − p)`, the default) or OpenGL's
//! infinite viewer (`GL_LIGHT_MODEL_LOCAL_VIEWER = GL_FALSE`: one `v` for every point).

use crate::{normalize, Real, Vector3};

/// The viewer model of a scene: which `v` the specular term sees
/// ([the fixed-function model](crate#emission-two-sided-lighting-and-the-infinite-viewer)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Viewer {
    /// `v = normalize(e − p)`, exact (the default).
    #[default]
    Local,
    /// `v = normalize(e − target)` everywhere: cheaper, and wrong near the eye.
    Infinite,
}

impl Viewer {
    /// Every viewer model, the default first.
    pub const EVERY: [Viewer; 2] = [Viewer::Local, Viewer::Infinite];

    /// The scene file's spelling: `local` or `infinite`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Viewer::Local => "local",
            Viewer::Infinite => "infinite",
        }
    }

    /// The model of a scene-file spelling, `None` for anything else.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::EVERY.into_iter().find(|v| v.name() == name)
    }

    /// The [`Eye`] of a camera at `eye` looking at `target` under this model.
    #[must_use]
    pub fn eye<V: Vector3>(self, eye: V, target: V) -> Eye<V> {
        match self {
            Viewer::Local => Eye::At(eye),
            Viewer::Infinite => Eye::infinite(eye, target),
        }
    }
}

impl core::fmt::Display for Viewer {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The eye as the equation sees it: a position (local viewer) or one direction `v`
/// (infinite viewer). A bare vector converts into [`Eye::At`], so [`shade`](crate::shade)
/// takes an eye position as it always has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye<V: Vector3 = glam::Vec3> {
    /// The eye at this position: `v = normalize(e − p)`, and `v = n` where `e = p`.
    At(V),
    /// The same `v` everywhere: a unit vector towards the viewer, or zero where the camera
    /// gives none (`eye = target`), and then `v = n`, the rule of the eye at `p`.
    Toward(V),
}

impl<V: Vector3> Eye<V> {
    /// The infinite viewer of a camera at `eye` looking at `target`: `v = normalize(eye −
    /// target)`, or zero (so `v = n`) where the two coincide or the difference is not finite.
    #[must_use]
    pub fn infinite(eye: V, target: V) -> Self {
        Eye::Toward(normalize(eye - target).unwrap_or(V::ZERO))
    }

    /// `v` at `point` with unit normal `normal`.
    #[inline(always)]
    #[must_use]
    pub fn direction_from(&self, point: V, normal: V) -> V {
        match *self {
            Eye::At(eye) => crate::direction_to_eye(eye, point, normal),
            Eye::Toward(v) => {
                if v.max_abs_component() > V::Scalar::ZERO {
                    v
                } else {
                    normal
                }
            }
        }
    }

    /// Whether `v` is the same at every point.
    #[must_use]
    pub fn is_infinite(&self) -> bool {
        matches!(self, Eye::Toward(_))
    }

    /// The same eye with its position mapped by `position` (a shift of frame); a direction
    /// is kept.
    #[must_use]
    pub fn map_position(self, position: impl Fn(V) -> V) -> Self {
        match self {
            Eye::At(eye) => Eye::At(position(eye)),
            toward => toward,
        }
    }

    /// The same eye in another precision.
    #[must_use]
    pub fn convert<W: Vector3>(&self) -> Eye<W> {
        match *self {
            Eye::At(eye) => Eye::At(crate::convert(eye)),
            Eye::Toward(v) => Eye::Toward(crate::convert(v)),
        }
    }
}

impl<V: Vector3> Default for Eye<V> {
    /// The eye at the origin.
    fn default() -> Self {
        Eye::At(V::ZERO)
    }
}

impl<V: Vector3> From<V> for Eye<V> {
    fn from(eye: V) -> Self {
        Eye::At(eye)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn infinite_viewer_is_constant_and_falls_back_to_the_normal() {
        let eye = Eye::infinite(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO);
        assert_eq!(eye.direction_from(Vec3::new(3.0, 1.0, 0.0), Vec3::X), Vec3::Z);
        assert_eq!(eye.direction_from(Vec3::new(-9.0, 4.0, 2.0), Vec3::Y), Vec3::Z);
        // eye = target: no view axis, v = n as for the eye at p.
        let none = Eye::infinite(Vec3::ONE, Vec3::ONE);
        assert_eq!(none, Eye::Toward(Vec3::ZERO));
        assert_eq!(none.direction_from(Vec3::ZERO, Vec3::Y), Vec3::Y);
        let huge = Eye::infinite(Vec3::splat(f32::MAX), Vec3::splat(-f32::MAX));
        assert!(huge.direction_from(Vec3::ZERO, Vec3::Y).is_finite());
        // The local viewer is the old rule.
        let local: Eye = Vec3::new(0.0, 0.0, 5.0).into();
        assert_eq!(local.direction_from(Vec3::new(0.0, 0.0, 1.0), Vec3::X), Vec3::Z);
        assert_eq!(local.direction_from(Vec3::new(0.0, 0.0, 5.0), Vec3::X), Vec3::X);
        assert_eq!(Viewer::from_name("infinite"), Some(Viewer::Infinite));
        assert_eq!(Viewer::from_name("far"), None);
    }
}
