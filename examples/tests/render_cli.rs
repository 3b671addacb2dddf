//! The `render` command of SPEC §4: exit codes, output safety, flags, `--bench`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn render_binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_render"))
}

/// The repository root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ilumina-cli-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> (i32, String, String) {
    let output = Command::new(render_binary()).args(args).current_dir(root()).output().unwrap();
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn scene_path() -> String {
    root().join("examples/scenes/ex_lighting.toml").to_string_lossy().into_owned()
}

#[test]
fn renders_png_and_exr_with_flags() {
    let dir = temp_dir("ok");
    let png = dir.join("cube.png");
    let (code, _, err) =
        run(&[&scene_path(), "-o", png.to_str().unwrap(), "--size", "64x48", "--shading", "gouraud"]);
    assert_eq!(code, 0, "{err}");
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (64, 48));
    let exr = dir.join("cube.exr");
    let (code, _, err) =
        run(&[&scene_path(), "-o", exr.to_str().unwrap(), "--size", "32x32", "--samples", "4"]);
    assert_eq!(code, 0, "{err}");
    let floats = image::open(&exr).unwrap().to_rgb32f();
    // Unclamped: the highlight of the lesson's cube exceeds 1.
    assert!(floats.pixels().any(|p| p[0] > 1.0), "EXR should keep values above 1");
    // No temporary file is left beside the output.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bench_prints_one_line_of_frame_times() {
    let (code, out, err) = run(&[&scene_path(), "--bench", "3", "--size", "64x64"]);
    assert_eq!(code, 0, "{err}");
    let line = out.trim();
    assert!(line.starts_with("frame_ms median="), "{line}");
    let numbers: Vec<f64> =
        line.split_whitespace().skip(1).map(|kv| kv.split_once('=').unwrap().1.parse().unwrap()).collect();
    assert_eq!(numbers.len(), 3);
    assert!(numbers[1] <= numbers[0] && numbers[0] <= numbers[2], "{line}");
}

#[test]
fn bench_stages_prints_each_stage_per_triangle_and_pixel() {
    let (code, out, err) = run(&[&scene_path(), "--bench", "3", "--stages", "--size", "64x64"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("frame_ms median="), "{out}");
    let counts = lines[1].strip_prefix("triangles set up: ").expect(&out);
    let triangles: f64 = counts.split_whitespace().next().unwrap().parse().unwrap();
    assert!(counts.contains("shaded per pixel"), "{out}");
    assert!(triangles > 0.0, "{out}");
    for stage in ["setup", "buffers", "shading", "lines"] {
        let line = lines.iter().find(|l| l.trim_start().starts_with(stage)).expect(stage);
        assert!(
            line.contains(" ms, ") && line.contains("ns/triangle") && line.contains("ns/pixel"),
            "{line}"
        );
    }
    // --stages needs --bench: a usage error otherwise.
    let (code, _, err) = run(&[&scene_path(), "--stages"]);
    assert_eq!(code, 2, "--stages without --bench: {err}");
}

#[test]
fn bad_input_exits_2_and_keeps_the_old_output() {
    let dir = temp_dir("bad");
    let out = dir.join("keep.png");
    std::fs::write(&out, b"precious").unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[[lights]]\ntype = \"point\"\nposition = [0.0, 0.0, 1.0]\nattenuation = [-1.0, 0.0, 0.0]\n",
    )
    .unwrap();
    let (code, _, err) = run(&[bad.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad.toml") && err.contains("lights[0].attenuation"), "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    // A missing scene, an unknown flag value, a bad size: all bad input.
    assert_eq!(run(&["/no/such.toml", "-o", out.to_str().unwrap()]).0, 2);
    assert_eq!(run(&[&scene_path(), "-o", out.to_str().unwrap(), "--shading", "smooth"]).0, 2);
    let (code, _, err) = run(&[&scene_path(), "-o", out.to_str().unwrap(), "--size", "100000x100000"]);
    assert_eq!(code, 2);
    assert!(err.contains("100000x100000") && err.contains("MiB of memory"), "{err}");
    assert_eq!(run(&[&scene_path(), "-o", dir.join("x.jpg").to_str().unwrap()]).0, 2);
    assert_eq!(std::fs::read(&out).unwrap(), b"precious");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_output_is_never_an_input() {
    let dir = temp_dir("input");
    let scene = dir.join("scene.toml");
    std::fs::copy(root().join("examples/scenes/ex_lighting.toml"), &scene).unwrap();
    let before = std::fs::read(&scene).unwrap();
    let (code, _, err) = run(&[scene.to_str().unwrap(), "-o", scene.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read(&scene).unwrap(), before);
    // Nor a texture the scene reads.
    let texture = dir.join("dice.png");
    image::RgbImage::from_pixel(4, 4, image::Rgb([200, 10, 10])).save(&texture).unwrap();
    std::fs::write(&scene, "[[objects]]\nmesh = \"dice\"\ntexture = \"dice.png\"\n").unwrap();
    let (code, _, err) = run(&[scene.to_str().unwrap(), "-o", texture.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(image::open(&texture).unwrap().to_rgb8().get_pixel(0, 0)[0], 200);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn output_is_required_without_bench() {
    let (code, _, err) = run(&[&scene_path()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("-o"), "{err}");
}

#[test]
fn gpu_backend_without_an_adapter_exits_1_with_the_cpu_hint() {
    let dir = temp_dir("noadapter");
    let out = dir.join("out.png");
    std::fs::write(&out, b"old").unwrap();
    let output = Command::new(render_binary())
        .args([&scene_path(), "-o", out.to_str().unwrap(), "--backend", "gpu"])
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{err}");
    assert!(err.contains("no GPU adapter found") && err.contains("--backend cpu"), "{err}");
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn ex_lighting_writes_the_sheet_and_every_cell_on_the_gpu_too() {
    if std::env::var_os("ILUMINA_REQUIRE_GPU").is_none()
        && Command::new(render_binary())
            .args([&scene_path(), "--backend", "gpu", "--bench", "1", "--size", "8x8"])
            .output()
            .map(|o| !o.status.success())
            .unwrap_or(true)
    {
        eprintln!("\n*** skipped: no adapter ***\n");
        return;
    }
    let dir = temp_dir("exgpu");
    let output = Command::new(env!("CARGO_BIN_EXE_ex_lighting"))
        .args(["--out", dir.to_str().unwrap(), "--backend", "gpu", "--cell", "48"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8_lossy(&output.stdout);
    for shape in ["red", "green", "blue", "yellow", "rainbow"] {
        for model in ["flat", "gouraud", "phong"] {
            let path = dir.join(format!("{shape}_{model}.png"));
            assert!(
                path.exists() && stdout.contains(&path.display().to_string()),
                "{} missing",
                path.display()
            );
        }
    }
    assert!(image::open(dir.join("ex_lighting.png")).unwrap().width() > 3 * 48);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn the_cpu_renderer_allocates_nothing_per_frame_after_the_first() {
    for scene in ["examples/scenes/ex_lighting_texture2.toml", "tests/scenes/files_all_lights.toml"] {
        let output = Command::new(env!("CARGO_BIN_EXE_frame_memory"))
            .args([root().join(scene).to_str().unwrap(), "--size", "96x64", "--frames", "9"])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        assert!(text.starts_with("allocations_per_frame=0 "), "{scene}: {text}");
    }
}

#[test]
fn precision_f64_renders_within_one_level_of_f32_and_is_cpu_only() {
    let dir = temp_dir("precision");
    let (f32_png, f64_png) = (dir.join("f32.png"), dir.join("f64.png"));
    for (path, precision) in [(&f32_png, "f32"), (&f64_png, "f64")] {
        let (code, _, err) =
            run(&[&scene_path(), "-o", path.to_str().unwrap(), "--size", "64x48", "--precision", precision]);
        assert_eq!(code, 0, "{err}");
    }
    let (a, b) = (image::open(&f32_png).unwrap().to_rgb8(), image::open(&f64_png).unwrap().to_rgb8());
    let worst = a.as_raw().iter().zip(b.as_raw()).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
    assert!(worst <= 1, "f32 and f64 differ by {worst} levels");
    let (code, _, err) = run(&[&scene_path(), "--bench", "1", "--precision", "f64", "--backend", "gpu"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--precision f64"), "{err}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_model_file_renders_framed_and_its_scene_renders_the_same_picture() {
    let dir = temp_dir("model");
    let models = [
        "tests/assets/oracle/sphere.obj",
        "tests/assets/gltf/BoxTextured/BoxTextured.glb",
        // Its own KHR_lights_punctual lights, not the default rig.
        "tests/assets/gltf/lights/easy-gltf_cube_lights.glb",
    ];
    for (i, model) in models.iter().enumerate() {
        let (png, written, again) =
            (dir.join(format!("{i}.png")), dir.join(format!("{i}.toml")), dir.join(format!("{i}-again.png")));
        let (png, written, again) =
            (png.to_str().unwrap(), written.to_str().unwrap(), again.to_str().unwrap());
        let flags = ["--size", "96x72", "--shading", "adaptive"];
        let (code, _, err) = run(&[&[*model, "-o", png, "--write-scene", written][..], &flags].concat());
        assert_eq!(code, 0, "{model}: {err}");
        assert!(!err.contains("error"), "{model}: {err}");
        let image = image::open(png).unwrap().to_rgb8();
        // Framed: the model covers a good part of the picture and touches no border.
        let background = image::Rgb([217u8, 217, 217]);
        let covered = image.pixels().filter(|p| **p != background).count();
        assert!(covered > 96 * 72 / 20, "{model}: {covered} pixels");
        let border =
            (0..96).all(|x| image.get_pixel(x, 0) == &background && image.get_pixel(x, 71) == &background);
        assert!(border, "{model}: the model touches the top or bottom edge");
        let text = std::fs::read_to_string(written).unwrap();
        assert!(text.contains("shading = \"adaptive\""), "{text}");
        assert_eq!(text.contains("type = \"directional\""), i < 2, "{model}: {text}");
        let (code, _, err) = run(&[written, "-o", again]);
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            std::fs::read(png).unwrap(),
            std::fs::read(again).unwrap(),
            "{model}: not the same picture"
        );
    }
    // --write-scene with a scene file, or onto the model, is bad input; nothing is written.
    let (code, _, err) =
        run(&[&scene_path(), "-o", dir.join("x.png").to_str().unwrap(), "--write-scene", "y.toml"]);
    assert_eq!(code, 2, "{err}");
    let model = dir.join("copy.obj");
    std::fs::copy(root().join(models[0]), &model).unwrap();
    let (code, _, err) =
        run(&[model.to_str().unwrap(), "--bench", "1", "--write-scene", model.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read(&model).unwrap(), std::fs::read(root().join(models[0])).unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--viewer` overrides the scene's `viewer` (and names the choices when misspelt); a model
/// file's scene written by `--write-scene` keeps it, and the model's emission and two-sidedness
/// come from the file itself.
#[test]
fn viewer_flag_and_the_fixed_function_model_files() {
    let dir = temp_dir("viewer");
    let scene = root().join("tests/scenes/fixed_infinite.toml");
    let scene = scene.to_str().unwrap();
    let (infinite, local) = (dir.join("infinite.png"), dir.join("local.png"));
    let (code, _, err) = run(&[scene, "-o", infinite.to_str().unwrap(), "--size", "64x48"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&[scene, "-o", local.to_str().unwrap(), "--size", "64x48", "--viewer", "local"]);
    assert_eq!(code, 0, "{err}");
    assert_ne!(std::fs::read(&infinite).unwrap(), std::fs::read(&local).unwrap());
    let (code, _, err) = run(&[scene, "-o", local.to_str().unwrap(), "--viewer", "far"]);
    assert_eq!(code, 2);
    assert!(err.contains("local") && err.contains("infinite"), "{err}");
    let lamp = root().join("tests/assets/obj/emissive_cube/lamp.obj");
    let written = dir.join("lamp.toml");
    let png = dir.join("lamp.png");
    let args =
        [lamp.to_str().unwrap(), "-o", png.to_str().unwrap(), "--size", "64x48", "--viewer", "infinite"];
    let (code, _, err) = run(&[&args[..], &["--write-scene", written.to_str().unwrap()]].concat());
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&written).unwrap();
    assert!(text.contains("viewer = \"infinite\""), "{text}");
    let loaded = scene::load_scene(&written).unwrap();
    assert_eq!(loaded.objects[0].parts[0].material.emission, glam::Vec3::new(0.8, 0.6, 0.2));
    assert!(loaded.objects[0].parts[0].emission_texture.is_some());
    std::fs::remove_dir_all(&dir).ok();
}

/// `render SCENE --probe X,Y` explains a pixel of the lesson's cube: the terms, the sum, the
/// value drawn; a pixel outside the image is bad input; the background says so.
#[test]
fn probe_explains_a_pixel() {
    let (code, out, err) = run(&[&scene_path(), "--probe", "300,200"]);
    assert_eq!(code, 0, "{err}");
    for expected in [
        "pixel (300, 200): objects[0] (lesson-cube)",
        "light 0 (point): l = (",
        "n·l = ",
        "f_att = ",
        "S = ",
        "I per pixel (Phong)",
        "drawn: [255, 0, 0]/255",
    ] {
        assert!(out.contains(expected), "{expected:?} missing from:\n{out}");
    }
    let (code, out, err) = run(&[&scene_path(), "--probe", "2,2", "--shading", "gouraud"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("the background"), "{out}");
    let (code, _, err) = run(&[&scene_path(), "--probe", "600,10"]);
    assert_eq!(code, 2);
    assert!(err.contains("outside the 600x600 image"), "{err}");
    let (code, _, err) = run(&[&scene_path(), "--probe", "3"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn model_ratio_times_each_model_against_the_first_frame_by_frame() {
    let scene = root().join("examples/scenes/bench/adaptive_spot.toml");
    let model_ratio = |arguments: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_model_ratio")).arg(&scene).args(arguments).output().unwrap()
    };
    let output = model_ratio(&["--frames", "3", "gouraud", "adaptive"]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(
        lines[0].starts_with("gouraud: median=")
            && lines[0].contains(" ratio_to_gouraud=1.000 quick_ratio=1.000 quick_rounds="),
        "{text}"
    );
    let field = |line: &str, name: &str| -> f64 {
        let at = line.find(&format!(" {name}=")).unwrap_or_else(|| panic!("{name}: {text}"));
        line[at + name.len() + 2..].split(' ').next().unwrap().parse().unwrap()
    };
    for name in ["ratio_to_gouraud", "quick_ratio"] {
        let ratio = field(lines[1], name);
        assert!(ratio > 0.0 && ratio.is_finite(), "{name}: {text}");
    }
    // At least the fastest round is quick, and at most every round.
    let quick = field(lines[1], "quick_rounds");
    assert!((1.0..=3.0).contains(&quick), "{text}");
    // Blocks of frames, each round printed: a line a round, then the two lines; a block of
    // 0 is refused.
    let output = model_ratio(&["--frames", "2", "--block", "3", "--each-round", "gouraud", "adaptive"]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    for (k, line) in lines[..2].iter().enumerate() {
        let fields: Vec<&str> = line.split(' ').collect();
        assert_eq!(fields[0], format!("round={}", k + 1), "{text}");
        assert!(fields[1].starts_with("gouraud=") && fields[2].starts_with("adaptive="), "{text}");
        let time: f64 = fields[2].strip_prefix("adaptive=").unwrap().parse().unwrap();
        assert!(time > 0.0 && time.is_finite(), "{text}");
    }
    assert!(lines[2].starts_with("gouraud: median=") && lines[3].starts_with("adaptive: median="), "{text}");
    let output = model_ratio(&["--block", "0", "gouraud"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("--block"));
    // A model it does not know is refused, naming it.
    let output = model_ratio(&["gouraud", "toon"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("toon"));
}
