//! The lesson's `ex_lighting.py`: the red, green, blue and yellow color-normals cubes and the
//! rainbow cube (keys 1–5), each in flat, Gouraud and Phong (keys Q, W, E).

use std::sync::Arc;

use glam::Vec3;
use scene::Scene;

use crate::lesson::Style;
use crate::Failure;

/// The five shapes, named as in the output files.
pub const SHAPES: [&str; 5] = ["red", "green", "blue", "yellow", "rainbow"];

/// The lesson's scene (`examples/scenes/ex_lighting.toml`) with each of the five cubes, as the
/// lesson builds them (`Style::Lesson`) or as ilumina's primitives (`Style::Ilumina`).
pub fn scenes(style: Style) -> Result<Vec<(&'static str, Scene)>, Failure> {
    let mut base = crate::lesson::load_example_scene("ex_lighting.toml")?;
    style.apply(&mut base);
    let colors = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, 1.0, 0.0)];
    Ok(SHAPES
        .iter()
        .enumerate()
        .map(|(i, &name)| {
            let mut scene = base.clone();
            let object = &mut scene.objects[0];
            if let Some(&color) = colors.get(i) {
                object.color = color;
            } else {
                object.mesh = Arc::new(match style {
                    Style::Lesson => mesh::lesson::rainbow_normals_cube(),
                    Style::Ilumina => mesh::primitives::rainbow_cube(),
                });
                object.color = Vec3::ONE;
                object.closed = mesh::is_closed(&object.mesh) && mesh::signed_volume(&object.mesh) > 0.0;
            }
            (name, scene)
        })
        .collect())
}
