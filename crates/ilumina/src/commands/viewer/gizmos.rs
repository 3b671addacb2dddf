//! The lines the viewer draws over the picture: the axes' length for a scene without its own,
//! and the lights' gizmos.

use glam::Vec3;
use scene::Scene;

/// The length of axes for a scene without its own: twice the largest coordinate of its
/// objects' world bounds, at least the lesson's 4.
pub fn axes_length(scene: &Scene) -> f32 {
    let extent = scene
        .objects
        .iter()
        .flat_map(|o| [o.model.transform_point3(o.bounds.0), o.model.transform_point3(o.bounds.1)])
        .map(|p| p.abs().max_element())
        .fold(0.0f32, f32::max);
    (2.0 * extent).max(4.0)
}

/// The lights drawn as small gizmos (unlit lines, light yellow): a star of three segments
/// at a point or spot light, the spot's axis, and an arrow along a directional light's
/// direction, pointing at the scene's centre. Sized by the scene's extent.
pub fn gizmos(scene: &Scene) -> Vec<scene::Line> {
    use lighting_math::Light;
    let (low, high) = scene.objects.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |b, o| {
        (b.0.min(o.model.transform_point3(o.bounds.0)), b.1.max(o.model.transform_point3(o.bounds.1)))
    });
    let (center, radius) = if low.cmple(high).all() && (high - low).is_finite() {
        ((low + high) * 0.5, ((high - low).length() * 0.5).max(1e-3))
    } else {
        (Vec3::ZERO, 1.0)
    };
    let color = Vec3::new(1.0, 0.85, 0.1);
    let line = |start: Vec3, end: Vec3| scene::Line { start, end, start_color: color, end_color: color };
    // A gizmo is about a tenth of the scene, and no smaller than a twentieth of its distance
    // to the scene (so that a far light still shows).
    let size = |p: Vec3| (radius * 0.1).max((p - center).length() * 0.05);
    let star = |p: Vec3, lines: &mut Vec<scene::Line>| {
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            lines.push(line(p - axis * size(p), p + axis * size(p)));
        }
    };
    let mut lines = Vec::new();
    for light in &scene.lights {
        match light {
            Light::Ambient(_) => {}
            Light::Point(point) => star(point.position, &mut lines),
            Light::Spot(spot) => {
                star(spot.position, &mut lines);
                lines.push(line(spot.position, spot.position + spot.direction * size(spot.position) * 4.0));
            }
            Light::Directional(directional) => {
                let d = directional.direction;
                let tip = center - d * radius * 1.3;
                let tail = tip - d * radius * 0.5;
                lines.push(line(tail, tip));
                let side = d.any_orthonormal_vector() * radius * 0.1;
                let back = tip - d * radius * 0.15;
                lines.push(line(tip, back + side));
                lines.push(line(tip, back - side));
            }
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lesson_scene() -> Scene {
        super::super::View::new(super::super::document::lesson_documents().unwrap(), false).scene(10, 10)
    }

    #[test]
    fn gizmos_mark_each_light_but_the_ambient() {
        let scene = lesson_scene();
        // One point light: a three-segment star at its position.
        let lines = gizmos(&scene);
        assert_eq!(lines.len(), 3);
        let middle = (lines[0].start + lines[0].end) * 0.5;
        assert!((middle - Vec3::new(-5.0, -5.0, 5.0)).length() < 1e-5);
    }
}
