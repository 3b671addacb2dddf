//! The fast paths give the image the plain ones give: the 8-bit target quantizes in the
//! shading pass exactly as `to_rgb8` does, and skipping the hidden back faces of closed
//! meshes changes no pixel.

use std::path::Path;

use ilumina_shading_cpu::{Framebuffer, RenderOptions, Renderer, Rgba8Framebuffer};

fn scene(body: &str) -> scene::Scene {
    let text = format!(
        "[output]\nwidth = 96\nheight = 72\nbackground = [0.1, 0.2, 0.3]\n\
         [[lights]]\ntype = \"ambient\"\ncolor = [0.2, 0.2, 0.2]\n\
         [[lights]]\ntype = \"point\"\nposition = [2.0, 3.0, 4.0]\nattenuation = [1.0, 0.05, 0.01]\n\
         [[lights]]\ntype = \"spot\"\nposition = [0.0, 0.0, 4.0]\ndirection = [0.0, 0.0, -1.0]\ncutoff = 30.0\n\
         [[lights]]\ntype = \"directional\"\ndirection = [-1.0, -1.0, -1.0]\ndiffuse = [0.3, 0.3, 0.3]\n{body}"
    );
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/assets/inline.toml");
    scene::parse_scene(&text, &base).unwrap()
}

const OBJECTS: &str = "[[objects]]\nmesh = \"sphere\"\nsegments = 24\nrings = 12\ntranslate = [-0.8, 0.0, 0.0]\n\
     [objects.material]\nshininess = 24.0\n\
     [[objects]]\nmesh = \"torus\"\ntranslate = [0.9, 0.3, -0.5]\nscale = [0.6, -0.6, 0.6]\n\
     [objects.material]\nshininess = 7.5\n\
     [[objects]]\nmesh = \"plane\"\ntranslate = [0.0, -1.0, 0.0]\nrotate = [1.0, 0.0, 0.0, -90.0]\nscale = 3.0\n";

fn float_then_quantized(scene: &scene::Scene) -> Vec<u8> {
    let image: Framebuffer = Renderer::new().render(scene).unwrap();
    image.to_rgb8(scene.output.srgb).into_raw()
}

fn eight_bit(scene: &scene::Scene) -> Vec<u8> {
    let mut image = Rgba8Framebuffer::default();
    Renderer::new().render_rgba8_into(scene, &mut image).unwrap();
    assert_eq!((image.width(), image.height()), (scene.output.width, scene.output.height));
    image.to_rgb8().into_raw()
}

#[test]
fn the_8_bit_target_matches_quantizing_the_float_image() {
    for shading in [scene::Shading::Flat, scene::Shading::Gouraud, scene::Shading::Phong] {
        for (srgb, samples, wireframe, lines) in [
            (false, 1, false, false),
            (true, 1, false, true),
            (false, 4, false, false),
            (false, 1, true, true),
        ] {
            let mut s = scene(OBJECTS);
            s.shading = shading;
            s.output.srgb = srgb;
            s.output.samples = samples;
            s.wireframe = wireframe;
            if lines {
                s.lines = scene::axes(1.5);
            }
            assert_eq!(
                eight_bit(&s),
                float_then_quantized(&s),
                "{shading:?} srgb {srgb} samples {samples} wireframe {wireframe}"
            );
        }
    }
}

#[test]
fn the_8_bit_target_matches_with_a_texture() {
    let s = scene(
        "[[objects]]\nmesh = \"cube\"\ntexture = \"textures/dice.jpg\"\nrotate = [1.0, 1.0, 0.0, 35.0]\n",
    );
    for shading in [scene::Shading::Flat, scene::Shading::Gouraud, scene::Shading::Phong] {
        let mut s = s.clone();
        s.shading = shading;
        assert_eq!(eight_bit(&s), float_then_quantized(&s), "{shading:?}");
    }
}

/// Renders with and without the hidden back faces and counts the pixels that differ.
fn hidden_face_difference(s: &scene::Scene) -> usize {
    let culled = Renderer::new().render(s).unwrap();
    let mut all = Renderer::with_options(RenderOptions::default().with_hidden_faces(true)).unwrap();
    let drawn = all.render(s).unwrap();
    culled.pixels().iter().zip(drawn.pixels()).filter(|(a, b)| a != b).count()
}

#[test]
fn skipping_hidden_back_faces_changes_nothing_visible() {
    let cameras = [
        "[camera]\neye = [0.0, 0.5, 4.0]\n",
        "[camera]\neye = [3.0, 2.0, 2.0]\nfov_y = 70.0\n",
        // The eye inside the sphere: its back faces are what it sees (no culling then).
        "[camera]\neye = [-0.8, 0.0, 0.2]\ntarget = [-0.8, 0.0, -1.0]\n",
        // The near plane cuts the sphere open: no culling either.
        "[camera]\neye = [-0.8, 0.0, 1.3]\ntarget = [-0.8, 0.0, 0.0]\nnear = 0.5\n",
    ];
    for camera in cameras {
        for shading in [scene::Shading::Flat, scene::Shading::Gouraud, scene::Shading::Phong] {
            let mut s = scene(&format!("{camera}{OBJECTS}"));
            s.shading = shading;
            let differing = hidden_face_difference(&s);
            // A silhouette tie could flip a pixel in principle; none does in these views.
            assert_eq!(differing, 0, "{camera} {shading:?}: {differing} pixels differ");
        }
    }
}
