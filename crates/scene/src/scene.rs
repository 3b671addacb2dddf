//! The loaded scene: plain data both renderers share.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Vec3};
use lighting_math::{Light, LightSummary, Material, SpecularModel};
use mesh::{Mesh, Texture};

/// The shading model ([the shading models](crate::schema#the-shading-models)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[repr(u8)]
#[non_exhaustive]
pub enum Shading {
    /// One lit color per triangle.
    Flat = 0,
    /// The equation at each vertex, the color interpolated.
    Gouraud = 1,
    /// The normal interpolated, the equation at every pixel.
    #[default]
    Phong = 2,
    /// Per triangle, Gouraud where [`lighting_math::gouraud_within`] shows it within the
    /// scene's [`Scene::error_budget`] of Phong, Phong where it may not be.
    Adaptive = 3,
}

impl Shading {
    /// The lesson's three, in its order.
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];
    /// The lesson's three and [`Shading::Adaptive`].
    pub const EVERY: [Shading; 4] = [Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Adaptive];

    /// Whether some pixels evaluate the equation (Phong, adaptive).
    #[must_use]
    pub fn is_per_pixel(self) -> bool {
        matches!(self, Shading::Phong | Shading::Adaptive)
    }
}

/// The scene file's spelling of each model (the `shading` key, `--shading`).
impl crate::Choice for Shading {
    const ALL: &'static [Self] = &Shading::EVERY;
    fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
            Shading::Adaptive => "adaptive",
        }
    }
}

/// Where flat shading evaluates the equation ([the shading models](crate::schema#the-shading-models)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FlatSource {
    /// At the centroid with the geometric face normal.
    #[default]
    Centroid,
    /// At the triangle's last vertex with its normal (OpenGL's `flat`).
    Provoking,
}

/// How textures are filtered (the lesson's `GL_LINEAR`, or with mipmaps).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum TextureFilter {
    /// Bilinear in the full-size image, repeat (`GL_LINEAR`, no mipmaps), as the lesson.
    #[default]
    Bilinear,
    /// Trilinear over the mip chain (`GL_LINEAR_MIPMAP_LINEAR`): no aliasing where a texture
    /// is minified.
    Trilinear,
}

/// Where an object's normals come from (the `normals` key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Normals {
    /// The file's own, or angle-weighted vertex normals where it has none.
    #[default]
    File,
    /// Each triangle's face normal (the mesh split so no vertex is shared).
    Flat,
    /// Vertex normals averaged with a weighting.
    Weighted(mesh::Weighting),
}

/// Which triangles are discarded before rasterization.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Cull {
    /// Draw both sides.
    #[default]
    None,
    /// Discard triangles wound clockwise on screen (counter-clockwise is front, as OpenGL).
    Back,
}

/// `[output]` resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Clear color (linear).
    pub background: Vec3,
    /// Encode PNGs with the sRGB transfer function.
    pub srgb: bool,
    /// Samples per pixel (1 or 4).
    pub samples: u32,
}

impl Default for Output {
    fn default() -> Self {
        Self { width: 600, height: 600, background: Vec3::splat(0.85), srgb: false, samples: 1 }
    }
}

/// `[camera]` resolved: `gluLookAt(eye, target, up)` and `gluPerspective(fov_y, aspect, near, far)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position `e`.
    pub eye: Vec3,
    /// The looked-at point.
    pub target: Vec3,
    /// Up vector.
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Camera {
    /// The view matrix (`gluLookAt`), in f64.
    #[must_use]
    pub fn view_f64(&self) -> glam::DMat4 {
        glam::DMat4::look_at_rh(self.eye.as_dvec3(), self.target.as_dvec3(), self.up.as_dvec3())
    }

    /// The projection matrix (`gluPerspective`) for a `width × height` image, in f64.
    #[must_use]
    pub fn projection_f64(&self, width: u32, height: u32) -> glam::DMat4 {
        glam::DMat4::perspective_rh_gl(
            (self.fov_y_degrees as f64).to_radians(),
            width as f64 / height as f64,
            self.near as f64,
            self.far as f64,
        )
    }

    /// The view rays of a `width × height` image as a linear function of the pixel position:
    /// the (unnormalized) direction through the point `(x, y)`, in pixels (pixel centres at
    /// `+0.5`, row 0 at the top), is `start + x · across + y · down`, in f64.
    #[must_use]
    pub fn pixel_rays(&self, width: u32, height: u32) -> PixelRays {
        let forward = (self.target.as_dvec3() - self.eye.as_dvec3()).normalize();
        let right = forward.cross(self.up.as_dvec3()).normalize();
        let up = right.cross(forward);
        let tan_half = ((self.fov_y_degrees as f64).to_radians() * 0.5).tan();
        let aspect = width as f64 / height as f64;
        PixelRays {
            start: forward - right * (tan_half * aspect) + up * tan_half,
            across: right * (2.0 * tan_half * aspect / width as f64),
            down: -up * (2.0 * tan_half / height as f64),
        }
    }

    /// The primary ray through the point `(x, y)` of a `width × height` image, in pixels
    /// (pixel `(i, j)`'s centre is `(i + 0.5, j + 0.5)`, row 0 at the top): the ray's origin
    /// on the near plane and its unit direction, in world space, in f64.
    ///
    /// ```
    /// let camera = ilumina_scene::Camera::default(); // at (0, 0, 5), looking at the origin
    /// let (_, direction) = camera.ray(64, 64, 32.0, 32.0);
    /// assert!((direction - ilumina_scene::glam::DVec3::NEG_Z).length() < 1e-12);
    /// ```
    #[must_use]
    pub fn ray(&self, width: u32, height: u32, x: f64, y: f64) -> (glam::DVec3, glam::DVec3) {
        let inverse = (self.projection_f64(width, height) * self.view_f64()).inverse();
        let ndc_x = x / width as f64 * 2.0 - 1.0;
        let ndc_y = 1.0 - y / height as f64 * 2.0;
        let unproject = |z: f64| {
            let p = inverse * glam::DVec4::new(ndc_x, ndc_y, z, 1.0);
            p.truncate() / p.w
        };
        let (near, far) = (unproject(-1.0), unproject(1.0));
        (near, (far - near).normalize())
    }
}

/// The view rays of an image: see [`Camera::pixel_rays`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelRays {
    /// The direction through the image's top-left corner.
    pub start: glam::DVec3,
    /// Its change per pixel to the right.
    pub across: glam::DVec3,
    /// Its change per pixel down.
    pub down: glam::DVec3,
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_degrees: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// The view matrix (`gluLookAt`).
    #[must_use]
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// The projection matrix (`gluPerspective`, OpenGL's `[-1, 1]` depth).
    #[must_use]
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh_gl(self.fov_y_degrees.to_radians(), aspect, self.near, self.far)
    }
}

/// A range of an object's triangles with one material and texture.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Range in the mesh's indices (whole triangles).
    pub indices: std::ops::Range<usize>,
    /// The material after the scene's overrides.
    pub material: Material,
    /// The texture: the scene's own, else the mesh file's.
    pub texture: Option<Texture>,
    /// The mesh file's emission texture, which multiplies the material's `E` per pixel.
    pub emission_texture: Option<Texture>,
}

/// An object: a mesh in model space, its model matrix, color and parts.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// `objects[i]` and the mesh name, for messages.
    pub name: String,
    /// The mesh, with normals as the `normals` key asked.
    pub mesh: Arc<Mesh>,
    /// `M = T · R · S`.
    pub model: Mat4,
    /// `C` where the mesh has no vertex colors.
    pub color: Vec3,
    /// Triangle ranges with their material and texture.
    pub parts: Vec<Part>,
    /// Whether the mesh is closed ([`mesh::is_closed`]) and wound outward (positive signed
    /// volume): seen from outside, its back faces are hidden.
    pub closed: bool,
    /// The mesh's bounding box in object space (`min`, `max`).
    pub bounds: (Vec3, Vec3),
    /// The object's own shading model (the `shading` key of `[[objects]]`), where it
    /// overrides the scene's: see [`Scene::shading_of`].
    pub shading: Option<Shading>,
}

impl Object {
    /// The centre of the bounding box in world coordinates, in f64 (`None` for an empty or
    /// non-finite box).
    #[must_use]
    pub fn center(&self) -> Option<glam::DVec3> {
        let (low, high) = self.bounds;
        let center = self.model.as_dmat4().transform_point3((low.as_dvec3() + high.as_dvec3()) * 0.5);
        center.is_finite().then_some(center)
    }

    /// The point both renderers shade this object relative to, seen from `eye`, so that the
    /// differences `l = P − p` and `v = e − p` are formed from small numbers: the centre of
    /// the object's bounding box, or the eye itself when the eye is closer to the box than
    /// the box's half-diagonal (then positions are also rebuilt from each pixel's view ray,
    /// since interpolating across triangles much larger than the distance to the eye would
    /// cancel).
    #[must_use]
    pub fn shading_origin(&self, eye: glam::DVec3) -> ShadingOrigin {
        let Some(center) = self.center() else { return ShadingOrigin { point: eye, at_eye: true } };
        let model = self.model.as_dmat4();
        let (low, high) = (self.bounds.0.as_dvec3(), self.bounds.1.as_dvec3());
        let (mut world_low, mut world_high) = (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY);
        for i in 0..8 {
            let pick = |bit: usize, l: f64, h: f64| if i & bit == 0 { l } else { h };
            let corner = model.transform_point3(glam::DVec3::new(
                pick(1, low.x, high.x),
                pick(2, low.y, high.y),
                pick(4, low.z, high.z),
            ));
            world_low = world_low.min(corner);
            world_high = world_high.max(corner);
        }
        let half_diagonal = (world_high - world_low).length() * 0.5;
        let distance = (eye.clamp(world_low, world_high) - eye).length();
        if distance < half_diagonal {
            ShadingOrigin { point: eye, at_eye: true }
        } else {
            ShadingOrigin { point: center, at_eye: false }
        }
    }
}

/// Where an object is shaded from: see [`Object::shading_origin`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingOrigin {
    /// The origin of the shading frame, in world coordinates.
    pub point: glam::DVec3,
    /// Whether it is the eye (positions are then rebuilt from the view rays).
    pub at_eye: bool,
}

/// An unlit line segment (the lesson's axes): its color interpolated from one end to the
/// other, depth-tested, one pixel wide as OpenGL draws lines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// One end, world space.
    pub start: Vec3,
    /// The other end.
    pub end: Vec3,
    /// The color at `start` (linear).
    pub start_color: Vec3,
    /// The color at `end` (linear).
    pub end_color: Vec3,
}

/// The lesson's axes (`createAxis(length)`): x, y and z from `−length` to `length`, black at
/// the negative end and red, green, blue at the positive end.
#[must_use]
pub fn axes(length: f32) -> Vec<Line> {
    [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .map(|direction| Line {
            start: -direction * length,
            end: direction * length,
            start_color: Vec3::ZERO,
            end_color: direction,
        })
        .collect()
}

/// What a scene needs of a renderer: the light summary plus textures and vertex colors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneNeeds {
    /// Light types, specular, attenuation.
    pub lights: LightSummary,
    /// Whether any part has a texture.
    pub textures: bool,
    /// Whether any part has an emission texture.
    pub emission_textures: bool,
    /// Whether any material emits (`E ≠ 0`).
    pub emission: bool,
    /// Whether any material is two-sided.
    pub two_sided: bool,
    /// Whether any mesh has vertex colors.
    pub vertex_colors: bool,
}

/// A loaded, validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it came from, if any.
    pub source: Option<PathBuf>,
    /// The shading model (objects may override it: [`Scene::shading_of`]).
    pub shading: Shading,
    /// The `adaptive` model's budget: the largest difference from Phong it allows, in linear
    /// units (default [`lighting_math::DEFAULT_ERROR_BUDGET`], one 8-bit step).
    pub error_budget: f32,
    /// The specular model.
    pub specular: SpecularModel,
    /// Where flat shading evaluates.
    pub flat_source: FlatSource,
    /// Back-face culling.
    pub cull: Cull,
    /// Texture filtering.
    pub texture_filter: TextureFilter,
    /// Draw edges only.
    pub wireframe: bool,
    /// The local or the infinite viewer.
    pub viewer: lighting_math::Viewer,
    /// Image settings.
    pub output: Output,
    /// The camera.
    pub camera: Camera,
    /// Every light (the file's and the mesh files').
    pub lights: Vec<Light>,
    /// The objects.
    pub objects: Vec<Object>,
    /// Unlit lines, depth-tested with the objects (the scene file's `axes`).
    pub lines: Vec<Line>,
    /// Problems that did not stop the load (a missing texture in a mesh file).
    pub warnings: Vec<String>,
    /// Every file the load read: the scene file, meshes, material libraries, buffers,
    /// textures (an output must be none of them).
    pub inputs: Vec<PathBuf>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            source: None,
            shading: Shading::default(),
            error_budget: lighting_math::DEFAULT_ERROR_BUDGET,
            specular: SpecularModel::default(),
            flat_source: FlatSource::default(),
            cull: Cull::default(),
            texture_filter: TextureFilter::default(),
            wireframe: false,
            viewer: lighting_math::Viewer::default(),
            output: Output::default(),
            camera: Camera::default(),
            lights: Vec::new(),
            objects: Vec::new(),
            lines: Vec::new(),
            warnings: Vec::new(),
            inputs: Vec::new(),
        }
    }
}

impl Scene {
    /// The shading model `object` is drawn with: its own, else the scene's.
    #[must_use]
    pub fn shading_of(&self, object: &Object) -> Shading {
        object.shading.unwrap_or(self.shading)
    }

    /// Whether every object is drawn with the scene's model (else a renderer draws the
    /// objects' models side by side).
    #[must_use]
    pub fn one_model(&self) -> bool {
        self.objects.iter().all(|o| self.shading_of(o) == self.shading)
    }

    /// What the scene needs (see [`lighting_math::LightSummary`]).
    #[must_use]
    pub fn needs(&self) -> SceneNeeds {
        let parts = || self.objects.iter().flat_map(|o| &o.parts);
        SceneNeeds {
            lights: LightSummary::of_materials(&self.lights, parts().map(|p| &p.material)),
            textures: parts().any(|p| p.texture.is_some()),
            emission_textures: parts().any(|p| p.emission_texture.is_some()),
            emission: parts().any(|p| p.material.has_emission()),
            two_sided: parts().any(|p| p.material.two_sided),
            vertex_colors: self.objects.iter().any(|o| o.mesh.colors.is_some()),
        }
    }

    /// The eye as the equation sees it under the scene's [`viewer`](Scene::viewer): the
    /// camera's position, or the direction from its target to it.
    #[must_use]
    pub fn eye(&self) -> lighting_math::Eye {
        self.viewer.eye(self.camera.eye, self.camera.target)
    }

    /// Number of triangles over all objects.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangle_count()).sum()
    }
}
