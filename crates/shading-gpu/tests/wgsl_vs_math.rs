//! The WGSL `shade` (compute shader) against lighting-math's f32 `shade` over ≥ 10,000 random
//! and extreme inputs. Measured bound (printed): see the crate README.

use glam::Vec3;
use ilumina_shading_gpu::ShadeCase;
use lighting_math::{
    shade, AmbientLight, Attenuation, DirectionalLight, Light, Material, PointLight, SpecularModel, SpotLight,
};
use lighting_math::{LightColors, SpotCone, SurfacePoint};
use mesh::Random;

fn vector(random: &mut Random, low: f32, high: f32) -> Vec3 {
    Vec3::new(
        low + (high - low) * random.next_f32(),
        low + (high - low) * random.next_f32(),
        low + (high - low) * random.next_f32(),
    )
}

/// A light set of every type, drawn at random.
fn lights(random: &mut Random) -> Vec<Light> {
    let k = |r: &mut Random| {
        Attenuation::new(r.next_f32(), r.next_f32(), r.next_f32() * 0.1).unwrap_or(Attenuation::NONE)
    };
    let mut out: Vec<Light> = vec![AmbientLight::new(vector(random, 0.0, 0.3)).unwrap().into()];
    for _ in 0..2 {
        out.push(
            PointLight::new(
                vector(random, -5.0, 5.0),
                LightColors { la: Vec3::ZERO, ld: vector(random, 0.0, 1.0), ls: vector(random, 0.0, 1.0) },
                k(random),
            )
            .unwrap()
            .into(),
        );
        out.push(
            DirectionalLight::new(
                vector(random, -1.0, 1.0),
                LightColors { la: Vec3::ZERO, ld: vector(random, 0.0, 1.0), ls: vector(random, 0.0, 1.0) },
            )
            .unwrap()
            .into(),
        );
        let cutoff = 5.0 + 80.0 * random.next_f32();
        out.push(
            SpotLight::new(
                vector(random, -5.0, 5.0),
                vector(random, -1.0, 1.0),
                LightColors { la: Vec3::ZERO, ld: vector(random, 0.0, 1.0), ls: vector(random, 0.0, 1.0) },
                k(random),
                SpotCone::from_degrees(cutoff, cutoff * random.next_f32().max(0.01), 4.0 * random.next_f32())
                    .unwrap(),
            )
            .unwrap()
            .into(),
        );
    }
    out
}

fn cases(random: &mut Random, lights: &[Light], count: usize) -> Vec<ShadeCase> {
    let mut out = Vec::new();
    for i in 0..count {
        let alpha = match i % 5 {
            0 => 0.0,
            1 => 1e-6,
            2 => 100.0 * random.next_f32(),
            3 => 1e4,
            _ => 1.0 + 10.0 * random.next_f32(),
        };
        let material = Material::new(
            vector(random, 0.0, 1.0),
            vector(random, 0.0, 1.0),
            vector(random, 0.0, 1.0),
            alpha,
        )
        .unwrap();
        let point = vector(random, -2.0, 2.0);
        let normal = match i % 11 {
            // The extremes: zero normal (ambient only), tiny and huge normals.
            0 => Vec3::ZERO,
            1 => vector(random, -1.0, 1.0) * 1e-30,
            2 => vector(random, -1.0, 1.0) * 1e30,
            _ => vector(random, -1.0, 1.0),
        };
        // The light exactly at the point (l = n) for a few cases.
        let point = if i % 13 == 0 {
            match lights.iter().find_map(|l| if let Light::Point(p) = l { Some(p.position) } else { None }) {
                Some(p) => p,
                None => point,
            }
        } else {
            point
        };
        out.push(ShadeCase { material, point, normal, color: vector(random, 0.2, 1.0) });
    }
    out
}

#[test]
fn wgsl_shade_matches_lighting_math() {
    let Some(gpu) = ilumina_shading_gpu::renderer_for_tests() else { return };
    let mut random = Random(0x5eed_1234);
    let (mut total, mut worst, mut worst_relative) = (0usize, 0.0f32, 0.0f32);
    for round in 0..12 {
        let lights = lights(&mut random);
        let eye = if round == 0 { Vec3::ZERO } else { vector(&mut random, -6.0, 6.0) };
        let model = if round % 2 == 0 { SpecularModel::Phong } else { SpecularModel::BlinnPhong };
        let mut cases = cases(&mut random, &lights, 1000);
        if round == 0 {
            // The eye exactly at the point (v = n).
            for c in cases.iter_mut().step_by(7) {
                c.point = eye;
            }
        }
        let gpu_values = gpu.evaluate(&lights, eye, model, &cases).unwrap();
        for (case, got) in cases.iter().zip(&gpu_values) {
            let expected = shade(
                &case.material,
                &lights,
                model,
                SurfacePoint::new(case.point, case.normal, case.color),
                eye,
            );
            assert!(got.is_finite(), "WGSL gave {got:?} for {case:?}");
            let error = (*got - expected).abs().max_element();
            let scale = (1.0 + case.material.shininess) * (1.0 + expected.abs().max_element());
            let relative = error / scale;
            assert!(
                relative <= 1e-3,
                "WGSL {got:?} vs lighting-math {expected:?} (error {error:e}) for {case:?}"
            );
            worst = worst.max(error);
            worst_relative = worst_relative.max(relative);
            total += 1;
        }
    }
    println!("{total} cases: worst |WGSL − lighting-math f32| = {worst:.3e}, worst relative to (1 + α)(1 + |I|) = {worst_relative:.3e}");
    assert!(total >= 10_000);
}
