//! Replays every file under `tests/fuzz/regressions/` (inputs the fuzzer once found to crash
//! a loader) and every hostile seed under `tests/fuzz/seeds/` (one file per class of attack:
//! bombs, shared children, sparse accessors, URIs out of the folder, special files): each must
//! load or fail with an error within the fuzz budget and a few seconds, never panic, and no
//! panic may happen inside the gltf crate either (not even one the loader catches).

use std::time::{Duration, Instant};

use ilumina_tests::{fuzz_budget, make_special_files, root};

/// The OBJ a material library is replayed behind (the fuzzer's `mtl` target's).
const MTL_HOST: &str = "mtllib fuzz.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\nusemtl light\nf 1/1 2/2 3/3\nusemtl m1\nf 1/1 2/2 3/3\n";

#[test]
fn every_regression_input_and_hostile_seed_loads_or_errors() {
    let work = std::env::temp_dir().join(format!("ilumina-replay-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    make_special_files(&work);
    let mut replayed = 0;
    for folder in ["regressions", "seeds"] {
        for target in ["scene", "obj", "gltf", "mtl"] {
            let dir = root().join("tests/fuzz").join(folder).join(target);
            // The files a seed names beside it (bomb.png, bomb.mtl).
            for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
                let path = entry.path();
                if path.extension().is_some_and(|e| e == "png" || (e == "mtl" && target != "mtl")) {
                    std::fs::copy(&path, work.join(entry.file_name())).unwrap();
                }
            }
            for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
                let path = entry.path();
                let Some(extension) = path.extension().and_then(|e| e.to_str()).map(str::to_string) else {
                    continue;
                };
                let library = target == "mtl" && extension == "mtl";
                if !["toml", "obj", "gltf", "glb"].contains(&extension.as_str()) && !library {
                    continue;
                }
                let bytes = std::fs::read(&path).unwrap();
                // A material library is loaded behind the fuzzer's fixed OBJ that names it.
                let copy = if library {
                    std::fs::write(work.join("fuzz.mtl"), &bytes).unwrap();
                    let host = work.join("replay_host.obj");
                    std::fs::write(&host, MTL_HOST).unwrap();
                    host
                } else {
                    let copy = work.join(format!("replay.{extension}"));
                    std::fs::write(&copy, &bytes).unwrap();
                    copy
                };
                let caught = mesh::caught_panics();
                let start = Instant::now();
                let outcome = std::panic::catch_unwind(|| match target {
                    "scene" => {
                        let options = scene::LoadOptions { memory_budget: 256 << 20 };
                        scene::parse_scene_with(&String::from_utf8_lossy(&bytes), &copy, &options)
                            .map(|_| ())
                            .map_err(|e| e.to_string())
                    }
                    _ => mesh::load_with(&copy, &fuzz_budget()).map(|_| ()).map_err(|e| e.to_string()),
                });
                let name = path.display();
                assert!(outcome.is_ok(), "{name} panics");
                assert_eq!(mesh::caught_panics(), caught, "{name}: a panic inside the gltf crate");
                assert!(start.elapsed() < Duration::from_secs(10), "{name} took {:?}", start.elapsed());
                if let Ok(Err(message)) = &outcome {
                    println!("{name}: {message}");
                }
                replayed += 1;
            }
        }
    }
    std::fs::remove_dir_all(&work).ok();
    println!("replayed {replayed} inputs");
    assert!(replayed >= 30, "only {replayed} inputs");
}
