//! What a pixel sees: the nearest triangle its centre's view ray meets, with the attributes
//! interpolated there as both renderers interpolate them (perspective-correct weights are the
//! ray's barycentric coordinates on the triangle), in `f64`.

use glam::{DVec2, DVec3};

use crate::{Object, Scene};

/// The surface at one pixel ([`Scene::pick`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pick {
    /// The object's index in [`Scene::objects`].
    pub object: usize,
    /// The part's index in its [`Object::parts`].
    pub part: usize,
    /// The mesh triangle.
    pub triangle: usize,
    /// Its vertices (mesh indices).
    pub corners: [usize; 3],
    /// The barycentric weights of the point: the perspective-correct interpolation weights.
    pub weights: [f64; 3],
    /// The corners in world coordinates.
    pub world_corners: [DVec3; 3],
    /// The corners' world normals (unit, or zero where the mesh has none).
    pub corner_normals: [DVec3; 3],
    /// The corners' surface colours `C` (vertex colours, else the object's colour).
    pub corner_colors: [DVec3; 3],
    /// The point, world coordinates.
    pub position: DVec3,
    /// The interpolated normal (not normalized), world coordinates.
    pub normal: DVec3,
    /// The interpolated surface colour.
    pub color: DVec3,
    /// The interpolated texture coordinates, where the mesh has them.
    pub uv: Option<DVec2>,
    /// Whether the triangle is a back face (clockwise on screen).
    pub back_facing: bool,
}

impl Scene {
    /// What pixel `(x, y)` of a `width × height` image of the scene sees at its centre
    /// (`x + 0.5, y + 0.5`, row 0 at the top): the nearest triangle between the near and far
    /// planes, or `None` (the background).
    #[must_use]
    pub fn pick(&self, width: u32, height: u32, x: u32, y: u32) -> Option<Pick> {
        let (origin, direction) = self.camera.ray(width, height, x as f64 + 0.5, y as f64 + 0.5);
        let eye = self.camera.eye.as_dvec3();
        let forward = (self.camera.target - self.camera.eye).as_dvec3().normalize_or_zero();
        let (near, far) = (self.camera.near as f64, self.camera.far as f64);
        let mut best: Option<(f64, Pick)> = None;
        for (o, object) in self.objects.iter().enumerate() {
            let model = object.model.as_dmat4();
            let world = |v: usize| model.transform_point3(object.mesh.positions[v].as_dvec3());
            for t in 0..object.mesh.triangle_count() {
                let corners = object.mesh.triangle(t);
                let p = corners.map(world);
                let Some((distance, weights)) = intersect(origin, direction, p) else { continue };
                let point = origin + direction * distance;
                let depth = (point - eye).dot(forward);
                if !(depth >= near && depth <= far) || best.as_ref().is_some_and(|(d, _)| *d <= distance) {
                    continue;
                }
                let back_facing = (p[1] - p[0]).cross(p[2] - p[0]).dot(eye - p[0]) < 0.0;
                best =
                    Some((distance, surface_at(object, (o, t), corners, (p, weights, point), back_facing)));
            }
        }
        best.map(|(_, pick)| pick)
    }
}

/// The pick of triangle `t` of `object` (index `o`) at `weights`.
fn surface_at(
    object: &Object,
    (o, t): (usize, usize),
    corners: [usize; 3],
    (p, weights, point): ([DVec3; 3], [f64; 3], DVec3),
    back_facing: bool,
) -> Pick {
    let mesh = &object.mesh;
    let normal_matrix = mesh::normal_matrix(object.model).as_dmat3();
    let corner_normals = corners.map(|v| {
        mesh.normals.as_ref().map_or(DVec3::ZERO, |n| (normal_matrix * n[v].as_dvec3()).normalize_or_zero())
    });
    let corner_colors = corners.map(|v| mesh.colors.as_ref().map_or(object.color, |c| c[v]).as_dvec3());
    let mix = |a: [DVec3; 3]| a[0] * weights[0] + a[1] * weights[1] + a[2] * weights[2];
    let uv = mesh.uvs.as_ref().map(|uvs| {
        let uv = corners.map(|v| uvs[v].as_dvec2());
        uv[0] * weights[0] + uv[1] * weights[1] + uv[2] * weights[2]
    });
    let index = 3 * t;
    let part = object.parts.iter().position(|part| part.indices.contains(&index)).unwrap_or(0);
    Pick {
        object: o,
        part,
        triangle: t,
        corners,
        weights,
        world_corners: p,
        corner_normals,
        corner_colors,
        position: point,
        normal: mix(corner_normals),
        color: mix(corner_colors),
        uv,
        back_facing,
    }
}

/// Where the ray `origin + s·direction` (`s ≥ 0`) meets triangle `p`, and the barycentric
/// weights there (Möller–Trumbore); `None` where it misses or runs in the triangle's plane.
fn intersect(origin: DVec3, direction: DVec3, p: [DVec3; 3]) -> Option<(f64, [f64; 3])> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let h = direction.cross(e2);
    let a = e1.dot(h);
    if !(a.abs() > 1e-300) {
        return None;
    }
    let f = 1.0 / a;
    let s = origin - p[0];
    let u = f * s.dot(h);
    let q = s.cross(e1);
    let v = f * direction.dot(q);
    // Edges included: a pixel centre exactly on a shared edge sees one of its triangles.
    if !(u >= 0.0 && v >= 0.0 && u + v <= 1.0) {
        return None;
    }
    let distance = f * e2.dot(q);
    (distance >= 0.0).then_some((distance, [1.0 - u - v, u, v]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centre_pixel_sees_the_cube_face_in_front() {
        let scene = crate::parse_scene(
            "[camera]\neye = [0.0, 0.0, 5.0]\n[[objects]]\nmesh = \"cube\"\n",
            std::path::Path::new("p.toml"),
        )
        .unwrap();
        let pick = scene.pick(64, 64, 32, 32).expect("the cube");
        assert!((pick.position.z - 0.5).abs() < 1e-9, "{pick:?}");
        assert!((pick.normal.normalize() - DVec3::Z).length() < 1e-9);
        assert!(!pick.back_facing);
        assert!((pick.weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(scene.pick(64, 64, 0, 0), None);
    }
}
