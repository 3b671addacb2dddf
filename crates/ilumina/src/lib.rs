//! Shared pieces of ilumina's programs: the output-safety rule (write beside,
//! then rename), exit codes, frame timing for `--bench`, the lesson examples' common
//! options ([`lesson`]) and labelled contact sheets ([`sheet`]).

pub mod commands;
pub mod lesson;
pub mod lesson_cubes;
pub mod lesson_dice;
pub mod probe;
pub mod sheet;
pub mod tradeoff;

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Instant;

use shading_cpu::{Framebuffer, ImageFormat};

/// Which renderer a program uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Backend {
    /// The software rasterizer (shading-cpu).
    #[default]
    Cpu,
    /// The wgpu renderer (shading-gpu).
    Gpu,
}

impl Backend {
    /// `cpu` or `gpu`, as the command lines and the trade-off CSV spell it.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        }
    }
}

impl std::fmt::Display for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The font of the contact sheets and the trade-off chart (DejaVu Sans, `fonts/LICENSE`).
pub static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Parses a [`scene::Choice`] (`flat`, `blinn-phong`, …) for clap, listing the spellings.
pub fn parse_choice<T: scene::Choice>(text: &str) -> Result<T, String> {
    T::parse(text).ok_or_else(|| format!("`{text}` is not one of {}", T::spellings()))
}

/// Exit status for bad input.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit status for any other failure.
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
        complain(&format!("error: {}", bounded(&self.message)));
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

/// The most characters of one message the programs print: a message that echoes a huge
/// value (a 10 MB key) is cut, with the count of what was left out.
pub const MESSAGE_CHARACTERS: usize = 2000;

/// The most warnings printed one by one; the rest are counted in one line.
pub const WARNINGS_SHOWN: usize = 10;

/// `message` for standard error: control, bidirectional and zero-width characters escaped,
/// and cut at [`MESSAGE_CHARACTERS`].
pub fn bounded(message: &str) -> String {
    let escaped = mesh::input::escape_control(message);
    mesh::input::shorten(&escaped, MESSAGE_CHARACTERS).into_owned()
}

/// Writes one line on standard error; a standard error that cannot be written (full, closed)
/// is ignored: the exit status still tells.
pub fn complain(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Prints `warnings` on standard error, [`WARNINGS_SHOWN`] of them and a count of the rest
/// (100,000 missing textures are one screen, not 100,000 lines).
pub fn warn_all(warnings: &[String]) {
    for warning in warnings.iter().take(WARNINGS_SHOWN) {
        complain(&format!("warning: {}", bounded(warning)));
    }
    if warnings.len() > WARNINGS_SHOWN {
        complain(&format!("warning: … and {} more warnings like these", warnings.len() - WARNINGS_SHOWN));
    }
}

/// Whether standard output was found closed (a reader such as `| head` went away).
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Prints one line on standard output. A closed pipe ends the printing quietly (what is left
/// to say is dropped; nothing else changes); any other failure to write (`>/dev/full`) is a
/// [`Failure`] with exit status 1, never a panic.
pub fn say(text: impl std::fmt::Display) -> Result<(), Failure> {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => {
            Err(Failure::other(format!("cannot write to standard output: {}", mesh::input::io_reason(&e))))
        }
    }
}

/// Checks that `output` can be written: a known extension, not a directory, and none of
/// `inputs` (compared by canonical path and by file identity, so a symbolic or hard link to
/// an input is refused too).
pub fn check_output(output: &Path, inputs: &[PathBuf]) -> Result<ImageFormat, Failure> {
    let shown = shown_path(output);
    let format = ImageFormat::from_path(output)
        .ok_or_else(|| Failure::bad_input(format!("{shown}: the output must end in .png or .exr")))?;
    if output.is_dir() {
        return Err(Failure::bad_input(format!("{shown}: the output is a directory")));
    }
    let same = |input: &Path| {
        let canonical = |p: &Path| std::fs::canonicalize(p).ok();
        if canonical(output).is_some() && canonical(output) == canonical(input) {
            return true;
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            if let (Ok(a), Ok(b)) = (std::fs::metadata(output), std::fs::metadata(input)) {
                return a.dev() == b.dev() && a.ino() == b.ino();
            }
        }
        false
    };
    if let Some(input) = inputs.iter().find(|input| same(input)) {
        return Err(Failure::bad_input(format!(
            "{shown}: the output would overwrite {}, an input of the render",
            shown_path(input)
        )));
    }
    Ok(format)
}

/// A path for a message, its control characters escaped.
pub fn shown_path(path: &Path) -> String {
    mesh::input::escape_control(&path.display().to_string()).into_owned()
}

/// Writes `image` to `path` atomically (see [`write_atomically`]).
pub fn write_image(image: &Framebuffer, path: &Path, format: ImageFormat, srgb: bool) -> Result<(), Failure> {
    write_atomically(path, |writer| image.write_to(writer, format, srgb))
}

/// [`write_image`] for an 8-bit image (PNG).
pub fn write_png8(image: &shading_cpu::Rgba8Framebuffer, path: &Path) -> Result<(), Failure> {
    write_atomically(path, |writer| image.to_rgb8().write_to(writer, image::ImageFormat::Png))
}

/// The temporary file being written, removed if the program is interrupted (SIGINT, SIGTERM).
static IN_FLIGHT: std::sync::Mutex<Option<PathBuf>> = std::sync::Mutex::new(None);

/// Removes the temporary output on SIGINT or SIGTERM before exiting (130), once per process.
fn clean_up_on_interrupt() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let installed = ctrlc::set_handler(|| {
            if let Ok(mut slot) = IN_FLIGHT.lock() {
                if let Some(path) = slot.take() {
                    std::fs::remove_file(path).ok();
                }
            }
            std::process::exit(130);
        });
        // Another handler may own the signals (an embedding program): then it cleans up.
        let _ = installed;
    });
}

/// Writes a file atomically: `encode` writes into memory first; only then is a temporary file
/// created exclusively, with an unpredictable name, in `path`'s folder (as late as possible,
/// so that a kill leaves nothing behind in all but the last moment), written, flushed and
/// `sync_all`ed, every step checked, and renamed over `path`, which keeps the permissions an
/// existing file had. On any failure (a full disk) the temporary file is removed and an
/// existing `path` is left untouched; on SIGINT or SIGTERM too.
pub fn write_atomically(
    path: &Path,
    encode: impl FnOnce(&mut std::io::Cursor<Vec<u8>>) -> Result<(), image::ImageError>,
) -> Result<(), Failure> {
    use std::io::Write;
    let shown = shown_path(path);
    let directory = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let reason = |e: &dyn std::fmt::Display| bounded(&e.to_string());
    let mut encoded = std::io::Cursor::new(Vec::new());
    encode(&mut encoded)
        .map_err(|e| Failure::other(format!("{shown}: cannot encode the image: {}", reason(&e))))?;
    let bytes = encoded.into_inner();
    // An existing file's permissions stay (0444 stays 0444); a new file is 0644.
    let mode = std::fs::metadata(path)
        .ok()
        .filter(|m| m.is_file())
        .map_or(0o644, |m| m.permissions().mode() & 0o7777);
    clean_up_on_interrupt();
    let temporary = tempfile::Builder::new()
        .prefix(".ilumina-")
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(0o600))
        .tempfile_in(directory)
        .map_err(|e| Failure::other(format!("{shown}: cannot create a file beside it: {}", reason(&e))))?;
    if let Ok(mut slot) = IN_FLIGHT.lock() {
        *slot = Some(temporary.path().to_path_buf());
    }
    let written = (|| -> Result<(), String> {
        let mut file = temporary.as_file();
        file.write_all(&bytes).map_err(|e| reason(&mesh::input::io_reason(&e)))?;
        file.flush().map_err(|e| reason(&mesh::input::io_reason(&e)))?;
        file.set_permissions(std::fs::Permissions::from_mode(mode))
            .map_err(|e| reason(&mesh::input::io_reason(&e)))?;
        file.sync_all().map_err(|e| reason(&mesh::input::io_reason(&e)))
    })();
    let result = match written {
        Ok(()) => temporary.persist(path).map(|_| ()).map_err(|e| {
            Failure::other(format!(
                "{shown}: cannot replace it: {}",
                reason(&mesh::input::io_reason(&e.error))
            ))
        }),
        // Dropping the temporary file removes it.
        Err(e) => Err(Failure::other(format!("{shown}: cannot write: {e}; the file is unchanged"))),
    };
    if let Ok(mut slot) = IN_FLIGHT.lock() {
        *slot = None;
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

/// One line per stage of the CPU renderer: the median over `frames` in ms, per set-up
/// triangle in ns and per pixel of a `pixels`-pixel image in ns.
pub fn stage_report(frames: &[shading_cpu::StageTimes], pixels: u64) -> String {
    let median = |f: fn(&shading_cpu::StageTimes) -> f64| {
        let mut v: Vec<f64> = frames.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    };
    let triangles = median(|s| s.triangles as f64).max(1.0);
    let per_pixel = median(|s| s.per_pixel as f64);
    let mut out = format!(
        "triangles set up: {triangles:.0} ({per_pixel:.0} shaded per pixel, {:.1}%)",
        100.0 * per_pixel / triangles
    );
    type Stage = (&'static str, fn(&shading_cpu::StageTimes) -> f64);
    let stages: [Stage; 4] = [
        ("setup (vertex, clip, set-up, binning)", |s| s.setup.as_secs_f64()),
        ("buffers", |s| s.bin.as_secs_f64()),
        ("shading (raster, depth, shade, store)", |s| s.shade.as_secs_f64()),
        ("lines", |s| s.lines.as_secs_f64()),
    ];
    for (name, stage) in stages {
        let seconds = median(stage);
        out.push_str(&format!(
            "\n  {name}: {:.3} ms, {:.1} ns/triangle, {:.2} ns/pixel",
            seconds * 1e3,
            seconds * 1e9 / triangles,
            seconds * 1e9 / pixels.max(1) as f64
        ));
    }
    out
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

/// Keeps Mesa's Vulkan device-selection layer (`VK_LAYER_MESA_device_select`, which picks a
/// default GPU for a display) from probing for a Wayland display the programs do not use: it
/// prints `error: XDG_RUNTIME_DIR is invalid or not set` where there is none. wgpu chooses
/// the adapter itself, so headless work needs nothing of the layer. A value the user set is
/// kept. Called first thing in `main`, before any thread starts.
pub fn quiet_gpu_probe() {
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // The process is still single-threaded here (the programs call this first).
        std::env::set_var("NODEVICE_SELECT", "1");
    }
    bound_threads();
}

/// Clamps rayon's global pool to [`shading_cpu::MAX_THREADS`] when `RAYON_NUM_THREADS` asks
/// for more (100,000 threads take minutes to start or refuse), with a warning; called first
/// thing, before the pool exists.
fn bound_threads() {
    let Some(asked) = std::env::var("RAYON_NUM_THREADS").ok().and_then(|v| v.trim().parse::<u64>().ok())
    else {
        return;
    };
    if asked > shading_cpu::MAX_THREADS as u64 {
        let built = rayon::ThreadPoolBuilder::new().num_threads(shading_cpu::MAX_THREADS).build_global();
        if built.is_ok() {
            complain(&format!(
                "warning: RAYON_NUM_THREADS={asked} is more than {} threads; using {}",
                shading_cpu::MAX_THREADS,
                shading_cpu::MAX_THREADS
            ));
        }
    }
}

/// Runs an example's body: prints `wrote PATH` for each file it wrote, or the failure on
/// standard error, and maps the result to the exit status of the command-line contract.
pub fn run_example(body: impl FnOnce() -> Result<Vec<PathBuf>, Failure>) -> std::process::ExitCode {
    quiet_gpu_probe();
    match body() {
        Ok(written) => {
            for path in &written {
                if let Err(failure) = say(format_args!("wrote {}", shown_path(path))) {
                    return failure.report();
                }
            }
            std::process::ExitCode::SUCCESS
        }
        Err(failure) => failure.report(),
    }
}

/// A program's command line, or the exit status to end with: 0 after `--help` or
/// `--version`, 2 for a usage error, clap's message printed either way.
pub fn parse_arguments<A: clap::Parser>() -> Result<A, std::process::ExitCode> {
    quiet_gpu_probe();
    A::try_parse().map_err(|e| {
        let code = if e.use_stderr() { 2 } else { 0 };
        e.print().ok();
        std::process::ExitCode::from(code)
    })
}
