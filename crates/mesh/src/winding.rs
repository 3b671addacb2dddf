//! Winding: find faces wound against their neighbours, and orient a mesh consistently
//! (outward, for a closed mesh).

use std::collections::{HashMap, VecDeque};

use crate::normals::weld_positions;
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
    let mut by_edge: HashMap<(u32, u32), Vec<(usize, bool)>> = HashMap::new();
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
/// let cube = mesh::primitives::cube(glam::Vec3::ONE);
/// assert!(mesh::inconsistent_faces(&cube).is_empty());
/// ```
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

/// The signed volume enclosed by a closed mesh (positive when wound outward).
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
