//! One criterion bench per shading model at three tessellations of the sphere (640×360, one
//! point light and an ambient light), so that a regression in any model shows.
#![allow(missing_docs)] // criterion_group! generates an undocumented function

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use scene::Choice;
use scene::Shading;

fn sphere(segments: u32) -> scene::Scene {
    let text = format!(
        "[output]\nwidth = 640\nheight = 360\n[camera]\neye = [0.0, 0.0, 4.0]\n\
         [[lights]]\ntype = \"ambient\"\ncolor = [0.2, 0.2, 0.2]\n\
         [[lights]]\ntype = \"point\"\nposition = [3.0, 3.0, 4.0]\nattenuation = [1.0, 0.0, 0.01]\n\
         [[objects]]\nmesh = \"sphere\"\nsegments = {segments}\nrings = {}\n",
        segments / 2
    );
    scene::parse_scene(&text, std::path::Path::new("bench.toml")).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut renderer = ilumina_shading_cpu::Renderer::new();
    let mut image = ilumina_shading_cpu::Framebuffer::default();
    for shading in Shading::ALL {
        let mut group = c.benchmark_group(format!("shading_{}", shading.name()));
        for segments in [16u32, 64, 256] {
            let mut scene = sphere(segments);
            scene.shading = shading;
            group.bench_with_input(BenchmarkId::new("sphere_segments", segments), &segments, |b, _| {
                b.iter(|| renderer.render_into(&scene, &mut image).unwrap())
            });
        }
        group.finish();
    }
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(20)
}

criterion_group! {
    name = shading;
    config = config();
    targets = benches
}
criterion_main!(shading);
