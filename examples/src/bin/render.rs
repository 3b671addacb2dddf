//! `render SCENE.toml -o OUT.png`: see [`ilumina::commands::render`].

fn main() -> std::process::ExitCode {
    ilumina::commands::render::main()
}
