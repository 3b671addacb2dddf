//! The programs' bodies, one module each: `render`, `tradeoff`, `viewer` and the lesson's two
//! examples. Each has its `Arguments` (clap), `execute` and `main`; the workspace's binaries of
//! the same names call `main`, and the `ilumina` command (`crates/ilumina`) calls `execute` from
//! its subcommands.

pub mod cubes;
pub mod dice;
pub mod render;
pub mod tradeoff;
pub mod viewer;
