//! `shade` in f32 and f64 with 1, 4 and 16 lights, generic (`shade` over `&[Light]`)
//! against specialised (`LightSet::shade_with` with only the needed terms compiled in).
//! The scene is diffuse-only point lights with trivial attenuation, so the specialised
//! kernel drops the specular and attenuation terms that the generic path evaluates.
#![allow(missing_docs)] // criterion_group! generates an undocumented function

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use glam::{DVec3, Vec3};
use ilumina_lighting_math::*;

fn lights<V: Vector3>(count: usize) -> Vec<Light<V>> {
    (0..count)
        .map(|i| {
            let s = |x: f64| V::Scalar::from_f64(x);
            let angle = i as f64 * 0.7;
            PointLight::new(
                V::new(s(5.0 * angle.cos()), s(5.0 * angle.sin()), s(4.0)),
                LightColors { la: V::ZERO, ld: V::splat(s(0.3)), ls: V::ZERO },
                Attenuation::NONE,
            )
            .unwrap()
            .into()
        })
        .collect()
}

fn points<V: Vector3>() -> Vec<(V, V)> {
    (0..64)
        .map(|i| {
            let s = |x: f64| V::Scalar::from_f64(x);
            let t = i as f64 / 64.0;
            (V::new(s(t - 0.5), s(0.5 - t), s(0.0)), V::new(s(0.1 * t), s(-0.1), s(1.0)))
        })
        .collect()
}

fn run<V: Vector3>(c: &mut Criterion, precision: &str) {
    let mut group = c.benchmark_group(format!("shade_{precision}"));
    let material =
        Material::<V>::new(V::splat(V::Scalar::from_f64(0.2)), V::ONE, V::ZERO, V::Scalar::from_f64(50.0))
            .unwrap();
    let eye = V::new(V::Scalar::ZERO, V::Scalar::ZERO, V::Scalar::from_f64(5.0));
    let samples = points::<V>();
    for count in [1usize, 4, 16] {
        let lights = lights::<V>(count);
        let set = LightSet::new(&lights);
        let summary = LightSummary::of(&lights, &[material]);
        assert!(!summary.specular && !summary.attenuation);
        group.throughput(criterion::Throughput::Elements(samples.len() as u64));
        group.bench_with_input(BenchmarkId::new("generic", count), &count, |b, _| {
            b.iter(|| {
                let mut sum = V::ZERO;
                for &(p, n) in &samples {
                    sum += shade(
                        &material,
                        black_box(&lights),
                        SpecularModel::Phong,
                        SurfacePoint::new(p, n, V::ONE),
                        eye,
                    );
                }
                sum
            })
        });
        group.bench_with_input(BenchmarkId::new("specialised", count), &count, |b, _| {
            b.iter(|| {
                let mut sum = V::ZERO;
                for &(p, n) in &samples {
                    sum += black_box(&set).shade_with::<false, false, false>(
                        &material,
                        SurfacePoint::new(p, n, V::ONE),
                        eye,
                    );
                }
                sum
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    run::<Vec3>(c, "f32");
    run::<DVec3>(c, "f64");
}

/// The adaptive model's decision on every lit triangle of a 64-segment sphere with a tight
/// highlight (α = 120) from a close point light (issue #30's case): the analytic bound alone
/// against `gouraud_within`, which refines it where it does not settle the triangle, and
/// `gouraud_regions`, which also says where on a triangle it does not, and
/// `subdivided_regions`, where of those the sub-triangles' own lit corners would do.
fn decisions(c: &mut Criterion) {
    let (segments, rings) = (64usize, 32usize);
    let point = |i: usize, j: usize| {
        let (theta, phi) = (
            std::f32::consts::PI * j as f32 / rings as f32,
            std::f32::consts::TAU * i as f32 / segments as f32,
        );
        Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin())
    };
    let eye = Vec3::new(0.0, 0.0, 4.0);
    let mut triangles = Vec::new();
    for j in 0..rings {
        for i in 0..segments {
            let q = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                let center = (t[0] + t[1] + t[2]) / 3.0;
                if (t[1] - t[0]).cross(t[2] - t[0]).length() > 1e-9 && center.dot(eye - center) > 0.0 {
                    triangles.push(ShadedTriangle { positions: t, normals: t, colors: [Vec3::ONE; 3] });
                }
            }
        }
    }
    let material = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.2, 0.2), Vec3::splat(0.9), 120.0).unwrap();
    let light = PointLight::new(
        Vec3::new(1.0, 1.0, 2.0),
        LightColors::all(Vec3::ONE),
        Attenuation::new(1.0, 0.0, 0.05).unwrap(),
    )
    .unwrap();
    let lights = LightSet::new(&[light.into()]);
    let mut group = c.benchmark_group(format!("decide_{}_triangles", triangles.len()));
    group.bench_function("analytic bound", |b| {
        b.iter(|| {
            triangles
                .iter()
                .filter(|t| {
                    gouraud_suffices(
                        gouraud_error_bound(t, &material, &lights, SpecularModel::Phong, eye),
                        DEFAULT_ERROR_BUDGET,
                    )
                })
                .count()
        })
    });
    group.bench_function("gouraud_within", |b| {
        b.iter(|| {
            triangles
                .iter()
                .filter(|t| {
                    gouraud_within(t, &material, &lights, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET)
                })
                .count()
        })
    });
    group.bench_function("gouraud_regions", |b| {
        b.iter(|| {
            triangles
                .iter()
                .map(|t| {
                    gouraud_regions(t, &material, &lights, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET)
                        .count()
                })
                .sum::<u32>()
        })
    });
    group.bench_function("subdivided_regions", |b| {
        b.iter(|| {
            triangles
                .iter()
                .map(|t| {
                    subdivided_regions(t, &material, &lights, SpecularModel::Phong, eye, DEFAULT_ERROR_BUDGET)
                        .count()
                })
                .sum::<u32>()
        })
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(30)
}

criterion_group! {
    name = shade_benches;
    config = config();
    targets = benches, decisions
}
criterion_main!(shade_benches);
