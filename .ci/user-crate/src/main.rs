//! The lesson's red cube from code, with the CPU renderer alone; a zero width and a size past
//! the memory budget are errors, not panics.
use ilumina_shading_cpu::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let light = PointLight::at(Vec3::new(-5.0, -5.0, 5.0))
        .with_colors(LightColors::all(Vec3::ONE))
        .attenuated(0.0001, 0.03, 0.01)
        .validated()?;
    let material = Material { ka: Vec3::splat(0.2), kd: Vec3::new(0.9, 0.5, 0.5), ..Material::default() };
    let cube = Scene::builder()
        .size(320, 240)
        .camera(Camera::looking_at(Vec3::new(2.1, 2.1, 2.0), Vec3::ZERO).with_up(Vec3::Z))
        .light(light)
        .object(Object::new(mesh::primitives::cube(Vec3::X), material, Mat4::IDENTITY));
    let image = render(&cube.clone().build()?)?;
    image.to_rgb8(false).save("red_cube.png")?;
    let zero = cube.clone().size(0, 240).build().map(|_| ()).unwrap_err();
    let mut huge = cube.build()?;
    (huge.output.width, huge.output.height) = (30_000, 30_000);
    let past = render(&huge).map(|_| ()).unwrap_err();
    let centre = image.get(160, 120);
    assert!(centre.x > 0.1 && centre.y == 0.0 && centre.z == 0.0, "not red: {centre}");
    println!("red_cube.png written; {zero}; {past}");
    Ok(())
}
