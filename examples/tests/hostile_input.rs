//! Hostile input against `render`, one test per class of attack (issue #13; the README's bad
//! input table names each): every case is refused or handled with a clear message and the
//! exit status of SPEC §4, never a panic (no `panicked at` on standard error) or a hang,
//! reads nothing outside the model's folder, stays within the memory budget plus 300 MB
//! (peak RSS, measured with `wait4`), and leaves every input and a previous output as they
//! were.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How `render` ended.
#[derive(Debug)]
struct Outcome {
    code: i32,
    stderr: String,
    /// Peak resident memory, KiB.
    peak_kib: u64,
    seconds: f64,
}

/// A fresh folder for one case.
fn folder(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("hostile").join(name);
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `render` with `arguments` in `dir` (killed after 60 s: a hang fails the test), and
/// measures its peak memory.
fn render(dir: &Path, arguments: &[&str]) -> Outcome {
    render_with(dir, arguments, |command| command)
}

fn render_with(dir: &Path, arguments: &[&str], adjust: impl FnOnce(&mut Command) -> &mut Command) -> Outcome {
    let mut command = Command::new(env!("CARGO_BIN_EXE_render"));
    command.args(arguments).current_dir(dir).stdout(Stdio::null()).stderr(Stdio::piped());
    adjust(&mut command);
    let start = Instant::now();
    let mut child = command.spawn().expect("render runs");
    let pid = child.id() as i32;
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        stderr.read_to_string(&mut text).ok();
        text
    });
    let (watch, done) = std::sync::mpsc::channel::<()>();
    let watchdog = std::thread::spawn(move || {
        if done.recv_timeout(Duration::from_secs(60)).is_err() {
            // SAFETY: sends a signal to a child process id; no memory is touched.
            #[allow(unsafe_code)]
            unsafe {
                libc::kill(pid, libc::SIGKILL);
            }
        }
    });
    let (mut status, mut usage) = (0i32, std::mem::MaybeUninit::<libc::rusage>::zeroed());
    // SAFETY: `status` and `usage` are valid for writes; `pid` is our child, not yet waited.
    #[allow(unsafe_code)]
    let usage = unsafe {
        libc::wait4(pid, &mut status, 0, usage.as_mut_ptr());
        usage.assume_init()
    };
    watch.send(()).ok();
    watchdog.join().ok();
    let stderr = reader.join().unwrap();
    let code = if libc::WIFEXITED(status) { libc::WEXITSTATUS(status) } else { 128 + libc::WTERMSIG(status) };
    std::mem::forget(child);
    Outcome { code, stderr, peak_kib: usage.ru_maxrss as u64, seconds: start.elapsed().as_secs_f64() }
}

/// The checks every case shares: its exit status, a message containing `expected`, no
/// panic text, and peak memory within `budget_mib` + 300 MB.
fn expect(outcome: &Outcome, code: i32, expected: &str, budget_mib: u64) {
    let Outcome { code: got, stderr, peak_kib, seconds } = outcome;
    println!("exit {got}, {:.0} MiB peak, {seconds:.2} s: {}", *peak_kib as f64 / 1024.0, stderr.trim());
    assert_eq!(*got, code, "exit status; stderr: {stderr}");
    assert!(stderr.contains(expected), "`{expected}` not in: {stderr}");
    assert!(!stderr.contains("panicked at"), "a panic reached the user: {stderr}");
    assert!(*peak_kib < (budget_mib + 300) * 1024, "peak {peak_kib} KiB over {budget_mib} MiB + 300 MB");
}

/// A scene of one object `mesh`, lit.
fn scene_with(dir: &Path, mesh: &str, extra: &str) -> PathBuf {
    let path = dir.join("scene.toml");
    let text = format!("[output]\nwidth = 64\nheight = 64\n[[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 4.0]\n[[objects]]\nmesh = \"{mesh}\"\n{extra}");
    std::fs::write(&path, text).unwrap();
    path
}

/// A PNG with the given header and raw (filtered) data, CRCs correct.
fn png(width: u32, height: u32, color_type: u8, data: &[u8]) -> Vec<u8> {
    fn crc(bytes: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xedb8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }
    let chunk = |kind: &[u8], body: &[u8]| {
        let mut out = (body.len() as u32).to_be_bytes().to_vec();
        let mut typed = kind.to_vec();
        typed.extend_from_slice(body);
        out.extend_from_slice(&typed);
        out.extend_from_slice(&crc(&typed).to_be_bytes());
        out
    };
    let mut header = width.to_be_bytes().to_vec();
    header.extend_from_slice(&height.to_be_bytes());
    header.extend_from_slice(&[8, color_type, 0, 0, 0]);
    // Stored (uncompressed) deflate blocks: no compressor needed.
    let mut zlib = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = data.chunks(65_535).collect();
    for (i, block) in blocks.iter().enumerate() {
        zlib.push((i + 1 == blocks.len()) as u8);
        zlib.extend_from_slice(&(block.len() as u16).to_le_bytes());
        zlib.extend_from_slice(&(!(block.len() as u16)).to_le_bytes());
        zlib.extend_from_slice(block);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in data {
        a = (a + x as u32) % 65_521;
        b = (b + a) % 65_521;
    }
    zlib.extend_from_slice(&((b << 16) | a).to_be_bytes());
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    out.extend(chunk(b"IHDR", &header));
    out.extend(chunk(b"IDAT", &zlib));
    out.extend(chunk(b"IEND", &[]));
    out
}

/// A glTF of one triangle, its buffer given by `uri` (a base64 `data:` URI by default), with
/// `edit` applied to its JSON.
fn gltf(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let triangle: Vec<u8> =
        [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect();
    let base64: String = {
        const TABLE: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        triangle
            .chunks(3)
            .flat_map(|c| {
                let n = (c[0] as u32) << 16
                    | (*c.get(1).unwrap_or(&0) as u32) << 8
                    | *c.get(2).unwrap_or(&0) as u32;
                let chars = [18, 12, 6, 0].map(|s| TABLE[(n >> s & 63) as usize] as char);
                chars.into_iter().take(c.len() + 1).chain(std::iter::repeat_n('=', 3 - c.len()))
            })
            .collect()
    };
    let mut value = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": 36, "uri": format!("data:application/octet-stream;base64,{base64}")}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    edit(&mut value);
    value.to_string()
}

#[test]
fn a_decompression_bomb_texture_is_refused_before_decoding() {
    let dir = folder("bomb");
    // 22000×22000 greyscale declared, a few rows of data: the decoder would allocate 484 MB.
    std::fs::write(dir.join("bomb.png"), png(22_000, 22_000, 0, &vec![0u8; 22_001 * 4])).unwrap();
    // As the scene's own texture: bad input.
    scene_with(&dir, "cube", "texture = \"bomb.png\"\n");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "50"]);
    expect(&outcome, 2, "a 22000×22000 texture needs about", 50);
    // As an OBJ's map_Kd: a warning, the object renders untextured.
    std::fs::write(dir.join("cube.mtl"), "newmtl m\nKd 1 1 1\nmap_Kd bomb.png\n").unwrap();
    std::fs::write(
        dir.join("tri.obj"),
        "mtllib cube.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n",
    )
    .unwrap();
    scene_with(&dir, "tri.obj", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "50"]);
    expect(&outcome, 0, "rendering untextured", 50);
    // And as a glTF's base color image (embedded in a buffer view): a warning too.
    let bomb = std::fs::read(dir.join("bomb.png")).unwrap();
    std::fs::write(dir.join("image.bin"), &bomb).unwrap();
    let text = gltf(|g| {
        g["buffers"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"byteLength": bomb.len(), "uri": "image.bin"}));
        g["bufferViews"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"buffer": 1, "byteLength": bomb.len()}));
        g["images"] = serde_json::json!([{"bufferView": 1, "mimeType": "image/png"}]);
        g["textures"] = serde_json::json!([{"source": 0}]);
        g["materials"] = serde_json::json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
        g["meshes"][0]["primitives"][0]["material"] = serde_json::json!(0);
    });
    std::fs::write(dir.join("model.gltf"), text).unwrap();
    scene_with(&dir, "model.gltf", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "50"]);
    expect(&outcome, 0, "images[0]", 50);
}

#[test]
fn a_sparse_accessor_bomb_is_refused_before_it_is_read() {
    let dir = folder("sparse");
    let text = gltf(|g| {
        g["bufferViews"].as_array_mut().unwrap().push(serde_json::json!({"buffer": 0, "byteLength": 4}));
        g["accessors"][0] = serde_json::json!({
            "componentType": 5126, "count": 1_000_000_000u64, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0],
            "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5125}, "values": {"bufferView": 0}}
        });
    });
    std::fs::write(dir.join("model.gltf"), text).unwrap();
    scene_with(&dir, "model.gltf", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "50"]);
    expect(&outcome, 2, "reading accessors[0] (POSITION) needs about", 50);
}

#[test]
fn nodes_that_share_children_are_refused_at_once() {
    let dir = folder("dag");
    // Node i's children are [i+1, i+1], 40 levels: 2^40 paths to the last node.
    let text = gltf(|g| {
        let mut nodes: Vec<serde_json::Value> =
            (0..40).map(|i| serde_json::json!({"children": [i + 1, i + 1]})).collect();
        nodes.push(serde_json::json!({"mesh": 0}));
        g["nodes"] = serde_json::Value::Array(nodes);
    });
    std::fs::write(dir.join("model.gltf"), text).unwrap();
    scene_with(&dir, "model.gltf", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png"]);
    expect(&outcome, 2, "is reached twice", 2048);
    assert!(outcome.seconds < 10.0);
}

#[test]
fn special_files_are_refused_without_blocking() {
    let dir = folder("special");
    let fifo = |name: &str| {
        let status = Command::new("mkfifo").arg(dir.join(name)).status().unwrap();
        assert!(status.success());
    };
    // A FIFO as the scene, as a mesh, as a texture: refused at once, never a blocked read.
    fifo("scene_fifo.toml");
    expect(&render(&dir, &["scene_fifo.toml", "-o", "out.png"]), 2, "is a FIFO", 2048);
    fifo("pipe.obj");
    scene_with(&dir, "pipe.obj", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "is a FIFO", 2048);
    fifo("pipe.png");
    scene_with(&dir, "cube", "texture = \"pipe.png\"\n");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "is a FIFO", 2048);
    // /dev/zero, directly or through a link, as the scene, a mesh, a texture: refused, not
    // read until memory runs out.
    expect(&render(&dir, &["/dev/zero", "-o", "out.png"]), 2, "is a character device", 2048);
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
    scene_with(&dir, "zero.obj", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "is a character device", 2048);
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.png")).unwrap();
    scene_with(&dir, "cube", "texture = \"zero.png\"\n");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "is a character device", 2048);
    // Inside a model, a link to /dev/zero (an mtllib, a glTF buffer) leaves its folder.
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.mtl")).unwrap();
    std::fs::write(dir.join("lib.obj"), "mtllib zero.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    scene_with(&dir, "lib.obj", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "symbolic link", 2048);
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.bin")).unwrap();
    std::fs::write(dir.join("zero.gltf"), gltf(|g| g["buffers"][0]["uri"] = "zero.bin".into())).unwrap();
    scene_with(&dir, "zero.gltf", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "symbolic link", 2048);
}

#[test]
fn nothing_outside_the_models_folder_is_read() {
    let dir = folder("outside");
    for uri in ["../../../../etc/passwd", "/etc/passwd", "file:///etc/passwd"] {
        std::fs::write(dir.join("model.gltf"), gltf(|g| g["buffers"][0]["uri"] = uri.into())).unwrap();
        scene_with(&dir, "model.gltf", "");
        let outcome = render(&dir, &["scene.toml", "-o", "out.png"]);
        expect(&outcome, 2, &format!("uri `{uri}`"), 2048);
        // No word of the other file: not its size, not its contents.
        assert!(!outcome.stderr.contains("root:") && !outcome.stderr.contains("bytes"), "{}", outcome.stderr);
    }
    std::fs::write(
        dir.join("lib.obj"),
        "mtllib ../../../../etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    scene_with(&dir, "lib.obj", "");
    expect(
        &render(&dir, &["scene.toml", "-o", "out.png"]),
        2,
        "lib.obj:1: mtllib `../../../../etc/passwd` leaves the model's folder",
        2048,
    );
    // A texture outside: a warning naming it, rendered untextured.
    std::fs::write(dir.join("m.mtl"), "newmtl m\nmap_Kd /etc/passwd\n").unwrap();
    std::fs::write(dir.join("tex.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n")
        .unwrap();
    scene_with(&dir, "tex.obj", "");
    expect(
        &render(&dir, &["scene.toml", "-o", "out.png"]),
        0,
        "texture `/etc/passwd` is an absolute path",
        2048,
    );
    // Percent-encoded bytes that are not UTF-8 are an error naming the buffer.
    std::fs::write(dir.join("model.gltf"), gltf(|g| g["buffers"][0]["uri"] = "%FF%FE".into())).unwrap();
    scene_with(&dir, "model.gltf", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "buffers[0]: uri is not valid UTF-8", 2048);
}

#[test]
fn budgets_are_counted_before_allocating() {
    let dir = folder("budget");
    // A 60 MB OBJ fan (one face of 5 million corners): refused before tobj parses it.
    let mut fan = String::from("v 0 0 0\nv 1 0 0\n");
    let n = 5_000_000;
    for k in 0..n {
        fan.push_str(&format!("v {} 1 0\n", k % 100));
    }
    fan.push('f');
    for k in 0..n + 2 {
        fan.push_str(&format!(" {}", k + 1));
    }
    fan.push('\n');
    std::fs::write(dir.join("fan.obj"), &fan).unwrap();
    drop(fan);
    scene_with(&dir, "fan.obj", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "512"]);
    expect(&outcome, 2, "to load and render, over the", 512);
    // A 492 KB PNG declaring 5000×5000 under a 50 MiB budget.
    std::fs::write(dir.join("big.png"), png(5_000, 5_000, 2, &vec![0u8; 500_000])).unwrap();
    scene_with(&dir, "cube", "texture = \"big.png\"\n");
    expect(
        &render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "50"]),
        2,
        "a 5000×5000 texture needs about",
        50,
    );
    // A 20 MB scene file is refused by its parsing cost under 100 MiB, not parsed first.
    let mut lights = String::new();
    while lights.len() < 20_000_000 {
        lights.push_str("[[lights]]\ntype = \"point\"\nposition = [1.0, 2.0, 3.0]\n");
    }
    std::fs::write(dir.join("lights.toml"), &lights).unwrap();
    expect(
        &render(&dir, &["lights.toml", "-o", "out.png", "--memory-budget", "100"]),
        2,
        "parsing the scene file needs about",
        100,
    );
    // A budget too large for bytes does not wrap to zero.
    scene_with(&dir, "cube", "");
    expect(&render(&dir, &["scene.toml", "-o", "out.png", "--memory-budget", "17592186044416"]), 0, "", 2048);
}

#[test]
fn outputs_never_overwrite_inputs_and_failures_keep_the_old_output() {
    let dir = folder("outputs");
    // A glTF's own texture (its image file) and an OBJ's MTL are inputs: refused, untouched.
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/assets");
    for file in ["BoxTextured.gltf", "BoxTextured0.bin", "CesiumLogoFlat.png"] {
        std::fs::copy(assets.join("gltf/BoxTextured").join(file), dir.join(file)).unwrap();
    }
    let before = std::fs::read(dir.join("CesiumLogoFlat.png")).unwrap();
    scene_with(&dir, "BoxTextured.gltf", "");
    expect(&render(&dir, &["scene.toml", "-o", "CesiumLogoFlat.png"]), 2, "an input of the render", 2048);
    assert_eq!(std::fs::read(dir.join("CesiumLogoFlat.png")).unwrap(), before);
    // The same file through a hard link is the same file.
    std::fs::hard_link(dir.join("CesiumLogoFlat.png"), dir.join("link.png")).unwrap();
    expect(&render(&dir, &["scene.toml", "-o", "link.png"]), 2, "an input of the render", 2048);
    for file in ["cube.obj", "cube.mtl", "wood.jpeg"] {
        std::fs::copy(assets.join("obj/textured_cube").join(file), dir.join(file)).unwrap();
    }
    scene_with(&dir, "cube.obj", "");
    let mtl = std::fs::read(dir.join("cube.mtl")).unwrap();
    // An MTL named like an image (so only identity can refuse it).
    std::fs::rename(dir.join("cube.mtl"), dir.join("lib.png")).unwrap();
    std::fs::write(
        dir.join("cube.obj"),
        std::fs::read_to_string(dir.join("cube.obj")).unwrap().replace("cube.mtl", "lib.png"),
    )
    .unwrap();
    expect(&render(&dir, &["scene.toml", "-o", "lib.png"]), 2, "an input of the render", 2048);
    assert_eq!(std::fs::read(dir.join("lib.png")).unwrap(), mtl);
    // A full disk (a file-size limit stands in for it): exit 1, the previous output intact, no
    // temporary file left.
    scene_with(&dir, "cube", "");
    std::fs::write(dir.join("out.png"), b"previous").unwrap();
    let outcome = render_with(&dir, &["scene.toml", "-o", "out.png", "--size", "512x512"], |c| {
        c.arg0_file_size_limit()
    });
    expect(&outcome, 1, "cannot write", 2048);
    assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), b"previous");
    assert_no_temporary_files(&dir);
}

#[test]
fn an_interrupted_write_leaves_no_temporary_file() {
    let dir = folder("interrupt");
    scene_with(&dir, "cube", "");
    // A large EXR takes long enough to write that the signal arrives during it.
    let mut child = Command::new(env!("CARGO_BIN_EXE_render"))
        .args(["scene.toml", "-o", "big.exr", "--size", "6000x6000"])
        .current_dir(&dir)
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let mut interrupted = false;
    while start.elapsed() < Duration::from_secs(60) {
        let temporary = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"));
        if temporary {
            // SAFETY: sends SIGINT to our child; no memory is touched.
            #[allow(unsafe_code)]
            unsafe {
                libc::kill(child.id() as i32, libc::SIGINT);
            }
            interrupted = true;
            break;
        }
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let status = child.wait().unwrap();
    assert!(interrupted, "the write ended before a temporary file was seen");
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert_no_temporary_files(&dir);
    assert!(!dir.join("big.exr").exists());
}

/// Whether `render --backend gpu` finds an adapter (asked of the program, which keeps the
/// drivers quiet, rather than of this test process).
fn gpu_available(dir: &Path) -> bool {
    let probe = dir.join("probe");
    std::fs::create_dir_all(&probe).unwrap();
    scene_with(&probe, "cube", "");
    render(&probe, &["scene.toml", "-o", "probe.png", "--backend", "gpu"]).code == 0
}

fn assert_no_temporary_files(dir: &Path) {
    let left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// A file-size limit for the child (RLIMIT_FSIZE, 1 KiB): writes beyond it fail as on a
/// full disk (SIGXFSZ ignored, so the write returns an error instead of killing it).
trait FileSizeLimit {
    fn arg0_file_size_limit(&mut self) -> &mut Self;
}

impl FileSizeLimit for Command {
    fn arg0_file_size_limit(&mut self) -> &mut Self {
        use std::os::unix::process::CommandExt;
        // SAFETY: runs in the child between fork and exec; setrlimit and signal are
        // async-signal-safe.
        #[allow(unsafe_code)]
        unsafe {
            self.pre_exec(|| {
                let limit = libc::rlimit { rlim_cur: 1 << 10, rlim_max: 1 << 10 };
                libc::setrlimit(libc::RLIMIT_FSIZE, &limit);
                libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
                Ok(())
            })
        }
    }
}

#[test]
fn finite_input_gives_finite_output_on_both_backends() {
    let dir = folder("finite");
    let mut text = String::from("[output]\nwidth = 48\nheight = 48\n[[objects]]\nmesh = \"sphere\"\ncolor = [3e38, 3e38, 3e38]\n[objects.material]\nambient = [3e38, 3e38, 3e38]\ndiffuse = [3e38, 3e38, 3e38]\nspecular = [3e38, 3e38, 3e38]\n");
    for x in [-2.0, 0.0, 2.0, 4.0] {
        text.push_str(&format!("[[lights]]\ntype = \"point\"\nposition = [{x}, 1.0, 4.0]\nambient = [3e38, 3e38, 3e38]\ndiffuse = [3e38, 3e38, 3e38]\nspecular = [3e38, 3e38, 3e38]\n"));
    }
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    let mut backends = vec!["cpu"];
    if gpu_available(&dir) {
        backends.push("gpu");
    } else if std::env::var_os(shading_gpu::REQUIRE_ADAPTER_VARIABLE).is_some() {
        panic!("ILUMINA_REQUIRE_GPU is set but there is no adapter");
    } else {
        eprintln!("skipped: no adapter (the GPU half of this test)");
    }
    for backend in backends {
        let out = format!("{backend}.exr");
        expect(&render(&dir, &["scene.toml", "-o", &out, "--backend", backend]), 0, "", 2048);
        let image = image::open(dir.join(&out)).unwrap().to_rgb32f();
        assert!(image.pixels().all(|p| p.0.iter().all(|c| c.is_finite())), "{backend}: non-finite pixels");
        assert!(image.pixels().any(|p| p.0[0] == f32::MAX), "{backend}: nothing saturated");
    }
}

#[test]
fn gpu_limits_are_errors_naming_the_limit() {
    let dir = folder("gpu_limits");
    if !gpu_available(&dir) {
        assert!(std::env::var_os(shading_gpu::REQUIRE_ADAPTER_VARIABLE).is_none(), "no adapter in CI");
        eprintln!("skipped: no adapter");
        return;
    }
    // A 16385×1 texture: over max_texture_dimension_2d on most adapters (16384).
    std::fs::write(dir.join("wide.png"), png(16_385, 1, 2, &[vec![0u8], vec![128u8; 16_385 * 3]].concat()))
        .unwrap();
    scene_with(&dir, "cube", "texture = \"wide.png\"\n");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png", "--backend", "gpu"]);
    if outcome.code == 0 {
        eprintln!("this adapter takes 16385-texel textures; nothing to refuse");
        return;
    }
    expect(&outcome, 1, "over the GPU adapter's max_texture_dimension_2d", 2048);
    assert!(outcome.stderr.contains("use --backend cpu"));
    // The CPU renders it.
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 0, "", 2048);
}

#[test]
fn messages_name_lines_say_what_is_wrong_and_escape_control_characters() {
    let dir = folder("messages");
    let cases: [(&str, &str); 5] = [
        (
            "v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n",
            "tri.obj:2: v index 2 is out of range (the file has 1 `v` lines before this one)",
        ),
        ("v 0 0 0 1 1\n", "tri.obj:1: `v` takes 3 numbers, 4 (with w) or 6 (with a color), found 5"),
        ("v 0 0 0\nvt 0.5\n", "tri.obj:2: `vt` needs 2 numbers, found 1"),
        ("v 0 0 1e308\n", "tri.obj:1: `v` has `1e308`, beyond the range of a 32-bit float"),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng \u{1b}[31mred\nusemtl\n",
            "tri.obj:6: `usemtl` needs a material name",
        ),
    ];
    for (text, expected) in cases {
        std::fs::write(dir.join("tri.obj"), text).unwrap();
        scene_with(&dir, "tri.obj", "");
        expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, expected, 2048);
    }
    // A very long line is read and reported by its line number.
    let long = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf {}\n", "1 ".repeat(2_000_000) + "9");
    std::fs::write(dir.join("tri.obj"), long).unwrap();
    expect(&render(&dir, &["scene.toml", "-o", "out.png"]), 2, "tri.obj:5: v index 9 is out of range", 2048);
    // 1e308 in the scene file says what is wrong.
    std::fs::write(dir.join("scene.toml"), "[[lights]]\ntype = \"point\"\nposition = [1e308, 0.0, 0.0]\n")
        .unwrap();
    expect(
        &render(&dir, &["scene.toml", "-o", "out.png"]),
        2,
        "lights[0].position: 1e308 is beyond the range of a 32-bit float",
        2048,
    );
    // A terminal escape in a file name is written escaped.
    let name = "bad\u{1b}[31mname.obj";
    std::fs::write(dir.join(name), "v 0 0\n").unwrap();
    // TOML spells the escape character \u001b inside a string.
    scene_with(&dir, "bad\\u001b[31mname.obj", "");
    let outcome = render(&dir, &["scene.toml", "-o", "out.png"]);
    expect(&outcome, 2, "bad\\u{1b}[31mname.obj:1", 2048);
    assert!(!outcome.stderr.contains('\u{1b}'), "a raw escape reached the terminal");
}

#[test]
fn gltf_structure_errors_name_the_element_and_print_no_panic() {
    let dir = folder("gltf_structure");
    type Edit = Box<dyn FnOnce(&mut serde_json::Value)>;
    let cases: Vec<(Edit, &str)> = vec![
        (Box::new(|g| g["bufferViews"][0]["byteStride"] = 4.into()), "byteStride 4 is less than"),
        (
            Box::new(|g| {
                g["accessors"].as_array_mut().unwrap().push(
                    serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}),
                );
                g["meshes"][0]["primitives"][0]["indices"] = 1.into();
            }),
            "accessors[1] (indices) has components F32",
        ),
        (
            Box::new(|g| {
                g["images"] = serde_json::json!([{"bufferView": 1, "mimeType": "image/png"}]);
                g["bufferViews"]
                    .as_array_mut()
                    .unwrap()
                    .push(serde_json::json!({"buffer": 0, "byteOffset": 30, "byteLength": 100}));
                g["textures"] = serde_json::json!([{"source": 0}]);
                g["materials"] =
                    serde_json::json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
                g["meshes"][0]["primitives"][0]["material"] = 0.into();
            }),
            "images[0]: its bufferView lies outside its buffer",
        ),
        (Box::new(|g| g["accessors"][0]["count"] = 4.into()), "lies outside its bufferView"),
    ];
    for (edit, expected) in cases {
        std::fs::write(dir.join("model.gltf"), gltf(edit)).unwrap();
        scene_with(&dir, "model.gltf", "");
        let outcome = render(&dir, &["scene.toml", "-o", "out.png"]);
        assert!(outcome.stderr.contains(expected), "`{expected}` not in {}", outcome.stderr);
        assert!(!outcome.stderr.contains("panicked at"), "{}", outcome.stderr);
        assert!(
            outcome.code == 2 || (outcome.code == 0 && outcome.stderr.contains("warning")),
            "{outcome:?}"
        );
    }
}

// The second round (issue #28): one group per class of the issue.

/// Runs `render` with standard output sent to `stdout`.
fn render_to(dir: &Path, arguments: &[&str], stdout: Stdio) -> Outcome {
    render_with(dir, arguments, |command| command.stdout(stdout))
}

#[test]
fn material_libraries_are_read_once_and_parts_are_counted() {
    let dir = folder("mtllib-repeat");
    let mut mtl = String::new();
    for k in 0..100 {
        mtl.push_str(&format!("newmtl m{k}\nKd 0.{k:02} 0.5 0.5\n"));
    }
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for _ in 0..300_000 {
        obj.push_str("mtllib m.mtl\n");
    }
    obj.push_str("usemtl m7\nf 1 2 3\n");
    std::fs::write(dir.join("many.obj"), obj).unwrap();
    let outcome = render(&dir, &["many.obj", "-o", "out.png", "--size", "64x64"]);
    expect(&outcome, 0, "", 2048);
    assert!(outcome.seconds < 30.0, "{:.1} s", outcome.seconds);
    // Objects past the budget are refused at their line, within the budget.
    let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for k in 0..200_000 {
        obj.push_str(&format!("o part{k}\nf 1 2 3\n"));
    }
    std::fs::write(dir.join("parts.obj"), obj).unwrap();
    let outcome = render(&dir, &["parts.obj", "-o", "parts.png", "--memory-budget", "64"]);
    expect(&outcome, 2, "parts.obj:", 64);
    assert!(outcome.stderr.contains("memory budget"), "{}", outcome.stderr);
    // A one-line fan far past the budget: refused before it is parsed.
    let mut fan = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    fan.push_str(&" 1 2 3".repeat(3_000_000));
    std::fs::write(dir.join("fan.obj"), fan).unwrap();
    let outcome = render(&dir, &["fan.obj", "-o", "fan.png", "--memory-budget", "100"]);
    expect(&outcome, 2, "fan.obj:4:", 100);
}

#[test]
fn thread_counts_are_bounded_at_once() {
    let dir = folder("threads");
    let scene = scene_with(&dir, "cube", "");
    let scene = scene.to_str().unwrap();
    for n in ["100000", "0"] {
        let outcome = render(&dir, &[scene, "-o", "out.png", "--threads", n]);
        expect(&outcome, 2, "--threads must be 1 to", 2048);
        assert!(outcome.seconds < 10.0);
    }
    let outcome = render_with(&dir, &[scene, "-o", "out.png"], |c| c.env("RAYON_NUM_THREADS", "100000"));
    expect(&outcome, 0, "RAYON_NUM_THREADS=100000", 2048);
    assert!(outcome.seconds < 20.0, "{:.1} s", outcome.seconds);
}

#[test]
fn huge_colours_give_finite_pixels_in_every_model_precision_and_sample_count() {
    let dir = folder("finite-models");
    let text = "[output]\nwidth = 32\nheight = 32\n[[objects]]\nmesh = \"sphere\"\n[objects.material]\nambient = [3e38, 3e38, 3e38]\ndiffuse = [3e38, 3e38, 3e38]\nspecular = [3e38, 3e38, 3e38]\n[[lights]]\ntype = \"ambient\"\ncolor = [3e38, 3e38, 3e38]\n[[lights]]\ntype = \"point\"\nposition = [1.0, 1.0, 4.0]\ndiffuse = [3e38, 3e38, 3e38]\nspecular = [3e38, 3e38, 3e38]\n";
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    for shading in ["flat", "gouraud", "phong", "adaptive"] {
        for precision in ["f32", "f64"] {
            for samples in ["1", "4"] {
                let rendered = |extension: &str| {
                    let out = format!("{shading}-{precision}-{samples}.{extension}");
                    let arguments = [
                        "scene.toml",
                        "-o",
                        &out,
                        "--shading",
                        shading,
                        "--precision",
                        precision,
                        "--samples",
                        samples,
                    ];
                    expect(&render(&dir, &arguments), 0, "", 2048);
                    image::open(dir.join(&out)).unwrap()
                };
                let image = rendered("exr").to_rgb32f();
                assert!(
                    image.pixels().all(|p| p.0.iter().all(|c| c.is_finite())),
                    "{shading} {precision} {samples}: non-finite pixels"
                );
                // 8-bit: the sphere saturates white everywhere (a NaN would be black).
                let image = rendered("png").to_rgb8();
                let background = *image.get_pixel(0, 0);
                let wrong = image.pixels().filter(|&&p| p != background && p.0 != [255, 255, 255]).count();
                // Edge pixels of 4 samples blend white with the background.
                assert!(
                    samples == "4" || wrong == 0,
                    "{shading} {precision} {samples}: {wrong} pixels neither white nor background"
                );
            }
        }
    }
}

#[test]
fn failed_writes_to_standard_output_and_error_never_panic() {
    let dir = folder("output-streams");
    let scene = scene_with(&dir, "cube", "");
    let scene = scene.to_str().unwrap();
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let outcome = render_to(&dir, &[scene, "--bench", "2"], Stdio::from(full));
    expect(&outcome, 1, "cannot write to standard output", 2048);
    // A reader that went away: the program ends quietly.
    let mut child = Command::new(env!("CARGO_BIN_EXE_render"))
        .args([scene, "--bench", "2"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    // An error message to a full standard error: the exit status still says it, no panic.
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_render"))
        .args(["no-such-scene.toml", "-o", "out.png"])
        .current_dir(&dir)
        .stderr(Stdio::from(full))
        .status()
        .unwrap();
    assert_eq!(status.code(), Some(2));
}

#[test]
fn sizes_come_from_stat_before_anything_is_read() {
    let dir = folder("sparse");
    for name in ["sparse.obj", "sparse.toml"] {
        std::fs::File::create(dir.join(name)).unwrap().set_len(100 << 30).unwrap();
        let outcome = render(&dir, &[name, "-o", "out.png"]);
        expect(&outcome, 2, "larger than the memory budget", 2048);
        assert!(outcome.seconds < 5.0, "{name}: {:.1} s", outcome.seconds);
        assert!(outcome.peak_kib < 200 * 1024, "{name}: {} KiB", outcome.peak_kib);
    }
}

#[test]
fn messages_are_bounded_and_escape_reordering_characters() {
    let dir = folder("bounded");
    std::fs::write(dir.join("long.toml"), format!("{} = 1\n", "k".repeat(10_000_000))).unwrap();
    let outcome = render(&dir, &["long.toml", "-o", "out.png"]);
    expect(&outcome, 2, "more characters", 2048);
    assert!(outcome.stderr.len() < 4000, "{} bytes of stderr", outcome.stderr.len());
    // 20,000 materials with missing textures: ten warnings and a count.
    let mut mtl = String::new();
    for k in 0..20_000 {
        mtl.push_str(&format!("newmtl m{k}\nmap_Kd missing{k}.png\n"));
    }
    std::fs::write(dir.join("m.mtl"), mtl).unwrap();
    std::fs::write(dir.join("t.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m1\nf 1 2 3\n")
        .unwrap();
    let outcome = render(&dir, &["t.obj", "-o", "t.png", "--size", "32x32"]);
    expect(&outcome, 0, "19990 more warnings", 2048);
    assert!(outcome.stderr.lines().count() <= 12, "{}", outcome.stderr);
    // A right-to-left override in a name is escaped like a control byte.
    let outcome = render(&dir, &["evil\u{202e}gnp.toml", "-o", "out.png"]);
    expect(&outcome, 2, "\\u{202e}", 2048);
    assert!(!outcome.stderr.contains('\u{202e}'));
}

#[test]
fn errors_name_the_file_the_user_gave() {
    let dir = folder("named");
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    let outcome = render(&dir, &["bad.obj", "-o", "out.png"]);
    expect(&outcome, 2, "error: bad.obj:4: v index 9", 2048);
    assert!(!outcome.stderr.contains("scene.toml"), "{}", outcome.stderr);
    // An MTL's bad material: the MTL file and the line of its `newmtl`.
    std::fs::write(dir.join("m.mtl"), "# one\nnewmtl red\nKd -1 0 0\n").unwrap();
    std::fs::write(dir.join("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n")
        .unwrap();
    let outcome = render(&dir, &["m.obj", "-o", "out.png"]);
    expect(&outcome, 2, "m.mtl:2: material `red`", 2048);
    // A glTF node whose matrix is not finite names the node.
    let text = gltf(|json| {
        json["nodes"][0]["matrix"] =
            serde_json::json!([1e38, 0, 0, 0, 0, 1e38, 0, 0, 0, 0, 1e38, 0, 0, 0, 0, 1e38]);
        json["nodes"][0]["children"] = serde_json::json!([1]);
        json["nodes"][0].as_object_mut().unwrap().remove("mesh");
        json["nodes"]
            .as_array_mut()
            .unwrap()
            .push(serde_json::json!({"mesh": 0, "matrix": [1e38, 0, 0, 0, 0, 1e38, 0, 0, 0, 0, 1e38, 0, 0, 0, 0, 1]}));
    });
    std::fs::write(dir.join("matrix.gltf"), text).unwrap();
    let outcome = render(&dir, &["matrix.gltf", "-o", "out.png"]);
    expect(&outcome, 2, "nodes[1]", 2048);
    // A cube over the budget names its mesh, not a `segments` it does not have.
    let scene = scene_with(&dir, "cube", "");
    let outcome = render(&dir, &[scene.to_str().unwrap(), "-o", "out.png", "--memory-budget", "0"]);
    assert!(!outcome.stderr.contains("segments"), "{}", outcome.stderr);
}

#[test]
fn a_right_picture_or_an_error_never_a_wrong_picture() {
    let dir = folder("right-picture");
    let triangle = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(dir.join("plain.obj"), triangle).unwrap();
    std::fs::write(dir.join("bom.obj"), format!("\u{feff}{triangle}")).unwrap();
    for name in ["plain", "bom"] {
        expect(
            &render(&dir, &[&format!("{name}.obj"), "-o", &format!("{name}.png"), "--size", "48x48"]),
            0,
            "",
            2048,
        );
    }
    let (plain, bom) =
        (image::open(dir.join("plain.png")).unwrap(), image::open(dir.join("bom.png")).unwrap());
    assert_eq!(plain.as_bytes(), bom.as_bytes(), "the byte-order mark changed the picture");
    std::fs::write(dir.join("huge.obj"), "v -3e38 -3e38 0\nv 3e38 -3e38 0\nv 0 3e38 0\nf 1 2 3\n").unwrap();
    expect(&render(&dir, &["huge.obj", "-o", "huge.png"]), 2, "too large to frame", 2048);
    assert!(!dir.join("huge.png").exists());
}

#[test]
fn a_model_in_a_folder_whose_name_is_not_utf8_loads() {
    use std::os::unix::ffi::OsStrExt;
    let dir = folder("not-utf8");
    let odd = dir.join(std::ffi::OsStr::from_bytes(b"mod\xffels"));
    std::fs::create_dir_all(&odd).unwrap();
    std::fs::write(odd.join("t.obj"), "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let model = odd.join("t.obj");
    let out = odd.join("t.png");
    let mut command = Command::new(env!("CARGO_BIN_EXE_render"));
    let output = command.arg(&model).arg("-o").arg(&out).args(["--size", "32x32"]).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(out.exists());
}

#[test]
fn every_binary_keeps_its_inputs_and_its_budget() {
    let dir = folder("binaries");
    let scene = scene_with(&dir, "cube", "");
    let before = std::fs::read(&scene).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_oracle_scene"))
        .arg(&scene)
        .arg("-o")
        .arg(&scene)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(status.status.code(), Some(2), "{}", String::from_utf8_lossy(&status.stderr));
    assert_eq!(std::fs::read(&scene).unwrap(), before, "oracle_scene changed its input");
    let output = Command::new(env!("CARGO_BIN_EXE_frame_memory"))
        .arg(&scene)
        .args(["--size", "32768x32768"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("memory budget") && !stderr.contains("panicked"), "{stderr}");
}

#[test]
fn smaller_rules_of_the_second_round() {
    let dir = folder("smaller");
    let scene = scene_with(&dir, "cube", "");
    let scene = scene.to_str().unwrap();
    // A replaced output keeps its permissions.
    expect(&render(&dir, &[scene, "-o", "out.png"]), 0, "", 2048);
    std::fs::set_permissions(dir.join("out.png"), std::os::unix::fs::PermissionsExt::from_mode(0o444))
        .unwrap();
    expect(&render(&dir, &[scene, "-o", "out.png", "--shading", "flat"]), 0, "", 2048);
    let mode = std::os::unix::fs::PermissionsExt::mode(
        &std::fs::metadata(dir.join("out.png")).unwrap().permissions(),
    );
    assert_eq!(mode & 0o777, 0o444);
    // Flags that would do nothing are refused.
    expect(&render(&dir, &[scene, "-o", "x.png", "--gpu-generic"]), 2, "--gpu-generic", 2048);
    expect(&render(&dir, &[scene, "--bench", "1", "--stages", "--backend", "gpu"]), 2, "--stages", 2048);
    // MTL texture options are not part of the file name.
    std::fs::write(dir.join("tex.png"), png(1, 1, 2, &[0, 255, 0, 0])).unwrap();
    std::fs::write(dir.join("m.mtl"), "newmtl t\nmap_Kd -s 1 1 1 tex.png\n").unwrap();
    std::fs::write(
        dir.join("t.obj"),
        "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl t\nf 1/1 2/1 3/1\n",
    )
    .unwrap();
    let outcome = render(&dir, &["t.obj", "-o", "t.png", "--size", "32x32"]);
    expect(&outcome, 0, "", 2048);
    assert!(!outcome.stderr.contains("warning"), "{}", outcome.stderr);
    // glTF spot cones outside glTF's domain, and a glTF 3.0, are refused.
    for (name, edit) in [
        ("outer", serde_json::json!({"type": "spot", "spot": {"outerConeAngle": 3.0}})),
        (
            "inner",
            serde_json::json!({"type": "spot", "spot": {"innerConeAngle": 0.7, "outerConeAngle": 0.5}}),
        ),
    ] {
        let text = gltf(|json| {
            json["extensionsUsed"] = serde_json::json!(["KHR_lights_punctual"]);
            json["extensions"] = serde_json::json!({"KHR_lights_punctual": {"lights": [edit]}});
            json["nodes"][0]["extensions"] = serde_json::json!({"KHR_lights_punctual": {"light": 0}});
        });
        std::fs::write(dir.join(format!("{name}.gltf")), text).unwrap();
        expect(
            &render(&dir, &[&format!("{name}.gltf"), "-o", "x.png"]),
            2,
            "KHR_lights_punctual.lights[0]",
            2048,
        );
    }
    let text = gltf(|json| json["asset"]["version"] = serde_json::json!("3.0"));
    std::fs::write(dir.join("v3.gltf"), text).unwrap();
    expect(&render(&dir, &["v3.gltf", "-o", "x.png"]), 2, "asset.version", 2048);
}

#[test]
fn many_objects_and_materials_share_the_gpu_s_buffers() {
    let dir = folder("many-objects");
    if !gpu_available(&dir) {
        assert!(
            std::env::var_os(shading_gpu::REQUIRE_ADAPTER_VARIABLE).is_none(),
            "ILUMINA_REQUIRE_GPU is set but there is no adapter"
        );
        eprintln!("skipped: no adapter");
        return;
    }
    // 20,000 one-triangle objects; then each with a material of its own.
    let count = 20_000;
    let mut vertices = String::new();
    for k in 0..count {
        let (x, y) = ((k % 200) as f32 / 100.0 - 1.0, (k / 200) as f32 / 100.0 - 1.0);
        vertices.push_str(&format!("v {x} {y} 0\nv {} {y} 0\nv {x} {} 0\n", x + 0.009, y + 0.009));
    }
    let (mut objects, mut materials, mut library) =
        (vertices.clone(), format!("mtllib m.mtl\n{vertices}"), String::new());
    for k in 0..count {
        objects.push_str(&format!("o o{k}\nf {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3));
        materials.push_str(&format!("o o{k}\nusemtl m{k}\nf {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3));
        library.push_str(&format!(
            "newmtl m{k}\nKd {:.3} 0.5 {:.3}\n",
            (k % 97) as f32 / 97.0,
            (k % 13) as f32 / 13.0
        ));
    }
    std::fs::write(dir.join("objects.obj"), objects).unwrap();
    std::fs::write(dir.join("materials.obj"), materials).unwrap();
    std::fs::write(dir.join("m.mtl"), library).unwrap();
    for name in ["objects", "materials"] {
        let model = format!("{name}.obj");
        let (cpu, gpu) = (format!("{name}-cpu.png"), format!("{name}-gpu.png"));
        expect(&render(&dir, &[&model, "-o", &cpu, "--size", "320x320"]), 0, "", 2048);
        let outcome = render(&dir, &[&model, "-o", &gpu, "--size", "320x320", "--backend", "gpu"]);
        expect(&outcome, 0, "", 2048);
        assert!(outcome.seconds < 30.0, "{name}: {:.1} s on the GPU", outcome.seconds);
        let (a, b) =
            (image::open(dir.join(&cpu)).unwrap().to_rgb8(), image::open(dir.join(&gpu)).unwrap().to_rgb8());
        let off = a
            .pixels()
            .zip(b.pixels())
            .filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > 2))
            .count();
        assert!(
            off * 1000 <= (a.width() * a.height()) as usize,
            "{name}: {off} pixels differ from the CPU's by more than 2/255"
        );
    }
}
