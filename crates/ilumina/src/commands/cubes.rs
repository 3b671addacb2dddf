//! The lesson's `ex_lighting.py` as a program: the five cubes × three shading models, as a
//! labelled contact sheet and one PNG per cell (`red_flat.png` … `rainbow_phong.png`), drawn
//! as the lesson's program draws them (`--style ilumina` for ilumina's own choices).

use std::process::ExitCode;

use crate::lesson::{in_each_model, save, save_rgb, LessonOptions};
use crate::{lesson_cubes, sheet, Failure};
use clap::Parser;
use scene::Choice;

/// Renders the lesson's cubes in flat, Gouraud and Phong shading.
#[derive(Parser, Debug)]
#[command(about)]
pub struct Arguments {
    #[command(flatten)]
    options: LessonOptions,
    /// Size of each cell of the contact sheet, in pixels.
    #[arg(long, default_value_t = 240)]
    cell: u32,
}

fn run(arguments: &Arguments) -> Result<Vec<std::path::PathBuf>, Failure> {
    let options = &arguments.options;
    let (out, backend) = (&options.example.out, options.example.backend);
    let mut cells = Vec::new();
    let mut written = Vec::new();
    for (name, mut scene) in lesson_cubes::scenes(options.style)? {
        options.apply(&mut scene);
        for (shading, image) in in_each_model(&scene, backend)? {
            written.push(save(&image, out, &format!("{name}_{}.png", shading.name()), scene.output.srgb)?);
        }
        scene.output.width = arguments.cell;
        scene.output.height = arguments.cell;
        cells.push(
            in_each_model(&scene, backend)?.into_iter().map(|(_, i)| i.to_rgb8(scene.output.srgb)).collect(),
        );
    }
    let columns = ["flat", "Gouraud", "Phong"].map(String::from);
    let rows = lesson_cubes::SHAPES.map(String::from);
    let title = "ex_lighting: one point light at (-5,-5,5), Ka 0.2, Kd (0.9,0.5,0.5), Ks 1, shininess 100";
    let contact = sheet::contact_sheet(title, &columns, &rows, &cells);
    written.push(save_rgb(&contact, out, "ex_lighting.png")?);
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
