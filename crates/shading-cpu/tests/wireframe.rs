//! Wireframe mode draws triangle edges only, as OpenGL's one-pixel lines: lit as the solid
//! render is, within half a pixel of the solid's covered area, and every pixel on a triangle
//! edge of the plane's grid.

use std::path::Path;

#[test]
fn wireframe_draws_edges_only() {
    let text = "[output]\nwidth = 64\nheight = 64\nbackground = [0.0, 0.0, 0.0]\n[camera]\neye = [0.0, 0.0, 2.5]\n\
                [[lights]]\ntype = \"ambient\"\ncolor = [1.0, 1.0, 1.0]\n[[objects]]\nmesh = \"plane\"\nsegments = 2\n\
                [objects.material]\nambient = [1.0, 1.0, 1.0]\n";
    let mut scene = scene::parse_scene(text, Path::new("wire.toml")).unwrap();
    let solid = ilumina_shading_cpu::render(&scene).unwrap();
    scene.wireframe = true;
    let wire = ilumina_shading_cpu::render(&scene).unwrap();
    let covered =
        |image: &ilumina_shading_cpu::Framebuffer| image.pixels().iter().filter(|p| p.x > 0.5).count();
    let (solid_count, wire_count) = (covered(&solid), covered(&wire));
    assert!(wire_count > 100, "{wire_count}");
    assert!(wire_count * 3 < solid_count, "wireframe {wire_count} vs solid {solid_count}");
    let lit = solid.pixels().iter().copied().find(|p| p.x > 0.5).unwrap();
    for y in 0..64i32 {
        for x in 0..64i32 {
            let w = wire.get(x as u32, y as u32);
            if w.x > 0.5 {
                // Ambient only: the same color everywhere on the plane (to rounding).
                assert!((w - lit).abs().max_element() < 1e-5, "({x}, {y}): {w} vs {lit}");
                // A line pixel's centre is within half a pixel of the edge: a neighbour (or
                // itself) is covered by the solid render.
                let near = (-1..=1).any(|dy| {
                    (-1..=1).any(|dx| {
                        let (nx, ny) = (x + dx, y + dy);
                        (0..64).contains(&nx)
                            && (0..64).contains(&ny)
                            && solid.get(nx as u32, ny as u32).x > 0.5
                    })
                });
                assert!(near, "({x}, {y}) is drawn far from the plane");
            }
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
    let image = ilumina_shading_cpu::render(&scene).unwrap();
    // Each axis leaves the (black, unlit) cube and shows in its own hue, from black at its
    // negative end to full color at its positive end.
    for axis in 0..3 {
        let hue = |p: &glam::Vec3| (0..3).all(|k| (k == axis) == (p[k] > 0.0)) && p.max_element() <= 1.0;
        let count = image.pixels().iter().filter(|p| hue(p)).count();
        assert!(count >= 10, "axis {axis} drew {count} pixels");
        let brightest = image.pixels().iter().filter(|p| hue(p)).map(|p| p[axis]).fold(0.0, f32::max);
        assert!(brightest > 0.6, "axis {axis} never gets bright: {brightest}");
    }
    // Inside the cube the axes are hidden: the centre pixel (the origin) is the cube's.
    let (cx, cy) = (32, 32);
    assert_ne!(image.get(cx, cy), glam::Vec3::X);
}
