//! The triangle mesh: positions, optional normals, uvs and vertex colors, `u32` indices,
//! and sub-meshes with a material each.

use std::ops::Range;

use glam::{Vec2, Vec3};

use crate::{MeshError, Texture};

/// A material as a mesh file gives it: the lighting coefficients and a diffuse texture.
#[derive(Clone, Debug, PartialEq)]
pub struct FileMaterial {
    /// The material's name in the file.
    pub name: String,
    /// `Ka`, `Kd`, `Ks`, `α`, the emission `E` and two-sidedness (see
    /// [`lighting_math::Material`]).
    pub material: lighting_math::Material,
    /// The diffuse (base color) texture, decoded, if the file names one that could be read.
    pub texture: Option<Texture>,
    /// The emission texture (MTL `map_Ke`, glTF `emissiveTexture`), which multiplies `E`.
    pub emission_texture: Option<Texture>,
}

/// A range of triangles sharing one material.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SubMesh {
    /// The object or primitive name.
    pub name: String,
    /// The range in [`Mesh::indices`] (a multiple of 3 at both ends).
    pub indices: Range<usize>,
    /// Index into [`Mesh::materials`], if the sub-mesh has a material.
    pub material: Option<usize>,
}

/// An indexed triangle mesh.
///
/// Every attribute present has one entry per position. `indices.len()` is a multiple of
/// three; triangles are counter-clockwise seen from outside (the side the normals point to).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (not necessarily unit), if any.
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates, `v = 0` at the image's top row.
    pub uvs: Option<Vec<Vec2>>,
    /// Linear RGB vertex colors.
    pub colors: Option<Vec<Vec3>>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// Triangle ranges with a material each; empty means one range, no material.
    pub submeshes: Vec<SubMesh>,
    /// Materials the sub-meshes refer to.
    pub materials: Vec<FileMaterial>,
}

/// Whether every component is finite, in one pass without early exit (it vectorizes).
fn all_finite(vectors: &[Vec3]) -> bool {
    vectors.iter().fold(true, |ok, v| ok & v.x.is_finite() & v.y.is_finite() & v.z.is_finite())
}

impl Mesh {
    /// A mesh of positions and triangles only.
    #[must_use]
    pub fn new(positions: Vec<Vec3>, indices: Vec<u32>) -> Self {
        Self { positions, indices, ..Self::default() }
    }

    /// Number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The axis-aligned box `(min, max)` around the positions (`None` without any).
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(low, high), &p| (low.min(p), high.max(p))))
    }

    /// The memory its arrays take, in bytes (for the [memory budget](crate::Budget)).
    #[must_use]
    pub fn bytes(&self) -> u64 {
        let n = self.positions.len() as u64;
        let per_vertex = 12
            + 12 * self.normals.is_some() as u64
            + 8 * self.uvs.is_some() as u64
            + 12 * self.colors.is_some() as u64;
        n * per_vertex + 4 * self.indices.len() as u64
    }

    /// Number of vertices.
    #[must_use]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// The three vertex indices of triangle `t`.
    #[inline]
    #[must_use]
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        [self.indices[3 * t] as usize, self.indices[3 * t + 1] as usize, self.indices[3 * t + 2] as usize]
    }

    /// The sub-meshes, or one covering everything if there are none.
    #[must_use]
    pub fn submeshes_or_whole(&self) -> Vec<SubMesh> {
        if self.submeshes.is_empty() {
            vec![SubMesh { name: String::new(), indices: 0..self.indices.len(), material: None }]
        } else {
            self.submeshes.clone()
        }
    }

    /// Checks the invariants; the error names the element (`index 7`, `position 3`, …).
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        if n > u32::MAX as usize {
            return Err(MeshError::element("positions", format!("{n} vertices do not fit u32 indices")));
        }
        if self.indices.len() % 3 != 0 {
            return Err(MeshError::element(
                "indices",
                format!("{} indices is not a whole number of triangles", self.indices.len()),
            ));
        }
        // The renderers validate every frame: one branch-free pass (the largest index, every
        // position finite) finds whether anything is wrong; only then is the element looked for.
        if self.indices.iter().copied().max().is_some_and(|largest| largest as usize >= n) {
            let (i, index) = self
                .indices
                .iter()
                .copied()
                .enumerate()
                .find(|&(_, index)| index as usize >= n)
                .unwrap_or_default();
            return Err(MeshError::element(
                format!("index {i} (triangle {})", i / 3),
                format!("refers to vertex {index} but the mesh has {n} vertices"),
            ));
        }
        if !all_finite(&self.positions) {
            let (i, p) =
                self.positions.iter().copied().enumerate().find(|(_, p)| !p.is_finite()).unwrap_or_default();
            return Err(MeshError::element(format!("position {i}"), format!("is not finite: {p}")));
        }
        let check_len = |name: &str, len: Option<usize>| match len {
            Some(len) if len != n => {
                Err(MeshError::element(name, format!("has {len} entries for {n} vertices")))
            }
            _ => Ok(()),
        };
        check_len("normals", self.normals.as_ref().map(Vec::len))?;
        check_len("uvs", self.uvs.as_ref().map(Vec::len))?;
        check_len("colors", self.colors.as_ref().map(Vec::len))?;
        if let Some(normals) = self.normals.as_ref().filter(|normals| !all_finite(normals)) {
            let i = normals.iter().position(|v| !v.is_finite()).unwrap_or_default();
            return Err(MeshError::element(format!("normal {i}"), "is not finite"));
        }
        if let Some(uvs) = &self.uvs {
            if let Some(i) = uvs.iter().position(|v| !v.is_finite()) {
                return Err(MeshError::element(format!("uv {i}"), "is not finite"));
            }
        }
        if let Some(colors) = &self.colors {
            if let Some(i) = colors.iter().position(|c| !c.is_finite() || c.min_element() < 0.0) {
                return Err(MeshError::element(format!("color {i}"), "must be finite and not negative"));
            }
        }
        for (s, sub) in self.submeshes.iter().enumerate() {
            if sub.indices.start % 3 != 0 || sub.indices.end % 3 != 0 || sub.indices.end > self.indices.len()
            {
                return Err(MeshError::element(format!("submesh {s}"), "index range is not whole triangles"));
            }
            if let Some(m) = sub.material {
                if m >= self.materials.len() {
                    return Err(MeshError::element(
                        format!("submesh {s}"),
                        format!("material {m} does not exist"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Applies a model matrix to positions and (with the [normal matrix](crate::normal_matrix))
    /// to normals.
    pub fn transform(&mut self, model: glam::Mat4) {
        for p in &mut self.positions {
            *p = model.transform_point3(*p);
        }
        if let Some(normals) = &mut self.normals {
            let nm = crate::normal_matrix(model);
            for n in normals {
                *n = lighting_math::normalize(nm * *n).unwrap_or(Vec3::ZERO);
            }
        }
    }

    /// Appends `other`'s vertices and their attributes (a missing attribute is filled: zero
    /// normals and uvs, white colors), leaving indices, sub-meshes and materials alone.
    pub(crate) fn append_vertices(&mut self, other: &Mesh) {
        let (n_self, n_other) = (self.positions.len(), other.positions.len());
        fn merge<T: Clone>(a: &mut Option<Vec<T>>, b: &Option<Vec<T>>, n_a: usize, n_b: usize, fill: T) {
            match (a.as_mut(), b) {
                (Some(a), Some(b)) => a.extend_from_slice(b),
                (Some(a), None) => a.extend(std::iter::repeat_n(fill, n_b)),
                (None, Some(b)) => {
                    let mut v = vec![fill; n_a];
                    v.extend_from_slice(b);
                    *a = Some(v);
                }
                (None, None) => {}
            }
        }
        merge(&mut self.normals, &other.normals, n_self, n_other, Vec3::ZERO);
        merge(&mut self.uvs, &other.uvs, n_self, n_other, Vec2::ZERO);
        merge(&mut self.colors, &other.colors, n_self, n_other, Vec3::ONE);
        self.positions.extend_from_slice(&other.positions);
    }

    /// Appends `other` (its sub-meshes and materials too).
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        let index_base = self.indices.len();
        let material_base = self.materials.len();
        if self.submeshes.is_empty() && !self.indices.is_empty() {
            self.submeshes.push(SubMesh {
                name: String::new(),
                indices: 0..self.indices.len(),
                material: None,
            });
        }
        self.append_vertices(other);
        self.indices.extend(other.indices.iter().map(|i| i + base));
        for sub in other.submeshes_or_whole() {
            self.submeshes.push(SubMesh {
                name: sub.name,
                indices: sub.indices.start + index_base..sub.indices.end + index_base,
                material: sub.material.map(|m| m + material_base),
            });
        }
        self.materials.extend(other.materials.iter().cloned());
    }
}
