//! The viewer opens a real window under Xvfb (on lavapipe in CI), renders frames and saves the
//! last one: the screenshot must show more than the clear color.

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
