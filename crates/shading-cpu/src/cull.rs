//! Which faces a frame may skip without changing a pixel.

use glam::DMat4;
use scene::{Cull, Scene};

use crate::raster::CullFace;

/// Which faces of `object` the frame skips: back faces where the scene culls them; and,
/// where it does not, the back faces of a closed mesh ([`scene::Object::closed`]) seen from
/// outside its bounding box with the box wholly beyond the near plane. Those are hidden
/// behind the mesh's own front faces (every ray from the eye enters the mesh before it
/// leaves), so skipping them changes no pixel but halves the rasterization; a mirroring
/// model matrix turns them into counter-clockwise ones. Never in wireframe, where hidden
/// edges show.
pub(crate) fn culling(scene: &Scene, object: &scene::Object, view: DMat4) -> CullFace {
    if scene.cull == Cull::Back {
        return CullFace::Back;
    }
    if scene.wireframe || !object.closed {
        return CullFace::None;
    }
    let model = object.model.as_dmat4();
    let determinant = model.determinant();
    if !(determinant.abs() > 0.0) || !determinant.is_finite() {
        return CullFace::None;
    }
    let (low, high) = (object.bounds.0.as_dvec3(), object.bounds.1.as_dvec3());
    let corners = (0..8).map(|i| {
        let pick = |bit: usize, l: f64, h: f64| if i & bit == 0 { l } else { h };
        model.transform_point3(glam::DVec3::new(
            pick(1, low.x, high.x),
            pick(2, low.y, high.y),
            pick(4, low.z, high.z),
        ))
    });
    let (mut world_low, mut world_high) = (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY);
    let near = scene.camera.near as f64;
    for corner in corners {
        world_low = world_low.min(corner);
        world_high = world_high.max(corner);
        // View space looks down −z: the corner must lie beyond the near plane.
        if !(-view.transform_point3(corner).z > near * (1.0 + 1e-6)) {
            return CullFace::None;
        }
    }
    let margin = (world_high - world_low).length() * 1e-6;
    let eye = scene.camera.eye.as_dvec3();
    let inside = eye.cmpge(world_low - margin).all() && eye.cmple(world_high + margin).all();
    if inside || !(world_high - world_low).is_finite() {
        return CullFace::None;
    }
    if determinant > 0.0 {
        CullFace::Back
    } else {
        CullFace::Front
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const OBJECTS: &str = "[[objects]]\nmesh = \"sphere\"\nsegments = 24\nrings = 12\ntranslate = [-0.8, 0.0, 0.0]\n\
         [[objects]]\nmesh = \"torus\"\ntranslate = [0.9, 0.3, -0.5]\nscale = [0.6, -0.6, 0.6]\n\
         [[objects]]\nmesh = \"plane\"\ntranslate = [0.0, -1.0, 0.0]\nrotate = [1.0, 0.0, 0.0, -90.0]\nscale = 3.0\n";

    #[test]
    fn culling_applies_only_where_it_is_safe() {
        let text = format!("[camera]\neye = [0.0, 0.5, 4.0]\n{OBJECTS}");
        let s = scene::parse_scene(&text, std::path::Path::new("inline.toml")).unwrap();
        let view = s.camera.view_f64();
        // The sphere is closed, the torus closed and mirrored (scale y < 0), the plane open.
        assert_eq!(culling(&s, &s.objects[0], view), CullFace::Back);
        assert_eq!(culling(&s, &s.objects[1], view), CullFace::Front);
        assert_eq!(culling(&s, &s.objects[2], view), CullFace::None);
        let mut wire = s.clone();
        wire.wireframe = true;
        assert_eq!(culling(&wire, &wire.objects[0], view), CullFace::None);
        // From inside the sphere's box.
        let mut inside = s.clone();
        inside.camera.eye = glam::Vec3::new(-0.8, 0.0, 0.2);
        inside.camera.target = glam::Vec3::new(-0.8, 0.0, -1.0);
        let view = inside.camera.view_f64();
        assert_eq!(culling(&inside, &inside.objects[0], view), CullFace::None);
    }
}
