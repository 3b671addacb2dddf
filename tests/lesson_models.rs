//! The three columns of the lesson's sheet differ where the lesson says they should, on the
//! top face of each color cube (where the highlight is):
//! - flat is faceted: one color over the whole face;
//! - Gouraud smears the highlight: interpolating vertex colors puts the brightest pixel at a
//!   vertex of the face;
//! - Phong's highlight is round: its brightest pixel lies inside the face, far from corners;
//! - and each model differs measurably from the other two.

use glam::Vec4;
use ilumina_tests::{cast, pixel_ray};
use scene::{Scene, Shading};

const SIZE: u32 = 240;

/// Top-face pixels (hit triangle with a +z face normal, away from edges) and their brightness
/// (largest channel, so that every cube color counts alike).
fn top_face(scene: &Scene, image: &shading_cpu::Framebuffer) -> Vec<((u32, u32), f32)> {
    let mut pixels = Vec::new();
    let mesh = &scene.objects[0].mesh;
    let faces = mesh::face_normals(mesh);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (origin, direction) = pixel_ray(scene, x, y);
            if let Some(hit) = cast(scene, origin, direction) {
                if faces[hit.triangle].z > 0.99 && hit.weights.iter().all(|&w| w > 0.01) {
                    let c = image.get(x, y);
                    pixels.push(((x, y), c.max_element()));
                }
            }
        }
    }
    pixels
}

/// Screen positions of the top face's four corners.
fn corners(scene: &Scene) -> Vec<(f32, f32)> {
    let c = &scene.camera;
    let vp = c.projection(1.0) * c.view();
    [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]
        .iter()
        .map(|&(x, y)| {
            let p: Vec4 = vp * Vec4::new(x, y, 0.5, 1.0);
            let ndc = p.truncate() / p.w;
            ((ndc.x + 1.0) * 0.5 * SIZE as f32, (1.0 - ndc.y) * 0.5 * SIZE as f32)
        })
        .collect()
}

fn brightest(pixels: &[((u32, u32), f32)]) -> (u32, u32) {
    pixels.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0
}

fn distance_to_nearest(p: (u32, u32), corners: &[(f32, f32)]) -> f32 {
    corners
        .iter()
        .map(|&(cx, cy)| ((p.0 as f32 + 0.5 - cx).powi(2) + (p.1 as f32 + 0.5 - cy).powi(2)).sqrt())
        .fold(f32::INFINITY, f32::min)
}

#[test]
fn flat_faceted_gouraud_smeared_phong_round() {
    // What the lesson teaches of flat shading, one color per face, holds for ilumina's flat
    // shading at the centroid; the lesson's own program colors each triangle by its last
    // vertex, so its two triangles of a face differ (docs/lesson.md shows both).
    for (name, mut scene) in
        ilumina::lesson_cubes::scenes(ilumina::lesson::Style::Ilumina).unwrap().into_iter().take(4)
    {
        // The claims are about the shading: without the lesson's axes crossing the faces.
        scene.lines.clear();
        scene.output.width = SIZE;
        scene.output.height = SIZE;
        let images: Vec<_> = ilumina::lesson::in_each_model(&scene, ilumina::lesson::Backend::Cpu).unwrap();
        let faces: Vec<_> = images.iter().map(|(_, image)| top_face(&scene, image)).collect();
        let corners = corners(&scene);
        let (flat, gouraud, phong) = (&faces[0], &faces[1], &faces[2]);
        assert_eq!(images[0].0, Shading::Flat);
        assert!(flat.len() > 500, "{name}: top face has {} pixels", flat.len());
        // Flat: one color over the face (two triangles, each constant; the face is planar).
        let (low, high) = flat.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        assert!(high - low < 1e-5, "{name}: flat face varies by {}", high - low);
        // Gouraud: the brightest pixel sits at a vertex of the face (within 3 px).
        let g = distance_to_nearest(brightest(gouraud), &corners);
        assert!(g < 3.0, "{name}: Gouraud's brightest pixel is {g} px from a corner");
        // Phong: the brightest pixel is inside the face, well away from every corner.
        let p = distance_to_nearest(brightest(phong), &corners);
        assert!(p > 12.0, "{name}: Phong's brightest pixel is only {p} px from a corner");
        // And the three differ: mean absolute brightness difference over the face.
        let mean_difference = |a: &[((u32, u32), f32)], b: &[((u32, u32), f32)]| {
            a.iter().zip(b).map(|(x, y)| (x.1 - y.1).abs()).sum::<f32>() / a.len() as f32
        };
        let (fg, gp) = (mean_difference(flat, gouraud), mean_difference(gouraud, phong));
        println!("{name}: Gouraud peak {g:.1} px from a corner, Phong {p:.1} px; |flat−Gouraud| {fg:.3}, |Gouraud−Phong| {gp:.3}");
        assert!(fg > 0.02 && gp > 0.02, "{name}: models too alike ({fg}, {gp})");
    }
}
