//! The lesson's `ex_lighting_texture2.py`; see [`examples::commands::ex_lighting_texture2`].

fn main() -> std::process::ExitCode {
    examples::commands::ex_lighting_texture2::main()
}
