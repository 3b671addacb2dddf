//! The lesson's `ex_lighting_texture2.py`: two textured dice (dice.jpg at x = +0.75,
//! dice_blue.jpg at x = −0.75) in flat, Gouraud and Phong; a contact sheet and one PNG each,
//! drawn as the lesson's program draws them (`--style ilumina` for ilumina's own choices).

use std::process::ExitCode;

use crate::lesson::{in_each_model, save, save_rgb, LessonOptions};
use crate::{lesson_dice, sheet, Failure};
use clap::Parser;
use scene::Choice;

/// Renders the lesson's two dice in the three shading models.
#[derive(Parser, Debug)]
#[command(about)]
pub struct Arguments {
    #[command(flatten)]
    options: LessonOptions,
    /// Size of each cell of the contact sheet, in pixels.
    #[arg(long, default_value_t = 300)]
    cell: u32,
}

fn run(arguments: &Arguments) -> Result<Vec<std::path::PathBuf>, Failure> {
    let options = &arguments.options;
    let (out, backend) = (&options.example.out, options.example.backend);
    let mut scene = lesson_dice::scene(options.style)?;
    options.apply(&mut scene);
    let mut written = Vec::new();
    for (shading, image) in in_each_model(&scene, backend)? {
        written.push(save(&image, out, &format!("dice_{}.png", shading.name()), scene.output.srgb)?);
    }
    scene.output.width = arguments.cell;
    scene.output.height = arguments.cell;
    let cells = vec![in_each_model(&scene, backend)?
        .into_iter()
        .map(|(_, i)| i.to_rgb8(scene.output.srgb))
        .collect()];
    let columns = ["flat", "Gouraud", "Phong"].map(String::from);
    let contact = sheet::contact_sheet(
        "ex_lighting_texture2: textures multiply the lit color",
        &columns,
        &["dice".to_string()],
        &cells,
    );
    written.push(save_rgb(&contact, out, "ex_lighting_texture2.png")?);
    Ok(written)
}

/// Runs the example with the process's arguments.
pub fn main() -> ExitCode {
    execute(Arguments::parse())
}

/// Runs the example with parsed `arguments`.
pub fn execute(arguments: Arguments) -> ExitCode {
    crate::run_example(|| run(&arguments))
}
