//! The one validation of a scene, whoever built it: the loader calls it on what it resolved,
//! the renderers on what they are given, so a value put in a public field is checked as a
//! value read from a file is.

use std::fmt;

use glam::Vec3;

use crate::budget::{check_budget, SizeError, DEFAULT_MEMORY_BUDGET};
use crate::context::scene_key;
use crate::{Camera, Object, Output, Scene};

/// Why a scene cannot be rendered: its size, or a field out of its domain.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum InvalidScene {
    /// The image has no pixels, is too large, or does not fit the memory budget.
    Size(SizeError),
    /// A field out of its domain.
    Field {
        /// The field's path, spelled as the scene file's keys (`objects[0].parts[1].material.diffuse`).
        field: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl InvalidScene {
    /// The field's path as the scene file spells it (`output` for a size).
    #[must_use]
    pub fn field(&self) -> &str {
        match self {
            InvalidScene::Size(_) => "output",
            InvalidScene::Field { field, .. } => field,
        }
    }

    /// What is wrong, without the field.
    #[must_use]
    pub fn problem(&self) -> String {
        match self {
            InvalidScene::Size(size) => size.to_string(),
            InvalidScene::Field { problem, .. } => problem.clone(),
        }
    }

    pub(crate) fn at(field: impl Into<String>, problem: impl Into<String>) -> Self {
        InvalidScene::Field { field: field.into(), problem: problem.into() }
    }
}

impl fmt::Display for InvalidScene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InvalidScene::Size(size) => write!(f, "output: {size}"),
            InvalidScene::Field { field, problem } => write!(f, "{field}: {problem}"),
        }
    }
}

impl std::error::Error for InvalidScene {}

fn check_color(field: &str, color: Vec3) -> Result<(), InvalidScene> {
    if !color.is_finite() {
        return Err(InvalidScene::at(field, "must be finite (got NaN or infinity)"));
    }
    if color.min_element() < 0.0 {
        return Err(InvalidScene::at(field, "must not be negative"));
    }
    Ok(())
}

fn check_finite(field: &str, vector: Vec3) -> Result<(), InvalidScene> {
    if vector.is_finite() {
        Ok(())
    } else {
        Err(InvalidScene::at(field, "must be finite (got NaN or infinity)"))
    }
}

impl Output {
    /// Checks what does not depend on the budget: 1 or 4 samples, a finite background (the
    /// size is checked against the budget by [`Scene::validate_within`]). A program may clear
    /// to a negative colour, a sentinel no lit pixel takes (the scene file's `background` must
    /// not be negative: the loader checks that).
    pub fn validate(&self) -> Result<(), InvalidScene> {
        if self.samples != 1 && self.samples != 4 {
            return Err(InvalidScene::at("output.samples", format!("must be 1 or 4, got {}", self.samples)));
        }
        check_finite("output.background", self.background)
    }
}

impl Camera {
    /// Checks the camera: finite vectors, `0° < fov_y < 180°`, `0 < near < far`, the eye apart
    /// from the target and `up` not along the view direction.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        check_finite("camera.eye", self.eye)?;
        check_finite("camera.target", self.target)?;
        check_finite("camera.up", self.up)?;
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(InvalidScene::at("camera.fov_y", "must be in (0°, 180°)"));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err(InvalidScene::at("camera.near", "must be greater than 0"));
        }
        if !(self.far > self.near && self.far.is_finite()) {
            return Err(InvalidScene::at("camera.far", "must be greater than near"));
        }
        let forward = self.target - self.eye;
        if lighting_math::normalize(forward).is_none() {
            return Err(InvalidScene::at("camera.target", "must differ from the eye"));
        }
        if lighting_math::normalize(forward.cross(self.up)).is_none() {
            return Err(InvalidScene::at("camera.up", "must not be zero or parallel to the view direction"));
        }
        Ok(())
    }
}

impl Object {
    /// Checks the object: its mesh ([`mesh::Mesh::validate`]) with at least one triangle, an
    /// invertible finite model matrix, a finite colour never negative, and each part's
    /// triangles and material. The error's field is the object's own (`mesh`,
    /// `parts[1].material.diffuse`); [`Scene::validate`] puts `objects[i].` before it.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        self.mesh.validate().map_err(|e| InvalidScene::at("mesh", e.to_string()))?;
        if self.mesh.triangle_count() == 0 {
            return Err(InvalidScene::at("mesh", "has no triangles"));
        }
        let determinant = self.model.determinant();
        if !self.model.is_finite() || !determinant.is_finite() || determinant == 0.0 {
            return Err(InvalidScene::at("model", "must be finite and invertible (no zero scale)"));
        }
        check_color("color", self.color)?;
        for (p, part) in self.parts.iter().enumerate() {
            let range = &part.indices;
            if range.start % 3 != 0
                || range.end % 3 != 0
                || range.start > range.end
                || range.end > self.mesh.indices.len()
            {
                return Err(InvalidScene::at(
                    format!("parts[{p}].indices"),
                    format!(
                        "{range:?} is not whole triangles of the mesh's {} indices",
                        self.mesh.indices.len()
                    ),
                ));
            }
            part.material.validate().map_err(|e| {
                InvalidScene::at(format!("parts[{p}].material.{}", scene_key(e.parameter, false)), e.problem)
            })?;
        }
        Ok(())
    }
}

impl Scene {
    /// [`Scene::validate_within`] the default budget ([`DEFAULT_MEMORY_BUDGET`], 2 GiB).
    pub fn validate(&self) -> Result<(), InvalidScene> {
        self.validate_within(DEFAULT_MEMORY_BUDGET)
    }

    /// Checks every field a renderer reads, whoever filled it: the size against `budget` bytes
    /// ([`check_budget`], with the scene's triangles), the output, the camera, a finite
    /// `error_budget > 0`, each light ([`lighting_math::Light::validate`]), each object
    /// ([`Object::validate`]) and the lines' finite ends and colours.
    pub fn validate_within(&self, budget: u64) -> Result<(), InvalidScene> {
        let output = &self.output;
        self.output.validate()?;
        check_budget(output.width, output.height, output.samples, self.triangle_count() as u64, budget)
            .map_err(InvalidScene::Size)?;
        self.camera.validate()?;
        // 0 shades every adaptive triangle per pixel, +∞ none (the file asks for a finite one).
        if !(self.error_budget >= 0.0) {
            return Err(InvalidScene::at("error_budget", "must not be negative or NaN"));
        }
        for (i, light) in self.lights.iter().enumerate() {
            light.validate().map_err(|e| {
                let ambient = matches!(light, lighting_math::Light::Ambient(_));
                InvalidScene::at(format!("lights[{i}].{}", scene_key(e.parameter, ambient)), e.problem)
            })?;
        }
        // No allocation unless there is an error: the renderers validate every frame.
        for (i, object) in self.objects.iter().enumerate() {
            object.validate().map_err(|e| match e {
                InvalidScene::Field { field, problem } => {
                    InvalidScene::Field { field: format!("objects[{i}].{field}"), problem }
                }
                other => other,
            })?;
        }
        for (i, line) in self.lines.iter().enumerate() {
            let finite = line.start.is_finite() && line.end.is_finite();
            let colors = [line.start_color, line.end_color];
            if !finite || colors.iter().any(|c| !c.is_finite() || c.min_element() < 0.0) {
                return Err(InvalidScene::at(
                    format!("lines[{i}]"),
                    "ends must be finite, colours finite and not negative",
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Part, SceneError};
    use glam::Mat4;
    use lighting_math::{Material, PointLight};
    use std::sync::Arc;

    fn cube_scene() -> Scene {
        Scene::builder()
            .size(32, 24)
            .light(PointLight::at(Vec3::new(-5.0, -5.0, 5.0)))
            .object(Object::new(mesh::primitives::cube(Vec3::ONE), Material::default(), Mat4::IDENTITY))
            .build()
            .unwrap()
    }

    fn field_of(scene: &Scene) -> String {
        scene.validate().unwrap_err().field().to_string()
    }

    #[test]
    fn every_public_field_out_of_its_domain_is_named() {
        let good = cube_scene();
        assert_eq!(good.validate(), Ok(()));
        type BreakIt = Box<dyn Fn(&mut Scene)>;
        let cases: Vec<(&str, BreakIt)> = vec![
            ("output", Box::new(|s| s.output.width = 0)),
            ("output", Box::new(|s| s.output.height = 200_000)),
            ("output.samples", Box::new(|s| s.output.samples = 2)),
            ("output.background", Box::new(|s| s.output.background = Vec3::NAN)),
            ("camera.eye", Box::new(|s| s.camera.eye = Vec3::INFINITY)),
            ("camera.target", Box::new(|s| s.camera.target = s.camera.eye)),
            ("camera.fov_y", Box::new(|s| s.camera.fov_y_degrees = 0.0)),
            ("camera.near", Box::new(|s| s.camera.near = -1.0)),
            ("camera.far", Box::new(|s| s.camera.far = f32::NAN)),
            ("camera.up", Box::new(|s| s.camera.up = Vec3::ZERO)),
            ("error_budget", Box::new(|s| s.error_budget = f32::NAN)),
            ("error_budget", Box::new(|s| s.error_budget = -1.0)),
            ("lights[0].position", Box::new(|s| s.lights[0] = PointLight::at(Vec3::NAN).into())),
            (
                "lights[0].attenuation",
                Box::new(|s| s.lights[0] = PointLight::at(Vec3::ZERO).attenuated(0.0, 0.0, 0.0).into()),
            ),
            ("objects[0].mesh", Box::new(|s| Arc::make_mut(&mut s.objects[0].mesh).indices.push(9999))),
            (
                "objects[0].mesh",
                Box::new(|s| Arc::make_mut(&mut s.objects[0].mesh).positions[0].x = f32::NAN),
            ),
            ("objects[0].mesh", Box::new(|s| Arc::make_mut(&mut s.objects[0].mesh).indices.clear())),
            (
                "objects[0].model",
                Box::new(|s| s.objects[0].model = Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))),
            ),
            ("objects[0].model", Box::new(|s| s.objects[0].model.w_axis.x = f32::INFINITY)),
            ("objects[0].color", Box::new(|s| s.objects[0].color = -Vec3::ONE)),
            ("objects[0].parts[0].indices", Box::new(|s| s.objects[0].parts[0].indices = 0..1_000_000)),
            ("objects[0].parts[0].indices", Box::new(|s| s.objects[0].parts[0].indices = 1..6)),
            (
                "objects[0].parts[0].material.diffuse",
                Box::new(|s| s.objects[0].parts[0].material.kd = Vec3::NAN),
            ),
            (
                "objects[0].parts[0].material.shininess",
                Box::new(|s| s.objects[0].parts[0].material.shininess = -1.0),
            ),
            (
                "lines[0]",
                Box::new(|s| s.lines = vec![crate::Line { start: Vec3::NAN, ..crate::axes(1.0)[0] }]),
            ),
        ];
        for (field, break_it) in cases {
            let mut scene = good.clone();
            break_it(&mut scene);
            assert_eq!(field_of(&scene), field, "{:?}", scene.validate());
        }
        let _ = Part { indices: 0..0, material: Material::default(), texture: None, emission_texture: None };
    }

    #[test]
    fn the_budget_counts_the_triangles() {
        let scene = cube_scene();
        let needed = crate::framebuffer_bytes(32, 24, 1) + crate::triangle_bytes(12);
        assert_eq!(scene.validate_within(needed), Ok(()));
        assert!(matches!(
            scene.validate_within(needed - 1),
            Err(InvalidScene::Size(SizeError::OverBudget { .. }))
        ));
    }

    #[test]
    fn the_loader_runs_the_same_validation() {
        // A loaded scene passes it, and the loader maps a failure to the field's key.
        let scene = crate::parse_scene(
            "[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 5.0]\n[[objects]]\nmesh = \"cube\"\n",
            std::path::Path::new("inline.toml"),
        )
        .unwrap();
        assert_eq!(scene.validate(), Ok(()));
        // A 90° spot: its cosine rounds below 0 in f32, and is still in the domain.
        let half_space =
            "[[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 5.0]\ndirection = [0.0, 0.0, -1.0]\n\
                          cutoff = 90.0\n[[objects]]\nmesh = \"cube\"\n";
        crate::parse_scene(half_space, std::path::Path::new("inline.toml")).unwrap();
        let error: SceneError =
            crate::load::invalid(std::path::Path::new("x.toml"), InvalidScene::at("camera.up", "bad"));
        assert_eq!(error.key.as_deref(), Some("camera.up"));
    }
}
