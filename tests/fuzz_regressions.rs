//! Replays every file under `tests/fuzz/regressions/` (inputs the fuzzer once found to crash
//! a loader): each must now load or fail with an error, never panic.

use std::path::Path;

use ilumina_tests::root;

#[test]
fn every_regression_input_loads_or_errors() {
    let mut replayed = 0;
    for target in ["scene", "obj", "gltf"] {
        let dir = root().join("tests/fuzz/regressions").join(target);
        for entry in std::fs::read_dir(&dir).into_iter().flatten().flatten() {
            let path = entry.path();
            let bytes = std::fs::read(&path).unwrap();
            let outcome = std::panic::catch_unwind(|| match target {
                "scene" => {
                    scene::parse_scene(&String::from_utf8_lossy(&bytes), &root().join("tests/scenes/x.toml"))
                        .map(|_| ())
                        .map_err(|e| e.to_string())
                }
                _ => mesh::load(&path).map(|_| ()).map_err(|e| e.to_string()),
            });
            assert!(outcome.is_ok(), "{} panics", path.display());
            replayed += 1;
        }
    }
    println!("replayed {replayed} regression inputs");
    let _ = Path::new("");
}
