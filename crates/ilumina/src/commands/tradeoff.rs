//! `tradeoff`: the speed/accuracy study. Renders every configuration of the sweep (shading
//! model × tessellation or normal weighting × backend × precision × specular model × viewer (local, infinite) × samples
//! × lights, at 1920×1080), times it, measures its error against an exact reference, and
//! writes `tradeoff.md`, `tradeoff.csv` and `tradeoff.png` (see `crate::tradeoff`).
//!
//! `tradeoff [--quick] [--out DIR] [--budget E [--metric rmse|max|p99|visible] [--mesh M] [--viewer V]]
//! [--from tradeoff.csv]`

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::tradeoff::{
    cheapest_within, csv, errors, markdown, mesh_reference, pareto_front, parse_csv, plot, sphere_reference,
    Backend, Config, Filter, Metric, Reference, Row, Scenes, Surface, Sweep, UNCOVERED,
};
use crate::Failure;
use clap::{Parser, ValueEnum};
use glam::Vec3;
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Clone, Copy, Debug, ValueEnum)]
enum MetricFlag {
    Rmse,
    Max,
    P99,
    Visible,
}

/// Measures time against error for every shading model, tessellation, backend, precision,
/// specular model, sample count and light count.
#[derive(Parser, Debug)]
#[command(version, about)]
pub struct Arguments {
    /// The CI sweep: 320×180, two tessellations, the angle-weighted bunny, Phong specular only, one timed frame.
    #[arg(long)]
    quick: bool,
    /// Where the three files go.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// Print the cheapest configuration whose error (--metric) is below E.
    #[arg(long, value_name = "E")]
    budget: Option<f64>,
    /// The error --budget bounds.
    #[arg(long, value_enum, default_value = "rmse")]
    metric: MetricFlag,
    /// With --budget: only rows of this mesh (`sphere`, `bunny`, `bunny-angle`, ...).
    #[arg(long)]
    mesh: Option<String>,
    /// With --budget: only rows with this many lights (1 or 8).
    #[arg(long)]
    lights: Option<usize>,
    /// With --budget: only rows of this backend.
    #[arg(long, value_enum)]
    backend: Option<Backend>,
    /// With --budget: only rows of this viewer model (local or infinite).
    #[arg(long, value_parser = crate::parse_choice::<lighting_math::Viewer>)]
    viewer: Option<lighting_math::Viewer>,
    /// Answer --budget from an earlier run's CSV instead of measuring.
    #[arg(long, value_name = "CSV")]
    from: Option<PathBuf>,
    /// Timed frames per configuration after one warm-up (fewer for slow ones).
    #[arg(long, default_value_t = 3)]
    frames: usize,
    /// Leave out the GPU rows even where an adapter exists.
    #[arg(long)]
    no_gpu: bool,
    /// The folder of the study's scenes.
    #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/tradeoff"))]
    scenes: PathBuf,
}

fn metric(flag: MetricFlag) -> Metric {
    match flag {
        MetricFlag::Rmse => Metric::Rmse,
        MetricFlag::Max => Metric::Max,
        MetricFlag::P99 => Metric::P99,
        MetricFlag::Visible => Metric::Visible,
    }
}

/// Prints the answer to `--budget`; `false` when no row qualifies.
fn answer_budget(rows: &[Row], arguments: &Arguments, budget: f64) -> bool {
    let metric = metric(arguments.metric);
    let filter = Filter {
        mesh: arguments.mesh.clone(),
        lights: arguments.lights,
        backend: arguments.backend,
        viewer: arguments.viewer,
    };
    match cheapest_within(rows, metric, budget, &filter) {
        Some(row) => {
            let _ = crate::say(format_args!(
                "cheapest with {:?} below {budget}: {} at {:.2} ms (rmse {:.2e}, max {:.2e}, p99 {:.2e}, visible {:.1}%)",
                arguments.metric,
                row.config.describe(),
                row.ms,
                row.errors.rmse,
                row.errors.max,
                row.errors.p99,
                row.errors.visible * 100.0
            ));
            true
        }
        None => {
            let _ = crate::say(format_args!("no configuration has {:?} below {budget}", arguments.metric));
            false
        }
    }
}

/// Times `frame`: one warm-up, then up to `frames` more (one when the warm-up took over
/// 100 ms, three over 30 ms); the median in milliseconds.
fn time(frames: usize, mut frame: impl FnMut()) -> f64 {
    let start = Instant::now();
    frame();
    let warm_up = start.elapsed().as_secs_f64();
    let count = if warm_up > 0.1 {
        1
    } else if warm_up > 0.03 {
        frames.min(3)
    } else {
        frames
    }
    .max(1);
    crate::time_frames(count, frame).median
}

/// Measures one configuration.
fn measure(
    config: &Config,
    scenes: &Scenes,
    reference: &Reference,
    gpu: Option<&mut shading_gpu::GpuRenderer>,
    frames: usize,
) -> Result<Row, Failure> {
    let scene = scenes.scene_for(config);
    let mut uncovered = scene.clone();
    uncovered.output.background = Vec3::splat(UNCOVERED);
    // The share of triangles shaded per pixel, as the CPU renderer counts them (the GPU
    // renderer makes the same decision).
    let per_pixel = |renderer: &shading_cpu::Renderer| {
        let times = renderer.stage_times();
        times.per_pixel as f64 / times.triangles.max(1) as f64
    };
    let (ms, image, share) = match config.backend {
        Backend::Cpu => {
            let options = shading_cpu::RenderOptions::default().with_precision(config.precision);
            let mut renderer =
                shading_cpu::Renderer::with_options(options).map_err(|e| Failure::other(e.to_string()))?;
            let mut target = shading_cpu::Rgba8Framebuffer::default();
            let failure = |e: shading_cpu::RenderError| Failure::other(format!("{}: {e}", config.describe()));
            renderer.render_rgba8_into(&scene, &mut target).map_err(failure)?;
            let ms = time(frames, || _ = renderer.render_rgba8_into(&scene, &mut target));
            let image = renderer.render(&uncovered).map_err(failure)?;
            (ms, image, per_pixel(&renderer))
        }
        Backend::Gpu => {
            // The clear color costs nothing, so the timed frames are the compared ones.
            let gpu = gpu.ok_or_else(|| Failure::other("no GPU renderer"))?;
            let gpu_error = |e: shading_gpu::GpuError| Failure::other(format!("{}: {e}", config.describe()));
            let prepared = gpu.prepare(&uncovered).map_err(gpu_error)?;
            let mut last = Err(None);
            let ms = time(frames, || {
                last = gpu.draw(&prepared).map_err(Some);
            });
            let mut counter = shading_cpu::Renderer::new();
            counter.render(&uncovered).map_err(|e| Failure::other(format!("{}: {e}", config.describe())))?;
            match last {
                Ok(image) => (ms, image, per_pixel(&counter)),
                Err(e) => return Err(gpu_error(e.expect("a frame was drawn"))),
            }
        }
    };
    Ok(Row { config: *config, ms, errors: errors(&image, reference), per_pixel: share })
}

fn write(path: &Path, contents: &[u8]) -> Result<(), Failure> {
    std::fs::write(path, contents)
        .map_err(|e| Failure::other(format!("{}: cannot write: {e}", path.display())))
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cores} threads of {cpu}")
}

fn run(arguments: &Arguments) -> Result<bool, Failure> {
    if let Some(path) = &arguments.from {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::bad_input(format!("{}: cannot read: {e}", path.display())))?;
        let rows = parse_csv(&text).map_err(|m| Failure::bad_input(format!("{}: {m}", path.display())))?;
        let Some(budget) = arguments.budget else {
            return Err(Failure::bad_input("--from needs --budget"));
        };
        return Ok(answer_budget(&rows, arguments, budget));
    }
    if let Some(budget) = arguments.budget {
        if !(budget > 0.0) {
            return Err(Failure::bad_input(format!("--budget must be positive, got {budget}")));
        }
    }
    std::fs::create_dir_all(&arguments.out)
        .map_err(|e| Failure::other(format!("{}: cannot create: {e}", arguments.out.display())))?;
    let (width, height) = if arguments.quick { (320, 180) } else { (1920, 1080) };
    let frames = if arguments.quick { 1 } else { arguments.frames };
    let mut sweep = if arguments.quick { Sweep::quick() } else { Sweep::full() };
    let mut gpu = None;
    if !arguments.no_gpu {
        match shading_gpu::GpuRenderer::new() {
            Ok(renderer) => {
                crate::complain(&format!("GPU rows on {}", renderer.context().describe()));
                gpu = Some(renderer);
            }
            Err(error) => {
                if std::env::var_os(shading_gpu::REQUIRE_ADAPTER_VARIABLE)
                    .is_some_and(|v| v != "0" && !v.is_empty())
                {
                    return Err(Failure::other(format!("the GPU is required but unavailable: {error}")));
                }
                crate::complain(&format!("\n*** GPU rows skipped: no adapter ({error}) ***\n"));
            }
        }
    }
    if gpu.is_none() {
        sweep.backends.retain(|&b| b != Backend::Gpu);
    }
    let scenes =
        Scenes::load(&arguments.scenes, width, height).map_err(|e| Failure::bad_input(e.to_string()))?;
    let configs = sweep.configs();
    let bar = ProgressBar::new(configs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let mut references: HashMap<(bool, bool, usize), Reference> = HashMap::new();
    let mut rows = Vec::with_capacity(configs.len());
    for config in &configs {
        bar.set_message(config.describe());
        let is_sphere = matches!(config.surface, Surface::Sphere { .. });
        let key = (is_sphere, config.specular == lighting_math::SpecularModel::BlinnPhong, config.lights);
        let reference = match references.entry(key) {
            std::collections::hash_map::Entry::Occupied(entry) => entry.into_mut(),
            std::collections::hash_map::Entry::Vacant(entry) => {
                // The exact reference is the local viewer's, for both viewer models.
                let scene = scene::Scene { viewer: lighting_math::Viewer::Local, ..scenes.scene_for(config) };
                entry.insert(if is_sphere {
                    sphere_reference(&scene)
                } else {
                    mesh_reference(&scene).map_err(|e| Failure::other(format!("the reference: {e}")))?
                })
            }
        };
        rows.push(measure(config, &scenes, reference, gpu.as_mut(), frames)?);
        bar.inc(1);
    }
    bar.finish_with_message("done");
    write(&arguments.out.join("tradeoff.csv"), csv(&rows).as_bytes())?;
    let machine = match &gpu {
        Some(gpu) => format!("{}; GPU rows on {}", machine(), gpu.context().describe()),
        None => machine(),
    };
    write(&arguments.out.join("tradeoff.md"), markdown(&rows, &machine, width, height).as_bytes())?;
    plot(&rows, &arguments.out.join("tradeoff.png"), 1200, 800).map_err(Failure::other)?;
    crate::say(format_args!(
        "wrote tradeoff.csv, tradeoff.md and tradeoff.png to {} ({} configurations)",
        crate::shown_path(&arguments.out),
        rows.len()
    ))?;
    for (label, members) in crate::tradeoff::groups(&rows) {
        let group: Vec<Row> = members.iter().map(|&i| rows[i].clone()).collect();
        crate::say(format_args!("{label}: Pareto front (time, RMSE)"))?;
        for i in pareto_front(&group) {
            crate::say(format_args!(
                "  {:>9.2} ms  {:.2e}  {}",
                group[i].ms,
                group[i].errors.rmse,
                group[i].config.describe()
            ))?;
        }
    }
    Ok(match arguments.budget {
        Some(budget) => answer_budget(&rows, arguments, budget),
        None => true,
    })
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
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(failure) => failure.report(),
    }
}
