//! The sweep: the shading models and surfaces the study names, one [`Config`] per point of
//! the product of its axes ([`Sweep`]), and the scene each configuration renders ([`Scenes`]).

use std::path::Path;
use std::sync::Arc;

use lighting_math::{Light, SpecularModel};
use mesh::Weighting;
use scene::{Choice, FlatSource, Scene, Shading};
use shading_cpu::Precision;

pub use crate::Backend;

/// The background of the renders that are compared: lit colors are never negative, so a
/// pixel with a negative channel was at least partly uncovered.
pub const UNCOVERED: f32 = -1000.0;

/// A shading model as the study names it: a [`Shading`] and, for flat, where it is lit.
/// The study covers every model of [`Shading::EVERY`], so a new one joins it unasked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Model {
    /// The scene's model.
    pub shading: Shading,
    /// Where flat shading is lit ([`FlatSource::Centroid`] for the other models).
    pub flat_source: FlatSource,
}

impl Model {
    /// Phong: normals interpolated, lit per pixel.
    pub const PHONG: Model = Model { shading: Shading::Phong, flat_source: FlatSource::Centroid };

    /// Every model, cheapest first ([`Shading::EVERY`]'s order; flat at the centroid, then at
    /// the provoking vertex, as OpenGL).
    pub fn all() -> Vec<Model> {
        let mut all = Vec::new();
        for shading in Shading::EVERY {
            if shading == Shading::Flat {
                all.push(Model { shading, flat_source: FlatSource::Centroid });
                all.push(Model { shading, flat_source: FlatSource::Provoking });
            } else {
                all.push(Model { shading, flat_source: FlatSource::Centroid });
            }
        }
        all
    }

    /// The name used in the outputs.
    pub fn name(self) -> &'static str {
        match (self.shading, self.flat_source) {
            (Shading::Flat, FlatSource::Centroid) => "flat-centroid",
            (Shading::Flat, FlatSource::Provoking) => "flat-provoking",
            (shading, _) => shading.name(),
        }
    }

    /// Sets the scene's shading switches to this model.
    pub fn apply(self, scene: &mut Scene) {
        (scene.shading, scene.flat_source) = (self.shading, self.flat_source);
    }
}

/// What is rendered: the sphere at a tessellation, or the bunny with normals by a weighting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// A UV sphere of `segments` segments and `segments / 2` rings.
    Sphere {
        /// Segments around the axis.
        segments: u32,
    },
    /// The Stanford bunny with vertex normals by `weighting`.
    Bunny {
        /// How face normals are weighted into vertex normals.
        weighting: Weighting,
    },
}

impl Surface {
    /// The `mesh` column: `sphere`, or `bunny-uniform`, `bunny-area`, `bunny-angle`.
    pub fn mesh_name(self) -> String {
        match self {
            Surface::Sphere { .. } => "sphere".into(),
            Surface::Bunny { weighting } => format!("bunny-{}", weighting.name()),
        }
    }

    /// The `segments` column (empty for the bunny).
    pub fn segments(self) -> String {
        match self {
            Surface::Sphere { segments } => segments.to_string(),
            Surface::Bunny { .. } => String::new(),
        }
    }
}

/// One configuration of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The surface and its tessellation or normals.
    pub surface: Surface,
    /// The shading model.
    pub model: Model,
    /// CPU or GPU.
    pub backend: Backend,
    /// f32, or f64 (CPU only).
    pub precision: Precision,
    /// Phong or Blinn-Phong.
    pub specular: SpecularModel,
    /// The local or the infinite viewer (errors always against the local viewer's exact
    /// reference).
    pub viewer: lighting_math::Viewer,
    /// Samples per pixel: 1 or 4.
    pub samples: u32,
    /// 1 (ambient and one point light) or 8 (the full set).
    pub lights: usize,
}

impl Config {
    /// The configuration as one line of text.
    pub fn describe(&self) -> String {
        let surface = match self.surface {
            Surface::Sphere { segments } => format!("sphere {segments} segments"),
            Surface::Bunny { weighting } => format!("bunny, {} normals", weighting.name()),
        };
        format!(
            "{surface}, {}, {} {}, {}, {} viewer, {} sample{}, {} light{}",
            self.model.name(),
            self.backend,
            self.precision,
            self.specular,
            self.viewer,
            self.samples,
            if self.samples == 1 { "" } else { "s" },
            self.lights,
            if self.lights == 1 { "" } else { "s" },
        )
    }
}

/// The sweep's axes; [`Sweep::configs`] is their product.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Sphere tessellations (segments).
    pub segments: Vec<u32>,
    /// Bunny normal weightings.
    pub weightings: Vec<Weighting>,
    /// Backends (the GPU only where an adapter exists).
    pub backends: Vec<Backend>,
    /// Specular models.
    pub speculars: Vec<SpecularModel>,
    /// Viewer models.
    pub viewers: Vec<lighting_math::Viewer>,
    /// Samples per pixel.
    pub samples: Vec<u32>,
    /// Light counts.
    pub lights: Vec<usize>,
}

impl Sweep {
    /// The full study: spheres of 8 to 512 segments, the bunny by each weighting, both
    /// backends, both specular models, 1 and 4 samples, 1 and 8 lights.
    pub fn full() -> Self {
        Self {
            segments: vec![8, 16, 32, 64, 128, 256, 512],
            weightings: vec![Weighting::Uniform, Weighting::Area, Weighting::Angle],
            backends: vec![Backend::Cpu, Backend::Gpu],
            speculars: vec![SpecularModel::Phong, SpecularModel::BlinnPhong],
            viewers: lighting_math::Viewer::EVERY.to_vec(),
            samples: vec![1, 4],
            lights: vec![1, 8],
        }
    }

    /// The CI version: two tessellations, one weighting, one specular model.
    pub fn quick() -> Self {
        Self {
            segments: vec![8, 32],
            weightings: vec![Weighting::Angle],
            backends: vec![Backend::Cpu, Backend::Gpu],
            speculars: vec![SpecularModel::Phong],
            viewers: lighting_math::Viewer::EVERY.to_vec(),
            samples: vec![1, 4],
            lights: vec![1, 8],
        }
    }

    /// Every configuration, grouped so that consecutive ones share a reference.
    pub fn configs(&self) -> Vec<Config> {
        let surfaces: Vec<Surface> = self
            .segments
            .iter()
            .map(|&segments| Surface::Sphere { segments })
            .chain(self.weightings.iter().map(|&weighting| Surface::Bunny { weighting }))
            .collect();
        let mut out = Vec::new();
        for (&specular, &viewer) in
            self.speculars.iter().flat_map(|s| self.viewers.iter().map(move |v| (s, v)))
        {
            for &lights in &self.lights {
                for &surface in &surfaces {
                    for &samples in &self.samples {
                        for &backend in &self.backends {
                            let precisions: &[Precision] = match backend {
                                Backend::Cpu => &[Precision::F32, Precision::F64],
                                Backend::Gpu => &[Precision::F32],
                            };
                            for &precision in precisions {
                                for model in Model::all() {
                                    out.push(Config {
                                        surface,
                                        model,
                                        backend,
                                        precision,
                                        specular,
                                        viewer,
                                        samples,
                                        lights,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        out
    }
}

/// The two base scenes, loaded once.
pub struct Scenes {
    /// `examples/scenes/tradeoff/sphere.toml`.
    pub sphere: Scene,
    /// `examples/scenes/tradeoff/bunny.toml`.
    pub bunny: Scene,
    /// The objects built so far, by surface (a 512-segment sphere or the bunny's normals
    /// take longer to build than to render).
    objects: std::sync::Mutex<Vec<(Surface, scene::Object)>>,
}

impl Scenes {
    /// Loads both scenes from `directory` at `width × height`.
    pub fn load(directory: &Path, width: u32, height: u32) -> Result<Self, scene::SceneError> {
        let load = |name: &str| -> Result<Scene, scene::SceneError> {
            let mut scene = scene::load_scene(&directory.join(name))?;
            scene.output.width = width;
            scene.output.height = height;
            Ok(scene)
        };
        Ok(Self { sphere: load("sphere.toml")?, bunny: load("bunny.toml")?, objects: Default::default() })
    }

    /// The object a surface renders: the scene's own, with its mesh replaced.
    fn object(&self, surface: Surface) -> scene::Object {
        let mut cache = self.objects.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some((_, object)) = cache.iter().find(|(s, _)| *s == surface) {
            return object.clone();
        }
        let object = match surface {
            Surface::Sphere { segments } => {
                let mut object = self.sphere.objects[0].clone();
                let mesh = mesh::primitives::sphere(segments, (segments / 2).max(2));
                object.parts[0].indices = 0..mesh.indices.len();
                object.bounds = mesh.bounds().unwrap_or_default();
                object.closed = mesh::is_closed(&mesh);
                object.mesh = Arc::new(mesh);
                object
            }
            Surface::Bunny { weighting } => {
                let mut object = self.bunny.objects[0].clone();
                let mut mesh = (*object.mesh).clone();
                mesh.normals = Some(mesh::vertex_normals(&mesh, weighting));
                object.mesh = Arc::new(mesh);
                object
            }
        };
        cache.push((surface, object.clone()));
        object
    }

    /// The scene a configuration renders (its mesh, normals, switches and lights).
    pub fn scene_for(&self, config: &Config) -> Scene {
        let mut scene = match config.surface {
            Surface::Sphere { .. } => self.sphere.clone(),
            Surface::Bunny { .. } => self.bunny.clone(),
        };
        scene.objects[0] = self.object(config.surface);
        config.model.apply(&mut scene);
        scene.specular = config.specular;
        scene.viewer = config.viewer;
        scene.output.samples = config.samples;
        keep_lights(&mut scene, config.lights);
        scene
    }
}

/// For `count = 1`, keeps the ambient light and the first point light; for any other count,
/// every light of the scene (its 8-light set).
fn keep_lights(scene: &mut Scene, count: usize) {
    if count == 1 {
        let ambient = scene.lights.iter().copied().find(|l| matches!(l, Light::Ambient(_)));
        let point = scene.lights.iter().copied().find(|l| matches!(l, Light::Point(_)));
        scene.lights = ambient.into_iter().chain(point).collect();
    }
}
