//! `render SCENE.toml -o OUT.png`: see [`examples::commands::render`].

fn main() -> std::process::ExitCode {
    examples::commands::render::main()
}
