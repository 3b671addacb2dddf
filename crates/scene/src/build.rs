//! Scenes built in code: an object from a mesh, a material and a transform, with what the
//! loader computes for it (normals, parts, closedness, bounds), and a scene builder that
//! validates what it builds ([`Scene::validate`]).

use std::sync::Arc;

use glam::{Mat4, Vec3};
use lighting_math::{Light, Material, SpecularModel};
use mesh::{Mesh, NormalOptions, Texture};

use crate::budget::DEFAULT_MEMORY_BUDGET;
use crate::validate::InvalidScene;
use crate::{Camera, Object, Output, Part, Scene, Shading};

impl Object {
    /// `mesh` drawn with `material` over all its triangles and placed by `model`
    /// (`M = T · R · S`): smooth normals where the mesh has none, as the loader does, and its
    /// closedness and bounds computed. White (`color = (1, 1, 1)`), no texture.
    ///
    /// ```
    /// use ilumina_scene::glam::{Mat4, Vec3};
    /// use ilumina_scene::{lighting_math::Material, mesh, Object};
    /// let cube = Object::new(mesh::primitives::cube(Vec3::ONE), Material::default(), Mat4::from_translation(Vec3::X));
    /// assert!(cube.closed && cube.parts.len() == 1);
    /// ```
    #[must_use]
    pub fn new(mesh: impl Into<Arc<Mesh>>, material: Material, model: Mat4) -> Self {
        let mesh = with_normals(mesh.into());
        let whole = Part { indices: 0..mesh.indices.len(), material, texture: None, emission_texture: None };
        Self::with_parts(mesh, model, vec![whole])
    }

    /// `mesh` placed by `model` and drawn with the materials and textures of its own file
    /// (the default material where a range has none), as the loader does without overrides.
    #[must_use]
    pub fn with_file_materials(mesh: impl Into<Arc<Mesh>>, model: Mat4) -> Self {
        let mesh = with_normals(mesh.into());
        let parts = mesh
            .submeshes_or_whole()
            .into_iter()
            .map(|sub| {
                let file = sub.material.and_then(|m| mesh.materials.get(m));
                Part {
                    indices: sub.indices,
                    material: file.map(|m| m.material).unwrap_or_default(),
                    texture: file.and_then(|m| m.texture.clone()),
                    emission_texture: file.and_then(|m| m.emission_texture.clone()),
                }
            })
            .collect();
        Self::with_parts(mesh, model, parts)
    }

    /// `mesh` (used as it is) placed by `model` with `parts`; closedness and bounds computed.
    #[must_use]
    pub fn with_parts(mesh: impl Into<Arc<Mesh>>, model: Mat4, parts: Vec<Part>) -> Self {
        let mesh = mesh.into();
        let closed = mesh::is_closed(&mesh) && mesh::signed_volume(&mesh) > 0.0;
        let bounds = mesh.bounds().unwrap_or_default();
        Self {
            name: String::from("object"),
            mesh,
            model,
            color: Vec3::ONE,
            parts,
            closed,
            bounds,
            shading: None,
        }
    }

    /// The same object named `name` (in messages).
    #[must_use]
    pub fn with_name(self, name: impl Into<String>) -> Self {
        Self { name: name.into(), ..self }
    }

    /// The same object of colour `C = color` where the mesh has no vertex colours.
    #[must_use]
    pub fn with_color(self, color: Vec3) -> Self {
        Self { color, ..self }
    }

    /// The same object with `texture` on every part.
    #[must_use]
    pub fn with_texture(mut self, texture: Texture) -> Self {
        for part in &mut self.parts {
            part.texture = Some(texture.clone());
        }
        self
    }

    /// The same object drawn with its own shading model.
    #[must_use]
    pub fn with_shading(self, shading: Shading) -> Self {
        Self { shading: Some(shading), ..self }
    }
}

fn with_normals(mesh: Arc<Mesh>) -> Arc<Mesh> {
    if mesh.normals.is_some() {
        mesh
    } else {
        Arc::new(mesh::smooth_normals(&mesh, &NormalOptions::default()))
    }
}

impl Camera {
    /// A camera at `eye` looking at `target`, `+y` up, with the default lens (45°, near 0.1,
    /// far 100).
    #[must_use]
    pub fn looking_at(eye: Vec3, target: Vec3) -> Self {
        Self { eye, target, ..Self::default() }
    }

    /// The same camera with `up` as its up vector.
    #[must_use]
    pub fn with_up(self, up: Vec3) -> Self {
        Self { up, ..self }
    }
}

/// Builds a [`Scene`] in code; [`build`](SceneBuilder::build) validates it. Start from
/// [`Scene::builder`].
///
/// ```
/// use ilumina_scene::glam::{Mat4, Vec3};
/// use ilumina_scene::lighting_math::{Material, PointLight};
/// use ilumina_scene::{mesh, Camera, Object, Scene};
/// let scene = Scene::builder()
///     .size(320, 240)
///     .camera(Camera::looking_at(Vec3::new(2.1, 2.1, 2.0), Vec3::ZERO).with_up(Vec3::Z))
///     .light(PointLight::at(Vec3::new(-5.0, -5.0, 5.0)))
///     .object(Object::new(mesh::primitives::cube(Vec3::ONE), Material::default(), Mat4::IDENTITY))
///     .build()?;
/// assert_eq!(scene.triangle_count(), 12);
/// assert!(Scene::builder().size(0, 240).build().is_err());
/// # Ok::<(), ilumina_scene::InvalidScene>(())
/// ```
#[derive(Clone, Debug, Default)]
#[must_use]
pub struct SceneBuilder {
    scene: Scene,
    budget: Option<u64>,
}

impl Scene {
    /// A builder for a scene made in code, from [`Scene::default`].
    pub fn builder() -> SceneBuilder {
        SceneBuilder::default()
    }
}

impl SceneBuilder {
    /// The image's size in pixels (default 600 × 600).
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.scene.output.width = width;
        self.scene.output.height = height;
        self
    }

    /// The whole output settings (size, background, sRGB, samples).
    pub fn output(mut self, output: Output) -> Self {
        self.scene.output = output;
        self
    }

    /// The camera (default [`Camera::default`]: at `(0, 0, 5)` looking at the origin).
    pub fn camera(mut self, camera: Camera) -> Self {
        self.scene.camera = camera;
        self
    }

    /// One more light.
    pub fn light(mut self, light: impl Into<Light>) -> Self {
        self.scene.lights.push(light.into());
        self
    }

    /// One more object.
    pub fn object(mut self, object: Object) -> Self {
        self.scene.objects.push(object);
        self
    }

    /// The shading model (default Phong).
    pub fn shading(mut self, shading: Shading) -> Self {
        self.scene.shading = shading;
        self
    }

    /// The specular model (default Phong's).
    pub fn specular(mut self, specular: SpecularModel) -> Self {
        self.scene.specular = specular;
        self
    }

    /// The viewer model (default the local viewer).
    pub fn viewer(mut self, viewer: lighting_math::Viewer) -> Self {
        self.scene.viewer = viewer;
        self
    }

    /// The memory budget [`build`](Self::build) checks the size and triangles against
    /// (default [`DEFAULT_MEMORY_BUDGET`], 2 GiB).
    pub fn memory_budget(mut self, bytes: u64) -> Self {
        self.budget = Some(bytes);
        self
    }

    /// The scene, once [`Scene::validate_within`] the budget accepts it.
    pub fn build(self) -> Result<Scene, InvalidScene> {
        self.scene.validate_within(self.budget.unwrap_or(DEFAULT_MEMORY_BUDGET))?;
        Ok(self.scene)
    }
}
