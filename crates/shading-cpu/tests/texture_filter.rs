//! Texture filtering: `bilinear` (the lesson's `GL_LINEAR`, no mipmaps) aliases where a
//! texture is minified; `trilinear` (mipmapped) averages the texels a pixel covers.

use std::path::Path;

/// A plane seen at a grazing angle, textured with a fine checkerboard.
fn grazing_plane(filter: &str) -> scene::Scene {
    let text = format!(
        "texture_filter = \"{filter}\"\n[output]\nwidth = 96\nheight = 64\n\
         [camera]\neye = [0.0, -6.0, 0.6]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\n\
         [[lights]]\ntype = \"ambient\"\ncolor = [1.0, 1.0, 1.0]\n\
         [[objects]]\nmesh = \"plane\"\nscale = 4.0\n[objects.material]\nambient = [1.0, 1.0, 1.0]\n"
    );
    let mut scene = scene::parse_scene(&text, Path::new("plane.toml")).unwrap();
    // 256 × 256 checkerboard of 2-texel squares.
    let texels = (0..256 * 256)
        .map(|i| if ((i % 256) / 2 + (i / 256) / 2) % 2 == 0 { [255, 255, 255] } else { [0, 0, 0] })
        .collect();
    let texture = mesh::Texture::new(256, 256, texels).unwrap();
    scene.objects[0].parts[0].texture = Some(texture);
    scene
}

/// The spread of the far half of the plane (rows near the horizon): the mean absolute
/// difference between horizontal neighbours.
fn far_noise(image: &ilumina_shading_cpu::Framebuffer) -> f32 {
    let (mut sum, mut n) = (0.0, 0);
    for y in 20..32 {
        for x in 1..image.width() {
            let (a, b) = (image.get(x - 1, y), image.get(x, y));
            if a != image.get(0, 0) && b != image.get(0, 0) {
                sum += (a.x - b.x).abs();
                n += 1;
            }
        }
    }
    assert!(n > 100, "only {n} pixels on the far plane");
    sum / n as f32
}

#[test]
fn trilinear_filtering_removes_the_aliasing_bilinear_shows() {
    let bilinear = ilumina_shading_cpu::render(&grazing_plane("bilinear")).unwrap();
    let trilinear = ilumina_shading_cpu::render(&grazing_plane("trilinear")).unwrap();
    let (b, t) = (far_noise(&bilinear), far_noise(&trilinear));
    println!("far-plane neighbour difference: bilinear {b:.3}, trilinear {t:.3}");
    // Minified 2-texel checks alias to near-random black and white with bilinear; with
    // mipmaps they average to grey.
    assert!(b > 0.15, "bilinear shows no aliasing: {b}");
    assert!(t < b / 4.0, "trilinear {t} is not much smoother than bilinear {b}");
    // Near the eye (magnified) both filters are the same.
    for x in 0..96 {
        assert_eq!(bilinear.get(x, 63), trilinear.get(x, 63), "column {x} of the nearest row");
    }
}
