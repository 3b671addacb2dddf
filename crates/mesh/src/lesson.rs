//! The lesson's own shapes, vertex for vertex and triangle for triangle: the color-normals
//! cube and the rainbow-normals cube of `grafica/basic_shapes.py`, and the dice of
//! `ex_lighting_texture2.py`.
//!
//! They differ from [`primitives::cube`](crate::primitives::cube),
//! [`primitives::rainbow_cube`](crate::primitives::rainbow_cube) and
//! [`primitives::dice`](crate::primitives::dice) in ways a picture shows:
//! - the vertex order of each triangle, which decides the color of a flat-shaded triangle
//!   taken from its last (provoking) vertex, as OpenGL's `flat` does;
//! - the diagonal each side face of the rainbow cube is split along (its colors are
//!   interpolated across that diagonal);
//! - the orientation of each dice face's atlas cell;
//! - the winding of the rainbow cube: its Z− face (triangles 4, 5, 6 and 6, 7, 4) is wound
//!   clockwise seen from outside, so that mesh is not [closed](crate::is_closed) and no
//!   renderer skips its back faces. The 24-vertex cube and the dice are wound outward.
//!
//! Texture coordinates follow the lesson's upload: `v = 0` is the image's first (top) row.

use glam::{Vec2, Vec3};

use crate::Mesh;

/// The lesson's triangles of its 24-vertex cubes (`createColorNormalsCube`, `createDice`):
/// faces Z+, Z−, X+, X−, Y+, Y−, four vertices each.
const FACE_INDICES: [u32; 36] = [
    0, 1, 2, 2, 3, 0, // Z+
    7, 6, 5, 5, 4, 7, // Z−
    8, 9, 10, 10, 11, 8, // X+
    15, 14, 13, 13, 12, 15, // X−
    19, 18, 17, 17, 16, 19, // Y+
    20, 21, 22, 22, 23, 20, // Y−
];

/// The 24 corners of the lesson's per-face cubes with their face normals, in its order.
fn face_vertices() -> (Vec<Vec3>, Vec<Vec3>) {
    let corners =
        |a: [f32; 3], b: [f32; 3], c: [f32; 3], d: [f32; 3]| [a, b, c, d].map(|p| Vec3::from_array(p) * 0.5);
    let faces = [
        (corners([-1., -1., 1.], [1., -1., 1.], [1., 1., 1.], [-1., 1., 1.]), Vec3::Z),
        (corners([-1., -1., -1.], [1., -1., -1.], [1., 1., -1.], [-1., 1., -1.]), Vec3::NEG_Z),
        (corners([1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]), Vec3::X),
        (corners([-1., -1., -1.], [-1., 1., -1.], [-1., 1., 1.], [-1., -1., 1.]), Vec3::NEG_X),
        (corners([-1., 1., -1.], [1., 1., -1.], [1., 1., 1.], [-1., 1., 1.]), Vec3::Y),
        (corners([-1., -1., -1.], [1., -1., -1.], [1., -1., 1.], [-1., -1., 1.]), Vec3::NEG_Y),
    ];
    let positions = faces.iter().flat_map(|(p, _)| *p).collect();
    let normals = faces.iter().flat_map(|(_, n)| [*n; 4]).collect();
    (positions, normals)
}

/// `createColorNormalsCube(r, g, b)`: the unit cube centred at the origin, 24 vertices with
/// per-face normals, every vertex of color `color`.
#[must_use]
pub fn color_normals_cube(color: Vec3) -> Mesh {
    let (positions, normals) = face_vertices();
    Mesh {
        colors: Some(vec![color; positions.len()]),
        positions,
        normals: Some(normals),
        indices: FACE_INDICES.to_vec(),
        ..Mesh::default()
    }
}

/// `createRainbowNormalsCube()`: 8 shared corners, each with the normal along its diagonal
/// (`±0.57735027` per axis, the lesson's rounding of 1/√3) and the lesson's color.
#[must_use]
pub fn rainbow_normals_cube() -> Mesh {
    let sq3 = 0.577_350_27;
    let corners: [([f32; 3], [f32; 3]); 8] = [
        ([-1., -1., 1.], [1., 0., 0.]),
        ([1., -1., 1.], [0., 1., 0.]),
        ([1., 1., 1.], [0., 0., 1.]),
        ([-1., 1., 1.], [1., 1., 1.]),
        ([-1., -1., -1.], [1., 1., 0.]),
        ([1., -1., -1.], [0., 1., 1.]),
        ([1., 1., -1.], [1., 0., 1.]),
        ([-1., 1., -1.], [1., 1., 1.]),
    ];
    Mesh {
        positions: corners.iter().map(|(p, _)| Vec3::from_array(*p) * 0.5).collect(),
        normals: Some(corners.iter().map(|(p, _)| Vec3::from_array(*p) * sq3).collect()),
        colors: Some(corners.iter().map(|(_, c)| Vec3::from_array(*c)).collect()),
        indices: vec![
            0, 1, 2, 2, 3, 0, //
            4, 5, 6, 6, 7, 4, //
            4, 5, 1, 1, 0, 4, //
            6, 7, 3, 3, 2, 6, //
            5, 6, 2, 2, 1, 5, //
            7, 4, 0, 0, 3, 7,
        ],
        ..Mesh::default()
    }
}

/// `createDice()` of `ex_lighting_texture2.py`: the 24-vertex cube with the texture
/// coordinates of the dice atlas (2 columns × 3 rows): Z+ shows 1, Z− 6, X+ 5, X− 2, Y+ 4,
/// Y− 3, each cell oriented as the lesson maps it.
#[must_use]
pub fn dice() -> Mesh {
    let (positions, normals) = face_vertices();
    let (third, two_thirds) = (1.0 / 3.0, 2.0 / 3.0);
    let uvs: [[f32; 2]; 24] = [
        [0.0, third],
        [0.5, third],
        [0.5, 0.0],
        [0.0, 0.0], // Z+: 1
        [0.5, 1.0],
        [1.0, 1.0],
        [1.0, two_thirds],
        [0.5, two_thirds], // Z−: 6
        [0.0, 1.0],
        [0.5, 1.0],
        [0.5, two_thirds],
        [0.0, two_thirds], // X+: 5
        [0.5, third],
        [1.0, third],
        [1.0, 0.0],
        [0.5, 0.0], // X−: 2
        [0.5, two_thirds],
        [1.0, two_thirds],
        [1.0, third],
        [0.5, third], // Y+: 4
        [0.0, two_thirds],
        [0.5, two_thirds],
        [0.5, third],
        [0.0, third], // Y−: 3
    ];
    Mesh {
        positions,
        normals: Some(normals),
        uvs: Some(uvs.iter().map(|&uv| Vec2::from_array(uv)).collect()),
        indices: FACE_INDICES.to_vec(),
        ..Mesh::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cubes_are_valid_unit_cubes() {
        for mesh in [color_normals_cube(Vec3::X), rainbow_normals_cube(), dice()] {
            mesh.validate().unwrap();
            assert_eq!(mesh.triangle_count(), 12);
            assert_eq!(mesh.bounds(), Some((Vec3::splat(-0.5), Vec3::splat(0.5))));
        }
    }

    #[test]
    fn face_normals_point_out_of_their_faces() {
        let mesh = color_normals_cube(Vec3::ONE);
        let normals = mesh.normals.as_ref().unwrap();
        for (p, n) in mesh.positions.iter().zip(normals) {
            // On the face with normal n, the coordinate along n is +0.5.
            assert_eq!(p.dot(*n), 0.5, "{p} {n}");
        }
    }

    #[test]
    fn only_the_rainbow_cube_is_wound_inconsistently() {
        for mesh in [color_normals_cube(Vec3::ONE), dice()] {
            assert!(crate::is_closed(&mesh) && crate::signed_volume(&mesh) > 0.0);
        }
        // Its Z− face (triangles 2 and 3) is wound inward.
        let rainbow = rainbow_normals_cube();
        assert_eq!(crate::inconsistent_faces(&rainbow), vec![2, 3]);
        assert!(!crate::is_closed(&rainbow));
    }

    #[test]
    fn the_rainbow_cube_shares_its_eight_corners() {
        let mesh = rainbow_normals_cube();
        assert_eq!(mesh.vertex_count(), 8);
        // The X+ face is split along the diagonal from corner 5 (+,−,−) to corner 2 (+,+,+).
        assert_eq!(&mesh.indices[24..30], &[5, 6, 2, 2, 1, 5]);
    }

    #[test]
    fn each_dice_face_maps_one_atlas_cell() {
        let mesh = dice();
        let uvs = mesh.uvs.as_ref().unwrap();
        for face in 0..6 {
            let cell = &uvs[4 * face..4 * face + 4];
            let (low, high) = cell.iter().fold((Vec2::ONE, Vec2::ZERO), |(l, h), &uv| (l.min(uv), h.max(uv)));
            assert!((high - low - Vec2::new(0.5, 1.0 / 3.0)).abs().max_element() < 1e-6, "face {face}");
        }
    }
}
