//! `tradeoff`: the speed/accuracy study; see [`examples::commands::tradeoff`].

fn main() -> std::process::ExitCode {
    examples::commands::tradeoff::main()
}
