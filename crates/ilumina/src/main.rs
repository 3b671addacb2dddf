//! `ilumina`: the workspace's programs as one command, `ilumina render`, `ilumina view`,
//! `ilumina tradeoff` and `ilumina lesson cubes|dice`, with `ilumina completions SHELL` and
//! `ilumina man` written on request. Each subcommand takes exactly the flags of the program of
//! the same name (`ilumina::commands`).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};
use ilumina::commands::{cubes, dice, render, tradeoff, viewer};

const EXAMPLES: &str = "\
Examples:
  ilumina render model.glb -o out.png                  a model file, framed and lit
  ilumina render scene.toml -o out.png --shading adaptive --size 1920x1080
  ilumina render model.obj -o out.png --write-scene model.toml
  ilumina view scene.toml                              the interactive viewer
  ilumina tradeoff --quick --out study                 the speed/accuracy study
  ilumina lesson cubes --out out                       the lesson's ex_lighting.py
  ilumina completions bash > ~/.local/share/bash-completion/completions/ilumina
  ilumina man --out man/                               ilumina.1 and a page per subcommand";

/// Classic local illumination: the Phong lighting model in flat, Gouraud, Phong and adaptive
/// shading, on the CPU and the GPU.
#[derive(Parser, Debug)]
#[command(name = "ilumina", version, after_help = EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene file or a model file to a PNG or EXR image.
    Render(render::Arguments),
    /// Open the interactive viewer.
    View(viewer::Arguments),
    /// Measure time against error for every shading model, tessellation and backend.
    Tradeoff(tradeoff::Arguments),
    /// The lesson's two programs.
    #[command(subcommand)]
    Lesson(Lesson),
    /// Print a shell's completion script for ilumina.
    Completions {
        /// bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// Write ilumina's man pages (ilumina.1 and one per subcommand) into a folder, or ilumina.1
    /// to standard output.
    Man {
        /// The folder for the pages.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

#[derive(Subcommand, Debug)]
enum Lesson {
    /// ex_lighting.py: the five cubes in flat, Gouraud and Phong shading.
    Cubes(cubes::Arguments),
    /// ex_lighting_texture2.py: the two textured dice.
    Dice(dice::Arguments),
}

fn man(out: Option<PathBuf>) -> std::io::Result<()> {
    let command = Cli::command();
    let Some(out) = out else {
        return clap_mangen::Man::new(command).render(&mut std::io::stdout().lock());
    };
    std::fs::create_dir_all(&out)?;
    clap_mangen::generate_to(command, &out)
}

fn main() -> ExitCode {
    ilumina::quiet_gpu_probe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            // Help and version are successes; a usage error is bad input (exit 2).
            return if e.use_stderr() { ExitCode::from(2) } else { ExitCode::SUCCESS };
        }
    };
    match cli.command {
        Command::Render(arguments) => render::execute(arguments),
        Command::View(arguments) => viewer::execute(arguments),
        Command::Tradeoff(arguments) => tradeoff::execute(arguments),
        Command::Lesson(Lesson::Cubes(arguments)) => cubes::execute(arguments),
        Command::Lesson(Lesson::Dice(arguments)) => dice::execute(arguments),
        Command::Completions { shell } => {
            let mut command = Cli::command();
            // Into memory first: clap_complete panics on a write error, and a reader that
            // stops early (`| head`) closes the pipe.
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut command, "ilumina", &mut script);
            let mut stdout = std::io::stdout().lock();
            match stdout.write_all(&script).and_then(|()| stdout.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    ilumina::complain(&format!("error: cannot write the completions: {e}"));
                    ExitCode::from(1)
                }
            }
        }
        Command::Man { out } => match man(out) {
            Ok(()) => ExitCode::SUCCESS,
            // A reader that stopped early (`| head`): nothing is wrong.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(e) => {
                ilumina::complain(&format!("error: cannot write the man pages: {e}"));
                ExitCode::from(1)
            }
        },
    }
}
