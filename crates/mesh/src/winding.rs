//! Winding: find faces wound against their neighbours, and orient a mesh consistently
//! (outward, for a closed mesh).

use std::collections::VecDeque;

use rustc_hash::FxHashMap;

use crate::normals::{weld_exact, weld_positions, weld_within};
use crate::Mesh;

/// Directed edges of each triangle, keyed by welded vertex ids.
fn edges(mesh: &Mesh, canonical: &[u32], t: usize) -> [(u32, u32); 3] {
    let [a, b, c] = mesh.triangle(t).map(|v| canonical[v]);
    [(a, b), (b, c), (c, a)]
}

/// Triangles' neighbours across each shared edge, with whether the two agree in winding
/// (a consistently wound pair traverses the shared edge in opposite directions).
fn adjacency(mesh: &Mesh) -> Vec<Vec<(usize, bool)>> {
    let canonical = weld_positions(&mesh.positions, 0.0);
    let mut by_edge: FxHashMap<(u32, u32), Vec<(usize, bool)>> = FxHashMap::default();
    for t in 0..mesh.triangle_count() {
        for (a, b) in edges(mesh, &canonical, t) {
            if a == b {
                continue;
            }
            let key = (a.min(b), a.max(b));
            by_edge.entry(key).or_default().push((t, a < b));
        }
    }
    let mut neighbours = vec![Vec::new(); mesh.triangle_count()];
    for faces in by_edge.values() {
        for (i, &(t, forward_t)) in faces.iter().enumerate() {
            for &(u, forward_u) in faces.iter().skip(i + 1) {
                let consistent = forward_t != forward_u;
                neighbours[t].push((u, consistent));
                neighbours[u].push((t, consistent));
            }
        }
    }
    neighbours
}

/// Triangles whose winding disagrees with the majority of their connected component
/// (empty for a consistently wound mesh).
///
/// ```
/// let cube = ilumina_mesh::primitives::cube(ilumina_mesh::glam::Vec3::ONE);
/// assert!(ilumina_mesh::inconsistent_faces(&cube).is_empty());
/// ```
#[must_use]
pub fn inconsistent_faces(mesh: &Mesh) -> Vec<usize> {
    let flips = orientation_flips(mesh);
    flips.iter().enumerate().filter(|(_, &f)| f).map(|(t, _)| t).collect()
}

/// For each triangle, whether flipping it makes its component consistent (choosing, per
/// component, the orientation that flips fewer faces).
fn orientation_flips(mesh: &Mesh) -> Vec<bool> {
    let neighbours = adjacency(mesh);
    let n = mesh.triangle_count();
    let mut flip = vec![false; n];
    let mut seen = vec![false; n];
    for start in 0..n {
        if seen[start] {
            continue;
        }
        let mut component = vec![start];
        let mut queue = VecDeque::from([start]);
        seen[start] = true;
        while let Some(t) = queue.pop_front() {
            for &(u, consistent) in &neighbours[t] {
                if !seen[u] {
                    seen[u] = true;
                    flip[u] = if consistent { flip[t] } else { !flip[t] };
                    component.push(u);
                    queue.push_back(u);
                }
            }
        }
        let flipped = component.iter().filter(|&&t| flip[t]).count();
        if 2 * flipped > component.len() {
            for &t in &component {
                flip[t] = !flip[t];
            }
        }
    }
    flip
}

/// Positions closer than this fraction of a mesh's bounding-box diagonal are joined by
/// [`is_closed`]. A crack that narrow is below the rasterizer's 1/256-pixel snapping in any
/// view where the mesh is under 3,900 pixels across.
pub const CLOSED_TOLERANCE: f32 = 1.0e-6;

/// Whether the mesh is closed and consistently wound: every edge is shared by exactly two
/// triangles that traverse it in opposite directions. Vertices are compared by position, so
/// split normals and uv seams count as joined; a mesh that is open so is checked again with
/// positions closer than [`CLOSED_TOLERANCE`] of the mesh's size as one (a seam written as
/// `-0` and `2.4e-17` is closed). Triangles with two joined corners are ignored (they have no
/// area). Such a
/// mesh seen from outside hides its back faces behind its front faces, which renderers use
/// to skip them.
///
/// ```
/// use ilumina_mesh::glam::Vec3;
/// assert!(ilumina_mesh::is_closed(&ilumina_mesh::primitives::cube(Vec3::ONE)));
/// assert!(!ilumina_mesh::is_closed(&ilumina_mesh::primitives::plane(1)));
/// ```
#[must_use]
pub fn is_closed(mesh: &Mesh) -> bool {
    if !mesh.positions.iter().all(|p| p.is_finite()) {
        return false;
    }
    if mesh.triangle_count() == 0 {
        return false;
    }
    // Equal positions first: closed with them is closed (and most meshes are). Only a mesh
    // open with them is welded within the tolerance, which costs a grid search.
    let exact = weld_exact(&mesh.positions);
    if closed_with(mesh, &exact) {
        return true;
    }
    let size = mesh.bounds().map_or(0.0, |(low, high)| (high - low).length());
    let tolerance = size * CLOSED_TOLERANCE;
    tolerance > 0.0 && closed_with(mesh, &weld_within(&mesh.positions, exact, tolerance))
}

/// Whether, with vertices joined as `canonical` says, every edge of a triangle with three
/// distinct corners is traversed once in each direction. The edges are bucketed by their lower
/// vertex (a counting sort: no hashing), each bucket checked on its own.
fn closed_with(mesh: &Mesh, canonical: &[u32]) -> bool {
    let n = mesh.positions.len();
    let usable = |t: usize| {
        let e = edges(mesh, canonical, t);
        (!e.iter().any(|&(a, b)| a == b)).then_some(e)
    };
    let mut start = vec![0u32; n + 1];
    for t in 0..mesh.triangle_count() {
        if let Some(e) = usable(t) {
            for (a, b) in e {
                start[a.min(b) as usize + 1] += 1;
            }
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let total = start[n] as usize;
    if total == 0 {
        return false;
    }
    // Per lower vertex: the upper vertex, shifted, with the low bit set where the edge runs
    // low → high.
    let mut slots = vec![0u64; total];
    let mut cursor: Vec<u32> = start[..n].to_vec();
    for t in 0..mesh.triangle_count() {
        if let Some(e) = usable(t) {
            for (a, b) in e {
                let (low, high) = (a.min(b) as usize, a.max(b) as u64);
                slots[cursor[low] as usize] = (high << 1) | u64::from(a < b);
                cursor[low] += 1;
            }
        }
    }
    drop(cursor);
    (0..n).all(|v| {
        let bucket = &mut slots[start[v] as usize..start[v + 1] as usize];
        bucket.sort_unstable();
        // Pairs: the same upper vertex, once high → low (bit 0) and once low → high (bit 1).
        bucket.len() % 2 == 0
            && bucket.chunks_exact(2).enumerate().all(|(k, pair)| {
                pair[0] >> 1 == pair[1] >> 1
                    && pair[0] & 1 == 0
                    && pair[1] & 1 == 1
                    && (k == 0 || bucket[2 * k - 1] >> 1 != pair[0] >> 1)
            })
    })
}

/// The signed volume enclosed by a closed mesh (positive when wound outward).
#[must_use]
pub fn signed_volume(mesh: &Mesh) -> f64 {
    (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t).map(|v| mesh.positions[v].as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// Orients every triangle consistently with its neighbours and, where the result encloses
/// negative volume, turns the whole mesh outward. Returns the mesh and how many triangles
/// were flipped.
#[must_use]
pub fn orient_consistently(mesh: &Mesh) -> (Mesh, usize) {
    let flips = orientation_flips(mesh);
    let mut out = mesh.clone();
    let mut count = 0;
    for (t, &f) in flips.iter().enumerate() {
        if f {
            out.indices.swap(3 * t + 1, 3 * t + 2);
            count += 1;
        }
    }
    if signed_volume(&out) < 0.0 {
        for t in 0..out.triangle_count() {
            out.indices.swap(3 * t + 1, 3 * t + 2);
        }
        count = out.triangle_count() - count;
    }
    (out, count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_and_fixes_a_flipped_face() {
        let mut cube = crate::primitives::cube(glam::Vec3::ONE);
        cube.indices.swap(4, 5); // flip triangle 1
        assert_eq!(inconsistent_faces(&cube), vec![1]);
        let (fixed, flipped) = orient_consistently(&cube);
        assert_eq!(flipped, 1);
        assert!(inconsistent_faces(&fixed).is_empty());
        assert!(signed_volume(&fixed) > 0.99);
    }

    #[test]
    fn inside_out_mesh_is_turned_outward() {
        let mut sphere = crate::primitives::sphere(12, 6);
        for t in 0..sphere.triangle_count() {
            sphere.indices.swap(3 * t + 1, 3 * t + 2);
        }
        assert!(inconsistent_faces(&sphere).is_empty());
        assert!(signed_volume(&sphere) < 0.0);
        let (fixed, flipped) = orient_consistently(&sphere);
        assert_eq!(flipped, sphere.triangle_count());
        assert!(signed_volume(&fixed) > 0.0);
    }
}

#[cfg(test)]
mod closed_tests {
    use super::*;
    use crate::primitives;
    use glam::Vec3;

    #[test]
    fn closedness_of_primitives_and_files() {
        assert!(is_closed(&primitives::cube(Vec3::ONE)));
        assert!(is_closed(&crate::flatten(&primitives::cube(Vec3::ONE))));
        assert!(is_closed(&primitives::sphere(32, 16)));
        assert!(is_closed(&primitives::icosphere(2)));
        assert!(is_closed(&primitives::torus(1.0, 0.3, 24, 12)));
        assert!(!is_closed(&primitives::plane(4)));
    }

    #[test]
    #[cfg(feature = "obj")]
    fn closedness_of_files() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/assets/oracle/sphere.obj");
        let sphere = crate::load_obj(std::path::Path::new(path)).unwrap().mesh;
        assert!(is_closed(&sphere), "the oracle's sphere");
        // Suzanne's eyes are separate open pieces (the scanned bunny's holes: tests/large_assets.rs).
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/assets/obj/suzanne/suzanne.obj");
        let suzanne = crate::load_obj(std::path::Path::new(path)).unwrap().mesh;
        assert!(!is_closed(&suzanne));
    }

    #[test]
    fn a_hole_or_a_flipped_face_is_not_closed() {
        let cube = primitives::cube(Vec3::ONE);
        let mut open = cube.clone();
        open.indices.truncate(open.indices.len() - 3);
        assert!(!is_closed(&open));
        let mut flipped = cube.clone();
        flipped.indices.swap(0, 1);
        assert!(!is_closed(&flipped));
        // Two cubes sharing nothing are closed; a face added twice is not.
        let mut doubled = cube.clone();
        doubled.indices.extend_from_slice(&cube.indices[..3]);
        assert!(!is_closed(&doubled));
    }
}
