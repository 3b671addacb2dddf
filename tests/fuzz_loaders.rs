//! A property-based fuzzer for the three loaders (scene TOML, OBJ + MTL, glTF/GLB): arbitrary
//! bytes and structure-aware mutations of real seed files, each load under `catch_unwind`.
//! The stable toolchain here has no `-Zsanitizer`, so cargo-fuzz/libFuzzer cannot run; this
//! harness is the documented substitute.
//!
//! `cargo run --release -p ilumina-tests --bin fuzz_loaders -- --target obj --seconds 600`
//!
//! Targets: `scene`, `obj`, `gltf`; `mtl` (a mutated material library behind a fixed OBJ
//! that names it, including `map_Kd` options); `objects` (OBJ files of many objects,
//! materials and repeated `mtllib` lines); `gpu` (a mutated scene or OBJ loaded within the
//! fuzz budget and, where its GPU estimate fits that budget too, drawn on the GPU at 32×32).
//!
//! Every panic (or an input slower than 5 s) is written to `tests/fuzz/regressions/<target>/`
//! (which `tests/fuzz_regressions.rs` replays) and counted. The input in flight is first written
//! to `target/fuzz-<target>-current` so that an abort (out of memory) leaves it behind.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ilumina_tests::root;
use mesh::Random;

struct Target {
    name: &'static str,
    seeds: Vec<(PathBuf, Vec<u8>)>,
}

fn seeds(name: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let r = root();
    let paths: Vec<PathBuf> = match name {
        "scene" => ["examples/scenes", "tests/scenes", "examples/scenes/bench"]
            .iter()
            .flat_map(|d| std::fs::read_dir(r.join(d)).into_iter().flatten())
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect(),
        "obj" | "gpu" => ["cornell_box/cornell_box.obj", "textured_cube/cube.obj", "suzanne/suzanne.obj"]
            .iter()
            .map(|p| r.join("tests/assets/obj").join(p))
            .chain(if name == "gpu" {
                seeds("scene").into_iter().map(|(p, _)| p).collect()
            } else {
                Vec::new()
            })
            .collect(),
        "mtl" => ["cornell_box/cornell_box.mtl", "textured_cube/cube.mtl"]
            .iter()
            .map(|p| r.join("tests/assets/obj").join(p))
            .collect(),
        "objects" => Vec::new(),
        _ => [
            "Box/Box.gltf",
            "Box/Box.glb",
            "BoxTextured/BoxTextured.gltf",
            "BoxTextured/BoxTextured.glb",
            "lights/easy-gltf_cube_lights.glb",
        ]
        .iter()
        .map(|p| r.join("tests/assets/gltf").join(p))
        .collect(),
    };
    // The hostile classes (tests/fuzz/seeds): bombs, shared children, sparse accessors,
    // URIs out of the folder, special files, numbers beyond f32.
    let folder = match name {
        "objects" | "gpu" => "obj",
        other => other,
    };
    let hostile: Vec<PathBuf> = std::fs::read_dir(r.join("tests/fuzz/seeds").join(folder))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|x| ["toml", "obj", "gltf", "glb", "mtl"].iter().any(|e| x == *e))
        })
        .filter(|p| (name == "mtl") == p.extension().is_some_and(|x| x == "mtl"))
        .collect();
    paths.into_iter().chain(hostile).filter_map(|p| std::fs::read(&p).ok().map(|b| (p, b))).collect()
}

const INTERESTING: [&str; 16] = [
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e30",
    "-1e30",
    "1e39",
    "4294967295",
    "18446744073709551616",
    "-0.0",
    "2147483648",
    "1e-45",
    "99999999",
    "65536",
    "3",
];

fn pick<'a, T>(random: &mut Random, items: &'a [T]) -> &'a T {
    &items[(random.next_f32() * items.len() as f32) as usize % items.len()]
}

fn range(random: &mut Random, n: usize) -> usize {
    ((random.next_f32() * n as f32) as usize).min(n.saturating_sub(1))
}

/// One mutation of `data`.
fn mutate(random: &mut Random, data: &mut Vec<u8>, other: &[u8], binary: bool) {
    let n = data.len().max(1);
    match range(random, if binary { 9 } else { 8 }) {
        0 => {
            // flip a byte
            if !data.is_empty() {
                let i = range(random, n);
                data[i] ^= 1 << range(random, 8);
            }
        }
        1 => {
            // insert random bytes
            let i = range(random, n);
            let bytes: Vec<u8> =
                (0..1 + range(random, 8)).map(|_| (random.next_f32() * 256.0) as u8).collect();
            data.splice(i..i, bytes);
        }
        2 => {
            // delete a range
            let i = range(random, n);
            let j = (i + 1 + range(random, 64)).min(data.len());
            if i < j {
                data.drain(i..j);
            }
        }
        3 => {
            // duplicate a range
            let i = range(random, n);
            let j = (i + 1 + range(random, 128)).min(data.len());
            if i < j {
                let copy = data[i..j].to_vec();
                data.splice(j..j, copy);
            }
        }
        4 => {
            // splice in part of another seed
            if !other.is_empty() {
                let i = range(random, n);
                let a = range(random, other.len());
                let b = (a + 1 + range(random, 256)).min(other.len());
                data.splice(i..i, other[a..b].iter().copied());
            }
        }
        5 => {
            // truncate
            let i = range(random, n);
            data.truncate(i);
        }
        6 | 7 => {
            // structure-aware: replace a number token with an interesting one
            let text = String::from_utf8_lossy(data).into_owned();
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|&(i, c)| {
                    c.is_ascii_digit() && (i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric())
                })
                .map(|(i, _)| i)
                .collect();
            if !starts.is_empty() {
                let s = *pick(random, &starts);
                let e = text[s..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .map_or(text.len(), |k| s + k);
                let replacement = pick(random, &INTERESTING);
                let mut out = text[..s].to_string();
                out.push_str(replacement);
                out.push_str(&text[e..]);
                *data = out.into_bytes();
            }
        }
        _ => {
            // GLB header and chunk fields: magic, version, length, chunk length / type
            if data.len() >= 20 {
                let field = *pick(random, &[0usize, 4, 8, 12, 16]);
                let value = *pick(
                    random,
                    &[
                        0u32,
                        1,
                        2,
                        12,
                        20,
                        0x7fff_ffff,
                        0xffff_ffff,
                        data.len() as u32 + 4,
                        data.len() as u32 / 2,
                    ],
                );
                data[field..field + 4].copy_from_slice(&value.to_le_bytes());
            }
        }
    }
}

/// The OBJ the `mtl` target loads: a triangle with texture coordinates naming `fuzz.mtl` and
/// the materials the seeds define.
pub const MTL_HOST: &str = "mtllib fuzz.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\nusemtl light\nf 1/1 2/2 3/3\nusemtl m1\nf 1/1 2/2 3/3\n";

/// Loads one input within the fuzz budget: the hostile seeds' special files live in `work`.
fn run_one(
    target: &str,
    seed_path: &Path,
    data: &[u8],
    work: &Path,
    gpu: &mut Option<shading_gpu::GpuRenderer>,
) {
    let hostile = seed_path.components().any(|c| c.as_os_str() == "seeds");
    match target {
        "mtl" => {
            std::fs::write(work.join("fuzz.mtl"), data).ok();
            let path = work.join("fuzz_host.obj");
            std::fs::write(&path, MTL_HOST).ok();
            let _ = mesh::load_with(&path, &ilumina_tests::fuzz_budget());
        }
        "gpu" => {
            let toml = seed_path.extension().is_some_and(|e| e == "toml");
            let options = scene::LoadOptions { memory_budget: 256 << 20 };
            let loaded = if toml {
                let anchor = if hostile { work.join("fuzz.toml") } else { seed_path.to_path_buf() };
                scene::parse_scene_with(&String::from_utf8_lossy(data), &anchor, &options)
            } else {
                let path = work.join("fuzz.obj");
                std::fs::write(&path, data).ok();
                scene::load_model_with(
                    &path,
                    &scene::ModelSettings { size: Some((32, 32)), ..Default::default() },
                    &options,
                )
                .map(|m| m.scene)
            };
            let (Ok(mut scene), Some(gpu)) = (loaded, gpu.as_mut()) else { return };
            scene.output.width = 32;
            scene.output.height = 32;
            if shading_gpu::memory_estimate(&scene) <= 256 << 20 {
                if let Ok(prepared) = gpu.prepare(&scene) {
                    let _ = gpu.draw(&prepared);
                }
            }
        }
        "scene" => {
            let text = String::from_utf8_lossy(data);
            let anchor = if hostile { work.join("fuzz.toml") } else { seed_path.to_path_buf() };
            let options = scene::LoadOptions { memory_budget: 256 << 20 };
            let _ = scene::parse_scene_with(&text, &anchor, &options);
        }
        "obj" | "objects" => {
            let path = work.join("fuzz.obj");
            std::fs::write(&path, data).ok();
            let _ = mesh::load_with(&path, &ilumina_tests::fuzz_budget());
        }
        _ => {
            let extension = seed_path.extension().and_then(|e| e.to_str()).unwrap_or("glb");
            let path = work.join(format!("fuzz.{extension}"));
            std::fs::write(&path, data).ok();
            let _ = mesh::load_with(&path, &ilumina_tests::fuzz_budget());
        }
    }
}

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    let value =
        |flag: &str| arguments.iter().position(|a| a == flag).and_then(|i| arguments.get(i + 1)).cloned();
    let name = value("--target").unwrap_or_else(|| "scene".into());
    let seconds: u64 = value("--seconds").and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed: u64 = value("--seed").and_then(|s| s.parse().ok()).unwrap_or(0x1234_5678);
    let target = Target { name: Box::leak(name.clone().into_boxed_str()), seeds: seeds(&name) };
    assert!(!target.seeds.is_empty(), "no seeds for {name}");
    let work = std::env::temp_dir().join(format!("ilumina-fuzz-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    // glTF seeds reference buffers and images beside them: copy their folders' files.
    for (path, _) in &target.seeds {
        if let Some(dir) = path.parent() {
            for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
                let p = entry.path();
                if p.is_file()
                    && !p.extension().is_some_and(|e| {
                        e == "gltf" || e == "glb" || e == "obj" || (name == "mtl" && e == "mtl")
                    })
                {
                    std::fs::copy(&p, work.join(entry.file_name())).ok();
                }
            }
        }
    }
    ilumina_tests::make_special_files(&work);
    let regressions = root().join("tests/fuzz/regressions").join(&name);
    std::fs::create_dir_all(&regressions).unwrap();
    let current = root().join(format!("target/fuzz-{name}-current"));
    let last_message = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let sink = last_message.clone();
    std::panic::set_hook(Box::new(move |info| {
        if let Ok(mut m) = sink.lock() {
            *m = info.to_string();
        }
    }));
    let mut gpu = if name == "gpu" {
        match shading_gpu::GpuRenderer::new() {
            Ok(renderer) => Some(renderer),
            Err(e) => {
                eprintln!("\n*** gpu target: skipped: no adapter ({e}) ***\n");
                None
            }
        }
    } else {
        None
    };
    let mut random = Random(seed | 1);
    let (start, deadline) = (Instant::now(), Duration::from_secs(seconds));
    let (mut executions, mut crashes, mut slow) = (0u64, 0u64, 0u64);
    while start.elapsed() < deadline {
        let (seed_path, seed_data) = pick(&mut random, &target.seeds);
        let (_, other) = pick(&mut random, &target.seeds);
        let mut data = seed_data.clone();
        let binary = seed_path.extension().is_some_and(|e| e == "glb");
        for _ in 0..1 + range(&mut random, 4) {
            mutate(&mut random, &mut data, other, binary);
        }
        std::fs::write(&current, &data).ok();
        let began = Instant::now();
        let caught_before = mesh::caught_panics();
        let result =
            catch_unwind(AssertUnwindSafe(|| run_one(target.name, seed_path, &data, &work, &mut gpu)));
        let took = began.elapsed();
        executions += 1;
        let finding = match result {
            Err(_) => {
                crashes += 1;
                Some(format!("panic: {}", last_message.lock().map(|m| m.clone()).unwrap_or_default()))
            }
            // A panic inside the gltf crate that the loader caught is a finding too: the
            // loader should have refused the input before it.
            Ok(()) if mesh::caught_panics() > caught_before => {
                crashes += 1;
                Some("a panic inside the gltf crate, caught by the loader".to_string())
            }
            Ok(()) if took > Duration::from_secs(5) => {
                slow += 1;
                Some(format!("slow: {took:?}"))
            }
            Ok(()) => None,
        };
        if let Some(what) = finding.filter(|_| crashes + slow <= 20) {
            let extension = seed_path.extension().and_then(|e| e.to_str()).unwrap_or("bin");
            let file = regressions.join(format!("{name}-{executions}.{extension}"));
            std::fs::write(&file, &data).ok();
            eprintln!("finding {}: {what}", file.display());
        }
    }
    std::fs::remove_dir_all(&work).ok();
    std::fs::remove_file(&current).ok();
    println!(
        "fuzz {name}: {executions} executions in {:.0} s, {crashes} panics, {slow} slow inputs",
        start.elapsed().as_secs_f64()
    );
}
