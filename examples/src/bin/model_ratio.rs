//! Times shading models against each other on one scene, with their frames interleaved:
//! `model_ratio SCENE.toml [--frames N] [--block K] [--threads T] MODEL...` renders a block
//! of K frames of each model in turn (K = 1 by default), N rounds after one warm-up round,
//! and prints for each model its median and minimum frame time and the median of its
//! per-round ratio to the first model's. A shared machine whose speed drifts over seconds
//! moves the frames of one round alike, so the per-round ratio holds where separate runs of
//! `render --bench` disagree by 20%. With K > 1 a block's first frame is not timed (it
//! refills the caches the other model took) and a round's time of a model is the median of
//! its block's other frames: the frames a user's run of one model sees. Each model's line
//! also gives the median ratio over the quick rounds alone (the baseline's frame within 15%
//! of its fastest): a machine that switches between two speeds for seconds at a time moves
//! memory-bound and compute-bound work unequally, so the two speeds give different ratios.
//! `--each-round` also prints every round's times.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use scene::Shading;

/// Shading models timed against the first, frame by frame.
#[derive(Parser, Debug)]
struct Arguments {
    /// The scene file.
    scene: PathBuf,
    /// Rounds to time (a block of frames of each model a round), after one warm-up round.
    #[arg(long, default_value_t = 200)]
    frames: usize,
    /// Frames of one model in a row each round; with more than 1, the first of each block is
    /// not timed.
    #[arg(long, default_value_t = 1)]
    block: usize,
    /// Also print each round's time of each model (ms), a line a round, before the summary:
    /// a machine that switches between speeds shows as groups of rounds.
    #[arg(long)]
    each_round: bool,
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
    if arguments.block == 0 || arguments.block > 1000 {
        return fail("--block must be 1 to 1000".into());
    }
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
    let mut block = Vec::with_capacity(arguments.block);
    for round in 0..=arguments.frames {
        for (scene, renderer, times) in &mut runs {
            block.clear();
            for frame in 0..arguments.block {
                let start = Instant::now();
                if let Err(e) = renderer.render_rgba8_into(scene, &mut image) {
                    return fail(e.to_string());
                }
                if frame > 0 || arguments.block == 1 {
                    block.push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
            if round > 0 {
                times.push(median(&mut block));
            }
        }
    }
    let baseline = runs[0].2.clone();
    let mut report = String::new();
    if arguments.each_round {
        for round in 0..arguments.frames {
            let times =
                runs.iter().zip(&arguments.models).map(|((_, _, t), m)| format!(" {m}={:.3}", t[round]));
            report.push_str(&format!("round={}{}\n", round + 1, times.collect::<String>()));
        }
    }
    // The quick rounds: those whose baseline frame is within QUICK of the fastest. A shared
    // machine that switches between speeds for seconds at a time (seen: 2.3 ms and 4 ms for
    // the same frame) slows some work more than other, so the ratio differs between speeds;
    // the quick rounds are the machine as it runs unloaded.
    const QUICK: f64 = 1.15;
    let fastest = baseline.iter().copied().fold(f64::INFINITY, f64::min);
    let quick: Vec<bool> = baseline.iter().map(|&b| b <= fastest * QUICK).collect();
    let quick_rounds = quick.iter().filter(|&&q| q).count();
    for ((_, _, times), model) in runs.iter().zip(&arguments.models) {
        let mut ratios: Vec<f64> = times.iter().zip(&baseline).map(|(t, b)| t / b).collect();
        let mut quick_ratios: Vec<f64> =
            ratios.iter().zip(&quick).filter(|(_, &q)| q).map(|(&r, _)| r).collect();
        let mut sorted = times.clone();
        let minimum = sorted.iter().copied().fold(f64::INFINITY, f64::min);
        report.push_str(&format!(
            "{model}: median={:.3} ms min={minimum:.3} ms ratio_to_{}={:.3} quick_ratio={:.3} quick_rounds={quick_rounds}\n",
            median(&mut sorted),
            arguments.models[0],
            median(&mut ratios),
            median(&mut quick_ratios)
        ));
    }
    match ilumina::say(report.trim_end()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
