//! Counts heap allocations per frame of the CPU renderer after the first frame (a counting
//! global allocator) and reports the peak resident memory, for the speed issue's targets:
//! `frame_memory SCENE.toml [--size WxH] [--frames N]` prints
//! `allocations_per_frame=<median over frames 2..N> max=<most in one frame> peak_rss_mib=<VmHWM>
//! estimate_mib=<budget>`. The median is the renderer's steady state; the maximum can be 1 when
//! rayon's job-injector queue allocates its next block of slots (one per ~63 jobs injected from
//! outside the pool, amortized over frames), which is rayon's, not a per-frame allocation.
// A global allocator is an `unsafe trait`; this file only forwards to the system allocator and
// counts calls, so the workspace's `unsafe_code = "deny"` is lifted here alone.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use clap::Parser;

/// Counts every allocation, then forwards it to the system allocator.
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards every call unchanged to `System`, which upholds GlobalAlloc's contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same layout, same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: `ptr` came from `System` with `layout`.
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations per frame and peak memory of the CPU renderer.
#[derive(Parser, Debug)]
struct Arguments {
    /// The scene file.
    scene: PathBuf,
    /// Output size, WIDTHxHEIGHT (default: the scene's).
    #[arg(long)]
    size: Option<String>,
    /// Frames to render (the first is not counted).
    #[arg(long, default_value_t = 5)]
    frames: usize,
}

fn peak_rss_mib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024)
}

fn main() -> std::process::ExitCode {
    let arguments = Arguments::parse();
    let fail = |message: String| {
        ilumina::complain(&format!("error: {}", ilumina::bounded(&message)));
        std::process::ExitCode::from(2)
    };
    let mut scene = match scene::load_scene(&arguments.scene) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    if let Some(size) = arguments.size.as_deref() {
        let parsed =
            size.split_once('x').and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
        let Some((w, h)) = parsed else {
            return fail(format!("--size `{}` is not WIDTHxHEIGHT", mesh::input::shown(size)));
        };
        scene.output.width = w;
        scene.output.height = h;
    }
    // The same budget as `render`: a size past it is refused, not allocated.
    let o = &scene.output;
    if let Err(e) = scene::check_budget(
        o.width,
        o.height,
        o.samples,
        scene.triangle_count() as u64,
        scene::DEFAULT_MEMORY_BUDGET,
    ) {
        return fail(format!("--size: {e}"));
    }
    let mut renderer = shading_cpu::Renderer::new();
    let mut image = shading_cpu::Rgba8Framebuffer::default();
    renderer.render_rgba8_into(&scene, &mut image).unwrap();
    let frames = arguments.frames.max(2) - 1;
    let mut counts = Vec::with_capacity(frames);
    for _ in 0..frames {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        renderer.render_rgba8_into(&scene, &mut image).unwrap();
        counts.push(ALLOCATIONS.load(Ordering::Relaxed) - before);
    }
    counts.sort_unstable();
    let (median, most) = (counts[counts.len() / 2], counts[counts.len() - 1]);
    let o = &scene.output;
    let estimate = scene::framebuffer_bytes(o.width, o.height, o.samples)
        + scene::triangle_bytes(scene.triangle_count() as u64);
    let said = ilumina::say(format_args!(
        "allocations_per_frame={median} max={most} peak_rss_mib={} estimate_mib={} size={}x{} triangles={}",
        peak_rss_mib().map_or("unknown".into(), |m| m.to_string()),
        estimate >> 20,
        o.width,
        o.height,
        scene.triangle_count()
    ));
    match said {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(failure) => failure.report(),
    }
}
