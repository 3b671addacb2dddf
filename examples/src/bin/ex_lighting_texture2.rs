//! The lesson's `ex_lighting_texture2.py`: two textured dice (dice.jpg at x = +0.75,
//! dice_blue.jpg at x = −0.75) in flat, Gouraud and Phong; a contact sheet and one PNG each.

use std::process::ExitCode;

use clap::Parser;
use examples::lesson::{in_each_model, load_example_scene, save, save_rgb, ExampleOptions};
use examples::{sheet, Failure};

/// Renders the lesson's two dice in the three shading models.
#[derive(Parser, Debug)]
#[command(about)]
struct Arguments {
    #[command(flatten)]
    options: ExampleOptions,
    /// Size of each cell of the contact sheet, in pixels.
    #[arg(long, default_value_t = 300)]
    cell: u32,
}

fn run(arguments: &Arguments) -> Result<Vec<std::path::PathBuf>, Failure> {
    let options = &arguments.options;
    let mut scene = load_example_scene("ex_lighting_texture2.toml")?;
    scene.wireframe |= options.wireframe;
    let mut written = Vec::new();
    for (shading, image) in in_each_model(&scene, options.backend)? {
        written.push(save(&image, &options.out, &format!("dice_{}.png", shading.name()), scene.output.srgb)?);
    }
    scene.output.width = arguments.cell;
    scene.output.height = arguments.cell;
    let cells =
        vec![in_each_model(&scene, options.backend)?.into_iter().map(|(_, i)| i.to_rgb8(false)).collect()];
    let columns = ["flat", "Gouraud", "Phong"].map(String::from);
    let contact = sheet::contact_sheet(
        "ex_lighting_texture2: textures multiply the lit colour",
        &columns,
        &["dice".to_string()],
        &cells,
    );
    written.push(save_rgb(&contact, &options.out, "ex_lighting_texture2.png")?);
    Ok(written)
}

fn main() -> ExitCode {
    let arguments = Arguments::parse();
    examples::run_example(|| run(&arguments))
}
