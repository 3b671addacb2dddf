//! The `ilumina` command: its subcommands run the workspace's programs, and it writes shell
//! completions and man pages on request.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the command from a folder of its own, as an installed copy runs: what it reads must
/// come with the package.
fn ilumina(args: &[&str]) -> (i32, String, String) {
    let elsewhere = std::env::temp_dir();
    let output =
        Command::new(env!("CARGO_BIN_EXE_ilumina")).args(args).current_dir(elsewhere).output().unwrap();
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ilumina-command-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn help_lists_the_subcommands_with_examples() {
    let (code, out, _) = ilumina(&["--help"]);
    assert_eq!(code, 0);
    for word in ["render", "view", "tradeoff", "lesson", "completions", "man", "Examples:"] {
        assert!(out.contains(word), "{word}: {out}");
    }
    let (code, out, _) = ilumina(&["render", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("--write-scene") && out.contains("--shading"), "{out}");
    let (code, _, err) = ilumina(&["render", "--no-such-flag"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn render_and_lesson_write_their_images() {
    let dir = temp_dir("render");
    let png = dir.join("cube.png");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/ex_lighting.toml");
    let (code, _, err) =
        ilumina(&["render", scene.to_str().unwrap(), "-o", png.to_str().unwrap(), "--size", "48x36"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(image::image_dimensions(&png).unwrap(), (48, 36));
    let (code, out, err) = ilumina(&["lesson", "dice", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn completions_and_man_pages_are_written_on_request() {
    let (code, out, _) = ilumina(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(out.contains("_ilumina") && out.contains("render"), "{out}");
    let dir = temp_dir("man");
    let (code, _, err) = ilumina(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for page in ["ilumina.1", "ilumina-render.1", "ilumina-lesson-cubes.1"] {
        let text = std::fs::read_to_string(dir.join(page)).unwrap();
        assert!(text.contains(".TH"), "{page}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A reader that stops early (`ilumina completions bash | head -1`) closes the pipe: the
/// command stops quietly, without a panic.
#[test]
fn a_closed_pipe_is_not_a_panic() {
    for args in [&["completions", "bash"][..], &["man"][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ilumina"))
            .args(args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let output = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&output.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(output.status.code().is_some(), "{args:?}: killed by a signal");
    }
}
