//! `tradeoff`: the speed/accuracy study; see [`ilumina::commands::tradeoff`].

fn main() -> std::process::ExitCode {
    ilumina::commands::tradeoff::main()
}
