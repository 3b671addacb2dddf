//! The lesson's examples against the lesson's own programs: `tests/lesson/grafica`'s
//! `ex_lighting.py` and `ex_lighting_texture2.py`, run unmodified on Mesa (llvmpipe) under
//! Xvfb, their keys pressed, their frames read back (`tests/lesson/capture.py`), and compared
//! cell by cell with what `ex_lighting` and `ex_lighting_texture2` draw with no options:
//! ≥ 99.5% of pixels within 2/255 in every cell (a diff image otherwise). Also the lesson's
//! other views our examples offer: without the axes (its left Ctrl, our `--no-axes`) and in
//! wireframe (its space key, our `--wireframe`).
//!
//! Needs python3 with glfw, PyOpenGL, numpy and pillow, and xvfb-run (`scripts/setup.sh`
//! installs them). Without them the tests say "skipped" loudly; with
//! `ILUMINA_REQUIRE_LESSON=1` (as CI sets) they fail instead.

use std::path::{Path, PathBuf};
use std::process::Command;

use ilumina::lesson::Style;
use ilumina_tests::{compare, root};
use scene::Choice;
use scene::{Scene, Shading};

/// The lesson's keys for the three models, in our order.
const MODEL_KEYS: [(&str, Shading); 3] =
    [("Q", Shading::Flat), ("W", Shading::Gouraud), ("E", Shading::Phong)];

/// The views: our name suffix, the keys that toggle them from the lesson's initial state
/// (axes shown, filled), and what they change in our scene.
const VIEWS: [(&str, &[&str]); 3] = [("", &[]), ("_no_axes", &["LEFT_CONTROL"]), ("_wireframe", &["SPACE"])];

fn apply_view(scene: &mut Scene, view: &str) {
    match view {
        "_no_axes" => scene.lines.clear(),
        "_wireframe" => scene.wireframe = true,
        _ => {}
    }
}

/// Whether the lesson's programs can run here; the reason if not.
fn lesson_can_run() -> Result<(), String> {
    let python = Command::new("python3").args(["-c", "import glfw, OpenGL.GL, numpy, PIL"]).output();
    match python {
        Ok(o) if o.status.success() => {}
        Ok(o) => {
            return Err(format!(
                "python3 lacks glfw/PyOpenGL/numpy/pillow: {}",
                String::from_utf8_lossy(&o.stderr)
            ))
        }
        Err(e) => return Err(format!("no python3: {e}")),
    }
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        return Err("no xvfb-run".into());
    }
    Ok(())
}

/// Runs a lesson program through `capture.py` with `plan`, into a fresh folder.
fn capture(program: &str, plan: &[(String, Vec<&str>)]) -> Option<PathBuf> {
    if let Err(reason) = lesson_can_run() {
        if std::env::var_os("ILUMINA_REQUIRE_LESSON").is_some() {
            panic!("the lesson's programs cannot run here ({reason}), and ILUMINA_REQUIRE_LESSON is set");
        }
        eprintln!("skipped: the lesson's programs cannot run here: {reason}");
        eprintln!("         (install them with `bash scripts/setup.sh`; CI sets ILUMINA_REQUIRE_LESSON=1)");
        return None;
    }
    let out = root().join("target/lesson-frames").join(Path::new(program).file_stem().unwrap());
    std::fs::remove_dir_all(&out).ok();
    std::fs::create_dir_all(&out).unwrap();
    let plan_file = out.join("plan.json");
    let json: Vec<String> = plan
        .iter()
        .map(|(name, keys)| {
            let keys: Vec<String> = keys.iter().map(|k| format!("\"{k}\"")).collect();
            format!("[\"{name}\", [{}]]", keys.join(", "))
        })
        .collect();
    std::fs::write(&plan_file, format!("[{}]", json.join(",\n"))).unwrap();
    let lesson = root().join("tests/lesson");
    let output = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24", "python3"])
        .arg(lesson.join("capture.py"))
        .arg(lesson.join("grafica/examples").join(program))
        .arg(&out)
        .arg(&plan_file)
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .output()
        .expect("xvfb-run");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "the lesson's {program} failed:\n{stderr}");
    println!(
        "{program}: {}",
        stderr.lines().find(|l| l.starts_with("GL_RENDERER")).unwrap_or("GL_RENDERER ?")
    );
    Some(out)
}

/// The plan for `cells` (name, the lesson's key that selects it), in every view and model:
/// keys from the lesson's initial state, each view toggled on before its cells and off after.
fn plan(cells: &[(&str, Option<&'static str>)]) -> Vec<(String, Vec<&'static str>)> {
    let mut plan = Vec::new();
    let mut toggle_off: Vec<&str> = Vec::new();
    for (suffix, toggles) in VIEWS {
        let mut before: Vec<&'static str> = std::mem::take(&mut toggle_off);
        before.extend_from_slice(toggles);
        toggle_off.extend_from_slice(toggles);
        for (cell, select) in cells {
            for (key, shading) in MODEL_KEYS {
                let mut keys = std::mem::take(&mut before);
                keys.extend(select.iter().copied());
                keys.push(key);
                plan.push((format!("{cell}_{}{suffix}", shading.name()), keys));
            }
        }
    }
    plan
}

/// Compares our render of every planned cell with the lesson's frame.
fn compare_cells(frames: &Path, ours: &[(&str, Scene)]) {
    let mut failures = Vec::new();
    let mut checked = 0;
    for (suffix, _) in VIEWS {
        for (cell, base) in ours {
            for (_, shading) in MODEL_KEYS {
                let name = format!("{cell}_{}{suffix}", shading.name());
                let mut scene = base.clone();
                scene.shading = shading;
                apply_view(&mut scene, suffix);
                let image = shading_cpu::render(&scene).unwrap().to_rgb8(scene.output.srgb);
                let lesson = image::open(frames.join(format!("{name}.png"))).unwrap().to_rgb8();
                match compare(&format!("lesson_{name}"), &image, &lesson, 2, 0.995) {
                    Ok(c) => println!("{name}: {:.3}% within 2/255, max {}", 100.0 * c.share(), c.max),
                    Err(message) => failures.push(message),
                }
                checked += 1;
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {checked} cells differ from the lesson:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn ex_lighting_draws_what_the_lessons_program_draws() {
    let keys = ["1", "2", "3", "4", "5"];
    let ours = ilumina::lesson_cubes::scenes(Style::Lesson).unwrap();
    let cells: Vec<(&str, Option<&str>)> =
        ours.iter().zip(keys).map(|((name, _), key)| (*name, Some(key))).collect();
    let Some(frames) = capture("ex_lighting.py", &plan(&cells)) else { return };
    compare_cells(&frames, &ours);
}

#[test]
fn ex_lighting_texture2_draws_what_the_lessons_program_draws() {
    let ours = vec![("dice", ilumina::lesson_dice::scene(Style::Lesson).unwrap())];
    let Some(frames) = capture("ex_lighting_texture2.py", &plan(&[("dice", None)])) else { return };
    compare_cells(&frames, &ours);
}

#[test]
fn the_plan_toggles_each_view_once() {
    let plan = plan(&[("dice", None)]);
    assert_eq!(plan.len(), 9);
    assert_eq!(plan[0], ("dice_flat".to_string(), vec!["Q"]));
    assert_eq!(plan[3], ("dice_flat_no_axes".to_string(), vec!["LEFT_CONTROL", "Q"]));
    assert_eq!(plan[4], ("dice_gouraud_no_axes".to_string(), vec!["W"]));
    assert_eq!(plan[6], ("dice_flat_wireframe".to_string(), vec!["LEFT_CONTROL", "SPACE", "Q"]));
}
