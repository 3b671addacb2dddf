//! Wireframe mode draws triangle edges only: a subset of the solid render's pixels, lit the
//! same, and every pixel on a triangle edge of the plane's grid.

use std::path::Path;

#[test]
fn wireframe_draws_edges_only() {
    let text = "[output]\nwidth = 64\nheight = 64\nbackground = [0.0, 0.0, 0.0]\n[camera]\neye = [0.0, 0.0, 2.5]\n\
                [[lights]]\ntype = \"ambient\"\ncolor = [1.0, 1.0, 1.0]\n[[objects]]\nmesh = \"plane\"\nsegments = 2\n\
                [objects.material]\nambient = [1.0, 1.0, 1.0]\n";
    let mut scene = scene::parse_scene(text, Path::new("wire.toml")).unwrap();
    let solid = shading_cpu::render(&scene);
    scene.wireframe = true;
    let wire = shading_cpu::render(&scene);
    let covered = |image: &shading_cpu::Framebuffer| image.pixels.iter().filter(|p| p.x > 0.5).count();
    let (solid_count, wire_count) = (covered(&solid), covered(&wire));
    assert!(wire_count > 100, "{wire_count}");
    assert!(wire_count * 3 < solid_count, "wireframe {wire_count} vs solid {solid_count}");
    for (w, s) in wire.pixels.iter().zip(&solid.pixels) {
        if w.x > 0.5 {
            assert_eq!(w, s, "a wireframe pixel the solid render does not have");
        }
    }
    // The centre column x = 32 lies on the grid's middle edge (x = 0): it is drawn all along.
    let centre = (8..56).filter(|&y| wire.get(31, y).x > 0.5 || wire.get(32, y).x > 0.5).count();
    assert!(centre >= 46, "the middle edge has gaps: {centre} of 48 rows");
}

#[test]
fn axes_are_drawn_unlit_and_hidden_behind_surfaces() {
    let text =
        "[output]\nwidth = 64\nheight = 64\nbackground = [0.0, 0.0, 0.0]\n[camera]\neye = [3.0, 2.0, 4.0]\n\
                [[objects]]\nmesh = \"cube\"\nscale = 0.5\n[objects.material]\nambient = [0.0, 0.0, 0.0]\n";
    let mut scene = scene::parse_scene(text, Path::new("axes.toml")).unwrap();
    scene.lines = scene::axes(1.5);
    let image = shading_cpu::render(&scene);
    let count = |c: glam::Vec3| image.pixels.iter().filter(|&&p| p == c).count();
    // Each axis leaves the (black, unlit) cube and shows in its exact colour.
    for colour in [glam::Vec3::X, glam::Vec3::Y, glam::Vec3::Z] {
        assert!(count(colour) >= 10, "axis {colour} drew {} pixels", count(colour));
    }
    // Inside the cube the axes are hidden: the centre pixel (the origin) is the cube's.
    let (cx, cy) = (32, 32);
    assert_ne!(image.get(cx, cy), glam::Vec3::X);
}
