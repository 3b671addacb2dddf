//! The lesson's `ex_lighting.py`; see [`examples::commands::ex_lighting`].

fn main() -> std::process::ExitCode {
    examples::commands::ex_lighting::main()
}
