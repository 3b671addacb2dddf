//! The lesson's `ex_lighting_texture2.py`; see [`ilumina::commands::dice`].

fn main() -> std::process::ExitCode {
    ilumina::commands::dice::main()
}
