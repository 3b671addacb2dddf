//! `viewer`: the interactive viewer; see [`examples::commands::viewer`].

fn main() -> std::process::ExitCode {
    examples::commands::viewer::main()
}
