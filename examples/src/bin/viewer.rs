//! `viewer`: the interactive viewer; see [`ilumina::commands::viewer`].

fn main() -> std::process::ExitCode {
    ilumina::commands::viewer::main()
}
