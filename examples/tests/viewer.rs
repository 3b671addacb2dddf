//! The viewer opens a real window under Xvfb (on lavapipe in CI), renders frames and saves the
//! last one: the screenshot must show more than the clear color; real input events
//! (xdotool: a drag, the wheel, a key, a resize) change what it shows; and clicks on the panel
//! change values, and the scene the panel saves renders the same picture headless.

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
        "{viewer} --backend cpu --no-panel --frames {frames} --screenshot {shot} & pid=$!; \
         id=$(xdotool search --sync --name ilumina | head -n 1); xdotool windowfocus --sync $id; {input}; wait $pid",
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

/// A virtual X display (Xvfb through xvfb-run) kept up while the test runs: its `DISPLAY` and
/// `XAUTHORITY`, and the file whose creation ends it.
struct Display {
    variables: Vec<(String, String)>,
    done: PathBuf,
    child: std::process::Child,
}

impl Display {
    /// Starts one (`None`, loudly, where xvfb-run or xdotool is missing and the GPU is not
    /// required).
    fn start(dir: &std::path::Path) -> Option<Display> {
        let xdotool = std::path::Path::new("/usr/bin/xdotool");
        if xvfb_run().is_none() || !xdotool.exists() {
            if std::env::var_os("ILUMINA_REQUIRE_GPU").is_some() {
                panic!("xvfb-run or xdotool is missing but ILUMINA_REQUIRE_GPU is set (apt-get install xvfb xdotool)");
            }
            eprintln!("\n*** skipped: no xvfb-run or xdotool (apt-get install xvfb xdotool) ***\n");
            return None;
        }
        let (info, done) = (dir.join("display.txt"), dir.join("done"));
        let script = format!(
            "echo \"$DISPLAY $XAUTHORITY\" > {info}.partial && mv {info}.partial {info}; \
             while [ ! -e {done} ]; do sleep 0.1; done",
            info = info.display(),
            done = done.display()
        );
        let child = Command::new(xvfb_run().unwrap())
            .args(["-a", "-s", "-screen 0 1200x900x24", "sh", "-c", &script])
            .spawn()
            .unwrap();
        let text = wait_for(&info, 30);
        let mut words = text.split_whitespace();
        let variables = vec![
            ("DISPLAY".to_string(), words.next().unwrap().to_string()),
            ("XAUTHORITY".to_string(), words.next().unwrap_or("").to_string()),
        ];
        Some(Display { variables, done, child })
    }

    /// Runs `xdotool ARGS` on this display.
    fn xdotool(&self, args: &[&str]) {
        let status =
            Command::new("/usr/bin/xdotool").args(args).envs(self.variables.clone()).status().unwrap();
        assert!(status.success(), "xdotool {args:?} failed");
        std::thread::sleep(std::time::Duration::from_millis(300));
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        std::fs::write(&self.done, "").ok();
        self.child.wait().ok();
    }
}

/// The text of `path` once it exists, waiting up to `seconds`.
fn wait_for(path: &std::path::Path, seconds: u64) -> String {
    let start = std::time::Instant::now();
    loop {
        if let Ok(text) = std::fs::read_to_string(path) {
            if !text.is_empty() {
                return text;
            }
        }
        assert!(start.elapsed().as_secs() < seconds, "{} did not appear in {seconds} s", path.display());
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
}

/// The centre of the panel's widget `name`, from the layout the viewer wrote.
fn centre(layout: &serde_json::Value, name: &str) -> (i64, i64) {
    let r = layout[name].as_array().unwrap_or_else(|| panic!("no {name} in {layout}"));
    let c = |a: usize, b: usize| ((r[a].as_f64().unwrap() + r[b].as_f64().unwrap()) / 2.0) as i64;
    (c(0, 2), c(1, 3))
}

/// Real clicks on the panel: the sRGB checkbox, a drag on the light's x, and Save; then the
/// saved scene, rendered headless by `render`, is the screenshot the viewer took, pixel for
/// pixel. On the CPU renderer and on the GPU one (lavapipe in CI).
#[test]
fn the_panel_changes_values_and_its_saved_scene_renders_the_same_picture() {
    let dir = std::env::temp_dir().join(format!("ilumina-viewer-panel-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let Some(display) = Display::start(&dir) else { return };
    for backend in ["cpu", "gpu"] {
        let (layout_path, shot, saved) = (
            dir.join(format!("{backend}-layout.json")),
            dir.join(format!("{backend}.png")),
            dir.join(format!("{backend}.toml")),
        );
        let viewer = Command::new(env!("CARGO_BIN_EXE_viewer"))
            .args(["--backend", backend, "--layout"])
            .arg(&layout_path)
            .arg("--screenshot")
            .arg(&shot)
            .arg("--save-scene")
            .arg(&saved)
            .envs(display.variables.clone())
            .env("XDG_RUNTIME_DIR", &dir)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // The layout once it is settled (egui sizes grids and combo boxes in its first frames).
        let mut text = wait_for(&layout_path, 60);
        loop {
            std::thread::sleep(std::time::Duration::from_millis(700));
            let again = wait_for(&layout_path, 5);
            if again == text {
                break;
            }
            text = again;
        }
        let layout: serde_json::Value = serde_json::from_str(&text).unwrap();
        // Without a window manager, winit's window takes keys only once it has the focus.
        display.xdotool(&["search", "--sync", "--name", "ilumina", "windowfocus", "--sync"]);
        let text = |(x, y): (i64, i64)| [x.to_string(), y.to_string()];
        let [sx, sy] = text(centre(&layout, "srgb"));
        // The checkbox is its box and label: click the box, at the left.
        let r = layout["srgb"].as_array().unwrap();
        let box_x = (r[0].as_f64().unwrap() + 6.0) as i64;
        display.xdotool(&["mousemove", &box_x.to_string(), &sy, "click", "1"]);
        let _ = sx;
        let [ax, ay] = text(centre(&layout, "light 1 position x"));
        display.xdotool(&["mousemove", &ax, &ay]);
        display.xdotool(&["mousedown", "1"]);
        for step in [10, 25, 40] {
            display.xdotool(&["mousemove", &(ax.parse::<i64>().unwrap() + step).to_string(), &ay]);
        }
        display.xdotool(&["mouseup", "1"]);
        // Back on the picture (the panel lets go of the keyboard), a screenshot, then Save.
        display.xdotool(&["mousemove", "50", "50", "click", "1", "key", "s"]);
        let [vx, vy] = text(centre(&layout, "save scene"));
        display.xdotool(&["mousemove", &vx, &vy, "click", "1"]);
        wait_for(&saved, 30);
        display.xdotool(&["mousemove", "50", "50", "click", "1", "key", "Escape"]);
        let output = viewer.wait_with_output().unwrap();
        let printed =
            String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "viewer failed: {printed}");
        let scene_text = std::fs::read_to_string(&saved).unwrap();
        let file: toml::Table = toml::from_str(&scene_text).unwrap();
        assert_eq!(file["output"]["srgb"].as_bool(), Some(true), "the checkbox was clicked: {scene_text}");
        let x = file["lights"][0]["position"][0].as_float().unwrap();
        assert!(x > -5.0, "the drag moved the light from x = −5: {x}");
        let rendered = dir.join(format!("{backend}-rendered.png"));
        let status = Command::new(env!("CARGO_BIN_EXE_render"))
            .arg(&saved)
            .args(["--backend", backend, "-o"])
            .arg(&rendered)
            .env("XDG_RUNTIME_DIR", &dir)
            .status()
            .unwrap();
        assert!(status.success());
        let (a, b) = (image::open(&shot).unwrap().to_rgb8(), image::open(&rendered).unwrap().to_rgb8());
        assert_eq!(a.dimensions(), b.dimensions());
        let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert_eq!(
            differing, 0,
            "{backend}: the saved scene renders another picture ({differing} pixels differ)"
        );
        assert_not_just_the_clear_color(&shot);
    }
    drop(display);
    std::fs::remove_dir_all(dir).ok();
}

/// Starts the viewer on `display` with `args` and `--report`, its output piped.
fn spawn_viewer(display: &Display, dir: &std::path::Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_viewer"))
        .args(args)
        .arg("--report")
        .envs(display.variables.clone())
        .env("XDG_RUNTIME_DIR", dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Gives the viewer's window the keyboard once it is mapped (tries for up to 30 s: a window
/// found before it is shown cannot take the focus yet).
fn focus(display: &Display) {
    for _ in 0..150 {
        let status = Command::new("/usr/bin/xdotool")
            .args(["search", "--sync", "--onlyvisible", "--name", "ilumina", "windowfocus", "--sync"])
            .envs(display.variables.clone())
            .stderr(std::process::Stdio::null())
            .status()
            .unwrap();
        if status.success() {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    panic!("the viewer's window never took the focus");
}

/// Waits for `viewer` (after an Escape) and returns what it printed.
fn finish(display: &Display, viewer: std::process::Child) -> String {
    display.xdotool(&["key", "Escape"]);
    let output = viewer.wait_with_output().unwrap();
    let text =
        String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "viewer failed: {text}");
    text
}

/// The camera's orbit the viewer printed at exit.
fn azimuth(printed: &str) -> f64 {
    let line =
        printed.lines().find(|l| l.starts_with("view azimuth=")).unwrap_or_else(|| panic!("{printed}"));
    line["view azimuth=".len()..].split_whitespace().next().unwrap().parse().unwrap()
}

/// A drag of 150 pixels in 0.3 s orbits as far at 5 frames a second (a forced 200 ms frame,
/// on the bunny) as at full speed: every motion event counts, whenever the frame comes. An idle
/// window uses no CPU. A click on the picture explains its pixel. On the default renderer
/// (the CPU one where the only adapter is CPU-emulated, as in CI).
#[test]
fn no_input_is_lost_an_idle_window_is_idle_and_a_click_explains_a_pixel() {
    let dir = std::env::temp_dir().join(format!("ilumina-viewer-input-rate-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let Some(display) = Display::start(&dir) else { return };
    let bunny = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/bench/bunny.toml");
    let mut orbits = Vec::new();
    for slow in ["0", "200"] {
        let viewer = spawn_viewer(&display, &dir, &[bunny, "--slow-frame", slow]);
        focus(&display);
        std::thread::sleep(std::time::Duration::from_millis(1500));
        // 150 pixels to the right in six steps of 50 ms, press to release within 0.3 s.
        let mut script = String::from("mousemove 200 300 mousedown 1");
        for step in 1..=6 {
            script += &format!(" mousemove {} 300 sleep 0.05", 200 + 25 * step);
        }
        script += " mouseup 1";
        display.xdotool(&script.split_whitespace().collect::<Vec<_>>());
        orbits.push(azimuth(&finish(&display, viewer)));
    }
    assert!((orbits[0] - -1.5).abs() < 1e-6, "full speed: the drag orbited {}", orbits[0]);
    assert!(
        (orbits[1] - orbits[0]).abs() < 1e-6,
        "at 5 fps the drag orbited {}, at full speed {}",
        orbits[1],
        orbits[0]
    );

    // Idle: no input, nothing moving, for 3 s after the window settles.
    let viewer = spawn_viewer(&display, &dir, &[]);
    focus(&display);
    std::thread::sleep(std::time::Duration::from_millis(2000));
    let ticks = |pid: u32| {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
        let fields: Vec<&str> = stat.rsplit_once(')').unwrap().1.split_whitespace().collect();
        fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap()
    };
    let (before, start) = (ticks(viewer.id()), std::time::Instant::now());
    std::thread::sleep(std::time::Duration::from_secs(3));
    let used = (ticks(viewer.id()) - before) as f64 / 100.0 / start.elapsed().as_secs_f64();
    assert!(used < 0.02, "an idle viewer used {:.1}% of a core", used * 100.0);
    // A click on the picture (the lesson's cube, at the window's centre left).
    display.xdotool(&["mousemove", "300", "320", "click", "1"]);
    let printed = finish(&display, viewer);
    assert!(printed.contains("pixel (300, 320): objects[0] (lesson-cube)"), "{printed}");
    assert!(printed.contains("light 0 (point): l = ("), "{printed}");
    assert!(
        printed.contains("frame_ms median=")
            && printed.contains(" picture=")
            && printed.contains(" present=")
    );
    drop(display);
    std::fs::remove_dir_all(dir).ok();
}
