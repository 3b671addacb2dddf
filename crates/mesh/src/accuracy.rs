//! How close averaged vertex normals come to the analytic surface normal: the meshes
//! (including a deliberately irregular sphere) and the angle error measurement.

use glam::Vec3;

use crate::Mesh;

/// Mean and maximum angle, in degrees, between a mesh's normals and the analytic ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalError {
    /// Mean over vertices, degrees.
    pub mean_degrees: f64,
    /// Maximum over vertices, degrees.
    pub max_degrees: f64,
}

/// The angle error of `normals` against `analytic(position)` at every vertex.
pub fn normal_error(positions: &[Vec3], normals: &[Vec3], analytic: impl Fn(Vec3) -> Vec3) -> NormalError {
    let mut sum = 0.0;
    let mut max: f64 = 0.0;
    for (p, n) in positions.iter().zip(normals) {
        let exact = analytic(*p).as_dvec3().normalize_or_zero();
        let n = n.as_dvec3().normalize_or_zero();
        let angle = exact.cross(n).length().atan2(exact.dot(n)).to_degrees();
        sum += angle;
        max = max.max(angle);
    }
    NormalError { mean_degrees: sum / positions.len().max(1) as f64, max_degrees: max }
}

/// A small deterministic generator (xorshift64*) for reproducible irregular meshes.
#[derive(Clone, Debug)]
pub struct Random(pub u64);

impl Random {
    /// A uniform number in `[0, 1)`.
    pub fn next_f32(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32) / (1u32 << 24) as f32
    }
}

/// A unit sphere triangulated irregularly: the faces of `icosphere(3)` fan-split at random
/// interior points, in their own plane, over several rounds. The surface is the same
/// polyhedron, but vertices see faces of very different sizes and angles: the case where
/// the weighting scheme matters (angle weighting is invariant under such splits, uniform
/// weighting is not). Vertex normals are left out.
#[must_use]
pub fn irregular_sphere(seed: u64, rounds: u32) -> Mesh {
    let mut mesh = crate::primitives::icosphere(3);
    mesh.normals = None;
    mesh.uvs = None;
    let mut random = Random(seed | 1);
    for _ in 0..rounds {
        let mut indices = Vec::with_capacity(mesh.indices.len() * 2);
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t).map(|i| i as u32);
            if random.next_f32() < 0.5 {
                indices.extend([a, b, c]);
                continue;
            }
            // A random interior point (each barycentric weight at least 0.1, so no sliver
            // stands up off the surface), biased towards one corner: a non-uniform fan split.
            let (mut wa, mut wb) = (random.next_f32(), random.next_f32());
            if wa + wb > 1.0 {
                wa = 1.0 - wa;
                wb = 1.0 - wb;
            }
            let (wa, wb) = (0.1 + 0.7 * wa, 0.1 + 0.7 * wb);
            let wc = 1.0 - wa - wb;
            let p = mesh.positions[a as usize] * wa
                + mesh.positions[b as usize] * wb
                + mesh.positions[c as usize] * wc;
            let new = mesh.positions.len() as u32;
            mesh.positions.push(p);
            indices.extend([a, b, new, b, c, new, c, a, new]);
        }
        mesh.indices = indices;
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{vertex_normals, Weighting};

    #[test]
    fn irregular_sphere_is_valid_and_closed_outward() {
        let s = irregular_sphere(7, 3);
        s.validate().unwrap();
        assert!(crate::inconsistent_faces(&s).is_empty());
        assert!(crate::signed_volume(&s) > 4.0);
        assert!(s.triangle_count() > 1280 * 2);
    }

    #[test]
    fn angle_weighting_beats_uniform_on_the_irregular_sphere() {
        let s = irregular_sphere(7, 3);
        let error = |w| normal_error(&s.positions, &vertex_normals(&s, w), |p| p);
        let (uniform, angle, area) =
            (error(Weighting::Uniform), error(Weighting::Angle), error(Weighting::Area));
        assert!(angle.mean_degrees <= uniform.mean_degrees, "angle {angle:?} vs uniform {uniform:?}");
        // The maximum sits at inserted in-plane vertices, where every scheme gives the face
        // normal (equal up to summation rounding).
        assert!(angle.max_degrees <= uniform.max_degrees + 1e-3, "angle {angle:?} vs uniform {uniform:?}");
        // Area weighting is measured too (README table) but not bound: on fan splits it can
        // be worse or better than uniform.
        assert!(area.mean_degrees.is_finite());
    }

    #[test]
    fn error_of_exact_normals_is_zero() {
        let s = crate::primitives::sphere(16, 8);
        let e = normal_error(&s.positions, s.normals.as_ref().unwrap(), |p| p);
        assert!(e.max_degrees < 1e-3);
    }
}
