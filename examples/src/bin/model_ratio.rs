//! Times shading models against each other on one scene, with their frames interleaved:
//! `model_ratio SCENE.toml [--frames N] [--threads T] MODEL...` renders one frame of each
//! model in turn, N rounds (after one warm-up round), and prints for each model its median
//! and minimum frame time and the median of its per-round ratio to the first model's frame.
//! A shared machine whose speed drifts over seconds moves the frames of one round alike, so
//! the per-round ratio holds where separate runs of `render --bench` disagree by 20%.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use scene::Shading;

/// Shading models timed against the first, frame by frame.
#[derive(Parser, Debug)]
struct Arguments {
    /// The scene file.
    scene: PathBuf,
    /// Rounds to time (one frame of each model a round), after one warm-up round.
    #[arg(long, default_value_t = 200)]
    frames: usize,
    /// Threads of the CPU renderer (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// The models: flat, gouraud, phong or adaptive; the first is the baseline.
    #[arg(required = true, value_parser = ilumina::parse_choice::<Shading>)]
    models: Vec<Shading>,
}

/// The median of `values` (sorted in place).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

fn main() -> std::process::ExitCode {
    let arguments = Arguments::parse();
    let fail = |message: String| {
        ilumina::complain(&format!("error: {}", ilumina::bounded(&message)));
        std::process::ExitCode::from(2)
    };
    let scene = match scene::load_scene(&arguments.scene) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    // (The renderer refuses a frame past its memory budget: `render_rgba8_into` fails.)
    let mut options = shading_cpu::RenderOptions::default();
    if let Some(threads) = arguments.threads {
        if threads == 0 || threads > shading_cpu::MAX_THREADS {
            return fail(format!("--threads must be 1 to {}", shading_cpu::MAX_THREADS));
        }
        options = options.with_threads(threads);
    }
    // One scene and renderer per model, each keeping its own caches between its frames; one
    // image for all, as one model's frames would reuse it (two would leave each frame's
    // target out of the caches, slowing every model alike and hiding their difference).
    let mut runs = Vec::new();
    for &model in &arguments.models {
        let mut scene = scene.clone();
        scene.shading = model;
        for object in &mut scene.objects {
            object.shading = None;
        }
        let renderer = match shading_cpu::Renderer::with_options(options) {
            Ok(r) => r,
            Err(e) => return fail(e.to_string()),
        };
        runs.push((scene, renderer, Vec::new()));
    }
    let mut image = shading_cpu::Rgba8Framebuffer::default();
    for round in 0..=arguments.frames {
        for (scene, renderer, times) in &mut runs {
            let start = Instant::now();
            if let Err(e) = renderer.render_rgba8_into(scene, &mut image) {
                return fail(e.to_string());
            }
            if round > 0 {
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    let baseline = runs[0].2.clone();
    let mut report = String::new();
    for ((_, _, times), model) in runs.iter().zip(&arguments.models) {
        let mut ratios: Vec<f64> = times.iter().zip(&baseline).map(|(t, b)| t / b).collect();
        let mut sorted = times.clone();
        let minimum = sorted.iter().copied().fold(f64::INFINITY, f64::min);
        report.push_str(&format!(
            "{model}: median={:.3} ms min={minimum:.3} ms ratio_to_{}={:.3}\n",
            median(&mut sorted),
            arguments.models[0],
            median(&mut ratios)
        ));
    }
    match ilumina::say(report.trim_end()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
