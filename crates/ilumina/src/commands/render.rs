//! `render SCENE.toml -o OUT.png [flags]`: renders a scene file, or a model file
//! (`.obj`, `.gltf`, `.glb`) framed by the camera and lit by its own lights or the default rig
//! (`scene::model`); `--write-scene S.toml` saves that scene.

use std::path::PathBuf;
use std::process::ExitCode;

use crate::{
    bench, check_output, parse_choice, shown_path, write_atomically, write_image, write_png8, Backend,
    Failure,
};
use clap::{Parser, ValueEnum};
use scene::{Scene, Shading};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum PrecisionFlag {
    F32,
    F64,
}

/// Renders an ilumina scene file, or a model file, to a PNG (8-bit) or EXR (linear float) image.
#[derive(Parser, Debug)]
#[command(version, about)]
pub struct Arguments {
    /// The scene file (TOML), or a model file (.obj, .gltf, .glb): the camera frames it and its
    /// own glTF lights light it, or ambient and a key light where it has none.
    scene: PathBuf,
    /// With a model file: also write the scene it was rendered with (a scene file `render`
    /// reproduces), to start a scene of your own from.
    #[arg(long, value_name = "SCENE.toml")]
    write_scene: Option<PathBuf>,
    /// The output image (.png or .exr); optional with --bench.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Override the scene's shading model: flat, gouraud, phong or adaptive.
    #[arg(long, value_parser = parse_choice::<Shading>)]
    shading: Option<Shading>,
    /// Override the scene's specular model: phong or blinn-phong.
    #[arg(long, value_parser = parse_choice::<lighting_math::SpecularModel>)]
    specular: Option<lighting_math::SpecularModel>,
    /// Override the scene's viewer model: local (v = normalize(e − p)) or infinite
    /// (v = normalize(eye − target) everywhere).
    #[arg(long, value_parser = parse_choice::<lighting_math::Viewer>)]
    viewer: Option<lighting_math::Viewer>,
    /// Which renderer.
    #[arg(long, value_enum, default_value = "cpu")]
    backend: Backend,
    /// Override the output size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Samples per pixel (1 or 4).
    #[arg(long)]
    samples: Option<u32>,
    /// Draw triangle edges only.
    #[arg(long)]
    wireframe: bool,
    /// Render N frames after one warm-up and print `frame_ms median=.. min=.. max=..`.
    #[arg(long, value_name = "N")]
    bench: Option<usize>,
    /// With --bench (CPU, 8-bit): also print each stage's median, per triangle and per pixel.
    #[arg(long, requires = "bench")]
    stages: bool,
    /// GPU only: one generic pipeline (run-time light counts, every term) instead of
    /// pipelines specialised to the scene, for comparison.
    #[arg(long)]
    gpu_generic: bool,
    /// CPU only: the lighting equation in f32 (default) or f64 (the accuracy reference of
    /// `tradeoff`, about twice as slow on Phong).
    #[arg(long, value_enum, default_value = "f32")]
    precision: PrecisionFlag,
    /// Render threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Explain pixel X,Y (column, row; row 0 at the top): the surface point, each light's
    /// vectors and factors, each term, their sum and the value drawn. `-o` is then optional.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    probe: Option<(u32, u32)>,
    /// Memory budget in MiB for the framebuffer and triangles.
    #[arg(long, value_name = "MIB", default_value_t = scene::DEFAULT_MEMORY_BUDGET >> 20)]
    memory_budget: u64,
}

fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("`{text}` is not X,Y"))?;
    let number =
        |t: &str| t.trim().parse::<u32>().map_err(|_| format!("`{t}` in `{text}` is not a pixel coordinate"));
    Ok((number(x)?, number(y)?))
}

/// Prints the explanation of the `--probe` pixel of `scene`, whose 8-bit image `drawn` gives.
fn report_probe(scene: &scene::Scene, (x, y): (u32, u32), drawn: &image::RgbImage) -> Result<(), Failure> {
    let pixel = drawn.get_pixel(x, y).0;
    let text = match crate::probe::probe(scene, x, y) {
        Some(probe) => {
            let mut text = probe.text(scene, Some(pixel));
            if scene.output.samples > 1 {
                text.push_str(
                    "  (4 samples a pixel: the drawn value averages them; the model's is at the centre)\n",
                );
            }
            if scene.wireframe {
                text.push_str("  (wireframe: only the triangles' edges are drawn)\n");
            }
            text
        }
        None => format!("pixel ({x}, {y}): the background, drawn {pixel:?}/255\n"),
    };
    crate::say(text.trim_end())?;
    Ok(())
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(|| format!("`{text}` is not WIDTHxHEIGHT"))?;
    let w: u32 = w.parse().map_err(|_| format!("`{w}` is not a width"))?;
    let h: u32 = h.parse().map_err(|_| format!("`{h}` is not a height"))?;
    if w == 0 || h == 0 {
        return Err("width and height must be at least 1".into());
    }
    Ok((w, h))
}

fn apply_flags(scene: &mut Scene, arguments: &Arguments) -> Result<(), Failure> {
    if let Some(shading) = arguments.shading {
        // For every object: the flag overrides the objects' own models too.
        scene.shading = shading;
        for object in &mut scene.objects {
            object.shading = None;
        }
    }
    if let Some(specular) = arguments.specular {
        scene.specular = specular;
    }
    if let Some(viewer) = arguments.viewer {
        scene.viewer = viewer;
    }
    if let Some((w, h)) = arguments.size {
        scene.output.width = w;
        scene.output.height = h;
    }
    if let Some(samples) = arguments.samples {
        if samples != 1 && samples != 4 {
            return Err(Failure::bad_input(format!("--samples must be 1 or 4, got {samples}")));
        }
        scene.output.samples = samples;
    }
    if arguments.wireframe {
        scene.wireframe = true;
    }
    let o = &scene.output;
    scene::check_budget(
        o.width,
        o.height,
        o.samples,
        scene.triangle_count() as u64,
        arguments.memory_budget.saturating_mul(1 << 20),
    )
    .map_err(|m| Failure::bad_input(format!("--size: {m}")))
}

fn run(arguments: &Arguments) -> Result<(), Failure> {
    if arguments.output.is_none() && arguments.bench.is_none() && arguments.probe.is_none() {
        return Err(Failure::bad_input(
            "an output is required: -o OUT.png (optional only with --bench or --probe)",
        ));
    }
    if arguments.backend == Backend::Cpu && arguments.gpu_generic {
        return Err(Failure::bad_input("--gpu-generic is the GPU renderer's only (add --backend gpu)"));
    }
    if arguments.backend == Backend::Gpu && arguments.stages {
        return Err(Failure::bad_input(
            "--stages times the CPU renderer's stages only (the GPU has none to show)",
        ));
    }
    if let Some(n) = arguments.threads.filter(|&n| n == 0 || n > shading_cpu::MAX_THREADS) {
        return Err(Failure::bad_input(format!(
            "--threads must be 1 to {}, got {n}",
            shading_cpu::MAX_THREADS
        )));
    }
    let mut inputs = vec![arguments.scene.clone()];
    let format = match &arguments.output {
        Some(output) => Some(check_output(output, &inputs)?),
        None => None,
    };
    let options = scene::LoadOptions { memory_budget: arguments.memory_budget.saturating_mul(1 << 20) };
    let model_file = scene::is_model_file(&arguments.scene);
    if arguments.write_scene.is_some() && !model_file {
        return Err(Failure::bad_input("--write-scene needs a model file (.obj, .gltf, .glb) as input"));
    }
    let utf8 = std::path::absolute(&arguments.scene).is_ok_and(|p| p.to_str().is_some());
    if arguments.write_scene.is_some() && !utf8 {
        return Err(Failure::bad_input(format!(
            "{}: --write-scene cannot name this model: its path is not UTF-8, and a scene file (TOML) holds UTF-8 text only",
            shown_path(&arguments.scene)
        )));
    }
    let (mut scene, model_text) = if model_file {
        let settings = scene::ModelSettings {
            shading: arguments.shading,
            specular: arguments.specular,
            size: arguments.size,
            samples: arguments.samples,
            wireframe: arguments.wireframe,
            viewer: arguments.viewer,
        };
        let model = scene::load_model_with(&arguments.scene, &settings, &options)
            .map_err(|e| Failure::bad_input(e.to_string()))?;
        (model.scene, Some(model.text))
    } else {
        let scene = scene::load_scene_with(&arguments.scene, &options)
            .map_err(|e| Failure::bad_input(e.to_string()))?;
        (scene, None)
    };
    crate::warn_all(&scene.warnings);
    apply_flags(&mut scene, arguments)?;
    if let Some((x, y)) = arguments.probe {
        let (width, height) = (scene.output.width, scene.output.height);
        if x >= width || y >= height {
            return Err(Failure::bad_input(format!(
                "--probe {x},{y} is outside the {width}x{height} image (columns 0 to {}, rows 0 to {})",
                width - 1,
                height - 1
            )));
        }
    }
    // The output must not be any file the scene read: meshes, material libraries, buffers,
    // textures.
    inputs.extend(scene.inputs.iter().cloned());
    if let Some(output) = &arguments.output {
        check_output(output, &inputs)?;
    }
    if let (Some(path), Some(text)) = (&arguments.write_scene, &model_text) {
        write_scene(path, text, &inputs, arguments.output.as_deref())?;
    }
    if arguments.backend == Backend::Gpu && arguments.precision == PrecisionFlag::F64 {
        return Err(Failure::bad_input("--precision f64 is the CPU renderer's only (the GPU lights in f32)"));
    }
    if arguments.backend == Backend::Gpu {
        // The GPU's own copy of the scene, within the budget too (before any upload).
        let budget = arguments.memory_budget.saturating_mul(1 << 20);
        let needed = shading_gpu::memory_estimate(&scene);
        if needed > budget {
            return Err(Failure::bad_input(format!(
                "the GPU renderer needs about {} for this scene ({} objects), over the memory budget of {}; the CPU renderer (--backend cpu) needs less",
                mesh::input::mebibytes(needed),
                scene.objects.len(),
                mesh::input::mebibytes(budget)
            )));
        }
        let mut gpu = shading_gpu::GpuRenderer::new().map_err(gpu_failure)?;
        gpu.generic = arguments.gpu_generic;
        gpu.set_memory_budget(arguments.memory_budget.saturating_mul(1 << 20));
        let prepared = gpu.prepare(&scene).map_err(gpu_failure)?;
        let mut image = gpu.draw(&prepared).map_err(gpu_failure)?;
        if let Some(frames) = arguments.bench {
            let mut failure = None;
            let times = bench(frames, || match gpu.draw(&prepared) {
                Ok(frame) => image = frame,
                Err(e) => failure = Some(e),
            });
            if let Some(e) = failure {
                return Err(gpu_failure(e));
            }
            crate::say(times)?;
        }
        if let (Some(output), Some(format)) = (&arguments.output, format) {
            write_image(&image, output, format, scene.output.srgb)?;
        }
        if let Some(pixel) = arguments.probe {
            report_probe(&scene, pixel, &image.to_rgb8(scene.output.srgb))?;
        }
        return Ok(());
    }
    let precision = match arguments.precision {
        PrecisionFlag::F32 => shading_cpu::Precision::F32,
        PrecisionFlag::F64 => shading_cpu::Precision::F64,
    };
    let options = shading_cpu::RenderOptions::default()
        .with_precision(precision)
        .with_memory_budget(arguments.memory_budget.saturating_mul(1 << 20));
    let options = match arguments.threads {
        Some(threads) => options.with_threads(threads),
        None => options,
    };
    let mut renderer =
        shading_cpu::Renderer::with_options(options).map_err(|e| Failure::other(e.to_string()))?;
    // An 8-bit output (PNG, or none with --bench) is quantized in the shading pass; EXR keeps
    // the linear floats.
    if format == Some(shading_cpu::ImageFormat::Exr) {
        let mut image = shading_cpu::Framebuffer::default();
        renderer.render_into(&scene, &mut image).map_err(cpu_failure)?;
        bench_again(arguments.bench, || _ = renderer.render_into(&scene, &mut image))?;
        if let Some(output) = &arguments.output {
            write_image(&image, output, shading_cpu::ImageFormat::Exr, scene.output.srgb)?;
        }
        if let Some(pixel) = arguments.probe {
            report_probe(&scene, pixel, &image.to_rgb8(scene.output.srgb))?;
        }
        return Ok(());
    }
    let mut image = shading_cpu::Rgba8Framebuffer::default();
    if let (Some(frames), true) = (arguments.bench, arguments.stages) {
        // The median of each stage over the frames (after a warm-up).
        renderer.render_rgba8_into(&scene, &mut image).map_err(cpu_failure)?;
        let mut stages = Vec::new();
        let times = crate::time_frames(frames, || {
            _ = renderer.render_rgba8_into(&scene, &mut image);
            stages.push(renderer.stage_times());
        });
        crate::say(times)?;
        crate::say(crate::stage_report(&stages, scene.output.width as u64 * scene.output.height as u64))?;
        return Ok(());
    }
    renderer.render_rgba8_into(&scene, &mut image).map_err(cpu_failure)?;
    bench_again(arguments.bench, || _ = renderer.render_rgba8_into(&scene, &mut image))?;
    if let Some(output) = &arguments.output {
        write_png8(&image, output)?;
    }
    if let Some(pixel) = arguments.probe {
        report_probe(&scene, pixel, &image.to_rgb8())?;
    }
    Ok(())
}

/// Writes a model's scene `text` to `path` (a `.toml` file that is neither an input nor the
/// image output), atomically.
fn write_scene(
    path: &std::path::Path,
    text: &str,
    inputs: &[PathBuf],
    image: Option<&std::path::Path>,
) -> Result<(), Failure> {
    let shown = shown_path(path);
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err(Failure::bad_input(format!("{shown}: --write-scene must name a .toml file")));
    }
    let canonical = |p: &std::path::Path| std::fs::canonicalize(p).ok();
    let clashes = |other: &std::path::Path| {
        other == path || (canonical(path).is_some() && canonical(path) == canonical(other))
    };
    if let Some(input) = inputs.iter().find(|i| clashes(i)) {
        return Err(Failure::bad_input(format!(
            "{shown}: --write-scene would overwrite {}, an input of the render",
            shown_path(input)
        )));
    }
    if image.is_some_and(clashes) {
        return Err(Failure::bad_input(format!("{shown}: --write-scene and -o name the same file")));
    }
    write_atomically(path, |writer| {
        use std::io::Write;
        writer.write_all(text.as_bytes()).map_err(image::ImageError::IoError)
    })
}

/// A GPU failure with the command's advice: the CPU renderer needs no adapter and no GPU
/// limit (exit 1).
fn gpu_failure(error: shading_gpu::GpuError) -> Failure {
    if let shading_gpu::GpuError::Scene(_) = error {
        return Failure::bad_input(error.to_string());
    }
    let extra = match &error {
        shading_gpu::GpuError::NoAdapter(_) => {
            "; use --backend cpu, or install a Vulkan driver (e.g. `apt-get install mesa-vulkan-drivers` for lavapipe)"
        }
        _ => "; use --backend cpu",
    };
    Failure::other(format!("{error}{extra}"))
}

/// With `--bench`, times `frames` more frames of a scene the first frame has validated (the
/// same scene cannot fail again).
fn bench_again(frames: Option<usize>, frame: impl FnMut()) -> Result<(), Failure> {
    match frames {
        Some(frames) => crate::say(bench(frames, frame)),
        None => Ok(()),
    }
}

/// The CPU renderer's refusal: a scene it cannot render is bad input.
fn cpu_failure(error: shading_cpu::RenderError) -> Failure {
    match error {
        shading_cpu::RenderError::Scene(_) => Failure::bad_input(error.to_string()),
        _ => Failure::other(error.to_string()),
    }
}

/// Runs the command with the process's arguments.
pub fn main() -> ExitCode {
    match crate::parse_arguments::<Arguments>() {
        Ok(arguments) => execute(arguments),
        Err(code) => code,
    }
}

/// Runs the command with parsed `arguments`.
pub fn execute(arguments: Arguments) -> ExitCode {
    match run(&arguments) {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
