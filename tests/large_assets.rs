//! The workspace's large scanned meshes (too large for the mesh package's own tests): each
//! loads with the triangle count its licence file lists, valid, with finite normals; the
//! bunny is open (holes in its base).

use ilumina_tests::root;

/// (path under tests/assets, triangles)
const LARGE: [(&str, usize); 3] = [
    ("obj/stanford-bunny/stanford-bunny.obj", 69_451),
    ("obj/teapot/teapot.obj", 6_320),
    ("obj/spot/spot_triangulated.obj", 5_856),
];

#[test]
fn every_large_asset_loads_with_its_triangle_count() {
    for (path, triangles) in LARGE {
        let loaded =
            mesh::load(&root().join("tests/assets").join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(loaded.mesh.triangle_count(), triangles, "{path}");
        loaded.mesh.validate().unwrap();
        let normals = loaded.mesh.normals.as_ref().expect("normals are computed when absent");
        assert!(normals.iter().all(|n| n.is_finite()), "{path}");
        if path.contains("bunny") {
            assert!(!mesh::is_closed(&loaded.mesh), "the scanned bunny has holes in its base");
        }
    }
}

/// The packaged crates' test assets are links into `tests/assets` (cargo packages what they
/// point to), and the GPU crate's `shaders` a link to the workspace's: one copy of each file.
#[test]
fn packaged_assets_are_links_to_the_workspace_copies() {
    let links = [
        ("crates/mesh/tests/assets/gltf", "../../../../tests/assets/gltf"),
        ("crates/mesh/tests/assets/broken", "../../../../tests/assets/broken"),
        ("crates/scene/tests/assets/textures", "../../../../tests/assets/textures"),
        ("crates/shading-gpu/shaders", "../../shaders"),
    ];
    for (link, target) in links {
        let found =
            std::fs::read_link(root().join(link)).unwrap_or_else(|e| panic!("{link} must be a link: {e}"));
        assert_eq!(found, std::path::Path::new(target), "{link}");
        assert!(root().join(link).exists(), "{link} points nowhere");
    }
}
