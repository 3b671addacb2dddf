//! What the lesson's examples share: the backend switch, the output folder, and rendering a
//! scene in the three shading models.

use std::path::{Path, PathBuf};

use clap::ValueEnum;
use scene::{Scene, Shading};
use shading_cpu::{Framebuffer, ImageFormat};

pub use crate::Backend;
use crate::{write_image, Failure};

/// How the lesson's examples draw: as the lesson's own programs do, or as ilumina does better.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Style {
    /// As the lesson's programs: its vertex and triangle order (flat color from each
    /// triangle's last vertex, the rainbow cube's diagonals, the dice's atlas cells), textures
    /// `GL_LINEAR` without mipmaps, linear output.
    #[default]
    Lesson,
    /// ilumina's: flat shading at the centroid with the face normal, cubes wound
    /// consistently (back faces skipped), dice faces upright, mipmapped (trilinear)
    /// textures, sRGB output.
    Ilumina,
}

impl Style {
    /// Turns a lesson scene into this style (nothing changes for [`Style::Lesson`]).
    pub fn apply(self, scene: &mut Scene) {
        if self == Style::Lesson {
            return;
        }
        scene.flat_source = scene::FlatSource::Centroid;
        scene.output.srgb = true;
        scene.texture_filter = scene::TextureFilter::Trilinear;
        let lesson_cube = mesh::Mesh { colors: None, ..mesh::lesson::color_normals_cube(glam::Vec3::ONE) };
        for object in &mut scene.objects {
            let replacement = if *object.mesh == lesson_cube {
                mesh::Mesh { colors: None, ..mesh::primitives::cube(glam::Vec3::ONE) }
            } else if *object.mesh == mesh::lesson::dice() {
                mesh::primitives::dice()
            } else if *object.mesh == mesh::lesson::rainbow_normals_cube() {
                mesh::primitives::rainbow_cube()
            } else {
                continue;
            };
            object.closed = mesh::is_closed(&replacement) && mesh::signed_volume(&replacement) > 0.0;
            object.mesh = std::sync::Arc::new(replacement);
        }
    }
}

/// The options every lesson example takes.
#[derive(clap::Args, Clone, Debug)]
pub struct ExampleOptions {
    /// Where to write the images.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Which renderer.
    #[arg(long, value_enum, default_value = "cpu")]
    pub backend: Backend,
    /// Draw triangle edges only (the lesson's space key).
    #[arg(long)]
    pub wireframe: bool,
}

/// The options of the lesson's two examples: the common ones, the axes and the style.
#[derive(clap::Args, Clone, Debug)]
pub struct LessonOptions {
    /// Output folder, backend, wireframe.
    #[command(flatten)]
    pub example: ExampleOptions,
    /// Hide the lesson's axes (its left Ctrl key).
    #[arg(long)]
    pub no_axes: bool,
    /// `lesson`: exactly as the lesson's programs draw; `ilumina`: centroid flat shading,
    /// consistent winding, mipmapped textures, sRGB.
    #[arg(long, value_enum, default_value = "lesson")]
    pub style: Style,
}

impl LessonOptions {
    /// Applies the options that change a scene already in its style (wireframe, axes).
    pub fn apply(&self, scene: &mut Scene) {
        scene.wireframe |= self.example.wireframe;
        if self.no_axes {
            scene.lines.clear();
        }
    }
}

/// Renders `scene` with `backend`.
pub fn render(scene: &Scene, backend: Backend) -> Result<Framebuffer, Failure> {
    match backend {
        Backend::Cpu => shading_cpu::render(scene).map_err(|e| Failure::other(e.to_string())),
        Backend::Gpu => {
            let mut gpu = shading_gpu::GpuRenderer::new().map_err(|e| Failure::other(e.to_string()))?;
            gpu.render(scene).map_err(|e| Failure::other(e.to_string()))
        }
    }
}

/// The scene in each of the three shading models, in the lesson's order (flat, Gouraud, Phong).
pub fn in_each_model(scene: &Scene, backend: Backend) -> Result<Vec<(Shading, Framebuffer)>, Failure> {
    Shading::ALL
        .iter()
        .map(|&shading| {
            let mut variant = scene.clone();
            variant.shading = shading;
            render(&variant, backend).map(|image| (shading, image))
        })
        .collect()
}

/// Loads a scene from `examples/scenes/`, found relative to the current folder or the crate.
pub fn load_example_scene(name: &str) -> Result<Scene, Failure> {
    scene::load_scene(&example_scene_path(name)).map_err(|e| Failure::bad_input(e.to_string()))
}

/// Where the example scene `name` is: `examples/scenes/` of the working directory, else of
/// this crate's source.
pub fn example_scene_path(name: &str) -> PathBuf {
    let candidates = [
        PathBuf::from("examples/scenes").join(name),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name),
    ];
    let index = if candidates[0].exists() { 0 } else { 1 };
    candidates[index].clone()
}

/// Writes a framebuffer as `dir/name` (PNG) and returns the path.
pub fn save(image: &Framebuffer, dir: &Path, name: &str, srgb: bool) -> Result<PathBuf, Failure> {
    std::fs::create_dir_all(dir).map_err(|e| Failure::other(format!("{}: {e}", dir.display())))?;
    let path = dir.join(name);
    write_image(image, &path, ImageFormat::Png, srgb)?;
    Ok(path)
}

/// Writes an 8-bit image (a contact sheet) as `dir/name` safely and returns the path.
pub fn save_rgb(image: &image::RgbImage, dir: &Path, name: &str) -> Result<PathBuf, Failure> {
    std::fs::create_dir_all(dir).map_err(|e| Failure::other(format!("{}: {e}", dir.display())))?;
    let path = dir.join(name);
    crate::write_atomically(&path, |writer| image.write_to(writer, image::ImageFormat::Png))?;
    Ok(path)
}
