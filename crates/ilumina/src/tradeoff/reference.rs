//! The exact references the study compares with, 16 samples a pixel: the analytic sphere
//! (ray-cast and shaded in f64) and, for meshes, the CPU renderer's Phong in f64 at four
//! times the size.

use glam::{DVec3, Vec3};
use std::sync::Arc;

use lighting_math::{Light, Material, SurfacePoint};
use mesh::Weighting;
use rayon::prelude::*;
use scene::Scene;
use shading_cpu::Precision;

use super::{Model, UNCOVERED};

/// Reference samples per pixel along each axis (4 × 4 = 16).
pub const REFERENCE_GRID: u32 = 4;

/// An exact image: per pixel, the mean of the 16 reference samples, and whether all 16 hit.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reference {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The mean color of each pixel's samples (linear, unclamped).
    pub color: Vec<DVec3>,
    /// Whether every sample of the pixel hit the surface.
    pub full: Vec<bool>,
}

/// The analytic reference of a sphere scene: object 0 is taken as the unit sphere under its
/// model matrix (uniform scale), ray-cast per sample and shaded in f64 with the exact normal.
pub fn sphere_reference(scene: &Scene) -> Reference {
    let (width, height) = (scene.output.width, scene.output.height);
    let object = &scene.objects[0];
    let model = object.model.as_dmat4();
    let centre = model.transform_point3(DVec3::ZERO);
    let radius = model.transform_vector3(DVec3::X).length();
    let lights: Vec<Light<DVec3>> = scene.lights.iter().map(Light::convert).collect();
    let material: Material<DVec3> = object.parts[0].material.convert();
    let color = object.color.as_dvec3();
    let eye = scene.camera.eye.as_dvec3();
    let grid = REFERENCE_GRID;
    let rows: Vec<(Vec<DVec3>, Vec<bool>)> = (0..height)
        .into_par_iter()
        .map(|y| {
            let mut colors = Vec::with_capacity(width as usize);
            let mut full = Vec::with_capacity(width as usize);
            for x in 0..width {
                let (mut sum, mut hits) = (DVec3::ZERO, 0);
                for j in 0..grid {
                    for i in 0..grid {
                        let sx = x as f64 + (i as f64 + 0.5) / grid as f64;
                        let sy = y as f64 + (j as f64 + 0.5) / grid as f64;
                        let (origin, direction) = scene.camera.ray(width, height, sx, sy);
                        // |o + t·d − c|² = r², d unit: t² + 2t·b + c0 = 0.
                        let oc = origin - centre;
                        let b = oc.dot(direction);
                        let discriminant = b * b - (oc.dot(oc) - radius * radius);
                        if discriminant < 0.0 {
                            continue;
                        }
                        let t = -b - discriminant.sqrt();
                        if t < 0.0 {
                            continue;
                        }
                        let point = origin + direction * t;
                        let normal = (point - centre) / radius;
                        sum += lighting_math::shade(
                            &material,
                            &lights,
                            scene.specular,
                            SurfacePoint::new(point, normal, color),
                            eye,
                        );
                        hits += 1;
                    }
                }
                let all = hits == grid * grid;
                colors.push(if all { sum / (grid * grid) as f64 } else { DVec3::ZERO });
                full.push(all);
            }
            (colors, full)
        })
        .collect();
    let mut reference = Reference { width, height, ..Reference::default() };
    for (colors, full) in rows {
        reference.color.extend(colors);
        reference.full.extend(full);
    }
    reference
}

/// The reference of a mesh scene: the CPU renderer's Phong in f64 on angle-weighted normals,
/// at `REFERENCE_GRID` times the size, averaged over each pixel's 4×4 block.
/// The size times the grid must fit the renderer's memory budget.
pub fn mesh_reference(scene: &Scene) -> Result<Reference, shading_cpu::RenderError> {
    let (width, height) = (scene.output.width, scene.output.height);
    let mut big = scene.clone();
    Model::PHONG.apply(&mut big);
    big.output.width = width * REFERENCE_GRID;
    big.output.height = height * REFERENCE_GRID;
    big.output.samples = 1;
    big.output.background = Vec3::splat(UNCOVERED);
    for object in &mut big.objects {
        let mut mesh = (*object.mesh).clone();
        mesh.normals = Some(mesh::vertex_normals(&mesh, Weighting::Angle));
        object.mesh = Arc::new(mesh);
    }
    let mut renderer = shading_cpu::Renderer::with_options(
        shading_cpu::RenderOptions::default().with_precision(Precision::F64),
    )
    .expect("the global pool needs no threads");
    let image = renderer.render(&big)?;
    let mut reference = Reference { width, height, ..Reference::default() };
    let grid = REFERENCE_GRID as usize;
    for y in 0..height as usize {
        for x in 0..width as usize {
            let (mut sum, mut all) = (DVec3::ZERO, true);
            for j in 0..grid {
                for i in 0..grid {
                    let p = image.pixels()[(y * grid + j) * big.output.width as usize + x * grid + i];
                    all &= p.min_element() >= 0.0;
                    sum += p.as_dvec3();
                }
            }
            reference.color.push(if all { sum / (grid * grid) as f64 } else { DVec3::ZERO });
            reference.full.push(all);
        }
    }
    Ok(reference)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tradeoff::{errors, UNCOVERED};
    use std::path::Path;

    #[test]
    fn the_analytic_reference_agrees_with_a_fine_sphere() {
        let mut scene = scene::parse_scene(
            "[output]\nwidth = 40\nheight = 30\n[[lights]]\ntype = \"point\"\nposition = [2.0, 2.0, 4.0]\n\
             [[objects]]\nmesh = \"sphere\"\nsegments = 256\nrings = 128\n",
            Path::new("inline.toml"),
        )
        .unwrap();
        let reference = sphere_reference(&scene);
        scene.output.background = Vec3::splat(UNCOVERED);
        scene.output.samples = 4;
        let image = shading_cpu::render(&scene).unwrap();
        let e = errors(&image, &reference);
        assert!(e.pixels > 100, "{e:?}");
        // A 256-segment sphere with 4 samples is within a fraction of 1/255 of the exact one.
        assert!(e.rmse < 1e-3 && e.max < 0.01, "{e:?}");
    }
}
