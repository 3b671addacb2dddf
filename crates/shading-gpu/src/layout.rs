//! The CPU-side mirrors of the WGSL structs in `shaders/` (`#[repr(C)]`, padded to WGSL's
//! alignment rules: a `vec3<f32>` takes 16 bytes, with the next scalar in its last 4).

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec3};
use lighting_math::{DirectionalLight, Material, PointLight, SpotLight};

/// WGSL `Material`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuMaterial {
    /// `Ka`.
    pub ka: [f32; 3],
    /// `α`.
    pub shininess: f32,
    /// `Kd`.
    pub kd: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `Ks`.
    pub ks: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// `E`.
    pub emission: [f32; 3],
    /// Padding.
    pub _pad2: f32,
}

impl From<&Material> for GpuMaterial {
    fn from(m: &Material) -> Self {
        Self {
            ka: m.ka.to_array(),
            shininess: m.shininess,
            kd: m.kd.to_array(),
            ks: m.ks.to_array(),
            emission: m.emission.to_array(),
            ..Self::default()
        }
    }
}

/// WGSL `PositionalLight`: a point light (cone wide open) or a spot light.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuPositionalLight {
    /// `P`.
    pub position: [f32; 3],
    /// `kc`.
    pub kc: f32,
    /// `Ld`.
    pub ld: [f32; 3],
    /// `kl`.
    pub kl: f32,
    /// `Ls`.
    pub ls: [f32; 3],
    /// `kq`.
    pub kq: f32,
    /// The spot axis `s`.
    pub direction: [f32; 3],
    /// `cos(cutoff)` (−2 for a point light: never outside).
    pub cos_cutoff: f32,
    /// `cos(inner)`.
    pub cos_inner: f32,
    /// The spot exponent.
    pub exponent: f32,
    /// Padding.
    pub _pad: [f32; 2],
}

impl From<&PointLight> for GpuPositionalLight {
    fn from(l: &PointLight) -> Self {
        Self {
            position: l.position.to_array(),
            kc: l.attenuation.kc,
            ld: l.ld.to_array(),
            kl: l.attenuation.kl,
            ls: l.ls.to_array(),
            kq: l.attenuation.kq,
            direction: [0.0, 0.0, -1.0],
            cos_cutoff: -2.0,
            cos_inner: -2.0,
            exponent: 0.0,
            _pad: [0.0; 2],
        }
    }
}

impl From<&SpotLight> for GpuPositionalLight {
    fn from(l: &SpotLight) -> Self {
        Self {
            position: l.position.to_array(),
            kc: l.attenuation.kc,
            ld: l.ld.to_array(),
            kl: l.attenuation.kl,
            ls: l.ls.to_array(),
            kq: l.attenuation.kq,
            direction: l.direction.to_array(),
            cos_cutoff: l.cone.cos_cutoff,
            cos_inner: l.cone.cos_inner,
            exponent: l.cone.exponent,
            _pad: [0.0; 2],
        }
    }
}

/// WGSL `DirectionalLight`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuDirectionalLight {
    /// Where the light travels (unit).
    pub direction: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `Ld`.
    pub ld: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// `Ls`.
    pub ls: [f32; 3],
    /// Padding.
    pub _pad2: f32,
}

impl From<&DirectionalLight> for GpuDirectionalLight {
    fn from(l: &DirectionalLight) -> Self {
        Self {
            direction: l.direction.to_array(),
            ld: l.ld.to_array(),
            ls: l.ls.to_array(),
            ..Self::default()
        }
    }
}

/// WGSL `Frame`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuFrame {
    /// Projection × view.
    pub view_projection: [[f32; 4]; 4],
    /// The eye position.
    pub eye: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `Σ La`.
    pub ambient: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// Points, spots, directionals, unused: the generic pipeline's run-time counts.
    pub counts: [u32; 4],
    /// The target's width and height in pixels (for one-pixel lines), unused, unused.
    pub viewport: [f32; 4],
    /// The view ray through the target's top-left corner (`xyz`), for objects shaded from
    /// the eye ([`scene::Camera::pixel_rays`]).
    pub ray_start: [f32; 4],
    /// Its change per pixel to the right.
    pub ray_across: [f32; 4],
    /// Its change per pixel down.
    pub ray_down: [f32; 4],
    /// The infinite viewer's `v` (`xyz`, unit, or zero where the camera gives none).
    pub view_direction: [f32; 4],
}

/// WGSL `Object`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct GpuObject {
    /// The model matrix.
    pub model: [[f32; 4]; 4],
    /// The normal matrix's columns, padded.
    pub normal: [[f32; 4]; 3],
    /// `x`: 1 where the object is shaded from the eye (Phong rebuilds positions from the
    /// view rays and the triangles' planes), else 0; the rest unused.
    pub flags: [u32; 4],
    /// The materials of the batch's parts (a triangle names its own), unused ones zero.
    pub materials: [GpuMaterial; BATCH_MATERIALS],
}

/// The most distinct materials one batch draws at once: WGSL `BATCH_MATERIALS` (192 of
/// 64 bytes keep the uniform within the 16 KiB every adapter binds).
pub const BATCH_MATERIALS: usize = 192;

impl GpuObject {
    /// The uniform for a batch of an object's parts (shaded from its centre; see
    /// [`GpuObject::flags`]), with at most [`BATCH_MATERIALS`] `materials`.
    #[must_use]
    pub fn new(model: Mat4, materials: &[Material]) -> Self {
        let n: Mat3 = mesh::normal_matrix(model);
        let column = |c: Vec3| [c.x, c.y, c.z, 0.0];
        let mut gpu_materials = [GpuMaterial::default(); BATCH_MATERIALS];
        for (slot, material) in gpu_materials.iter_mut().zip(materials) {
            *slot = material.into();
        }
        Self {
            model: model.to_cols_array_2d(),
            normal: [column(n.x_axis), column(n.y_axis), column(n.z_axis)],
            flags: [0; 4],
            materials: gpu_materials,
        }
    }
}

/// One corner of a de-indexed triangle (WGSL `VertexIn`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuVertex {
    /// Model-space position.
    pub position: [f32; 3],
    /// Model-space normal.
    pub normal: [f32; 3],
    /// `C`.
    pub color: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
    /// Where flat shading evaluates (centroid or last vertex), model space.
    pub flat_position: [f32; 3],
    /// The normal there (model space).
    pub flat_normal: [f32; 3],
    /// `C` there.
    pub flat_color: [f32; 3],
}

/// One wireframe edge (WGSL `EdgeIn`): its start with the triangle's flat source, and its end.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuEdge {
    /// The start (and the flat source).
    pub start: GpuVertex,
    /// The end (its flat fields are unused).
    pub end: GpuVertex,
    /// The triangle's third vertex (model space), for culling.
    pub opposite: [f32; 3],
}

/// One unlit line (WGSL `LineIn`): ends and their colors.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuLine {
    /// One end, eye-relative.
    pub start: [f32; 3],
    /// Its color.
    pub start_color: [f32; 3],
    /// The other end.
    pub end: [f32; 3],
    /// Its color.
    pub end_color: [f32; 3],
}

/// WGSL `Case` of `compare.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct GpuCase {
    /// The material.
    pub material: GpuMaterial,
    /// `p`.
    pub point: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// `n` (any length).
    pub normal: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// `C`.
    pub color: [f32; 3],
    /// Padding.
    pub _pad2: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The size naga gives each WGSL struct of the composed shaders.
    fn wgsl_sizes() -> std::collections::HashMap<String, u32> {
        let mut sizes = std::collections::HashMap::new();
        for source in [crate::shaders::render_source(), crate::shaders::compare_source()] {
            let module = naga::front::wgsl::parse_str(&source).expect("the shaders parse");
            let mut layouter = naga::proc::Layouter::default();
            layouter.update(module.to_ctx()).expect("a layout");
            for (handle, ty) in module.types.iter() {
                if let Some(name) = &ty.name {
                    sizes.insert(name.clone(), layouter[handle].size);
                }
            }
        }
        sizes
    }

    #[test]
    fn sizes_match_the_wgsl_layouts() {
        let wgsl = wgsl_sizes();
        for (name, size) in [
            ("Material", std::mem::size_of::<GpuMaterial>()),
            ("PositionalLight", std::mem::size_of::<GpuPositionalLight>()),
            ("DirectionalLight", std::mem::size_of::<GpuDirectionalLight>()),
            ("Frame", std::mem::size_of::<GpuFrame>()),
            ("Object", std::mem::size_of::<GpuObject>()),
            ("Case", std::mem::size_of::<GpuCase>()),
        ] {
            assert_eq!(wgsl.get(name).copied(), Some(size as u32), "WGSL `{name}` against the Rust struct");
        }
        // The vertex buffer's stride: seven attributes, as `render.wgsl`'s `VertexIn`.
        assert_eq!(std::mem::size_of::<GpuVertex>(), 80);
    }
}
