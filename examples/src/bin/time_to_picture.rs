//! Times each stage from a model file to its PNG, as `render MODEL -o OUT.png` runs them:
//! `time_to_picture MODEL [--size WxH] [--runs N] [-o OUT.png]` prints one line per run,
//! `read=… parse=… normals=… setup=… render=… encode=… total=…` in milliseconds, then the
//! medians.
//!
//! - read, parse, normals: [`mesh::Loaded::times`] (the file into memory; the text or
//!   binary into triangles, with the files it names; the normals it lacks);
//! - setup: the object (closedness, bounds), the framed scene and the renderer;
//! - render: the first frame at the size;
//! - encode: the PNG written.
//!
//! The camera frames the bounding box and the default rig lights it, as `render` does for a
//! model file (`render`'s own total, a process and all, is what `scripts/time_to_picture.sh`
//! compares with f3d).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use clap::Parser;
use glam::{Mat4, Vec3};

#[derive(Parser)]
#[command(about = "Time each stage from a model file to its PNG")]
struct Arguments {
    /// The model file (.obj, .gltf, .glb).
    model: PathBuf,
    /// The image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080")]
    size: String,
    /// How many times to run every stage.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// The PNG to write (default: a temporary file, removed).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

const STAGES: [&str; 7] = ["read", "parse", "normals", "setup", "render", "encode", "total"];

fn main() -> std::process::ExitCode {
    let arguments = Arguments::parse();
    match run(&arguments) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            std::process::ExitCode::from(1)
        }
    }
}

fn run(arguments: &Arguments) -> Result<(), String> {
    let (width, height) = arguments
        .size
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)))
        .ok_or_else(|| format!("--size {}: expected WIDTHxHEIGHT", arguments.size))?;
    let output = arguments
        .output
        .clone()
        .unwrap_or_else(|| std::env::temp_dir().join(format!("time_to_picture_{}.png", std::process::id())));
    let mut runs: Vec<[f64; 7]> = Vec::new();
    for _ in 0..arguments.runs.max(1) {
        let started = Instant::now();
        let loaded =
            mesh::load_with(&arguments.model, &mesh::Budget::default()).map_err(|e| e.to_string())?;
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        let times = loaded.times;
        let setup_start = Instant::now();
        let object = scene::Object::with_file_materials(Arc::new(loaded.mesh), Mat4::IDENTITY);
        let (low, high) = object.bounds;
        let (center, radius) = ((low + high) * 0.5, ((high - low).length() * 0.5).max(1e-6));
        // As `render` frames a model: a 45° field of view, the bounding sphere with a margin.
        let distance = radius / 22.5_f32.to_radians().sin() * 1.1;
        let eye = center + Vec3::new(0.55, 0.35, 1.0).normalize() * distance;
        let camera = scene::Camera {
            near: ((distance - radius) * 0.5).max(distance * 1e-4),
            far: distance + radius * 2.0,
            ..scene::Camera::looking_at(eye, center)
        };
        let mut builder = scene::Scene::builder()
            .size(width, height)
            .camera(camera)
            .light(lighting_math::AmbientLight { la: Vec3::splat(0.2) })
            .light(lighting_math::DirectionalLight::along(Vec3::new(0.6, -1.0, -0.8).normalize()))
            .object(object);
        for light in loaded.lights {
            builder = builder.light(light);
        }
        let scene = builder.build().map_err(|e| e.to_string())?;
        let mut renderer = shading_cpu::Renderer::new();
        let setup = setup_start.elapsed();
        let render_start = Instant::now();
        let mut image = shading_cpu::Rgba8Framebuffer::default();
        renderer.render_rgba8_into(&scene, &mut image).map_err(|e| e.to_string())?;
        let render = render_start.elapsed();
        let encode_start = Instant::now();
        let file = std::fs::File::create(&output).map_err(|e| format!("{}: {e}", output.display()))?;
        let mut writer = std::io::BufWriter::new(file);
        image.to_rgb8().write_to(&mut writer, image::ImageFormat::Png).map_err(|e| e.to_string())?;
        drop(writer);
        let encode = encode_start.elapsed();
        let row = [
            ms(times.read),
            ms(times.parse),
            ms(times.normals),
            ms(setup),
            ms(render),
            ms(encode),
            ms(started.elapsed()),
        ];
        println!("{}", line(&row));
        runs.push(row);
    }
    if arguments.output.is_none() {
        std::fs::remove_file(&output).ok();
    }
    let median: Vec<f64> = (0..STAGES.len())
        .map(|k| {
            let mut v: Vec<f64> = runs.iter().map(|r| r[k]).collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        })
        .collect();
    println!("median {}", line(&median));
    Ok(())
}

fn line(row: &[f64]) -> String {
    STAGES.iter().zip(row).map(|(name, ms)| format!("{name}={ms:.1}")).collect::<Vec<_>>().join(" ")
}
