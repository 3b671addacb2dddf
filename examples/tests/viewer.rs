//! The viewer opens a real window under Xvfb (on lavapipe in CI), renders frames and saves the
//! last one: the screenshot must show more than the clear color; and real input events
//! (xdotool: a drag, the wheel, a key, a resize) change what it shows.

use std::path::PathBuf;
use std::process::Command;

fn xvfb_run() -> Option<PathBuf> {
    let path = PathBuf::from("/usr/bin/xvfb-run");
    path.exists().then_some(path)
}

fn run_viewer(args: &[&str], screenshot: &std::path::Path) -> (bool, String) {
    let Some(xvfb) = xvfb_run() else {
        if std::env::var_os("ILUMINA_REQUIRE_GPU").is_some() {
            panic!("xvfb-run is missing but ILUMINA_REQUIRE_GPU is set (apt-get install xvfb)");
        }
        eprintln!("\n*** skipped: no xvfb-run (apt-get install xvfb xauth libxkbcommon-x11-0) ***\n");
        return (false, String::new());
    };
    let output = Command::new(xvfb)
        .args(["-a", "-s", "-screen 0 800x800x24", env!("CARGO_BIN_EXE_viewer")])
        .args(args)
        .args(["--frames", "4", "--screenshot", screenshot.to_str().unwrap()])
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "viewer failed: {text}");
    (true, text)
}

fn assert_not_just_the_clear_color(path: &std::path::Path) {
    let image = image::open(path).unwrap().to_rgb8();
    let clear = image.get_pixel(0, 0);
    let different = image.pixels().filter(|p| *p != clear).count();
    assert!(different > 1000, "{}: only {different} pixels differ from the clear color", path.display());
}

#[test]
fn viewer_window_renders_on_the_gpu_and_on_the_cpu() {
    let dir = std::env::temp_dir().join(format!("ilumina-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gpu = dir.join("gpu.png");
    let (ran, text) = run_viewer(&[], &gpu);
    if !ran {
        return;
    }
    assert!(text.contains("after 4 frames"), "{text}");
    assert_not_just_the_clear_color(&gpu);
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/ex_lighting_texture2.toml");
    let cpu = dir.join("cpu.png");
    run_viewer(&[scene, "--backend", "cpu"], &cpu);
    assert_not_just_the_clear_color(&cpu);
    std::fs::remove_dir_all(dir).ok();
}

/// Runs the viewer under Xvfb for `frames` frames while `input` (xdotool commands, run once
/// the window is up) drives it; returns the saved last frame.
fn drive_viewer(frames: u32, input: &str, screenshot: &std::path::Path) -> Option<image::RgbImage> {
    let xdotool = std::path::Path::new("/usr/bin/xdotool");
    if xvfb_run().is_none() || !xdotool.exists() {
        if std::env::var_os("ILUMINA_REQUIRE_GPU").is_some() {
            panic!("xvfb-run or xdotool is missing but ILUMINA_REQUIRE_GPU is set (apt-get install xvfb xdotool)");
        }
        eprintln!("\n*** skipped: no xvfb-run or xdotool (apt-get install xvfb xdotool) ***\n");
        return None;
    }
    let script = format!(
        "{viewer} --backend cpu --frames {frames} --screenshot {shot} & pid=$!; \
         id=$(xdotool search --sync --name ilumina | head -n 1); {input}; wait $pid",
        viewer = env!("CARGO_BIN_EXE_viewer"),
        shot = screenshot.display(),
        input = input.replace("WINDOW", "$id"),
    );
    let output = Command::new(xvfb_run().unwrap())
        .args(["-a", "-s", "-screen 0 1024x1024x24", "sh", "-c", &script])
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "viewer failed: {text}");
    Some(image::open(screenshot).unwrap().to_rgb8())
}

#[test]
fn real_input_drags_scrolls_resizes_and_switches_the_model() {
    let dir = std::env::temp_dir().join(format!("ilumina-viewer-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let Some(still) = drive_viewer(150, "true", &dir.join("still.png")) else { return };
    // Left drag across the window (orbit), two wheel clicks up (zoom in), R (adaptive), then a
    // resize to 500×400.
    let input = "xdotool mousemove --window WINDOW 200 300 mousedown 1 mousemove --window WINDOW 320 300 \
                 mousemove --window WINDOW 420 320 mouseup 1 click 4 click 4 key r \
                 windowsize WINDOW 500 400";
    let driven = drive_viewer(150, input, &dir.join("driven.png")).unwrap();
    assert_eq!(driven.dimensions(), (500, 400), "the window's resize reaches the frame");
    assert_ne!(still.dimensions(), driven.dimensions());
    let clear = driven.get_pixel(0, 0);
    assert!(driven.pixels().filter(|p| *p != clear).count() > 1000, "the cube is drawn");
    // The same resize alone gives another picture: the drag and the wheel moved the camera.
    let resized = drive_viewer(150, "xdotool windowsize WINDOW 500 400", &dir.join("resized.png")).unwrap();
    assert_eq!(resized.dimensions(), (500, 400));
    let differing = resized.pixels().zip(driven.pixels()).filter(|(a, b)| a != b).count();
    assert!(differing > 2000, "only {differing} pixels changed");
    std::fs::remove_dir_all(dir).ok();
}
