//! Shared pieces of ilumina's programs: the output-safety rule of SPEC §4 (write beside,
//! then rename), exit codes, frame timing for `--bench`, the lesson examples' common
//! options ([`lesson`]) and labelled contact sheets ([`sheet`]).

pub mod ex_lighting;
pub mod ex_lighting_texture2;
pub mod lesson;
pub mod sheet;
pub mod tradeoff;

use std::path::{Path, PathBuf};
use std::time::Instant;

use shading_cpu::{Framebuffer, ImageFormat};

/// Exit status for bad input (SPEC §4).
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit status for any other failure (SPEC §4).
pub const EXIT_FAILURE: i32 = 1;

/// A failure with the exit status it maps to.
#[derive(Debug)]
pub struct Failure {
    /// 1 or 2.
    pub code: i32,
    /// The message for standard error.
    pub message: String,
}

impl Failure {
    /// Prints `error: MESSAGE` on standard error and gives the failure's exit status.
    pub fn report(&self) -> std::process::ExitCode {
        eprintln!("error: {}", self.message);
        std::process::ExitCode::from(self.code as u8)
    }

    /// Bad input: exit status 2.
    pub fn bad_input(message: impl Into<String>) -> Self {
        Self { code: EXIT_BAD_INPUT, message: message.into() }
    }

    /// Any other failure: exit status 1.
    pub fn other(message: impl Into<String>) -> Self {
        Self { code: EXIT_FAILURE, message: message.into() }
    }
}

/// Checks that `output` can be written: a known extension, not one of `inputs`.
pub fn check_output(output: &Path, inputs: &[PathBuf]) -> Result<ImageFormat, Failure> {
    let format = ImageFormat::from_path(output).ok_or_else(|| {
        Failure::bad_input(format!("{}: the output must end in .png or .exr", output.display()))
    })?;
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    if let Some(out) = canonical(output) {
        for input in inputs {
            if canonical(input).as_ref() == Some(&out) {
                return Err(Failure::bad_input(format!(
                    "{}: the output would overwrite an input of the render",
                    output.display()
                )));
            }
        }
    }
    Ok(format)
}

/// Writes `image` to `path` safely: into a temporary file beside it, then renamed over it,
/// so a failure leaves an existing file untouched.
pub fn write_image(image: &Framebuffer, path: &Path, format: ImageFormat, srgb: bool) -> Result<(), Failure> {
    write_replacing(path, |temporary| image.save(temporary, format, srgb))
}

/// [`write_image`] for an 8-bit image (PNG).
pub fn write_png8(image: &shading_cpu::Rgba8Framebuffer, path: &Path) -> Result<(), Failure> {
    write_replacing(path, |temporary| image.to_rgb8().save_with_format(temporary, image::ImageFormat::Png))
}

/// Calls `save` on a temporary path beside `path`, then renames it over `path`.
fn write_replacing(
    path: &Path,
    save: impl FnOnce(&Path) -> Result<(), image::ImageError>,
) -> Result<(), Failure> {
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = directory.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = save(&temporary)
        .map_err(|e| Failure::other(format!("{}: cannot write: {e}", path.display())))
        .and_then(|()| {
            std::fs::rename(&temporary, path)
                .map_err(|e| Failure::other(format!("{}: cannot replace: {e}", path.display())))
        });
    if result.is_err() {
        std::fs::remove_file(&temporary).ok();
    }
    result
}

/// Median, min and max of frame times in milliseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTimes {
    /// Median.
    pub median: f64,
    /// Fastest.
    pub min: f64,
    /// Slowest.
    pub max: f64,
}

impl std::fmt::Display for FrameTimes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "frame_ms median={:.3} min={:.3} max={:.3}", self.median, self.min, self.max)
    }
}

/// Runs `frame` once to warm up, then `count` times, timing each.
pub fn bench(count: usize, mut frame: impl FnMut()) -> FrameTimes {
    frame();
    time_frames(count, frame)
}

/// Runs `frame` `count` times (at least once), timing each: no warm-up.
pub fn time_frames(count: usize, mut frame: impl FnMut()) -> FrameTimes {
    let mut times: Vec<f64> = (0..count.max(1))
        .map(|_| {
            let start = Instant::now();
            frame();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { 0.5 * (times[n / 2 - 1] + times[n / 2]) };
    FrameTimes { median, min: times[0], max: times[n - 1] }
}

/// Runs an example's body: prints `wrote PATH` for each file it wrote, or the failure on
/// standard error, and maps the result to the exit status of SPEC §4.
pub fn run_example(body: impl FnOnce() -> Result<Vec<PathBuf>, Failure>) -> std::process::ExitCode {
    match body() {
        Ok(written) => {
            for path in &written {
                println!("wrote {}", path.display());
            }
            std::process::ExitCode::SUCCESS
        }
        Err(failure) => failure.report(),
    }
}

/// A program's command line, or the exit status to end with: 0 after `--help` or
/// `--version`, 2 for a usage error (SPEC §4), clap's message printed either way.
pub fn parse_arguments<A: clap::Parser>() -> Result<A, std::process::ExitCode> {
    A::try_parse().map_err(|e| {
        let code = if e.use_stderr() { 2 } else { 0 };
        e.print().ok();
        std::process::ExitCode::from(code)
    })
}
