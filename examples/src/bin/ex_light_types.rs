//! The lesson's four light types side by side on the same sphere and floor: ambient only, a
//! point light with visible falloff, a directional light, and a spot light with a hard and a
//! soft edge.

use std::process::ExitCode;

use clap::Parser;
use glam::Vec3;
use ilumina::lesson::{load_example_scene, render, save, save_rgb, ExampleOptions};
use ilumina::{sheet, Failure};
use lighting_math::{Attenuation, DirectionalLight, Light, PointLight, SpotLight};
use lighting_math::{LightColors, SpotCone};

/// Renders the four light types side by side.
#[derive(Parser, Debug)]
#[command(about)]
struct Arguments {
    #[command(flatten)]
    options: ExampleOptions,
}

/// The panels: a name and the light added to the ambient-only base scene.
fn panels() -> Vec<(&'static str, Option<Light>)> {
    let white = Vec3::ONE;
    let spot = |inner: f32| -> Option<Light> {
        SpotLight::new(
            Vec3::new(0.0, -0.5, 3.0),
            Vec3::new(0.0, 0.15, -1.0),
            LightColors { la: Vec3::ZERO, ld: white, ls: white },
            Attenuation::NONE,
            SpotCone::from_degrees(25.0, inner, 0.0).unwrap(),
        )
        .ok()
        .map(Light::from)
    };
    vec![
        ("ambient only", None),
        (
            "point (falloff)",
            Attenuation::new(0.1, 0.0, 0.6)
                .and_then(|k| {
                    PointLight::new(
                        Vec3::new(1.2, -1.2, 1.2),
                        LightColors { la: Vec3::ZERO, ld: white * 1.5, ls: white },
                        k,
                    )
                })
                .ok()
                .map(Light::from),
        ),
        (
            "directional",
            DirectionalLight::new(
                Vec3::new(-1.0, 1.0, -1.0),
                LightColors { la: Vec3::ZERO, ld: white * 0.8, ls: white },
            )
            .ok()
            .map(Light::from),
        ),
        ("spot, hard edge", spot(25.0)),
        ("spot, soft edge", spot(10.0)),
    ]
}

fn run(arguments: &Arguments) -> Result<Vec<std::path::PathBuf>, Failure> {
    let options = &arguments.options;
    let base = load_example_scene("ex_light_types.toml")?;
    let mut row = Vec::new();
    let mut names = Vec::new();
    let mut written = Vec::new();
    for (name, light) in panels() {
        let mut scene = base.clone();
        scene.wireframe |= options.wireframe;
        scene.lights.extend(light);
        let image = render(&scene, options.backend)?;
        let file = format!(
            "light_{}.png",
            name.replace([' ', ','], "_").replace("(", "").replace(")", "").replace("__", "_")
        );
        written.push(save(&image, &options.out, &file, scene.output.srgb)?);
        row.push(image.to_rgb8(false));
        names.push(name.to_string());
    }
    let contact = sheet::contact_sheet(
        "ex_light_types: the lesson's four light types",
        &names,
        &[String::new()],
        &[row],
    );
    written.push(save_rgb(&contact, &options.out, "ex_light_types.png")?);
    Ok(written)
}

fn main() -> ExitCode {
    let arguments = Arguments::parse();
    ilumina::run_example(|| run(&arguments))
}
