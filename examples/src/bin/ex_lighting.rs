//! The lesson's `ex_lighting.py`; see [`ilumina::commands::cubes`].

fn main() -> std::process::ExitCode {
    ilumina::commands::cubes::main()
}
