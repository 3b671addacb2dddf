//! One mesh (the Utah teapot) with flat normals, uniform, area and angle-weighted vertex
//! normals, and a 30° crease split, in Gouraud and Phong. Each column's label carries that
//! scheme's mean normal error as the mesh crate measures it on the irregular sphere.

use std::process::ExitCode;
use std::sync::Arc;

use clap::Parser;
use ilumina::lesson::{load_example_scene, render, save, save_rgb, ExampleOptions};
use ilumina::{sheet, Failure};
use mesh::{Mesh, NormalOptions, Weighting};
use scene::Choice;
use scene::Shading;

/// Renders the teapot under each normal scheme.
#[derive(Parser, Debug)]
#[command(about)]
struct Arguments {
    #[command(flatten)]
    options: ExampleOptions,
}

/// How a scheme computes a mesh's normals.
type Scheme = Box<dyn Fn(&Mesh) -> Mesh>;

/// The schemes: a name and how to compute the normals.
fn schemes() -> Vec<(&'static str, Scheme)> {
    let smooth = |weighting, crease| {
        move |m: &Mesh| {
            mesh::smooth_normals(
                m,
                &NormalOptions { weighting, crease_angle_degrees: crease, ..NormalOptions::default() },
            )
        }
    };
    vec![
        ("flat", Box::new(mesh::flatten)),
        ("uniform", Box::new(smooth(Weighting::Uniform, None))),
        ("area", Box::new(smooth(Weighting::Area, None))),
        ("angle", Box::new(smooth(Weighting::Angle, None))),
        ("angle, 30° crease", Box::new(smooth(Weighting::Angle, Some(30.0)))),
    ]
}

fn run(arguments: &Arguments) -> Result<Vec<std::path::PathBuf>, Failure> {
    let options = &arguments.options;
    let base = load_example_scene("ex_normals.toml")?;
    let source = base.objects[0].mesh.clone();
    // The teapot's own triangles, without the scene's normals.
    let bare = Mesh { normals: None, ..(*source).clone() };
    let sphere = mesh::irregular_sphere(7, 3);
    let mut columns = Vec::new();
    let mut rows = vec![Vec::new(), Vec::new()];
    let mut written = Vec::new();
    for (name, scheme) in schemes() {
        let on_sphere = scheme(&sphere);
        let error =
            mesh::normal_error(&on_sphere.positions, on_sphere.normals.as_deref().unwrap_or(&[]), |p| p);
        columns.push(format!("{name}: {:.2}°", error.mean_degrees));
        let mesh = Arc::new(scheme(&bare));
        for (r, shading) in [Shading::Gouraud, Shading::Phong].into_iter().enumerate() {
            let mut scene = base.clone();
            scene.wireframe |= options.wireframe;
            scene.shading = shading;
            scene.objects[0].mesh = mesh.clone();
            let image = render(&scene, options.backend)?;
            let file = format!("normals_{}_{}.png", name.split(',').next().unwrap_or(name), shading.name());
            written.push(save(&image, &options.out, &file, scene.output.srgb)?);
            rows[r].push(image.to_rgb8(false));
        }
    }
    let contact = sheet::contact_sheet(
        "ex_normals: the teapot; labels give each scheme's mean error on the irregular sphere",
        &columns,
        &["Gouraud".to_string(), "Phong".to_string()],
        &rows,
    );
    written.push(save_rgb(&contact, &options.out, "ex_normals.png")?);
    Ok(written)
}

fn main() -> ExitCode {
    let arguments = Arguments::parse();
    ilumina::run_example(|| run(&arguments))
}
