//! The scene file as written ([schema](crate::schema)): every key optional unless marked, unknown keys rejected.
//!
//! Numbers are read as f64 and narrowed to f32 by the loader, so that a value beyond f32's
//! range (`1e308`) is reported as such rather than as an infinity.

use serde::{Deserialize, Serialize};

/// `[output]`.
#[derive(Clone, Debug, Deserialize, Serialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    /// Image width in pixels (600).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<u32>,
    /// Image height in pixels (600).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<u32>,
    /// Clear color ([0.85, 0.85, 0.85]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub background: Option<[f64; 3]>,
    /// Encode with the sRGB transfer function (false).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub srgb: Option<bool>,
    /// Samples per pixel, 1 or 4 (1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<u32>,
}

/// `[camera]`.
#[derive(Clone, Debug, Deserialize, Serialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    /// Eye position ([0, 0, 5]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eye: Option<[f64; 3]>,
    /// Looked-at point ([0, 0, 0]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f64; 3]>,
    /// Up vector ([0, 1, 0]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub up: Option<[f64; 3]>,
    /// Vertical field of view in degrees (45).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fov_y: Option<f64>,
    /// Near plane distance (0.1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub near: Option<f64>,
    /// Far plane distance (100).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub far: Option<f64>,
}

/// One `[[lights]]` table; which keys apply depends on `type`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LightFile {
    /// `"ambient"`, `"point"`, `"directional"` or `"spot"` (required).
    #[serde(rename = "type")]
    pub kind: String,
    /// `La` of an ambient light.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f64; 3]>,
    /// Position (point and spot; required there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
    /// Direction the light travels (directional and spot; required there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// `La` of a point, directional or spot light.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient: Option<[f64; 3]>,
    /// `Ld`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diffuse: Option<[f64; 3]>,
    /// `Ls`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub specular: Option<[f64; 3]>,
    /// `[kc, kl, kq]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attenuation: Option<[f64; 3]>,
    /// Outer half-angle in degrees (spot; required).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutoff: Option<f64>,
    /// Inner half-angle in degrees (spot; default `cutoff`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inner: Option<f64>,
    /// Spot falloff exponent (0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exponent: Option<f64>,
}

/// `[objects.material]`.
#[derive(Clone, Debug, Deserialize, Serialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// `Ka`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient: Option<[f64; 3]>,
    /// `Kd`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diffuse: Option<[f64; 3]>,
    /// `Ks`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub specular: Option<[f64; 3]>,
    /// `α`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f64>,
    /// `E`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub emission: Option<[f64; 3]>,
    /// Back faces lit with the negated normal.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub two_sided: Option<bool>,
}

/// `scale = 1.0` or `scale = [sx, sy, sz]`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum ScaleFile {
    /// The same factor on every axis.
    Uniform(f64),
    /// One factor per axis.
    PerAxis([f64; 3]),
}

/// One `[[objects]]` table.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectFile {
    /// A primitive name or a path to `.obj`, `.gltf`, `.glb` (required).
    pub mesh: String,
    /// This object's shading model, where it is not the scene's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shading: Option<String>,
    /// `C` where the mesh has no vertex colors ([1, 1, 1]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f64; 3]>,
    /// An image multiplying the lit color.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
    /// `"file"`, `"flat"`, `"uniform"`, `"area"` or `"angle"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normals: Option<String>,
    /// Translation ([0, 0, 0]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub translate: Option<[f64; 3]>,
    /// Axis x, y, z and angle in degrees ([0, 0, 1, 0]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotate: Option<[f64; 4]>,
    /// Scale (1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<ScaleFile>,
    /// Material overrides.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialFile>,
    /// Sphere, plane and torus: segments.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub segments: Option<u32>,
    /// Sphere: rings.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rings: Option<u32>,
    /// Icosphere: subdivisions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub subdivisions: Option<u32>,
    /// Torus: distance from the axis to the tube's centre (1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub major_radius: Option<f64>,
    /// Torus: tube radius (0.25).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub minor_radius: Option<f64>,
    /// Torus: segments around the tube (24).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sides: Option<u32>,
}

/// The whole file.
#[derive(Clone, Debug, Deserialize, Serialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// `"flat"`, `"gouraud"`, `"phong"` or `"adaptive"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shading: Option<String>,
    /// The adaptive model's largest difference from Phong, linear units (1/255).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_budget: Option<f64>,
    /// `"phong"` or `"blinn-phong"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub specular: Option<String>,
    /// `"centroid"` or `"provoking"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flat_source: Option<String>,
    /// `"none"` or `"back"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cull: Option<String>,
    /// `"bilinear"` or `"trilinear"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub texture_filter: Option<String>,
    /// Draw triangle edges only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wireframe: Option<bool>,
    /// `"local"` or `"infinite"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viewer: Option<String>,
    /// Draw the lesson's axes, this long each way (none by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axes: Option<f64>,
    /// `[output]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output: Option<OutputFile>,
    /// `[camera]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub camera: Option<CameraFile>,
    /// `[[lights]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<LightFile>,
    /// `[[objects]]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objects: Vec<ObjectFile>,
}
