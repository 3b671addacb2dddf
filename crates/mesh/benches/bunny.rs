//! Loading the Stanford bunny (69,451 triangles) and computing angle-weighted normals.
#![allow(missing_docs)] // criterion_group! generates an undocumented function

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn bunny_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/assets/obj/stanford-bunny/stanford-bunny.obj")
}

fn benches(c: &mut Criterion) {
    let path = bunny_path();
    let loaded = ilumina_mesh::load(&path).unwrap();
    let triangles = loaded.mesh.triangle_count() as u64;
    let mut group = c.benchmark_group("bunny");
    group.throughput(Throughput::Elements(triangles));
    group.bench_function("load_obj", |b| b.iter(|| ilumina_mesh::load(&path).unwrap()));
    group.bench_function("angle_weighted_normals", |b| {
        b.iter(|| ilumina_mesh::vertex_normals(&loaded.mesh, ilumina_mesh::Weighting::Angle))
    });
    group.bench_function("smooth_normals_welded", |b| {
        b.iter(|| ilumina_mesh::smooth_normals(&loaded.mesh, &ilumina_mesh::NormalOptions::default()))
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(3))
        .sample_size(20)
}

criterion_group! {
    name = bunny;
    config = config();
    targets = benches
}
criterion_main!(bunny);
