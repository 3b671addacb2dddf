//! An interactive viewer that teaches: it opens as the lesson's `ex_lighting.py` does (the red
//! cube, flat, axes shown, filled) with the lesson's keys (1–5 pick the cube or an object of a
//! loaded scene, Q/W/E flat/Gouraud/Phong, the arrows orbit at 2 radians a second while held,
//! space wireframe, left Ctrl the unlit axes, Escape quits), and adds:
//!
//! - a side panel (egui) with every parameter of the equation live: per light its type,
//!   position or direction, La/Ld/Ls, attenuation and cone; per object Ka, Kd, Ks, α and its
//!   shading model; the shading and specular models, sRGB; the frame time; the renderer (GPU
//!   or CPU); buttons that save a screenshot or the scene as a scene file that `render`
//!   reproduces pixel for pixel. Each edit passes the scene loader's own checks; an invalid one
//!   is shown in red and the picture keeps the last valid values;
//! - the lights drawn as small gizmos (G), term isolation (T: ambient, diffuse or specular only),
//!   R adaptive shading, S a screenshot, H the keys on screen, Tab hides the panel;
//! - the mouse: left drag orbits, right drag (or shift + left) pans, the wheel zooms; a scene or
//!   model file (`.obj`, `.gltf`, `.glb`) dropped onto the window opens; the window resizes.
//!
//! `viewer [SCENE] [--backend gpu|cpu] [--no-panel] [--frames N --screenshot FILE]
//! [--save-scene FILE] [--report]`: on a real GPU the window is a wgpu surface where the GPU
//! renderer draws the picture and egui shows it beside the panel; where the only adapter is a
//! CPU-emulated one, or there is none, the CPU renderer draws the picture and egui's panel is
//! rasterized on the CPU, both presented through softbuffer. A frame is drawn only when
//! something changes (input, an edit, an arrow held); input is applied event by event. A click
//! on the picture explains its pixel (`crate::probe`). With `--frames N` it renders N frames,
//! saves the last one to `--screenshot` and exits, printing where the frames' time went (for
//! tests). Frames are throttled to the monitor's refresh rate.

mod app;
mod document;
mod gizmos;
mod panel;
mod present;
mod save;
mod ui_raster;
mod view;

use std::path::PathBuf;

use clap::Parser;
use winit::event_loop::EventLoop;

use crate::lesson::Backend;
use crate::Failure;
use app::{App, Options};
pub use document::Document;
pub use view::{Term, View, KEY_HELP};

/// Views a scene (default: the lesson's five cubes) with the lesson's keys and a panel of
/// every parameter of the lighting equation.
#[derive(Parser, Debug)]
#[command(about)]
pub struct Arguments {
    /// A scene file, or a model file (framed and lit); keys 1–5 then show its objects one at a
    /// time (0 shows all).
    scene: Option<PathBuf>,
    /// Which renderer draws the picture. By default the fastest on the machine: the GPU one on
    /// a real GPU; the CPU one, drawn without a GPU round trip, where the only adapter is a
    /// CPU-emulated one (lavapipe) or there is none.
    #[arg(long, value_enum)]
    backend: Option<Backend>,
    /// Start with the panel hidden (Tab shows it).
    #[arg(long)]
    no_panel: bool,
    /// Render this many frames, then save the last (see --screenshot) and exit.
    #[arg(long)]
    frames: Option<u64>,
    /// Where screenshots go (PNG): S, the panel's button and --frames (default: a new
    /// ilumina-SECONDS.png in the working folder).
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Where the panel's "Save scene" writes the scene file (default: a new
    /// ilumina-SECONDS.toml in the working folder).
    #[arg(long)]
    save_scene: Option<PathBuf>,
    /// Writes where the panel's named widgets are (JSON, pixels) after each frame that moved
    /// them: for tests that click them.
    #[arg(long, hide = true)]
    layout: Option<PathBuf>,
    /// Sleeps this many milliseconds in every frame: for tests that no input is lost in a
    /// slow frame.
    #[arg(long, hide = true, value_name = "MS")]
    slow_frame: Option<u64>,
    /// At exit, print where the frames' time went (picture, panel, present) and the camera's
    /// orbit, as `--frames` does.
    #[arg(long)]
    report: bool,
}

/// Runs the viewer with the process's arguments.
pub fn main() -> std::process::ExitCode {
    match crate::parse_arguments::<Arguments>() {
        Ok(arguments) => execute(arguments),
        Err(code) => code,
    }
}

/// Runs the viewer with parsed `arguments`.
pub fn execute(arguments: Arguments) -> std::process::ExitCode {
    let run = || -> Result<(), Failure> {
        let documents = match &arguments.scene {
            None => document::lesson_documents()?,
            Some(path) => document::open(path)?,
        };
        let mut view = View::new(documents, arguments.scene.is_some());
        view.panel = !arguments.no_panel;
        let event_loop = EventLoop::new().map_err(|e| Failure::other(format!("no display: {e}")))?;
        let options = Options {
            backend: arguments.backend,
            slow_frame: arguments.slow_frame.map(std::time::Duration::from_millis),
            report: arguments.report,
            frames: arguments.frames,
            screenshot: arguments.screenshot,
            save_scene: arguments.save_scene,
            layout: arguments.layout,
        };
        let mut app = App::new(options, view);
        event_loop.run_app(&mut app).map_err(|e| Failure::other(e.to_string()))?;
        app.failure.map_or(Ok(()), Err)
    };
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(f) => f.report(),
    }
}
