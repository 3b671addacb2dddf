//! Primitives with outward normals and uvs: the lesson's cubes and dice, spheres, plane, torus.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use crate::Mesh;

/// Per face of a unit cube: outward normal, and the two in-plane axes (`right`, `up`) that
/// give counter-clockwise winding seen from outside (`right × up = normal`).
const CUBE_FACES: [(Vec3, Vec3, Vec3); 6] = [
    (Vec3::Z, Vec3::X, Vec3::Y),         // Z+
    (Vec3::NEG_X, Vec3::NEG_Y, Vec3::Z), // X−
    (Vec3::NEG_Y, Vec3::X, Vec3::Z),     // Y−
    (Vec3::Y, Vec3::NEG_X, Vec3::Z),     // Y+
    (Vec3::X, Vec3::Y, Vec3::Z),         // X+
    (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y), // Z−
];

/// Builds a unit cube (side 1, centred at the origin), 4 vertices per face, with per-face
/// normals; `uv_of(face, corner)` gives the uv of each corner (corners in the order
/// (−right −up), (+right −up), (+right +up), (−right +up)).
fn cube_with(uv_of: impl Fn(usize, usize) -> Vec2) -> Mesh {
    let mut mesh = Mesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for (f, &(normal, right, up)) in CUBE_FACES.iter().enumerate() {
        debug_assert_eq!(right.cross(up), normal);
        let base = mesh.positions.len() as u32;
        for (k, (sr, su)) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)].into_iter().enumerate() {
            mesh.positions.push(normal * 0.5 + right * sr + up * su);
            normals.push(normal);
            uvs.push(uv_of(f, k));
        }
        mesh.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    mesh.normals = Some(normals);
    mesh.uvs = Some(uvs);
    mesh
}

/// The lesson's color-normals cube: unit cube centred at the origin, 24 vertices,
/// per-face normals, one vertex color.
#[must_use]
pub fn cube(color: Vec3) -> Mesh {
    let mut mesh =
        cube_with(|_, k| [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::ZERO][k]);
    mesh.colors = Some(vec![color; mesh.positions.len()]);
    mesh
}

/// The lesson's rainbow cube: 8 shared corners whose normals point along the corner
/// diagonals (±1/√3 each), colored (−,−,+) red, (+,−,+) green, (+,+,+) blue, (−,+,+) white,
/// (−,−,−) yellow, (+,−,−) cyan, (+,+,−) magenta, (−,+,−) white.
#[must_use]
pub fn rainbow_cube() -> Mesh {
    let corners = [
        (Vec3::new(-1.0, -1.0, 1.0), Vec3::new(1.0, 0.0, 0.0)),
        (Vec3::new(1.0, -1.0, 1.0), Vec3::new(0.0, 1.0, 0.0)),
        (Vec3::new(1.0, 1.0, 1.0), Vec3::new(0.0, 0.0, 1.0)),
        (Vec3::new(-1.0, 1.0, 1.0), Vec3::new(1.0, 1.0, 1.0)),
        (Vec3::new(-1.0, -1.0, -1.0), Vec3::new(1.0, 1.0, 0.0)),
        (Vec3::new(1.0, -1.0, -1.0), Vec3::new(0.0, 1.0, 1.0)),
        (Vec3::new(1.0, 1.0, -1.0), Vec3::new(1.0, 0.0, 1.0)),
        (Vec3::new(-1.0, 1.0, -1.0), Vec3::new(1.0, 1.0, 1.0)),
    ];
    Mesh {
        positions: corners.iter().map(|(p, _)| *p * 0.5).collect(),
        normals: Some(corners.iter().map(|(p, _)| *p / 3f32.sqrt()).collect()),
        // Each corner's uv: its (x, y) mapped to [0, 1], v down.
        uvs: Some(corners.iter().map(|(p, _)| Vec2::new(0.5 + 0.5 * p.x, 0.5 - 0.5 * p.y)).collect()),
        colors: Some(corners.iter().map(|(_, c)| *c).collect()),
        // Counter-clockwise from outside on every face.
        indices: vec![
            0, 1, 2, 2, 3, 0, // Z+
            4, 7, 6, 6, 5, 4, // Z−
            0, 3, 7, 7, 4, 0, // X−
            1, 5, 6, 6, 2, 1, // X+
            0, 4, 5, 5, 1, 0, // Y−
            3, 2, 6, 6, 7, 3, // Y+
        ],
        ..Mesh::default()
    }
}

/// Which cell of the lesson's dice atlas (2 columns × 3 rows, `v = 0` at the top) each face
/// shows: Z+ "1", X− "2", Y− "3", Y+ "4", X+ "5", Z− "6", as `(u0, v0)` of a ½ × ⅓ cell.
pub const DICE_CELLS: [(f32, f32); 6] =
    [(0.0, 0.0), (0.5, 0.0), (0.0, 1.0 / 3.0), (0.5, 1.0 / 3.0), (0.0, 2.0 / 3.0), (0.5, 2.0 / 3.0)];

/// The unit cube with the lesson's dice texture coordinates (see [`DICE_CELLS`]); each face
/// shows its cell upright when seen from outside with its `up` axis pointing up.
#[must_use]
pub fn dice() -> Mesh {
    cube_with(|face, corner| {
        let (u0, v0) = DICE_CELLS[face];
        let (du, dv) = (0.5, 1.0 / 3.0);
        // corner order (−r −u), (+r −u), (+r +u), (−r +u): the bottom of the cell is v0 + dv.
        match corner {
            0 => Vec2::new(u0, v0 + dv),
            1 => Vec2::new(u0 + du, v0 + dv),
            2 => Vec2::new(u0 + du, v0),
            _ => Vec2::new(u0, v0),
        }
    })
}

/// A UV sphere of radius 1: `segments` around z (≥ 3), `rings` from pole to pole (≥ 2).
/// The seam column is duplicated (u = 0 and u = 1) and each pole has one vertex per segment
/// (so each polar triangle has its own uv).
#[must_use]
pub fn sphere(segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut mesh = Mesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for ring in 0..=rings {
        let v = ring as f32 / rings as f32;
        let theta = v * PI; // from +z (north pole) down to −z
        for segment in 0..=segments {
            let u = segment as f32 / segments as f32;
            // Polar vertices sit at the middle of their segment's uv span.
            let u_at = if ring == 0 || ring == rings { (segment as f32 + 0.5) / segments as f32 } else { u };
            // The seam's last column repeats the first exactly (TAU would differ by an
            // ulp), so the sphere is closed by position.
            let phi = if segment == segments { 0.0 } else { u * TAU };
            let p = if ring == 0 {
                Vec3::Z
            } else if ring == rings {
                Vec3::NEG_Z
            } else {
                Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
            };
            mesh.positions.push(p);
            normals.push(p);
            uvs.push(Vec2::new(u_at, v));
        }
    }
    let row = segments + 1;
    for ring in 0..rings {
        for segment in 0..segments {
            let a = ring * row + segment;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            if ring != 0 {
                mesh.indices.extend([a, c, b]);
            }
            if ring != rings - 1 {
                mesh.indices.extend([b, c, d]);
            }
        }
    }
    mesh.normals = Some(normals);
    mesh.uvs = Some(uvs);
    mesh
}

/// An icosphere of radius 1: an icosahedron subdivided `subdivisions` times (≤ 8).
/// Uvs are spherical (`u` from the longitude, `v` from the latitude); the seam is not split.
#[must_use]
pub fn icosphere(subdivisions: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut positions: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut indices: Vec<u32> = vec![
        0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,
        9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1,
    ];
    for _ in 0..subdivisions.min(8) {
        let mut midpoints = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(indices.len() * 4);
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<Vec3>| -> u32 {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                positions.push(((positions[a as usize] + positions[b as usize]) * 0.5).normalize());
                positions.len() as u32 - 1
            })
        };
        for tri in indices.chunks(3) {
            let (a, b, c) = (tri[0], tri[1], tri[2]);
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            next.extend([a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca]);
        }
        indices = next;
    }
    let uvs = positions
        .iter()
        .map(|p| Vec2::new(0.5 + p.y.atan2(p.x) / TAU, p.z.clamp(-1.0, 1.0).acos() / PI))
        .collect();
    Mesh { normals: Some(positions.clone()), positions, uvs: Some(uvs), indices, ..Mesh::default() }
}

/// The square `[−1, 1]²` at `z = 0`, normal `+z`, split into `segments × segments` quads.
#[must_use]
pub fn plane(segments: u32) -> Mesh {
    let n = segments.max(1);
    let mut mesh = Mesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            mesh.positions.push(Vec3::new(2.0 * u - 1.0, 1.0 - 2.0 * v, 0.0));
            normals.push(Vec3::Z);
            uvs.push(Vec2::new(u, v));
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 1, a + n + 2);
            // rows go down in y: a (top-left), b (top-right), c (bottom-left)
            mesh.indices.extend([a, c, d, a, d, b]);
        }
    }
    mesh.normals = Some(normals);
    mesh.uvs = Some(uvs);
    mesh
}

/// A torus around z: tube centre at distance `major` from the axis, tube radius `minor`,
/// `segments` around the axis and `sides` around the tube (each ≥ 3), seams duplicated.
#[must_use]
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let (segments, sides) = (segments.max(3), sides.max(3));
    let mut mesh = Mesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for i in 0..=segments {
        let u = i as f32 / segments as f32;
        // The seams repeat the first row and column exactly, so the torus is closed by
        // position.
        let phi = if i == segments { 0.0 } else { u * TAU };
        let radial = Vec3::new(phi.cos(), phi.sin(), 0.0);
        for j in 0..=sides {
            let v = j as f32 / sides as f32;
            let theta = if j == sides { 0.0 } else { v * TAU };
            let normal = radial * theta.cos() + Vec3::Z * theta.sin();
            mesh.positions.push(radial * major + normal * minor);
            normals.push(normal);
            uvs.push(Vec2::new(u, v));
        }
    }
    let row = sides + 1;
    for i in 0..segments {
        for j in 0..sides {
            let a = i * row + j;
            let (b, c, d) = (a + 1, a + row, a + row + 1);
            mesh.indices.extend([a, c, d, a, d, b]);
        }
    }
    mesh.normals = Some(normals);
    mesh.uvs = Some(uvs);
    mesh
}

/// The analytic outward normal of [`torus`] at a point on it.
#[must_use]
pub fn torus_normal(major: f32, point: Vec3) -> Vec3 {
    let radial = Vec3::new(point.x, point.y, 0.0).normalize_or_zero();
    (point - radial * major).normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{face_normals, inconsistent_faces, signed_volume};

    /// Closed, consistently wound outward, and every vertex normal on the outside of its faces.
    fn check_closed_outward(mesh: &Mesh, volume: f64, tolerance: f64) {
        mesh.validate().unwrap();
        assert!(inconsistent_faces(mesh).is_empty());
        let v = signed_volume(mesh);
        assert!((v - volume).abs() <= tolerance, "volume {v}, expected {volume}");
        let faces = face_normals(mesh);
        let normals = mesh.normals.as_ref().unwrap();
        for (t, face) in faces.iter().enumerate() {
            for v in mesh.triangle(t) {
                if *face != Vec3::ZERO {
                    assert!(face.dot(normals[v]) > 0.0, "triangle {t}: normal disagrees with winding");
                }
            }
        }
        assert!(mesh.uvs.is_some());
        // Closed: every edge is shared by exactly two triangles (after welding by position).
        let canonical = crate::weld_positions(&mesh.positions, 1e-6);
        let mut edges = std::collections::HashMap::new();
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t).map(|i| canonical[i]);
            for (p, q) in [(a, b), (b, c), (c, a)] {
                if p != q {
                    *edges.entry((p.min(q), p.max(q))).or_insert(0) += 1;
                }
            }
        }
        assert!(edges.values().all(|&c| c == 2), "mesh is not closed");
    }

    #[test]
    fn cube_is_the_lessons() {
        let c = cube(Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(c.positions.len(), 24);
        assert_eq!(c.triangle_count(), 12);
        assert!(c.positions.iter().all(|p| p.abs() == Vec3::splat(0.5)));
        check_closed_outward(&c, 1.0, 1e-6);
        assert!(c.colors.unwrap().iter().all(|&k| k == Vec3::X));
    }

    #[test]
    fn rainbow_cube_corners() {
        let c = rainbow_cube();
        assert_eq!(c.positions.len(), 8);
        check_closed_outward(&c, 1.0, 1e-6);
        let colors = c.colors.as_ref().unwrap();
        let at = |p: Vec3| c.positions.iter().position(|&q| q == p * 0.5).unwrap();
        assert_eq!(colors[at(Vec3::new(-1.0, -1.0, 1.0))], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(colors[at(Vec3::new(1.0, 1.0, -1.0))], Vec3::new(1.0, 0.0, 1.0));
        assert_eq!(colors[at(Vec3::new(-1.0, -1.0, -1.0))], Vec3::new(1.0, 1.0, 0.0));
        for n in c.normals.unwrap() {
            approx::assert_relative_eq!(n.abs(), Vec3::splat(1.0 / 3f32.sqrt()), epsilon = 1e-6);
        }
    }

    #[test]
    fn dice_faces_show_their_numbers() {
        let d = dice();
        check_closed_outward(&d, 1.0, 1e-6);
        let normals = d.normals.as_ref().unwrap();
        let uvs = d.uvs.as_ref().unwrap();
        // face normal → (u range, v range) of its cell
        let expect = [
            (Vec3::Z, (0.0, 0.5), (0.0, 1.0 / 3.0)),
            (Vec3::NEG_X, (0.5, 1.0), (0.0, 1.0 / 3.0)),
            (Vec3::NEG_Y, (0.0, 0.5), (1.0 / 3.0, 2.0 / 3.0)),
            (Vec3::Y, (0.5, 1.0), (1.0 / 3.0, 2.0 / 3.0)),
            (Vec3::X, (0.0, 0.5), (2.0 / 3.0, 1.0)),
            (Vec3::NEG_Z, (0.5, 1.0), (2.0 / 3.0, 1.0)),
        ];
        for (normal, (u0, u1), (v0, v1)) in expect {
            let face: Vec<Vec2> = (0..24).filter(|&i| normals[i] == normal).map(|i| uvs[i]).collect();
            assert_eq!(face.len(), 4);
            let e = 1e-6;
            assert!(
                face.iter().all(|uv| uv.x >= u0 - e && uv.x <= u1 + e && uv.y >= v0 - e && uv.y <= v1 + e),
                "{normal}: {face:?}"
            );
        }
    }

    #[test]
    fn spheres_are_closed_and_round() {
        let s = sphere(32, 16);
        assert_eq!(s.triangle_count(), 2 * 32 * 15);
        check_closed_outward(&s, 4.0 / 3.0 * std::f64::consts::PI, 0.1);
        let ico = icosphere(3);
        assert_eq!(ico.triangle_count(), 20 * 64);
        check_closed_outward(&ico, 4.0 / 3.0 * std::f64::consts::PI, 0.05);
        for p in s.positions.iter().chain(&ico.positions) {
            assert!((p.length() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn torus_is_closed_and_normals_are_analytic() {
        let t = torus(1.0, 0.25, 24, 12);
        let volume = 2.0 * std::f64::consts::PI.powi(2) * 1.0 * 0.25f64.powi(2);
        // 12 sides inscribe the tube's circle: area × (12/2π)·sin(30°) = 0.955, and 24 segments
        // shorten the ring by 0.989: the polygonal volume is 5.6% below the analytic one.
        check_closed_outward(&t, volume * 0.944, 0.01);
        for (p, n) in t.positions.iter().zip(t.normals.as_ref().unwrap()) {
            approx::assert_relative_eq!(torus_normal(1.0, *p), *n, epsilon = 1e-5);
        }
    }

    #[test]
    fn plane_faces_plus_z() {
        let p = plane(4);
        p.validate().unwrap();
        assert_eq!(p.triangle_count(), 32);
        assert!(face_normals(&p).iter().all(|&n| (n - Vec3::Z).length() < 1e-6));
        assert!(p.positions.iter().all(|q| q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && q.z == 0.0));
    }
}
