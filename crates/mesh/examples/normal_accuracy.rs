//! Prints the normal-accuracy table of the crate README: mean and max angle (degrees)
//! between each weighting scheme's vertex normals and the analytic normals.
//!
//! `cargo run --release -p ilumina-mesh --example normal_accuracy`

use glam::Vec3;
use ilumina_mesh::{normal_error, primitives, smooth_normals, Mesh, NormalOptions, Weighting};

/// A named mesh and its analytic normal.
type Case = (&'static str, Mesh, Box<dyn Fn(Vec3) -> Vec3>);

fn main() {
    let cases: Vec<Case> = vec![
        ("UV sphere 32×16", primitives::sphere(32, 16), Box::new(|p| p)),
        ("icosphere (3 subdivisions)", primitives::icosphere(3), Box::new(|p| p)),
        (
            "irregular sphere (icosphere 3, 3 rounds of fan splits)",
            ilumina_mesh::irregular_sphere(7, 3),
            Box::new(|p| p),
        ),
        (
            "torus R = 1, r = 0.25, 48×24",
            primitives::torus(1.0, 0.25, 48, 24),
            Box::new(|p| primitives::torus_normal(1.0, p)),
        ),
    ];
    println!("| mesh | triangles | uniform mean / max | area mean / max | angle mean / max |");
    println!("|---|---|---|---|---|");
    for (name, mesh, analytic) in &cases {
        let mut row = format!("| {name} | {} |", mesh.triangle_count());
        for weighting in Weighting::ALL {
            let smooth = smooth_normals(mesh, &NormalOptions { weighting, ..NormalOptions::default() });
            let e = normal_error(&smooth.positions, smooth.normals.as_ref().unwrap(), analytic);
            row += &format!(" {:.3}° / {:.3}° |", e.mean_degrees, e.max_degrees);
        }
        println!("{row}");
    }
    // The irregular sphere's original 642 icosphere vertices alone: angle weighting is
    // invariant under in-plane splits, so it gives the icosphere's own figures there.
    let irregular = ilumina_mesh::irregular_sphere(7, 3);
    let mut row = String::from("| irregular sphere, its 642 original vertices only | 10316 |");
    for weighting in Weighting::ALL {
        let smooth = smooth_normals(&irregular, &NormalOptions { weighting, ..NormalOptions::default() });
        let e = normal_error(&smooth.positions[..642], &smooth.normals.as_ref().unwrap()[..642], |p| p);
        row += &format!(" {:.3}° / {:.3}° |", e.mean_degrees, e.max_degrees);
    }
    println!("{row}");
}
