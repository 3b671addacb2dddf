//! The lesson's `ex_lighting.py`: the red, green, blue and yellow colour-normals cubes and the
//! rainbow cube (keys 1–5), each in flat, Gouraud and Phong (keys Q, W, E).

use std::sync::Arc;

use glam::Vec3;
use scene::Scene;

use crate::Failure;

/// The five shapes, named as in the output files.
pub const SHAPES: [&str; 5] = ["red", "green", "blue", "yellow", "rainbow"];

/// The lesson's scene (`examples/scenes/ex_lighting.toml`) with each of the five cubes.
pub fn scenes() -> Result<Vec<(&'static str, Scene)>, Failure> {
    let base = crate::lesson::load_example_scene("ex_lighting.toml")?;
    let colours = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, 1.0, 0.0)];
    Ok(SHAPES
        .iter()
        .enumerate()
        .map(|(i, &name)| {
            let mut scene = base.clone();
            let object = &mut scene.objects[0];
            if let Some(&colour) = colours.get(i) {
                object.color = colour;
            } else {
                object.mesh = Arc::new(mesh::primitives::rainbow_cube());
                object.color = Vec3::ONE;
            }
            (name, scene)
        })
        .collect())
}
