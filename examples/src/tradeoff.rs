//! The speed/accuracy study behind the `tradeoff` program: the configurations it sweeps,
//! the exact references, the error metrics, the Pareto front, and its three outputs
//! (`tradeoff.md`, `tradeoff.csv`, `tradeoff.png`).
//!
//! Every configuration renders one scene (`examples/scenes/tradeoff/`) and is compared with
//! an exact reference of the same camera, 16 samples a pixel (a 4×4 grid):
//! - the sphere: the analytic unit sphere, ray-cast in f64, shaded per sample with
//!   lighting-math in f64 at the exact point with the exact normal;
//! - the bunny: the CPU renderer's Phong in f64 on the angle-weighted normals, rendered at
//!   four times the size and averaged 4×4.
//!
//! The metrics run over the pixels both cover fully (the reference's 16 samples all hit, and
//! the render shows no background there), on colours clamped to `[0, 1]` as a display shows
//! them: RMSE over channels, the largest channel error, the 99th percentile of each pixel's
//! largest channel error, and the share of pixels off by more than 1/255 ("visible").

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use glam::{DVec3, Vec3};
use lighting_math::{Light, Material, SpecularModel};
use mesh::Weighting;
use rayon::prelude::*;
use scene::{FlatSource, Scene, Shading};
use shading_cpu::{Framebuffer, Precision};

/// The background of the renders that are compared: lit colours are never negative, so a
/// pixel with a negative channel was at least partly uncovered.
pub const UNCOVERED: f32 = -1000.0;

/// Reference samples per pixel along each axis (4 × 4 = 16).
pub const REFERENCE_GRID: u32 = 4;

/// A shading model as the study names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Model {
    /// Flat, lit once at the triangle's centroid with the face normal.
    FlatCentroid,
    /// Flat, the colour of the provoking (last) vertex, as OpenGL.
    FlatProvoking,
    /// Gouraud: lit per vertex, colours interpolated.
    Gouraud,
    /// Phong: normals interpolated, lit per pixel.
    Phong,
}

impl Model {
    /// Every model, cheapest first.
    pub const ALL: [Model; 4] = [Model::FlatCentroid, Model::FlatProvoking, Model::Gouraud, Model::Phong];

    /// The name used in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Model::FlatCentroid => "flat-centroid",
            Model::FlatProvoking => "flat-provoking",
            Model::Gouraud => "gouraud",
            Model::Phong => "phong",
        }
    }

    /// Sets the scene's shading switches to this model.
    pub fn apply(self, scene: &mut Scene) {
        (scene.shading, scene.flat_source) = match self {
            Model::FlatCentroid => (Shading::Flat, FlatSource::Centroid),
            Model::FlatProvoking => (Shading::Flat, FlatSource::Provoking),
            Model::Gouraud => (Shading::Gouraud, FlatSource::Centroid),
            Model::Phong => (Shading::Phong, FlatSource::Centroid),
        };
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
            Surface::Bunny { weighting } => format!("bunny-{}", weighting_name(weighting)),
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

/// `uniform`, `area` or `angle`.
pub fn weighting_name(weighting: Weighting) -> &'static str {
    match weighting {
        Weighting::Uniform => "uniform",
        Weighting::Area => "area",
        Weighting::Angle => "angle",
    }
}

/// Which renderer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// shading-cpu.
    Cpu,
    /// shading-gpu.
    Gpu,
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
            Surface::Bunny { weighting } => format!("bunny, {} normals", weighting_name(weighting)),
        };
        format!(
            "{surface}, {}, {} {}, {}, {} sample{}, {} light{}",
            self.model.name(),
            backend_name(self.backend),
            precision_name(self.precision),
            specular_name(self.specular),
            self.samples,
            if self.samples == 1 { "" } else { "s" },
            self.lights,
            if self.lights == 1 { "" } else { "s" },
        )
    }
}

/// `cpu` or `gpu`.
pub fn backend_name(backend: Backend) -> &'static str {
    match backend {
        Backend::Cpu => "cpu",
        Backend::Gpu => "gpu",
    }
}

/// `f32` or `f64`.
pub fn precision_name(precision: Precision) -> &'static str {
    match precision {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
    }
}

/// `phong` or `blinn-phong`.
pub fn specular_name(specular: SpecularModel) -> &'static str {
    match specular {
        SpecularModel::Phong => "phong",
        SpecularModel::BlinnPhong => "blinn-phong",
    }
}

/// The errors of one image against its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// Root mean square error over the channels of the compared pixels.
    pub rmse: f64,
    /// The largest channel error.
    pub max: f64,
    /// The 99th percentile of each pixel's largest channel error.
    pub p99: f64,
    /// The share of compared pixels whose largest channel error exceeds 1/255.
    pub visible: f64,
    /// How many pixels were compared.
    pub pixels: usize,
}

/// One measured configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// What was rendered.
    pub config: Config,
    /// Median milliseconds per frame.
    pub ms: f64,
    /// Its errors.
    pub errors: Errors,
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
        for &specular in &self.speculars {
            for &lights in &self.lights {
                for &surface in &surfaces {
                    for &samples in &self.samples {
                        for &backend in &self.backends {
                            let precisions: &[Precision] = match backend {
                                Backend::Cpu => &[Precision::F32, Precision::F64],
                                Backend::Gpu => &[Precision::F32],
                            };
                            for &precision in precisions {
                                for model in Model::ALL {
                                    out.push(Config {
                                        surface,
                                        model,
                                        backend,
                                        precision,
                                        specular,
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

/// An exact image: per pixel, the mean of the 16 reference samples, and whether all 16 hit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reference {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The mean colour of each pixel's samples (linear, unclamped).
    pub colour: Vec<DVec3>,
    /// Whether every sample of the pixel hit the surface.
    pub full: Vec<bool>,
}

/// The analytic reference of a sphere scene: object 0 is taken as the unit sphere under its
/// model matrix (uniform scale), ray-cast per sample and shaded in f64 with the exact normal.
pub fn sphere_reference(scene: &Scene) -> Reference {
    let (width, height) = (scene.output.width, scene.output.height);
    let object = &scene.objects[0];
    let model = object.model.as_dmat4();
    let centre = model.transform_point3(DVec3::ZERO);
    let radius = model.transform_vector3(DVec3::X).length();
    let lights: Vec<Light<DVec3>> = scene.lights.iter().map(Light::convert).collect();
    let material: Material<DVec3> = object.parts[0].material.convert();
    let colour = object.color.as_dvec3();
    let eye = scene.camera.eye.as_dvec3();
    let grid = REFERENCE_GRID;
    let rows: Vec<(Vec<DVec3>, Vec<bool>)> = (0..height)
        .into_par_iter()
        .map(|y| {
            let mut colours = Vec::with_capacity(width as usize);
            let mut full = Vec::with_capacity(width as usize);
            for x in 0..width {
                let (mut sum, mut hits) = (DVec3::ZERO, 0);
                for j in 0..grid {
                    for i in 0..grid {
                        let sx = x as f64 + (i as f64 + 0.5) / grid as f64;
                        let sy = y as f64 + (j as f64 + 0.5) / grid as f64;
                        let (origin, direction) = scene.camera.ray(width, height, sx, sy);
                        // |o + t·d − c|² = r², d unit: t² + 2t·b + c0 = 0.
                        let oc = origin - centre;
                        let b = oc.dot(direction);
                        let discriminant = b * b - (oc.dot(oc) - radius * radius);
                        if discriminant < 0.0 {
                            continue;
                        }
                        let t = -b - discriminant.sqrt();
                        if t < 0.0 {
                            continue;
                        }
                        let point = origin + direction * t;
                        let normal = (point - centre) / radius;
                        sum += lighting_math::shade(
                            &material,
                            &lights,
                            scene.specular,
                            point,
                            normal,
                            eye,
                            colour,
                        );
                        hits += 1;
                    }
                }
                let all = hits == grid * grid;
                colours.push(if all { sum / (grid * grid) as f64 } else { DVec3::ZERO });
                full.push(all);
            }
            (colours, full)
        })
        .collect();
    let mut reference = Reference { width, height, ..Reference::default() };
    for (colours, full) in rows {
        reference.colour.extend(colours);
        reference.full.extend(full);
    }
    reference
}

/// The reference of a mesh scene: the CPU renderer's Phong in f64 on angle-weighted normals,
/// at `REFERENCE_GRID` times the size, averaged over each pixel's 4×4 block.
pub fn mesh_reference(scene: &Scene) -> Reference {
    let (width, height) = (scene.output.width, scene.output.height);
    let mut big = scene.clone();
    Model::Phong.apply(&mut big);
    big.output.width = width * REFERENCE_GRID;
    big.output.height = height * REFERENCE_GRID;
    big.output.samples = 1;
    big.output.background = Vec3::splat(UNCOVERED);
    for object in &mut big.objects {
        let mut mesh = (*object.mesh).clone();
        mesh.normals = Some(mesh::vertex_normals(&mesh, Weighting::Angle));
        object.mesh = Arc::new(mesh);
    }
    let mut renderer = shading_cpu::Renderer::new();
    renderer.precision = Precision::F64;
    let image = renderer.render(&big);
    let mut reference = Reference { width, height, ..Reference::default() };
    let grid = REFERENCE_GRID as usize;
    for y in 0..height as usize {
        for x in 0..width as usize {
            let (mut sum, mut all) = (DVec3::ZERO, true);
            for j in 0..grid {
                for i in 0..grid {
                    let p = image.pixels()[(y * grid + j) * big.output.width as usize + x * grid + i];
                    all &= p.min_element() >= 0.0;
                    sum += p.as_dvec3();
                }
            }
            reference.colour.push(if all { sum / (grid * grid) as f64 } else { DVec3::ZERO });
            reference.full.push(all);
        }
    }
    reference
}

/// The errors of `image` (rendered with background [`UNCOVERED`]) against `reference`.
pub fn errors(image: &Framebuffer, reference: &Reference) -> Errors {
    assert_eq!(
        (image.width(), image.height()),
        (reference.width, reference.height),
        "image and reference sizes"
    );
    let clamp = |c: DVec3| c.clamp(DVec3::ZERO, DVec3::ONE);
    let mut per_pixel = Vec::new();
    let mut squares = 0.0;
    for ((p, r), &full) in image.pixels().iter().zip(&reference.colour).zip(&reference.full) {
        if !full || !(p.min_element() >= 0.0) {
            continue;
        }
        let e = (clamp(p.as_dvec3()) - clamp(*r)).abs();
        squares += e.length_squared();
        per_pixel.push(e.max_element());
    }
    let n = per_pixel.len();
    if n == 0 {
        return Errors::default();
    }
    per_pixel.sort_by(f64::total_cmp);
    let p99 = per_pixel[((n as f64 * 0.99).ceil() as usize).clamp(1, n) - 1];
    Errors {
        rmse: (squares / (3 * n) as f64).sqrt(),
        max: per_pixel[n - 1],
        p99,
        visible: per_pixel.iter().filter(|&&e| e > 1.0 / 255.0).count() as f64 / n as f64,
        pixels: n,
    }
}

/// Indices of the rows on the Pareto front of (ms, RMSE): no other row is at least as fast
/// and at least as accurate and strictly better in one. Sorted by time.
pub fn pareto_front(rows: &[Row]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        rows[a].ms.total_cmp(&rows[b].ms).then(rows[a].errors.rmse.total_cmp(&rows[b].errors.rmse))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if rows[i].errors.rmse < best {
            best = rows[i].errors.rmse;
            front.push(i);
        }
    }
    front
}

/// The scene a row measures, for grouping: `sphere` or `bunny`, its light count and
/// specular model. Errors and times compare only within a scene.
pub fn scene_label(config: &Config) -> String {
    let kind = match config.surface {
        Surface::Sphere { .. } => "sphere",
        Surface::Bunny { .. } => "bunny",
    };
    let plural = if config.lights == 1 { "" } else { "s" };
    format!("{kind}, {} light{plural}, {} specular", config.lights, specular_name(config.specular))
}

/// The rows grouped by [`scene_label`], in first-seen order.
pub fn groups(rows: &[Row]) -> Vec<(String, Vec<usize>)> {
    let mut out: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let label = scene_label(&r.config);
        match out.iter_mut().find(|(l, _)| *l == label) {
            Some((_, members)) => members.push(i),
            None => out.push((label, vec![i])),
        }
    }
    out
}

/// Which error [`cheapest_within`] bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// RMSE.
    Rmse,
    /// The largest error.
    Max,
    /// The 99th percentile.
    P99,
    /// The visible share.
    Visible,
}

impl Metric {
    /// The metric's value in `errors`.
    pub fn of(self, errors: &Errors) -> f64 {
        match self {
            Metric::Rmse => errors.rmse,
            Metric::Max => errors.max,
            Metric::P99 => errors.p99,
            Metric::Visible => errors.visible,
        }
    }
}

/// Which rows [`cheapest_within`] chooses among.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Filter {
    /// `sphere`, `bunny` (any weighting) or a `mesh` column value such as `bunny-area`.
    pub mesh: Option<String>,
    /// The light count.
    pub lights: Option<usize>,
    /// The backend.
    pub backend: Option<Backend>,
}

impl Filter {
    /// Whether `row` passes.
    pub fn admits(&self, row: &Row) -> bool {
        let name = row.config.surface.mesh_name();
        self.mesh.as_deref().is_none_or(|m| name == m || (m == "bunny" && name.starts_with("bunny-")))
            && self.lights.is_none_or(|l| row.config.lights == l)
            && self.backend.is_none_or(|b| row.config.backend == b)
    }
}

/// The fastest row that `filter` admits whose `metric` is below `budget`.
pub fn cheapest_within<'a>(rows: &'a [Row], metric: Metric, budget: f64, filter: &Filter) -> Option<&'a Row> {
    rows.iter()
        .filter(|r| filter.admits(r))
        .filter(|r| metric.of(&r.errors) < budget)
        .min_by(|a, b| a.ms.total_cmp(&b.ms))
}

/// The CSV header.
pub const CSV_HEADER: &str =
    "mesh,shading,segments,backend,precision,specular,samples,lights,ms,rmse,max,p99,visible";

/// The configuration columns shared by the CSV and the Markdown table: mesh, shading,
/// segments, backend, precision, specular, samples, lights.
fn config_columns(c: &Config) -> [String; 8] {
    [
        c.surface.mesh_name(),
        c.model.name().into(),
        c.surface.segments(),
        backend_name(c.backend).into(),
        precision_name(c.precision).into(),
        specular_name(c.specular).into(),
        c.samples.to_string(),
        c.lights.to_string(),
    ]
}

/// `tradeoff.csv`: one row per configuration.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for r in rows {
        let e = &r.errors;
        let _ = writeln!(
            out,
            "{},{:.4},{:.6e},{:.6e},{:.6e},{:.6}",
            config_columns(&r.config).join(","),
            r.ms,
            e.rmse,
            e.max,
            e.p99,
            e.visible
        );
    }
    out
}

/// Reads rows back from [`csv`]'s text; an error names the line.
pub fn parse_csv(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim() == CSV_HEADER => {}
        _ => return Err(format!("line 1: expected the header `{CSV_HEADER}`")),
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let at = |m: String| format!("line {}: {m}", index + 1);
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 13 {
            return Err(at(format!("expected 13 fields, found {}", f.len())));
        }
        let number =
            |i: usize| f[i].trim().parse::<f64>().map_err(|_| at(format!("`{}` is not a number", f[i])));
        let surface = match f[0] {
            "sphere" => Surface::Sphere {
                segments: f[2].parse().map_err(|_| at(format!("`{}` is not a segment count", f[2])))?,
            },
            "bunny-uniform" => Surface::Bunny { weighting: Weighting::Uniform },
            "bunny-area" => Surface::Bunny { weighting: Weighting::Area },
            "bunny-angle" => Surface::Bunny { weighting: Weighting::Angle },
            other => return Err(at(format!("unknown mesh `{other}`"))),
        };
        let model = Model::ALL
            .into_iter()
            .find(|m| m.name() == f[1])
            .ok_or_else(|| at(format!("unknown shading `{}`", f[1])))?;
        let backend = match f[3] {
            "cpu" => Backend::Cpu,
            "gpu" => Backend::Gpu,
            other => return Err(at(format!("unknown backend `{other}`"))),
        };
        let precision = match f[4] {
            "f32" => Precision::F32,
            "f64" => Precision::F64,
            other => return Err(at(format!("unknown precision `{other}`"))),
        };
        let specular = match f[5] {
            "phong" => SpecularModel::Phong,
            "blinn-phong" => SpecularModel::BlinnPhong,
            other => return Err(at(format!("unknown specular model `{other}`"))),
        };
        let config = Config {
            surface,
            model,
            backend,
            precision,
            specular,
            samples: number(6)? as u32,
            lights: number(7)? as usize,
        };
        let errors =
            Errors { rmse: number(9)?, max: number(10)?, p99: number(11)?, visible: number(12)?, pixels: 0 };
        rows.push(Row { config, ms: number(8)?, errors });
    }
    Ok(rows)
}

/// `tradeoff.md`: how it was measured, the Pareto front, and every row.
pub fn markdown(rows: &[Row], machine: &str, width: u32, height: u32) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Speed against accuracy\n");
    let _ = writeln!(
        out,
        "{width}×{height}, {machine}. Time: median ms per frame (as `render --bench`). Error: against the \
         exact reference (16 samples a pixel; see `examples/src/tradeoff.rs`), over the pixels both cover \
         fully, colours clamped to [0, 1]. `visible`: share of pixels off by more than 1/255.\n"
    );
    for (label, members) in groups(rows) {
        let group: Vec<Row> = members.iter().map(|&i| rows[i].clone()).collect();
        let _ =
            writeln!(out, "## {label}: the Pareto front (nothing else is both faster and more accurate)\n");
        table(&mut out, pareto_front(&group).iter().map(|&i| &group[i]));
        out.push('\n');
    }
    let _ = writeln!(out, "## Every configuration\n");
    table(&mut out, rows.iter());
    out
}

fn table<'a>(out: &mut String, rows: impl Iterator<Item = &'a Row>) {
    let _ = writeln!(
        out,
        "| mesh | shading | segments | backend | precision | specular | samples | lights | ms | rmse | max | p99 | visible |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let e = &r.errors;
        let _ = writeln!(
            out,
            "| {} | {:.2} | {:.2e} | {:.2e} | {:.2e} | {:.1}% |",
            config_columns(&r.config).join(" | "),
            r.ms,
            e.rmse,
            e.max,
            e.p99,
            e.visible * 100.0
        );
    }
}

/// The chart's panels: the sphere and the bunny, with 1 and with 8 lights (Phong specular).
pub const PANELS: [(&str, usize); 4] = [("sphere", 1), ("sphere", 8), ("bunny", 1), ("bunny", 8)];

/// `tradeoff.png`: time against RMSE, log-log, one panel per scene of [`PANELS`] (Phong
/// specular): every configuration a dot in its model's colour, each model's own Pareto front
/// a line, the panel's overall front ringed in black.
pub fn plot(rows: &[Row], path: &Path, width: u32, height: u32) -> Result<(), String> {
    use plotters::prelude::*;
    static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| "cannot register the chart's font".to_string())?;
    let mut buffer = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let root = root
            .titled("Time against error (log-log); ringed: the Pareto front", ("sans-serif", 24))
            .map_err(e)?;
        for ((mesh, lights), area) in PANELS.into_iter().zip(root.split_evenly((2, 2))) {
            let filter = Filter { mesh: Some(mesh.into()), lights: Some(lights), backend: None };
            let panel: Vec<Row> = rows
                .iter()
                .filter(|r| filter.admits(r) && r.config.specular == SpecularModel::Phong)
                .cloned()
                .collect();
            let plural = if lights == 1 { "" } else { "s" };
            draw_panel(&area, &panel, &format!("{mesh}, {lights} light{plural}"))?;
        }
        root.present().map_err(e)?;
    }
    let image = image::RgbImage::from_raw(width, height, buffer).ok_or("chart buffer size")?;
    image.save(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// One panel of [`plot`].
fn draw_panel<DB: plotters::prelude::DrawingBackend>(
    area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    caption: &str,
) -> Result<(), String> {
    use plotters::prelude::*;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    // Log axes need positive values: errors floored at 1e-7, times at 1 µs.
    let point = |r: &Row| (r.ms.max(1e-3), r.errors.rmse.max(1e-7));
    let (mut x_low, mut x_high, mut y_low, mut y_high) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for r in rows {
        let (x, y) = point(r);
        (x_low, x_high, y_low, y_high) = (x_low.min(x), x_high.max(x), y_low.min(y), y_high.max(y));
    }
    if rows.is_empty() {
        (x_low, x_high, y_low, y_high) = (0.1, 1.0, 1e-4, 1e-1);
    }
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d((x_low * 0.8..x_high * 1.25).log_scale(), (y_low * 0.5..y_high * 2.0).log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("ms per frame (median)")
        .y_desc("RMSE vs exact")
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| format!("{v:.3}").trim_end_matches('0').trim_end_matches('.').to_string())
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(RGBColor(238, 238, 238))
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    let colours =
        [RGBColor(230, 159, 0), RGBColor(0, 158, 115), RGBColor(86, 180, 233), RGBColor(204, 61, 116)];
    for (model, colour) in Model::ALL.into_iter().zip(colours) {
        let mine: Vec<Row> = rows.iter().filter(|r| r.config.model == model).cloned().collect();
        chart.draw_series(mine.iter().map(|r| Circle::new(point(r), 2, colour.filled()))).map_err(e)?;
        let front: Vec<(f64, f64)> = pareto_front(&mine).iter().map(|&i| point(&mine[i])).collect();
        chart
            .draw_series(LineSeries::new(front, colour.stroke_width(2)))
            .map_err(e)?
            .label(model.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3)));
    }
    let front = pareto_front(rows);
    chart
        .draw_series(front.iter().map(|&i| Circle::new(point(&rows[i]), 6, BLACK.stroke_width(2))))
        .map_err(e)?;
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(ms: f64, rmse: f64) -> Row {
        Row {
            config: Config {
                surface: Surface::Sphere { segments: 8 },
                model: Model::Phong,
                backend: Backend::Cpu,
                precision: Precision::F32,
                specular: SpecularModel::Phong,
                samples: 1,
                lights: 1,
            },
            ms,
            errors: Errors { rmse, ..Errors::default() },
        }
    }

    #[test]
    fn pareto_front_keeps_the_undominated() {
        let rows =
            [row(1.0, 0.5), row(2.0, 0.1), row(3.0, 0.2), row(0.5, 0.9), row(4.0, 0.01), row(2.0, 0.3)];
        assert_eq!(pareto_front(&rows), vec![3, 0, 1, 4]);
    }

    #[test]
    fn budget_picks_the_fastest_within() {
        let rows = [row(1.0, 0.5), row(2.0, 0.1), row(4.0, 0.01)];
        let all = Filter::default();
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &all).map(|r| r.ms), Some(2.0));
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.001, &all), None);
        let bunny = Filter { mesh: Some("bunny".into()), ..Filter::default() };
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &bunny), None);
        let eight = Filter { lights: Some(8), ..Filter::default() };
        assert_eq!(cheapest_within(&rows, Metric::Rmse, 0.2, &eight), None);
    }

    #[test]
    fn csv_round_trips_and_names_bad_lines() {
        let rows = vec![row(1.5, 0.25), row(3.0, 1e-5)];
        let back = parse_csv(&csv(&rows)).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[1].config, rows[1].config);
        assert!((back[1].errors.rmse - 1e-5).abs() < 1e-12);
        let broken = format!("{CSV_HEADER}\nsphere,phong,8,cpu,f32,phong,1,1,abc,0,0,0,0\n");
        assert_eq!(parse_csv(&broken).unwrap_err(), "line 2: `abc` is not a number");
        assert!(parse_csv("mesh,shading\n").unwrap_err().starts_with("line 1"));
    }

    #[test]
    fn errors_ignore_uncovered_pixels_and_count_visible_ones() {
        let reference = Reference {
            width: 4,
            height: 1,
            colour: vec![DVec3::splat(0.5); 4],
            full: vec![true, true, true, false],
        };
        let image = Framebuffer::from_pixels(
            4,
            1,
            vec![Vec3::splat(0.5), Vec3::splat(0.51), Vec3::splat(UNCOVERED), Vec3::ONE],
        )
        .unwrap();
        let e = errors(&image, &reference);
        assert_eq!(e.pixels, 2);
        assert!((e.max - 0.01).abs() < 1e-6);
        assert!((e.visible - 0.5).abs() < 1e-12);
        assert!((e.rmse - (0.01f64.powi(2) * 3.0 / 6.0).sqrt()).abs() < 1e-6);
    }

    #[test]
    fn the_analytic_reference_agrees_with_a_fine_sphere() {
        let mut scene = scene::parse_scene(
            "[output]\nwidth = 40\nheight = 30\n[[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 4.0]\n\
             [[objects]]\nmesh = \"sphere\"\nsegments = 256\nrings = 128\n",
            Path::new("inline.toml"),
        )
        .unwrap();
        let reference = sphere_reference(&scene);
        scene.output.background = Vec3::splat(UNCOVERED);
        scene.output.samples = 4;
        let image = shading_cpu::render(&scene);
        let e = errors(&image, &reference);
        assert!(e.pixels > 100, "{e:?}");
        // A 256-segment sphere with 4 samples is within a fraction of 1/255 of the exact one.
        assert!(e.rmse < 1e-3 && e.max < 0.01, "{e:?}");
    }
}
