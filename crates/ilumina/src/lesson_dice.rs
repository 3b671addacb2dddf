//! The lesson's `ex_lighting_texture2.py`: two textured dice (`dice.jpg` at x = +0.75,
//! `dice_blue.jpg` at x = −0.75) in flat, Gouraud and Phong (keys Q, W, E).

use scene::Scene;

use crate::lesson::Style;
use crate::Failure;

/// The lesson's two dice (`examples/scenes/ex_lighting_texture2.toml`), as the lesson builds
/// them or as ilumina's primitives.
pub fn scene(style: Style) -> Result<Scene, Failure> {
    let mut scene = crate::lesson::load_example_scene("ex_lighting_texture2.toml")?;
    style.apply(&mut scene);
    Ok(scene)
}
