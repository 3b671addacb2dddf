//! The speed/accuracy study behind the `tradeoff` program: the configurations it sweeps,
//! the exact references, the error metrics, the Pareto front, and its three outputs
//! (`tradeoff.md`, `tradeoff.csv`, `tradeoff.png`).
//!
//! Every configuration renders one scene (`examples/scenes/tradeoff/`) and is compared with
//! an exact reference of the same camera, 16 samples a pixel (a 4×4 grid):
//! - the sphere: the analytic unit sphere, ray-cast in f64, shaded per sample with
//!   lighting-math in f64 at the exact point with the exact normal;
//! - the bunny: the CPU renderer's Phong in f64 on the angle-weighted normals, rendered at
//!   four times the size and averaged 4×4.
//!
//! The metrics run over the pixels both cover fully (the reference's 16 samples all hit, and
//! the render shows no background there), on colors clamped to `[0, 1]` as a display shows
//! them: RMSE over channels, the largest channel error, the 99th percentile of each pixel's
//! largest channel error, and the share of pixels off by more than 1/255 ("visible").
//!
//! One file a job: `sweep.rs` (what is rendered), `reference.rs` (the exact images),
//! `metrics.rs` (errors, the Pareto front, budgets) and `report.rs` (CSV, Markdown, plot).

mod metrics;
mod reference;
mod report;
mod sweep;

pub use metrics::{cheapest_within, errors, pareto_front, Errors, Filter, Metric, Row};
pub use reference::{mesh_reference, sphere_reference, Reference, REFERENCE_GRID};
pub use report::{csv, groups, markdown, parse_csv, plot, scene_label, CSV_HEADER, PANELS};
pub use sweep::{Backend, Config, Model, Scenes, Surface, Sweep, UNCOVERED};
