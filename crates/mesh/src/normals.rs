//! Normals: face normals, the flat (unwelded) conversion, vertex normals by averaging
//! with uniform, area or angle weighting, crease-angle splitting, position welding and
//! the normal matrix.

use rustc_hash::FxHashMap;

use glam::{Mat3, Mat4, Vec3};

use crate::Mesh;

/// The unit normal of triangle `(a, b, c)` (counter-clockwise), or zero if it is degenerate.
///
/// ```
/// use ilumina_mesh::glam::Vec3;
/// assert_eq!(ilumina_mesh::face_normal(Vec3::ZERO, Vec3::X, Vec3::Y), Vec3::Z);
/// assert_eq!(ilumina_mesh::face_normal(Vec3::ZERO, Vec3::X, Vec3::X * 2.0), Vec3::ZERO);
/// ```
#[inline]
#[must_use]
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    lighting_math::normalize((b - a).cross(c - a)).unwrap_or(Vec3::ZERO)
}

/// Where flat shading at the centroid lights triangle `corners` (the flat model's centroid rule): its centroid and
/// its face normal `(b − a) × (c − a)` (not normalized), turned to agree with the sum of
/// the vertex normals where the mesh has them (a triangle wound against its normals still
/// faces the way they do).
///
/// ```
/// use ilumina_mesh::glam::Vec3;
/// // Wound clockwise seen from +z, but its vertex normals say +z.
/// let (centroid, normal) = ilumina_mesh::centroid_face([Vec3::ZERO, Vec3::Y, Vec3::X], Some([Vec3::Z; 3]));
/// assert_eq!((centroid, normal), (Vec3::new(1.0 / 3.0, 1.0 / 3.0, 0.0), Vec3::Z));
/// ```
#[inline]
#[must_use]
pub fn centroid_face(corners: [Vec3; 3], normals: Option<[Vec3; 3]>) -> (Vec3, Vec3) {
    let [a, b, c] = corners;
    let mut normal = (b - a).cross(c - a);
    if let Some([na, nb, nc]) = normals {
        if normal.dot(na + nb + nc) < 0.0 {
            normal = -normal;
        }
    }
    ((a + b + c) / 3.0, normal)
}

/// The unit normal of every triangle (zero for degenerate ones, never NaN).
#[must_use]
pub fn face_normals(mesh: &Mesh) -> Vec<Vec3> {
    crate::parallel::map(mesh.triangle_count(), |t| {
        let [a, b, c] = mesh.triangle(t);
        face_normal(mesh.positions[a], mesh.positions[b], mesh.positions[c])
    })
}

/// How the faces around a vertex are weighted when their normals are averaged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Weighting {
    /// Every face counts the same.
    Uniform,
    /// Faces count by their area.
    Area,
    /// Faces count by the angle they make at the vertex (Thürmer & Wüthrich 1998).
    #[default]
    Angle,
}

impl Weighting {
    /// All weightings, for sweeps.
    pub const ALL: [Weighting; 3] = [Weighting::Uniform, Weighting::Area, Weighting::Angle];

    /// The name used in scene files (`"uniform"`, `"area"`, `"angle"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Uniform => "uniform",
            Weighting::Area => "area",
            Weighting::Angle => "angle",
        }
    }
}

/// Options for [`smooth_normals`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalOptions {
    /// The weighting of each face.
    pub weighting: Weighting,
    /// Faces whose normals differ by more than this many degrees do not share a vertex normal.
    pub crease_angle_degrees: Option<f32>,
    /// Vertices closer than this are treated as one when averaging (`None`: only identical
    /// indices). The default, `1e-6`, joins a UV sphere's seam and poles.
    pub weld_tolerance: Option<f32>,
}

impl Default for NormalOptions {
    fn default() -> Self {
        Self { weighting: Weighting::Angle, crease_angle_degrees: None, weld_tolerance: Some(1e-6) }
    }
}

/// The angle at vertex `a` of triangle `(a, b, c)`, in radians (0 for a degenerate corner).
fn corner_angle(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    let (u, v) = (b - a, c - a);
    // atan2(|u×v|, u·v) is accurate at small and large angles alike.
    let angle = u.cross(v).length().atan2(u.dot(v));
    if angle.is_finite() {
        angle
    } else {
        0.0
    }
}

/// The weight of triangle `t`'s contribution at each of its three corners, times its unit normal.
fn corner_contributions(mesh: &Mesh, weighting: Weighting, unit: &[Vec3]) -> Vec<[Vec3; 3]> {
    crate::parallel::map(mesh.triangle_count(), |t| {
        let [ia, ib, ic] = mesh.triangle(t);
        let (a, b, c) = (mesh.positions[ia], mesh.positions[ib], mesh.positions[ic]);
        let n = unit[t];
        match weighting {
            Weighting::Uniform => [n; 3],
            Weighting::Area => {
                let area = 0.5 * (b - a).cross(c - a).length();
                [n * area; 3]
            }
            Weighting::Angle => {
                [n * corner_angle(a, b, c), n * corner_angle(b, c, a), n * corner_angle(c, a, b)]
            }
        }
    })
}

/// Each position's first index among the equal ones (`-0` and `0` equal): one hash map per
/// thread, each for the keys that hash to it, so that the result is the sequential one.
pub(crate) fn weld_exact(positions: &[Vec3]) -> Vec<u32> {
    // One integer key (an array key is compared with memcmp); `+ 0.0` makes -0 into 0.
    let key = |p: Vec3| {
        let [x, y, z] = [p.x, p.y, p.z].map(|c| u128::from((c + 0.0).to_bits()));
        x | (y << 32) | (z << 64)
    };
    let shards = if positions.len() < 65_536 { 1 } else { crate::parallel::threads().next_power_of_two() };
    // The shard of a key: high bits of a multiplicative hash (the map hashes it again).
    let shard_of = |k: u128| {
        let folded = (k as u64) ^ ((k >> 64) as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        (folded.wrapping_mul(0xff51_afd7_ed55_8ccd) >> 40) as usize & (shards - 1)
    };
    let ids: Vec<usize> = (0..shards).collect();
    let firsts = crate::parallel::each(&ids, |_, &shard| {
        let mut seen: FxHashMap<u128, u32> = FxHashMap::default();
        seen.reserve(positions.len() / shards + 1);
        let mut firsts = Vec::with_capacity(positions.len() / shards + 1);
        for (i, &p) in positions.iter().enumerate() {
            let k = key(p);
            if shard_of(k) == shard {
                firsts.push(*seen.entry(k).or_insert(i as u32));
            }
        }
        firsts
    });
    // Each shard's results in index order: merged by walking the shards again.
    let mut cursors = vec![0usize; shards];
    positions
        .iter()
        .map(|&p| {
            let shard = if shards == 1 { 0 } else { shard_of(key(p)) };
            let first = firsts[shard][cursors[shard]];
            cursors[shard] += 1;
            first
        })
        .collect()
}

/// Maps each vertex to a representative of the vertices within `tolerance` of it: the first
/// vertex of its position (`-0` and `0` are one), and for `tolerance > 0` the first earlier
/// representative found within `tolerance` (a grid of cells twice the tolerance, so that
/// eight cells hold every candidate); exact matches only for `tolerance = 0`.
#[must_use]
pub fn weld_positions(positions: &[Vec3], tolerance: f32) -> Vec<u32> {
    // Exact matches first (a seam's vertices share their position bit for bit): the grid
    // searches only the distinct positions.
    weld_within(positions, weld_exact(positions), tolerance)
}

/// [`weld_positions`] from the exact weld `canonical` ([`weld_exact`]'s) on: the distinct
/// positions joined within `tolerance`.
pub(crate) fn weld_within(positions: &[Vec3], mut canonical: Vec<u32>, tolerance: f32) -> Vec<u32> {
    if tolerance <= 0.0 || !tolerance.is_finite() {
        return canonical;
    }
    let distinct: Vec<u32> = (0..positions.len() as u32).filter(|&i| canonical[i as usize] == i).collect();
    if distinct.len() < 2 {
        return canonical;
    }
    // A cell index must stay well inside i64 (the neighbours' ±1 included): past it (a vertex
    // at 1e13 with a tolerance of 1e-6, or at ±3e38) cells cannot be told apart, so such a
    // vertex welds only with the exact same position (no search: thousands of them in one
    // saturated cell would be compared pairwise).
    const CELL_LIMIT: f32 = 4.0e18;
    let side = 2.0 * tolerance;
    // Each cell's representatives, chained: the cell's last in `heads`, the one before in
    // `next`.
    let mut heads: FxHashMap<[i64; 3], u32> = FxHashMap::default();
    let mut next: Vec<u32> = vec![u32::MAX; positions.len()];
    let mut representative: Vec<u32> = (0..positions.len() as u32).collect();
    for &i in &distinct {
        let p = positions[i as usize];
        let q = p / side;
        let cell = q.floor();
        if !(cell.abs().max_element() < CELL_LIMIT) {
            continue;
        }
        let c = [cell.x as i64, cell.y as i64, cell.z as i64];
        // The neighbour along each axis on the side of the cell `p` is nearer to.
        let f = q - cell;
        let toward = [f.x, f.y, f.z].map(|f| if f < 0.5 { -1i64 } else { 1 });
        let mut found = None;
        'search: for corner in 0..8 {
            let key = [0, 1, 2].map(|k| c[k] + if corner & (1 << k) != 0 { toward[k] } else { 0 });
            let mut j = heads.get(&key).copied().unwrap_or(u32::MAX);
            while j != u32::MAX {
                if positions[j as usize].distance(p) <= tolerance {
                    found = Some(j);
                    break 'search;
                }
                j = next[j as usize];
            }
        }
        match found {
            Some(j) => representative[i as usize] = j,
            None => {
                let head = heads.entry(c).or_insert(u32::MAX);
                next[i as usize] = *head;
                *head = i;
            }
        }
    }
    for c in &mut canonical {
        *c = representative[*c as usize];
    }
    canonical
}

/// Vertex normals by averaging face normals with `weighting` (unit; zero where every
/// adjacent face is degenerate). Shares normals only between identical vertex indices.
#[must_use]
pub fn vertex_normals(mesh: &Mesh, weighting: Weighting) -> Vec<Vec3> {
    let unit = face_normals(mesh);
    let contributions = corner_contributions(mesh, weighting, &unit);
    let mut sums = vec![Vec3::ZERO; mesh.positions.len()];
    for (t, corners) in contributions.iter().enumerate() {
        for (k, &vertex) in mesh.triangle(t).iter().enumerate() {
            sums[vertex] += corners[k];
        }
    }
    sums.into_iter().map(|s| lighting_math::normalize(s).unwrap_or(Vec3::ZERO)).collect()
}

/// The mesh with vertex normals computed by `options`: welded by position, weighted,
/// and split where faces meet at more than the crease angle (which adds vertices).
pub fn smooth_normals(mesh: &Mesh, options: &NormalOptions) -> Mesh {
    let canonical: Vec<u32> = match options.weld_tolerance {
        Some(tolerance) => weld_positions(&mesh.positions, tolerance),
        None => (0..mesh.positions.len() as u32).collect(),
    };
    let unit = face_normals(mesh);
    let contributions = corner_contributions(mesh, options.weighting, &unit);
    let Some(crease) = options.crease_angle_degrees else {
        let mut sums = vec![Vec3::ZERO; mesh.positions.len()];
        for (t, corners) in contributions.iter().enumerate() {
            for (k, &vertex) in mesh.triangle(t).iter().enumerate() {
                sums[canonical[vertex] as usize] += corners[k];
            }
        }
        let normals = crate::parallel::map(mesh.positions.len(), |v| {
            lighting_math::normalize(sums[canonical[v] as usize]).unwrap_or(Vec3::ZERO)
        });
        return Mesh { normals: Some(normals), ..mesh.clone() };
    };
    // Corners grouped by welded vertex.
    let mut incident: FxHashMap<u32, Vec<(usize, usize)>> = FxHashMap::default();
    for t in 0..mesh.triangle_count() {
        for (k, &vertex) in mesh.triangle(t).iter().enumerate() {
            incident.entry(canonical[vertex]).or_default().push((t, k));
        }
    }
    let cos_crease = crease.to_radians().cos();
    let mut out = Mesh { normals: None, ..mesh.clone() };
    let mut normals = vec![Vec3::ZERO; mesh.positions.len()];
    let mut assigned = vec![false; mesh.positions.len()];
    let mut split: FxHashMap<(u32, [u32; 3]), u32> = FxHashMap::default();
    for t in 0..mesh.triangle_count() {
        for (k, &vertex) in mesh.triangle(t).iter().enumerate() {
            let mut sum = Vec3::ZERO;
            for &(g, kg) in &incident[&canonical[vertex]] {
                if unit[t].dot(unit[g]) >= cos_crease || g == t {
                    sum += contributions[g][kg];
                }
            }
            let n = lighting_math::normalize(sum).unwrap_or(Vec3::ZERO);
            let slot = 3 * t + k;
            if !assigned[vertex] {
                assigned[vertex] = true;
                normals[vertex] = n;
                split.insert((vertex as u32, n.to_array().map(f32::to_bits)), vertex as u32);
            } else if normals[vertex] != n {
                let key = (vertex as u32, n.to_array().map(f32::to_bits));
                let index = *split.entry(key).or_insert_with(|| {
                    let new = out.positions.len() as u32;
                    out.positions.push(mesh.positions[vertex]);
                    if let Some(uvs) = &mut out.uvs {
                        uvs.push(uvs[vertex]);
                    }
                    if let Some(colors) = &mut out.colors {
                        colors.push(colors[vertex]);
                    }
                    normals.push(n);
                    new
                });
                out.indices[slot] = index;
            }
        }
    }
    out.normals = Some(normals);
    out
}

/// The flat conversion: every triangle gets its own three vertices carrying its face normal.
#[must_use]
pub fn flatten(mesh: &Mesh) -> Mesh {
    let unit = face_normals(mesh);
    let count = mesh.indices.len();
    let mut out = Mesh {
        positions: Vec::with_capacity(count),
        normals: Some(Vec::with_capacity(count)),
        uvs: mesh.uvs.as_ref().map(|_| Vec::with_capacity(count)),
        colors: mesh.colors.as_ref().map(|_| Vec::with_capacity(count)),
        indices: (0..count as u32).collect(),
        submeshes: mesh.submeshes.clone(),
        materials: mesh.materials.clone(),
    };
    for (t, &face) in unit.iter().enumerate() {
        // Orient the face normal to agree with the vertex normals, where the mesh has them.
        let [a, b, c] = mesh.triangle(t);
        let mut n = face;
        if let Some(vn) = &mesh.normals {
            if (vn[a] + vn[b] + vn[c]).dot(n) < 0.0 {
                n = -n;
            }
        }
        for v in [a, b, c] {
            out.positions.push(mesh.positions[v]);
            if let Some(normals) = &mut out.normals {
                normals.push(n);
            }
            if let (Some(src), Some(dst)) = (&mesh.uvs, &mut out.uvs) {
                dst.push(src[v]);
            }
            if let (Some(src), Some(dst)) = (&mesh.colors, &mut out.colors) {
                dst.push(src[v]);
            }
        }
    }
    out
}

/// The normal matrix of a model matrix: the inverse-transpose of its upper 3×3, as the
/// cofactor matrix (proportional to it, defined even for a singular matrix) with the
/// sign of the determinant. Normals need renormalizing after it.
///
/// ```
/// use ilumina_mesh::glam::{Mat4, Vec3};
/// // A plane y = x stretched ×2 along x: its normal (1, −1, 0)/√2 becomes ∝ (1, −2, 0).
/// let m = ilumina_mesh::normal_matrix(Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0)));
/// let n = (m * Vec3::new(1.0, -1.0, 0.0)).normalize();
/// assert!((n - Vec3::new(1.0, -2.0, 0.0).normalize()).length() < 1e-6);
/// ```
#[must_use]
pub fn normal_matrix(model: Mat4) -> Mat3 {
    let m = Mat3::from_mat4(model);
    let (c0, c1, c2) = (m.x_axis, m.y_axis, m.z_axis);
    // The cofactor matrix of M = det(M) · M^{-T}; its columns are cross products.
    let cofactor = Mat3::from_cols(c1.cross(c2), c2.cross(c0), c0.cross(c1));
    if m.determinant() < 0.0 {
        -cofactor
    } else {
        cofactor
    }
}

/// The plane `n · p = d` of the triangle `[a, b, c]` (in f64, counter-clockwise front) as
/// `[n, d]` with unit `n`, rounded to f32 once: `d` is formed from the vertex nearest the
/// origin, so it keeps the precision of the smallest distance (the renderers pass
/// positions relative to the eye and rebuild pixel positions from it). Zero for a degenerate
/// or non-finite triangle.
///
/// ```
/// use ilumina_mesh::glam::DVec3;
/// let plane = ilumina_mesh::triangle_plane([DVec3::new(0.0, 0.0, 2.0), DVec3::new(1.0, 0.0, 2.0), DVec3::new(0.0, 1.0, 2.0)]);
/// assert_eq!(plane, [0.0, 0.0, 1.0, 2.0]);
/// ```
#[must_use]
pub fn triangle_plane([a, b, c]: [glam::DVec3; 3]) -> [f32; 4] {
    let n = (b - a).cross(c - a);
    let length = n.length();
    if !(length > 0.0 && length.is_finite()) {
        return [0.0; 4];
    }
    let n = n / length;
    let nearest =
        [b, c].into_iter().fold(a, |p, q| if q.length_squared() < p.length_squared() { q } else { p });
    [n.x as f32, n.y as f32, n.z as f32, n.dot(nearest) as f32]
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_sharded_exact_weld_is_the_sequential_one() {
        // Past 65,536 positions the exact weld runs one hash map per thread.
        let mut random = crate::Random(3);
        let mut positions: Vec<Vec3> = (0..70_000)
            .map(|_| Vec3::new((random.next_f32() * 40.0).floor(), (random.next_f32() * 40.0).floor(), 0.5))
            .collect();
        positions[5] = Vec3::new(-0.0, 0.0, 0.5);
        positions[9] = Vec3::new(0.0, -0.0, 0.5);
        let mut first = std::collections::HashMap::new();
        let expected: Vec<u32> = positions
            .iter()
            .enumerate()
            .map(|(i, p)| *first.entry((p + Vec3::ZERO).to_array().map(f32::to_bits)).or_insert(i as u32))
            .collect();
        assert_eq!(weld_positions(&positions, 0.0), expected);
        assert_eq!(weld_positions(&positions, 0.0)[9], 5, "-0 and 0 are one");
    }

    fn quad_with_degenerate() -> Mesh {
        Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y, Vec3::X * 2.0],
            vec![0, 1, 2, 0, 2, 3, 0, 1, 4],
        )
    }

    #[test]
    fn face_normals_are_unit_or_zero() {
        let normals = face_normals(&quad_with_degenerate());
        assert_eq!(normals, vec![Vec3::Z, Vec3::Z, Vec3::ZERO]);
    }

    #[test]
    fn flatten_unwelds() {
        let flat = flatten(&quad_with_degenerate());
        assert_eq!(flat.positions.len(), 9);
        assert_eq!(flat.normals.as_ref().unwrap()[0], Vec3::Z);
        assert_eq!(flat.normals.as_ref().unwrap()[8], Vec3::ZERO);
        flat.validate().unwrap();
    }

    #[test]
    fn weightings_differ_as_expected() {
        // A vertex shared by a big triangle facing +z and a small one facing +x.
        let mesh = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::new(10.0, 0.0, 0.0),
                Vec3::new(0.0, 10.0, 0.0),
                Vec3::new(0.0, 0.0, -1.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            vec![0, 1, 2, 0, 4, 3],
        );
        let uniform = vertex_normals(&mesh, Weighting::Uniform)[0];
        let area = vertex_normals(&mesh, Weighting::Area)[0];
        let angle = vertex_normals(&mesh, Weighting::Angle)[0];
        // The small face (0, 4, 3) has normal y × (−z) = −x.
        // uniform: (−x + z)/√2
        assert_relative_eq!(uniform, Vec3::new(-1.0, 0.0, 1.0).normalize(), epsilon = 1e-6);
        // area: big face area 50, small 0.5: ∝ (−0.5, 0, 50)
        assert_relative_eq!(area, Vec3::new(-0.5, 0.0, 50.0).normalize(), epsilon = 1e-6);
        // angle: both corners are right angles: same as uniform
        assert_relative_eq!(angle, uniform, epsilon = 1e-6);
    }

    #[test]
    fn crease_splits_a_cube_corner() {
        let cube = crate::primitives::cube(Vec3::ONE);
        // Weld the 24 vertices into 8 corners: without a crease each corner gets the diagonal.
        let smooth =
            smooth_normals(&cube, &NormalOptions { weld_tolerance: Some(1e-5), ..Default::default() });
        let n = smooth.normals.as_ref().unwrap()[0];
        assert_relative_eq!(n.abs(), Vec3::splat(1.0 / 3f32.sqrt()), epsilon = 1e-6);
        // With a 30° crease every face keeps its own normal.
        let creased = smooth_normals(
            &cube,
            &NormalOptions {
                crease_angle_degrees: Some(30.0),
                weld_tolerance: Some(1e-5),
                ..Default::default()
            },
        );
        let original = cube.normals.as_ref().unwrap();
        for (i, n) in creased.normals.as_ref().unwrap().iter().enumerate().take(24) {
            assert_relative_eq!(*n, original[i], epsilon = 1e-6);
        }
    }

    #[test]
    fn crease_split_adds_vertices_on_a_shared_corner() {
        // Two faces sharing vertices 0 and 1 at 90°: with a crease, the shared vertices split.
        // Face (1, 0, 3) has normal (−x) × (z − x) = +y.
        let mesh = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z], vec![0, 1, 2, 1, 0, 3]);
        let creased =
            smooth_normals(&mesh, &NormalOptions { crease_angle_degrees: Some(45.0), ..Default::default() });
        assert_eq!(creased.positions.len(), 6);
        creased.validate().unwrap();
        let normals = creased.normals.unwrap();
        for t in 0..2 {
            for k in 0..3 {
                let n = normals[creased.indices[3 * t + k] as usize];
                assert_relative_eq!(n, if t == 0 { Vec3::Z } else { Vec3::Y }, epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn welding_with_tolerance() {
        let positions = [Vec3::ZERO, Vec3::new(1e-7, 0.0, 0.0), Vec3::X, Vec3::new(1.0, 0.0, 2e-7)];
        assert_eq!(weld_positions(&positions, 1e-6), vec![0, 0, 2, 2]);
        assert_eq!(weld_positions(&positions, 0.0), vec![0, 1, 2, 3]);
    }

    #[test]
    fn welding_far_from_the_origin_neither_overflows_nor_compares_pairwise() {
        // Cells past i64 (the fuzzer found `cx + 1` overflowing): exact matches only.
        let far = Vec3::splat(3e38);
        let positions = [far, Vec3::new(3e38, 3e38, -3e38), far, Vec3::ZERO, Vec3::new(1e-7, 0.0, 0.0)];
        assert_eq!(weld_positions(&positions, 1e-6), vec![0, 1, 0, 3, 3]);
        // 20,000 distinct far vertices: one pass, no pairwise search.
        let many: Vec<Vec3> = (0..20_000).map(|k| Vec3::new(1e30 + k as f32 * 1e24, 1e30, 0.0)).collect();
        let start = std::time::Instant::now();
        let welded = weld_positions(&many, 1e-6);
        assert!(start.elapsed() < std::time::Duration::from_secs(2));
        assert_eq!(welded.iter().enumerate().filter(|(i, &w)| *i as u32 == w).count(), 20_000);
    }

    #[test]
    fn normal_matrix_under_non_uniform_scale() {
        // A sphere point (1,1,0)/√2 with normal along it; scale x by 3: the surface
        // x²/9 + y² = 1/2 has normal ∝ (x/9, y) = (3/√2 / 9, 1/√2) ∝ (1/3, 1).
        let model = Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0));
        let n = (normal_matrix(model) * Vec3::new(1.0, 1.0, 0.0)).normalize();
        assert_relative_eq!(n, Vec3::new(1.0 / 3.0, 1.0, 0.0).normalize(), epsilon = 1e-6);
        // Rotation: the normal matrix is the rotation itself.
        let r = Mat4::from_rotation_z(0.7);
        assert_relative_eq!(normal_matrix(r), Mat3::from_mat4(r), epsilon = 1e-6);
        // Mirror: normals follow the mirrored surface (det < 0 keeps orientation).
        let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        assert_relative_eq!(normal_matrix(mirror) * Vec3::X, -Vec3::X, epsilon = 1e-6);
        // Singular (flattened) matrix: still finite.
        assert!(normal_matrix(Mat4::from_scale(Vec3::new(1.0, 1.0, 0.0))).is_finite());
    }
}
